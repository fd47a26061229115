// The Python API's invalid-move rule: every invalid move becomes stay, valid moves are kept.
#include "uavnav/env/invalid_moves.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "uavnav/core/config.hpp"
#include "uavnav/env/uav_env.hpp"

namespace uavnav::env {
namespace {

// Every joint action, on states along an episode, against the rule written with
// decode_action/encode_action (an independent path through the game's encoding).
TEST(InvalidMoves, EachInvalidMoveBecomesStayAndValidMovesAreKept) {
  Config c;
  c.scenario.num_points = 10;
  const UavGame game(c, 3);
  auto state = game.new_state(11);
  const int U = game.num_uavs();
  std::vector<int> moves(static_cast<std::size_t>(U)), expected(moves.size());
  int states_with_invalid = 0;
  for (int slot = 0; slot < 12 && !state->is_terminal(); ++slot) {
    bool any_invalid = false;
    for (int a = 0; a < game.num_distinct_actions(); ++a) {
      game.decode_action(a, moves);
      int invalid = 0;
      for (int u = 0; u < U; ++u) {
        const bool valid = moves[static_cast<std::size_t>(u)] < state->num_moves(u);
        expected[static_cast<std::size_t>(u)] = valid ? moves[static_cast<std::size_t>(u)] : 0;
        invalid += valid ? 0 : 1;
      }
      const LegalisedAction got = with_invalid_moves_as_stay(*state, a);
      EXPECT_EQ(got.joint_action, game.encode_action(expected)) << "action " << a;
      EXPECT_EQ(got.invalid_moves, invalid) << "action " << a;
      EXPECT_TRUE(state->is_legal(got.joint_action));
      EXPECT_EQ(invalid == 0, state->is_legal(a));
      any_invalid = any_invalid || invalid > 0;
    }
    states_with_invalid += any_invalid ? 1 : 0;
    state->apply_action(
        with_invalid_moves_as_stay(*state, (slot * 37) % game.num_distinct_actions()).joint_action);
  }
  EXPECT_GT(states_with_invalid, 0);  // the default graph has points of degree < max_degree
}

}  // namespace
}  // namespace uavnav::env
