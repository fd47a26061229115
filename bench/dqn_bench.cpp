// Speed of the learning agents (issue: minibatch updates/s and action selections/s), on the
// paper's network (2 x 100 hidden ReLU units), 125 joint actions, batch 32, replay M = 200.
// Optionally compare with the PyTorch anchor ../shared/anchors/dqn_torch.py (outside this
// repository; not needed to build or run) on the same machine (docs/agents.md).
#include <benchmark/benchmark.h>

#include <vector>

#include "uavnav/core/config.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/env/uav_env.hpp"
#include "uavnav/experiments/agent_env.hpp"
#include "uavnav/rl/dqn.hpp"
#include "uavnav/rl/trainer.hpp"

namespace {

using uavnav::AgentConfig;
using uavnav::Rng;
using uavnav::rl::Algo;
using uavnav::rl::DqnAgent;

constexpr int kActions = 125;

// Observation sizes: the paper's 4-part state of the default scenario (3 UAVs: 13), the
// PyTorch anchor's 16, and our agents' default (rich observation + move features).
int paper_obs() {
  uavnav::Config c;
  c.mdp.observation = "paper";
  return uavnav::env::UavGame(c, 1).observation_size();
}
int agent_obs() {
  const uavnav::Config c;
  const uavnav::env::UavGame game(c, 1);
  return uavnav::env::agent_observation_size(game, uavnav::env::agent_view(c.agent).features);
}
int obs_size(int which) { return which == 0 ? paper_obs() : which == 1 ? 16 : agent_obs(); }

// A memory full of random transitions; about 40% of the next-state actions valid. The first
// `demonstrations` are kept as demonstrations (their updates add the margin loss).
void fill(DqnAgent& agent, int obs_size, int demonstrations = 0) {
  Rng rng(3);
  std::vector<float> s(obs_size), s2(obs_size);
  std::vector<std::uint8_t> mask(kActions);
  for (int k = 0; k < agent.memory().capacity(); ++k) {
    for (auto& x : s) x = static_cast<float>(rng.uniform());
    for (auto& x : s2) x = static_cast<float>(rng.uniform());
    for (auto& m : mask) m = rng.uniform() < 0.4 ? 1 : 0;
    mask[0] = 1;
    agent.remember(s, static_cast<int>(rng.uniform_int(kActions)), rng.uniform(-1, 1), s2, mask,
                   rng.uniform() < 0.02);
    if (k + 1 == demonstrations) agent.end_demonstrations();
  }
}

void update_bench(benchmark::State& st, const char* optimizer, Algo algo) {
  AgentConfig config;
  config.optimizer = optimizer;
  const int obs = obs_size(static_cast<int>(st.range(0)));
  st.SetLabel("obs " + std::to_string(obs));
  DqnAgent agent(algo, config, obs, kActions, 1);
  fill(agent, obs);
  uavnav::rl::Batch batch(obs, agent.batch_size());
  Rng rng(5);
  for (auto _ : st) {
    agent.memory().sample(rng, agent.batch_size(), batch);
    benchmark::DoNotOptimize(agent.update(batch));
  }
  st.counters["updates_per_s"] =
      benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}

void BM_UpdateAdamBatch32(benchmark::State& st) { update_bench(st, "adam", Algo::kDqnReplay); }
void BM_UpdateSgdBatch32(benchmark::State& st) { update_bench(st, "sgd", Algo::kDqnReplay); }
void BM_UpdateAdamBaselineDqnBatch1(benchmark::State& st) { update_bench(st, "adam", Algo::kDqn); }
// Argument: 0 = the paper's observation, 1 = the anchor's 16 inputs, 2 = our agents' default.
BENCHMARK(BM_UpdateAdamBatch32)->Arg(0)->Arg(1)->Arg(2);
BENCHMARK(BM_UpdateSgdBatch32)->Arg(0)->Arg(1);
BENCHMARK(BM_UpdateAdamBaselineDqnBatch1)->Arg(0);

// Single-state greedy action selection: forward of one state + masked argmax.
void BM_SelectAction(benchmark::State& st) {
  AgentConfig config;
  const int obs = obs_size(static_cast<int>(st.range(0)));
  st.SetLabel("obs " + std::to_string(obs));
  DqnAgent agent(Algo::kDqnReplay, config, obs, kActions, 1);
  Rng rng(9);
  std::vector<std::vector<float>> states(64, std::vector<float>(obs));
  for (auto& s : states) {
    for (auto& x : s) x = static_cast<float>(rng.uniform());
  }
  std::vector<std::uint8_t> mask(kActions, 1);
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(agent.greedy_action(states[k++ & 63], mask));
  }
  st.counters["actions_per_s"] =
      benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SelectAction)->Arg(0)->Arg(1)->Arg(2);

// The update paths of the uavnav agent ([agent_uavnav]) on the agents' default input and a
// full memory of 50,000 transitions. Argument: 0 = the uavnav agent as configured (Double DQN,
// dueling, prioritized), 1 = prioritized replay alone (joint head, max target), 2 = dueling
// alone, 3 = Double DQN alone, 4 = branching head (with Double DQN and prioritized replay),
// 5 = the uavnav agent with its 100 episodes of demonstrations (6000 transitions) kept,
// 6 = the long budget's network (configs/uavnav-long.toml: 128 units), otherwise as 0.
void BM_UavnavUpdate(benchmark::State& st) {
  AgentConfig config = uavnav::uavnav_agent_defaults();
  const int variant = static_cast<int>(st.range(0));
  if (variant == 6) config.hidden_units = 128;
  if (variant != 0 && variant != 5 && variant != 6) {
    config.target = variant == 3 || variant == 4 ? "double" : "max";
    config.head = variant == 2 ? "dueling" : variant == 4 ? "branching" : "joint";
    config.replay = variant == 1 || variant == 4 ? "prioritized" : "uniform";
  }
  const char* names[] = {"uavnav",           "prioritized", "dueling",
                         "double",           "branching",   "uavnav, demonstrations",
                         "uavnav, 128 units"};
  const int obs = agent_obs();
  st.SetLabel(std::string(names[variant]) + ", obs " + std::to_string(obs));
  DqnAgent agent(Algo::kUavnav, config, obs, kActions, 1, {5, 5, 5});
  fill(agent, obs, variant == 5 ? 6000 : 0);
  uavnav::rl::Batch batch(obs, agent.batch_size());
  Rng rng(5);
  for (auto _ : st) {
    if (agent.memory().prioritized()) {
      agent.memory().sample_prioritized(rng, agent.batch_size(), 0.7, batch);
    } else {
      agent.memory().sample(rng, agent.batch_size(), batch);
    }
    benchmark::DoNotOptimize(agent.update(batch));
  }
  st.counters["updates_per_s"] =
      benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_UavnavUpdate)->DenseRange(0, 6);

// Training throughput of the uavnav agent at |P| = 14: environment step, agent features,
// epsilon-greedy action, n-step bookkeeping, prioritized draw and update (one per step, as
// configured), timed per training episode (60 steps) after the memory warmed up. The agent's
// own episodes: the demonstrations cost what the planner does (BM_Planner*).
void BM_UavnavTrainingEpisode(benchmark::State& st) {
  uavnav::Config c;
  c.agent_uavnav.demo_episodes = 0;
  const uavnav::env::UavGame game(c, 1);
  const uavnav::env::AgentGame agent_game(game, uavnav::env::agent_view(c.agent_uavnav));
  DqnAgent agent(Algo::kUavnav, c.agent_uavnav, agent_game.observation_size(),
                 agent_game.num_distinct_actions(), 1, agent_game.action_factors());
  uavnav::rl::Trainer trainer(agent_game, agent, 1);
  int episode = 0;
  while (agent.env_steps() < 2 * c.agent_uavnav.learn_start_steps) trainer.run_episode(episode++);
  std::int64_t steps = 0;
  for (auto _ : st) steps += trainer.run_episode(episode++).steps;
  st.counters["env_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_UavnavTrainingEpisode)->Unit(benchmark::kMillisecond);

}  // namespace
