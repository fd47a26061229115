#include "uavnav/env/planner.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "uavnav/core/config.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/env/baselines.hpp"
#include "uavnav/env/uav_env.hpp"

namespace uavnav::env {
namespace {

struct Played {
  double return_ = 0.0;
  std::vector<int> actions;
};

Played play(const UavGame& game, Policy& policy, std::uint64_t episode_seed) {
  Played out;
  auto state = game.new_state(episode_seed);
  policy.begin_episode(episode_seed);
  while (!state->is_terminal()) {
    const int a = policy.select_action(*state);
    EXPECT_TRUE(state->is_legal(a));
    out.actions.push_back(a);
    out.return_ += state->apply_action(a);
  }
  return out;
}

// Plays test episodes 0..episodes-1 of seed 11 with both policies: `search` must never score
// below `alone`; returns on how many it scores above.
int episodes_above(const UavGame& game, Policy& search, Policy& alone, int episodes) {
  int above = 0;
  for (int e = 0; e < episodes; ++e) {
    const std::uint64_t seed = derive_seed(11, Stream::kTestEpisode, static_cast<std::uint64_t>(e));
    const Played p = play(game, search, seed);
    const Played b = play(game, alone, seed);
    EXPECT_GE(p.return_, b.return_) << "episode " << e;
    above += p.return_ > b.return_ + 1e-9;
  }
  return above;
}

// Both policies play the same actions on test episodes 0..episodes-1 of `seed`.
void expect_same_actions(const UavGame& game, Policy& a, Policy& b, std::uint64_t seed,
                         int episodes) {
  for (int e = 0; e < episodes; ++e) {
    const std::uint64_t episode_seed =
        derive_seed(seed, Stream::kTestEpisode, static_cast<std::uint64_t>(e));
    EXPECT_EQ(play(game, a, episode_seed).actions, play(game, b, episode_seed).actions)
        << "episode " << e;
  }
}

Config sized(int points, int horizon) {
  Config config;
  config.scenario.num_points = points;
  config.scenario.horizon_slots = horizon;
  return config;
}

// Fortified rollout (docs/planner.md): at full depth, the planner's return is at least its
// base policy's on every episode, because its first plan is the base policy's own trajectory
// and a plan is only replaced by a better one.
TEST(RolloutPlanner, NeverScoresBelowItsBasePolicyAtFullDepth) {
  int strictly_better = 0, episodes = 0;
  for (const bool shaped : {true, false}) {
    for (const int points : {6, 10, 14}) {
      const UavGame game(sized(points, 30), 7);
      PlannerOptions options;
      options.base.coverage_shaping = shaped;
      options.candidates = 4;
      // Both searches: the rollout on odd sizes, mcts on the others.
      if (points == 10) options.method = PlannerMethod::kMcts;
      options.mcts_iterations = 8;
      RolloutPlanner planner(options);
      GreedyPolicy base(options.base);
      SCOPED_TRACE("points " + std::to_string(points));
      strictly_better += episodes_above(game, planner, base, 4);
      episodes += 4;
    }
  }
  // The search must matter: on most of these episodes it finds a better trajectory.
  EXPECT_GE(strictly_better, episodes / 2);
}

// With one candidate the only rollout is the base policy's choice followed by the base
// policy: the planner plays exactly the base policy's trajectory.
TEST(RolloutPlanner, OneCandidateIsTheBasePolicy) {
  const UavGame game(sized(10, 40), 3);
  PlannerOptions options;
  options.candidates = 1;
  RolloutPlanner planner(options);
  GreedyPolicy base(options.base);
  expect_same_actions(game, planner, base, 5, 3);
}

// mcts with one iteration opens only the base policy's choice and rolls the base policy out.
TEST(RolloutPlanner, MctsWithOneIterationIsTheBasePolicyAndMoreIterationsHelp) {
  const UavGame game(sized(10, 30), 3);
  PlannerOptions one;
  one.method = PlannerMethod::kMcts;
  one.mcts_iterations = 1;
  RolloutPlanner planner(one);
  GreedyPolicy base(one.base);
  PlannerOptions many = one;
  many.mcts_iterations = 48;
  RolloutPlanner wide(many), wide_again(many);
  double base_sum = 0.0, wide_sum = 0.0;
  for (std::uint64_t e = 0; e < 3; ++e) {
    const std::uint64_t seed = derive_seed(8, Stream::kTestEpisode, e);
    const Played b = play(game, base, seed);
    EXPECT_EQ(play(game, planner, seed).actions, b.actions);
    const Played w = play(game, wide, seed);
    EXPECT_EQ(play(game, wide_again, seed).actions, w.actions);  // deterministic
    EXPECT_GE(w.return_, b.return_);
    base_sum += b.return_;
    wide_sum += w.return_;
  }
  EXPECT_GT(wide_sum, base_sum);
}

// The dynamics after reset are deterministic, so at full depth the return the planner expects
// at its first decision is a lower bound of what it then scores (it only ever switches to a
// better plan), and its plan's value never drops from slot to slot.
TEST(RolloutPlanner, PlannedReturnIsAchievedAndNeverDrops) {
  const UavGame game(sized(14, 60), 1);
  RolloutPlanner planner(PlannerOptions{});
  auto state = game.new_state(derive_seed(1, Stream::kTestEpisode, 0));
  planner.begin_episode(1);
  double earned = 0.0, first_plan = 0.0, previous_total = -1e300;
  while (!state->is_terminal()) {
    const int a = planner.select_action(*state);
    if (state->time_slot() == 0) first_plan = planner.last_planned_return();
    const double total = earned + planner.last_planned_return();
    EXPECT_GE(total, previous_total - 1e-9) << "slot " << state->time_slot();
    previous_total = total;
    earned += state->apply_action(a);
  }
  EXPECT_GE(earned, first_plan - 1e-9);
  EXPECT_NEAR(earned, previous_total, 1e-9);
}

TEST(RolloutPlanner, IsDeterministicAndDepthAndCandidatesAreBudgets) {
  const UavGame game(sized(8, 30), 2);
  PlannerOptions options;
  options.depth_slots = 5;
  options.candidates = 3;
  RolloutPlanner a(options), b(options);
  const std::uint64_t seed = derive_seed(2, Stream::kTestEpisode, 0);
  EXPECT_EQ(play(game, a, seed).actions, play(game, b, seed).actions);
  auto state = game.new_state(seed);
  a.begin_episode(seed);
  a.select_action(*state);
  EXPECT_LE(a.last_rollouts(), 3);
  EXPECT_GE(a.last_rollouts(), 1);
}

// Test-time search with another rollout policy (docs/planner.md, "The agent as the rollout
// policy"). Plain greedy with first-index ties stands in for a trained agent: a function of
// the state that often disagrees with greedy-shaped, the planner's own base policy.
GreedyOptions plain_greedy() { return {TieBreak::kFirst, false}; }

// Its choice leads the candidates, so one candidate plays it exactly, slot by slot.
TEST(RolloutPlanner, WithOneCandidateARolloutPolicyPlaysAlone) {
  const UavGame game(sized(10, 40), 3);
  PlannerOptions options;
  options.candidates = 1;
  RolloutPlanner planner(options, std::make_unique<GreedyPolicy>(plain_greedy()));
  GreedyPolicy alone(plain_greedy());
  GreedyPolicy shaped(options.base);
  int differs_from_shaped = 0;
  for (std::uint64_t e = 0; e < 3; ++e) {
    const std::uint64_t seed = derive_seed(5, Stream::kTestEpisode, e);
    const Played a = play(game, alone, seed);
    EXPECT_EQ(play(game, planner, seed).actions, a.actions) << "episode " << e;
    differs_from_shaped += play(game, shaped, seed).actions != a.actions;
  }
  EXPECT_GT(differs_from_shaped, 0);  // else the test could not tell whose choice leads
}

// Fortified with the rollout policy: never below it on an episode, and above it on most.
TEST(RolloutPlanner, NeverScoresBelowItsRolloutPolicyAtFullDepth) {
  int strictly_better = 0, episodes = 0;
  for (const int points : {6, 10, 14}) {
    const UavGame game(sized(points, 30), 7);
    PlannerOptions options;
    options.candidates = 4;
    RolloutPlanner planner(options, std::make_unique<GreedyPolicy>(plain_greedy()));
    GreedyPolicy alone(plain_greedy());
    SCOPED_TRACE("points " + std::to_string(points));
    strictly_better += episodes_above(game, planner, alone, 4);
    episodes += 4;
  }
  EXPECT_GE(strictly_better, episodes / 2);
}

// The planner's own base policy given as the rollout policy changes nothing: the same plumbing
// (its choice is already first), the same actions.
TEST(RolloutPlanner, ItsBasePolicyAsTheRolloutPolicyIsThePlainPlanner) {
  const UavGame game(sized(14, 30), 2);
  PlannerOptions options;
  options.candidates = 4;
  RolloutPlanner plain(options);
  RolloutPlanner with(options, std::make_unique<GreedyPolicy>(options.base));
  expect_same_actions(game, with, plain, 9, 3);
}

TEST(RolloutPlanner, ConfigNamesTheBadBasePolicy) {
  Config config;
  config.planner.base_policy = "patrol";
  try {
    (void)planner_options(config);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.base_policy = 'patrol'"), std::string::npos);
  }
  config.planner.base_policy = "greedy";
  config.planner.candidates = 0;
  config.planner.method = "mcts";
  const PlannerOptions options = planner_options(config);
  EXPECT_FALSE(options.base.coverage_shaping);
  EXPECT_EQ(options.candidates, 0);
  EXPECT_EQ(options.method, PlannerMethod::kMcts);
  config.planner.method = "uct";
  EXPECT_THROW((void)planner_options(config), ConfigError);
}

}  // namespace
}  // namespace uavnav::env
