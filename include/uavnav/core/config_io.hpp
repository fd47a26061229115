// TOML/JSON serialisation, overrides and validation of Config. The schema in config_io.cpp is
// the single list of keys: name ("section.key"), type, allowed range and a one-line
// description; everything here derives from it. docs/config.md describes the rules.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "uavnav/core/config.hpp"

namespace uavnav {

// One row of the schema, for documentation and `uavnav config --describe`.
struct ConfigKeyInfo {
  std::string key;            // "section.name"
  std::string type;           // "float", "int", "string"
  std::string allowed;        // human-readable range or choices
  std::string description;    // with unit
  std::string default_value;  // the built-in default, as it is written in TOML
};

const std::vector<ConfigKeyInfo>& config_schema();

// The complete configuration as TOML (every key, with comments); round-trips exactly.
std::string config_to_toml(const Config& config);

// Parses TOML text over the defaults; unknown keys, wrong types and out-of-range values
// throw ConfigError naming the key, the value and what is allowed. Validates the result.
Config config_from_toml(std::string_view toml_text, std::string_view source_name = "<string>");
Config load_config_file(const std::string& path);

// Applies "section.key=value" (value parsed as a TOML value, bare strings allowed).
// Throws ConfigError; does not validate cross-key consistency (call validate_config).
void apply_override(Config& config, std::string_view assignment);

// Checks ranges and the consistency of combinations (e.g. altitude min <= max, links
// flyable in one slot, more points than UAVs). Throws ConfigError.
void validate_config(const Config& config);

// What every command that takes a scenario does: defaults, then the file (if not empty), then
// each override in order, then validate_config. Throws ConfigError.
Config make_config(const std::string& config_path, const std::vector<std::string>& overrides);

// The configuration as {"section": {"key": value}}, for model and result files.
nlohmann::json config_to_json(const Config& config);

// Reads config_to_json's layout over the defaults (missing keys keep their default), with the
// same key, type and range rules as TOML, then validates. Throws ConfigError.
Config config_from_json(const nlohmann::json& json);

// Refuses TOML text whose nesting would make a recursive parser overflow the stack, before it
// is parsed: more than `max_depth` levels of arrays and inline tables, or a dotted key or
// table header with more than `max_depth` parts. Throws ConfigError naming `source` and the
// line. Every TOML input (config files, --set, experiment files) passes through it.
void check_toml_nesting(std::string_view text, std::string_view source, int max_depth = 32);

// mdp.observation as an enum; ConfigError naming the allowed values.
ObservationKind parse_observation(const std::string& name);

// Field-by-field equality over the schema (doubles compared exactly).
bool operator==(const Config& a, const Config& b);

}  // namespace uavnav
