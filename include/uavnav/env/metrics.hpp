// Per-episode metrics of the UAV environment; each is defined in docs/model.md.
#pragma once

#include <string>
#include <vector>

namespace uavnav::env {

struct EpisodeMetrics {
  double cumulative_reward = 0.0;                // sum of eq. (19) over the episode
  double mean_normalised_aoi = 0.0;              // eq. (14), normalised by aoi_ref_slots
  double mean_energy_efficiency_bit_per_j = 0.0; // mean over slots of eq. (12)
  double mean_normalised_ee = 0.0;               // the same, normalised as in the reward
  double bandwidth_efficiency_bps_per_hz = 0.0;  // delivered bit/s over uplink + backhaul bands
  double uav_resource_utilisation = 0.0;         // successful uplink subchannel-slots / offered
  double trajectory_violation_fraction = 0.0;    // slots violating (15)
  double energy_violation_fraction = 0.0;        // slots violating (17)
  double aoi_violation_fraction = 0.0;           // slots violating (18)
  double uncovered_points = 0.0;                 // (16) at the end of the episode
  double delivered_bits = 0.0;                   // bits delivered to b over the backhaul
  double energy_j = 0.0;                         // propulsion + backhaul, all UAVs
  double slots = 0.0;                            // slots played
};

// Name, description and accessor of every metric, in a fixed order: tables, CSVs and JSON
// are generated from this list, so a new metric appears everywhere at once.
struct MetricInfo {
  const char* name;
  const char* description;
  double EpisodeMetrics::*member;
};
const std::vector<MetricInfo>& metric_infos();

}  // namespace uavnav::env
