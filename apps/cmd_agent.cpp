#include "commands.hpp"

namespace uavnav::cli {

void register_agent_commands(CLI::App& app) { (void)app; }

}  // namespace uavnav::cli
