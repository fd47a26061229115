// The seam between simulator and learners (OpenSpiel's Game/State pattern). A Game is an
// immutable scenario; it makes mutable episode States. Algorithms (rl/, policies) depend only
// on these two interfaces, never on the UAV simulator's internals.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace uavnav::env {

class State {
 public:
  virtual ~State() = default;

  // Number of joint actions (fixed for the game: (max_degree+1)^num_uavs).
  virtual int num_distinct_actions() const = 0;
  // mask[a] = 1 when joint action a is valid now (every move exists), else 0.
  // mask.size() must equal num_distinct_actions().
  virtual void legal_actions_mask(std::span<std::uint8_t> mask) const = 0;
  virtual bool is_legal(int joint_action) const = 0;

  // Applies a valid joint action; returns the reward of the slot (eq. 19).
  // Throws std::invalid_argument for an invalid action or a terminal state.
  virtual double apply_action(int joint_action) = 0;
  virtual bool is_terminal() const = 0;
  // Slots played so far, 0..horizon.
  virtual int time_slot() const = 0;

  // Observation vector (size Game::observation_size()); values in [0, 1].
  virtual void observation(std::span<float> out) const = 0;

  virtual std::unique_ptr<State> clone() const = 0;
  // Copies `other` (a state of the same game) into this one without allocating.
  virtual void copy_from(const State& other) = 0;

  // The simulator's state under a wrapper that only changes how it is seen (the agents' view,
  // agent_view.hpp); a state that wraps none is its own. Policies that read the simulator act
  // on this, so they act the same on a wrapped state.
  virtual const State& simulator_state() const { return *this; }
};

class Game {
 public:
  virtual ~Game() = default;
  // A new episode: devices, start points and all per-episode draws come from episode_seed.
  virtual std::unique_ptr<State> new_initial_state(std::uint64_t episode_seed) const = 0;
  // Resets `state` (made by this game) to a new episode, reusing its storage.
  virtual void reset(State& state, std::uint64_t episode_seed) const = 0;
  virtual int num_distinct_actions() const = 0;
  // A joint action as a mixed-radix number over these digit sizes, the first digit least
  // significant (their product is num_distinct_actions()); one digit when not factored.
  virtual std::vector<int> action_factors() const { return {num_distinct_actions()}; }
  // Where the observation holds a prior value per joint action (num_distinct_actions()
  // values, e.g. each action's one-step reward), or -1 when it holds none.
  virtual int action_prior_offset() const { return -1; }
  virtual int observation_size() const = 0;
  virtual int horizon_slots() const = 0;
};

}  // namespace uavnav::env
