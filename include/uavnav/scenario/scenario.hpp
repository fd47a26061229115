// Scenario generation: the trajectory graph (fixed per training run, drawn from a graph seed)
// and the per-episode layout (IoT devices and UAV start points, drawn from an episode seed).
// See docs/model.md ("Modelling decisions", "Scenario generator and environment").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "uavnav/core/config.hpp"

namespace uavnav::scenario {

// Index of the ground BS / MEC point b in every graph: the centre of the area.
inline constexpr int kBsPoint = 0;

struct Point {
  double x_m = 0.0;
  double y_m = 0.0;
};

struct Link {
  int to = 0;             // neighbour point index
  double length_m = 0.0;  // horizontal length, <= max_speed_mps * slot_s
};

// Undirected trajectory graph. points[0] is b at (area/2, area/2). adjacency[p] is sorted by
// neighbour index; move k (1-based) of a UAV at p goes to adjacency[p][k-1].to.
struct TrajectoryGraph {
  double area_m = 0.0;
  std::vector<Point> points;
  std::vector<std::vector<Link>> adjacency;
  int max_degree = 0;                   // bound on every adjacency[p].size()
  std::vector<double> uav_altitudes_m;  // h_u per UAV, constant over the run (Table I range)

  int num_points() const { return static_cast<int>(points.size()); }
  int num_uavs() const { return static_cast<int>(uav_altitudes_m.size()); }
  int degree(int p) const { return static_cast<int>(adjacency[p].size()); }
  // Length of the link a-b, or -1 when there is none.
  double link_length_m(int a, int b) const;
  bool is_connected() const;
  int num_links() const;  // undirected links
};

// Builds the graph of scenario `graph_seed` (the run's seed; the generator uses the
// Stream::kGraph stream derived from it). Points: b at the centre, the others uniform in the
// area with min_separation_m and within max_speed_mps * slot_s of an earlier point (of b for
// the first num_uavs) (rejection sampling, bounded attempts). Links: each point to its
// neighbours_per_point nearest points within max_speed_mps * slot_s and max_degree, then
// shortest feasible links joining components until connected (Kruskal-like), then b is
// given at least num_uavs links. Retries with new draws a bounded number of times; throws
// uavnav::ConfigError naming the keys when no such graph can be found.
TrajectoryGraph generate_graph(const Config& config, std::uint64_t graph_seed);

// The graph seed of a run seeded with `run_seed`: scenario.graph_seed when it is >= 0 (so a
// graph can be replayed on other test episodes), else run_seed itself.
constexpr std::uint64_t graph_seed_of(const Config& config, std::uint64_t run_seed) {
  return config.scenario.graph_seed >= 0 ? static_cast<std::uint64_t>(config.scenario.graph_seed)
                                         : run_seed;
}

// Checks the invariants above (BS at the centre, separation, link lengths, degree,
// symmetry, sorting, connectivity, b's degree >= num_uavs); returns "" or a description of
// the first violation. Used by tests and for explicit graphs.
std::string check_graph(const TrajectoryGraph& graph, const Config& config);

struct Device {
  int point = 0;     // trajectory point the device belongs to (never b)
  double x_m = 0.0;  // position, uniform in the disc of radius device_spread_m around it
  double y_m = 0.0;
};

struct EpisodeLayout {
  std::vector<Device> devices;
  std::vector<int> uav_start_points;  // distinct points, one per UAV (b allowed)
};

// Draws one episode from `episode_seed` (used as is: callers derive it, e.g. with
// derive_seed(seed, Stream::kTrainEpisode, episode)). Device count: num_devices, or uniform
// in [num_devices, num_devices_max] when num_devices_max > 0.
EpisodeLayout draw_episode(const TrajectoryGraph& graph, const Config& config,
                           std::uint64_t episode_seed);
// The same into `layout`, reusing its storage (a reset per episode allocates nothing).
void draw_episode(const TrajectoryGraph& graph, const Config& config, std::uint64_t episode_seed,
                  EpisodeLayout& layout);

// JSON of a scenario (graph + one layout) for `uavnav scenario --json`; deterministic text.
std::string scenario_json(const TrajectoryGraph& graph, const EpisodeLayout& layout,
                          std::uint64_t seed);

}  // namespace uavnav::scenario
