// Coverage shaping (docs/agents.md, "Reward shaping"): the end-of-episode penalty of (16),
// alpha_1 c per point never visited, credited when it is earned. The agents train on it
// (agent.reward_shaping = "coverage") and greedy-shaped decides on it; every reported
// return and metric stays eq. (19)'s.
#pragma once

namespace uavnav::env {

class UavState;

// The shaped reward of the slot `state` has just played, whose eq. (19) reward was `reward`
// and before which `uncovered_before` points were unvisited: + alpha_1 c per point covered
// in the slot, and at the final slot the (16) penalty of eq. (19) is given back. An
// episode's undiscounted shaped return is its return plus alpha_1 c times the points
// uncovered at its start (a constant of the episode). `weight` scales the credit (1: the
// agents' shaping; baseline.shaping_weight for greedy-shaped).
double coverage_shaped_reward(const UavState& state, double reward, int uncovered_before,
                              double weight = 1.0);

// The EE credit of the slot `state` has just played (agent.aoi_miss_ee_weight = w): w alpha_1
// times its normalised EE when the slot broke (18) and kept (15) and (17), the one case where
// eq. (19) pays 0 whatever the EE; else 0. Greedy's default tie rule ranks such slots by EE
// too (docs/model.md); this gives a learner the same second objective as a scalar.
double aoi_miss_ee_credit(const UavState& state, double weight);

// The training reward of the slot `state` has just played, whose eq. (19) reward was
// `reward`: coverage-shaped with weight `coverage_weight` when it is not 0 (uncovered_before
// as above; 1 for the agents), plus aoi_miss_ee_credit(aoi_miss_ee_weight) when that weight is
// not 0. What an agent is paid (AgentState::apply_action) and what a one-slot lookahead sees
// (one_step_reward).
double training_reward(const UavState& state, double reward, double coverage_weight,
                       int uncovered_before, double aoi_miss_ee_weight);

// One slot of lookahead, as greedy and the agents' lookahead input see it: `scratch` (a state
// of the same game) becomes `state` with the legal joint action `action` played (not checked:
// an action of state.legal_actions_mask or safe_actions_mask), and the
// slot's training_reward is returned (uncovered_before: state.uncovered_points(), passed so a
// caller trying every action counts it once).
double one_step_reward(const UavState& state, int action, double coverage_weight,
                       int uncovered_before, UavState& scratch, double aoi_miss_ee_weight = 0.0);

}  // namespace uavnav::env
