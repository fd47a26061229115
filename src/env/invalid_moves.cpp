#include "uavnav/env/invalid_moves.hpp"

#include "uavnav/env/uav_env.hpp"

namespace uavnav::env {

LegalisedAction with_invalid_moves_as_stay(const UavState& state, int joint_action) {
  const int moves_per_uav = state.game().moves_per_uav();
  LegalisedAction out{joint_action, 0};
  int rest = joint_action;
  int place = 1;  // moves_per_uav^u: joint = sum_u m_u (max_degree + 1)^u
  for (int u = 0; u < state.num_uavs(); ++u, rest /= moves_per_uav, place *= moves_per_uav) {
    const int move = rest % moves_per_uav;
    if (move >= state.num_moves(u)) {
      out.joint_action -= move * place;
      ++out.invalid_moves;
    }
  }
  return out;
}

}  // namespace uavnav::env
