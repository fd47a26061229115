// Regression tests of docs/reliability.md's second pass (promises 14-21): one per class of
// failure that a second adversarial pass found (names that collide, threads that cannot
// start, keys ignored in silence, two runs mixed in one directory, exit statuses, late
// errors, training rules applied to simulate, budgets that run for days, minor). Each runs
// the built command the way a user would. The Python classes are in python/tests.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_run.hpp"
#include "uavnav/core/atomic_file.hpp"

namespace uavnav {
namespace {

namespace fs = std::filesystem;

using uavnav::cli_test::CliRun;
using uavnav::cli_test::shell_quote;

CliRun run(const std::string& args) { return uavnav::cli_test::run_uavnav(args); }

// `uavnav ARGS` after a shell prefix (a cd, a ulimit), killed after `timeout_s` (60 s, as
// run_uavnav).
CliRun run_after(const std::string& prefix, const std::string& args, int timeout_s = 60) {
  return uavnav::cli_test::run_command(prefix + " timeout -s KILL " + std::to_string(timeout_s) +
                                       " " + std::string(UAVNAV_CLI_PATH) + " " + args + " 2>&1");
}

fs::path fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("uavnav_hardening2_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

constexpr bool kSanitized =
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
    true;  // the sanitizers reserve terabytes of address space: a ulimit -v kills them
#else
    false;
#endif

// 14. A built-in policy name and a directory of the same name never mix in silence.
TEST(Hardening, BuiltinNamesAndModelPathsDoNotShareANamespace) {
  const fs::path dir = fresh("names");
  const std::string cd = "cd " + shell_quote(dir.string()) + " &&";
  ASSERT_EQ(run_after(cd, "train --points 6 --episodes 2 --quiet --out planner").status, 0);
  fs::create_directories(dir / "greedy");  // an empty directory named like a baseline
  for (const std::string policy : {"planner", "greedy"}) {
    const CliRun r = run_after(cd, "simulate --policy " + policy + " --points 6 --episodes 1");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_TRUE(contains(r.output, "both a built-in policy and a path")) << r.output;
    EXPECT_TRUE(contains(r.output, "'./" + policy + "'")) << r.output;
  }
  // The model is still reachable as a path; --gap takes the built-in whatever is on disk.
  const CliRun model = run_after(cd, "simulate --policy ./planner --points 6 --episodes 1");
  EXPECT_EQ(model.status, 0) << model.output;
  const CliRun gap = run_after(
      cd, "simulate --policy stay --gap planner --points 6 --episodes 2 --json --threads 1");
  const CliRun plain =
      run("simulate --policy stay --gap planner --points 6 --episodes 2 --json "
          "--threads 1");
  ASSERT_EQ(gap.status, 0) << gap.output;
  EXPECT_EQ(gap.output, plain.output);
}

// 15. Threads that the system refuses to start: the run goes on with those it got.
TEST(Hardening, ThreadsThatCannotStartAreSkipped) {
  if (kSanitized) GTEST_SKIP() << "a ulimit -v kills the sanitizers' shadow memory";
  const std::string limit = "ulimit -v 1000000;";  // ~1 GB: a few dozen 8 MiB thread stacks
  const CliRun plain =
      run("simulate --policy greedy --points 6 --episodes 300 --json "
          "--threads 1");
  const CliRun many = run_after(limit,
                                "simulate --policy greedy --points 6 --episodes 300 "
                                "--json --threads 4096");
  ASSERT_EQ(many.status, 0) << many.output.substr(0, 400);
  EXPECT_TRUE(contains(many.output, "going on with those")) << many.output.substr(0, 400);
  EXPECT_NE(many.output.find(plain.output), std::string::npos);  // the same numbers
}

// 16. A key of the agent section the algorithm does not read is refused, not ignored.
TEST(Hardening, TrainRefusesTheAgentSectionItDoesNotRead) {
  const fs::path dir = fresh("sections");
  const CliRun uavnav = run("train --algo uavnav --points 6 --episodes 2 --quiet --out " +
                            (dir / "a").string() + " --set agent.gamma=0.1");
  EXPECT_EQ(uavnav.status, 2) << uavnav.output;
  EXPECT_TRUE(contains(uavnav.output, "agent.gamma = 0.1: --algo uavnav reads [agent_uavnav]"))
      << uavnav.output;
  const CliRun dqn = run("train --algo dqn --points 6 --episodes 2 --quiet --out " +
                         (dir / "b").string() + " --set agent_uavnav.hidden_units=7");
  EXPECT_EQ(dqn.status, 2) << dqn.output;
  EXPECT_TRUE(contains(dqn.output, "reads [agent], not [agent_uavnav]")) << dqn.output;
  // A full config file carries both sections at their defaults: accepted.
  const CliRun config = run("config");
  write_file_atomic((dir / "full.toml").string(), config.output);
  EXPECT_EQ(run("train --algo uavnav --points 6 --episodes 1 --quiet --config " +
                (dir / "full.toml").string() + " --set agent_uavnav.demo_episodes=0 --out " +
                (dir / "c").string())
                .status,
            0);
}

// 17. A directory that holds a run is never mixed with a second one.
TEST(Hardening, TrainNeverMixesTwoRunsInOneDirectory) {
  const fs::path dir = fresh("mix");
  const std::string out = (dir / "m").string();
  ASSERT_EQ(run("train --points 6 --episodes 2 --quiet --out " + out).status, 0);
  const std::string first_model = read_file(out + "/model.uavnav");
  const CliRun again = run("train --points 6 --episodes 3 --seed 2 --quiet --out " + out);
  EXPECT_EQ(again.status, 2) << again.output;
  EXPECT_TRUE(contains(again.output, "holds a finished model")) << again.output;
  EXPECT_EQ(read_file(out + "/model.uavnav"), first_model);  // untouched
  // A replacing run that fails at its first write (no disk space left): the old run's
  // files went first, so the directory holds neither run's model, never a mixture.
  if (!kSanitized) {
    const CliRun failed = run_after("ulimit -f 0; trap '' XFSZ;",
                                    "train --points 6 --episodes 3 --seed 2 --quiet "
                                    "--overwrite --out " +
                                        out);
    EXPECT_EQ(failed.status, 1) << failed.output;
    for (const char* name : {"model.uavnav", "config.toml", "timing.json", "training.csv"})
      EXPECT_FALSE(fs::exists(out + "/" + name)) << name;
  }
  const CliRun overwrite =
      run("train --points 6 --episodes 3 --seed 2 --quiet --overwrite --out " + out);
  EXPECT_EQ(overwrite.status, 0) << overwrite.output;
  EXPECT_NE(read_file(out + "/model.uavnav"), first_model);
  EXPECT_TRUE(contains(read_file(out + "/config.toml"), "num_points = 6"));
  // An unfinished run (a checkpoint, no model) is refused too unless --resume or --overwrite.
  fs::remove(out + "/model.uavnav");
  const CliRun unfinished = run("train --points 6 --episodes 3 --seed 2 --quiet --out " + out);
  EXPECT_EQ(unfinished.status, 2) << unfinished.output;
  EXPECT_TRUE(contains(unfinished.output, "unfinished run")) << unfinished.output;
  EXPECT_EQ(run("train --points 6 --episodes 3 --seed 2 --quiet --resume --out " + out).status, 0);
}

// 18. A write the disk refuses, and failed jobs, exit 1 (not an input error).
TEST(Hardening, WritesTheDiskRefusesExitOne) {
  if (kSanitized) GTEST_SKIP() << "file-size limits and the sanitizers' logs do not mix";
  const fs::path dir = fresh("fsize");
  // 16 blocks of 512 or 1024 bytes: the config fits, the model does not; SIGXFSZ ignored so
  // that write() fails with EFBIG as on a full disk.
  const CliRun r = run_after("ulimit -f 16; trap '' XFSZ;",
                             "train --points 6 --episodes 2 --quiet --out " + (dir / "m").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "uavnav: error: cannot write")) << r.output;
  EXPECT_FALSE(contains(r.output, "input error")) << r.output;
  EXPECT_FALSE(fs::exists(dir / "m" / "model.uavnav"));
}

// 19. Every job's feasibility before the first job; the plan's size names its cause.
TEST(Hardening, SweepsCheckEveryJobBeforeTheFirst) {
  const fs::path dir = fresh("feasible");
  std::string text = read_file(std::string(UAVNAV_TEST_DATA_DIR) + "/data/tiny_sweep.toml");
  text.replace(text.find("\"planner\"]"), std::string("\"planner\"]").size(),
               "\"planner\", \"oracle\"]");
  write_file_atomic((dir / "oracle.toml").string(), text);
  const CliRun oracle = run("sweep --no-plot --config " + (dir / "oracle.toml").string() +
                            " --out " + (dir / "o").string());
  EXPECT_EQ(oracle.status, 2) << oracle.output;
  EXPECT_TRUE(contains(oracle.output, "oracle: scenario.num_uavs = 3")) << oracle.output;
  EXPECT_TRUE(contains(oracle.output, "nothing was run")) << oracle.output;
  EXPECT_FALSE(fs::exists(dir / "o" / "jobs") && !fs::is_empty(dir / "o" / "jobs"));
  std::string big = read_file(std::string(UAVNAV_TEST_DATA_DIR) + "/data/tiny_sweep.toml");
  big.replace(big.find("seeds = 2"), 9, "seeds = 100000");
  write_file_atomic((dir / "big.toml").string(), big);
  const CliRun plan = run("sweep --no-plot --config " + (dir / "big.toml").string() + " --out " +
                          (dir / "b").string());
  EXPECT_EQ(plan.status, 2) << plan.output;
  EXPECT_TRUE(contains(plan.output, "[budget] seeds = 100000")) << plan.output;
  EXPECT_FALSE(contains(plan.output, "--seeds 0")) << plan.output;
}

// 20. A training rule does not refuse simulate; work that cannot finish is refused, and
// long work is announced, before it starts.
TEST(Hardening, TrainingRulesAndBudgetsApplyWhereTheyBelong) {
  const CliRun simulate =
      run("simulate --policy greedy --points 6 --episodes 1 --set "
          "scenario.horizon_slots=600");
  EXPECT_EQ(simulate.status, 0) << simulate.output;
  const fs::path dir = fresh("budgets");
  const CliRun train =
      run("train --algo uavnav --points 6 --episodes 1 --quiet --set "
          "scenario.horizon_slots=600 --out " +
          (dir / "t").string());
  EXPECT_EQ(train.status, 2) << train.output;
  EXPECT_TRUE(contains(train.output, "agent_uavnav.demo_episodes")) << train.output;
  const CliRun endless =
      run("simulate --policy planner --points 6 --episodes 1 --set scenario.horizon_slots=100000 "
          "--set propulsion.battery_j=1e12 --set planner.candidates=0");
  EXPECT_EQ(endless.status, 2) << endless.output;
  EXPECT_TRUE(contains(endless.output, "an episode would take up to")) << endless.output;
  EXPECT_TRUE(contains(endless.output, "planner.candidates")) << endless.output;
  // MCTS with a million iterations a decision: hours per episode, announced before the
  // first slot (the test stops the run after 2 s).
  const CliRun mcts = run_after("",
                                "simulate --policy planner --points 6 --episodes 1 --threads 1 "
                                "--set planner.method=mcts --set planner.mcts_iterations=1000000",
                                2);
  EXPECT_TRUE(contains(mcts.output, "uavnav: estimated work: up to")) << mcts.output;
}

// 21. Minor: strict counts, duplicate algorithms, dangling links, duplicate TOML keys.
TEST(Hardening, MinorPromisesSecondPass) {
  const fs::path dir = fresh("minor2");
  const std::string model = (dir / "m").string();
  ASSERT_EQ(run("train --points 6 --episodes 2 --quiet --out " + model).status, 0);
  for (const std::string bad : {"''", "0x10", "+3", "' 3'"}) {
    const CliRun r = run("evaluate --model " + model + " --episodes 1 --search-candidates " + bad);
    EXPECT_EQ(r.status, 2) << bad << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, "decimal digits only")) << r.output;
  }
  std::string text = read_file(std::string(UAVNAV_TEST_DATA_DIR) + "/data/tiny_sweep.toml");
  text.replace(text.find("\"planner\"]"), std::string("\"planner\"]").size(),
               "\"planner\", \"greedy\"]");
  write_file_atomic((dir / "dup.toml").string(), text);
  const CliRun dup = run("sweep --no-plot --config " + (dir / "dup.toml").string() + " --out " +
                         (dir / "d").string());
  EXPECT_EQ(dup.status, 2) << dup.output;
  EXPECT_TRUE(contains(dup.output, "algorithm 'greedy' is listed twice")) << dup.output;
  fs::create_symlink("/nonexistent/uavnav_target", dir / "dangling");
  const CliRun link =
      run("train --points 6 --episodes 1 --quiet --out " + (dir / "dangling").string());
  EXPECT_EQ(link.status, 2) << link.output;
  EXPECT_TRUE(contains(link.output, "symbolic link")) << link.output;
  EXPECT_FALSE(contains(link.output, "File exists")) << link.output;
  write_file_atomic((dir / "keys.toml").string(), "[agent]\n\"gagamma\" = 1\n\"gagamma\" = 2\n");
  const CliRun keys = run("config --config " + (dir / "keys.toml").string());
  EXPECT_EQ(keys.status, 2) << keys.output;
  EXPECT_TRUE(contains(keys.output, "malformed TOML: the key \"gagamma\" is defined twice"))
      << keys.output;
}

}  // namespace
}  // namespace uavnav
