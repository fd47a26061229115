// The configuration every command reads: the sections of all layers, assembled into one
// schema (core/config_schema.hpp). TOML/JSON serialisation, --set overrides and validation;
// docs/config.md describes the rules, docs/architecture.md where a new key goes.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "uavnav/core/config.hpp"
#include "uavnav/core/config_schema.hpp"

namespace uavnav {

// Every layer's sections, in the order files list them.
const ConfigSchema& uavnav_config_schema();

// One row per key, for documentation and `uavnav config --describe`.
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

// Field-by-field equality over the schema (doubles compared exactly).
bool operator==(const Config& a, const Config& b);

}  // namespace uavnav
