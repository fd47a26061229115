// The rule for a generic agent's invalid moves (docs/python.md, "Invalid actions"): a
// Gymnasium agent may sample any joint action of the action space, but a UAV can only stay or
// fly to one of its point's neighbours (and only stay once its battery is empty).
#pragma once

namespace uavnav::env {

class UavState;

struct LegalisedAction {
  int joint_action = 0;   // the action played: every invalid move replaced by stay (0)
  int invalid_moves = 0;  // how many UAVs' moves were replaced
};

// `joint_action` with every UAV's move that does not exist now replaced by stay; valid moves
// are kept. Precondition: 0 <= joint_action < num_distinct_actions and the state is not
// terminal (the caller refuses those: they are outside the action space or the episode).
LegalisedAction with_invalid_moves_as_stay(const UavState& state, int joint_action);

}  // namespace uavnav::env
