// The configuration engine: TOML and JSON I/O, --set overrides, range checks and
// suggestions, over whatever sections a schema is given (config_schema.hpp). No key is named
// here; the layers own them.
#include "uavnav/core/config_schema.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "uavnav/core/atomic_file.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/format.hpp"

static_assert(TOML_EXCEPTIONS, "config_schema.cpp expects toml++ to report errors by exception");

namespace uavnav {
namespace {

// ---------------------------------------------------------------------------------------
// Formatting.

// Shortest text that reads back to the same double (std::to_chars round-trips).
std::string shortest(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s = shortest_double(v);
  // "2e+09" -> "2e9": the same value, easier to read (TOML accepts both).
  const std::size_t e = s.find('e');
  if (e != std::string::npos) {
    std::size_t digits = e + 1;
    std::string exponent;
    if (s[digits] == '-') exponent += s[digits++];
    if (s[digits] == '+') ++digits;
    while (digits + 1 < s.size() && s[digits] == '0') ++digits;
    s = s.substr(0, e + 1) + exponent + s.substr(digits);
  }
  return s;
}

// As a TOML float: "2000" would read back as an integer.
std::string toml_float(double v) {
  std::string s = shortest(v);
  if (s.find_first_of(".eni") == std::string::npos) s += ".0";
  return s;
}

// Bytes from a file or the command line, made safe to print: control and non-ASCII bytes
// as \xNN, long text cut.
std::string printable(std::string_view text, std::size_t max_len = 80) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (out.size() >= max_len) {
      out += "...";
      break;
    }
    const auto ch = static_cast<unsigned char>(text[i]);
    if (ch >= 0x20 && ch < 0x7f) {
      out += static_cast<char>(ch);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", ch);
      out += buf;
    }
  }
  return out;
}

std::string quote_text(std::string_view text) { return std::string("\"") + printable(text) + "\""; }

// A TOML basic string (our strings are choices, but escape anyway).
std::string toml_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto ch = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (ch < 0x20 || ch == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04X", ch);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string type_name(ConfigKind kind) {
  switch (kind) {
    case ConfigKind::kFloat:
      return "float";
    case ConfigKind::kInt:
      return "int";
    case ConfigKind::kString:
      return "string";
  }
  return "?";
}

// Bounds up to ten million in full ("100000"), larger ones as "1e12".
std::string bound_text(double v) {
  if (v == std::floor(v) && std::fabs(v) <= 1e7) return std::to_string(static_cast<long>(v));
  return shortest(v);
}

std::string allowed_text(const ConfigEntry& e) {
  if (e.kind == ConfigKind::kString) {
    std::string s = "one of";
    for (std::size_t i = 0; i < e.choices.size(); ++i) {
      s += (i == 0 ? " " : ", ");
      s += '"';
      s += e.choices[i];
      s += '"';
    }
    return s;
  }
  return std::string(e.kind == ConfigKind::kInt ? "integer" : "float") + " in " +
         (e.range.lo_open ? "(" : "[") + bound_text(e.range.lo) + ", " + bound_text(e.range.hi) +
         (e.range.hi_open ? ")" : "]");
}

std::string value_text(const ConfigEntry& e, const Config& c) {
  switch (e.kind) {
    case ConfigKind::kFloat:
      return toml_float(e.as_float(c));
    case ConfigKind::kInt:
      return std::to_string(e.as_int(c));
    case ConfigKind::kString:
      return toml_string(e.as_string(c));
  }
  return "";
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// ---------------------------------------------------------------------------------------
// Values from TOML, JSON and the command line, and their assignment through the schema.

struct Value {
  enum class Type { kInt, kFloat, kString, kOther } type = Type::kOther;
  std::int64_t i = 0;
  double d = 0.0;
  std::string s;  // the string, or for kOther what it is ("a boolean", "an array")

  std::string text() const {
    switch (type) {
      case Type::kInt:
        return std::to_string(i);
      case Type::kFloat:
        return shortest(d);
      case Type::kString:
        return quote_text(s);
      case Type::kOther:
        return s;
    }
    return "";
  }
};

Value int_value(std::int64_t i) {
  Value v;
  v.type = Value::Type::kInt;
  v.i = i;
  return v;
}
Value float_value(double d) {
  Value v;
  v.type = Value::Type::kFloat;
  v.d = d;
  return v;
}
Value string_value(std::string s) {
  Value v;
  v.type = Value::Type::kString;
  v.s = std::move(s);
  return v;
}
Value other_value(std::string what) {
  Value v;
  v.s = std::move(what);
  return v;
}

Value from_toml(const toml::node& node) {
  if (const auto* p = node.as_integer()) return int_value(p->get());
  if (const auto* p = node.as_floating_point()) return float_value(p->get());
  if (const auto* p = node.as_string()) return string_value(p->get());
  if (const auto* p = node.as_boolean()) {
    return other_value(std::string("a boolean (") + (p->get() ? "true" : "false") + ")");
  }
  if (node.is_array()) return other_value("an array");
  if (node.is_table()) return other_value("a table");
  if (node.is_date()) return other_value("a date");
  if (node.is_time()) return other_value("a time");
  if (node.is_date_time()) return other_value("a date-time");
  return other_value("an unsupported value");
}

Value from_json(const nlohmann::json& j) {
  if (j.is_number_unsigned()) {
    const auto u = j.get<std::uint64_t>();
    if (u <= static_cast<std::uint64_t>(INT64_MAX)) return int_value(static_cast<std::int64_t>(u));
    return float_value(static_cast<double>(u));  // out of every int range anyway
  }
  if (j.is_number_integer()) return int_value(j.get<std::int64_t>());
  if (j.is_number_float()) return float_value(j.get<double>());
  if (j.is_string()) return string_value(j.get<std::string>());
  if (j.is_boolean()) return other_value(std::string("a boolean (") + j.dump() + ")");
  if (j.is_null()) return other_value("null");
  if (j.is_array()) return other_value("an array");
  return other_value("an object");
}

std::string key_is(const ConfigEntry& e, const std::string& value) {
  return "key '" + std::string(e.key) + "' = " + value;
}

[[noreturn]] void refuse(const std::string& where, const ConfigEntry& e, const std::string& value,
                         const std::string& reason) {
  throw ConfigError(where + key_is(e, value) + ": " + reason + "; allowed: " + allowed_text(e));
}

void check_number(const std::string& where, const ConfigEntry& e, double x,
                  const std::string& text) {
  if (!std::isfinite(x)) refuse(where, e, text, "not a finite number");
  if (!e.range.contains(x)) refuse(where, e, text, "out of range");
}

void check_choice(const std::string& where, const ConfigEntry& e, const std::string& s) {
  if (std::find(e.choices.begin(), e.choices.end(), s) == e.choices.end()) {
    refuse(where, e, quote_text(s), "not a valid choice");
  }
}

void assign(Config& c, const ConfigEntry& e, const Value& v, const std::string& where) {
  using T = Value::Type;
  switch (e.kind) {
    case ConfigKind::kFloat: {
      if (v.type != T::kInt && v.type != T::kFloat) {
        refuse(where, e, v.text(), "wrong type, expected a number");
      }
      const double x = v.type == T::kInt ? static_cast<double>(v.i) : v.d;
      check_number(where, e, x, v.text());
      e.as_float(c) = x + 0.0;  // -0.0 becomes +0.0, so the TOML text round-trips
      return;
    }
    case ConfigKind::kInt: {
      if (v.type == T::kInt) {
        // Compare as int64 first: a huge value must not wrap when converted.
        if (v.i < static_cast<std::int64_t>(e.range.lo) ||
            v.i > static_cast<std::int64_t>(e.range.hi) ||
            !e.range.contains(static_cast<double>(v.i))) {
          refuse(where, e, v.text(), "out of range");
        }
        e.as_int(c) = static_cast<int>(v.i);
        return;
      }
      if (v.type == T::kFloat) {
        if (!std::isfinite(v.d)) refuse(where, e, v.text(), "not a finite number");
        if (v.d != std::floor(v.d)) refuse(where, e, v.text(), "not an integer");
        if (!e.range.contains(v.d)) refuse(where, e, v.text(), "out of range");
        e.as_int(c) = static_cast<int>(v.d);
        return;
      }
      refuse(where, e, v.text(), "wrong type, expected an integer");
    }
    case ConfigKind::kString: {
      if (v.type != T::kString) refuse(where, e, v.text(), "wrong type, expected a string");
      check_choice(where, e, v.s);
      e.as_string(c) = v.s;
      return;
    }
  }
}

std::string location(std::string_view source, const toml::source_region& region) {
  std::string s(printable(source, 200));
  if (region.begin.line > 0) {
    s += ":" + std::to_string(region.begin.line) + ":" + std::to_string(region.begin.column);
  }
  return s + ": ";
}

std::string_view trim(std::string_view s);

// Line `line` (1-based) of `text`, without its end of line.
std::string_view source_line(std::string_view text, std::size_t line) {
  std::size_t begin = 0;
  for (std::size_t k = 1; k < line && begin != std::string_view::npos; ++k) {
    begin = text.find('\n', begin);
    if (begin != std::string_view::npos) ++begin;
  }
  if (begin == std::string_view::npos || begin > text.size()) return {};
  const std::size_t end = text.find('\n', begin);
  return text.substr(begin, end == std::string_view::npos ? text.size() - begin : end - begin);
}

toml::table parse_toml(std::string_view text, std::string_view source) {
  check_toml_nesting(text, source);
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const std::string_view what = e.description();
    if (what.find("cannot redefine existing") != std::string_view::npos) {
      // toml++ garbles a quoted key in this message ('"gagagamma" ' for "gagamma"): the key
      // as written on its line instead.
      const std::string_view line = source_line(text, e.source().begin.line);
      const std::string_view key = trim(line.substr(0, line.find('=')));
      throw ConfigError(location(source, e.source()) + "malformed TOML: the key " +
                        printable(key, 100) +
                        " is defined twice (TOML allows each key once per table)");
    }
    throw ConfigError(location(source, e.source()) + "malformed TOML: " + printable(what, 200));
  }
}

// Reads a config file; capped, and only a regular file, so that --config /dev/zero or a FIFO
// fails at once instead of filling memory or blocking.
std::string read_config_file(const std::string& path) {
  try {
    return read_file(path, std::size_t{1} << 20);
  } catch (const InputError& e) {
    throw ConfigError(std::string("config file: ") + printable(e.what(), 300));
  }
}

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Errors for the layers' checks.

void config_inconsistent(const std::string& what, const std::string& rule) {
  throw ConfigError("inconsistent configuration: " + what + ": " + rule);
}

std::string config_number_text(double v) { return shortest(v); }

// ---------------------------------------------------------------------------------------
// The schema.

ConfigSchema::ConfigSchema(std::vector<ConfigSection> sections) : sections_(std::move(sections)) {
  std::set<std::string_view> names, keys;
  for (const ConfigSection& s : sections_) {
    if (!names.insert(s.name).second)
      throw std::logic_error("config schema: section [" + std::string(s.name) + "] twice");
    for (const ConfigEntry& e : s.entries) {
      if (e.section() != s.name || e.key.find('.') == std::string_view::npos)
        throw std::logic_error("config schema: key '" + std::string(e.key) + "' in section [" +
                               std::string(s.name) + "]");
      if (!keys.insert(e.key).second)
        throw std::logic_error("config schema: key '" + std::string(e.key) + "' twice");
    }
  }
}

const ConfigEntry* ConfigSchema::find(std::string_view key) const {
  for (const ConfigSection& s : sections_) {
    for (const ConfigEntry& e : s.entries) {
      if (e.key == key) return &e;
    }
  }
  return nullptr;
}

bool ConfigSchema::is_section(std::string_view name) const {
  return std::any_of(sections_.begin(), sections_.end(),
                     [&](const ConfigSection& s) { return s.name == name; });
}

std::string ConfigSchema::join_names(std::string_view section) const {
  std::string s;
  for (const ConfigSection& sec : sections_) {
    if (sec.name != section) continue;
    for (const ConfigEntry& e : sec.entries) {
      if (!s.empty()) s += ", ";
      s += e.name();
    }
  }
  return s;
}

std::string ConfigSchema::section_list() const {
  std::string s;
  for (const ConfigSection& sec : sections_) {
    if (!s.empty()) s += ", ";
    s += '[';  // appended piece by piece: GCC 12 warns (-Wrestrict) on "[" + std::string
    s += sec.name;
    s += ']';
  }
  return s;
}

// " (did you mean 'x'?)" for a near miss or the same name in another section; else "".
std::string ConfigSchema::suggestion(std::string_view key) const {
  if (key.size() > 200) return "";
  const std::string_view name =
      key.substr(key.find('.') == std::string_view::npos ? 0 : key.find('.') + 1);
  const ConfigEntry* best = nullptr;
  std::size_t best_distance = 3;  // more than two edits is not a typo
  for (const ConfigSection& sec : sections_) {
    for (const ConfigEntry& e : sec.entries) {
      std::size_t d = edit_distance(key, e.key);
      if (e.name() == name) d = std::min<std::size_t>(d, 1);
      if (d < best_distance) {
        best_distance = d;
        best = &e;
      }
    }
  }
  return best == nullptr ? "" : " (did you mean '" + std::string(best->key) + "'?)";
}

void ConfigSchema::unknown_key(const std::string& where, std::string_view key) const {
  const std::size_t dot = key.find('.');
  if (dot == std::string_view::npos) {
    throw ConfigError(where + "unknown key '" + printable(key) +
                      "': keys are written section.name; sections: " + section_list() +
                      suggestion(key));
  }
  const std::string_view section = key.substr(0, dot);
  if (!is_section(section)) {
    throw ConfigError(where + "unknown key '" + printable(key) + "': no section [" +
                      printable(section) + "]; sections: " + section_list() + suggestion(key));
  }
  throw ConfigError(where + "unknown key '" + printable(key) + "'; valid keys of [" +
                    std::string(section) + "]: " + join_names(section) + suggestion(key));
}

std::vector<ConfigKeyInfo> ConfigSchema::describe() const {
  const Config defaults;
  std::vector<ConfigKeyInfo> info;
  for (const ConfigSection& sec : sections_) {
    for (const ConfigEntry& e : sec.entries) {
      info.push_back({std::string(e.key), type_name(e.kind), allowed_text(e),
                      std::string(e.description), value_text(e, defaults)});
    }
  }
  return info;
}

std::string ConfigSchema::to_toml(const Config& config) const {
  std::string out =
      "# uavnav configuration: every parameter, defaults from the paper's Table I and the\n"
      "# docs/model.md. Read with --config FILE.toml; override one value with\n"
      "# --set section.key=value. `uavnav config --describe` lists the keys.\n";
  for (const ConfigSection& section : sections_) {
    out += "\n[" + std::string(section.name) + "]  # " + std::string(section.description) + "\n";
    for (const ConfigEntry& e : section.entries) {
      out += "# " + std::string(e.description) + "; " + allowed_text(e) + "\n";
      out += std::string(e.name()) + " = " + value_text(e, config) + "\n";
    }
  }
  return out;
}

void ConfigSchema::merge_toml(Config& config, std::string_view text,
                              std::string_view source) const {
  const toml::table root = parse_toml(text, source);
  for (const auto& [section_key, section_node] : root) {
    const std::string section(section_key.str());
    const std::string where = location(source, section_key.source());
    const toml::table* table = section_node.as_table();
    if (table == nullptr) {
      if (is_section(section)) {
        throw ConfigError(where + "'" + section + "' must be a table ([" + section + "]), not " +
                          from_toml(section_node).text());
      }
      unknown_key(where, section);
    }
    if (!is_section(section)) {
      throw ConfigError(where + "unknown section [" + printable(section) +
                        "]; sections: " + section_list() + suggestion(section));
    }
    for (const auto& [name_key, node] : *table) {
      const std::string key = section + "." + std::string(name_key.str());
      const ConfigEntry* entry = find(key);
      if (entry == nullptr) unknown_key(location(source, name_key.source()), key);
      assign(config, *entry, from_toml(node), location(source, node.source()));
    }
  }
}

void ConfigSchema::merge_file(Config& config, const std::string& path) const {
  merge_toml(config, read_config_file(path), path);
}

void ConfigSchema::apply_override(Config& config, std::string_view assignment) const {
  const std::string where = "--set " + printable(assignment) + ": ";
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos) {
    throw ConfigError(where + "expected KEY=VALUE, e.g. scenario.num_points=14");
  }
  const std::string_view key = trim(assignment.substr(0, eq));
  const std::string_view text = trim(assignment.substr(eq + 1));
  const ConfigEntry* entry = find(key);
  if (entry == nullptr) unknown_key(where, key);

  Value value;
  bool parsed = false;
  try {
    const std::string line = "v = " + std::string(text);
    check_toml_nesting(line, "--set " + std::string(key));
    const toml::table t = toml::parse(std::string_view(line), std::string_view("--set"));
    // One value only: "1\n[agent]\n..." must not smuggle in more.
    if (t.size() == 1 && t.contains("v")) {
      value = from_toml(*t.get("v"));
      parsed = true;
    }
  } catch (const toml::parse_error&) {
  }
  if (entry->kind == ConfigKind::kString && (!parsed || value.type != Value::Type::kString)) {
    value = string_value(std::string(text));  // bare word: --set mdp.observation=paper
  } else if (!parsed) {
    refuse(where, *entry, quote_text(text), "not a TOML value");
  }
  assign(config, *entry, value, where);
}

void ConfigSchema::validate(const Config& config) const {
  const std::string where;
  for (const ConfigSection& sec : sections_) {
    for (const ConfigEntry& e : sec.entries) {
      switch (e.kind) {
        case ConfigKind::kFloat:
          check_number(where, e, e.as_float(config), shortest(e.as_float(config)));
          break;
        case ConfigKind::kInt:
          check_number(where, e, e.as_int(config), std::to_string(e.as_int(config)));
          break;
        case ConfigKind::kString:
          check_choice(where, e, e.as_string(config));
          break;
      }
    }
  }
  for (const ConfigSection& sec : sections_) {
    if (sec.check != nullptr) sec.check(config);
  }
}

nlohmann::json ConfigSchema::to_json(const Config& config) const {
  nlohmann::json j = nlohmann::json::object();
  for (const ConfigSection& sec : sections_) {
    for (const ConfigEntry& e : sec.entries) {
      nlohmann::json& slot = j[std::string(e.section())][std::string(e.name())];
      switch (e.kind) {
        case ConfigKind::kFloat:
          slot = e.as_float(config);
          break;
        case ConfigKind::kInt:
          slot = e.as_int(config);
          break;
        case ConfigKind::kString:
          slot = e.as_string(config);
          break;
      }
    }
  }
  return j;
}

void ConfigSchema::merge_json(Config& config, const nlohmann::json& json) const {
  const std::string where = "config JSON: ";
  if (!json.is_object()) {
    throw ConfigError(where + "expected an object of sections, got " + from_json(json).text());
  }
  for (const auto& [section, body] : json.items()) {
    if (!is_section(section)) {
      throw ConfigError(where + "unknown section '" + printable(section) +
                        "'; sections: " + section_list() + suggestion(section));
    }
    if (!body.is_object()) {
      throw ConfigError(where + "section '" + section + "' must be an object, not " +
                        from_json(body).text());
    }
    for (const auto& [name, value] : body.items()) {
      const std::string key = section + "." + name;
      const ConfigEntry* entry = find(key);
      if (entry == nullptr) unknown_key(where, key);
      assign(config, *entry, from_json(value), where);
    }
  }
}

bool ConfigSchema::equal(const Config& a, const Config& b) const {
  for (const ConfigSection& sec : sections_) {
    for (const ConfigEntry& e : sec.entries) {
      switch (e.kind) {
        case ConfigKind::kFloat:
          if (e.as_float(a) != e.as_float(b)) return false;
          break;
        case ConfigKind::kInt:
          if (e.as_int(a) != e.as_int(b)) return false;
          break;
        case ConfigKind::kString:
          if (e.as_string(a) != e.as_string(b)) return false;
          break;
      }
    }
  }
  return true;
}

// ---------------------------------------------------------------------------------------
// TOML safety.

void check_toml_nesting(std::string_view text, std::string_view source, int max_depth) {
  int depth = 0;      // open [ and { outside strings
  int key_parts = 1;  // parts of the dotted key or header being read
  int line = 1;
  bool in_key = true;      // reading a key: line start, a header, after '{' or ','
  bool line_start = true;  // only whitespace and '[' so far on this line
  const auto refuse = [&](const std::string& what) {
    throw ConfigError(std::string(printable(source, 200)) + ":" + std::to_string(line) + ": " +
                      what + " (at most " + std::to_string(max_depth) + " allowed)");
  };
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      key_parts = 1;
      in_key = depth == 0 || in_key;
      line_start = true;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') continue;
    const bool header = c == '[' && line_start;  // [table] or [[array of tables]]
    line_start = line_start && c == '[';
    if (c == '#') {  // comment to the end of the line
      while (i + 1 < n && text[i + 1] != '\n') ++i;
      continue;
    }
    if (c == '"' || c == '\'') {  // basic, literal and multi-line strings
      const bool triple = i + 2 < n && text[i + 1] == c && text[i + 2] == c;
      const std::size_t quote = triple ? 3 : 1;
      i += quote;
      for (; i < n; ++i) {
        if (text[i] == '\n') ++line;
        if (c == '"' && text[i] == '\\') {
          ++i;
          continue;
        }
        if (text[i] == c && (!triple || (i + 2 < n && text[i + 1] == c && text[i + 2] == c))) {
          i += quote - 1;
          break;
        }
      }
      continue;
    }
    if (c == '[' || c == '{') {
      if (++depth > max_depth) refuse("arrays, inline tables or headers nested too deeply");
      in_key = c == '{' || header;
      key_parts = 1;
    } else if (c == ']' || c == '}') {
      depth = depth > 0 ? depth - 1 : 0;
    } else if (c == ',') {
      key_parts = 1;
      in_key = true;
    } else if (c == '=') {
      in_key = false;
      key_parts = 1;
    } else if (c == '.' && in_key) {
      if (++key_parts > max_depth) refuse("a dotted key or table header with too many parts");
    }
  }
}

}  // namespace uavnav
