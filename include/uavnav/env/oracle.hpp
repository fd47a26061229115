// The hindsight oracle (docs/planner.md): the exact best cumulative reward of eq. (19) on one
// episode, over every sequence of valid joint actions (not only the agents' set A_{s_t}).
// After reset an episode has no random draws left (devices, start points and data arrivals
// are fixed by its layout; docs/model.md), so the episode is already determinised and the
// optimum bounds every policy on it from above. Depth-first branch and bound, seeded with the
// rollout planner's plan; a branch is cut only when an upper bound of everything it can still
// earn does not beat the best sequence found, so the result is proven optimal.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "uavnav/core/config.hpp"
#include "uavnav/env/planner.hpp"
#include "uavnav/env/uav_env.hpp"

namespace uavnav::env {

// The instances the oracle accepts (beyond them the search is hopeless on one core).
inline constexpr int kOracleMaxUavs = 2;
inline constexpr int kOracleMaxPoints = 8;
inline constexpr int kOracleMaxHorizonSlots = 20;

// Throws ConfigError naming the key, its value and the limit when `config` is too large.
void check_oracle_instance(const Config& config);

struct OracleResult {
  double best_return = 0.0;        // eq. (19) return of `actions` from the given state
  std::vector<int> actions;        // an optimal sequence of joint actions, to the end
  double warm_start_return = 0.0;  // the planner's return, the first incumbent
  double root_upper_bound = 0.0;   // RemainingRewardBound at the start (how loose it is)
  std::int64_t nodes = 0;          // apply_action calls of the search
};

// The optimum from `start` (any slot, not terminal) to the end of its episode. Throws
// ConfigError when the instance is beyond the limits or when no proof is reached within
// config.oracle.max_nodes nodes.
OracleResult hindsight_optimum(const UavState& start);

// Upper bound of the eq. (19) reward a state can still earn (the search's cut; docs/planner.md
// derives it). Per remaining slot k: at most alpha_1 min(1, bits_k / (EE_ref E_k)), where the
// slot's bits are at most what the devices within reach of each UAV can hold by then (their
// buffers plus k slots of data) plus, where a UAV can reach the backhaul, all it can carry,
// and E_k is at least the least flight energy of the UAVs still surely flying; -alpha_1 when
// even that is below (17)'s threshold. Less the (16) penalty of the points that stay uncovered
// even if every living UAV covers a new point in every remaining slot.
class RemainingRewardBound {
 public:
  explicit RemainingRewardBound(const UavGame& game);
  double operator()(const UavState& state) const;

 private:
  const UavGame& game_;
  std::vector<int> hops_;                   // [p * P + q]: fewest moves from p to q
  std::vector<int> backhaul_hops_;          // [u * P + p]: fewest moves to a backhaul point
  double max_slot_energy_j_ = 0.0;          // flight plus backhaul, one UAV
  mutable std::vector<double> point_bits_;  // per point: bits its covered devices hold now
  mutable std::vector<int> point_devices_;  // per point: devices it covers
};

// One-off form of the bound, for tests.
double remaining_reward_upper_bound(const UavState& state);

// The oracle as a policy: at the first decision of an episode (or whenever the state is off
// its plan) it solves hindsight_optimum and then plays the optimal sequence. Its episodes
// score the optimum exactly (`uavnav simulate --policy oracle`).
class OraclePolicy : public Policy {
 public:
  void begin_episode(std::uint64_t episode_seed) override;
  int select_action(const State& state) override;
  std::string name() const override { return "oracle"; }
  const OracleResult& last_solution() const { return solution_; }

 private:
  OracleResult solution_;
  int plan_start_ = -1;
};

}  // namespace uavnav::env
