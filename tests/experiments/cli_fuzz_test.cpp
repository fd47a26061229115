// A deterministic fuzz pass over the built command (docs/reliability.md): random argument
// lists, mutated config files, mutated experiment files and damaged model files. Three
// invariants: no crash (a signal), no hang (60 s), no exit 0 on input that is known bad.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "uavnav/core/atomic_file.hpp"
#include "uavnav/core/random.hpp"

namespace uavnav {
namespace {

namespace fs = std::filesystem;

using uavnav::cli_test::CliRun;

CliRun run_cli(const std::string& args) { return uavnav::cli_test::run_uavnav(args); }

// The command's statuses: 0 ok, 1 failure, 2 usage/config/input error, 3 figures missing.
void expect_no_crash_no_hang(const CliRun& r, const std::string& what) {
  EXPECT_TRUE(r.status >= 0 && r.status <= 3) << what << " -> status " << r.status << "\n"
                                              << r.output.substr(0, 400);
}

std::string sh(const std::string& text) { return uavnav::cli_test::shell_quote(text); }

template <typename T>
const T& pick(Rng& rng, const std::vector<T>& items) {
  return items[rng.uniform_int(static_cast<std::uint32_t>(items.size()))];
}

fs::path fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("uavnav_fuzz_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

const std::vector<std::string> kValues = {"0",
                                          "1",
                                          "-1",
                                          "6",
                                          "1e308",
                                          "nan",
                                          "inf",
                                          "-inf",
                                          "''",
                                          "abc",
                                          "1.5",
                                          "7x",
                                          "2e9",
                                          "' '",
                                          "--",
                                          "-",
                                          "9999999999999999999999",
                                          "0x10",
                                          "true",
                                          "\"\"",
                                          "'a;b'",
                                          "'$(touch /tmp/uavnav_fuzz_pwned)'"};

TEST(CliFuzz, RandomArgumentListsNeverCrashOrHang) {
  const fs::path base = fresh("args");
  Rng rng(20261215);
  const std::vector<std::string> commands = {"config",     "scenario", "simulate", "link",
                                             "propulsion", "evaluate", "train"};
  const std::vector<std::string> options = {
      "--points",    "--seed",       "--episodes", "--set",       "--config",
      "--json",      "--describe",   "--kind",     "--height-m",  "--ground-distance-m",
      "--speed-mps", "--accel-mps2", "--freq-ghz", "--noise-dbm", "--policy",
      "--model",     "--devices",    "--range-m",  "--out",       "--quiet"};
  const std::vector<std::string> set_values = {"scenario.num_points=6",
                                               "scenario.num_points=0",
                                               "agent.gamma=2",
                                               "mdp.observation=x",
                                               "nonsense",
                                               "=",
                                               "a.b.c.d=1",
                                               "scenario.horizon_slots=5",
                                               "baseline.greedy_tie_break=x",
                                               "agent.replay_capacity=10000000"};
  int accepted = 0, refused = 0;
  for (int k = 0; k < 60; ++k) {
    std::string args = pick(rng, commands);
    const bool known_bad = k % 2 == 0;  // half the cases carry an option that does not exist
    const int n = static_cast<int>(rng.uniform_int(3));
    for (int i = 0; i < n; ++i) {
      const std::string& o = pick(rng, options);
      if (o == "--points" || o == "--seed") {
        args += " " + o + " " + std::string(rng.uniform_int(2) ? "7" : pick(rng, kValues));
      } else if (o == "--episodes") {
        args += " --episodes " + std::string(rng.uniform_int(2) ? "1" : pick(rng, kValues));
      } else if (o == "--set") {
        args += " --set " + sh(pick(rng, set_values));
      } else if (o == "--out") {
        args += " --out " + (base / std::to_string(k)).string();
      } else if (o == "--json" || o == "--describe" || o == "--quiet") {
        args += " " + o;
      } else {
        args += " " + o + " " + pick(rng, kValues);
      }
    }
    // Bound the work of the cases that would otherwise run long.
    if (args.rfind("train", 0) == 0 || args.rfind("simulate", 0) == 0) {
      if (args.find("--episodes") == std::string::npos) args += " --episodes 1";
      if (args.find("--points") == std::string::npos) args += " --points 6";
      if (args.rfind("train", 0) == 0 && args.find("--out") == std::string::npos) {
        args += " --out " + (base / std::to_string(k)).string();
      }
    }
    if (known_bad) args += " --no-such-option";
    const CliRun r = run_cli(args);
    expect_no_crash_no_hang(r, args);
    if (known_bad) {
      EXPECT_NE(r.status, 0) << args;
    } else {
      ++(r.status == 0 ? accepted : refused);
    }
  }
  // The pass must reach both outcomes, or it tests nothing.
  EXPECT_GT(accepted, 3);
  EXPECT_GT(refused, 3);
  EXPECT_FALSE(fs::exists("/tmp/uavnav_fuzz_pwned"));
}

// Mutations of a text: delete, duplicate or swap lines, insert a token.
std::string mutate(Rng& rng, const std::string& text, const std::vector<std::string>& tokens) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    lines.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  const int edits = 1 + static_cast<int>(rng.uniform_int(4));
  for (int e = 0; e < edits && !lines.empty(); ++e) {
    const std::size_t i = rng.uniform_int(static_cast<std::uint32_t>(lines.size()));
    switch (rng.uniform_int(4)) {
      case 0:
        lines.erase(lines.begin() + static_cast<long>(i));
        break;
      case 1:
        lines.insert(lines.begin() + static_cast<long>(i), lines[i]);
        break;
      case 2:
        std::swap(lines[i], lines[rng.uniform_int(static_cast<std::uint32_t>(lines.size()))]);
        break;
      default: {
        std::string& line = lines[i];
        const std::size_t at =
            line.empty() ? 0 : rng.uniform_int(static_cast<std::uint32_t>(line.size()));
        line.insert(at, pick(rng, tokens));
      }
    }
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

const std::vector<std::string> kTomlTokens = {
    "[",      "]",      "[[",    "]]",  "{",         "}",         "\"",      "'",
    "=",      ".",      ",",     "#",   "\n",        " nan",      " inf",    " -1",
    " 1e309", " \"x\"", " true", "[x]", "[[claim]]", "a.b.c = 1", "\\u0000", "\"\"\""};

TEST(CliFuzz, MutatedConfigFilesAreAcceptedWholeOrRefused) {
  const fs::path base = fresh("toml");
  const CliRun defaults = run_cli("config");
  ASSERT_EQ(defaults.status, 0);
  Rng rng(7);
  int accepted = 0;
  for (int k = 0; k < 40; ++k) {
    const std::string file = (base / (std::string("c") + std::to_string(k) + ".toml")).string();
    write_file_atomic(file, mutate(rng, defaults.output, kTomlTokens));
    const CliRun r = run_cli("config --config " + file);
    expect_no_crash_no_hang(r, file);
    EXPECT_NE(r.status, 1) << file << "\n" << r.output.substr(0, 300);  // 0 or a clear 2
    if (r.status == 0) {  // accepted: what it prints must read back the same
      ++accepted;
      const std::string again =
          (base / (std::string("again") + std::to_string(k) + ".toml")).string();
      write_file_atomic(again, r.output);
      const CliRun back = run_cli("config --config " + again);
      EXPECT_EQ(back.status, 0) << file;
      EXPECT_EQ(back.output, r.output) << file;
    }
  }
  EXPECT_GT(accepted, 3);   // comments, blank lines and reordered keys are fine TOML
  EXPECT_LT(accepted, 37);  // and most mutations are not
}

TEST(CliFuzz, MutatedExperimentFilesRunOrAreRefused) {
  const fs::path base = fresh("experiments");
  const std::string tiny = read_file(std::string(UAVNAV_TEST_DATA_DIR) + "/data/tiny_sweep.toml");
  Rng rng(11);
  for (int k = 0; k < 20; ++k) {
    const std::string file = (base / (std::string("e") + std::to_string(k) + ".toml")).string();
    write_file_atomic(file, mutate(rng, tiny, kTomlTokens));
    const CliRun r = run_cli("sweep --no-plot --jobs 1 --config " + file + " --out " +
                             (base / (std::string("o") + std::to_string(k))).string());
    expect_no_crash_no_hang(r, file);
    EXPECT_NE(r.status, 1) << file << "\n" << r.output.substr(0, 300);
  }
}

TEST(CliFuzz, DamagedModelFilesAreAlwaysRefused) {
  const fs::path base = fresh("models");
  ASSERT_EQ(run_cli("train --points 6 --episodes 1 --quiet --out " + (base / "m").string()).status,
            0);
  const std::string model = read_file((base / "m" / "model.uavnav").string());
  Rng rng(5);
  for (int k = 0; k < 20; ++k) {
    std::string bytes = model;
    if (k % 4 == 3) {
      bytes.resize(rng.uniform_int(static_cast<std::uint32_t>(bytes.size())));  // truncated
    } else {
      const int flips = 1 + static_cast<int>(rng.uniform_int(3));
      for (int f = 0; f < flips; ++f) {
        const std::size_t at = rng.uniform_int(static_cast<std::uint32_t>(bytes.size()));
        bytes[at] = static_cast<char>(bytes[at] ^ (1 << rng.uniform_int(8)));
      }
    }
    const std::string file = (base / (std::string("bad") + std::to_string(k) + ".uavnav")).string();
    write_file_atomic(file, bytes);
    const CliRun r = run_cli("evaluate --episodes 1 --model " + file);
    expect_no_crash_no_hang(r, file);
    EXPECT_EQ(r.status, 2) << file << "\n" << r.output.substr(0, 300);
  }
}

}  // namespace
}  // namespace uavnav
