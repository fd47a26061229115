// IoT device -> UAV-BS uplink: eqs. (1)-(5) of the paper, as docs/model.md fixes them.
#pragma once

#include <cstdint>
#include <span>

#include "uavnav/core/config.hpp"

namespace uavnav::channel {

// Elevation angle of a UAV at height_m seen from a device ground_distance_m away (degrees).
double elevation_angle_deg(double height_m, double ground_distance_m);

// eq. (1): Al-Hourani LoS probability, P = 1 / (1 + a exp(-b (theta_deg - a))).
double los_probability(double elevation_deg, double los_a, double los_b);

// Free-space path loss 20 log10(4 pi f d / c) in dB, d the 3-D distance.
double free_space_path_loss_db(double distance_m, double carrier_freq_hz);

// eq. (2), averaged over LoS/NLoS with eq. (1): P_LoS (FSPL + eta_LoS) + P_NLoS (FSPL + eta_NLoS).
double mean_path_loss_db(double height_m, double ground_distance_m, const UplinkConfig& uplink);

// eq. (3): P_rx = P_tx / 10^(PL/10), in watts.
double received_power_w(double tx_power_w, double path_loss_db);

// eq. (4): signal / (interference + noise), linear.
double sinr(double signal_w, double interference_w, double noise_w);

// eq. (5): subchannel_bandwidth_hz * log2(1 + sinr) when sinr > threshold, else 0.
double uplink_rate_bps(double sinr_linear, double subchannel_bandwidth_hz,
                       double sinr_threshold_linear);

// Max-SINR association (Sec. III): index of the largest sinr among candidates with
// eligible[k] != 0 (within coverage); -1 when none is eligible. Ties go to the lowest index.
int associate_max_sinr(std::span<const double> sinr_by_uav, std::span<const std::uint8_t> eligible);

// Interference-free link budget, for `uavnav link --kind uplink`.
struct UplinkBudget {
  double elevation_deg;
  double los_probability;
  double distance_m;
  double path_loss_db;
  double received_dbm;
  double snr_db;
  double rate_bps;
};
UplinkBudget uplink_budget(double height_m, double ground_distance_m, const UplinkConfig& uplink,
                           int num_devices);

}  // namespace uavnav::channel
