// End-to-end checks of `uavnav link` and `uavnav propulsion`: run the built binary, parse its
// JSON and compare with the formulas of docs/model.md (Modelling decisions), recomputed here (not
// with the library functions), to relative 1e-6; bad input must exit with status 2 and say why.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace {

constexpr double kRelTol = 1e-6;
constexpr double kPi = 3.14159265358979323846;
constexpr double kC = 299792458.0;

struct Run {
  int exit_status;
  std::string output;
};

// Runs `uavnav <args>`; stderr is kept in the output only when with_stderr is set.
Run RunCli(const std::string& args, bool with_stderr) {
  const std::string cmd =
      std::string(UAVNAV_CLI_PATH) + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return {-1, ""};
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

nlohmann::json RunJson(const std::string& args) {
  const Run r = RunCli(args, false);
  EXPECT_EQ(r.exit_status, 0) << args;
  return nlohmann::json::parse(r.output);
}

void ExpectRel(const nlohmann::json& j, const char* key, double expected) {
  ASSERT_TRUE(j.contains(key)) << key;
  const double actual = j.at(key).get<double>();
  if (expected == 0.0) {
    EXPECT_EQ(actual, 0.0) << key;
  } else {
    EXPECT_NEAR(actual, expected, kRelTol * std::fabs(expected)) << key;
  }
}

double Dbm2W(double dbm) { return std::pow(10.0, dbm / 10.0) / 1000.0; }

// Uplink of docs/model.md, interference-free, default parameters unless given.
void CheckUplink(double h, double d, double freq_hz = 2e9, double tx_dbm = 20.0,
                 double noise_dbm = -100.0, double band_hz = 20e6, int devices = 100,
                 const std::string& extra = "") {
  const std::string args = "link --kind uplink --height-m " + std::to_string(h) +
                           " --ground-distance-m " + std::to_string(d) + extra;
  const nlohmann::json j = RunJson(args);
  SCOPED_TRACE(args);
  const double theta = d == 0.0 ? 90.0 : std::atan(h / d) * 180.0 / kPi;
  const double p_los = 1.0 / (1.0 + 9.61 * std::exp(-0.16 * (theta - 9.61)));
  const double dist = std::sqrt(h * h + d * d);
  const double fspl = 20.0 * std::log10(4.0 * kPi * freq_hz * dist / kC);
  const double pl = p_los * (fspl + 1.0) + (1.0 - p_los) * (fspl + 20.0);
  const double rx_w = Dbm2W(tx_dbm) / std::pow(10.0, pl / 10.0);
  const double snr = rx_w / Dbm2W(noise_dbm);
  const double rate = snr > std::pow(10.0, 0.5) ? band_hz / devices * std::log2(1.0 + snr) : 0.0;
  ExpectRel(j, "elevation_deg", theta);
  ExpectRel(j, "los_probability", p_los);
  ExpectRel(j, "distance_m", dist);
  ExpectRel(j, "path_loss_db", pl);
  ExpectRel(j, "received_dbm", 10.0 * std::log10(rx_w * 1000.0));
  ExpectRel(j, "snr_db", 10.0 * std::log10(snr));
  ExpectRel(j, "rate_bps", rate);
}

// Backhaul of docs/model.md: Friis with the square, capacity 0 beyond the horizontal range.
void CheckBackhaul(double h, double d, double freq_hz = 28e9, double tx_dbm = 20.0,
                   double gain_dbi = 10.0, double band_hz = 2e9, const std::string& extra = "") {
  const std::string args = "link --kind backhaul --height-m " + std::to_string(h) +
                           " --ground-distance-m " + std::to_string(d) + extra;
  const nlohmann::json j = RunJson(args);
  SCOPED_TRACE(args);
  const double dist = std::sqrt(h * h + d * d);
  const double amp = kC / (4.0 * kPi * dist * freq_hz);
  const double rx_w = Dbm2W(tx_dbm) * std::pow(10.0, 2.0 * gain_dbi / 10.0) * amp * amp;
  const double snr = rx_w / Dbm2W(-100.0);
  const bool in_range = d <= 300.0;
  ExpectRel(j, "distance_m", dist);
  ExpectRel(j, "received_dbm", 10.0 * std::log10(rx_w * 1000.0));
  ExpectRel(j, "snr_db", 10.0 * std::log10(snr));
  ExpectRel(j, "rate_bps", in_range ? band_hz * std::log2(1.0 + snr) : 0.0);
  ASSERT_TRUE(j.contains("in_range"));
  EXPECT_EQ(j.at("in_range").get<bool>(), in_range);
}

TEST(LinkCli, UplinkMatchesModelNotes) {
  CheckUplink(200.0, 100.0);
  CheckUplink(140.0, 300.0);
  CheckUplink(250.0, 0.0);
  CheckUplink(140.0, 5000.0);  // below the 5 dB threshold: rate 0
}

TEST(LinkCli, UplinkOptionsOverrideDefaults) {
  CheckUplink(180.0, 250.0, 2.4e9, 23.0, -95.0, 10e6, 20,
              " --freq-ghz 2.4 --tx-dbm 23 --noise-dbm -95 --bandwidth-hz 1e7 --devices 20");
}

TEST(LinkCli, BackhaulMatchesModelNotes) {
  CheckBackhaul(200.0, 100.0);
  CheckBackhaul(140.0, 300.0);  // at the range: in
  CheckBackhaul(250.0, 301.0);  // beyond: no capacity
  CheckBackhaul(200.0, 0.0);
}

TEST(LinkCli, BackhaulOptionsOverrideDefaults) {
  CheckBackhaul(150.0, 200.0, 30e9, 15.0, 6.0, 1e9,
                " --freq-ghz 30 --tx-dbm 15 --gain-tx-dbi 6 --gain-rx-dbi 6 --bandwidth-hz 1e9");
}

TEST(LinkCli, PropulsionMatchesZengZhang) {
  for (const auto& [v, a] : {std::pair{30.0, 0.0}, std::pair{58.5, 4.5}, std::pair{100.0, -5.0}}) {
    const std::string args =
        "propulsion --speed-mps " + std::to_string(v) + " --accel-mps2 " + std::to_string(a);
    const nlohmann::json j = RunJson(args);
    SCOPED_TRACE(args);
    ExpectRel(j, "power_w", 9.26e-4 * v * v * v + 2250.0 / v * (1.0 + a * a / (9.8 * 9.8)));
  }
  const nlohmann::json j = RunJson("propulsion --speed-mps 30");  // accel defaults to 0
  ExpectRel(j, "power_w", 9.26e-4 * 27000.0 + 75.0);
}

// Exit status 2 and a message naming the option (and its value where there is one).
void ExpectUsageError(const std::string& args, const std::string& option,
                      const std::string& value) {
  const Run r = RunCli(args, true);
  EXPECT_EQ(r.exit_status, 2) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(option), std::string::npos) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(value), std::string::npos) << args << "\n" << r.output;
  EXPECT_EQ(r.output.find('{'), std::string::npos) << "no JSON on error: " << r.output;
}

TEST(LinkCli, BadInputExitsWithStatus2AndSaysWhy) {
  ExpectUsageError("link --kind uplink --height-m -5 --ground-distance-m 10", "--height-m", "= -5");
  ExpectUsageError("link --kind uplink --height-m 100 --ground-distance-m nan",
                   "--ground-distance-m", "= nan");
  ExpectUsageError("link --kind backhaul --height-m inf --ground-distance-m 10", "--height-m",
                   "= inf");
  ExpectUsageError("link --kind uplink --height-m 100 --ground-distance-m 10 --devices 0",
                   "--devices", "= 0");
  ExpectUsageError("link --kind satellite --height-m 100 --ground-distance-m 10", "--kind",
                   "= 'satellite'");
  ExpectUsageError("link --kind uplink --height-m 100 --ground-distance-m 10 --freq-ghz 0",
                   "--freq-ghz", "= 0");
  ExpectUsageError("link --kind uplink --height-m 0 --ground-distance-m 0", "--height-m", "= 0");
  ExpectUsageError("link --kind backhaul --height-m 100 --ground-distance-m 10 --devices 5",
                   "--devices", "uplink");
  ExpectUsageError("propulsion --speed-mps 0", "--speed-mps", "= 0");
  ExpectUsageError("propulsion --speed-mps -3", "--speed-mps", "= -3");
  ExpectUsageError("propulsion --speed-mps 30 --accel-mps2 nan", "--accel-mps2", "= nan");
}

}  // namespace
