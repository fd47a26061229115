// The teacher of the uavnav agent's demonstration episodes (agent.demo_episodes; DQfD, Hester
// et al. 2018), played ahead of training on several threads.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "uavnav/env/planner.hpp"
#include "uavnav/env/policy.hpp"

namespace uavnav::env {
class UavGame;
}

namespace uavnav::experiments {

// The planner (env::RolloutPlanner with `options`) as the teacher of rl::Trainer. The demonstration
// episodes are played on `threads` threads the first time one of them begins, each thread with its
// own planner and state, and then replayed in training order. An episode's play depends only on its
// seed (the environment's reset and the planner's begin_episode), so the replayed actions are the
// ones the planner chooses live, whatever the thread count; the tests compare the trained bytes.
// Any other episode (the labels of agent.expert_label_rate) is played live.
class DemonstrationTeacher final : public env::Policy {
 public:
  // `episode_seeds`: the seeds of the demonstration episodes, in training order.
  DemonstrationTeacher(const env::UavGame& game, std::vector<std::uint64_t> episode_seeds,
                       int threads, const env::PlannerOptions& options);
  ~DemonstrationTeacher() override;

  void begin_episode(std::uint64_t episode_seed) override;
  int select_action(const env::State& state) override;
  std::string name() const override;

  // Demonstration episodes played ahead so far (diagnostics and tests).
  int episodes_played() const { return played_; }

 private:
  // Plays demonstration episodes first.. to the end; rethrows a thread's exception.
  void play_from(std::size_t first);

  const env::UavGame& game_;
  std::vector<std::uint64_t> seeds_;
  int threads_;
  env::PlannerOptions options_;
  std::unique_ptr<env::Policy> live_;
  std::vector<std::vector<int>> actions_;  // per demonstration episode, once played
  int played_ = 0;
  const std::vector<int>* current_ = nullptr;  // the episode being replayed, or none (live)
  std::size_t next_ = 0;
};

}  // namespace uavnav::experiments
