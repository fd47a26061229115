#include "uavnav/env/oracle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "uavnav/core/config.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/env/baselines.hpp"
#include "uavnav/env/planner.hpp"
#include "uavnav/env/uav_env.hpp"
#include "support/trials.hpp"

namespace uavnav::env {
namespace {

Config tiny(int points, int uavs, int horizon) {
  Config config;
  config.scenario.num_points = points;
  config.scenario.num_uavs = uavs;
  config.scenario.horizon_slots = horizon;
  return config;
}

// Plain exhaustive enumeration of every sequence of valid joint actions: no bound, no order.
double brute_force_best(const UavState& state) {
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(state.num_distinct_actions()));
  state.legal_actions_mask(mask);
  double best = -1e300;
  UavState child(state.game());
  for (std::size_t a = 0; a < mask.size(); ++a) {
    if (mask[a] == 0) continue;
    child.copy_from(state);
    const double r = child.apply_action(static_cast<int>(a));
    best = std::max(best, child.is_terminal() ? r : r + brute_force_best(child));
  }
  return best;
}

double replay(const UavState& start, const std::vector<int>& actions) {
  UavState s(start.game());
  s.copy_from(start);
  double total = 0.0;
  for (int a : actions) {
    EXPECT_TRUE(s.is_legal(a));
    total += s.apply_action(a);
  }
  EXPECT_TRUE(s.is_terminal());
  return total;
}

// Table of tiny instances (|P|, |U|, T, seed): the oracle equals brute force, and its action
// sequence replays to the value it reports.
TEST(HindsightOracle, EqualsBruteForceOnTinyInstances) {
  struct Case {
    int points, uavs, horizon;
    std::uint64_t seed;
  };
  const Case cases[] = {{4, 1, 6, 1}, {5, 1, 7, 2}, {6, 1, 6, 3}, {4, 2, 4, 4},
                        {5, 2, 3, 5}, {6, 2, 4, 6}, {3, 1, 8, 7}};
  for (const Case& c : cases) {
    const UavGame game(tiny(c.points, c.uavs, c.horizon), c.seed);
    for (std::uint64_t e = 0; e < 3; ++e) {
      auto state = game.new_state(derive_seed(c.seed, Stream::kTestEpisode, e));
      const OracleResult r = hindsight_optimum(*state);
      const double brute = brute_force_best(*state);
      EXPECT_NEAR(r.best_return, brute, 1e-12)
          << "|P| " << c.points << " |U| " << c.uavs << " T " << c.horizon << " ep " << e;
      EXPECT_DOUBLE_EQ(replay(*state, r.actions), r.best_return);
      EXPECT_GE(r.best_return, r.warm_start_return);
      EXPECT_GE(r.root_upper_bound, r.best_return);
    }
  }
}

// The bound the search cuts with really bounds the optimum, from mid-episode states too.
TEST(HindsightOracle, RemainingRewardBoundIsAboveTheOptimum) {
  const UavGame game(tiny(6, 2, 6), 9);
  Rng rng(derive_seed(9, Stream::kPolicy));
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(game.num_distinct_actions()));
  for (std::uint64_t e = 0; e < static_cast<std::uint64_t>(test_support::trials(4)); ++e) {
    auto state = game.new_state(derive_seed(9, Stream::kTestEpisode, e));
    while (!state->is_terminal()) {
      EXPECT_GE(remaining_reward_upper_bound(*state) + 1e-12, brute_force_best(*state))
          << "episode " << e << " slot " << state->time_slot();
      state->legal_actions_mask(mask);
      std::vector<int> legal;
      for (std::size_t a = 0; a < mask.size(); ++a)
        if (mask[a]) legal.push_back(static_cast<int>(a));
      state->apply_action(legal[rng.uniform_int(static_cast<std::uint32_t>(legal.size()))]);
    }
  }
}

// The oracle as a policy scores its own optimum.
TEST(HindsightOracle, PolicyPlaysTheOptimum) {
  const UavGame game(tiny(6, 1, 10), 4);
  OraclePolicy oracle;
  for (std::uint64_t e = 0; e < 3; ++e) {
    const std::uint64_t seed = derive_seed(4, Stream::kTestEpisode, e);
    auto state = game.new_state(seed);
    const double best = hindsight_optimum(*state).best_return;
    oracle.begin_episode(seed);
    double total = 0.0;
    while (!state->is_terminal()) total += state->apply_action(oracle.select_action(*state));
    EXPECT_DOUBLE_EQ(total, best);
  }
}

TEST(HindsightOracle, RefusesInstancesBeyondItsLimitsNamingTheKey) {
  const auto message = [](const Config& config) {
    try {
      check_oracle_instance(config);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(tiny(6, 3, 10)).find("scenario.num_uavs = 3"), std::string::npos);
  EXPECT_NE(message(tiny(9, 1, 10)).find("scenario.num_points = 9"), std::string::npos);
  EXPECT_NE(message(tiny(6, 1, 21)).find("scenario.horizon_slots = 21"), std::string::npos);
  EXPECT_EQ(message(tiny(8, 2, 20)), "");
  // A search that needs more nodes than oracle.max_nodes stops with an error, not a guess.
  Config config = tiny(6, 2, 8);
  config.oracle.max_nodes = 1000;
  const UavGame game(config, 1);
  auto state = game.new_state(derive_seed(1, Stream::kTestEpisode, 0));
  try {
    (void)hindsight_optimum(*state);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("oracle.max_nodes = 1000"), std::string::npos);
  }
}

// No policy beats the hindsight optimum on its episode; the planner with every candidate
// comes close. (A trained agent is checked in tests/experiments/oracle_bound_test.cpp.)
TEST(HindsightOracle, BoundsEveryPolicyAndThePlannerComesClose) {
  double oracle_sum = 0.0, planner_sum = 0.0;
  for (const int uavs : {1, 2}) {
    const Config config = tiny(6, uavs, uavs == 1 ? 10 : 6);
    const UavGame game(config, 20 + static_cast<std::uint64_t>(uavs));
    std::vector<std::unique_ptr<Policy>> policies;
    for (const auto& name : baseline_policy_names())
      policies.push_back(make_baseline_policy(name, game));
    PlannerOptions wide = planner_options(config);
    wide.candidates = 0;
    policies.push_back(std::make_unique<RolloutPlanner>(wide));
    for (std::uint64_t e = 0; e < static_cast<std::uint64_t>(test_support::trials(8)); ++e) {
      const std::uint64_t seed = derive_seed(30, Stream::kTestEpisode, e);
      auto start = game.new_state(seed);
      const double best = hindsight_optimum(*start).best_return;
      for (auto& policy : policies) {
        auto state = game.new_state(seed);
        policy->begin_episode(seed);
        double total = 0.0;
        while (!state->is_terminal()) total += state->apply_action(policy->select_action(*state));
        EXPECT_LE(total, best + 1e-12) << policy->name() << " |U| " << uavs << " ep " << e;
        if (policy->name() == "planner") planner_sum += total;
      }
      oracle_sum += best;
    }
  }
  ASSERT_GT(oracle_sum, 0.0);
  EXPECT_GE(planner_sum, 0.8 * oracle_sum);
}

}  // namespace
}  // namespace uavnav::env
