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

// The max-SINR association rule (Sec. III) for one candidate: true when UAV u wins among the
// eligible UAVs 0..num_uavs-1, i.e. no eligible v has a higher SINR, nor an equal one with
// v < u (ties go to the lowest index). sinr_of(v) is v's SINR, or a negative value when v is
// not eligible (out of coverage, inactive). Inline with an early exit: the environment calls
// it for every covered device in every slot.
template <typename SinrOf>
bool wins_max_sinr(int u, int num_uavs, SinrOf&& sinr_of) {
  const double s = sinr_of(u);
  if (!(s >= 0.0)) return false;
  for (int v = 0; v < num_uavs; ++v) {
    if (v == u) continue;
    const double sv = sinr_of(v);
    if (sv > s || (sv == s && v < u)) return false;
  }
  return true;
}

// Max-SINR association (Sec. III): index of the largest sinr among candidates with
// eligible[k] != 0 (within coverage); -1 when none is eligible. Ties go to the lowest index.
// The same rule as wins_max_sinr, for a whole vector.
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
