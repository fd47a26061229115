// uavnav: the command. Exit status 0 on success, 2 on usage, configuration or input errors,
// 1 on any other failure.
#include <cstdio>
#include <exception>
#include <iostream>
#include <new>

#include "commands.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/version.hpp"
#include "uavnav/experiments/job_runner.hpp"
#include "uavnav/rl/simd_kernels.hpp"

namespace {

int run(int argc, char** argv) {
  CLI::App app{
      "uavnav: UAV base stations relaying IoT data to an edge server; simulator and deep RL "
      "(Abedin et al., data freshness and energy-efficient UAV navigation)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "uavnav " UAVNAV_VERSION);
  uavnav::cli::register_config_command(app);
  uavnav::cli::register_link_commands(app);
  uavnav::cli::register_scenario_command(app);
  uavnav::cli::register_simulate_command(app);
  uavnav::cli::register_agent_commands(app);
  uavnav::cli::register_reproduce_commands(app);
  try {
    uavnav::rl::detail::selected_simd_level();  // a bad UAVNAV_SIMD, before anything is written
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {  // a command's own non-zero status (reproduce: 3)
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const uavnav::ConfigError& e) {
    std::cerr << "uavnav: configuration error: " << e.what() << "\n";
    return 2;
  } catch (const uavnav::InputError& e) {
    std::cerr << "uavnav: input error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "uavnav: error: out of memory; lower the sizes of the run (agent.replay_capacity, "
                 "agent.hidden_units, agent.hidden_layers, --seeds, --episodes)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "uavnav: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

// Every result printed to stdout must have reached it: a full disk or a closed pipe is an
// error, not a silent truncation.
int check_stdout(int status) {
  std::cout.flush();
  const bool failed = !std::cout.good() || std::fflush(stdout) != 0 || std::ferror(stdout) != 0;
  if (failed) {
    std::fprintf(stderr,
                 "uavnav: error: writing the output to stdout failed (disk full or "
                 "closed pipe?); the output is incomplete\n");
    return status == 0 ? 1 : status;
  }
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  const int status = check_stdout(run(argc, argv));
  uavnav::experiments::mpi_finalize();
  return status;
}
