#include "commands.hpp"

namespace uavnav::cli {

void register_scenario_command(CLI::App& app) { (void)app; }

}  // namespace uavnav::cli
