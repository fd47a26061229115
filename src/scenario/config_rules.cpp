// The [scenario] section: its keys, and the rules on the trajectory graph's geometry that tie
// them (and the flight range of [propulsion]) together. Assembled with the other layers'
// sections in experiments/config_io.cpp.
#include "uavnav/scenario/config_rules.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

namespace uavnav::scenario {
namespace {

void check_scenario(const Config& c) {
  const ScenarioConfig& s = c.scenario;
  if (s.num_points < s.num_uavs + 1) {
    config_inconsistent("scenario.num_points = " + std::to_string(s.num_points) +
                            ", scenario.num_uavs = " + std::to_string(s.num_uavs),
                        "need num_points >= num_uavs + 1 (the BS point plus a point per UAV)");
  }
  if (s.uav_altitude_min_m > s.uav_altitude_max_m) {
    config_inconsistent(
        "scenario.uav_altitude_min_m = " + config_number_text(s.uav_altitude_min_m) +
            ", scenario.uav_altitude_max_m = " + config_number_text(s.uav_altitude_max_m),
        "need uav_altitude_min_m <= uav_altitude_max_m");
  }
  const double reach_m = c.propulsion.max_speed_mps * s.slot_s;
  if (s.min_separation_m > reach_m) {
    config_inconsistent(
        "scenario.min_separation_m = " + config_number_text(s.min_separation_m) +
            ", propulsion.max_speed_mps = " + config_number_text(c.propulsion.max_speed_mps) +
            ", scenario.slot_s = " + config_number_text(s.slot_s),
        "no link is flyable in one slot: need min_separation_m <= max_speed_mps * "
        "slot_s = " +
            config_number_text(reach_m) + " m");
  }
  if (s.min_separation_m > s.area_m / 2) {
    config_inconsistent("scenario.min_separation_m = " + config_number_text(s.min_separation_m) +
                            ", scenario.area_m = " + config_number_text(s.area_m),
                        "need min_separation_m <= area_m / 2, so that points fit around the BS at "
                        "the centre");
  }
  // Random sequential placement of disks of diameter min_separation_m jams at about 55% of
  // the plane; 45% of the square that holds the disks leaves the generator a margin.
  const double disk_m2 = std::numbers::pi * (s.min_separation_m / 2) * (s.min_separation_m / 2);
  const double holder_m2 = (s.area_m + s.min_separation_m) * (s.area_m + s.min_separation_m);
  if (s.num_points * disk_m2 > 0.45 * holder_m2) {
    const int fit = static_cast<int>(0.45 * holder_m2 / disk_m2);
    config_inconsistent(
        "scenario.num_points = " + std::to_string(s.num_points) +
            ", scenario.min_separation_m = " + config_number_text(s.min_separation_m) +
            ", scenario.area_m = " + config_number_text(s.area_m),
        "the points do not fit: need num_points * pi * (min_separation_m/2)^2 <= "
        "0.45 * (area_m + min_separation_m)^2, i.e. at most " +
            std::to_string(fit) + " points");
  }
  if (s.num_points >= 3 && s.max_degree < 2) {
    config_inconsistent("scenario.max_degree = " + std::to_string(s.max_degree) +
                            ", scenario.num_points = " + std::to_string(s.num_points),
                        "a connected graph of 3 or more points needs max_degree >= 2");
  }
  if (s.max_degree < s.num_uavs) {
    config_inconsistent("scenario.max_degree = " + std::to_string(s.max_degree) +
                            ", scenario.num_uavs = " + std::to_string(s.num_uavs),
                        "the BS point needs a link per UAV (docs/model.md): need max_degree >= "
                        "num_uavs");
  }
  std::int64_t joint_actions = 1;
  for (int u = 0; u < s.num_uavs; ++u) joint_actions *= s.max_degree + 1;
  if (joint_actions > kMaxJointActions) {
    config_inconsistent(
        "scenario.max_degree = " + std::to_string(s.max_degree) +
            ", scenario.num_uavs = " + std::to_string(s.num_uavs),
        "the joint action space (max_degree + 1)^num_uavs = " + std::to_string(joint_actions) +
            " exceeds " + std::to_string(kMaxJointActions) + " Q-network outputs");
  }
  if (s.num_devices_max != 0 && s.num_devices_max < s.num_devices) {
    config_inconsistent("scenario.num_devices_max = " + std::to_string(s.num_devices_max) +
                            ", scenario.num_devices = " + std::to_string(s.num_devices),
                        "need num_devices_max = 0 (fixed count) or num_devices_max >= num_devices");
  }
}

}  // namespace

ConfigSection scenario_config_section() {
  return {"scenario",
          "trajectory graph, devices, altitudes and time (Sec. II, Table I)",
          {
              {UAVNAV_CONFIG_KEY(scenario, area_m), ConfigRange::closed(100, 1e5),
               "side of the square area, BS at its centre, m"},
              {UAVNAV_CONFIG_KEY(scenario, num_points), ConfigRange::closed(2, 200),
               "|P|, trajectory points including the BS point (Table I: 6..14)"},
              {UAVNAV_CONFIG_KEY(scenario, num_uavs), ConfigRange::closed(1, 6),
               "|U|, UAV base stations (Table I: 3)"},
              {UAVNAV_CONFIG_KEY(scenario, num_devices), ConfigRange::closed(1, 10000),
               "|I|, IoT devices; the lower bound when num_devices_max > 0 (Table I: 100)"},
              {UAVNAV_CONFIG_KEY(scenario, num_devices_max), ConfigRange::closed(0, 10000),
               "0: exactly num_devices; else a count uniform in [num_devices, this] per episode"},
              {UAVNAV_CONFIG_KEY(scenario, min_separation_m), ConfigRange::open_closed(0, 1e5),
               "minimum distance between trajectory points, m"},
              {UAVNAV_CONFIG_KEY(scenario, max_degree), ConfigRange::closed(1, 63),
               "maximum number of links at a point"},
              {UAVNAV_CONFIG_KEY(scenario, neighbours_per_point), ConfigRange::closed(1, 63),
               "nearest-neighbour links tried per point (capped by max_degree)"},
              {UAVNAV_CONFIG_KEY(scenario, device_spread_m), ConfigRange::closed(0, 1e5),
               "radius of a device's random offset around its point, m"},
              {UAVNAV_CONFIG_KEY(scenario, uav_altitude_min_m), ConfigRange::open_closed(0, 1e4),
               "lowest UAV altitude, m (Table I: 140)"},
              {UAVNAV_CONFIG_KEY(scenario, uav_altitude_max_m), ConfigRange::open_closed(0, 1e4),
               "highest UAV altitude, m (Table I: 250)"},
              {UAVNAV_CONFIG_KEY(scenario, slot_s), ConfigRange::open_closed(0, 3600),
               "slot length, s"},
              {UAVNAV_CONFIG_KEY(scenario, horizon_slots), ConfigRange::closed(1, 100000),
               "T, slots per episode"},
              {UAVNAV_CONFIG_KEY(scenario, graph_seed), ConfigRange::closed(-1, 2147483647),
               "seed of the trajectory graph; -1 = the run's --seed (then test episodes and graph "
               "share it)"},
          },
          &check_scenario};
}

}  // namespace uavnav::scenario
