// Uses the installed library: the paper's scenario, the fair greedy, one test episode.
#include <cstdio>

#include "uavnav/core/config.hpp"
#include "uavnav/core/version.hpp"
#include "uavnav/experiments/simulate.hpp"

int main() {
  uavnav::Config config;
  config.scenario.num_points = 6;
  const uavnav::experiments::SimulateReport report =
      uavnav::experiments::simulate(config, "greedy", 1, 1001);
  std::printf("uavnav %s: greedy %s = %.6g\n", uavnav::kVersion,
              report.metrics.front().name.c_str(), report.metrics.front().value.mean);
  return report.metrics.empty() ? 1 : 0;
}
