#include "commands.hpp"

namespace uavnav::cli {

void register_reproduce_commands(CLI::App& app) { (void)app; }

}  // namespace uavnav::cli
