// Per-seed values, means and CIs of a reproduction's jobs (aggregate.hpp).
#include "uavnav/experiments/aggregate.hpp"

#include <algorithm>
#include <cmath>

#include "uavnav/core/error.hpp"
#include "uavnav/experiments/verdict.hpp"

namespace uavnav::experiments {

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

std::vector<double> seed_values(const ExperimentSpec& spec, const std::vector<JobSpec>& jobs,
                                const ResultsByKey& results, std::size_t value_index,
                                const std::string& algorithm, const std::string& metric) {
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

std::string strongest_baseline(const ExperimentSpec& spec, const std::vector<JobSpec>& jobs,
                               const ResultsByKey& results, std::size_t value_index,
                               const std::string& metric) {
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

std::vector<SeriesPoint> aggregate(const ExperimentSpec& spec, const std::vector<JobSpec>& jobs,
                                   const ResultsByKey& results_by_key) {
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

std::string csv_for(const std::vector<SeriesPoint>& series, const std::string& metric) {
  std::string out = "axis_value,algorithm,metric,mean,ci95,n\n";
  for (const auto& p : series) {
    if (!metric.empty() && p.metric != metric) continue;
    out += format_axis_value(p.axis_value) + "," + p.algorithm + "," + p.metric + "," +
           format_axis_value(p.value.mean) + "," + format_axis_value(p.value.ci95_half_width) +
           "," + std::to_string(p.value.n) + "\n";
  }
  return out;
}

}  // namespace uavnav::experiments
