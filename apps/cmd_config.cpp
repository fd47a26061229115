#include "commands.hpp"

namespace uavnav::cli {

void register_config_command(CLI::App& app) { (void)app; }

}  // namespace uavnav::cli
