#include "uavnav/experiments/work_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "uavnav/core/error.hpp"

namespace uavnav::experiments {

namespace {

std::string format_number(double value, int digits) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

// Simulated slots of an episode of decisions that each roll `lines` lines out to
// `depth_slots` slots (0: to the horizon), summed over the decisions t = 0 .. T-1.
double rollout_slots(double lines, int depth_slots, int horizon_slots) {
  const double T = horizon_slots;
  if (depth_slots <= 0 || depth_slots >= horizon_slots) return lines * T * (T + 1.0) / 2.0;
  return lines * T * depth_slots;
}

// Slots an episode can last: T, or fewer when every battery must be empty before (the episode
// ends then). Each slot costs a UAV at least the loiter power of eq. (10), min over v of
// k1 v^3 + k2 / v, at v = (k2 / (3 k1))^(1/4).
int playable_slots(const Config& c) {
  const auto& p = c.propulsion;
  const double v = std::pow(p.k2 / (3.0 * p.k1), 0.25);
  const double loiter_w = p.k1 * v * v * v + p.k2 / v;
  const double slots = std::ceil(p.battery_j / (loiter_w * c.scenario.slot_s)) + 1.0;
  return slots < c.scenario.horizon_slots ? static_cast<int>(slots) : c.scenario.horizon_slots;
}

double joint_actions(const Config& c) {
  return std::pow(static_cast<double>(c.scenario.max_degree + 1), c.scenario.num_uavs);
}

std::string duration_text(double s) {
  if (s < 120.0) return format_number(s, 3) + " s";
  if (s < 7200.0) return format_number(s / 60.0, 3) + " min";
  if (s < 172800.0) return format_number(s / 3600.0, 3) + " h";
  return format_number(s / 86400.0, 3) + " days";
}

}  // namespace

WorkEstimate estimate_episode_work(const Config& c, const std::string& policy,
                                   int search_candidates) {
  const int T = playable_slots(c);
  WorkEstimate w;
  if (search_candidates > 0) {
    w.episode_cpu_s = rollout_slots(search_candidates, c.planner.depth_slots, T) * kRolloutSlotCpuS;
    w.what = "test-time search (--search-candidates " + std::to_string(search_candidates) +
             ", planner.depth_slots = " + std::to_string(c.planner.depth_slots) +
             ", scenario.horizon_slots = " + std::to_string(T) + ")";
    w.keys = "--search-candidates, planner.depth_slots or scenario.horizon_slots";
  } else if (policy == "planner" && c.planner.method == "mcts") {
    w.episode_cpu_s =
        rollout_slots(c.planner.mcts_iterations, c.planner.depth_slots, T) * kRolloutSlotCpuS;
    w.what = "the planner's MCTS (planner.mcts_iterations = " +
             std::to_string(c.planner.mcts_iterations) +
             ", scenario.horizon_slots = " + std::to_string(T) + ")";
    w.keys = "planner.mcts_iterations, planner.depth_slots or scenario.horizon_slots";
  } else if (policy == "planner") {
    const double lines = c.planner.candidates > 0 ? c.planner.candidates : joint_actions(c);
    w.episode_cpu_s = rollout_slots(lines, c.planner.depth_slots, T) * kRolloutSlotCpuS;
    w.what =
        "the planner's rollouts (planner.candidates = " + std::to_string(c.planner.candidates) +
        ", planner.depth_slots = " + std::to_string(c.planner.depth_slots) +
        ", scenario.horizon_slots = " + std::to_string(T) + ")";
    w.keys = "planner.candidates, planner.depth_slots or scenario.horizon_slots";
  } else if (policy == "oracle") {
    w.episode_cpu_s = c.oracle.max_nodes * kOracleNodeCpuS;  // a search that uses its budget
    w.what =
        "the oracle's search (oracle.max_nodes = " + format_number(c.oracle.max_nodes, 3) + ")";
    w.keys = "oracle.max_nodes";
  }
  return w;
}

void check_work(const WorkEstimate& work, long long episodes, std::ostream& log) {
  if (work.episode_cpu_s <= 0.0) return;
  if (work.episode_cpu_s > kMaxEpisodeCpuS) {
    throw ConfigError(work.what + ": an episode would take up to " +
                      duration_text(work.episode_cpu_s) + " of CPU, more than the " +
                      duration_text(kMaxEpisodeCpuS) + " a run may plan per episode; lower " +
                      work.keys);
  }
  const double total = work.episode_cpu_s * static_cast<double>(std::max(1LL, episodes));
  if (total > kTellCpuS) {
    log << "uavnav: estimated work: up to " << duration_text(total) << " of CPU ("
        << duration_text(work.episode_cpu_s) << " per episode) for " << work.what
        << "; episodes run in parallel on --threads\n";
  }
}

}  // namespace uavnav::experiments
