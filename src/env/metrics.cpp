#include "uavnav/env/metrics.hpp"

namespace uavnav::env {

const std::vector<MetricInfo>& metric_infos() {
  static const std::vector<MetricInfo> kInfos = {
      {"cumulative_reward", "sum of the eq. (19) reward over the episode",
       &EpisodeMetrics::cumulative_reward},
      {"mean_aoi", "time average of the mean normalised AoI at b (eq. 14)",
       &EpisodeMetrics::mean_normalised_aoi},
      {"mean_ee_bit_per_j", "mean slot energy efficiency (eq. 12), bit/J",
       &EpisodeMetrics::mean_energy_efficiency_bit_per_j},
      {"mean_ee_normalised", "mean slot energy efficiency normalised as in the reward",
       &EpisodeMetrics::mean_normalised_ee},
      {"bandwidth_efficiency", "delivered bit/s per Hz of uplink + backhaul band",
       &EpisodeMetrics::bandwidth_efficiency_bps_per_hz},
      {"resource_utilisation", "fraction of UAV uplink subchannel-slots that carried data",
       &EpisodeMetrics::uav_resource_utilisation},
      {"trajectory_violations", "fraction of slots violating constraint (15)",
       &EpisodeMetrics::trajectory_violation_fraction},
      {"energy_violations", "fraction of slots violating constraint (17)",
       &EpisodeMetrics::energy_violation_fraction},
      {"aoi_violations", "fraction of slots violating constraint (18)",
       &EpisodeMetrics::aoi_violation_fraction},
      {"uncovered_points", "points not visited by the end (constraint 16)",
       &EpisodeMetrics::uncovered_points},
      {"delivered_bits", "bits delivered to the BS over the backhaul",
       &EpisodeMetrics::delivered_bits},
      {"energy_j", "propulsion + backhaul energy of all UAVs, J", &EpisodeMetrics::energy_j},
      {"slots", "slots played", &EpisodeMetrics::slots},
  };
  return kInfos;
}

}  // namespace uavnav::env
