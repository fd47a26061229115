// `uavnav reproduce` and `uavnav sweep`: choose the experiments, plan and run their jobs,
// and write the output directory; the numbers come from aggregate.cpp, the text from
// report.cpp, the figures from plotting.cpp.
#include "uavnav/experiments/reproduce.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>
#include <thread>

#include "uavnav/core/atomic_file.hpp"
#include "uavnav/core/config_schema.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/process.hpp"
#include "uavnav/env/oracle.hpp"
#include "uavnav/experiments/aggregate.hpp"
#include "uavnav/experiments/config_io.hpp"
#include "uavnav/experiments/plotting.hpp"
#include "uavnav/experiments/report.hpp"
#include "uavnav/experiments/work_estimate.hpp"
#include "uavnav/rl/config_rules.hpp"
#include "uavnav/rl/dqn.hpp"

namespace uavnav::experiments {

namespace fs = std::filesystem;

std::string data_dir() {
  if (const char* env = std::getenv("UAVNAV_DATA_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "uavnav";
    if (fs::is_directory(installed / "configs" / "experiments", ec)) return installed.string();
  }
#ifdef UAVNAV_SOURCE_DIR
  return UAVNAV_SOURCE_DIR;
#else
  return ".";
#endif
}

std::string default_experiments_dir(const std::string& data_dir_override) {
  const std::string root = data_dir_override.empty() ? data_dir() : data_dir_override;
  return (fs::path(root) / "configs" / "experiments").string();
}

int reproduce(const ReproduceOptions& options, const JobFunction& job_fn) {
  if (options.out_dir.empty()) throw ConfigError("--out is required (the output directory)");
  const std::string dir = options.experiments_dir.empty()
                              ? default_experiments_dir(options.data_dir)
                              : options.experiments_dir;
  std::vector<ExperimentSpec> specs;
  if (!options.experiment_files.empty()) {
    for (const auto& f : options.experiment_files) specs.push_back(load_experiment(f));
  } else {
    const auto all = load_experiments(dir);
    const bool everything = std::find(options.experiments.begin(), options.experiments.end(),
                                      "all") != options.experiments.end();
    for (const auto& name : options.experiments) {
      if (name == "all") continue;
      bool found = false;
      for (const auto& s : all) found = found || s.name == name;
      if (!found) {
        std::string names;
        for (const auto& s : all) names += (names.empty() ? "" : ", ") + s.name;
        throw ConfigError("--experiments: '" + name + "' is not an experiment; allowed: all, " +
                          names);
      }
    }
    for (const auto& s : all) {
      if (everything || std::find(options.experiments.begin(), options.experiments.end(), s.name) !=
                            options.experiments.end()) {
        specs.push_back(s);
      }
    }
  }
  if (specs.empty()) throw ConfigError("no experiment selected");
  // Every point starts from this; read once, so a bad file fails before the output exists
  // (validated per point, where the overrides can still repair it).
  Config base;
  if (!options.base_config.empty()) uavnav_config_schema().merge_file(base, options.base_config);
  // Refuse a plan too large to hold before building it (each job is a full config).
  constexpr std::size_t kMaxJobs = 100000;
  std::size_t planned = 0, largest = 0;
  std::string largest_why;
  for (const auto& s : specs) {
    const Budget& budget = options.quick ? s.quick : s.budget;
    const std::size_t seeds = options.seeds > 0 ? static_cast<std::size_t>(options.seeds)
                                                : static_cast<std::size_t>(budget.seeds);
    const std::size_t jobs = s.values.size() * s.algorithms.size() * seeds;
    planned += jobs;
    if (jobs >= largest) {
      largest = jobs;
      // Name what made it large: the option given, or the experiment's own budget.
      largest_why = s.name + ": " + std::to_string(s.values.size()) + " values x " +
                    std::to_string(s.algorithms.size()) + " algorithms x " + std::to_string(seeds) +
                    " seeds (" +
                    (options.seeds > 0 ? "--seeds " + std::to_string(options.seeds)
                                       : std::string(options.quick ? "[quick]" : "[budget]") +
                                             " seeds = " + std::to_string(budget.seeds)) +
                    ")";
    }
  }
  if (planned > kMaxJobs) {
    throw ConfigError("the run would plan " + std::to_string(planned) + " jobs, more than the " +
                      std::to_string(kMaxJobs) + " allowed; the largest part is " + largest_why +
                      "; use fewer seeds, values or experiments");
  }
  if (options.quick) {
    for (const auto& s : specs) {
      if (s.has_quick) continue;
      std::fprintf(stderr,
                   "uavnav reproduce: %s has no [quick] section; quick budget: %d seeds, %d "
                   "training and %d test episodes\n",
                   s.name.c_str(), s.quick.seeds, s.quick.train_episodes, s.quick.test_episodes);
    }
  }
  const MpiContext& mpi = mpi_context();
  // One writer per output directory; checked before the first job, so that a bad --out
  // fails at once. Under MPI rank 0 holds it for the whole run.
  std::unique_ptr<DirectoryLock> lock;
  if (mpi.rank == 0) {
    lock = std::make_unique<DirectoryLock>(options.out_dir);
    remove_stale_temp_files(options.out_dir);
    remove_stale_temp_files((fs::path(options.out_dir) / "jobs").string());
  }

  std::vector<std::vector<JobSpec>> per_experiment;
  for (const auto& s : specs) {
    per_experiment.push_back(
        experiment_jobs(s, options.quick, options.seed, options.seeds, options.overrides, base));
  }
  const auto jobs = unique_jobs(per_experiment);
  // Every job's feasibility before the first runs (promise 11): a job that would be refused
  // when it starts (the oracle beyond its exact range, demonstrations that do not fit the
  // replay memory) fails the whole run now.
  WorkEstimate largest_work;
  double total_cpu_s = 0.0;
  for (const auto& job : jobs) {
    try {
      WorkEstimate work =
          estimate_episode_work(job.config, job.algorithm, search_candidates_of(job.algorithm));
      check_work(work, 1, std::cerr);  // refuses an episode that cannot finish
      total_cpu_s += work.episode_cpu_s * job.test_episodes;
      if (work.episode_cpu_s > largest_work.episode_cpu_s) largest_work = std::move(work);
      if (job.algorithm == "oracle") env::check_oracle_instance(job.config);
      if (is_learning_algorithm(job.algorithm)) {
        const rl::Algo algo = rl::parse_algo(trained_algorithm(job.algorithm));
        rl::check_demonstrations_fit(rl::agent_section(algo), rl::agent_config(job.config, algo),
                                     job.config.scenario.horizon_slots);
      }
    } catch (const ConfigError& e) {
      throw ConfigError("job " + job.description + ": " + e.what() + "; nothing was run");
    }
  }
  if (mpi.rank == 0 && total_cpu_s > kTellCpuS) {
    std::fprintf(stderr,
                 "uavnav reproduce: estimated work of the test episodes: up to %.3g CPU-hours "
                 "(most per episode: %s)\n",
                 total_cpu_s / 3600.0, largest_work.what.c_str());
  }

  RunnerOptions runner;
  runner.threads =
      options.jobs > 0 ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  runner.results_dir = (fs::path(options.out_dir) / "jobs").string();
  runner.progress_bar = options.progress_bar;
  if (mpi.rank == 0) {
    // No more threads than jobs run (the runner starts at most that many).
    const int threads = static_cast<int>(
        std::min<std::size_t>(static_cast<std::size_t>(runner.threads), jobs.size()));
    std::fprintf(stderr, "uavnav reproduce: %zu experiment(s), %zu jobs, up to %d thread(s)%s%s\n",
                 specs.size(), jobs.size(), threads,
                 mpi.active ? (", " + std::to_string(mpi.size) + " MPI ranks").c_str() : "",
                 options.quick ? ", quick budget" : "");
  }
  RunnerReport report;
  const auto results = run_jobs(jobs, job_fn, runner, &report);
  if (mpi.rank != 0) return 0;

  std::map<std::string, nlohmann::json> by_key;
  for (std::size_t i = 0; i < jobs.size(); ++i) by_key[jobs[i].key] = results[i];

  const fs::path out(options.out_dir);
  // Every run's raw metrics, in canonical job order.
  nlohmann::json runs = nlohmann::json::array();
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    nlohmann::json r = results[i];
    r.erase("trajectory");
    r.erase("training_curve");
    r["description"] = jobs[i].description;
    runs.push_back(std::move(r));
  }
  write_file_atomic((out / "runs.json").string(), runs.dump(1) + "\n");

  std::string md = report_header(options.quick, options.seed);
  nlohmann::json figure_index = nlohmann::json::array();
  for (std::size_t e = 0; e < specs.size(); ++e) {
    const auto& spec = specs[e];
    const auto series = aggregate(spec, per_experiment[e], by_key);
    if (spec.kind == "figure") {
      for (std::size_t m = 0; m < spec.metrics.size(); ++m) {
        write_file_atomic((out / "csv" / (spec.figures[m] + ".csv")).string(),
                          csv_for(series, spec.metrics[m]));
      }
    } else {
      write_file_atomic((out / "csv" / (spec.name + ".csv")).string(), csv_for(series, ""));
    }
    md += report_section(spec, per_experiment[e], by_key, series);
    for (auto& entry : figure_index_entries(spec)) figure_index.push_back(std::move(entry));
  }
  // What the plotting script draws, so that it needs nothing but the output directory.
  write_file_atomic((out / "csv" / "figures.json").string(), figure_index.dump(1) + "\n");

  // Training curves and trajectory maps: the largest scenario of the |P| sweep (or the last
  // point of the first experiment) — the paper's default setting.
  std::size_t curve_experiment = 0;
  for (std::size_t e = 0; e < specs.size(); ++e) {
    if (specs[e].axis == "scenario.num_points") curve_experiment = e;
  }
  {
    const auto& spec = specs[curve_experiment];
    const auto& ejobs = per_experiment[curve_experiment];
    std::string curves = "algorithm,seed_index,episode,test_return\n";
    for (const auto& algorithm : spec.algorithms) {
      for (const JobSpec* job : select_jobs(ejobs, spec, spec.values.size() - 1, algorithm)) {
        const auto& r = by_key.at(job->key);
        if (!r.contains("training_curve")) continue;
        for (const auto& row : r["training_curve"]) {
          curves += algorithm + "," + std::to_string(job->seed_index) + "," +
                    std::to_string(row.at("episode").get<int>()) + "," +
                    format_axis_value(row.at("test_return").get<double>()) + "\n";
        }
      }
    }
    write_file_atomic((out / "training_curves.csv").string(), curves);
    std::vector<std::string> trajectory_algorithms;
    for (const auto& job : ejobs) {
      const auto& r = by_key.at(job.key);
      if (!r.contains("trajectory")) continue;
      write_file_atomic((out / "trajectories" / (job.algorithm + ".json")).string(),
                        r["trajectory"].dump(1) + "\n");
      trajectory_algorithms.push_back(job.algorithm);
    }
    md += training_report_section(spec, trajectory_algorithms);
  }
  write_file_atomic((out / "report.md").string(), md);

  // Figures: drawn from the CSVs by the plotting script, when it can run here.
  PlotRequest plot;
  plot.out_dir = options.out_dir;
  plot.data_dir = options.data_dir.empty() ? data_dir() : options.data_dir;
  plot.python = options.python;
  plot.expected_figures = {"training_curves"};
  for (const auto& f : figure_index) plot.expected_figures.push_back(f["name"].get<std::string>());
  for (const auto& job : per_experiment[curve_experiment]) {
    if (job.record_trajectory) plot.expected_figures.push_back("trajectory_" + job.algorithm);
  }
  const PlotOutcome drawn =
      options.plot ? draw_figures(plot) : PlotOutcome{0, "not drawn (--no-plot)"};
  std::fprintf(stderr,
               "uavnav reproduce: %d jobs (%d already finished, %d run). Report: %s; figures: %s\n",
               report.total, report.skipped, report.ran, (out / "report.md").string().c_str(),
               drawn.figures_line.c_str());
  return drawn.status;
}

}  // namespace uavnav::experiments
