#include "commands.hpp"

namespace uavnav::cli {

void register_simulate_command(CLI::App& app) { (void)app; }

}  // namespace uavnav::cli
