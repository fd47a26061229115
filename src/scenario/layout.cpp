// Per-episode layout: IoT devices and UAV start points (docs/model.md; Sec. V-A "randomly
// assigned for each trial"); and the scenario JSON of `uavnav scenario --json`.
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>
#include <vector>

#include "uavnav/core/error.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/scenario/scenario.hpp"

namespace uavnav::scenario {

EpisodeLayout draw_episode(const TrajectoryGraph& graph, const Config& config,
                           std::uint64_t episode_seed) {
  EpisodeLayout layout;
  draw_episode(graph, config, episode_seed, layout);
  return layout;
}

void draw_episode(const TrajectoryGraph& graph, const Config& config, std::uint64_t episode_seed,
                  EpisodeLayout& layout) {
  const auto& sc = config.scenario;
  const int n_points = graph.num_points();
  const int n_uavs = graph.num_uavs();
  if (n_points < 2) throw ConfigError("scenario.num_points must be >= 2");
  if (n_uavs > n_points) throw ConfigError("scenario.num_uavs must not exceed scenario.num_points");
  Rng rng(episode_seed);
  int n_devices = sc.num_devices;
  if (sc.num_devices_max > sc.num_devices)
    n_devices += static_cast<int>(
        rng.uniform_int(static_cast<std::uint32_t>(sc.num_devices_max - sc.num_devices + 1)));
  layout.devices.resize(n_devices);
  for (Device& d : layout.devices) {
    d.point = 1 + static_cast<int>(rng.uniform_int(static_cast<std::uint32_t>(n_points - 1)));
    const Point& p = graph.points[d.point];
    // Uniform in the disc by rejection from the square (no trigonometry: byte-identical
    // everywhere); redrawn while outside the area, at most a bounded number of times.
    for (int attempt = 0;; ++attempt) {
      const double dx = rng.uniform(-1.0, 1.0);
      const double dy = rng.uniform(-1.0, 1.0);
      if (dx * dx + dy * dy > 1.0) continue;
      d.x_m = p.x_m + sc.device_spread_m * dx;
      d.y_m = p.y_m + sc.device_spread_m * dy;
      const bool inside =
          d.x_m >= 0.0 && d.x_m <= graph.area_m && d.y_m >= 0.0 && d.y_m <= graph.area_m;
      if (inside || attempt >= 1000) break;
    }
  }
  // Distinct start points (b allowed): partial Fisher-Yates shuffle, in place.
  std::vector<int>& order = layout.uav_start_points;
  order.resize(n_points);
  std::iota(order.begin(), order.end(), 0);
  for (int u = 0; u < n_uavs; ++u) {
    const int k = u + static_cast<int>(rng.uniform_int(static_cast<std::uint32_t>(n_points - u)));
    std::swap(order[u], order[k]);
  }
  order.resize(n_uavs);
}

std::string scenario_json(const TrajectoryGraph& graph, const EpisodeLayout& layout,
                          std::uint64_t seed) {
  using nlohmann::ordered_json;
  ordered_json j;
  j["seed"] = seed;
  j["area_m"] = graph.area_m;
  j["bs_point"] = kBsPoint;
  j["max_degree"] = graph.max_degree;
  ordered_json points = ordered_json::array();
  for (int p = 0; p < graph.num_points(); ++p) {
    ordered_json neighbours = ordered_json::array();
    for (const Link& l : graph.adjacency[p]) neighbours.push_back(l.to);
    points.push_back({{"index", p},
                      {"x_m", graph.points[p].x_m},
                      {"y_m", graph.points[p].y_m},
                      {"neighbours", neighbours}});
  }
  j["points"] = points;
  ordered_json links = ordered_json::array();
  for (int a = 0; a < graph.num_points(); ++a)
    for (const Link& l : graph.adjacency[a])
      if (a < l.to) links.push_back({{"a", a}, {"b", l.to}, {"length_m", l.length_m}});
  j["links"] = links;
  ordered_json uavs = ordered_json::array();
  for (int u = 0; u < graph.num_uavs(); ++u)
    uavs.push_back({{"index", u},
                    {"altitude_m", graph.uav_altitudes_m[u]},
                    {"start_point", layout.uav_start_points[u]}});
  j["uavs"] = uavs;
  ordered_json devices = ordered_json::array();
  for (size_t i = 0; i < layout.devices.size(); ++i) {
    const Device& d = layout.devices[i];
    devices.push_back({{"index", i}, {"point", d.point}, {"x_m", d.x_m}, {"y_m", d.y_m}});
  }
  j["devices"] = devices;
  return j.dump(2) + "\n";
}

}  // namespace uavnav::scenario
