// DemonstrationTeacher: the demonstrations played ahead on threads are the live planner's.
#include "uavnav/experiments/demonstrations.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "uavnav/core/config.hpp"
#include "uavnav/env/planner.hpp"
#include "uavnav/env/uav_env.hpp"

namespace uavnav::experiments {
namespace {

Config small_config() {
  Config c;
  c.scenario.num_points = 6;
  c.scenario.horizon_slots = 20;
  return c;
}

// Plays `seed`'s episode with `teacher`, checking every action against a live planner with
// `options` (the game's [planner] by default); returns the slots played.
int play_against_live(const env::UavGame& game, env::Policy& teacher, std::uint64_t seed,
                      const env::PlannerOptions* options = nullptr) {
  const std::unique_ptr<env::Policy> live = options != nullptr
                                                ? std::make_unique<env::RolloutPlanner>(*options)
                                                : env::make_planner(game);
  const auto state = game.new_state(seed);
  teacher.begin_episode(seed);
  live->begin_episode(seed);
  int slots = 0;
  while (!state->is_terminal()) {
    const int action = teacher.select_action(*state);
    EXPECT_EQ(action, live->select_action(*state)) << "seed " << seed << " slot " << slots;
    state->apply_action(action);
    ++slots;
  }
  return slots;
}

env::PlannerOptions game_planner(const env::UavGame& game) {
  return env::planner_options(game.config());
}

TEST(DemonstrationTeacher, ReplaysTheLivePlannersEpisodesWhateverTheThreads) {
  const env::UavGame game(small_config(), 5);
  for (const int threads : {1, 2, 4}) {
    DemonstrationTeacher teacher(game, {11, 12, 13}, threads, game_planner(game));
    EXPECT_EQ(teacher.name(), "planner");
    EXPECT_EQ(teacher.episodes_played(), 0);  // nothing is played before an episode begins
    EXPECT_EQ(play_against_live(game, teacher, 11), 20);
    EXPECT_EQ(teacher.episodes_played(), 3);  // all three, ahead, at the first
    EXPECT_EQ(play_against_live(game, teacher, 12), 20);
    EXPECT_EQ(play_against_live(game, teacher, 13), 20);
    // Another episode (an expert label's) is the live planner's.
    EXPECT_EQ(play_against_live(game, teacher, 99), 20);
    EXPECT_EQ(teacher.episodes_played(), 3);
  }
}

TEST(DemonstrationTeacher, AResumedRunPlaysOnlyTheRemainingOnes) {
  const env::UavGame game(small_config(), 5);
  DemonstrationTeacher teacher(game, {11, 12, 13}, 2, game_planner(game));
  EXPECT_EQ(play_against_live(game, teacher, 12), 20);
  EXPECT_EQ(teacher.episodes_played(), 2);
}

TEST(DemonstrationTeacher, RefusesAStateOffTheDemonstration) {
  const env::UavGame game(small_config(), 5);
  DemonstrationTeacher teacher(game, {11}, 1, game_planner(game));
  const auto state = game.new_state(11);
  teacher.begin_episode(11);
  state->apply_action(teacher.select_action(*state));
  state->apply_action(0);  // the agent's state moves on without the teacher
  EXPECT_THROW(teacher.select_action(*state), std::logic_error);
}

TEST(DemonstrationTeacher, PlaysWithItsOwnOptionsNotTheGamesPlanner) {
  // agent.demo_candidates: a teacher that rolls out fewer candidates than planner.candidates.
  const env::UavGame game(small_config(), 5);
  env::PlannerOptions cheap = game_planner(game);
  ASSERT_EQ(cheap.candidates, 16);
  cheap.candidates = 2;
  DemonstrationTeacher teacher(game, {11, 12, 13}, 2, cheap);
  for (const std::uint64_t seed : {11, 12, 13, 99})  // demonstrations, then a live label
    EXPECT_EQ(play_against_live(game, teacher, seed, &cheap), 20);
  // And the option matters: on some slot of these episodes the two planners part.
  const auto full = env::make_planner(game);
  const auto two = std::make_unique<env::RolloutPlanner>(cheap);
  int differ = 0;
  for (const std::uint64_t seed : {11, 12, 13}) {
    const auto state = game.new_state(seed);
    full->begin_episode(seed);
    two->begin_episode(seed);
    while (!state->is_terminal()) {
      const int action = two->select_action(*state);
      differ += action != full->select_action(*state);
      state->apply_action(action);
    }
  }
  EXPECT_GT(differ, 0);
}

}  // namespace
}  // namespace uavnav::experiments
