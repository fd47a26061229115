// The planner (docs/planner.md): an online, model-based reference policy. At each slot it
// clones the current state and searches forward with the simulator; every search ends its
// lines with the base policy (greedy-shaped or greedy) for `depth_slots` slots (0: to the end
// of the episode), scored by the true eq. (19) return. After reset an episode has no random
// draws left (docs/model.md, "One slot"), so a simulated line is the exact future of its
// actions: the planner uses the model, never a draw the episode has not made.
//   rollout: the base policy's best `candidates` joint actions of A_{s_t} are each rolled out
//            once (one-step lookahead with a base policy, Bertsekas' rollout algorithm);
//   mcts:    UCT over joint actions, `mcts_iterations` per decision, children opened in the
//            base policy's order as the visits grow (progressive widening).
// Both are "fortified" at full depth: the planner keeps the best action sequence found so far
// and follows it unless the search beats it, so its return is never below its base policy's
// on any episode.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "uavnav/env/baselines.hpp"
#include "uavnav/env/policy.hpp"
#include "uavnav/env/uav_env.hpp"

namespace uavnav::env {

enum class PlannerMethod { kRollout, kMcts };

struct PlannerOptions {
  PlannerMethod method = PlannerMethod::kRollout;
  GreedyOptions base{TieBreak::kEe, true};  // the rollout (and ranking) policy
  int candidates = 16;                      // rollout: 0 = every action of A_{s_t}
  int depth_slots = 0;                      // 0 = to the end of the episode
  int mcts_iterations = 128;
  double mcts_exploration = 1.0;  // in units of alpha_1
};

// From config.planner and config.baseline (planner.method and .base_policy parsed here, once).
PlannerOptions planner_options(const Config& config);

class RolloutPlanner : public Policy {
 public:
  explicit RolloutPlanner(PlannerOptions options) : options_(options), base_(options.base) {}
  // Test-time search with another policy (a trained agent, docs/planner.md): every simulated
  // line is finished by `rollout_policy` instead of options.base, and its choice at the
  // current state leads the candidates (the rest in options.base's one-slot order), so with
  // one candidate the planner plays that policy, and at full depth its return is never below
  // that policy's. The policy must be a function of the state alone (deterministic, no
  // memory across slots), as a trained agent is, because a line's continuation is reused.
  RolloutPlanner(PlannerOptions options, std::unique_ptr<Policy> rollout_policy)
      : options_(options), base_(options.base), rollout_policy_(std::move(rollout_policy)) {}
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
  struct Node {  // of the mcts tree
    int action = 0;
    double reward = 0.0;  // eq. (19) reward of the edge into this node
    bool terminal = false;
    bool ranked_done = false;
    int visits = 0;
    double value_sum = 0.0;  // sum of the returns-to-go from this node's state
    std::vector<int> children;
    std::vector<Candidate> ranked;
  };
  // The valid actions of A_{s} for `state`, in the base policy's order (its choice first).
  void rank(const UavState& state, std::vector<Candidate>& out);
  // Plays the base policy on sim_ (already at the line's state) for at most `slots` slots
  // (0: to the end), adding each eq. (19) reward to `total` in play order (the order the
  // episode sums them, so equal lines compare equal); with record, appends to line_*.
  double finish(int slots, bool record, double total);
  // Copies `from` into sim_, plays `first`, then finish(); returns the return from `from`.
  double rollout(const UavState& from, int first, bool record);
  // The searches: the best return found from `state`; with the best line in line_*.
  // search_rollout takes the line of `known_action` (if a candidate) as the plan's tail from
  // this slot, of return `known_return`, instead of rolling it out.
  double search_rollout(const UavState& state, int known_action, double known_return);
  double search_mcts(const UavState& state);

  // The policy that finishes the lines: rollout_policy_ when given, else base_.
  int base_action(const UavState& state);

  PlannerOptions options_;
  GreedyPolicy base_;
  std::unique_ptr<Policy> rollout_policy_;
  std::uint64_t episode_seed_ = 0;
  std::unique_ptr<UavState> sim_;
  std::vector<std::uint8_t> mask_;
  std::vector<Candidate> candidates_;
  std::vector<int> line_actions_;
  std::vector<double> line_rewards_;
  std::vector<int> best_actions_;  // search_rollout: the best line so far
  std::vector<double> best_rewards_;
  // mcts: the tree of this decision and the states of its nodes (storage reused).
  std::vector<Node> nodes_;
  std::vector<std::unique_ptr<UavState>> node_states_;
  std::vector<int> path_;
  // Fortification: the best known action sequence from slot plan_start_ on, and the eq. (19)
  // reward of each of its slots.
  std::vector<int> plan_;
  std::vector<double> plan_rewards_;
  int plan_start_ = -1;
  int last_rollouts_ = 0;
  double last_planned_return_ = 0.0;
};

// The planner configured from game.config() (ConfigError on a bad planner key).
std::unique_ptr<Policy> make_planner(const UavGame& game);

}  // namespace uavnav::env
