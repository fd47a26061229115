// `uavnav simulate`: run a policy over test episodes and print each metric's mean and 95% CI.
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "config_options.hpp"
#include "uavnav/experiments/simulate.hpp"

namespace uavnav::cli {
namespace {

struct SimulateArgs {
  std::string policy;
  int points = 0;  // 0: scenario.num_points of the config
  int episodes = 100;
  std::uint64_t seed = 1;
  bool json = false;
  bool playthrough = false;
  std::string gap = "none";
  int threads = 0;
  ConfigOptions config;
};

void run_simulate(const SimulateArgs& args) {
  const Config config = args.config.build(args.points);
  if (args.playthrough) {
    std::cout << experiments::playthrough_text(config, args.policy, args.episodes, args.seed);
    return;
  }
  const experiments::SimulateReport report =
      experiments::simulate(config, args.policy, args.episodes, args.seed,
                            experiments::parse_gap_references(args.gap), args.threads);
  std::cout << (args.json ? experiments::simulate_report_json(report)
                          : experiments::simulate_report_table(report));
}

}  // namespace

void register_simulate_command(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Run a policy over test episodes; print each metric's mean and 95% CI");
  cmd->add_option("--policy", args->policy,
                  "greedy | greedy-shaped | patrol | random-safe | random | stay | planner | "
                  "oracle, or a model directory from `uavnav train` (use the seed and config it "
                  "was trained with)")
      ->required();
  cmd->add_option("--points", args->points, "|P|: overrides scenario.num_points")
      ->check(CLI::Range(2, 1000));
  cmd->add_option("--episodes", args->episodes, "number of test episodes")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  add_seed_option(cmd, args->seed, "run seed (graph and test episodes derive from it)");
  cmd->add_flag("--json", args->json, "print JSON instead of a table");
  add_gap_option(cmd, args->gap);
  add_threads_option(cmd, args->threads,
                     "the test episodes (and the --gap references'; not --playthrough)");
  cmd->add_flag("--playthrough", args->playthrough,
                "print every slot (action, observation hash, reward, metrics) as CSV instead");
  add_config_options(cmd, args->config);
  cmd->callback([args] { run_simulate(*args); });
}

}  // namespace uavnav::cli
