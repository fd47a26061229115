// The agents of Algorithm 1 on the toy game: exploration and masks, the target network and
// its cached bootstrap values, determinism, no allocation per step, and learning.
#include "uavnav/rl/dqn.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <vector>

#include "toy_game.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/rl/trainer.hpp"

// Counts malloc calls while g_count_mallocs is set (glibc: forwards to __libc_malloc). Eigen
// allocates through malloc, so this sees its heap temporaries as well as operator new.
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define UAVNAV_COUNT_MALLOC 1
extern "C" void* __libc_malloc(std::size_t size);
namespace {
bool g_count_mallocs = false;
long g_mallocs = 0;
}  // namespace
extern "C" void* malloc(std::size_t size) noexcept {
  if (g_count_mallocs) ++g_mallocs;
  return __libc_malloc(size);
}
#endif

namespace uavnav::rl {
namespace {

using testing::ToyGame;

AgentConfig toy_config() {
  AgentConfig c;
  c.gamma = 0.9;
  c.learning_rate = 1e-3;
  c.epsilon_start = 1.0;
  c.epsilon_end = 0.05;
  c.epsilon_decay_episodes = 60;
  c.target_sync_steps = 50;
  c.learn_start_steps = 64;
  return c;
}

TEST(Dqn, EpsilonSchedule) {
  AgentConfig c;
  c.epsilon_start = 1.0;
  c.epsilon_end = 0.1;
  c.epsilon_decay_episodes = 10;
  EXPECT_DOUBLE_EQ(epsilon_at(c, 0), 1.0);
  EXPECT_NEAR(epsilon_at(c, 5), 0.55, 1e-12);
  EXPECT_DOUBLE_EQ(epsilon_at(c, 10), 0.1);
  EXPECT_DOUBLE_EQ(epsilon_at(c, 1000), 0.1);
  c.epsilon_decay_episodes = 0;
  EXPECT_DOUBLE_EQ(epsilon_at(c, 0), 0.1);
}

TEST(Dqn, ConfigValidationAndNames) {
  EXPECT_EQ(parse_algo("dqn-replay"), Algo::kDqnReplay);
  EXPECT_EQ(parse_algo("dqn"), Algo::kDqn);
  EXPECT_THROW(parse_algo("ppo"), ConfigError);
  AgentConfig c;
  c.gamma = 1.5;
  EXPECT_THROW(validate_agent_config(c), ConfigError);
  c = AgentConfig{};
  c.optimizer = "lbfgs";
  EXPECT_THROW(DqnAgent(Algo::kDqn, c, 4, 9, 1), ConfigError);
  EXPECT_EQ(network_shape(AgentConfig{}, 16, 125), (std::vector<int>{16, 100, 100, 125}));
}

TEST(Dqn, ActionsAreAlwaysValidExploringOrNot) {
  DqnAgent agent(Algo::kDqnReplay, AgentConfig{}, 5, 125, 3);
  Rng rng(4), draws(5);
  std::vector<float> obs(5);
  std::vector<std::uint8_t> mask(125);
  std::vector<int> seen(125, 0);
  for (int k = 0; k < 2000; ++k) {
    for (auto& x : obs) x = static_cast<float>(draws.uniform());
    for (auto& m : mask) m = draws.uniform() < 0.1 ? 1 : 0;
    mask[draws.uniform_int(125)] = 1;
    const int a = agent.select_action(obs, mask, k % 2 == 0 ? 1.0 : 0.0, rng);
    ASSERT_GE(a, 0);
    ASSERT_LT(a, 125);
    ASSERT_EQ(mask[a], 1);
    ++seen[a];
  }
  int distinct = 0;
  for (int s : seen) distinct += s > 0;
  EXPECT_GT(distinct, 100);  // exploration covers the action set
  // Greedy = masked argmax of Q.
  std::fill(mask.begin(), mask.end(), 0);
  mask[7] = mask[99] = 1;
  GreedyActor actor(agent.online(), agent.head());
  const int a = actor.act(agent.online(), obs, mask);
  EXPECT_EQ(a, actor.last_output()[7] >= actor.last_output()[99] ? 7 : 99);
  EXPECT_EQ(agent.select_action(obs, mask, 0.0, rng), a);
}

TEST(Dqn, CachedBootstrapValuesEqualTheTargetsMaskedMax) {
  AgentConfig c;
  c.target_sync_steps = 3;
  c.batch_size = 4;
  DqnAgent agent(Algo::kDqnReplay, c, 3, 9, 5);
  Rng rng(6);
  std::vector<float> s(3), s2(3);
  std::vector<std::uint8_t> mask(9);
  for (int k = 0; k < 20; ++k) {
    for (auto& x : s) x = static_cast<float>(rng.uniform());
    for (auto& x : s2) x = static_cast<float>(rng.uniform());
    for (auto& m : mask) m = rng.uniform() < 0.5 ? 1 : 0;
    agent.remember(s, k % 9, 0.5, s2, mask, k % 5 == 0);
  }
  Batch batch(3, 4);
  auto check = [&] {
    Workspace ws(agent.target(), 1);
    for (int i = 0; i < agent.memory().size(); ++i) {
      float expect = 0.0f;
      if (!agent.memory().done_at(i)) {
        std::copy_n(agent.memory().next_obs_at(i).data(), 3, ws.input().data());
        forward(agent.target(), ws, 1);
        const int best = masked_argmax(ws.output().data(), agent.memory().next_mask_at(i));
        if (best >= 0) expect = ws.output()(best, 0);
      }
      ASSERT_NEAR(agent.memory().next_values()[i], expect, 1e-6) << "slot " << i;
    }
  };
  check();
  for (int u = 1; u <= 3; ++u) {
    agent.memory().sample(rng, 4, batch);
    agent.update(batch);
    if (u < 3) {
      EXPECT_NE(agent.target().params(), agent.online().params());
    }
  }
  EXPECT_EQ(agent.target().params(), agent.online().params());  // synced after 3 updates
  check();                                                      // and values refreshed
}

TEST(Dqn, UpdatesFitAFixedBatch) {
  AgentConfig c;
  c.batch_size = 8;
  c.target_sync_steps = 1000000;
  DqnAgent agent(Algo::kDqnReplay, c, 4, 9, 7);
  Batch batch(4, 8);
  Rng rng(8);
  for (int j = 0; j < 8; ++j) {
    for (int i = 0; i < 4; ++i) batch.obs(i, j) = static_cast<float>(rng.uniform());
    batch.actions[j] = j;
    batch.rewards[j] = static_cast<float>(rng.uniform(-1, 1));
    batch.next_values[j] = 0.0f;
  }
  batch.size = 8;
  const double first = agent.update(batch);
  double last = first;
  for (int k = 0; k < 300; ++k) last = agent.update(batch);
  EXPECT_LT(last, 0.05 * first);
}

std::vector<float> train_toy(Algo algo, std::uint64_t seed, int episodes) {
  ToyGame game;
  DqnAgent agent(algo, toy_config(), game.observation_size(), game.num_distinct_actions(), seed);
  Trainer trainer(game, agent, seed);
  for (int e = 0; e < episodes; ++e) trainer.run_episode(e);
  const auto& p = agent.online().params();
  return {p.data(), p.data() + p.size()};
}

TEST(Dqn, SameSeedSameBits) {
  for (const Algo algo : {Algo::kDqnReplay, Algo::kDqn}) {
    const auto a = train_toy(algo, 11, 12);
    const auto b = train_toy(algo, 11, 12);
    const auto c = train_toy(algo, 12, 12);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0);
    EXPECT_NE(std::memcmp(a.data(), c.data(), a.size() * sizeof(float)), 0);
  }
}

TEST(Dqn, NoAllocationPerTrainingStep) {
#ifndef UAVNAV_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc without sanitizers";
#else
  ToyGame game;
  for (const Algo algo : {Algo::kDqnReplay, Algo::kDqn, Algo::kUavnav}) {
    AgentConfig c = toy_config();
    c.target_sync_steps = 7;      // syncs and refreshes inside the measured episodes
    if (algo == Algo::kUavnav) {  // every component on
      c.target = "double";
      c.head = "branching";
      c.n_step = 3;
      c.replay = "prioritized";
    }
    DqnAgent agent(algo, c, game.observation_size(), game.num_distinct_actions(), 1,
                   game.action_factors());
    Trainer trainer(game, agent, 1);
    for (int e = 0; e < 5; ++e) trainer.run_episode(e);  // past learn_start_steps
    g_mallocs = 0;
    g_count_mallocs = true;
    void* probe = std::malloc(64);  // the counter works
    g_count_mallocs = false;
    std::free(probe);
    ASSERT_EQ(g_mallocs, 1);
    g_mallocs = 0;
    g_count_mallocs = true;
    int updates = 0;
    for (int e = 5; e < 10; ++e) updates += trainer.run_episode(e).updates;
    g_count_mallocs = false;
    EXPECT_GT(updates, 0);
    EXPECT_EQ(g_mallocs, 0) << algo_name(algo);
  }
#endif
}

// Learning check: a short fixed-seed run improves the greedy return over the untrained
// network on test episodes (disjoint seeds). Deterministic; no retries.
TEST(Dqn, LearningImprovesTheReturnOnTheToyGame) {
  ToyGame game;
  for (const Algo algo : {Algo::kDqnReplay, Algo::kDqn}) {
    DqnAgent agent(algo, toy_config(), game.observation_size(), game.num_distinct_actions(), 21);
    const double before = greedy_return(game, agent, 20, 99, Stream::kTestEpisode);
    Trainer trainer(game, agent, 21);
    for (int e = 0; e < 120; ++e) trainer.run_episode(e);
    const double after = greedy_return(game, agent, 20, 99, Stream::kTestEpisode);
    // Optimal is about 2 x (20 - 3) - 0.6 = 33; staying put from random starts is about 6.
    std::printf("[ toy ] %s greedy return before %.2f after %.2f\n", algo_name(algo).c_str(),
                before, after);
    if (algo == Algo::kDqnReplay) {
      EXPECT_GT(after, 25.0);
    }
    EXPECT_GT(after, before + 5.0);
  }
}

}  // namespace
}  // namespace uavnav::rl
