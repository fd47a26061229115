#include "config_options.hpp"

#include "uavnav/core/config_io.hpp"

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

}  // namespace uavnav::cli
