// The text of a reproduction's report.md: each experiment's tables (ours beside the paper's),
// the agents against the strongest baseline, the gaps to the references, and the paper's
// claims with their verdicts (verdict.hpp). Numbers come from aggregate.hpp; nothing here
// writes a file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "uavnav/experiments/aggregate.hpp"
#include "uavnav/experiments/experiment.hpp"

namespace uavnav::experiments {

// The report's title and the paragraph that says how it was made.
std::string report_header(bool quick, std::uint64_t seed);

// One experiment's section. `jobs` is experiment_jobs(spec, ...), `series` aggregate(...) of
// them.
std::string report_section(const ExperimentSpec& spec, const std::vector<JobSpec>& jobs,
                           const ResultsByKey& results, const std::vector<SeriesPoint>& series);

// The section on the training curves and the trajectory maps of `spec`'s last axis point;
// `trajectory_algorithms` are those whose trajectory was recorded.
std::string training_report_section(const ExperimentSpec& spec,
                                    const std::vector<std::string>& trajectory_algorithms);

}  // namespace uavnav::experiments
