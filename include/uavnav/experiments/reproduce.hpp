// `uavnav reproduce` and `uavnav sweep`: the paper's tables and figures over many seeds.
// Output directory layout (docs/reproduce.md):
//   jobs/<key>.json     one finished job each (resumability)
//   runs.json           every job's raw metrics, in canonical order
//   csv/<name>.csv      one per table and figure: axis_value,algorithm,metric,mean,ci95,n
//   training_curves.csv test return vs training episodes, per algorithm and seed
//   trajectories/*.json one test episode per algorithm at |P| = 14 (for the maps)
//   figures/*.png|pdf   drawn by scripts/plot_results.py from the CSVs
//   report.md           our numbers beside the paper's, and which claims they support
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "uavnav/experiments/aggregate.hpp"
#include "uavnav/experiments/experiment.hpp"
#include "uavnav/experiments/job_runner.hpp"

namespace uavnav::experiments {

struct ReproduceOptions {
  std::vector<std::string> experiments{"all"};  // names, or "all"
  std::vector<std::string> experiment_files;    // explicit files (sweep --config)
  std::string experiments_dir;                  // default: <data dir>/configs/experiments
  std::string data_dir;                         // default: data_dir() (configs/, scripts/)
  std::string out_dir;
  // Base seed: the seeds of a point are seed, seed + 1, ... Seeds 1-6 tuned the agents'
  // defaults (docs/agents.md), so the reproduction starts above them.
  std::uint64_t seed = 1001;
  int seeds = 0;  // 0: the experiment's budget
  int jobs = 0;   // threads; 0: all cores
  bool quick = false;
  bool plot = true;
  bool progress_bar = false;
  std::vector<std::string> overrides;  // applied to every point
  std::string base_config;             // TOML read once over the defaults: every point starts there
  std::string python = "python3";
};

// One job: trains (learning algorithms) and tests a policy; returns its raw result JSON
// (metrics averaged over the test episodes, training curve, optional trajectory).
nlohmann::json run_reproduction_job(const JobSpec& job);

// The exit status of a run whose data outputs are complete but whose figures are not (the
// plotting script failed, e.g. on a full disk); its final line names the missing figures.
inline constexpr int kPlotFailedStatus = 3;

// Runs everything and writes the output directory. Returns the process exit status: 0, or
// kPlotFailedStatus. Only MPI rank 0 writes the aggregated outputs.
int reproduce(const ReproduceOptions& options, const JobFunction& job_fn);

// Where the shipped experiment files (configs/experiments/) and the plotting script
// (scripts/plot_results.py) are, so that an installed, moved program finds them: the
// environment variable UAVNAV_DATA_DIR when set; else <executable>/../share/uavnav when it
// holds configs/experiments (an install); else the source tree the program was built from.
std::string data_dir();
// <data dir>/configs/experiments.
std::string default_experiments_dir(const std::string& data_dir_override = "");

}  // namespace uavnav::experiments
