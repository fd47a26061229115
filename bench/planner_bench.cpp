// The references of docs/planner.md. BM_PlannerEpisode plays whole episodes of the rollout
// planner (default budget) on the paper's scenario; items/s = decisions/s averaged over the
// episode (early slots roll out further). BM_OracleSolve proves the optimum of one small
// episode (|P| = 6, |U| = 1, T = 10, or |U| = 2, T = 6); items/s = episodes solved per second.
// BM_SearchEpisode/K: the uavnav agent's test-time search (`evaluate --search-candidates K`)
// at |P| = 14, the default agent's network (untrained: the cost does not depend on the
// weights) finishing every line; BM_PlannerEpisode/14 is the same search with 16 candidates
// and greedy-shaped finishing the lines.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>

#include "uavnav/core/config.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/env/agent_view.hpp"
#include "uavnav/env/oracle.hpp"
#include "uavnav/env/planner.hpp"
#include "uavnav/env/uav_env.hpp"
#include "uavnav/experiments/agent_env.hpp"
#include "uavnav/rl/dqn.hpp"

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

void BM_SearchEpisode(benchmark::State& bench) {
  const Config config;
  const UavGame game(config, 1);
  const uavnav::env::AgentView view = uavnav::env::agent_view(config.agent_uavnav);
  const uavnav::env::AgentGame agent_game(game, view);
  const uavnav::rl::DqnAgent agent(uavnav::rl::Algo::kUavnav, config.agent_uavnav,
                                   agent_game.observation_size(), agent_game.num_distinct_actions(),
                                   1, agent_game.action_factors());
  auto searching =
      uavnav::experiments::with_search(std::make_unique<uavnav::experiments::ModelPolicy>(
                                           agent.online(), view, "uavnav", agent.head()),
                                       config, static_cast<int>(bench.range(0)));
  std::int64_t decisions = 0;
  std::uint64_t episode = 0;
  for (auto _ : bench) {
    const std::uint64_t seed = uavnav::derive_seed(1, uavnav::Stream::kTestEpisode, episode++);
    auto state = game.new_state(seed);
    searching->begin_episode(seed);
    while (!state->is_terminal()) {
      state->apply_action(searching->select_action(*state));
      ++decisions;
    }
  }
  bench.SetItemsProcessed(decisions);
}
BENCHMARK(BM_SearchEpisode)->Arg(2)->Arg(4)->Arg(16)->Unit(benchmark::kMillisecond);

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
