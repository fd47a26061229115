// The environment as the agents see it: the safe action set, the coverage shaping (same
// undiscounted return up to a constant), the move features; and a short learning check on
// a small real scenario.
#include <gtest/gtest.h>

#include <vector>

#include "uavnav/core/config.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/env/baselines.hpp"
#include "uavnav/env/uav_env.hpp"
#include "uavnav/experiments/agent_env.hpp"
#include "uavnav/rl/dqn.hpp"
#include "uavnav/rl/trainer.hpp"

namespace uavnav::experiments {
namespace {

Config small() {
  Config c;
  c.scenario.num_points = 6;
  c.scenario.horizon_slots = 20;
  return c;
}

TEST(AgentEnv, SafeSetKeepsConstraint15AndStayingIsAlwaysIn) {
  const env::UavGame game(Config{}, 1);
  const AgentGame agent(game, {ActionSet::kSafe, Shaping::kNone, Features::kEnv});
  auto state = agent.new_initial_state(derive_seed(1, Stream::kTestEpisode, 0));
  const auto& base = dynamic_cast<const AgentState&>(*state).base();
  std::vector<std::uint8_t> mask(game.num_distinct_actions()), valid(mask.size());
  Rng rng(3);
  int steps = 0;
  while (!state->is_terminal()) {
    state->legal_actions_mask(mask);
    base.legal_actions_mask(valid);
    EXPECT_EQ(mask[0], 1);  // all stay
    std::vector<int> safe;
    for (std::size_t a = 0; a < mask.size(); ++a) {
      if (mask[a] == 0) continue;
      ASSERT_EQ(valid[a], 1);
      ASSERT_FALSE(base.would_violate_trajectory(static_cast<int>(a)));
      ASSERT_TRUE(state->is_legal(static_cast<int>(a)));
      safe.push_back(static_cast<int>(a));
    }
    state->apply_action(safe[rng.uniform_int(static_cast<std::uint32_t>(safe.size()))]);
    EXPECT_FALSE(base.last_step().trajectory_violated);
    ++steps;
  }
  EXPECT_EQ(steps, game.horizon_slots());
}

TEST(AgentEnv, CoverageShapingChangesTheReturnByAConstant) {
  const Config c = small();
  const env::UavGame game(c, 2);
  const AgentGame shaped(game, {ActionSet::kValid, Shaping::kCoverage, Features::kEnv});
  for (int k = 0; k < 5; ++k) {
    const std::uint64_t seed = derive_seed(2, Stream::kTestEpisode, static_cast<std::uint64_t>(k));
    auto state = shaped.new_initial_state(seed);
    const auto& base = dynamic_cast<const AgentState&>(*state).base();
    const int uncovered_at_start = base.uncovered_points();
    std::vector<std::uint8_t> mask(game.num_distinct_actions());
    Rng rng(seed);
    double total = 0.0;
    while (!state->is_terminal()) {
      state->legal_actions_mask(mask);
      int a = 0;
      do {
        a = static_cast<int>(rng.uniform_int(static_cast<std::uint32_t>(mask.size())));
      } while (mask[a] == 0);
      total += state->apply_action(a);
    }
    const double per_point = c.mdp.alpha1 * c.mdp.coverage_penalty_per_point;
    EXPECT_NEAR(total, base.metrics().cumulative_reward + per_point * uncovered_at_start, 1e-9);
  }
}

TEST(AgentEnv, MoveFeaturesDescribeEachMove) {
  const env::UavGame game(Config{}, 3);
  const AgentGame agent(game, {ActionSet::kSafe, Shaping::kCoverage, Features::kMoves});
  const int base_size = game.observation_size();
  ASSERT_EQ(agent.observation_size(), base_size + game.num_uavs() * game.moves_per_uav() * 6);
  auto state = agent.new_initial_state(derive_seed(3, Stream::kTestEpisode, 0));
  const auto& uav = dynamic_cast<const AgentState&>(*state).base();
  std::vector<float> obs(agent.observation_size()), env_obs(base_size);
  for (int t = 0; t < 5; ++t) {
    state->observation(obs);
    uav.observation(env_obs);
    for (int i = 0; i < base_size; ++i) ASSERT_EQ(obs[i], env_obs[i]);
    for (float x : obs) {
      ASSERT_GE(x, 0.0f);
      ASSERT_LE(x, 1.0f);
    }
    for (int u = 0; u < game.num_uavs(); ++u) {
      for (int k = 0; k < game.moves_per_uav(); ++k) {
        const float* f = obs.data() + base_size + (u * game.moves_per_uav() + k) * 6;
        const int to = game.move_target(uav.uav_point(u), k);
        EXPECT_EQ(f[0], to >= 0 ? 1.0f : 0.0f);
        if (to >= 0) {
          EXPECT_EQ(f[3], uav.point_visited(to) ? 0.0f : 1.0f);
          EXPECT_EQ(f[4], to == scenario::kBsPoint ? 1.0f : 0.0f);
          EXPECT_FLOAT_EQ(f[2], static_cast<float>(uav.normalised_aoi(to)));
        }
      }
    }
    state->apply_action(0);
  }
}

// Learning check on a real (small) scenario: a short fixed-seed run of dqn-replay improves the
// greedy return over the untrained network on test episodes. Deterministic; no retries.
// The lookahead features are the one-step shaped rewards greedy-shaped ranks the actions by:
// a network whose outputs are all 0 adds nothing to that prior, so acting on Q = prior + 0
// plays greedy-shaped with ties to the lowest index (baseline.greedy_tie_break = first)
// slot by slot, for the joint and the dueling head.
TEST(AgentEnv, LookaheadPriorWithAZeroNetworkPlaysGreedyShaped) {
  Config c = small();
  c.baseline.greedy_tie_break = "first";
  const env::UavGame game(c, 2);
  const AgentView view{ActionSet::kSafe, Shaping::kCoverage, Features::kLookahead};
  const int offset = lookahead_offset(game, view.features);
  ASSERT_EQ(offset, agent_observation_size(game, Features::kMoves));
  ASSERT_EQ(agent_observation_size(game, view.features), offset + game.num_distinct_actions());
  for (const rl::HeadKind kind : {rl::HeadKind::kJoint, rl::HeadKind::kDueling}) {
    const rl::QHead head(kind, game.action_factors(), offset);
    rl::Mlp net({agent_observation_size(game, view.features), 8, head.output_size()});
    net.params().setZero();
    ModelPolicy agent(net, view, "prior", head);
    auto greedy = env::make_baseline_policy("greedy-shaped", game);
    for (int k = 0; k < 3; ++k) {
      auto state = game.new_state(derive_seed(7, Stream::kTestEpisode, k));
      while (!state->is_terminal()) {
        const int a = agent.select_action(*state);
        ASSERT_EQ(a, greedy->select_action(*state)) << "slot " << state->time_slot();
        state->apply_action(a);
      }
    }
  }
}

TEST(AgentEnv, ShortTrainingImprovesTheReturnOnASmallScenario) {
  Config c = small();
  c.agent.epsilon_decay_episodes = 60;
  const env::UavGame game(c, 5);
  const AgentGame agent_game(game, agent_view(c.agent));
  rl::DqnAgent agent(rl::Algo::kDqnReplay, c.agent, agent_game.observation_size(),
                     game.num_distinct_actions(), 5);
  const double before = rl::greedy_return(agent_game, agent, 30, 5, Stream::kTestEpisode);
  rl::Trainer trainer(agent_game, agent, 5);
  for (int e = 0; e < 100; ++e) trainer.run_episode(e);
  const double after = rl::greedy_return(agent_game, agent, 30, 5, Stream::kTestEpisode);
  std::printf("[ small scenario ] shaped greedy return before %.3f after %.3f\n", before, after);
  EXPECT_GT(after, before + 0.5);
}

}  // namespace
}  // namespace uavnav::experiments
