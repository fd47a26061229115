// Greedy decisions per second on the paper scenario (|P| = 14, |U| = 3, 125 joint actions).
#include <benchmark/benchmark.h>

#include <memory>

#include "uavnav/core/config.hpp"
#include "uavnav/env/baselines.hpp"
#include "uavnav/env/uav_env.hpp"

namespace {

void BM_GreedyDecision(benchmark::State& bench) {
  uavnav::Config config;
  config.scenario.num_points = static_cast<int>(bench.range(0));
  const uavnav::env::UavGame game(config, 1);
  uavnav::env::GreedyPolicy greedy;
  std::unique_ptr<uavnav::env::UavState> state = game.new_state(1);
  std::uint64_t episode = 1;
  for (auto _ : bench) {
    // One decision (a clone step per valid joint action) and the step it chose.
    const int action = greedy.select_action(*state);
    state->apply_action(action);
    if (state->is_terminal()) game.reset(static_cast<uavnav::env::State&>(*state), ++episode);
  }
  bench.SetItemsProcessed(bench.iterations());
  bench.counters["decisions_per_s"] =
      benchmark::Counter(static_cast<double>(bench.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_GreedyDecision)->Arg(14)->Arg(6)->Unit(benchmark::kMicrosecond);

}  // namespace
