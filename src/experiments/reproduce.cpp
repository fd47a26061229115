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
#include "uavnav/core/error.hpp"
#include "uavnav/core/process.hpp"
#include "uavnav/experiments/verdict.hpp"

namespace uavnav::experiments {
namespace {

namespace fs = std::filesystem;

std::string fmt(double v, int digits = 4) {
  if (!std::isfinite(v)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

// Shortest text that reads back to the same double (CSV values are exact).
std::string exact(double v) { return format_axis_value(v); }

double metric_of(const nlohmann::json& result, const std::string& metric) {
  const auto& m = result.at("metrics");
  if (!m.contains(metric)) throw InputError("job result has no metric '" + metric + "'");
  return m.at(metric).get<double>();
}

std::vector<const JobSpec*> select_jobs(const std::vector<JobSpec>& jobs,
                                        const ExperimentSpec& spec, std::size_t value_index,
                                        const std::string& algorithm) {
  // experiment_jobs order: value-major, then algorithm, then seed.
  std::vector<const JobSpec*> out;
  const std::size_t per_value = jobs.size() / spec.values.size();
  for (std::size_t k = value_index * per_value; k < (value_index + 1) * per_value; ++k) {
    if (jobs[k].algorithm == algorithm) out.push_back(&jobs[k]);
  }
  return out;
}

// One value per seed of `metric` for `algorithm` at axis point `value_index`, seed order.
std::vector<double> seed_values(const ExperimentSpec& spec, const std::vector<JobSpec>& jobs,
                                const std::map<std::string, nlohmann::json>& results,
                                std::size_t value_index, const std::string& algorithm,
                                const std::string& metric) {
  std::vector<double> out;
  for (const JobSpec* job : select_jobs(jobs, spec, value_index, algorithm)) {
    out.push_back(metric_of(results.at(job->key), metric));
  }
  return out;
}

std::size_t value_index_of(const ExperimentSpec& spec, double axis_value) {
  return static_cast<std::size_t>(std::find(spec.values.begin(), spec.values.end(), axis_value) -
                                  spec.values.begin());
}

// The baseline with the best mean over seeds of raw `metric` at point `value_index` (ties:
// the first listed), or "" when the experiment has none. Raw, not normalised: Table III
// divides each algorithm by its own last value.
std::string strongest_baseline(const ExperimentSpec& spec, const std::vector<JobSpec>& jobs,
                               const std::map<std::string, nlohmann::json>& results,
                               std::size_t value_index, const std::string& metric) {
  std::string best;
  double best_mean = 0.0;
  const double sign = lower_is_better(metric) ? -1.0 : 1.0;
  for (const auto& a : spec.algorithms) {
    if (is_learning_algorithm(a) || is_reference_algorithm(a)) continue;
    const MeanCi m = mean_ci95(seed_values(spec, jobs, results, value_index, a, metric));
    if (m.n == 0) continue;
    if (best.empty() || sign * m.mean > sign * best_mean) {
      best = a;
      best_mean = m.mean;
    }
  }
  return best;
}

// Agents against baselines: the words say which is better, not whether a claim holds.
const char* comparison_word(Outcome outcome) {
  switch (outcome) {
    case Outcome::kSupported:
      return "agent better";
    case Outcome::kContradicted:
      return "baseline better";
    case Outcome::kInconclusive:
      break;
  }
  return "inconclusive";
}

// Markdown table cells must not contain a bare '|' (as in "|P|").
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string pm(const MeanCi& v) { return fmt(v.mean) + " ± " + fmt(v.ci95_half_width, 2); }

const SeriesPoint* find_point(const std::vector<SeriesPoint>& series, double axis,
                              const std::string& algorithm, const std::string& metric) {
  for (const auto& p : series) {
    if (p.axis_value == axis && p.algorithm == algorithm && p.metric == metric) return &p;
  }
  return nullptr;
}

std::string csv_for(const std::vector<SeriesPoint>& series, const std::string& metric) {
  std::string out = "axis_value,algorithm,metric,mean,ci95,n\n";
  for (const auto& p : series) {
    if (!metric.empty() && p.metric != metric) continue;
    out += exact(p.axis_value) + "," + p.algorithm + "," + p.metric + "," + exact(p.value.mean) +
           "," + exact(p.value.ci95_half_width) + "," + std::to_string(p.value.n) + "\n";
  }
  return out;
}

std::string report_section(const ExperimentSpec& spec, const std::vector<JobSpec>& jobs,
                           const std::map<std::string, nlohmann::json>& results,
                           const std::vector<SeriesPoint>& series) {
  std::ostringstream md;
  md << "## " << spec.name << ": " << spec.title << "\n\n";
  md << "Source: `" << fs::path(spec.source_path).filename().string() << "`; sweep `" << spec.axis
     << "`; mean ± 95% CI over " << (series.empty() ? 0 : series.front().value.n)
     << " seeds (each the mean of its test episodes).";
  if (spec.normalise_by_last)
    md << " Normalised by the value at the last axis point, as the paper.";
  md << "\n\n";
  for (std::size_t m = 0; m < spec.metrics.size(); ++m) {
    const std::string& metric = spec.metrics[m];
    const std::string label = spec.metric_labels.empty() ? metric : spec.metric_labels[m];
    if (spec.kind == "figure") {
      md << "### " << spec.figures[m] << ": " << label << "\n\n![" << spec.figures[m]
         << "](figures/" << spec.figures[m] << ".png)\n\n";
    } else {
      md << "### " << label << "\n\n";
    }
    const auto paper_it = spec.paper_values.find(metric);
    md << "| " << cell(spec.axis_label) << " |";
    for (const auto& a : spec.algorithms) {
      md << " " << a << " (ours) |";
      if (paper_it != spec.paper_values.end() && paper_it->second.count(a))
        md << " " << a << " (paper) |";
    }
    md << "\n|---|";
    for (const auto& a : spec.algorithms) {
      md << "---|";
      if (paper_it != spec.paper_values.end() && paper_it->second.count(a)) md << "---|";
    }
    md << "\n";
    for (std::size_t v = 0; v < spec.values.size(); ++v) {
      md << "| " << format_axis_value(spec.values[v]) << " |";
      for (const auto& a : spec.algorithms) {
        const SeriesPoint* p = find_point(series, spec.values[v], a, metric);
        md << " " << (p ? pm(p->value) : "n/a") << " |";
        if (paper_it != spec.paper_values.end() && paper_it->second.count(a)) {
          md << " " << fmt(paper_it->second.at(a)[v], 6) << " |";
        }
      }
      md << "\n";
    }
    md << "\n";
    // The agents against the strongest baseline of each point (by mean over seeds).
    std::vector<std::string> agents;
    for (const auto& a : spec.algorithms) {
      if (is_learning_algorithm(a)) agents.push_back(a);
    }
    std::vector<std::string> references, others;
    for (const auto& a : spec.algorithms) (is_reference_algorithm(a) ? references : others).push_back(a);
    const bool any_baseline = agents.size() + references.size() < spec.algorithms.size();
    if (!agents.empty() && any_baseline) {
      md << "| " << cell(spec.axis_label) << " | strongest baseline |";
      for (const auto& a : agents) md << " " << a << " vs it (paired, ± 95% CI) |";
      md << "\n|---|---|";
      for (std::size_t k = 0; k < agents.size(); ++k) md << "---|";
      md << "\n";
      for (std::size_t v = 0; v < spec.values.size(); ++v) {
        const std::string best = strongest_baseline(spec, jobs, results, v, metric);
        md << "| " << format_axis_value(spec.values[v]) << " | " << best << " |";
        for (const auto& a : agents) {
          if (best.empty()) {
            md << " n/a |";
            continue;
          }
          const PairedGap gap = paired_gap(metric, seed_values(spec, jobs, results, v, a, metric),
                                           seed_values(spec, jobs, results, v, best, metric));
          md << " " << gap_text(gap) << ": " << comparison_word(judge(gap.gap)) << " |";
        }
        md << "\n";
      }
      md << "\n";
    }
    // Every other algorithm against each reference: how far from what a search reaches.
    for (const auto& reference : references) {
      md << "Gap to the " << reference << " (a reference, docs/planner.md): paired over seeds, "
         << "± 95% CI, negative = below it.\n\n| " << cell(spec.axis_label) << " |";
      for (const auto& a : others) md << " " << a << " vs " << reference << " |";
      md << "\n|---|";
      for (std::size_t k = 0; k < others.size(); ++k) md << "---|";
      md << "\n";
      for (std::size_t v = 0; v < spec.values.size(); ++v) {
        md << "| " << format_axis_value(spec.values[v]) << " |";
        const auto ref_values = seed_values(spec, jobs, results, v, reference, metric);
        for (const auto& a : others) {
          const PairedGap gap =
              paired_gap(metric, seed_values(spec, jobs, results, v, a, metric), ref_values);
          md << " " << gap_text(gap) << " |";
        }
        md << "\n";
      }
      md << "\n";
    }
    // The paper's claims: gaps of dqn-replay over a baseline at given points.
    const auto gaps_it = spec.paper_gaps.find(metric);
    if (gaps_it != spec.paper_gaps.end()) {
      md << "| claim: dqn-replay better than | paper's gap | our gap (paired, ± 95% CI) | "
            "verdict | magnitude |\n|---|---|---|---|---|\n";
      for (const auto& [where, paper_gap] : gaps_it->second) {
        const auto at = where.find('@');
        const std::string baseline = where.substr(0, at);
        const std::size_t v = value_index_of(spec, std::stod(where.substr(at + 1)));
        const PairedGap gap =
            paired_gap(metric, seed_values(spec, jobs, results, v, "dqn-replay", metric),
                       seed_values(spec, jobs, results, v, baseline, metric));
        md << "| " << baseline << " at " << cell(spec.axis_label) << " = " << where.substr(at + 1)
           << " | " << (paper_gap >= 0 ? "+" : "") << fmt(paper_gap, 3) << "% | " << gap_text(gap)
           << (gap.baseline_near_zero ? " (absolute: baseline near 0)" : "") << " | "
           << outcome_name(judge(gap.gap, paper_gap >= 0 ? 1 : -1)) << " | "
           << magnitude_note(gap, paper_gap) << " |\n";
      }
      md << "\n";
    }
  }
  // Claims along the axis (Sec. VI-B), as the experiment file states them.
  for (const Claim& claim : spec.claims) {
    std::vector<Outcome> parts;
    std::string detail;
    const auto values_at = [&](std::size_t v) {
      return seed_values(spec, jobs, results, v, claim.algorithm, claim.metric);
    };
    if (claim.kind == "best_at") {
      const std::size_t best = value_index_of(spec, claim.axis_value);
      for (std::size_t v = 0; v < spec.values.size(); ++v) {
        if (v == best) continue;
        const PairedGap gap = paired_gap(claim.metric, values_at(best), values_at(v));
        parts.push_back(judge(gap.gap));
        detail += (detail.empty() ? "" : "; ") + std::string("vs ") +
                  format_axis_value(spec.values[v]) + ": " + gap_text(gap);
      }
    } else {  // increasing
      for (std::size_t v = 1; v < spec.values.size(); ++v) {
        const PairedGap gap = paired_gap(claim.metric, values_at(v), values_at(v - 1));
        parts.push_back(judge(gap.gap));
        detail += (detail.empty() ? "" : "; ") + format_axis_value(spec.values[v - 1]) + " -> " +
                  format_axis_value(spec.values[v]) + ": " + gap_text(gap);
      }
    }
    md << "Claim: " << claim.text << " Verdict: **" << outcome_name(judge_all(parts))
       << "** (paired gaps, positive = the claim's direction, on the raw per-seed " << claim.metric
       << ": " << detail << ").\n\n";
  }
  return md.str();
}

}  // namespace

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

std::vector<SeriesPoint> aggregate(const ExperimentSpec& spec, const std::vector<JobSpec>& jobs,
                                   const std::map<std::string, nlohmann::json>& results_by_key) {
  std::vector<SeriesPoint> series;
  for (const auto& metric : spec.metrics) {
    std::vector<SeriesPoint> rows;
    for (std::size_t v = 0; v < spec.values.size(); ++v) {
      for (const auto& algorithm : spec.algorithms) {
        std::vector<double> values;
        for (const JobSpec* job : select_jobs(jobs, spec, v, algorithm)) {
          values.push_back(metric_of(results_by_key.at(job->key), metric));
        }
        rows.push_back({spec.values[v], algorithm, metric, mean_ci95(values)});
      }
    }
    if (spec.normalise_by_last) {
      // Table III: each algorithm's column divided by its value at the last axis point.
      for (const auto& algorithm : spec.algorithms) {
        double last = 0.0;
        for (const auto& r : rows) {
          if (r.algorithm == algorithm && r.axis_value == spec.values.back()) last = r.value.mean;
        }
        for (auto& r : rows) {
          if (r.algorithm != algorithm) continue;
          if (std::abs(last) < 1e-300) {
            r.value.mean = r.value.ci95_half_width = std::nan("");
          } else {
            r.value.mean /= last;
            r.value.ci95_half_width /= std::abs(last);
          }
        }
      }
    }
    series.insert(series.end(), rows.begin(), rows.end());
  }
  return series;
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
  // Refuse a plan too large to hold before building it (each job is a full config).
  constexpr std::size_t kMaxJobs = 100000;
  std::size_t planned = 0;
  for (const auto& s : specs) {
    const Budget& budget = options.quick ? s.quick : s.budget;
    const std::size_t seeds = options.seeds > 0 ? static_cast<std::size_t>(options.seeds)
                                                : static_cast<std::size_t>(budget.seeds);
    planned += s.values.size() * s.algorithms.size() * seeds;
  }
  if (planned > kMaxJobs) {
    throw ConfigError("--seeds " + std::to_string(options.seeds) + ": the run would plan " +
                      std::to_string(planned) + " jobs, more than the " + std::to_string(kMaxJobs) +
                      " allowed; use fewer seeds or experiments");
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
        experiment_jobs(s, options.quick, options.seed, options.seeds, options.overrides));
  }
  const auto jobs =
      expand_jobs(specs, options.quick, options.seed, options.seeds, options.overrides);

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

  std::ostringstream md;
  md << "# uavnav reproduction report\n\n"
     << "Generated by `uavnav reproduce` (" << (options.quick ? "quick budget" : "default budget")
     << ", seed " << options.seed << "). Every number below was computed by this run; the "
     << "paper's published values are shown beside ours. Figures are in `figures/`, "
     << "the data in `csv/`.\n\n";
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
    md << report_section(spec, per_experiment[e], by_key, series);
    for (std::size_t m = 0; m < spec.figures.size(); ++m) {
      figure_index.push_back(
          {{"name", spec.figures[m]},
           {"csv", spec.figures[m] + ".csv"},
           {"title", spec.title},
           {"xlabel", spec.axis_label},
           {"ylabel", spec.metric_labels.empty() ? spec.metrics[m] : spec.metric_labels[m]},
           {"metric", spec.metrics[m]}});
    }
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
                    exact(row.at("test_return").get<double>()) + "\n";
        }
      }
    }
    write_file_atomic((out / "training_curves.csv").string(), curves);
    md << "## Training curves and trajectories\n\n"
       << "Test return (greedy on Q, fixed test episodes) against training episodes, " << spec.name
       << " at " << spec.axis << " = " << format_axis_value(spec.values.back())
       << ":\n\n![training curves](figures/training_curves.png)\n\n";
    for (const auto& job : ejobs) {
      const auto& r = by_key.at(job.key);
      if (!r.contains("trajectory")) continue;
      write_file_atomic((out / "trajectories" / (job.algorithm + ".json")).string(),
                        r["trajectory"].dump(1) + "\n");
      md << "![trajectory of " << job.algorithm << "](figures/trajectory_" << job.algorithm
         << ".png)\n";
    }
    md << "\n";
  }
  write_file_atomic((out / "report.md").string(), md.str());

  // Figures: drawn from the CSVs by a small matplotlib script, when it can run here. The
  // script runs without a shell, so any --out path is passed as it is.
  std::vector<std::string> expected_figures = {"training_curves"};
  for (const auto& f : figure_index) expected_figures.push_back(f["name"].get<std::string>());
  for (const auto& job : per_experiment[curve_experiment]) {
    if (job.record_trajectory) expected_figures.push_back("trajectory_" + job.algorithm);
  }
  std::string figures_line = (out / "figures").string();
  int status = 0;
  if (options.plot) {
    const std::string script = (fs::path(options.data_dir.empty() ? data_dir() : options.data_dir) /
                                "scripts" / "plot_results.py")
                                   .string();
    // The first interpreter that has matplotlib: the user's python3, then Debian's, which
    // scripts/bootstrap.sh provides with python3-matplotlib.
    std::string python;
    for (const std::string& candidate : {options.python, std::string("/usr/bin/python3")}) {
      if (run_process({candidate, "-c", "import matplotlib"}, /*quiet=*/true) == 0) {
        python = candidate;
        break;
      }
    }
    if (!python.empty()) {
      const int plotted = run_process({python, script, options.out_dir});
      std::vector<std::string> missing;
      for (const auto& name : expected_figures) {
        std::error_code ec;
        if (!fs::exists(out / "figures" / (name + ".png"), ec)) missing.push_back(name);
      }
      if (plotted != 0 || !missing.empty()) {
        std::string names;
        for (const auto& m : missing) names += (names.empty() ? "" : ", ") + m;
        std::fprintf(stderr,
                     "uavnav reproduce: the plotting script failed (status %d); rerun: %s %s %s\n",
                     plotted, python.c_str(), script.c_str(), options.out_dir.c_str());
        figures_line = "FAILED (missing: " + (names.empty() ? std::string("none") : names) + ")";
        status = kPlotFailedStatus;
      }
    } else {
      std::fprintf(stderr,
                   "uavnav reproduce: python3 with matplotlib was not found, so no figures were "
                   "drawn. Install it (scripts/bootstrap.sh, or apt-get install "
                   "python3-matplotlib), then run: %s %s %s\n",
                   options.python.c_str(), script.c_str(), options.out_dir.c_str());
      figures_line = "not drawn (no python3 with matplotlib)";
    }
  } else {
    figures_line = "not drawn (--no-plot)";
  }
  std::fprintf(stderr,
               "uavnav reproduce: %d jobs (%d already finished, %d run). Report: %s; figures: %s\n",
               report.total, report.skipped, report.ran, (out / "report.md").string().c_str(),
               figures_line.c_str());
  return status;
}

}  // namespace uavnav::experiments
