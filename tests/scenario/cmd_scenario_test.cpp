// `uavnav scenario`: byte-identical JSON for a seed, different for another, and well formed.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace {

std::string run(const std::string& args, int* status) {
  const std::string cmd = std::string(UAVNAV_CLI_PATH) + " " + args + " 2>/dev/null";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return "";
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  *status = pclose(pipe);
  return out;
}

TEST(ScenarioCommandTest, JsonIsDeterministicPerSeed) {
  int s1 = -1, s2 = -1, s3 = -1;
  const std::string a = run("scenario --points 14 --seed 1 --json", &s1);
  const std::string b = run("scenario --points 14 --seed 1 --json", &s2);
  const std::string c = run("scenario --points 14 --seed 2 --json", &s3);
  EXPECT_EQ(s1, 0);
  EXPECT_EQ(s3, 0);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  const auto j = nlohmann::json::parse(a);
  EXPECT_EQ(j["points"].size(), 14u);
  EXPECT_EQ(j["devices"].size(), 100u);
  EXPECT_EQ(j["uavs"].size(), 3u);
  EXPECT_EQ(j["points"][0]["x_m"].get<double>(), 1000.0);
  EXPECT_GE(j["links"].size(), 13u);
  for (const auto& d : j["devices"]) EXPECT_NE(d["point"].get<int>(), 0);
}

TEST(ScenarioCommandTest, PointsOptionAndSummaryAndErrors) {
  int status = -1;
  const auto j = nlohmann::json::parse(run("scenario --points 6 --seed 3 --json", &status));
  EXPECT_EQ(status, 0);
  EXPECT_EQ(j["points"].size(), 6u);
  const std::string text = run("scenario --seed 3", &status);
  EXPECT_EQ(status, 0);
  EXPECT_NE(text.find("UAV 0"), std::string::npos);
  run("scenario --points 60 --seed 1 --json", &status);  // cannot be placed
  EXPECT_NE(status, 0);
}

}  // namespace
