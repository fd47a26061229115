// The core mechanism on a schema of its own, apart from the layers' sections: a section's
// keys are read, written and checked through their rows, its cross-key check runs after the
// ranges, and a schema with a misplaced or repeated key is refused when it is built.
#include "uavnav/core/config_schema.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "uavnav/core/error.hpp"

namespace uavnav {
namespace {

void check_degree(const Config& c) {
  if (c.scenario.max_degree > c.scenario.num_points) {
    config_inconsistent("scenario.max_degree = " + std::to_string(c.scenario.max_degree),
                        "at most num_points");
  }
}

ConfigSection tiny_section(ConfigCheck check = &check_degree) {
  return {"scenario",
          "a test section",
          {{UAVNAV_CONFIG_KEY(scenario, num_points), ConfigRange::closed(2, 20), "points"},
           {UAVNAV_CONFIG_KEY(scenario, max_degree), ConfigRange::closed(1, 9), "degree"},
           {UAVNAV_CONFIG_KEY(scenario, slot_s), ConfigRange::open_closed(0, 10), "slot, s"}},
          check};
}

std::string error_of(const ConfigSchema& schema, const std::string& assignment) {
  Config c;
  try {
    schema.apply_override(c, assignment);
    schema.validate(c);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigSchemaMechanism, ReadsWritesAndChecksThroughTheRows) {
  const ConfigSchema schema({tiny_section()});
  Config c;
  schema.merge_toml(c, "[scenario]\nnum_points = 7\nslot_s = 2.5\n", "test");
  EXPECT_EQ(c.scenario.num_points, 7);
  EXPECT_EQ(c.scenario.slot_s, 2.5);
  EXPECT_EQ(schema.to_toml(c).find("[scenario]  # a test section\n# points; integer in [2, 20]\n"
                                   "num_points = 7\n"),
            schema.to_toml(c).find("[scenario]"));
  EXPECT_EQ(schema.to_json(c)["scenario"]["slot_s"], 2.5);
  EXPECT_EQ(schema.describe().size(), 3u);
  // The range of the row, the section's check after it, unknown keys with a suggestion.
  EXPECT_NE(error_of(schema, "scenario.num_points=30").find("allowed: integer in [2, 20]"),
            std::string::npos);
  EXPECT_NE(error_of(schema, "scenario.slot_s=0").find("allowed: float in (0, 10]"),
            std::string::npos);
  EXPECT_NE(error_of(schema, "scenario.num_points=3")
                .find("inconsistent configuration: scenario.max_degree = 4: at most num_points"),
            std::string::npos);
  EXPECT_NE(error_of(schema, "scenario.num_point=3").find("did you mean 'scenario.num_points'"),
            std::string::npos);
  EXPECT_NE(error_of(schema, "uplink.noise_dbm=1").find("sections: [scenario]"), std::string::npos);
  // Keys outside the schema are not compared.
  Config other = c;
  other.uplink.noise_dbm = 0.0;
  EXPECT_TRUE(schema.equal(c, other));
  other.scenario.max_degree = 2;
  EXPECT_FALSE(schema.equal(c, other));
}

TEST(ConfigSchemaMechanism, RefusesAMisplacedOrRepeatedKey) {
  ConfigSection misplaced = tiny_section();
  misplaced.entries.push_back(
      {UAVNAV_CONFIG_KEY(uplink, noise_dbm), ConfigRange::closed(-200, 0), "noise"});
  EXPECT_THROW(ConfigSchema({misplaced}), std::logic_error);
  ConfigSection repeated = tiny_section();
  repeated.entries.push_back(repeated.entries.front());
  EXPECT_THROW(ConfigSchema({repeated}), std::logic_error);
  EXPECT_THROW(ConfigSchema({tiny_section(), tiny_section(nullptr)}), std::logic_error);
  EXPECT_NO_THROW(ConfigSchema({tiny_section(nullptr)}));
}

}  // namespace
}  // namespace uavnav
