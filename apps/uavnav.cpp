// uavnav: the command. Exit status 0 on success, 2 on usage, configuration or input errors,
// 1 on any other failure.
#include <cstdio>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/experiments/job_runner.hpp"

namespace {

int run(int argc, char** argv) {
  CLI::App app{
      "uavnav: UAV base stations relaying IoT data to an edge server; simulator and deep RL "
      "(Abedin et al., data freshness and energy-efficient UAV navigation)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "uavnav 0.2.0");
  uavnav::cli::register_config_command(app);
  uavnav::cli::register_link_commands(app);
  uavnav::cli::register_scenario_command(app);
  uavnav::cli::register_simulate_command(app);
  uavnav::cli::register_agent_commands(app);
  uavnav::cli::register_reproduce_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const uavnav::ConfigError& e) {
    std::cerr << "uavnav: configuration error: " << e.what() << "\n";
    return 2;
  } catch (const uavnav::InputError& e) {
    std::cerr << "uavnav: input error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "uavnav: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const int status = run(argc, argv);
  uavnav::experiments::mpi_finalize();
  return status;
}
