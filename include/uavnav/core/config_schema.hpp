// The mechanism behind the configuration: a schema is a list of sections, each a list of
// typed keys (name, accessor into Config, allowed range or choices, one-line description with
// unit) and the section's cross-key check. Each layer owns its sections and their rules
// (channel/config_rules.hpp, energy/, scenario/, env/, rl/); experiments/config_io.hpp
// assembles them into the one schema every command reads, writes and validates with. Nothing
// here knows a key: adding a parameter touches only its layer (docs/architecture.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "uavnav/core/config.hpp"

namespace uavnav {

enum class ConfigKind { kFloat, kInt, kString };

// Numeric interval; each end closed unless marked open.
struct ConfigRange {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;
  bool hi_open = false;

  static constexpr ConfigRange closed(double lo, double hi) { return {lo, hi, false, false}; }
  static constexpr ConfigRange open_closed(double lo, double hi) { return {lo, hi, true, false}; }
  static constexpr ConfigRange closed_open(double lo, double hi) { return {lo, hi, false, true}; }
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
};

// One key of a section.
struct ConfigEntry {
  using FloatRef = double& (*)(Config&);
  using IntRef = int& (*)(Config&);
  using StringRef = std::string& (*)(Config&);

  std::string_view key;  // "section.name"
  ConfigKind kind;
  std::variant<FloatRef, IntRef, StringRef> ref;
  ConfigRange range;                      // float and int keys
  std::vector<std::string_view> choices;  // string keys
  std::string_view description;           // with unit

  ConfigEntry(std::string_view k, FloatRef r, ConfigRange rg, std::string_view d)
      : key(k), kind(ConfigKind::kFloat), ref(r), range(rg), description(d) {}
  ConfigEntry(std::string_view k, IntRef r, ConfigRange rg, std::string_view d)
      : key(k), kind(ConfigKind::kInt), ref(r), range(rg), description(d) {}
  ConfigEntry(std::string_view k, StringRef r, std::vector<std::string_view> c, std::string_view d)
      : key(k), kind(ConfigKind::kString), ref(r), choices(std::move(c)), description(d) {}

  std::string_view section() const { return key.substr(0, key.find('.')); }
  std::string_view name() const { return key.substr(key.find('.') + 1); }

  double& as_float(Config& c) const { return std::get<FloatRef>(ref)(c); }
  int& as_int(Config& c) const { return std::get<IntRef>(ref)(c); }
  std::string& as_string(Config& c) const { return std::get<StringRef>(ref)(c); }
  // The accessors take Config&; reading through them never writes.
  double as_float(const Config& c) const { return as_float(const_cast<Config&>(c)); }
  int as_int(const Config& c) const { return as_int(const_cast<Config&>(c)); }
  const std::string& as_string(const Config& c) const { return as_string(const_cast<Config&>(c)); }
};

// The key string and the accessor come from one spelling, so they cannot disagree:
// {UAVNAV_CONFIG_KEY(scenario, num_points), ConfigRange::closed(2, 200), "|P|, ..."}.
#define UAVNAV_CONFIG_KEY(section, name) \
#section "." #name, [](Config & c) -> auto& { return c.section.name; }

// Checks that involve several keys, run after every key is in range; throws ConfigError
// (config_inconsistent).
using ConfigCheck = void (*)(const Config&);

struct ConfigSection {
  std::string_view name;
  std::string_view description;
  std::vector<ConfigEntry> entries;  // every key "name.*", in the order files list them
  ConfigCheck check = nullptr;       // the section's cross-key rules, if any
};

// "inconsistent configuration: WHAT: RULE", the error of a cross-key check.
[[noreturn]] void config_inconsistent(const std::string& what, const std::string& rule);
// A value for such a message: the shortest text that reads back to it ("2e9", "0.7").
std::string config_number_text(double v);

// One row of the schema, for documentation and `uavnav config --describe`.
struct ConfigKeyInfo {
  std::string key;            // "section.name"
  std::string type;           // "float", "int", "string"
  std::string allowed;        // human-readable range or choices
  std::string description;    // with unit
  std::string default_value;  // the built-in default, as it is written in TOML
};

// Reading, writing and validating Config through a list of sections (docs/config.md has the
// rules). Every error is a ConfigError naming the key, the value and what is allowed.
class ConfigSchema {
 public:
  // Throws std::logic_error on a schema mistake: a key outside its section, a key twice.
  explicit ConfigSchema(std::vector<ConfigSection> sections);

  const std::vector<ConfigSection>& sections() const { return sections_; }
  std::vector<ConfigKeyInfo> describe() const;
  std::string to_toml(const Config& config) const;
  // Overlays a TOML document on `config` without validate (so overrides can repair a file).
  void merge_toml(Config& config, std::string_view toml_text, std::string_view source) const;
  // merge_toml of a file: at most 1 MiB and a regular file (not /dev/zero, not a FIFO).
  void merge_file(Config& config, const std::string& path) const;
  void apply_override(Config& config, std::string_view assignment) const;
  // Ranges and choices of every key, then each section's check, in section order.
  void validate(const Config& config) const;
  nlohmann::json to_json(const Config& config) const;
  // Over `config`; missing keys keep their value. Does not validate.
  void merge_json(Config& config, const nlohmann::json& json) const;
  bool equal(const Config& a, const Config& b) const;

 private:
  const ConfigEntry* find(std::string_view key) const;
  bool is_section(std::string_view name) const;
  std::string section_list() const;
  std::string join_names(std::string_view section) const;
  std::string suggestion(std::string_view key) const;
  [[noreturn]] void unknown_key(const std::string& where, std::string_view key) const;

  std::vector<ConfigSection> sections_;
};

// Refuses TOML text whose nesting would make a recursive parser overflow the stack, before it
// is parsed: more than `max_depth` levels of arrays and inline tables, or a dotted key or
// table header with more than `max_depth` parts. Throws ConfigError naming `source` and the
// line. Every TOML input (config files, --set, experiment files) passes through it.
void check_toml_nesting(std::string_view text, std::string_view source, int max_depth = 32);

}  // namespace uavnav
