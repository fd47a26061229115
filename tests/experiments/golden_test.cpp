// Golden outputs (OpenSpiel-style playthroughs): the committed files of tests/golden/ must
// equal what the current build prints, byte for byte. Determinism tests compare two runs of
// one build; these catch a change that moves every number the same way. When a change of
// numbers is intended, scripts/regen_golden.sh rewrites the files, and that is a deliberate,
// explained commit.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "cli_run.hpp"
#include "uavnav/core/atomic_file.hpp"

namespace uavnav {
namespace {

namespace fs = std::filesystem;
using cli_test::run_uavnav;

const fs::path kGolden = fs::path(UAVNAV_TEST_DATA_DIR) / "golden";

// "" when equal, else the first differing line of each.
std::string first_difference(const std::string& want, const std::string& got) {
  std::istringstream a(want), b(got);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool more_a = static_cast<bool>(std::getline(a, la));
    const bool more_b = static_cast<bool>(std::getline(b, lb));
    if (!more_a && !more_b) return want == got ? "" : "trailing bytes differ";
    if (la != lb || more_a != more_b) {
      return "line " + std::to_string(line) + ":\n  golden: " + (more_a ? la : "<end>") +
             "\n  now:    " + (more_b ? lb : "<end>");
    }
  }
}

void expect_golden(const std::string& name, const std::string& got) {
  const std::string want = read_file((kGolden / name).string());
  const std::string diff = first_difference(want, got);
  EXPECT_TRUE(diff.empty()) << "tests/golden/" << name << " differs at " << diff
                            << "\nIf the change of numbers is intended, run "
                               "scripts/regen_golden.sh and commit the files with the reason.";
}

// A short trained agent, as scripts/regen_golden.sh trains it.
std::string trained_model() {
  const fs::path dir = fs::temp_directory_path() / "uavnav_golden_model";
  fs::remove_all(dir);
  const auto r = run_uavnav(
      "train --algo dqn-replay --points 6 --episodes 20 --seed 1001 --quiet --out " + dir.string());
  EXPECT_EQ(r.status, 0) << r.output;
  return dir.string();
}

TEST(Golden, PlaythroughsOfBaselinesAndATrainedAgent) {
  const std::string model = trained_model();
  std::istringstream cases(read_file((kGolden / "cases.txt").string()));
  int checked = 0;
  for (std::string line; std::getline(cases, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto bar = line.find('|');
    ASSERT_NE(bar, std::string::npos) << line;
    const std::string name = line.substr(0, bar);
    std::string args = line.substr(bar + 1);
    if (const auto at = args.find("MODEL"); at != std::string::npos) args.replace(at, 5, model);
    const auto r = run_uavnav(args, /*stdout_only=*/true);
    ASSERT_EQ(r.status, 0) << args << "\n" << r.output.substr(0, 300);
    SCOPED_TRACE(name);
    expect_golden(name, r.output);
    ++checked;
  }
  EXPECT_GE(checked, 7);
}

TEST(Golden, SmallReproduction) {
  const fs::path out = fs::temp_directory_path() / "uavnav_golden_sweep";
  fs::remove_all(out);
  const auto r = run_uavnav("sweep --no-plot --jobs 2 --config " +
                            (fs::path(UAVNAV_TEST_DATA_DIR) / "data" / "tiny_sweep.toml").string() +
                            " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"csv/tiny_reward.csv", "csv/tiny_aoi.csv", "report.md"}) {
    SCOPED_TRACE(f);
    expect_golden("tiny_sweep/" + fs::path(f).filename().string(), read_file((out / f).string()));
  }
}

}  // namespace
}  // namespace uavnav
