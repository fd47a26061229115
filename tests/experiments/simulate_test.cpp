#include "uavnav/experiments/simulate.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "uavnav/core/config.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/stats.hpp"
#include "uavnav/env/baselines.hpp"
#include "uavnav/env/uav_env.hpp"

namespace uavnav::experiments {
namespace {

struct CliResult {
  int exit_status = -1;
  std::string out;
};

// Runs the uavnav command with `args`; stdout is captured, stderr discarded.
CliResult run_cli(const std::string& args) {
  const std::string command = std::string(UAVNAV_CLI_PATH) + " " + args + " 2>/dev/null";
  CliResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

bool same_metrics(const env::EpisodeMetrics& a, const env::EpisodeMetrics& b) {
  for (const env::MetricInfo& info : env::metric_infos()) {
    if (a.*(info.member) != b.*(info.member)) return false;
  }
  return true;
}

TEST(RunEpisodes, IsDeterministicAndDependsOnTheSeed) {
  Config config;
  config.scenario.num_points = 8;
  const env::UavGame game(config, 3);
  env::RandomSafePolicy policy(game);
  const auto a = run_episodes(game, policy, 4, 77);
  const auto b = run_episodes(game, policy, 4, 77);
  const auto c = run_episodes(game, policy, 4, 78);
  ASSERT_EQ(a.size(), 4u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_TRUE(same_metrics(a[k], b[k])) << k;
    EXPECT_EQ(a[k].slots, static_cast<double>(game.horizon_slots()));
  }
  bool any_difference = false;
  for (std::size_t k = 0; k < a.size(); ++k) any_difference |= !same_metrics(a[k], c[k]);
  EXPECT_TRUE(any_difference);
  // Episodes of one run differ from each other (each has its own seed).
  EXPECT_FALSE(same_metrics(a[0], a[1]));
}

TEST(RunEpisodes, ThreadsGiveTheSameEpisodesForEveryPolicy) {
  // Each worker has its own policy; episode k is the same whichever thread plays it, for every
  // baseline (their streams reseed per episode) and the planner (its plan is per episode).
  Config config;
  config.scenario.num_points = 7;
  config.scenario.horizon_slots = 15;
  const env::UavGame game(config, 4);
  std::vector<std::string> names = env::baseline_policy_names();
  names.push_back("planner");
  for (const std::string& name : names) {
    const PolicyFactory make = [&] { return make_policy(name, game); };
    const auto one = run_episodes(game, make, 5, 21, Stream::kTestEpisode, 1);
    const auto three = run_episodes(game, make, 5, 21, Stream::kTestEpisode, 3);
    const auto policy = make();
    const auto sequential = run_episodes(game, *policy, 5, 21, Stream::kTestEpisode);
    ASSERT_EQ(three.size(), 5u);
    for (std::size_t k = 0; k < three.size(); ++k) {
      EXPECT_TRUE(same_metrics(one[k], three[k])) << name << " episode " << k;
      EXPECT_TRUE(same_metrics(sequential[k], three[k])) << name << " episode " << k;
    }
  }
  // A worker's exception reaches the caller.
  const PolicyFactory failing = []() -> std::unique_ptr<env::Policy> {
    throw ConfigError("no policy");
  };
  EXPECT_THROW(run_episodes(game, failing, 4, 21, Stream::kTestEpisode, 2), ConfigError);
  EXPECT_THROW(simulate(config, "greedy", 2, 4, {}, -1), ConfigError);
}

TEST(Summarise, GivesMeanAndCiOfEveryMetricInOrder) {
  std::vector<env::EpisodeMetrics> episodes(3);
  episodes[0].cumulative_reward = 1.0;
  episodes[1].cumulative_reward = 2.0;
  episodes[2].cumulative_reward = 6.0;
  episodes[0].energy_j = 10.0;
  episodes[1].energy_j = 10.0;
  episodes[2].energy_j = 10.0;
  const auto summary = summarise(episodes);
  const auto& infos = env::metric_infos();
  ASSERT_EQ(summary.size(), infos.size());
  for (std::size_t k = 0; k < infos.size(); ++k) {
    EXPECT_EQ(summary[k].name, infos[k].name);
    EXPECT_EQ(summary[k].value.n, 3);
  }
  const std::vector<double> rewards = {1.0, 2.0, 6.0};
  const MeanCi expected = mean_ci95(rewards);
  EXPECT_DOUBLE_EQ(summary[0].value.mean, 3.0);
  EXPECT_DOUBLE_EQ(summary[0].value.ci95_half_width, expected.ci95_half_width);
  for (const auto& m : summary) {
    if (m.name == "energy_j") {
      EXPECT_DOUBLE_EQ(m.value.mean, 10.0);
      EXPECT_DOUBLE_EQ(m.value.ci95_half_width, 0.0);
    }
  }
}

TEST(Simulate, RunsEveryPolicyForEveryPointCount) {
  for (int points = 6; points <= 14; ++points) {
    Config config;
    config.scenario.num_points = points;
    for (const std::string& policy : env::baseline_policy_names()) {
      const SimulateReport report = simulate(config, policy, 2, 100 + points);
      EXPECT_EQ(report.num_points, points);
      ASSERT_EQ(report.metrics.size(), env::metric_infos().size());
      for (const auto& m : report.metrics) {
        EXPECT_TRUE(std::isfinite(m.value.mean)) << policy << " " << points << " " << m.name;
        if (m.name == "slots") {  // fewer when every battery empties
          EXPECT_GE(m.value.mean, 1.0);
          EXPECT_LE(m.value.mean, config.scenario.horizon_slots);
        }
        if (policy == "stay" && m.name == "slots") {
          EXPECT_EQ(m.value.mean, config.scenario.horizon_slots);  // loitering lasts
        }
      }
    }
  }
}

TEST(Simulate, UnknownPolicyIsAConfigError) {
  Config config;
  config.scenario.num_points = 6;
  EXPECT_THROW(simulate(config, "oracle", 1, 1), ConfigError);
}

TEST(SimulateCli, JsonIsByteIdenticalForOneSeedAndDiffersForAnother) {
  const std::string args = "simulate --policy greedy --points 7 --episodes 3 --json --seed ";
  const CliResult a = run_cli(args + "5");
  const CliResult b = run_cli(args + "5");
  const CliResult c = run_cli(args + "6");
  const CliResult threaded = run_cli(args + "5 --threads 2");
  EXPECT_EQ(threaded.out, a.out);  // the report does not depend on the threads
  ASSERT_EQ(a.exit_status, 0);
  ASSERT_EQ(c.exit_status, 0);
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out, c.out);
  const nlohmann::json j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j["policy"], "greedy");
  EXPECT_EQ(j["num_points"], 7);
  EXPECT_EQ(j["episodes"], 3);
  for (const env::MetricInfo& info : env::metric_infos()) {
    ASSERT_TRUE(j["metrics"].contains(info.name)) << info.name;
    EXPECT_EQ(j["metrics"][info.name]["n"], 3);
  }
}

TEST(SimulateCli, TableNamesEveryMetric) {
  const CliResult r = run_cli("simulate --policy stay --points 6 --episodes 2 --seed 1");
  ASSERT_EQ(r.exit_status, 0);
  for (const env::MetricInfo& info : env::metric_infos()) {
    EXPECT_NE(r.out.find(info.name), std::string::npos) << info.name;
  }
}

TEST(SimulateCli, SetOverridesTheConfig) {
  const CliResult r = run_cli(
      "simulate --policy stay --points 6 --episodes 2 --seed 1 --json "
      "--set scenario.horizon_slots=10");
  ASSERT_EQ(r.exit_status, 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["horizon_slots"], 10);
  EXPECT_EQ(j["metrics"]["slots"]["mean"], 10.0);
}

// The greedy of `simulate` is the fair one by default; --set selects the old tie rule, and
// the two differ (the old rule idles when rewards tie).
TEST(SimulateCli, GreedyTieRuleIsAConfigKey) {
  const std::string args = "simulate --policy greedy --points 10 --episodes 3 --seed 1 --json";
  const CliResult fair = run_cli(args);
  const CliResult explicit_ee = run_cli(args + " --set baseline.greedy_tie_break=ee");
  const CliResult first = run_cli(args + " --set baseline.greedy_tie_break=first");
  ASSERT_EQ(fair.exit_status, 0);
  ASSERT_EQ(first.exit_status, 0);
  EXPECT_EQ(fair.out, explicit_ee.out);
  EXPECT_NE(fair.out, first.out);
  EXPECT_EQ(run_cli(args + " --set baseline.greedy_tie_break=best").exit_status, 2);
}

// scenario.graph_seed fixes the graph apart from the run seed: the same graph, other test
// episodes.
TEST(Simulate, GraphSeedSetsTheGraphApartFromTheTestEpisodes) {
  Config config;
  config.scenario.num_points = 10;
  config.scenario.graph_seed = 5;
  const env::UavGame pinned(config, 7);
  Config plain_config;
  plain_config.scenario.num_points = 10;
  const env::UavGame of_seed_5(plain_config, 5), of_seed_7(plain_config, 7);
  const auto coordinates = [](const env::UavGame& g) {
    std::vector<double> xy;
    for (const auto& p : g.graph().points) {
      xy.push_back(p.x_m);
      xy.push_back(p.y_m);
    }
    return xy;
  };
  EXPECT_EQ(coordinates(pinned), coordinates(of_seed_5));
  EXPECT_NE(coordinates(pinned), coordinates(of_seed_7));
  const SimulateReport a = simulate(config, "greedy", 3, 7);
  const SimulateReport b = simulate(plain_config, "greedy", 3, 5);
  EXPECT_NE(a.metrics.front().value.mean, b.metrics.front().value.mean);  // other episodes
}

TEST(SimulateCli, BadArgumentsExitWithStatus2) {
  EXPECT_EQ(run_cli("simulate --policy oracle --episodes 1").exit_status, 2);
  EXPECT_EQ(run_cli("simulate --episodes 1").exit_status, 2);  // --policy is required
  EXPECT_EQ(run_cli("simulate --policy stay --episodes 0").exit_status, 2);
  EXPECT_EQ(run_cli("simulate --policy stay --set scenario.nonsense=1").exit_status, 2);
  EXPECT_EQ(run_cli("simulate --policy stay --episodes 1 --threads -1").exit_status, 2);
  EXPECT_EQ(run_cli("train --algo uavnav --out /tmp/uavnav_sim_bad --threads x").exit_status, 2);
  EXPECT_EQ(run_cli("evaluate --model /nonexistent --threads 5000").exit_status, 2);
}

}  // namespace
}  // namespace uavnav::experiments
