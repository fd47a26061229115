// Policies without learning (docs/model.md): random, random-safe, stay, greedy and
// patrol. All are deterministic given the episode seed passed to begin_episode.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "uavnav/core/random.hpp"
#include "uavnav/env/policy.hpp"

namespace uavnav::env {

class UavGame;
class UavState;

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

// The paper's greedy baseline (Sec. VI): each slot, the valid joint action with the largest
// immediate reward (eq. 19), found by stepping a copy of the state for every valid joint
// action. Ties go to the lowest joint-action index. The scratch state is allocated at the
// first decision and reused (copy_from) afterwards.
class GreedyPolicy : public Policy {
 public:
  int select_action(const State& state) override;
  std::string name() const override { return "greedy"; }
  // Immediate reward of the last decision's chosen action (for tests and diagnostics).
  double last_best_reward() const { return last_best_reward_; }

 private:
  std::unique_ptr<State> scratch_;
  std::vector<std::uint8_t> mask_;
  double last_best_reward_ = 0.0;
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

// The names make_baseline_policy accepts, in documentation order.
const std::vector<std::string>& baseline_policy_names();

// One of baseline_policy_names(); throws uavnav::ConfigError naming the allowed names.
std::unique_ptr<Policy> make_baseline_policy(const std::string& name, const UavGame& game);

}  // namespace uavnav::env
