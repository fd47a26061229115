// UAV-BS -> ground BS mmWave backhaul, eqs. (6)-(8); details: docs/model.md (Modelling decisions).
#include "uavnav/channel/backhaul.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "uavnav/channel/units.hpp"
#include "uavnav/core/require.hpp"

namespace uavnav::channel {

double friis_received_power_w(double tx_power_w, double gain_tx_dbi, double gain_rx_dbi,
                              double distance_m, double carrier_freq_hz) {
  require_nonneg("tx_power_w", tx_power_w);
  require_finite("gain_tx_dbi", gain_tx_dbi);
  require_finite("gain_rx_dbi", gain_rx_dbi);
  require_positive("distance_m", distance_m);
  require_positive("carrier_freq_hz", carrier_freq_hz);
  // eq. (6) with Friis' square, which the paper's bracket lacks.
  const double amplitude = kSpeedOfLightMps / (4.0 * kPi * distance_m * carrier_freq_hz);
  return tx_power_w * db_to_ratio(gain_tx_dbi) * db_to_ratio(gain_rx_dbi) * amplitude * amplitude;
}

bool backhaul_in_range(double horizontal_distance_m, double range_m) {
  require_nonneg("horizontal_distance_m", horizontal_distance_m);
  require_nonneg("range_m", range_m);
  return horizontal_distance_m <= range_m;  // eq. (7)'s condition, inclusive
}

double backhaul_capacity_bps(double received_w, double noise_w, double bandwidth_hz,
                             double horizontal_distance_m, double range_m) {
  require_nonneg("received_w", received_w);
  require_positive("noise_w", noise_w);
  require_nonneg("bandwidth_hz", bandwidth_hz);
  if (!backhaul_in_range(horizontal_distance_m, range_m)) return 0.0;
  // eq. (7): sigma^2 is a power, so the bandwidth appears once (not beta sigma^2).
  return bandwidth_hz * std::log2(1.0 + received_w / noise_w);
}

double backhaul_energy_j(double tx_power_w, double bits, double capacity_bps, double slot_s) {
  require_nonneg("tx_power_w", tx_power_w);
  require_nonneg("bits", bits);
  require_nonneg("capacity_bps", capacity_bps);
  require_nonneg("slot_s", slot_s);
  if (bits == 0.0 || capacity_bps == 0.0) return 0.0;
  // eq. (8) with units fixed: power times the time spent transmitting within the slot.
  return tx_power_w * std::min(bits / capacity_bps, slot_s);
}

BackhaulBudget backhaul_budget(double height_m, double ground_distance_m,
                               const BackhaulConfig& backhaul) {
  require_nonneg("height_m", height_m);
  require_nonneg("ground_distance_m", ground_distance_m);
  require_finite("tx_power_dbm", backhaul.tx_power_dbm);
  require_finite("noise_dbm", backhaul.noise_dbm);
  BackhaulBudget b{};
  b.distance_m = std::hypot(height_m, ground_distance_m);
  const double rx_w =
      friis_received_power_w(dbm_to_w(backhaul.tx_power_dbm), backhaul.gain_tx_dbi,
                             backhaul.gain_rx_dbi, b.distance_m, backhaul.carrier_freq_hz);
  const double noise_w = dbm_to_w(backhaul.noise_dbm);
  b.received_dbm = w_to_dbm(rx_w);
  b.snr_db = ratio_to_db(rx_w / noise_w);
  // The range of eq. (7) is horizontal (the paper's delta_{u,b} uses x, y only).
  b.rate_bps = backhaul_capacity_bps(rx_w, noise_w, backhaul.bandwidth_hz, ground_distance_m,
                                     backhaul.range_m);
  return b;
}

}  // namespace uavnav::channel
