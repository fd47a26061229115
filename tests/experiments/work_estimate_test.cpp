// The work estimate of a run (docs/reliability.md, promise 20): the bounds of the expensive
// policies against hand-computed values, the battery's cap on an episode, and the rule.
#include "uavnav/experiments/work_estimate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "uavnav/core/error.hpp"

namespace uavnav::experiments {
namespace {

TEST(WorkEstimate, BoundsOfThePlannerTheOracleAndTheSearch) {
  Config c;  // T = 60, 16 candidates, depth 0: 16 * 60 * 61 / 2 simulated slots
  EXPECT_NEAR(estimate_episode_work(c, "planner").episode_cpu_s, 16 * 1830 * kRolloutSlotCpuS,
              1e-12);
  c.planner.depth_slots = 5;  // 16 lines of 5 slots at each of the 60 decisions
  EXPECT_NEAR(estimate_episode_work(c, "planner").episode_cpu_s, 16 * 60 * 5 * kRolloutSlotCpuS,
              1e-12);
  c.planner.depth_slots = 0;
  c.planner.method = "mcts";
  c.planner.mcts_iterations = 1000000;  // the case: hours per episode
  EXPECT_NEAR(estimate_episode_work(c, "planner").episode_cpu_s, 1e6 * 1830 * kRolloutSlotCpuS,
              1e-6);
  c.oracle.max_nodes = 1e12;
  EXPECT_NEAR(estimate_episode_work(c, "oracle").episode_cpu_s, 1e12 * kOracleNodeCpuS, 1e-3);
  EXPECT_NEAR(estimate_episode_work(c, "dqn-replay", 4).episode_cpu_s, 4 * 1830 * kRolloutSlotCpuS,
              1e-12);
  EXPECT_EQ(estimate_episode_work(c, "greedy").episode_cpu_s, 0.0);
}

TEST(WorkEstimate, AnEpisodeLastsNoLongerThanTheBatteries) {
  Config c;
  c.scenario.horizon_slots = 100000;
  // Loiter power of eq. (10): at v = (k2 / 3 k1)^(1/4); the battery lasts battery_j / (P T_s).
  const double v = std::pow(c.propulsion.k2 / (3 * c.propulsion.k1), 0.25);
  const double p = c.propulsion.k1 * v * v * v + c.propulsion.k2 / v;
  const double slots = std::ceil(c.propulsion.battery_j / (p * c.scenario.slot_s)) + 1;
  EXPECT_NEAR(estimate_episode_work(c, "planner").episode_cpu_s,
              16 * slots * (slots + 1) / 2 * kRolloutSlotCpuS, 1e-9);
}

TEST(WorkEstimate, RefusesWhatCannotFinishAndTellsWhatIsLong) {
  std::ostringstream log;
  check_work({1.0, "quick", "k"}, 100, log);
  EXPECT_TRUE(log.str().empty());
  check_work({10.0, "long", "k"}, 100, log);  // 1000 s > kTellCpuS
  EXPECT_NE(log.str().find("estimated work: up to 16.7 min"), std::string::npos) << log.str();
  try {
    check_work({kMaxEpisodeCpuS * 2, "endless", "some.key"}, 1, log);
    FAIL() << "not refused";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("lower some.key"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace uavnav::experiments
