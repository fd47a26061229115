// `uavnav config`: prints the configuration (defaults, or --config/--set applied) as TOML, or
// the schema as a table with --describe.
#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "config_options.hpp"
#include "uavnav/experiments/config_io.hpp"

namespace uavnav::cli {
namespace {

std::string describe_table() {
  const std::vector<std::string> header = {"key", "type", "allowed", "default", "description"};
  std::vector<std::vector<std::string>> rows = {header};
  for (const ConfigKeyInfo& k : config_schema()) {
    rows.push_back({k.key, k.type, k.allowed, k.default_value, k.description});
  }
  std::vector<std::size_t> width(header.size(), 0);
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
  }
  std::string out;
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t i = 0; i < row.size(); ++i) {
      line += row[i];
      if (i + 1 < row.size()) line += std::string(width[i] - row[i].size() + 2, ' ');
    }
    out += line + "\n";
  }
  return out;
}

}  // namespace

void register_config_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "config",
      "Print the complete configuration as TOML: the built-in defaults, or the result of "
      "--config and --set (validated). --describe lists every key.");
  auto options = std::make_shared<ConfigOptions>();
  auto describe = std::make_shared<bool>(false);
  add_config_options(command, *options);
  CLI::Option* describe_flag = command->add_flag(
      "--describe", *describe, "print the schema: key, type, allowed values, default, meaning");
  describe_flag->excludes("--config")->excludes("--set");
  command->callback([options, describe] {
    // Build the whole text first: on an error nothing reaches stdout.
    const std::string text = *describe ? describe_table() : config_to_toml(options->build());
    std::cout << text << std::flush;
  });
}

}  // namespace uavnav::cli
