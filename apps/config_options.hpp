// The options every command that takes a configuration shares: --config FILE and
// --set KEY=VALUE (repeatable). Precedence: built-in defaults, then the file, then each
// --set in command-line order; the result is validated (docs/config.md).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "uavnav/core/config.hpp"

namespace uavnav::cli {

struct ConfigOptions {
  std::string path;                    // --config; empty: built-in defaults only
  std::vector<std::string> overrides;  // --set, in command-line order

  // make_config(path, overrides); throws ConfigError (exit status 2).
  Config build() const;
  // The same, with a command's --points applied last as scenario.num_points (0: none).
  Config build(int num_points) const;
};

// Adds --config and --set to `command`; `options` must outlive the parse.
void add_config_options(CLI::App* command, ConfigOptions& options);

// A --seed option: decimal digits only, 0 .. 2^64 - 1. Refuses "-1" (which would wrap),
// "2^64" and more, "1e26", "" and anything else with exit status 2.
CLI::Option* add_seed_option(CLI::App* command, std::uint64_t& seed, const std::string& help);

// A validator for a count written in decimal digits only (no sign, space, "0x" or empty
// text, which CLI11's integer parsing would take); the range is the option's own check.
CLI::Validator decimal_digits(const std::string& option);

// `--gap none|planner|oracle|planner,oracle` (experiments::parse_gap_references checks it).
CLI::Option* add_gap_option(CLI::App* command, std::string& gap);

// `--threads N` (0 = all cores) for `what`, whose output does not depend on N.
CLI::Option* add_threads_option(CLI::App* command, int& threads, const std::string& what);

}  // namespace uavnav::cli
