// The environment as the agents see it (env/agent_view.hpp): the safe action set, the
// coverage shaping (same undiscounted return up to a constant), the move features, and the
// policies reaching the simulator under the view (State::simulator_state).
#include "uavnav/env/agent_view.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "support/small_scenario.hpp"
#include "uavnav/core/config.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/env/baselines.hpp"
#include "uavnav/env/uav_env.hpp"

namespace uavnav::env {
namespace {

using testing::small_scenario;

TEST(AgentEnv, SafeSetKeepsConstraint15AndStayingIsAlwaysIn) {
  const UavGame game(Config{}, 1);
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
  const Config c = small_scenario();
  const UavGame game(c, 2);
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

// agent.aoi_miss_ee_weight = w: the training reward (and the lookahead input) pays w alpha_1
// times the slot's normalised EE exactly in the slots that break (18) and keep (15) and (17).
TEST(AgentEnv, AoiMissEeCreditIsPaidOnlyWhere18AloneBreaks) {
  Config c = small_scenario();
  c.mdp.alpha1 = 2.0;
  c.mdp.aoi_threshold = 0.3;  // so random moves break (18) in some slots and keep it in others
  const UavGame game(c, 4);
  const double w = 0.4;
  const AgentGame agent(game, {ActionSet::kValid, Shaping::kNone, Features::kLookahead, w});
  const int n = game.num_distinct_actions();
  const int prior_at = lookahead_offset(game, Features::kLookahead);
  std::vector<std::uint8_t> mask(n);
  std::vector<float> obs(agent.observation_size());
  int credited = 0, not_credited = 0;
  for (int k = 0; k < 4; ++k) {
    const std::uint64_t seed = derive_seed(4, Stream::kTestEpisode, static_cast<std::uint64_t>(k));
    auto state = agent.new_initial_state(seed);
    std::unique_ptr<UavState> plain = game.new_state(seed);
    Rng rng(seed);
    while (!state->is_terminal()) {
      state->legal_actions_mask(mask);
      state->observation(obs);
      // The prior of every legal action: eq. (19) of that one slot plus its credit.
      for (int a = 0; a < n; ++a) {
        if (mask[a] == 0) continue;
        UavState next(game);
        next.copy_from(*plain);
        const double r19 = next.apply_action(a);
        const StepRecord& r = next.last_step();
        const bool pays = r.aoi_violated && !r.trajectory_violated && !r.energy_violated;
        ASSERT_EQ(obs[prior_at + a],
                  static_cast<float>(r19 + (pays ? w * 2.0 * r.normalised_ee : 0.0)))
            << "action " << a;
      }
      int a = 0;
      do {
        a = static_cast<int>(rng.uniform_int(static_cast<std::uint32_t>(n)));
      } while (mask[a] == 0);
      const double got = state->apply_action(a);
      const double r19 = plain->apply_action(a);
      const StepRecord& r = plain->last_step();
      const bool pays = r.aoi_violated && !r.trajectory_violated && !r.energy_violated;
      EXPECT_DOUBLE_EQ(got, r19 + (pays ? w * 2.0 * r.normalised_ee : 0.0));
      if (pays) {
        if (!r.final_slot) {
          EXPECT_EQ(r19, 0.0);  // the case eq. (19) pays nothing for
        }
        credited += r.normalised_ee > 0.0;
      } else {
        ++not_credited;
      }
    }
  }
  EXPECT_GT(credited, 0);
  EXPECT_GT(not_credited, 0);
}

TEST(AgentEnv, MoveFeaturesDescribeEachMove) {
  const UavGame game(Config{}, 3);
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

TEST(AgentEnv, PoliciesActOnTheSimulatorUnderTheView) {
  const UavGame game(small_scenario(), 4);
  const AgentGame agent_game(game, agent_view(AgentConfig{}));
  auto wrapped = agent_game.new_initial_state(11);
  auto plain = game.new_state(11);
  for (const std::string name : {"greedy", "patrol", "random-safe"}) {
    auto on_view = make_baseline_policy(name, game);
    auto on_sim = make_baseline_policy(name, game);
    on_view->begin_episode(11);
    on_sim->begin_episode(11);
    agent_game.reset(*wrapped, 11);
    game.reset(*plain, 11);
    while (!plain->is_terminal()) {
      const int a = on_sim->select_action(*plain);
      ASSERT_EQ(on_view->select_action(*wrapped), a) << name << " at slot " << plain->time_slot();
      plain->apply_action(a);
      wrapped->apply_action(a);
    }
    EXPECT_TRUE(wrapped->is_terminal()) << name;
  }
  EXPECT_EQ(&UavState::of(*wrapped, "test"), &static_cast<const AgentState&>(*wrapped).base());
  // A state of another game is refused with the caller's name.
  class Other final : public State {
   public:
    int num_distinct_actions() const override { return 1; }
    void legal_actions_mask(std::span<std::uint8_t> mask) const override { mask[0] = 1; }
    bool is_legal(int a) const override { return a == 0; }
    double apply_action(int) override { return 0.0; }
    bool is_terminal() const override { return false; }
    int time_slot() const override { return 0; }
    void observation(std::span<float>) const override {}
    std::unique_ptr<State> clone() const override { return std::make_unique<Other>(); }
    void copy_from(const State&) override {}
  } other;
  try {
    make_baseline_policy("greedy", game)->select_action(other);
    FAIL() << "a state of another game must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "greedy policy needs a UavState");
  }
}

}  // namespace
}  // namespace uavnav::env
