// The references of docs/planner.md. BM_PlannerEpisode plays whole episodes of the rollout
// planner (default budget) on the paper's scenario; items/s = decisions/s averaged over the
// episode (early slots roll out further). BM_OracleSolve proves the optimum of one small
// episode (|P| = 6, |U| = 1, T = 10, or |U| = 2, T = 6); items/s = episodes solved per second.
#include <benchmark/benchmark.h>

#include <cstdint>

#include "uavnav/core/config.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/env/oracle.hpp"
#include "uavnav/env/planner.hpp"
#include "uavnav/env/uav_env.hpp"

namespace {

using uavnav::Config;
using uavnav::env::UavGame;

void BM_PlannerEpisode(benchmark::State& bench) {
  Config config;
  config.scenario.num_points = static_cast<int>(bench.range(0));
  const UavGame game(config, 1);
  uavnav::env::RolloutPlanner planner(uavnav::env::planner_options(config));
  std::int64_t decisions = 0;
  std::uint64_t episode = 0;
  for (auto _ : bench) {
    const std::uint64_t seed = uavnav::derive_seed(1, uavnav::Stream::kTestEpisode, episode++);
    auto state = game.new_state(seed);
    planner.begin_episode(seed);
    while (!state->is_terminal()) {
      state->apply_action(planner.select_action(*state));
      ++decisions;
    }
  }
  bench.SetItemsProcessed(decisions);
}
BENCHMARK(BM_PlannerEpisode)->Arg(6)->Arg(14)->Unit(benchmark::kMillisecond);

void BM_OracleSolve(benchmark::State& bench) {
  Config config;
  config.scenario.num_points = 6;
  config.scenario.num_uavs = static_cast<int>(bench.range(0));
  config.scenario.horizon_slots = static_cast<int>(bench.range(1));
  const UavGame game(config, 1);
  std::uint64_t episode = 0;
  for (auto _ : bench) {
    auto state =
        game.new_state(uavnav::derive_seed(1, uavnav::Stream::kTestEpisode, episode++ % 8));
    benchmark::DoNotOptimize(uavnav::env::hindsight_optimum(*state).best_return);
  }
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK(BM_OracleSolve)->Args({1, 10})->Args({2, 6})->Unit(benchmark::kMillisecond);

}  // namespace
