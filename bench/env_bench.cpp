// Environment throughput on the paper's scenario (3 UAVs, 100 devices, 14 points) with random
// legal joint actions. Items/s of BM_EnvStep is env steps/s without resets (a finished
// episode is restarted by copy_from of a saved initial state, ~0.1 us); BM_EnvStepWithReset
// draws a new episode (UavGame::reset) at every end; BM_EnvReset gives resets/s (and
// BM_EnvResetOnDemand those of GainStorage::kOnDemand, the vector env's).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "uavnav/core/config.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/env/baselines.hpp"
#include "uavnav/env/uav_env.hpp"

namespace {

using uavnav::Config;
using uavnav::Rng;
using uavnav::env::UavGame;
using uavnav::env::UavState;

int random_action(const UavState& s, Rng& rng, int moves_per_uav) {
  int a = 0;
  for (int u = s.num_uavs() - 1; u >= 0; --u)
    a = a * moves_per_uav +
        static_cast<int>(rng.uniform_int(static_cast<std::uint32_t>(s.num_moves(u))));
  return a;
}

void BM_EnvStep(benchmark::State& bench) {
  const UavGame game(Config{}, 1);
  auto start = game.new_state(std::uint64_t{1});
  auto s = game.new_state(std::uint64_t{1});
  Rng rng(7);
  const int m = game.moves_per_uav();
  double sum = 0.0;
  for (auto _ : bench) {
    if (s->is_terminal()) s->copy_from(*start);
    sum += s->apply_action(random_action(*s, rng, m));
  }
  benchmark::DoNotOptimize(sum);
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK(BM_EnvStep);

void BM_EnvStepWithReset(benchmark::State& bench) {
  const UavGame game(Config{}, 1);
  std::uint64_t episode = 0;
  auto s = game.new_state(episode);
  Rng rng(7);
  const int m = game.moves_per_uav();
  double sum = 0.0;
  for (auto _ : bench) {
    if (s->is_terminal())
      game.reset(*s, uavnav::derive_seed(1, uavnav::Stream::kTrainEpisode, ++episode));
    sum += s->apply_action(random_action(*s, rng, m));
  }
  benchmark::DoNotOptimize(sum);
  bench.SetItemsProcessed(bench.iterations());
  bench.counters["episodes"] = static_cast<double>(episode);
}
BENCHMARK(BM_EnvStepWithReset);

void reset_loop(benchmark::State& bench, uavnav::env::GainStorage storage) {
  const UavGame game(Config{}, 1, storage);
  auto s = game.new_state(std::uint64_t{0});
  std::uint64_t episode = 0;
  for (auto _ : bench) {
    game.reset(*s, ++episode);
    benchmark::DoNotOptimize(s->uav_point(0));
  }
  bench.SetItemsProcessed(bench.iterations());
}
void BM_EnvReset(benchmark::State& bench) { reset_loop(bench, uavnav::env::GainStorage::kTable); }
BENCHMARK(BM_EnvReset);
// The reset of GainStorage::kOnDemand, which Python's VectorEnv uses: covered powers only.
void BM_EnvResetOnDemand(benchmark::State& bench) {
  reset_loop(bench, uavnav::env::GainStorage::kOnDemand);
}
BENCHMARK(BM_EnvResetOnDemand);

void BM_EnvCopyFrom(benchmark::State& bench) {
  const UavGame game(Config{}, 1);
  auto a = game.new_state(std::uint64_t{1});
  auto b = game.new_state(std::uint64_t{2});
  a->apply_action(0);
  for (auto _ : bench) {
    b->copy_from(*a);
    benchmark::DoNotOptimize(b->time_slot());
  }
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK(BM_EnvCopyFrom);

// What the greedy baseline does per decision: copy_from + one step for each legal action.
void BM_EnvGreedyDecision(benchmark::State& bench) {
  const UavGame game(Config{}, 1);
  auto s = game.new_state(std::uint64_t{1});
  auto scratch = game.new_state(std::uint64_t{1});
  std::vector<std::uint8_t> mask(game.num_distinct_actions());
  for (auto _ : bench) {
    s->legal_actions_mask(mask);
    double best = -1e300;
    for (int a = 0; a < game.num_distinct_actions(); ++a) {
      if (!mask[a]) continue;
      scratch->copy_from(*s);
      const double r = scratch->apply_action(a);
      if (r > best) best = r;
    }
    benchmark::DoNotOptimize(best);
  }
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK(BM_EnvGreedyDecision);

// The greedy baseline itself (env::GreedyPolicy, ties by EE): the safe action set, a
// copy_from and a step per candidate, the tie rule.
void BM_GreedyPolicyDecision(benchmark::State& bench) {
  const UavGame game(Config{}, 1);
  auto s = game.new_state(std::uint64_t{1});
  uavnav::env::GreedyPolicy greedy;
  greedy.begin_episode(1);
  for (auto _ : bench) benchmark::DoNotOptimize(greedy.select_action(*s));
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK(BM_GreedyPolicyDecision);

void BM_EnvObservation(benchmark::State& bench) {
  const UavGame game(Config{}, 1);
  auto s = game.new_state(std::uint64_t{1});
  s->apply_action(0);
  std::vector<float> obs(game.observation_size());
  for (auto _ : bench) {
    s->observation(obs);
    benchmark::DoNotOptimize(obs.data());
  }
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK(BM_EnvObservation);

}  // namespace
