// The references of docs/planner.md from the experiments layer: the oracle bounds a trained
// agent too, and `--gap` pairs a policy with the planner and the oracle on the same episodes.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.hpp"
#include "uavnav/core/config.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/env/oracle.hpp"
#include "uavnav/env/uav_env.hpp"
#include "uavnav/experiments/simulate.hpp"
#include "uavnav/experiments/train.hpp"

namespace uavnav::experiments {
namespace {

namespace fs = std::filesystem;
using cli_test::run_uavnav;

Config oracle_sized() {
  Config c;
  c.scenario.num_points = 6;
  c.scenario.num_uavs = 1;
  c.scenario.horizon_slots = 10;
  c.agent.learn_start_steps = 32;
  c.agent.epsilon_decay_episodes = 20;
  return c;
}

TEST(ReferenceGap, OracleBoundsATrainedAgent) {
  const fs::path dir = fs::temp_directory_path() / "uavnav_reference_gap_agent";
  fs::remove_all(dir);
  TrainOptions o;
  o.algo = "dqn-replay";
  o.config = oracle_sized();
  o.episodes = 60;
  o.seed = 4;
  o.out_dir = dir.string();
  train(o);
  const env::UavGame game(o.config, o.seed);
  auto agent = make_policy(dir.string(), game);
  const auto played = run_episodes(game, *agent, 12, 77);
  for (std::size_t k = 0; k < played.size(); ++k) {
    auto start = game.new_state(derive_seed(77, Stream::kTestEpisode, k));
    EXPECT_LE(played[k].cumulative_reward, env::hindsight_optimum(*start).best_return + 1e-12)
        << "episode " << k;
  }
  // The gap to the oracle is never positive, episode by episode, so its mean is not either.
  const auto gaps = reference_gaps(game, played, {"oracle", "planner"}, 77);
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_EQ(gaps[0].reference, "oracle");
  EXPECT_LE(gaps[0].reward_gap.mean, 0.0);
  EXPECT_GE(gaps[0].reference_reward.mean, gaps[1].reference_reward.mean);
  EXPECT_EQ(gaps[0].reward_gap.n, 12);
  fs::remove_all(dir);
}

TEST(ReferenceGap, SimulateCliPrintsPairedGapsAndRefusesLargeOracles) {
  const std::string small =
      "--points 6 --episodes 4 --seed 3 --set scenario.num_uavs=1 --set scenario.horizon_slots=8";
  const auto json = run_uavnav("simulate --policy greedy --json --gap planner,oracle " + small,
                               /*stdout_only=*/true);
  ASSERT_EQ(json.status, 0) << json.output;
  const auto j = nlohmann::json::parse(json.output);
  for (const char* ref : {"planner", "oracle"}) {
    ASSERT_TRUE(j["gaps"].contains(ref)) << json.output;
    EXPECT_EQ(j["gaps"][ref]["cumulative_reward_gap"]["n"], 4);
  }
  EXPECT_LE(j["gaps"]["oracle"]["cumulative_reward_gap"]["mean"].get<double>(), 0.0);
  // The gap is the difference of the two policies' own means (same episodes).
  const auto planner = run_uavnav("simulate --policy planner --json " + small, true);
  const double planner_mean =
      nlohmann::json::parse(planner.output)["metrics"]["cumulative_reward"]["mean"];
  EXPECT_NEAR(j["gaps"]["planner"]["reference_cumulative_reward"]["mean"].get<double>(),
              planner_mean, 1e-12);
  EXPECT_NEAR(j["gaps"]["planner"]["cumulative_reward_gap"]["mean"].get<double>(),
              j["metrics"]["cumulative_reward"]["mean"].get<double>() - planner_mean, 1e-9);
  const auto table = run_uavnav("simulate --policy patrol --gap planner " + small, true);
  EXPECT_NE(table.output.find("gap to the planner"), std::string::npos) << table.output;
  // The paper's scenario (|U| = 3, T = 60) is beyond the oracle: exit 2, naming the limit.
  const auto big = run_uavnav("simulate --policy greedy --episodes 1 --gap oracle", false);
  EXPECT_EQ(big.status, 2);
  EXPECT_NE(big.output.find("scenario.num_uavs = 3"), std::string::npos) << big.output;
  const auto bad = run_uavnav("simulate --policy greedy --episodes 1 --gap planer", false);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("--gap"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace uavnav::experiments
