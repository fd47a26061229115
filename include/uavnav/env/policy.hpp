// A policy picks a valid joint action for a state. Baselines (random, stay, greedy, patrol)
// and trained agents (rl/) implement it; experiments/ runs any of them the same way.
#pragma once

#include <cstdint>
#include <string>

#include "uavnav/env/game.hpp"

namespace uavnav::env {

class Policy {
 public:
  virtual ~Policy() = default;
  // Called before each episode; a stochastic policy reseeds its own stream from this.
  virtual void begin_episode(std::uint64_t episode_seed) { (void)episode_seed; }
  // Returns a joint action that is legal in `state` (not terminal).
  virtual int select_action(const State& state) = 0;
  virtual std::string name() const = 0;
};

}  // namespace uavnav::env
