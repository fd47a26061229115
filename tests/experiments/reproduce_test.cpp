// `uavnav sweep` / `uavnav reproduce`: identical outputs whatever the thread count or MPI
// ranks, resumable after an interruption, and bad input refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "uavnav/core/atomic_file.hpp"
#include "uavnav/core/config_schema.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/experiments/config_io.hpp"
#include "uavnav/experiments/experiment.hpp"

namespace uavnav::experiments {
namespace {

namespace fs = std::filesystem;

struct RunResult {
  int status;
  std::string output;
};

RunResult run_command(const std::string& command) {
  RunResult r{-1, ""};
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) r.output += buffer;
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string sweep_file() { return std::string(UAVNAV_TEST_DATA_DIR) + "/data/tiny_sweep.toml"; }

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("uavnav_reproduce_test_" + name);
  fs::remove_all(dir);
  return dir;
}

std::string sweep(const fs::path& out, const std::string& extra) {
  return std::string(UAVNAV_CLI_PATH) + " sweep --config " + sweep_file() + " --out " +
         out.string() + " --no-plot " + extra;
}

// The outputs that must not depend on how the jobs were run.
void expect_same_outputs(const fs::path& a, const fs::path& b) {
  for (const char* f : {"runs.json", "csv/tiny_reward.csv", "csv/tiny_aoi.csv", "report.md",
                        "training_curves.csv"}) {
    SCOPED_TRACE(f);
    ASSERT_TRUE(fs::exists(a / f));
    ASSERT_TRUE(fs::exists(b / f));
    EXPECT_EQ(read_file((a / f).string()), read_file((b / f).string()));
  }
}

TEST(Reproduce, SameOutputsForOneAndTwoThreads) {
  const auto one = fresh_dir("j1"), two = fresh_dir("j2");
  const auto r1 = run_command(sweep(one, "--jobs 1"));
  ASSERT_EQ(r1.status, 0) << r1.output;
  const auto r2 = run_command(sweep(two, "--jobs 2"));
  ASSERT_EQ(r2.status, 0) << r2.output;
  expect_same_outputs(one, two);
  // The report gives verdicts only in the three words of the rule, and names the strongest
  // baseline at each point.
  const std::string report = read_file((one / "report.md").string());
  EXPECT_NE(report.find("strongest baseline"), std::string::npos);
  EXPECT_NE(report.find("Gap to the planner"), std::string::npos);
  EXPECT_NE(report.find("greedy vs planner"), std::string::npos);
  EXPECT_NE(report.find("Verdict: **"), std::string::npos);
  EXPECT_EQ(report.find("not supported"), std::string::npos);
  EXPECT_EQ(report.find("same direction"), std::string::npos);
  // 2 points x 4 algorithms x 2 seeds.
  int job_files = 0;
  for (const auto& e : fs::directory_iterator(one / "jobs"))
    job_files += e.path().extension() == ".json";
  EXPECT_EQ(job_files, 16);
}

TEST(Reproduce, InterruptedRunResumesToTheSameOutputs) {
  const auto full = fresh_dir("full"), resumed = fresh_dir("resumed");
  ASSERT_EQ(run_command(sweep(full, "--jobs 2")).status, 0);
  ASSERT_EQ(run_command(sweep(resumed, "--jobs 2")).status, 0);
  // Simulate a run killed part-way: half the job files gone, one truncated, no aggregates.
  int k = 0;
  for (const auto& e : fs::directory_iterator(resumed / "jobs")) {
    if (k % 2 == 0) fs::remove(e.path());
    if (k == 1) {
      const std::string text = read_file(e.path().string());
      write_file_atomic(e.path().string(), text.substr(0, text.size() / 2));
    }
    ++k;
  }
  fs::remove(resumed / "runs.json");
  fs::remove(resumed / "report.md");
  const auto r = run_command(sweep(resumed, "--jobs 2"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("already finished"), std::string::npos) << r.output;
  expect_same_outputs(full, resumed);
}

TEST(Reproduce, MpiTwoRanksGiveTheThreadedResult) {
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  const auto threaded = fresh_dir("threaded"), mpi = fresh_dir("mpi");
  ASSERT_EQ(run_command(sweep(threaded, "--jobs 2")).status, 0);
  // LeakSanitizer reports OpenMPI's own allocations; they are not ours.
  const auto r = run_command(
      "ASAN_OPTIONS=detect_leaks=0 mpirun --allow-run-as-root "
      "--oversubscribe -np 2 " +
      sweep(mpi, "--jobs 1"));
  ASSERT_EQ(r.status, 0) << r.output;
  expect_same_outputs(threaded, mpi);
  // The final line counts the jobs of every rank, not only rank 0's.
  EXPECT_NE(r.output.find("16 jobs (0 already finished, 16 run)"), std::string::npos) << r.output;
}

TEST(Reproduce, BadInputIsRefusedWithStatus2) {
  const auto out = fresh_dir("bad");
  const auto missing = run_command(std::string(UAVNAV_CLI_PATH) +
                                   " reproduce --experiments nosuch --out " + out.string());
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.output.find("nosuch"), std::string::npos) << missing.output;
  const auto bad_set = run_command(sweep(out, "--set scenario.num_points=0"));
  EXPECT_EQ(bad_set.status, 2) << bad_set.output;
  EXPECT_FALSE(fs::exists(out / "runs.json"));
}

// Writes an experiment file: the tiny sweep with `extra` appended.
std::string tiny_with(const std::string& name, const std::string& extra) {
  const fs::path path = fs::temp_directory_path() / ("uavnav_experiment_" + name + ".toml");
  write_file_atomic(path.string(), read_file(sweep_file()) + extra);
  return path.string();
}

void expect_refused(const std::string& path, const std::string& needle) {
  try {
    (void)load_experiment(path);
    ADD_FAILURE() << "expected ConfigError for " << needle;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Experiment, ClaimsAndPaperGapsNameOnlyWhatTheExperimentHas) {
  expect_refused(tiny_with("gap_algo", "\n[paper_gaps.mean_aoi]\n\"patrol@8\" = 1.0\n"),
                 "patrol@8");
  expect_refused(tiny_with("gap_value", "\n[paper_gaps.mean_aoi]\n\"greedy@9\" = 1.0\n"),
                 "greedy@9");
  expect_refused(tiny_with("gap_metric", "\n[paper_gaps.energy_j]\n\"greedy@8\" = 1.0\n"),
                 "energy_j");
  expect_refused(tiny_with("claim_kind",
                           "\n[[claim]]\nkind = \"peak\"\nmetric = \"mean_aoi\"\n"
                           "algorithm = \"greedy\"\n"),
                 "peak");
  expect_refused(tiny_with("claim_value",
                           "\n[[claim]]\nkind = \"best_at\"\nmetric = "
                           "\"mean_aoi\"\nalgorithm = \"greedy\"\naxis_value = 7\n"),
                 "axis_value = 7");
  const ExperimentSpec ok = load_experiment(sweep_file());
  ASSERT_EQ(ok.claims.size(), 1u);
  EXPECT_EQ(ok.claims[0].kind, "increasing");
  EXPECT_EQ(ok.paper_gaps.at("cumulative_reward").at("greedy@8"), 5.0);
}

// Seeds are base + index (the seed of `uavnav train --seed`); a baseline's job does not
// depend on the [agent] section, so Table II's gammas share one greedy job per seed.
TEST(Experiment, SeedsAreConsecutiveAndBaselineJobsIgnoreTheAgent) {
  const auto specs =
      load_experiments(std::string(UAVNAV_TEST_DATA_DIR) + "/../configs/experiments");
  for (const auto& s : specs) {
    if (s.name != "table2") continue;
    const auto jobs = experiment_jobs(s, /*quick=*/true, 1001, 3, {});
    std::set<std::string> greedy_keys, agent_keys;
    for (const auto& j : jobs) {
      EXPECT_EQ(j.seed, 1001u + static_cast<std::uint64_t>(j.seed_index));
      if (j.algorithm == "greedy") greedy_keys.insert(j.key);
      if (j.algorithm == "dqn-replay") agent_keys.insert(j.key);
    }
    EXPECT_EQ(greedy_keys.size(), 3u);                   // one per seed
    EXPECT_EQ(agent_keys.size(), 3u * s.values.size());  // one per seed and gamma
  }
}

// An agent taught by the planner (demo_episodes) reads [planner]: its key follows it then, and
// only then.
TEST(Experiment, AnAgentsKeyCoversThePlannerOnlyWhenItTeaches) {
  const auto specs =
      load_experiments(std::string(UAVNAV_TEST_DATA_DIR) + "/../configs/experiments");
  const auto uavnav_key = [&](const std::vector<std::string>& overrides) {
    for (const auto& j : experiment_jobs(specs.front(), true, 1001, 1, overrides))
      if (j.algorithm == "uavnav") return j.key;
    return std::string();
  };
  const std::string alone = "agent_uavnav.demo_episodes=0", taught = "agent_uavnav.demo_episodes=5";
  ASSERT_FALSE(uavnav_key({alone}).empty());
  EXPECT_EQ(uavnav_key({alone}), uavnav_key({alone, "planner.candidates=8"}));
  EXPECT_NE(uavnav_key({taught}), uavnav_key({taught, "planner.candidates=8"}));
  EXPECT_NE(uavnav_key({alone}), uavnav_key({taught}));
}

// --quick, a smoke test, trains the uavnav agent on the quick budget, and its demonstrations
// keep their share of its own budget instead of taking the whole run.
TEST(Experiment, QuickRunsScaleTheDemonstrations) {
  const auto specs =
      load_experiments(std::string(UAVNAV_TEST_DATA_DIR) + "/../configs/experiments");
  const ExperimentSpec& spec = specs.front();
  const AgentConfig defaults = uavnav_agent_defaults();
  for (const bool quick : {true, false}) {
    for (const auto& j : experiment_jobs(spec, quick, 1001, 1, {})) {
      if (j.algorithm != "uavnav") continue;
      const int share = static_cast<int>(static_cast<std::int64_t>(defaults.demo_episodes) *
                                         spec.quick.train_episodes / defaults.train_episodes);
      EXPECT_EQ(j.config.agent_uavnav.demo_episodes,
                quick ? std::max(1, share) : defaults.demo_episodes);
      EXPECT_EQ(j.train_episodes, quick ? spec.quick.train_episodes : defaults.train_episodes);
    }
  }
}

// reproduce/sweep --base-config: every point starts from the defaults with the file read over
// them, below the experiment's own settings (the axis value here) and --set, so the jobs equal
// those of the same keys given as --set, key for key.
TEST(Experiment, BaseConfigIsReadBelowTheAxisAndTheOverrides) {
  const auto specs =
      load_experiments(std::string(UAVNAV_TEST_DATA_DIR) + "/../configs/experiments");
  const ExperimentSpec& spec = specs.front();
  ASSERT_EQ(spec.axis, "scenario.num_points");
  const fs::path file = fs::temp_directory_path() / "uavnav_base_config_test.toml";
  write_file_atomic(file.string(),
                    "[agent_uavnav]\nhidden_units = 128\ndemo_candidates = 0\n"
                    "[scenario]\nnum_points = 7\n[agent]\ngamma = 0.5\n");
  Config base;  // as reproduce() reads it
  uavnav_config_schema().merge_file(base, file.string());
  fs::remove(file);
  const auto from_file = experiment_jobs(spec, true, 1001, 1, {"agent.gamma=0.9"}, base);
  const auto from_sets = experiment_jobs(
      spec, true, 1001, 1,
      {"agent_uavnav.hidden_units=128", "agent_uavnav.demo_candidates=0", "agent.gamma=0.9"});
  const auto without = experiment_jobs(spec, true, 1001, 1, {"agent.gamma=0.9"});
  ASSERT_EQ(from_file.size(), from_sets.size());
  ASSERT_EQ(from_file.size(), without.size());
  int uavnav_jobs = 0;
  for (std::size_t k = 0; k < from_file.size(); ++k) {
    SCOPED_TRACE(from_file[k].description);
    EXPECT_EQ(from_file[k].key, from_sets[k].key);
    EXPECT_TRUE(from_file[k].config == from_sets[k].config);
    EXPECT_NE(from_file[k].config.scenario.num_points, 7);  // the axis value wins
    EXPECT_EQ(from_file[k].config.agent.gamma, 0.9);        // and --set
    EXPECT_EQ(from_file[k].config.agent_uavnav.hidden_units, 128);
    if (from_file[k].algorithm == "uavnav") {
      ++uavnav_jobs;
      EXPECT_NE(from_file[k].key, without[k].key);
    }
  }
  EXPECT_GT(uavnav_jobs, 0);
}

// The command: a sweep with --base-config gives the outputs of the same key as --set, and the
// file's key that the experiment's [overrides] also sets (num_devices) loses to it.
TEST(Reproduce, BaseConfigRunEqualsTheSameKeyAsSet) {
  const fs::path file = fs::temp_directory_path() / "uavnav_base_config_sweep.toml";
  write_file_atomic(file.string(), "[mdp]\nalpha1 = 2.0\n[scenario]\nnum_devices = 50\n");
  const fs::path with_file = fresh_dir("base_config_file"), with_set = fresh_dir("base_config_set");
  const RunResult a = run_command(sweep(with_file, "--jobs 2 --base-config " + file.string()));
  const RunResult b = run_command(sweep(with_set, "--jobs 2 --set mdp.alpha1=2"));
  fs::remove(file);
  ASSERT_EQ(a.status, 0) << a.output;
  ASSERT_EQ(b.status, 0) << b.output;
  expect_same_outputs(with_file, with_set);
}

// A bad --base-config ends the command with status 2 before the output directory is made.
TEST(Reproduce, BadBaseConfigIsAUsageErrorAndWritesNothing) {
  const fs::path out = fresh_dir("bad_base_config");
  const RunResult r = run_command(sweep(out, "--base-config /nonexistent/uavnav_base.toml"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/uavnav_base.toml"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// The tiny sweep with its algorithms replaced by `algorithms` (a TOML array's inside).
std::string tiny_algorithms(const std::string& name, const std::string& algorithms) {
  std::string text = read_file(sweep_file());
  const std::string line =
      "algorithms = [\"greedy\", \"random-safe\", \"dqn-replay\", \"planner\"]";
  const std::size_t at = text.find(line);
  if (at == std::string::npos) throw std::logic_error("tiny_sweep.toml: algorithms line moved");
  text.replace(at, line.size(), "algorithms = [" + algorithms + "]");
  const fs::path path = fs::temp_directory_path() / ("uavnav_experiment_" + name + ".toml");
  write_file_atomic(path.string(), text);
  return path.string();
}

// uavnav+searchK names its K exactly (1..4096, no leading zero); its job trains the uavnav
// agent on that agent's budget and reads [planner] for the search, so its key follows it.
TEST(Experiment, SearchAlgorithmsNameTheirCandidates) {
  EXPECT_EQ(search_candidates_of("uavnav+search4"), 4);
  EXPECT_EQ(search_candidates_of("uavnav+search4096"), 4096);
  for (const char* bad :
       {"uavnav", "uavnav+search", "uavnav+search0", "uavnav+search04", "uavnav+search4097",
        "uavnav+search-1", "uavnav+search2x", "dqn+search2", "uavnav+search99999"}) {
    EXPECT_EQ(search_candidates_of(bad), 0) << bad;
  }
  EXPECT_EQ(trained_algorithm("uavnav+search2"), "uavnav");
  EXPECT_EQ(trained_algorithm("dqn"), "dqn");
  EXPECT_TRUE(is_learning_algorithm("uavnav+search2"));
  expect_refused(tiny_algorithms("search0", "\"greedy\", \"dqn-replay\", \"uavnav+search0\""),
                 "uavnav+searchK");
  const ExperimentSpec spec = load_experiment(
      tiny_algorithms("search2", "\"greedy\", \"dqn-replay\", \"uavnav\", \"uavnav+search2\""));
  const auto key = [&](const std::string& algorithm, const std::vector<std::string>& sets) {
    for (const auto& j : experiment_jobs(spec, false, 1001, 1, sets)) {
      if (j.algorithm == algorithm) {
        EXPECT_EQ(j.train_episodes, j.config.agent_uavnav.train_episodes);
        return j.key;
      }
    }
    ADD_FAILURE() << "no job of " << algorithm;
    return std::string();
  };
  const std::vector<std::string> alone = {"agent_uavnav.demo_episodes=0"};
  EXPECT_NE(key("uavnav+search2", alone), key("uavnav", alone));
  EXPECT_NE(key("uavnav+search2", alone),
            key("uavnav+search2", {alone[0], "planner.depth_slots=5"}));
  EXPECT_EQ(key("uavnav", alone), key("uavnav", {alone[0], "planner.depth_slots=5"}));
}

// A sweep's uavnav+searchK row: with K = 1 exactly the uavnav row's metrics (the same training,
// the agent alone), with K = 3 never a lower return.
TEST(Reproduce, SearchRowsAreTheAgentSearchingAtTestTime) {
  const fs::path out = fresh_dir("search_rows");
  const std::string file = tiny_algorithms(
      "search_rows",
      "\"greedy\", \"dqn-replay\", \"uavnav\", \"uavnav+search1\", \"uavnav+search3\"");
  const RunResult r = run_command(
      std::string(UAVNAV_CLI_PATH) + " sweep --config " + file + " --out " + out.string() +
      " --no-plot --jobs 2 --set agent_uavnav.train_episodes=3 --set agent_uavnav.demo_episodes=1"
      " --set agent_uavnav.learn_start_steps=20");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto runs = nlohmann::json::parse(read_file((out / "runs.json").string()));
  std::map<std::string, std::map<std::string, nlohmann::json>> by_point;  // point+seed -> algo
  for (const auto& job : runs) {
    const std::string d = job["description"];
    const std::string algorithm = job["algorithm"];
    if (algorithm.rfind("uavnav", 0) != 0) continue;
    const std::string point = d.substr(0, d.find(" uavnav")) + " " + job["seed"].dump();
    by_point[point][algorithm] = job["metrics"];
  }
  ASSERT_EQ(by_point.size(), 4u);  // two sizes, two seeds
  int better = 0;
  for (const auto& [point, algos] : by_point) {
    SCOPED_TRACE(point);
    ASSERT_EQ(algos.size(), 3u);
    EXPECT_EQ(algos.at("uavnav+search1"), algos.at("uavnav"));
    const double alone = algos.at("uavnav")["cumulative_reward"];
    const double searched = algos.at("uavnav+search3")["cumulative_reward"];
    EXPECT_GE(searched, alone - 1e-9);
    better += searched > alone + 1e-9;
  }
  EXPECT_GT(better, 0);
}

TEST(Reproduce, ShippedExperimentFilesLoad) {
  const auto specs =
      load_experiments(std::string(UAVNAV_TEST_DATA_DIR) + "/../configs/experiments");
  ASSERT_EQ(specs.size(), 4u);
  const auto jobs = expand_jobs(specs, /*quick=*/true, 1, 0, {});
  // Shared points deduplicate: the |P| = 14 point of fig3-7 equals fig8's threshold 0.7 and
  // table2's gamma 0.7, so the total is below the sum of the experiments' jobs.
  std::size_t sum = 0;
  for (const auto& s : specs) sum += experiment_jobs(s, true, 1, 0, {}).size();
  EXPECT_LT(jobs.size(), sum);
  for (const auto& s : specs) {
    if (s.name == "table2") {
      EXPECT_EQ(s.values.size(), 6u);
      EXPECT_EQ(s.paper_values.at("mean_ee_normalised").at("dqn").size(), 6u);
    }
  }
}

}  // namespace
}  // namespace uavnav::experiments
