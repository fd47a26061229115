#include "uavnav/env/shaping.hpp"

#include "uavnav/env/uav_env.hpp"

namespace uavnav::env {

double coverage_shaped_reward(const UavState& state, double reward, int uncovered_before,
                              double weight) {
  const MdpConfig& mdp = state.game().config().mdp;
  // (alpha_1 c) first: with weight 1 the bits of the unweighted credit.
  const double per_point = (mdp.alpha1 * mdp.coverage_penalty_per_point) * weight;
  const int uncovered_after = state.uncovered_points();
  reward += per_point * (uncovered_before - uncovered_after);      // covered in this slot
  if (state.is_terminal()) reward += per_point * uncovered_after;  // (16) given back
  return reward;
}

double aoi_miss_ee_credit(const UavState& state, double weight) {
  const StepRecord& r = state.last_step();
  if (weight == 0.0 || !r.aoi_violated || r.trajectory_violated || r.energy_violated) return 0.0;
  return weight * state.game().config().mdp.alpha1 * r.normalised_ee;
}

double training_reward(const UavState& state, double reward, double coverage_weight,
                       int uncovered_before, double aoi_miss_ee_weight) {
  if (coverage_weight != 0.0) {
    reward = coverage_shaped_reward(state, reward, uncovered_before, coverage_weight);
  }
  // Only when set: adding a credit of 0 could turn a -0.0 reward into +0.0.
  if (aoi_miss_ee_weight != 0.0) reward += aoi_miss_ee_credit(state, aoi_miss_ee_weight);
  return reward;
}

double one_step_reward(const UavState& state, int action, double coverage_weight,
                       int uncovered_before, UavState& scratch, double aoi_miss_ee_weight) {
  scratch.copy_from(state);
  // Unchecked: every caller tries the actions of a mask of `state` (legal by construction).
  const double reward = scratch.apply_legal_action(action);
  return training_reward(scratch, reward, coverage_weight, uncovered_before, aoi_miss_ee_weight);
}

}  // namespace uavnav::env
