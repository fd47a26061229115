// The numbers of a reproduction: per-seed values of each job's metrics, their mean and 95% CI
// per axis point and algorithm (the tables' and figures' CSVs), and the strongest baseline of
// a point. No text and no files: the report (report.hpp) and reproduce.cpp use these.
#pragma once

#include <cstddef>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "uavnav/core/stats.hpp"
#include "uavnav/experiments/experiment.hpp"

namespace uavnav::experiments {

// Results of finished jobs, by JobSpec::key.
using ResultsByKey = std::map<std::string, nlohmann::json>;

// One row of a table/figure CSV.
struct SeriesPoint {
  double axis_value = 0.0;
  std::string algorithm;
  std::string metric;
  MeanCi value;
};

// Mean and CI over seeds of each metric, algorithm and axis value of one experiment.
// `jobs` is experiment_jobs(spec, ...) and results_by_key holds their results.
std::vector<SeriesPoint> aggregate(const ExperimentSpec& spec, const std::vector<JobSpec>& jobs,
                                   const ResultsByKey& results_by_key);

// `metric` of one job's result; InputError when it has none.
double metric_of(const nlohmann::json& result, const std::string& metric);

// The jobs of `algorithm` at axis point `value_index`, in seed order.
std::vector<const JobSpec*> select_jobs(const std::vector<JobSpec>& jobs,
                                        const ExperimentSpec& spec, std::size_t value_index,
                                        const std::string& algorithm);

// One value per seed of `metric` for `algorithm` at axis point `value_index`, seed order.
std::vector<double> seed_values(const ExperimentSpec& spec, const std::vector<JobSpec>& jobs,
                                const ResultsByKey& results, std::size_t value_index,
                                const std::string& algorithm, const std::string& metric);

// The index of `axis_value` among spec.values (spec.values.size() when absent).
std::size_t value_index_of(const ExperimentSpec& spec, double axis_value);

// The baseline with the best mean over seeds of raw `metric` at point `value_index` (ties:
// the first listed), or "" when the experiment has none. Raw, not normalised: Table III
// divides each algorithm by its own last value.
std::string strongest_baseline(const ExperimentSpec& spec, const std::vector<JobSpec>& jobs,
                               const ResultsByKey& results, std::size_t value_index,
                               const std::string& metric);

// "axis_value,algorithm,metric,mean,ci95,n" rows of `metric` (all metrics when empty), every
// number in the shortest text that reads back to it.
std::string csv_for(const std::vector<SeriesPoint>& series, const std::string& metric);

}  // namespace uavnav::experiments
