// Policies without learning (docs/model.md): random, random-safe, stay, patrol, greedy and
// greedy-shaped. All are deterministic given the episode seed passed to begin_episode.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "uavnav/core/random.hpp"
#include "uavnav/env/policy.hpp"
#include "uavnav/env/uav_env.hpp"

namespace uavnav::env {

// Uniform over the valid joint actions; its stream is derive_seed(episode_seed, kPolicy).
class RandomPolicy : public Policy {
 public:
  void begin_episode(std::uint64_t episode_seed) override;
  int select_action(const State& state) override;
  std::string name() const override { return "random"; }

 private:
  Rng rng_;
  std::vector<std::uint8_t> mask_;
  std::vector<int> candidates_;
};

// Uniform over the valid joint actions that keep constraint (15): no two UAVs end the slot on
// one point other than b, and no UAV enters a point another UAV has visited this episode.
// Falls back to all-stay (which never enters a point) when no move keeps (15).
class RandomSafePolicy : public Policy {
 public:
  explicit RandomSafePolicy(const UavGame& game);
  void begin_episode(std::uint64_t episode_seed) override;
  int select_action(const State& state) override;
  std::string name() const override { return "random-safe"; }

 private:
  const UavGame& game_;
  Rng rng_;
  std::vector<std::uint8_t> mask_;
  std::vector<int> candidates_;
  std::vector<int> targets_;
};

// Joint action 0: every UAV stays (loiters) at its point.
class StayPolicy : public Policy {
 public:
  int select_action(const State& state) override;
  std::string name() const override { return "stay"; }
};

// How greedy orders joint actions whose immediate rewards are equal (baseline.greedy_tie_break).
// Under eq. (19) every action pays exactly 0 once (18) is broken, so ties are the normal case.
enum class TieBreak {
  kEe,      // higher slot EE (eq. 12), then lower mean normalised AoI, then lower index
  kRandom,  // uniform among the tied actions, from the policy's seeded stream
  kFirst,   // lowest joint-action index (= every UAV stays when all tie); kept for old runs
};
TieBreak parse_tie_break(const std::string& name);  // "ee" | "random" | "first"; ConfigError

// What one candidate action scores for greedy, and the ee rule's strict order on it:
// lexicographic in (reward, EE, -AoI). Equal scores are not preferred (the lower index stays).
struct GreedyScore {
  double reward = 0.0;
  double ee_bit_per_j = 0.0;
  double mean_aoi = 0.0;
};
bool ee_rule_prefers(const GreedyScore& candidate, const GreedyScore& incumbent);

// The paper's greedy baseline (Sec. VI): each slot, the joint action with the largest
// immediate reward of eq. (19), found by stepping a scratch copy of the state (copy_from)
// for every action of the agents' set A_{s_t} (valid and keeping (15); every valid action
// when none keeps it); ties by `tie_break`. With `coverage_shaping` (greedy-shaped)
// the immediate reward is the one the agents train on: (16)'s penalty credited when a point
// is first covered (coverage_shaped_reward). greedy-credit (`ee_credit`) adds the EE credit
// of weight `aoi_miss_ee_weight` (aoi_miss_ee_credit) too: with the uavnav agent's weight it
// decides on exactly that agent's training reward. Needs a UavState; it sees the whole simulator
// state through its clone (buffers, ages, batteries) but never the episode's future.
struct GreedyOptions {
  TieBreak tie_break = TieBreak::kEe;
  bool coverage_shaping = false;
  bool ee_credit = false;
  double aoi_miss_ee_weight = 0.0;
  double shaping_weight = 1.0;  // the coverage credit's weight (baseline.shaping_weight)
};

class GreedyPolicy : public Policy {
 public:
  GreedyPolicy() = default;
  explicit GreedyPolicy(GreedyOptions options) : options_(options) {}
  void begin_episode(std::uint64_t episode_seed) override;
  int select_action(const State& state) override;
  std::string name() const override {
    if (options_.ee_credit) return "greedy-credit";
    return options_.coverage_shaping ? "greedy-shaped" : "greedy";
  }
  // What the last decision's chosen action scored (for tests and diagnostics): its immediate
  // (shaped, for greedy-shaped) reward, slot EE in bit/J and mean normalised AoI.
  double last_best_reward() const { return last_best_reward_; }
  double last_best_ee_bit_per_j() const { return last_best_ee_; }
  double last_best_mean_aoi() const { return last_best_aoi_; }

 private:
  GreedyOptions options_;
  Rng rng_;
  std::unique_ptr<UavState> scratch_;
  std::vector<std::uint8_t> mask_;
  double last_best_reward_ = 0.0;
  double last_best_ee_ = 0.0;
  double last_best_aoi_ = 0.0;
};

// A fixed patrol built from the graph and the start points alone (docs/model.md).
// At the first slot the non-b points are split into one region per UAV: each UAV's first
// flight to b is the shortest path through the fewest points other UAVs visit; points it
// visits alone become its region, points two UAVs visit nobody's; then the UAV with the
// fewest points repeatedly takes the free point next to its region (or to b) that is closest
// to b. So (15) can break only on the first flights, when start points block the way.
// A UAV first flies back to b, then cycles over its region's points in depth-first order of
// its region's shortest-path tree: fly b -> p, stay at p for `dwell_slots` slots (the arrival
// slot included), fly p -> b; next point.
class PatrolPolicy : public Policy {
 public:
  explicit PatrolPolicy(const UavGame& game, int dwell_slots = 3);
  void begin_episode(std::uint64_t episode_seed) override;
  int select_action(const State& state) override;
  std::string name() const override { return "patrol"; }

  // The plan of the current episode (valid after the first decision). Per UAV: its points in
  // patrol order, and one cycle of the positions it occupies slot after slot, from b to b.
  const std::vector<std::vector<int>>& assigned_points() const { return assigned_points_; }
  const std::vector<std::vector<int>>& cycles() const { return cycles_; }
  // Per UAV: the first flight from its start point to b (start excluded; empty at b).
  const std::vector<std::vector<int>>& approaches() const { return approach_; }

 private:
  void plan(const UavState& state);
  int next_point(int uav, int current_point);

  const UavGame& game_;
  int dwell_slots_;
  std::vector<std::vector<int>> assigned_points_;
  std::vector<std::vector<int>> cycles_;
  std::vector<std::vector<int>> approach_;
  std::vector<std::size_t> cursor_;  // per UAV: next index in approach or cycle
  std::vector<bool> on_cycle_;
  std::vector<int> moves_;
  bool planned_ = false;
};

// The names make_baseline_policy accepts, weakest first: random, random-safe, stay, patrol,
// greedy, greedy-shaped.
const std::vector<std::string>& baseline_policy_names();

// One of baseline_policy_names(), configured from game.config().baseline; throws
// uavnav::ConfigError naming the allowed names.
std::unique_ptr<Policy> make_baseline_policy(const std::string& name, const UavGame& game);

}  // namespace uavnav::env
