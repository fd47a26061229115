// `uavnav config` end to end: output that reloads, errors with exit status 2, and no stdout
// output when it fails.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "uavnav/core/config.hpp"
#include "uavnav/experiments/config_io.hpp"

namespace uavnav {
namespace {

struct CliRun {
  int status = -1;
  std::string out;
  std::string err;
};

std::string temp_path(const std::string& name) {
  return testing::TempDir() + "/uavnav_config_cli_" + std::to_string(::getpid()) + "_" + name;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Runs `uavnav <args>` (args are shell words) and collects exit status, stdout and stderr.
CliRun run_cli(const std::string& args) {
  const std::string err_path = temp_path("stderr.txt");
  const std::string command =
      std::string("'") + UAVNAV_CLI_PATH + "' " + args + " 2>'" + err_path + "'";
  CliRun r;
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, n);
  const int status = ::pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = slurp(err_path);
  std::remove(err_path.c_str());
  return r;
}

TEST(ConfigCli, DefaultOutputReloadsToTheSameConfig) {
  const CliRun first = run_cli("config");
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_TRUE(config_from_toml(first.out) == Config{});
  const std::string path = temp_path("default.toml");
  write(path, first.out);
  const CliRun second = run_cli("config --config '" + path + "'");
  EXPECT_EQ(second.status, 0) << second.err;
  EXPECT_EQ(second.out, first.out);
  std::remove(path.c_str());
}

TEST(ConfigCli, OverridesApplyAfterTheFile) {
  const std::string path = temp_path("file.toml");
  write(path, "[scenario]\nnum_points = 6\nnum_uavs = 2\n");
  const CliRun r = run_cli("config --config '" + path +
                           "' --set scenario.num_points=8 --set mdp.observation=paper");
  ASSERT_EQ(r.status, 0) << r.err;
  const Config c = config_from_toml(r.out);
  EXPECT_EQ(c.scenario.num_points, 8);
  EXPECT_EQ(c.scenario.num_uavs, 2);
  EXPECT_EQ(c.mdp.observation, "paper");
  std::remove(path.c_str());
}

TEST(ConfigCli, BadOverrideExitsTwoNamingTheKey) {
  const CliRun r = run_cli("config --set scenario.num_points=0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("scenario.num_points"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;

  const CliRun unknown = run_cli("config --set scenario.bogus=1");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("scenario.bogus"), std::string::npos) << unknown.err;
  EXPECT_TRUE(unknown.out.empty());

  const CliRun no_value = run_cli("config --set scenario.num_points");
  EXPECT_EQ(no_value.status, 2);
  EXPECT_TRUE(no_value.out.empty());

  const CliRun cross = run_cli("config --set scenario.uav_altitude_min_m=300");
  EXPECT_EQ(cross.status, 2);
  EXPECT_NE(cross.err.find("scenario.uav_altitude_max_m"), std::string::npos) << cross.err;
  EXPECT_TRUE(cross.out.empty());
}

TEST(ConfigCli, MalformedOrMissingFileExitsTwoWithNothingOnStdout) {
  const std::string path = temp_path("bad.toml");
  write(path, "[scenario]\nnum_points = = 3\n");
  const CliRun bad = run_cli("config --config '" + path + "'");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("bad.toml:2"), std::string::npos) << bad.err;
  EXPECT_TRUE(bad.out.empty()) << bad.out;

  write(path, "[scenario]\nnum_points = 300\n");
  const CliRun range = run_cli("config --config '" + path + "'");
  EXPECT_EQ(range.status, 2);
  EXPECT_NE(range.err.find("scenario.num_points"), std::string::npos) << range.err;
  EXPECT_TRUE(range.out.empty()) << range.out;
  std::remove(path.c_str());

  const CliRun missing = run_cli("config --config '" + temp_path("missing.toml") + "'");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("missing.toml"), std::string::npos) << missing.err;
  EXPECT_TRUE(missing.out.empty());
}

TEST(ConfigCli, DescribeListsEveryKey) {
  const CliRun r = run_cli("config --describe");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const ConfigKeyInfo& k : config_schema()) {
    EXPECT_NE(r.out.find(k.key + " "), std::string::npos) << k.key;
  }
  const CliRun both = run_cli("config --describe --set agent.gamma=0.5");
  EXPECT_EQ(both.status, 2);
  EXPECT_TRUE(both.out.empty());
}

}  // namespace
}  // namespace uavnav
