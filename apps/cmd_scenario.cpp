// `uavnav scenario`: the trajectory graph of a seed and one episode layout drawn on it, as JSON
// (--json) or a readable summary. The episode is the first test episode of the seed:
// draw_episode(graph, config, derive_seed(seed, Stream::kTestEpisode, 0)).
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "config_options.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/scenario/scenario.hpp"

namespace uavnav::cli {
namespace {

struct ScenarioArgs {
  ConfigOptions config;
  int points = 0;  // 0: scenario.num_points of the configuration
  std::uint64_t seed = 1;
  bool json = false;
};

void print_summary(const scenario::TrajectoryGraph& graph, const scenario::EpisodeLayout& layout,
                   std::uint64_t seed) {
  std::printf("scenario seed %llu: %d points in a %.0f m square, %d links, max degree %d\n",
              static_cast<unsigned long long>(seed), graph.num_points(), graph.area_m,
              graph.num_links(), graph.max_degree);
  std::vector<int> devices_at(graph.num_points(), 0);
  for (const auto& d : layout.devices) ++devices_at[d.point];
  std::printf("%5s %10s %10s %7s %8s  %s\n", "point", "x_m", "y_m", "devices", "degree",
              "neighbours (link length m)");
  for (int p = 0; p < graph.num_points(); ++p) {
    std::printf("%5d %10.1f %10.1f %7d %8d  ", p, graph.points[p].x_m, graph.points[p].y_m,
                devices_at[p], graph.degree(p));
    for (const auto& l : graph.adjacency[p]) std::printf("%d (%.0f) ", l.to, l.length_m);
    std::printf("%s\n", p == scenario::kBsPoint ? " <- b (BS/MEC)" : "");
  }
  std::printf("%zu devices\n", layout.devices.size());
  for (int u = 0; u < graph.num_uavs(); ++u)
    std::printf("UAV %d: altitude %.1f m, starts at point %d\n", u, graph.uav_altitudes_m[u],
                layout.uav_start_points[u]);
}

}  // namespace

void register_scenario_command(CLI::App& app) {
  auto args = std::make_shared<ScenarioArgs>();
  CLI::App* cmd = app.add_subcommand(
      "scenario", "Generate the trajectory graph of a seed and one episode's devices and UAVs");
  cmd->add_option("--points", args->points,
                  "number of trajectory points |P| incl. b (overrides scenario.num_points)")
      ->check(CLI::Range(2, 100000));
  add_seed_option(cmd, args->seed, "scenario (graph) seed");
  cmd->add_flag("--json", args->json, "print JSON instead of a readable summary");
  add_config_options(cmd, args->config);
  cmd->callback([args]() {
    const Config config = args->config.build(args->points);
    const scenario::TrajectoryGraph graph =
        scenario::generate_graph(config, scenario::graph_seed_of(config, args->seed));
    const scenario::EpisodeLayout layout =
        scenario::draw_episode(graph, config, derive_seed(args->seed, Stream::kTestEpisode, 0));
    if (args->json)
      std::cout << scenario::scenario_json(graph, layout, args->seed);
    else
      print_summary(graph, layout, args->seed);
  });
}

}  // namespace uavnav::cli
