// The rollout planner (docs/planner.md): an online, model-based reference policy. At each
// slot it clones the current state, tries the base policy's best `candidates` joint actions
// of the agents' set A_{s_t}, finishes each with the base policy (greedy or greedy-shaped)
// for `depth_slots` slots (0: to the end of the episode), and plays the first action of the
// best eq. (19) return. After reset an episode has no random draws left (docs/model.md, "One
// slot"), so a rollout is the exact future of its action sequence: the planner uses the
// simulator, never a draw the episode has not made. With full-depth rollouts it is
// "fortified" (Bertsekas): it keeps the best action sequence found so far and follows it
// unless a rollout beats it, so its return is never below its base policy's on any episode.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "uavnav/env/baselines.hpp"
#include "uavnav/env/policy.hpp"
#include "uavnav/env/uav_env.hpp"

namespace uavnav::env {

struct PlannerOptions {
  GreedyOptions base{TieBreak::kEe, true};  // the rollout (and ranking) policy
  int candidates = 16;                      // 0 = every action of A_{s_t}
  int depth_slots = 0;                      // 0 = to the end of the episode
};

// From game.config().planner and .baseline (planner.base_policy parsed here, once).
PlannerOptions planner_options(const Config& config);

class RolloutPlanner : public Policy {
 public:
  explicit RolloutPlanner(PlannerOptions options) : options_(options), base_(options.base) {}
  void begin_episode(std::uint64_t episode_seed) override;
  int select_action(const State& state) override;
  std::string name() const override { return "planner"; }

  // Diagnostics of the last decision: the rollouts made, and the return the planner expects
  // from the state it was given (the eq. (19) return of the plan it follows, for full depth).
  int last_rollouts() const { return last_rollouts_; }
  double last_planned_return() const { return last_planned_return_; }

 private:
  struct Candidate {
    int action = 0;
    GreedyScore score;  // the base policy's one-slot score, for the ranking
  };
  // Plays `first` and then the base policy from `from` (copied into sim_); returns the
  // eq. (19) return; with record, the actions and rewards go to rollout_actions_/_rewards_.
  double rollout(const UavState& from, int first, bool record);

  PlannerOptions options_;
  GreedyPolicy base_;
  std::uint64_t episode_seed_ = 0;
  std::unique_ptr<UavState> sim_;
  std::vector<std::uint8_t> mask_;
  std::vector<Candidate> candidates_;
  std::vector<int> rollout_actions_;
  std::vector<double> rollout_rewards_;
  // Fortification: the best known action sequence from slot plan_start_ on, and the eq. (19)
  // reward of each of its slots.
  std::vector<int> plan_;
  std::vector<double> plan_rewards_;
  int plan_start_ = -1;
  int last_rollouts_ = 0;
  double last_planned_return_ = 0.0;
};

// The planner configured from game.config() (ConfigError on a bad planner.base_policy).
std::unique_ptr<Policy> make_planner(const UavGame& game);

}  // namespace uavnav::env
