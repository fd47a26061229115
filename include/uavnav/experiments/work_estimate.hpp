// The work a run will take, estimated from its config before it starts (docs/reliability.md,
// promise 14): an upper bound of the CPU time per test episode of the expensive policies (the
// planner's rollouts and MCTS, the oracle's search, test-time search), so that an accepted
// value that would run for days is said, or refused, before any work.
#pragma once

#include <iosfwd>
#include <string>

#include "uavnav/core/config.hpp"

namespace uavnav::experiments {

// CPU seconds (one core) per unit of work, measured on the 2-core AMD EPYC VM on 2026-12-19
// (`uavnav simulate --threads 1`): a simulated slot of a rollout (base policy included), an
// MCTS iteration, an oracle search node. Rough: the estimate is for orders of magnitude.
inline constexpr double kRolloutSlotCpuS = 5e-6;
inline constexpr double kMctsIterationCpuS = 2e-4;
inline constexpr double kOracleNodeCpuS = 6e-7;

// Above this per episode a run is refused (it cannot finish); above kTellCpuS for the whole
// run the estimate is printed.
inline constexpr double kMaxEpisodeCpuS = 7 * 24 * 3600.0;
inline constexpr double kTellCpuS = 600.0;

struct WorkEstimate {
  double episode_cpu_s = 0.0;  // upper bound per test episode; 0 for the cheap policies
  std::string what;            // "the planner's rollouts (planner.candidates = 16, ...)"
  std::string keys;            // the keys that set it, to name in a refusal
};

// The estimate for `policy` (a --policy spec: built-in name or model; search_candidates > 0:
// a model searching at test time) on `config`'s scenario.
WorkEstimate estimate_episode_work(const Config& config, const std::string& policy,
                                   int search_candidates = 0);

// Refuses (ConfigError naming the keys) a policy whose episode bound exceeds kMaxEpisodeCpuS;
// writes the estimate to `log` when `episodes` of them exceed kTellCpuS.
void check_work(const WorkEstimate& work, long long episodes, std::ostream& log);

}  // namespace uavnav::experiments
