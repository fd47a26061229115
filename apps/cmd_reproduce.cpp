#include <unistd.h>

#include <sstream>

#include "commands.hpp"
#include "config_options.hpp"
#include "uavnav/experiments/reproduce.hpp"

namespace uavnav::cli {
namespace {

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

void add_common(CLI::App* cmd, experiments::ReproduceOptions& o) {
  cmd->add_option("--out", o.out_dir, "Output directory (created; reruns resume)")->required();
  cmd->add_option("--seeds", o.seeds, "Seeds per experiment point (default: the file's budget)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--jobs,-j", o.jobs, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--data-dir", o.data_dir,
                  "Where configs/experiments and scripts/plot_results.py are (default: "
                  "UAVNAV_DATA_DIR, else the install's share/uavnav, else the source tree)");
  add_seed_option(cmd, o.seed,
                  "Base seed: a point's seeds are SEED, SEED+1, ... (1-3 tuned the defaults; "
                  "1001-1010 are validation seeds, docs/protocol.md)");
  cmd->add_flag("--quick", o.quick, "Small budget, for trying it out (minutes)");
  cmd->add_option("--set", o.overrides, "Override a config key at every point: KEY=VALUE");
  cmd->add_option("--base-config", o.base_config,
                  "TOML file read over the built-in defaults at every point, before the "
                  "experiment's own overrides and --set");
  cmd->add_flag("!--no-plot", o.plot, "Do not call the plotting script");
}

}  // namespace

void register_reproduce_commands(CLI::App& app) {
  static experiments::ReproduceOptions reproduce_options;
  static std::string experiment_list = "all";
  auto* reproduce = app.add_subcommand(
      "reproduce", "Reproduce the paper's tables and figures (Sec. VI) over many seeds");
  add_common(reproduce, reproduce_options);
  reproduce->add_option("--experiments", experiment_list,
                        "Comma-separated experiment names (table2,table3,fig3-7,fig8) or all");
  reproduce->add_option("--experiments-dir", reproduce_options.experiments_dir,
                        "Directory of experiment TOML files (default: configs/experiments)");
  reproduce->callback([] {
    reproduce_options.experiments = split_commas(experiment_list);
    reproduce_options.progress_bar = ::isatty(2) != 0;
    const int status = experiments::reproduce(reproduce_options, experiments::run_reproduction_job);
    if (status != 0) throw CLI::RuntimeError(status);
  });

  static experiments::ReproduceOptions sweep_options;
  auto* sweep = app.add_subcommand(
      "sweep", "Run any experiment file (same format as configs/experiments/*.toml)");
  add_common(sweep, sweep_options);
  sweep->add_option("--config", sweep_options.experiment_files, "Experiment TOML file(s)")
      ->required()
      ->check(CLI::ExistingFile);
  sweep->callback([] {
    sweep_options.progress_bar = ::isatty(2) != 0;
    const int status = experiments::reproduce(sweep_options, experiments::run_reproduction_job);
    if (status != 0) throw CLI::RuntimeError(status);
  });
}

}  // namespace uavnav::cli
