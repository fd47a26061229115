// UAV-BS -> ground BS mmWave backhaul: eqs. (6)-(8), as docs/model.md fixes them.
#pragma once

#include "uavnav/core/config.hpp"

namespace uavnav::channel {

// eq. (6), Friis: P_rx = P_tx G_tx G_rx (c / (4 pi d f))^2, in watts; d the 3-D distance.
double friis_received_power_w(double tx_power_w, double gain_tx_dbi, double gain_rx_dbi,
                              double distance_m, double carrier_freq_hz);

// eq. (7)'s condition: horizontal_distance_m <= range_m (inclusive).
bool backhaul_in_range(double horizontal_distance_m, double range_m);

// eq. (7): bandwidth_hz log2(1 + P_rx / noise) when horizontal_distance_m <= range_m, else 0.
double backhaul_capacity_bps(double received_w, double noise_w, double bandwidth_hz,
                             double horizontal_distance_m, double range_m);

// eq. (8): E = P_tx t_tx, t_tx = min(bits / capacity, slot_s); 0 when nothing is sent.
double backhaul_energy_j(double tx_power_w, double bits, double capacity_bps, double slot_s);

// Link budget, for `uavnav link --kind backhaul`.
struct BackhaulBudget {
  double distance_m;
  double received_dbm;
  double snr_db;
  double rate_bps;
};
BackhaulBudget backhaul_budget(double height_m, double ground_distance_m,
                               const BackhaulConfig& backhaul);

}  // namespace uavnav::channel
