#include "uavnav/core/config.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "uavnav/experiments/config_io.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/random.hpp"
#include "support/trials.hpp"

namespace uavnav {
namespace {

// The ConfigError message of `f`, or a failure when it does not throw one.
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError";
  return "";
}

std::string toml_error(const std::string& text) {
  return error_of([&] { config_from_toml(text, "test.toml"); });
}

Config with(std::initializer_list<const char*> overrides) {
  Config c;
  for (const char* o : overrides) apply_override(c, o);
  return c;
}

TEST(ConfigDefaults, MatchTableOne) {
  const Config c;
  EXPECT_EQ(c.scenario.num_uavs, 3);
  EXPECT_EQ(c.scenario.num_devices, 100);
  EXPECT_GE(c.scenario.num_points, 6);
  EXPECT_LE(c.scenario.num_points, 14);
  EXPECT_EQ(c.scenario.uav_altitude_min_m, 140.0);
  EXPECT_EQ(c.scenario.uav_altitude_max_m, 250.0);
  EXPECT_EQ(c.propulsion.max_speed_mps, 100.0);
  EXPECT_EQ(c.propulsion.max_accel_mps2, 5.0);
  EXPECT_EQ(c.uplink.coverage_radius_m, 300.0);
  EXPECT_EQ(c.backhaul.carrier_freq_hz, 28e9);
  EXPECT_EQ(c.backhaul.bandwidth_hz, 20 * 100e6);
  EXPECT_EQ(c.uplink.carrier_freq_hz, 2e9);
  EXPECT_EQ(c.uplink.bandwidth_hz, 20e6);
  EXPECT_EQ(c.backhaul.tx_power_dbm, 20.0);
  EXPECT_EQ(c.uplink.noise_dbm, -100.0);
  EXPECT_EQ(c.backhaul.noise_dbm, -100.0);
  EXPECT_EQ(c.uplink.sinr_threshold_db, 5.0);
  EXPECT_EQ(c.uplink.los_a, 9.61);
  EXPECT_EQ(c.uplink.los_b, 0.16);
  EXPECT_EQ(c.uplink.eta_los_db, 1.0);
  EXPECT_EQ(c.uplink.eta_nlos_db, 20.0);
  EXPECT_EQ(c.propulsion.k1, 9.26e-4);
  EXPECT_EQ(c.propulsion.k2, 2250.0);
  EXPECT_GE(c.mdp.aoi_threshold, 0.3);
  EXPECT_LE(c.mdp.aoi_threshold, 0.9);
  EXPECT_EQ(c.mdp.alpha1, 1.0);
  // Sec. VI and Table II.
  EXPECT_EQ(c.agent.hidden_layers, 2);
  EXPECT_EQ(c.agent.hidden_units, 100);
  EXPECT_EQ(c.agent.replay_capacity, 200);
  EXPECT_EQ(c.agent.gamma, 0.7);
  EXPECT_NO_THROW(validate_config(c));
}

TEST(ConfigSchema, KeysAreUniqueDocumentedAndAllPrinted) {
  const std::string toml = config_to_toml(Config{});
  std::set<std::string> seen;
  for (const ConfigKeyInfo& k : config_schema()) {
    EXPECT_TRUE(seen.insert(k.key).second) << k.key;
    EXPECT_FALSE(k.description.empty()) << k.key;
    EXPECT_FALSE(k.allowed.empty()) << k.key;
    EXPECT_TRUE(k.type == "float" || k.type == "int" || k.type == "string") << k.key;
    const std::string name = k.key.substr(k.key.find('.') + 1);
    EXPECT_NE(toml.find("\n" + name + " = " + k.default_value + "\n"), std::string::npos) << k.key;
  }
}

// The schema lists exactly the fields of config.hpp: read the header and compare, so that a
// field added there without a schema row fails here.
TEST(ConfigSchema, CoversEveryFieldOfConfigHpp) {
  std::ifstream in(std::string(UAVNAV_SOURCE_DIR) + "/include/uavnav/core/config.hpp");
  ASSERT_TRUE(in) << "cannot read config.hpp";
  const std::regex struct_re(R"(^struct (\w+)Config \{)");
  const std::regex field_re(R"(^\s+(double|int|bool|std::string|std::int64_t) (\w+) = )");
  std::set<std::string> fields;
  std::string section;
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, struct_re)) {
      section = m[1].str();
      std::transform(section.begin(), section.end(), section.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    } else if (std::regex_search(line, m, field_re)) {
      fields.insert(section + "." + m[2].str());
    }
  }
  // [agent_uavnav] is a second AgentConfig, with the same fields.
  for (const std::string& f : std::set<std::string>(fields)) {
    if (f.starts_with("agent.")) fields.insert("agent_uavnav." + f.substr(6));
  }
  std::set<std::string> keys;
  for (const ConfigKeyInfo& k : config_schema()) keys.insert(k.key);
  EXPECT_GT(fields.size(), 50u);
  EXPECT_EQ(fields, keys);
}

// Every key reaches its field: changing it changes equality, TOML and JSON.
TEST(ConfigSchema, EveryKeyIsReadWrittenAndCompared) {
  const std::vector<std::string> candidates = {"1",         "2",        "3",       "0.5",      "7",
                                               "\"paper\"", "\"sgd\"",  "\"mse\"", "1000",     "0",
                                               "\"valid\"", "\"none\"", "\"env\"", "\"first\"", "\"greedy\"", "\"mcts\"",
      "\"double\"", "\"max\"", "\"dueling\"", "\"joint\"", "\"prioritized\"", "\"uniform\""};
  const Config defaults;
  for (const ConfigKeyInfo& k : config_schema()) {
    bool changed = false;
    for (const std::string& value : candidates) {
      Config c;
      try {
        apply_override(c, k.key + "=" + value);
      } catch (const ConfigError&) {
        continue;
      }
      if (c == defaults) continue;
      changed = true;
      EXPECT_FALSE(c == defaults);
      EXPECT_NE(config_to_toml(c), config_to_toml(defaults)) << k.key;
      EXPECT_NE(config_to_json(c), config_to_json(defaults)) << k.key;
      break;
    }
    EXPECT_TRUE(changed) << "no candidate value changes " << k.key;
  }
}

TEST(ConfigRoundTrip, DefaultsThroughTomlAndJson) {
  const Config c;
  EXPECT_TRUE(config_from_toml(config_to_toml(c)) == c);
  EXPECT_TRUE(config_from_json(config_to_json(c)) == c);
  EXPECT_TRUE(config_from_json(nlohmann::json::parse(config_to_json(c).dump())) == c);
  EXPECT_EQ(config_to_toml(config_from_toml(config_to_toml(c))), config_to_toml(c));
}

// Random valid configurations, with doubles of 17 significant digits, come back bit-exact.
TEST(ConfigRoundTrip, RandomConfigsAreExact) {
  Rng rng(20240611);
  const auto& schema = config_schema();
  int kept = 0;
  for (int trial = 0; trial < test_support::trials(2000); ++trial) {
    Config c;
    const int changes = 1 + static_cast<int>(rng.uniform_int(4));
    for (int k = 0; k < changes; ++k) {
      const ConfigKeyInfo& key = schema[rng.uniform_int(static_cast<std::uint32_t>(schema.size()))];
      const nlohmann::json current = config_to_json(
          c)[key.key.substr(0, key.key.find('.'))][key.key.substr(key.key.find('.') + 1)];
      std::string text;
      if (key.type == "float") {
        char buf[64];
        const double factor = rng.uniform() < 0.5 ? rng.uniform(0.5, 2.0) : rng.uniform();
        const double v =
            current.get<double>() == 0.0 ? rng.uniform() : current.get<double>() * factor;
        std::snprintf(buf, sizeof buf, "%.17g", v);
        text = buf;
      } else if (key.type == "int") {
        text = std::to_string(current.get<int>() + static_cast<int>(rng.uniform_int(7)) - 3);
      } else {
        text = rng.uniform() < 0.5 ? "paper" : "sgd";
      }
      try {
        apply_override(c, key.key + "=" + text);
      } catch (const ConfigError&) {
      }
    }
    try {
      validate_config(c);
    } catch (const ConfigError&) {
      continue;
    }
    ++kept;
    const Config from_toml = config_from_toml(config_to_toml(c));
    ASSERT_TRUE(from_toml == c) << config_to_toml(c);
    ASSERT_TRUE(config_from_json(nlohmann::json::parse(config_to_json(c).dump())) == c);
  }
  EXPECT_GT(kept, test_support::trials(500));
}

TEST(ConfigParse, IntegersForFloatsAndIntegralFloatsForInts) {
  const Config c = config_from_toml("[scenario]\narea_m = 3000\nnum_points = 6.0\n");
  EXPECT_EQ(c.scenario.area_m, 3000.0);
  EXPECT_EQ(c.scenario.num_points, 6);
  const std::string e = toml_error("[scenario]\nnum_points = 6.5\n");
  EXPECT_NE(e.find("scenario.num_points"), std::string::npos) << e;
  EXPECT_NE(e.find("not an integer"), std::string::npos) << e;
}

TEST(ConfigParse, PartialFileKeepsDefaults) {
  const Config c = config_from_toml("[agent]\ngamma = 0.9\n[mdp]\nobservation = \"paper\"\n");
  Config expected;
  expected.agent.gamma = 0.9;
  expected.mdp.observation = "paper";
  EXPECT_TRUE(c == expected);
  EXPECT_TRUE(config_from_toml("") == Config{});
  // Dotted keys at the top level are the same table.
  EXPECT_EQ(config_from_toml("scenario.num_uavs = 2\n").scenario.num_uavs, 2);
}

TEST(ConfigErrors, UnknownKeysNameTheKeyAndListTheValidOnes) {
  std::string e = toml_error("[scenario]\nnum_pointz = 3\n");
  EXPECT_NE(e.find("scenario.num_pointz"), std::string::npos) << e;
  EXPECT_NE(e.find("area_m, num_points"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'scenario.num_points'"), std::string::npos) << e;
  EXPECT_NE(e.find("test.toml:2:"), std::string::npos) << e;

  e = toml_error("[scenery]\nnum_points = 3\n");
  EXPECT_NE(e.find("scenery"), std::string::npos) << e;
  EXPECT_NE(e.find("[scenario]"), std::string::npos) << e;

  e = toml_error("area_m = 3000\n");
  EXPECT_NE(e.find("area_m"), std::string::npos) << e;
  EXPECT_NE(e.find("scenario.area_m"), std::string::npos) << e;

  e = error_of([] { with({"agent.nope=1"}); });
  EXPECT_NE(e.find("agent.nope"), std::string::npos) << e;
  EXPECT_NE(e.find("batch_size"), std::string::npos) << e;
}

TEST(ConfigErrors, WrongTypes) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"[scenario]\nnum_points = \"14\"\n", "scenario.num_points"},
      {"[scenario]\narea_m = true\n", "scenario.area_m"},
      {"[scenario]\narea_m = [1, 2]\n", "scenario.area_m"},
      {"[scenario]\narea_m = {x = 1}\n", "scenario.area_m"},
      {"[scenario]\narea_m = 1979-05-27\n", "scenario.area_m"},
      {"[mdp]\nobservation = 3\n", "mdp.observation"},
      {"[scenario.sub]\nx = 1\n", "scenario.sub"},
      {"scenario = 5\n", "scenario"},
      {"[[scenario]]\nnum_points = 6\n", "scenario"},
  };
  for (const auto& [text, key] : cases) {
    const std::string e = toml_error(text);
    EXPECT_NE(e.find(key), std::string::npos) << text << " -> " << e;
  }
}

TEST(ConfigErrors, OutOfRangeNanInfHugeAndEmpty) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"scenario.num_points=0", "scenario.num_points"},
      {"scenario.num_points=201", "scenario.num_points"},
      {"scenario.num_points=9223372036854775807", "scenario.num_points"},
      {"scenario.num_points=-9223372036854775808", "scenario.num_points"},
      {"scenario.num_points=99999999999999999999", "scenario.num_points"},
      {"scenario.num_points=1e10", "scenario.num_points"},
      {"scenario.num_points=nan", "scenario.num_points"},
      {"scenario.area_m=nan", "scenario.area_m"},
      {"scenario.area_m=-nan", "scenario.area_m"},
      {"scenario.area_m=inf", "scenario.area_m"},
      {"scenario.area_m=-inf", "scenario.area_m"},
      {"scenario.area_m=1e308", "scenario.area_m"},
      {"scenario.area_m=1e999", "scenario.area_m"},
      {"scenario.area_m=", "scenario.area_m"},
      {"scenario.area_m=abc", "scenario.area_m"},
      {"scenario.slot_s=-0.0", "scenario.slot_s"},
      {"scenario.slot_s=0", "scenario.slot_s"},
      {"uplink.bandwidth_hz=-20e6", "uplink.bandwidth_hz"},
      {"backhaul.bandwidth_hz=0", "backhaul.bandwidth_hz"},
      {"uplink.carrier_freq_hz=-1", "uplink.carrier_freq_hz"},
      {"agent.gamma=1.5", "agent.gamma"},
      {"agent.momentum=1", "agent.momentum"},
      {"mdp.observation=", "mdp.observation"},
      {"mdp.observation=\"\"", "mdp.observation"},
      {"mdp.observation=Rich", "mdp.observation"},
      {"agent.optimizer=true", "agent.optimizer"},
      {"agent.loss=l1", "agent.loss"},
  };
  for (const auto& [assignment, key] : cases) {
    const std::string e = error_of([&] { with({assignment.c_str()}); });
    EXPECT_NE(e.find(key), std::string::npos) << assignment << " -> " << e;
    EXPECT_NE(e.find("allowed"), std::string::npos) << assignment << " -> " << e;
  }
  // The same through a file, with the position.
  const std::string e = toml_error("[scenario]\n\narea_m = nan\n");
  EXPECT_NE(e.find("test.toml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("not a finite number"), std::string::npos) << e;
  EXPECT_NE(e.find("[100, 100000]"), std::string::npos) << e;
}

TEST(ConfigParse, NegativeZeroBecomesZero) {
  const Config c = with({"scenario.device_spread_m=-0.0", "scenario.num_devices_max=-0"});
  EXPECT_EQ(c.scenario.device_spread_m, 0.0);
  EXPECT_FALSE(std::signbit(c.scenario.device_spread_m));
  EXPECT_EQ(c.scenario.num_devices_max, 0);
  EXPECT_TRUE(config_from_toml(config_to_toml(c)) == c);
}

TEST(ConfigErrors, ValidateCatchesOutOfRangeFieldsSetInCode) {
  Config c;
  c.uplink.bandwidth_hz = std::nan("");
  std::string e = error_of([&] { validate_config(c); });
  EXPECT_NE(e.find("uplink.bandwidth_hz"), std::string::npos) << e;
  c = Config{};
  c.agent.loss = "l2";
  e = error_of([&] { validate_config(c); });
  EXPECT_NE(e.find("agent.loss"), std::string::npos) << e;
  c = Config{};
  c.scenario.num_devices = -5;
  e = error_of([&] { validate_config(c); });
  EXPECT_NE(e.find("scenario.num_devices"), std::string::npos) << e;
}

TEST(ConfigErrors, MalformedTomlOfManyShapes) {
  const std::vector<std::string> cases = {
      "[scenario",
      "[scenario]\nnum_points = \n",
      "= 3\n",
      "[scenario]\nnum_points = 6\nnum_points = 7\n",
      "[scenario]\n[scenario]\n",
      "[scenario]\nnum_points = \"14\n",
      "[scenario]\nnum_points = 0x\n",
      "[scenario]\nnum_points = 1__4\n",
      "[scenario]\nnum_points 14\n",
      "[scenario]\nnum_points = 14 15\n",
      "[scenario]\narea_m = 1.\n",
      "[scenario]\narea_m = .5\n",
      "[scenario]\narea_m = 99999999999999999999\n",
      std::string("[scenario]\nnum_points = 1") + '\0' + "\n",
      "[mdp]\nobservation = \"\xff\xfe\"\n",
      "\xef\xbb",
      "[scenario]]\n",
      "[]\n",
      "[scenario]\n\"num_points = 3\n",
      "[scenario]\nnum_points = [1, 2\n",
      "[scenario]\nnum_points = {\n",
      std::string(300, '['),
  };
  for (const std::string& text : cases) {
    const std::string e = toml_error(text);
    EXPECT_NE(e.find("test.toml"), std::string::npos) << e;
  }
  const std::string e = toml_error("[scenario]\nnum_points = 6\nnum_points = 7\n");
  EXPECT_NE(e.find("test.toml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed TOML"), std::string::npos) << e;
}

TEST(ConfigErrors, CrossKeyInconsistencies) {
  struct Case {
    std::vector<const char*> overrides;
    std::vector<std::string> must_contain;
  };
  const std::vector<Case> cases = {
      {{"scenario.num_points=3"}, {"scenario.num_points = 3", "scenario.num_uavs = 3"}},
      {{"scenario.uav_altitude_min_m=300"},
       {"scenario.uav_altitude_min_m = 300", "scenario.uav_altitude_max_m = 250"}},
      {{"scenario.min_separation_m=700"},
       {"scenario.min_separation_m = 700", "propulsion.max_speed_mps", "scenario.slot_s",
        "flyable"}},
      {{"scenario.slot_s=3"}, {"scenario.min_separation_m = 350", "scenario.slot_s = 3"}},
      {{"scenario.area_m=600"}, {"scenario.min_separation_m = 350", "scenario.area_m = 600"}},
      {{"scenario.num_points=40"}, {"scenario.num_points = 40", "at most"}},
      {{"scenario.num_uavs=1", "scenario.max_degree=1"},
       {"scenario.max_degree = 1", "scenario.num_points = 14"}},
      {{"scenario.max_degree=2"}, {"scenario.max_degree = 2", "scenario.num_uavs = 3"}},
      {{"scenario.num_uavs=4", "scenario.max_degree=8"},
       {"scenario.max_degree = 8", "scenario.num_uavs = 4", "6561"}},
      {{"scenario.num_devices=50", "scenario.num_devices_max=40"},
       {"scenario.num_devices_max = 40", "scenario.num_devices = 50"}},
      {{"propulsion.k1=1e-9"}, {"propulsion.k1 = 1e-9", "propulsion.max_speed_mps", "loiter"}},
      {{"agent.batch_size=300"}, {"agent.batch_size = 300", "agent.replay_capacity = 200"}},
      {{"agent.epsilon_end=0.5", "agent.epsilon_start=0.2"},
       {"agent.epsilon_end = 0.5", "agent.epsilon_start = 0.2"}},
  };
  for (const Case& c : cases) {
    Config config;
    for (const char* o : c.overrides) apply_override(config, o);
    const std::string e = error_of([&] { validate_config(config); });
    for (const std::string& s : c.must_contain) {
      EXPECT_NE(e.find(s), std::string::npos) << c.overrides[0] << " -> " << e;
    }
  }
  // The boundaries themselves are allowed.
  EXPECT_NO_THROW(validate_config(with({"scenario.num_points=4"})));
  EXPECT_NO_THROW(
      validate_config(with({"scenario.min_separation_m=600", "scenario.num_points=6"})));
  EXPECT_NO_THROW(validate_config(with({"scenario.uav_altitude_min_m=250"})));
  EXPECT_NO_THROW(validate_config(with({"agent.batch_size=200"})));
  EXPECT_NO_THROW(validate_config(with({"scenario.num_devices_max=100"})));
  EXPECT_NO_THROW(validate_config(with({"scenario.num_uavs=2", "scenario.max_degree=63"})));
  EXPECT_NO_THROW(validate_config(with({"scenario.num_points=25"})));
  EXPECT_NO_THROW(validate_config(
      with({"scenario.num_points=2", "scenario.num_uavs=1", "scenario.max_degree=1"})));
}

TEST(ConfigOverride, SyntaxAndPrecedence) {
  Config c = with({" scenario.num_points = 6 ", "mdp.observation=paper", "agent.optimizer=\"sgd\"",
                   "agent.loss='mse'"});
  EXPECT_EQ(c.scenario.num_points, 6);
  EXPECT_EQ(c.mdp.observation, "paper");
  EXPECT_EQ(c.agent.optimizer, "sgd");
  EXPECT_EQ(c.agent.loss, "mse");
  EXPECT_EQ(with({"scenario.num_points=6", "scenario.num_points=8"}).scenario.num_points, 8);

  std::string e = error_of([] { with({"scenario.num_points"}); });
  EXPECT_NE(e.find("KEY=VALUE"), std::string::npos) << e;
  e = error_of([] { with({"num_points=6"}); });
  EXPECT_NE(e.find("num_points"), std::string::npos) << e;
  // One value only: a newline must not smuggle in another key.
  e = error_of([] { with({"scenario.num_points=6\nnum_uavs = 2"}); });
  EXPECT_NE(e.find("scenario.num_points"), std::string::npos) << e;
}

TEST(ConfigMakeConfig, DefaultsThenFileThenOverridesThenValidation) {
  const std::string path =
      testing::TempDir() + "/config_make_test_" + std::to_string(::getpid()) + ".toml";
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    // Inconsistent alone (3 points for 3 UAVs); the override repairs it.
    std::fputs("[scenario]\nnum_points = 3\nslot_s = 7.5\n", f);
    std::fclose(f);
  }
  const Config c = make_config(path, {"scenario.num_uavs=2", "agent.gamma=0.5"});
  EXPECT_EQ(c.scenario.num_points, 3);
  EXPECT_EQ(c.scenario.num_uavs, 2);
  EXPECT_EQ(c.scenario.slot_s, 7.5);
  EXPECT_EQ(c.agent.gamma, 0.5);
  EXPECT_EQ(c.uplink.bandwidth_hz, 20e6);

  std::string e = error_of([&] { make_config(path, {}); });
  EXPECT_NE(e.find("scenario.num_points"), std::string::npos) << e;
  e = error_of([&] { load_config_file(path); });
  EXPECT_NE(e.find("scenario.num_points"), std::string::npos) << e;
  e = error_of([] { make_config("/nonexistent/uavnav.toml", {}); });
  EXPECT_NE(e.find("/nonexistent/uavnav.toml"), std::string::npos) << e;
  e = error_of([] { make_config(testing::TempDir(), {}); });  // a directory
  EXPECT_FALSE(e.empty());
  std::remove(path.c_str());
  EXPECT_TRUE(make_config("", {}) == Config{});
}

// configs/uavnav-long.toml, the uavnav agent's long budget: exactly the defaults but for the
// wider network and the planner's own candidates as the teacher (docs/agents.md).
TEST(ConfigFiles, UavnavLongIsTheDefaultWithTheWiderNetworkAndTheFullTeacher) {
  const Config loaded =
      load_config_file(std::string(UAVNAV_TEST_DATA_DIR) + "/../configs/uavnav-long.toml");
  Config expected;
  ASSERT_NE(expected.agent_uavnav.hidden_units, 128);  // the file changes the default
  ASSERT_NE(expected.agent_uavnav.demo_candidates, 0);
  expected.agent_uavnav.hidden_units = 128;
  expected.agent_uavnav.demo_candidates = 0;
  EXPECT_TRUE(loaded == expected) << config_to_toml(loaded);
}

TEST(ConfigJson, ErrorsNameTheKey) {
  nlohmann::json j = config_to_json(Config{});
  j["scenario"]["num_points"] = "14";
  std::string e = error_of([&] { config_from_json(j); });
  EXPECT_NE(e.find("scenario.num_points"), std::string::npos) << e;

  j = {{"agent", {{"gamma", 2.0}}}};
  e = error_of([&] { config_from_json(j); });
  EXPECT_NE(e.find("agent.gamma"), std::string::npos) << e;

  j = {{"agent", {{"gama", 0.5}}}};
  e = error_of([&] { config_from_json(j); });
  EXPECT_NE(e.find("agent.gama"), std::string::npos) << e;

  j = {{"agents", {{"gamma", 0.5}}}};
  e = error_of([&] { config_from_json(j); });
  EXPECT_NE(e.find("agents"), std::string::npos) << e;

  j = {{"scenario", {{"num_points", 18446744073709551615ULL}}}};
  e = error_of([&] { config_from_json(j); });
  EXPECT_NE(e.find("scenario.num_points"), std::string::npos) << e;

  e = error_of([] { config_from_json(nlohmann::json::array()); });
  EXPECT_FALSE(e.empty());
  e = error_of([] { config_from_json({{"scenario", 5}}); });
  EXPECT_NE(e.find("scenario"), std::string::npos) << e;

  // Missing keys keep their defaults; cross-key checks apply.
  EXPECT_EQ(config_from_json({{"agent", {{"gamma", 0.4}}}}).agent.gamma, 0.4);
  e = error_of([] { config_from_json({{"agent", {{"batch_size", 500}}}}); });
  EXPECT_NE(e.find("agent.batch_size"), std::string::npos) << e;
}

}  // namespace
}  // namespace uavnav
