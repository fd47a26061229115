// Algorithm 1, step 2, over any env::Game: one training episode at a time, so that callers
// can log, checkpoint and resume between episodes. Every random draw of episode e comes from
// streams derived from (seed, e): the environment from Stream::kTrainEpisode, exploration from
// Stream::kExploration, minibatch sampling from Stream::kReplay. A run resumed at an episode
// boundary therefore continues exactly as an uninterrupted one.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include "uavnav/env/game.hpp"
#include "uavnav/env/policy.hpp"
#include "uavnav/rl/dqn.hpp"

namespace uavnav::rl {

struct EpisodeStats {
  int episode = 0;
  double episode_return = 0.0;  // undiscounted sum of rewards
  double epsilon = 0.0;
  double mean_loss = 0.0;  // over the updates of the episode (0 if none)
  int updates = 0;
  int steps = 0;
  bool demonstration = false;  // played by the teacher (agent.demo_episodes)
  int labels = 0;              // steps the teacher labelled (agent.expert_label_rate)
};

// Training produced a non-finite loss or weight. The message names the episode and the keys
// to change; callers must not write the network as a final model.
class TrainingDiverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Trainer {
 public:
  // `teacher` plays the first agent.demo_episodes episodes (DQfD's demonstrations) and labels
  // a share agent.expert_label_rate of the later steps (DAgger); it must choose within the
  // agent's mask. Required when either key is > 0, else unused.
  Trainer(const env::Game& game, DqnAgent& agent, std::uint64_t seed,
          env::Policy* teacher = nullptr);

  // Plays training episode `episode` with epsilon_at(config, episode), learning as it goes;
  // a demonstration episode is the teacher's (begin_episode with the episode's seed), and
  // after the last one the agent keeps them (DqnAgent::end_demonstrations).
  // Throws TrainingDiverged when the episode's loss or the online weights are not finite.
  EpisodeStats run_episode(int episode);
  // The state of the episode just played (for environment-specific metrics).
  const env::State& state() const { return *state_; }

 private:
  const env::Game& game_;
  DqnAgent& agent_;
  std::uint64_t seed_;
  env::Policy* teacher_;
  std::unique_ptr<env::State> state_;
  std::vector<float> obs_, next_obs_;
  std::vector<std::uint8_t> mask_, next_mask_;
};

// The environment seed of training episode `episode` of the run seeded `seed`
// (Stream::kTrainEpisode): what Trainer::run_episode resets to and the teacher begins with.
std::uint64_t training_episode_seed(std::uint64_t seed, int episode);

// Average undiscounted return of the greedy policy of `agent` over `episodes` episodes of
// `game` seeded derive_seed(seed, stream, k).
double greedy_return(const env::Game& game, DqnAgent& agent, int episodes, std::uint64_t seed,
                     Stream stream);

}  // namespace uavnav::rl
