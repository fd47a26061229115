// The one schema: each layer's sections, in the order of config.hpp and of every config file.
// A new section is added here once; a new key only in its layer's config_rules.cpp.
#include "uavnav/experiments/config_io.hpp"

#include "uavnav/channel/config_rules.hpp"
#include "uavnav/energy/config_rules.hpp"
#include "uavnav/env/config_rules.hpp"
#include "uavnav/rl/config_rules.hpp"
#include "uavnav/scenario/config_rules.hpp"

namespace uavnav {

const ConfigSchema& uavnav_config_schema() {
  static const ConfigSchema kSchema({
      scenario::scenario_config_section(),
      channel::uplink_config_section(),
      channel::backhaul_config_section(),
      energy::propulsion_config_section(),
      env::data_config_section(),
      env::mdp_config_section(),
      rl::agent_config_section(),
      rl::uavnav_agent_config_section(),
      env::baseline_config_section(),
      env::planner_config_section(),
      env::oracle_config_section(),
  });
  return kSchema;
}

const std::vector<ConfigKeyInfo>& config_schema() {
  static const std::vector<ConfigKeyInfo> kInfo = uavnav_config_schema().describe();
  return kInfo;
}

std::string config_to_toml(const Config& config) { return uavnav_config_schema().to_toml(config); }

Config config_from_toml(std::string_view toml_text, std::string_view source_name) {
  Config config;
  uavnav_config_schema().merge_toml(config, toml_text, source_name);
  validate_config(config);
  return config;
}

Config load_config_file(const std::string& path) { return make_config(path, {}); }

void apply_override(Config& config, std::string_view assignment) {
  uavnav_config_schema().apply_override(config, assignment);
}

void validate_config(const Config& config) { uavnav_config_schema().validate(config); }

Config make_config(const std::string& config_path, const std::vector<std::string>& overrides) {
  const ConfigSchema& schema = uavnav_config_schema();
  Config config;
  if (!config_path.empty()) schema.merge_file(config, config_path);
  for (const std::string& o : overrides) schema.apply_override(config, o);
  schema.validate(config);
  return config;
}

nlohmann::json config_to_json(const Config& config) {
  return uavnav_config_schema().to_json(config);
}

Config config_from_json(const nlohmann::json& json) {
  Config config;
  uavnav_config_schema().merge_json(config, json);
  validate_config(config);
  return config;
}

bool operator==(const Config& a, const Config& b) { return uavnav_config_schema().equal(a, b); }

}  // namespace uavnav
