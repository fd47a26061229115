#include "config_options.hpp"

#include <charconv>
#include <system_error>

#include "uavnav/experiments/config_io.hpp"

namespace uavnav::cli {

Config ConfigOptions::build() const { return make_config(path, overrides); }

Config ConfigOptions::build(int num_points) const {
  if (num_points <= 0) return build();
  std::vector<std::string> all = overrides;
  all.push_back("scenario.num_points=" + std::to_string(num_points));
  return make_config(path, all);
}

void add_config_options(CLI::App* command, ConfigOptions& options) {
  command->add_option("--config", options.path, "TOML file read over the built-in defaults")
      ->type_name("FILE");
  // One value per occurrence, so that --set never swallows a positional argument.
  command
      ->add_option("--set", options.overrides,
                   "override one key, e.g. --set scenario.num_points=6 (repeatable; applied "
                   "after --config, in order)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
}

CLI::Option* add_gap_option(CLI::App* command, std::string& gap) {
  return command
      ->add_option("--gap", gap,
                   "also run the planner and/or the oracle on the same test episodes and print "
                   "the paired gap to each: none | planner | oracle | planner,oracle "
                   "(docs/planner.md)")
      ->capture_default_str();
}

CLI::Option* add_threads_option(CLI::App* command, int& threads, const std::string& what) {
  return command
      ->add_option("--threads", threads,
                   "threads for " + what + "; 0 = all cores; the output does not depend on it")
      ->check(CLI::Range(0, 4096))
      ->capture_default_str();
}

CLI::Validator decimal_digits(const std::string& option) {
  return CLI::Validator(
      [option](std::string& text) -> std::string {
        const bool ok = !text.empty() && text.size() <= 10 &&
                        text.find_first_not_of("0123456789") == std::string::npos;
        return ok ? ""
                  : option + " = '" + text.substr(0, 40) +
                        "': must be a whole number written in decimal digits only";
      },
      "N");
}

CLI::Option* add_seed_option(CLI::App* command, std::uint64_t& seed, const std::string& help) {
  const CLI::Validator digits(
      [](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const bool all_digits = !text.empty() && text.size() <= 20 &&
                                text.find_first_not_of("0123456789") == std::string::npos;
        const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
        if (!all_digits || r.ec != std::errc() || r.ptr != text.data() + text.size()) {
          return "--seed = '" + text.substr(0, 40) +
                 "': must be a whole number in 0 .. 18446744073709551615 (decimal digits only)";
        }
        return "";
      },
      "SEED");
  return command->add_option("--seed", seed, help)->check(digits)->capture_default_str();
}

}  // namespace uavnav::cli
