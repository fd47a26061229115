// Regression tests of docs/reliability.md: one per class of failure that an adversarial pass
// over the command found (injection, traversal, nesting, unbounded reads, huge values, output
// errors, diverged training, trusted job files, metadata, concurrent runs, late errors,
// silent acceptance, minor). Each runs the built command the way a user would.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.hpp"
#include "uavnav/core/atomic_file.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/rl/model_file.hpp"
#include "uavnav/rl/network.hpp"

namespace uavnav {
namespace {

namespace fs = std::filesystem;

using uavnav::cli_test::CliRun;

CliRun run(const std::string& args) { return uavnav::cli_test::run_uavnav(args); }

fs::path fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("uavnav_hardening_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string tiny_sweep() { return std::string(UAVNAV_TEST_DATA_DIR) + "/data/tiny_sweep.toml"; }

std::string sh(const std::string& text) { return uavnav::cli_test::shell_quote(text); }

bool have_matplotlib() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0 ||
         std::system("python3 -c 'import matplotlib' >/dev/null 2>&1") == 0;
}

// 1. The plotting script gets --out as one argument: no shell reads it.
TEST(Hardening, OutPathIsNeverShellSyntax) {
  const fs::path base = fresh("injection");
  const fs::path marker = base / "INJECTED";
  const fs::path out = base / ("Bob's run'; touch " + marker.string() + "; echo '");
  const CliRun r = run("sweep --config " + tiny_sweep() + " --out " + sh(out.string()));
  EXPECT_FALSE(fs::exists(marker)) << r.output;
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "report.md"));
  if (have_matplotlib()) {
    EXPECT_TRUE(fs::exists(out / "figures" / "tiny_reward.png")) << r.output;
  }
}

// 2. Names from experiment files become file names: one plain component only.
TEST(Hardening, ExperimentNamesCannotLeaveTheOutputDirectory) {
  const fs::path base = fresh("traversal");
  for (const std::string& bad :
       {std::string("figures = [\"../../../x\", \"y\"]"),
        std::string("figures = [\"/tmp/x\", \"y\"]"), std::string("figures = [\"..\", \"y\"]")}) {
    std::string text = read_file(tiny_sweep());
    text.replace(text.find("figures = [\"tiny_reward\", \"tiny_aoi\"]"),
                 std::string("figures = [\"tiny_reward\", \"tiny_aoi\"]").size(), bad);
    write_file_atomic((base / "bad.toml").string(), text);
    const CliRun r = run("sweep --no-plot --config " + (base / "bad.toml").string() + " --out " +
                         (base / "out").string());
    EXPECT_EQ(r.status, 2) << bad << "\n" << r.output;
    EXPECT_NE(r.output.find("plain file name"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(base / "out" / "runs.json"));
  }
}

// 3. Deeply nested TOML is refused before the parser recurses.
TEST(Hardening, DeepTomlNestingIsRefusedWithStatus2) {
  const fs::path base = fresh("nesting");
  std::string dotted = "a";
  for (int k = 0; k < 50000; ++k) dotted += ".a";
  std::string headers;
  for (int k = 0; k < 2000; ++k) {
    headers += '[';
    headers.append(static_cast<std::size_t>(2 * k + 1), 'a');
    headers += "]\n";
  }
  std::string headers_dotted;
  std::string name = "s";
  for (int k = 0; k < 40; ++k) {
    name += ".s";
    headers_dotted += "[" + name + "]\n";
  }
  const std::string arrays = "v = " + std::string(50000, '[') + std::string(50000, ']') + "\n";
  for (const auto& [label, text] :
       {std::pair{"dotted", dotted + " = 1\n"}, std::pair{"headers", headers_dotted},
        std::pair{"arrays", arrays}, std::pair{"inline", "v = " + std::string(30000, '{')}}) {
    const std::string file = (base / (std::string(label) + ".toml")).string();
    write_file_atomic(file, text);
    const CliRun config = run("config --config " + file);
    EXPECT_EQ(config.status, 2) << label << ": " << config.output.substr(0, 300);
    const CliRun sweep =
        run("sweep --no-plot --config " + file + " --out " + (base / "o").string());
    EXPECT_EQ(sweep.status, 2) << label << ": " << sweep.output.substr(0, 300);
  }
  // Many flat headers are fine TOML (and not deep); they are refused only as unknown sections.
  write_file_atomic((base / "flat.toml").string(), headers);
  EXPECT_EQ(run("config --config " + (base / "flat.toml").string()).status, 2);
  EXPECT_EQ(run("config --set 'scenario.num_points=" + std::string(100, '[') + "'").status, 2);
  // A stray deep file in the experiments directory is refused too.
  fs::create_directories(base / "exps");
  write_file_atomic((base / "exps" / "deep.toml").string(), dotted + " = 1\n");
  EXPECT_EQ(run("reproduce --experiments-dir " + (base / "exps").string() + " --out " +
                (base / "o2").string())
                .status,
            2);
}

// 4. Only regular files of bounded size are read: no endless read, no blocking open.
TEST(Hardening, DevicesFifosAndDirectoriesAreRefusedAtOnce) {
  const fs::path base = fresh("reads");
  const fs::path fifo = base / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  fs::create_directories(base / "model_dir_link");
  fs::create_symlink("/dev/zero", base / "model_dir_link" / "model.uavnav");
  fs::create_symlink("/dev/zero", base / "zero.uavnav");
  for (const std::string& args :
       {std::string("config --config /dev/zero"), "config --config " + fifo.string(),
        "config --config " + base.string(),
        "sweep --no-plot --config " + fifo.string() + " --out " + (base / "o").string(),
        "evaluate --model " + (base / "zero.uavnav").string(),
        "evaluate --model " + (base / "model_dir_link").string(),
        "simulate --policy " + (base / "zero.uavnav").string() + " --episodes 1"}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
  }
  const CliRun dir = run("evaluate --model " + base.string());  // a directory without a model
  EXPECT_EQ(dir.status, 2) << dir.output;
  EXPECT_EQ(dir.output.find("too short"), std::string::npos) << dir.output;
  try {
    (void)read_file(base.string());
    FAIL() << "a directory was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a directory"), std::string::npos) << e.what();
  }
  write_file_atomic((base / "big").string(), std::string(2000, 'x'));
  EXPECT_THROW((void)read_file((base / "big").string(), 1000), InputError);
  EXPECT_EQ(read_file((base / "big").string(), 2000).size(), 2000u);
}

// 5. Sizes that pass the schema but cannot fit are refused before allocating, naming the key.
TEST(Hardening, HugeSizesAreRefusedBeforeAllocating) {
  const fs::path base = fresh("huge");
  const CliRun seeds = run("reproduce --seeds 100000 --out " + (base / "a").string());
  EXPECT_EQ(seeds.status, 2) << seeds.output;
  EXPECT_NE(seeds.output.find("--seeds"), std::string::npos) << seeds.output;
  const CliRun replay = run("train --episodes 1 --out " + (base / "b").string() +
                            " --set agent.replay_capacity=10000000");
  EXPECT_EQ(replay.status, 2) << replay.output;
  EXPECT_NE(replay.output.find("agent.replay_capacity"), std::string::npos) << replay.output;
  const CliRun net = run("train --episodes 1 --out " + (base / "c").string() +
                         " --set agent.hidden_units=4096 --set agent.hidden_layers=16");
  EXPECT_EQ(net.status, 2) << net.output;
  EXPECT_NE(net.output.find("agent.hidden_units"), std::string::npos) << net.output;
  // A checkpoint stores the filled part of the memory, not its capacity.
  const CliRun small = run("train --points 6 --episodes 2 --quiet --checkpoint-every 0 --out " +
                           (base / "d").string() + " --set agent.replay_capacity=1000000");
  ASSERT_EQ(small.status, 0) << small.output;
  EXPECT_LT(fs::file_size(base / "d" / "checkpoint.uavnav"), 2u << 20);
  // ... and resumes from it to the model of an uninterrupted run.
  ASSERT_EQ(run("train --points 6 --episodes 1 --quiet --out " + (base / "e").string() +
                " --set agent.replay_capacity=1000000")
                .status,
            0);
  ASSERT_EQ(run("train --points 6 --episodes 2 --quiet --resume --out " + (base / "e").string() +
                " --set agent.replay_capacity=1000000")
                .status,
            0);
  EXPECT_EQ(read_file((base / "d" / "model.uavnav").string()),
            read_file((base / "e" / "model.uavnav").string()));
}

// 6. A failed write is a failure: stdout to a full device, and plotting that cannot write.
TEST(Hardening, FailedWritesExitNonZero) {
  if (fs::exists("/dev/full")) {
    for (const char* args : {"config", "scenario --points 6 --json",
                             "simulate --policy stay --points 6 --episodes 1 --json"}) {
      const int status = std::system(
          (std::string(UAVNAV_CLI_PATH) + " " + args + " >/dev/full 2>/dev/null").c_str());
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 0) << args;
    }
  }
  if (!have_matplotlib()) GTEST_SKIP() << "no matplotlib: the plotting half cannot run";
  const fs::path out = fresh("plotfail");
  write_file_atomic((out / "figures").string(), "a file where the figures directory goes");
  const CliRun r = run("sweep --config " + tiny_sweep() + " --out " + out.string());
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("FAILED (missing: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("tiny_reward"), std::string::npos) << r.output;
}

// 7. Diverged training stops with an error and writes no final model; a model with
// non-finite weights is refused.
TEST(Hardening, DivergedTrainingIsAnErrorAndNanModelsAreRefused) {
  const fs::path out = fresh("diverged");
  const CliRun r = run("train --points 14 --episodes 30 --quiet --out " + out.string() +
                       " --set agent.learning_rate=10 --set agent.optimizer=sgd "
                       "--set agent.loss=mse");
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("diverged"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "model.uavnav"));
  rl::Mlp net({3, 4, 2});
  net.params().setZero();
  net.params()[2] = std::numeric_limits<float>::quiet_NaN();
  rl::ModelMeta meta;
  meta.algo = "dqn";
  meta.layer_sizes = net.layer_sizes();
  const std::string path = (out / "nan.uavnav").string();
  rl::save_model(path, net, meta);
  try {
    (void)rl::load_model(path);
    FAIL() << "a model with NaN weights was loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos) << e.what();
  }
}

// 8. A damaged or edited job file is recomputed with a warning naming it, never trusted and
// never fatal.
TEST(Hardening, BadJobFilesAreRerunNotTrusted) {
  const fs::path a = fresh("jobs_a"), b = fresh("jobs_b");
  ASSERT_EQ(run("sweep --no-plot --config " + tiny_sweep() + " --out " + a.string()).status, 0);
  ASSERT_EQ(run("sweep --no-plot --config " + tiny_sweep() + " --out " + b.string()).status, 0);
  int k = 0;
  for (const auto& e : fs::directory_iterator(b / "jobs")) {
    if (e.path().extension() != ".json") continue;
    nlohmann::json j = nlohmann::json::parse(read_file(e.path().string()));
    if (k == 0) j["metrics"]["cumulative_reward"] = 1e9;       // a hand-edited number
    if (k == 1) j["metrics"].erase("mean_aoi");                // a missing metric
    if (k == 2) j["metrics"]["cumulative_reward"] = "twelve";  // a mistyped one
    if (k <= 2) write_file_atomic(e.path().string(), j.dump(1));
    if (++k > 2) break;
  }
  const CliRun r = run("sweep --no-plot --config " + tiny_sweep() + " --out " + b.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("cannot be reused"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("checksum"), std::string::npos) << r.output;
  EXPECT_EQ(read_file((a / "report.md").string()), read_file((b / "report.md").string()));
  EXPECT_EQ(read_file((a / "runs.json").string()), read_file((b / "runs.json").string()));
}

// 9. Figures carry no dates or versions: two identical runs give identical bytes.
TEST(Hardening, FiguresAreByteIdenticalAcrossRuns) {
  if (!have_matplotlib()) GTEST_SKIP() << "no matplotlib";
  const fs::path a = fresh("pdf_a"), b = fresh("pdf_b");
  ASSERT_EQ(run("sweep --config " + tiny_sweep() + " --out " + a.string()).status, 0);
  ASSERT_EQ(run("sweep --config " + tiny_sweep() + " --out " + b.string()).status, 0);
  for (const char* f : {"tiny_reward.pdf", "tiny_reward.png", "training_curves.pdf"}) {
    ASSERT_TRUE(fs::exists(a / "figures" / f)) << f;
    EXPECT_EQ(read_file((a / "figures" / f).string()), read_file((b / "figures" / f).string()))
        << f;
  }
}

// 10. One writer per output directory.
TEST(Hardening, ASecondWriterIsRefused) {
  const fs::path out = fresh("lock");
  const DirectoryLock held(out.string());
  const CliRun train = run("train --points 6 --episodes 1 --quiet --out " + out.string());
  EXPECT_EQ(train.status, 2) << train.output;
  EXPECT_NE(train.output.find("in use by another uavnav run"), std::string::npos);
  const CliRun sweep = run("sweep --no-plot --config " + tiny_sweep() + " --out " + out.string());
  EXPECT_EQ(sweep.status, 2) << sweep.output;
  EXPECT_FALSE(fs::exists(out / "model.uavnav"));
  EXPECT_FALSE(fs::exists(out / "jobs"));
}

// 11. Bad outputs and experiment files fail before the first job.
TEST(Hardening, BadOutputsAndExperimentsFailBeforeAnyJob) {
  const fs::path base = fresh("late");
  write_file_atomic((base / "file").string(), "x");
  const CliRun file =
      run("sweep --no-plot --config " + tiny_sweep() + " --out " + (base / "file").string());
  EXPECT_EQ(file.status, 2) << file.output;
  EXPECT_EQ(file.output.find("done in"), std::string::npos) << file.output;
  std::string text = read_file(tiny_sweep());
  text.replace(text.find("\"mean_aoi\"]"), 11, "\"mean_aio\"]");
  write_file_atomic((base / "metric.toml").string(), text);
  const CliRun metric = run("sweep --no-plot --config " + (base / "metric.toml").string() +
                            " --out " + (base / "o").string());
  EXPECT_EQ(metric.status, 2) << metric.output;
  EXPECT_NE(metric.output.find("mean_aio"), std::string::npos) << metric.output;
  EXPECT_FALSE(fs::exists(base / "o" / "jobs"));
}

// 12. Values that used to be accepted silently.
TEST(Hardening, SilentAcceptanceIsGone) {
  const fs::path base = fresh("silent");
  for (const char* seed : {"-1", "18446744073709551616", "1e26", "''", "0x10"}) {
    EXPECT_EQ(run(std::string("scenario --points 6 --seed ") + seed).status, 2) << seed;
    EXPECT_EQ(run(std::string("simulate --policy stay --episodes 1 --seed ") + seed).status, 2)
        << seed;
  }
  EXPECT_EQ(run("scenario --points 6 --seed 18446744073709551615").status, 0);
  // Unknown keys and sections in experiment files.
  for (const char* extra : {"\n[nonsense]\nx = 1\n", "\n[quick]\nseedz = 1\n"}) {
    write_file_atomic((base / "x.toml").string(), read_file(tiny_sweep()) + extra);
    const CliRun r = run("sweep --no-plot --config " + (base / "x.toml").string() + " --out " +
                         (base / "o").string());
    EXPECT_EQ(r.status, 2) << extra << r.output;
  }
  std::string unknown = read_file(tiny_sweep());
  unknown.replace(unknown.find("seeds = 2"), 9, "seedz = 2");
  write_file_atomic((base / "y.toml").string(), unknown);
  EXPECT_EQ(run("sweep --no-plot --config " + (base / "y.toml").string() + " --out " +
                (base / "o").string())
                .status,
            2);
  // --quick on a file without [quick] says which budget it used.
  const CliRun quick = run("sweep --quick --no-plot --config " + tiny_sweep() + " --out " +
                           (base / "q").string() + " --set scenario.horizon_slots=5");
  EXPECT_EQ(quick.status, 0) << quick.output;
  EXPECT_NE(quick.output.find("has no [quick] section"), std::string::npos) << quick.output;
  // Resuming with fewer episodes than the checkpoint has is refused.
  const fs::path model = base / "model";
  ASSERT_EQ(run("train --points 6 --episodes 4 --quiet --out " + model.string()).status, 0);
  const CliRun resume =
      run("train --points 6 --episodes 2 --resume --quiet --out " + model.string());
  EXPECT_EQ(resume.status, 2) << resume.output;
  EXPECT_NE(resume.output.find("nothing to train"), std::string::npos) << resume.output;
  // simulate --policy DIR refuses [agent] keys that the model fixes.
  const CliRun fixed = run("simulate --points 6 --episodes 1 --policy " + model.string() +
                           " --set agent.features=env");
  EXPECT_EQ(fixed.status, 2) << fixed.output;
  EXPECT_NE(fixed.output.find("agent.features"), std::string::npos) << fixed.output;
  EXPECT_EQ(run("simulate --points 6 --episodes 1 --policy " + model.string()).status, 0);
  // Physics commands with absurd inputs: a range message, exit 2.
  const CliRun speed = run("propulsion --speed-mps 1e308");
  EXPECT_EQ(speed.status, 2) << speed.output;
  EXPECT_NE(speed.output.find("--speed-mps"), std::string::npos);
  EXPECT_EQ(run("link --kind uplink --height-m 1e300 --ground-distance-m 1e300").status, 2);
  EXPECT_EQ(
      run("link --kind backhaul --height-m 100 --ground-distance-m 0 --freq-ghz 1e300").status, 2);
}

// 13. Minor: stale temp files are cleaned up, the thread count printed is the one used.
TEST(Hardening, MinorPromises) {
  const fs::path out = fresh("minor");
  fs::create_directories(out / "jobs");
  write_file_atomic((out / "jobs" / "x.json.tmp.99999.0").string(), "half");
  const CliRun r =
      run("sweep --no-plot --jobs 4096 --config " + tiny_sweep() + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(fs::exists(out / "jobs" / "x.json.tmp.99999.0"));
  EXPECT_NE(r.output.find("16 jobs, up to 16 thread(s)"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("4096 thread"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace uavnav
