// IoT device -> UAV-BS uplink, eqs. (1)-(5); details: docs/model.md (Modelling decisions).
#include "uavnav/channel/air_to_ground.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "uavnav/channel/units.hpp"
#include "uavnav/core/require.hpp"

namespace uavnav::channel {

double elevation_angle_deg(double height_m, double ground_distance_m) {
  require_nonneg("height_m", height_m);
  require_nonneg("ground_distance_m", ground_distance_m);
  // Directly above the device the angle is 90 deg (atan(h/0) in the limit).
  if (ground_distance_m == 0.0) return 90.0;
  return std::atan(height_m / ground_distance_m) * (180.0 / kPi);
}

double los_probability(double elevation_deg, double los_a, double los_b) {
  require_finite("elevation_deg", elevation_deg);
  require_nonneg("los_a", los_a);
  require_nonneg("los_b", los_b);
  // eq. (1) with Theta already in degrees (the paper's 180/pi factor).
  return 1.0 / (1.0 + los_a * std::exp(-los_b * (elevation_deg - los_a)));
}

double free_space_path_loss_db(double distance_m, double carrier_freq_hz) {
  require_positive("distance_m", distance_m);
  require_positive("carrier_freq_hz", carrier_freq_hz);
  // eq. (2) without the excess loss: 20 log10(4 pi f d / c).
  return 20.0 * std::log10(4.0 * kPi * carrier_freq_hz * distance_m / kSpeedOfLightMps);
}

double mean_path_loss_db(double height_m, double ground_distance_m, const UplinkConfig& uplink) {
  const double theta_deg = elevation_angle_deg(height_m, ground_distance_m);
  const double p_los = los_probability(theta_deg, uplink.los_a, uplink.los_b);
  const double fspl_db =
      free_space_path_loss_db(std::hypot(height_m, ground_distance_m), uplink.carrier_freq_hz);
  // Mean of eq. (2) over eq. (1); replaces eq. (4)'s (10^(zeta/10))^-1 factor (docs/model.md).
  return p_los * (fspl_db + uplink.eta_los_db) + (1.0 - p_los) * (fspl_db + uplink.eta_nlos_db);
}

double received_power_w(double tx_power_w, double path_loss_db) {
  require_nonneg("tx_power_w", tx_power_w);
  require_finite("path_loss_db", path_loss_db);
  // eq. (3), the dB path loss converted to a ratio first.
  return tx_power_w / db_to_ratio(path_loss_db);
}

double sinr(double signal_w, double interference_w, double noise_w) {
  require_nonneg("signal_w", signal_w);
  require_nonneg("interference_w", interference_w);
  require_nonneg("noise_w", noise_w);
  if (interference_w + noise_w <= 0.0) fail_argument("interference_w + noise_w", 0.0, "> 0");
  return signal_w / (interference_w + noise_w);  // eq. (4)
}

double uplink_rate_bps(double sinr_linear, double subchannel_bandwidth_hz,
                       double sinr_threshold_linear) {
  require_nonneg("sinr_linear", sinr_linear);
  require_nonneg("subchannel_bandwidth_hz", subchannel_bandwidth_hz);
  require_nonneg("sinr_threshold_linear", sinr_threshold_linear);
  // eq. (5): strictly above the threshold, log base 2.
  if (!(sinr_linear > sinr_threshold_linear)) return 0.0;
  return subchannel_bandwidth_hz * std::log2(1.0 + sinr_linear);
}

int associate_max_sinr(std::span<const double> sinr_by_uav,
                       std::span<const std::uint8_t> eligible) {
  if (sinr_by_uav.size() != eligible.size()) {
    fail_argument("eligible.size()", static_cast<double>(eligible.size()),
                  "equal to sinr_by_uav.size()");
  }
  for (std::size_t k = 0; k < sinr_by_uav.size(); ++k) {
    if (eligible[k] == 0) continue;
    if (!(sinr_by_uav[k] >= 0.0)) {
      fail_argument("sinr_by_uav[k]", sinr_by_uav[k], "a number >= 0 (a linear SINR)");
    }
  }
  const int n = static_cast<int>(sinr_by_uav.size());
  const auto sinr_of = [&](int v) { return eligible[v] != 0 ? sinr_by_uav[v] : -1.0; };
  for (int u = 0; u < n; ++u) {
    if (eligible[u] != 0 && wins_max_sinr(u, n, sinr_of)) return u;
  }
  return -1;
}

UplinkBudget uplink_budget(double height_m, double ground_distance_m, const UplinkConfig& uplink,
                           int num_devices) {
  if (num_devices < 1) fail_argument("num_devices", num_devices, ">= 1");
  require_positive("bandwidth_hz", uplink.bandwidth_hz);
  require_finite("tx_power_dbm", uplink.tx_power_dbm);
  require_finite("noise_dbm", uplink.noise_dbm);
  require_finite("sinr_threshold_db", uplink.sinr_threshold_db);
  UplinkBudget b{};
  b.elevation_deg = elevation_angle_deg(height_m, ground_distance_m);
  b.los_probability = los_probability(b.elevation_deg, uplink.los_a, uplink.los_b);
  b.distance_m = std::hypot(height_m, ground_distance_m);
  b.path_loss_db = mean_path_loss_db(height_m, ground_distance_m, uplink);
  const double rx_w = received_power_w(dbm_to_w(uplink.tx_power_dbm), b.path_loss_db);
  b.received_dbm = w_to_dbm(rx_w);
  const double snr_linear = sinr(rx_w, 0.0, dbm_to_w(uplink.noise_dbm));
  b.snr_db = ratio_to_db(snr_linear);
  // eq. (5): beta_u shared equally by |I| devices.
  b.rate_bps = uplink_rate_bps(snr_linear, uplink.bandwidth_hz / num_devices,
                               db_to_ratio(uplink.sinr_threshold_db));
  return b;
}

}  // namespace uavnav::channel
