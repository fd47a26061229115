// Each subcommand of `uavnav` registers itself on the CLI11 app; its callback only parses
// arguments and calls a library function. Errors propagate as exceptions to main().
#pragma once

#include <CLI/CLI.hpp>

namespace uavnav::cli {

void register_config_command(CLI::App& app);      // cmd_config.cpp
void register_link_commands(CLI::App& app);       // cmd_link.cpp: link, propulsion
void register_scenario_command(CLI::App& app);    // cmd_scenario.cpp
void register_simulate_command(CLI::App& app);    // cmd_simulate.cpp
void register_agent_commands(CLI::App& app);      // cmd_agent.cpp: train, evaluate
void register_reproduce_commands(CLI::App& app);  // cmd_reproduce.cpp: reproduce, sweep

}  // namespace uavnav::cli
