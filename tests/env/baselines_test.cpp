#include "uavnav/env/baselines.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <vector>

#include "uavnav/core/config.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/env/uav_env.hpp"
#include "uavnav/scenario/scenario.hpp"

namespace uavnav::env {
namespace {

Config small_config(int points) {
  Config config;
  config.scenario.num_points = points;
  return config;
}

std::vector<int> legal_actions(const State& state) {
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(state.num_distinct_actions()));
  state.legal_actions_mask(mask);
  std::vector<int> out;
  for (std::size_t a = 0; a < mask.size(); ++a) {
    if (mask[a] != 0) out.push_back(static_cast<int>(a));
  }
  return out;
}

// Brute force: step a fresh clone for every legal action; argmax, lowest index on ties.
int brute_force_greedy(const State& state, double* best_reward, bool* rewards_differ) {
  int best = -1;
  double best_r = 0.0;
  std::set<double> seen;
  for (const int a : legal_actions(state)) {
    std::unique_ptr<State> copy = state.clone();
    const double r = copy->apply_action(a);
    seen.insert(r);
    if (best < 0 || r > best_r) {
      best = a;
      best_r = r;
    }
  }
  *best_reward = best_r;
  *rewards_differ = seen.size() > 1;
  return best;
}

TEST(GreedyPolicy, PicksTheArgmaxOfImmediateReward) {
  const UavGame game(small_config(10), 7);
  GreedyPolicy greedy;
  RandomSafePolicy mover(game);
  int states_with_distinct_rewards = 0;
  for (int episode = 0; episode < 3; ++episode) {
    std::unique_ptr<UavState> state = game.new_state(100 + episode);
    mover.begin_episode(100 + episode);
    for (int slot = 0; slot < 12 && !state->is_terminal(); ++slot) {
      const std::vector<float> before = [&] {
        std::vector<float> obs(static_cast<std::size_t>(game.observation_size()));
        state->observation(obs);
        return obs;
      }();
      double expected_reward = 0.0;
      bool differ = false;
      const int expected = brute_force_greedy(*state, &expected_reward, &differ);
      const int chosen = greedy.select_action(*state);
      EXPECT_EQ(chosen, expected) << "episode " << episode << " slot " << slot;
      EXPECT_DOUBLE_EQ(greedy.last_best_reward(), expected_reward);
      if (differ) ++states_with_distinct_rewards;
      // Deciding must not change the state.
      std::vector<float> after(before.size());
      state->observation(after);
      EXPECT_EQ(before, after);
      EXPECT_EQ(state->time_slot(), slot);
      // Move on along a random-safe trajectory, so that later slots are varied states.
      state->apply_action(mover.select_action(*state));
    }
  }
  EXPECT_GT(states_with_distinct_rewards, 5) << "the check needs states where rewards differ";
}

TEST(GreedyPolicy, ChoiceEqualsTheRewardOfApplyingIt) {
  const UavGame game(small_config(8), 3);
  GreedyPolicy greedy;
  std::unique_ptr<UavState> state = game.new_state(42);
  while (!state->is_terminal()) {
    const int a = greedy.select_action(*state);
    ASSERT_TRUE(state->is_legal(a));
    const double predicted = greedy.last_best_reward();
    EXPECT_DOUBLE_EQ(state->apply_action(a), predicted);
  }
}

TEST(RandomPolicy, PicksOnlyValidActionsAndIsDeterministicPerSeed) {
  const UavGame game(small_config(12), 11);
  auto play = [&](std::uint64_t seed) {
    RandomPolicy policy;
    std::unique_ptr<UavState> state = game.new_state(5);
    policy.begin_episode(seed);
    std::vector<int> actions;
    while (!state->is_terminal()) {
      const int a = policy.select_action(*state);
      EXPECT_TRUE(state->is_legal(a)) << a;
      actions.push_back(a);
      state->apply_action(a);
    }
    return actions;
  };
  const std::vector<int> a1 = play(1);
  EXPECT_EQ(a1, play(1));
  EXPECT_NE(a1, play(2));
  // Uniform over many valid actions: far more than a handful of distinct choices.
  EXPECT_GT(std::set<int>(a1.begin(), a1.end()).size(), 10u);
}

TEST(RandomSafePolicy, NeverViolatesTrajectoryConstraint) {
  for (const int points : {6, 10, 14}) {
    const UavGame game(small_config(points), 21);
    RandomSafePolicy policy(game);
    int moves = 0;
    for (int episode = 0; episode < 5; ++episode) {
      std::unique_ptr<UavState> state = game.new_state(1000 + episode);
      policy.begin_episode(1000 + episode);
      while (!state->is_terminal()) {
        const int a = policy.select_action(*state);
        ASSERT_TRUE(state->is_legal(a));
        EXPECT_FALSE(state->would_violate_trajectory(a));
        if (a != 0) ++moves;
        state->apply_action(a);
        EXPECT_FALSE(state->last_step().trajectory_violated) << "points " << points;
      }
      EXPECT_EQ(state->metrics().trajectory_violation_fraction, 0.0);
    }
    EXPECT_GT(moves, 0) << "random-safe should move, not only stay";
  }
}

TEST(RandomSafePolicy, IsDeterministicPerSeed) {
  const UavGame game(small_config(10), 2);
  auto play = [&](std::uint64_t seed) {
    RandomSafePolicy policy(game);
    std::unique_ptr<UavState> state = game.new_state(9);
    policy.begin_episode(seed);
    std::vector<int> actions;
    while (!state->is_terminal())
      actions.push_back(policy.select_action(*state)), state->apply_action(actions.back());
    return actions;
  };
  EXPECT_EQ(play(4), play(4));
  EXPECT_NE(play(4), play(5));
}

TEST(StayPolicy, AlwaysStays) {
  const UavGame game(small_config(9), 4);
  StayPolicy policy;
  std::unique_ptr<UavState> state = game.new_state(3);
  std::vector<int> start;
  for (int u = 0; u < game.num_uavs(); ++u) start.push_back(state->uav_point(u));
  std::vector<int> moves(static_cast<std::size_t>(game.num_uavs()));
  while (!state->is_terminal()) {
    const int a = policy.select_action(*state);
    game.decode_action(a, moves);
    EXPECT_EQ(std::count(moves.begin(), moves.end(), 0), game.num_uavs());
    state->apply_action(a);
  }
  for (int u = 0; u < game.num_uavs(); ++u) EXPECT_EQ(state->uav_point(u), start[u]);
}

TEST(PatrolPolicy, PartitionsPointsAndVisitsThemReturningToBs) {
  const int b = scenario::kBsPoint;
  int clean_episodes = 0;
  for (const int points : {6, 10, 14}) {
    const UavGame game(small_config(points), 13);
    PatrolPolicy policy(game);
    for (int episode = 0; episode < 6; ++episode) {
      std::unique_ptr<UavState> state = game.new_state(500 + episode);
      policy.begin_episode(500 + episode);
      std::vector<int> b_visits(static_cast<std::size_t>(game.num_uavs()), 0);
      std::vector<std::set<int>> visited(static_cast<std::size_t>(game.num_uavs()));
      bool first = true;
      bool regions_cover_all = false;
      int longest_approach = 0;
      int last_violation_slot = 0;
      while (!state->is_terminal()) {
        const int a = policy.select_action(*state);
        ASSERT_TRUE(state->is_legal(a));
        if (first) {
          // Regions: disjoint, b excluded, together every other point.
          std::set<int> all;
          std::size_t total = 0;
          for (const auto& region : policy.assigned_points()) {
            total += region.size();
            all.insert(region.begin(), region.end());
          }
          EXPECT_EQ(total, all.size());
          EXPECT_EQ(all.count(b), 0u);
          EXPECT_LE(static_cast<int>(all.size()), points - 1);
          regions_cover_all = static_cast<int>(all.size()) == points - 1;
          // Longest first flight to b: the slots until every UAV is on its cycle.
          for (const auto& path : policy.approaches()) {
            longest_approach = std::max(longest_approach, static_cast<int>(path.size()));
            if (!path.empty()) {
              EXPECT_EQ(path.back(), b);
            }
          }
          // Every cycle starts after b and ends at b.
          for (const auto& cycle : policy.cycles()) {
            if (!cycle.empty()) {
              EXPECT_EQ(cycle.back(), b);
            }
          }
          first = false;
        }
        state->apply_action(a);
        if (state->last_step().trajectory_violated) last_violation_slot = state->time_slot();
        for (int u = 0; u < game.num_uavs(); ++u) {
          visited[u].insert(state->uav_point(u));
          if (state->uav_point(u) == b) ++b_visits[u];
        }
      }
      // Each UAV with a region returns to b more than once in 60 slots.
      for (int u = 0; u < game.num_uavs(); ++u) {
        if (!policy.assigned_points()[u].empty()) {
          EXPECT_GE(b_visits[u], 2) << "uav " << u;
        }
      }
      // (15) can break only on the first flights to b, when start points block the way.
      EXPECT_LE(last_violation_slot, longest_approach + 1);
      const EpisodeMetrics m = state->metrics();
      if (m.trajectory_violation_fraction == 0.0) {
        ++clean_episodes;
        EXPECT_TRUE(regions_cover_all);
        // Small graphs: one cycle per region fits in the horizon, so every point is covered.
        if (points <= 10) {
          EXPECT_EQ(m.uncovered_points, 0.0) << points << " " << episode;
        }
      }
    }
  }
  EXPECT_GE(clean_episodes, 6);
}

TEST(PatrolPolicy, FollowsItsPlanSlotBySlot) {
  const UavGame game(small_config(14), 5);
  PatrolPolicy policy(game);
  for (int episode = 0; episode < 5; ++episode) {
    std::unique_ptr<UavState> state = game.new_state(70 + episode);
    policy.begin_episode(70 + episode);
    std::vector<std::vector<int>> expected;  // per UAV: position after each slot
    while (!state->is_terminal()) {
      const int a = policy.select_action(*state);
      if (state->time_slot() == 0) {
        for (int u = 0; u < game.num_uavs(); ++u) {
          std::vector<int> seq = policy.approaches()[u];
          const auto& cycle = policy.cycles()[u];
          while (!cycle.empty() && seq.size() < 200)
            seq.insert(seq.end(), cycle.begin(), cycle.end());
          while (seq.size() < 200) seq.push_back(scenario::kBsPoint);
          expected.push_back(seq);
        }
      }
      const int t = state->time_slot();
      state->apply_action(a);
      for (int u = 0; u < game.num_uavs(); ++u) {
        if (state->uav_alive(u)) {
          EXPECT_EQ(state->uav_point(u), expected[u][t]) << u << " " << t;
        }
      }
    }
  }
}

TEST(PatrolPolicy, DwellsTheGivenSlotsAtEachTarget) {
  const UavGame game(small_config(10), 8);
  PatrolPolicy policy(game, 4);
  std::unique_ptr<UavState> state = game.new_state(1);
  policy.select_action(*state);
  for (std::size_t u = 0; u < policy.cycles().size(); ++u) {
    const auto& cycle = policy.cycles()[u];
    for (const int p : policy.assigned_points()[u]) {
      // Somewhere in the cycle p occurs 4 times in a row.
      int best_run = 0;
      int run = 0;
      for (const int q : cycle) {
        run = (q == p) ? run + 1 : 0;
        best_run = std::max(best_run, run);
      }
      EXPECT_EQ(best_run, 4) << "uav " << u << " point " << p;
    }
  }
}

TEST(MakeBaselinePolicy, KnowsEveryNameAndRejectsOthers) {
  const UavGame game(small_config(6), 1);
  for (const std::string& name : baseline_policy_names()) {
    EXPECT_EQ(make_baseline_policy(name, game)->name(), name);
  }
  try {
    make_baseline_policy("greediest", game);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("greediest"), std::string::npos);
    for (const std::string& name : baseline_policy_names()) {
      EXPECT_NE(message.find(name), std::string::npos) << message;
    }
  }
}

}  // namespace
}  // namespace uavnav::env
