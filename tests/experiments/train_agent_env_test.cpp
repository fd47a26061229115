// Learning through the agents' view: the lookahead prior of an untrained network, and a short
// learning check on a small real scenario (the view itself: tests/env/agent_view_test.cpp).
#include <gtest/gtest.h>

#include <vector>

#include "support/small_scenario.hpp"
#include "uavnav/core/config.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/env/baselines.hpp"
#include "uavnav/env/uav_env.hpp"
#include "uavnav/experiments/agent_env.hpp"
#include "uavnav/rl/dqn.hpp"
#include "uavnav/rl/trainer.hpp"

namespace uavnav::experiments {
namespace {

using testing::small_scenario;

// The lookahead features are the one-step shaped rewards greedy-shaped ranks the actions by:
// a network whose outputs are all 0 adds nothing to that prior, so acting on Q = prior + 0
// plays greedy-shaped with ties to the lowest index (baseline.greedy_tie_break = first)
// slot by slot, for the joint and the dueling head.
TEST(AgentEnv, LookaheadPriorWithAZeroNetworkPlaysGreedyShaped) {
  Config c = small_scenario();
  c.baseline.greedy_tie_break = "first";
  const env::UavGame game(c, 2);
  const env::AgentView view{env::ActionSet::kSafe, env::Shaping::kCoverage,
                            env::Features::kLookahead};
  const int offset = env::lookahead_offset(game, view.features);
  ASSERT_EQ(offset, env::agent_observation_size(game, env::Features::kMoves));
  ASSERT_EQ(env::agent_observation_size(game, view.features), offset + game.num_distinct_actions());
  for (const rl::HeadKind kind : {rl::HeadKind::kJoint, rl::HeadKind::kDueling}) {
    const rl::QHead head(kind, game.action_factors(), offset);
    rl::Mlp net({env::agent_observation_size(game, view.features), 8, head.output_size()});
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

// Learning check on a real (small) scenario: a short fixed-seed run of dqn-replay improves the
// greedy return over the untrained network on test episodes. Deterministic; no retries.
TEST(AgentEnv, ShortTrainingImprovesTheReturnOnASmallScenario) {
  Config c = small_scenario();
  c.agent.epsilon_decay_episodes = 60;
  const env::UavGame game(c, 5);
  const env::AgentGame agent_game(game, env::agent_view(c.agent));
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
