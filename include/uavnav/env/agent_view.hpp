// The UAV environment as the learning agents see it. Sec. V-A defines the agent's action set
// A_{s_t} as the joint moves that keep the trajectory constraints; with agent.action_set =
// "safe" (the default) the agents choose among the valid joint actions that do not violate
// (15) (all of them when none does), exactly the set the greedy baseline ends up choosing
// from, since it sees the -alpha_1 penalty of every violating move. "valid" offers every
// joint action whose moves exist (the environment's own mask).
//
// Reward shaping (agent.reward_shaping = "coverage", the default): the end-of-episode penalty
// of (16), alpha_1 c per point never visited, is credited when it is earned instead: +alpha_1 c
// in the slot a point is first visited, and the terminal penalty is removed. An episode's
// undiscounted shaped return is its return plus alpha_1 c times the points uncovered at the
// start, a constant of the scenario, so the best policy for the cumulative reward is
// unchanged; but with gamma = 0.7 the agent can see (16) at all. "none" trains on eq. (19)
// as is. Shaping is for training only: every reported return and metric is eq. (19)'s.
//
// Features (agent.features = "moves", the default): the environment's observation followed,
// for every UAV u and move k = 0..max_degree, by what that move leads to: [the move exists,
// data waiting at the target point (its devices' buffers, normalised), the target's
// normalised AoI, the target not yet visited, the target is b, link length / (v_max slot)].
// All are functions of the state the simulator exposes (the graph is fixed for a run);
// they let the network relate each output's moves to their consequences, which it cannot
// learn from coordinates in the training budget. "env" uses the observation alone.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "uavnav/env/game.hpp"
#include "uavnav/env/uav_env.hpp"

namespace uavnav::env {

enum class ActionSet { kSafe, kValid };
enum class Shaping { kCoverage, kNone };
enum class Features { kMoves, kEnv, kLookahead };
ActionSet parse_action_set(const std::string& name);  // "safe" | "valid"; ConfigError
std::string action_set_name(ActionSet set);
Shaping parse_shaping(const std::string& name);    // "coverage" | "none"; ConfigError
Features parse_features(const std::string& name);  // "moves" | "env" | "lookahead"; ConfigError

// The agent's choices: agent.action_set, agent.reward_shaping, agent.features.
struct AgentView {
  ActionSet action_set = ActionSet::kSafe;
  Shaping shaping = Shaping::kCoverage;
  Features features = Features::kMoves;
  double aoi_miss_ee_weight = 0.0;  // agent.aoi_miss_ee_weight (shaping.hpp)
};

// The agent's observation of `state` (size agent_observation_size(game, features)).
// "lookahead" appends the one-step reward (shaped as view.shaping) of every joint action of
// the agent's set (0 for the others), computed on `scratch` (a state of the same game).
int agent_observation_size(const UavGame& game, Features features);
void agent_observation(const UavState& state, const AgentView& view, std::span<float> out,
                       UavState* scratch = nullptr);
// Where the lookahead values start in the observation; -1 for the other features.
int lookahead_offset(const UavGame& game, Features features);
AgentView agent_view(const AgentConfig& config);  // ConfigError on unknown names

// The agent's mask for `state` (size num_distinct_actions()).
void agent_action_mask(const UavState& state, ActionSet set, std::span<std::uint8_t> mask);

class AgentState final : public State {
 public:
  AgentState(std::unique_ptr<UavState> base, AgentView view);
  int num_distinct_actions() const override { return base_->num_distinct_actions(); }
  void legal_actions_mask(std::span<std::uint8_t> mask) const override;
  bool is_legal(int joint_action) const override;
  double apply_action(int joint_action) override;
  bool is_terminal() const override { return base_->is_terminal(); }
  int time_slot() const override { return base_->time_slot(); }
  void observation(std::span<float> out) const override;
  std::unique_ptr<State> clone() const override;
  void copy_from(const State& other) override;
  const State& simulator_state() const override { return *base_; }
  const UavState& base() const { return *base_; }
  UavState& base() { return *base_; }

 private:
  std::unique_ptr<UavState> base_;
  AgentView view_;
  mutable std::vector<std::uint8_t> scratch_;
  std::unique_ptr<UavState> lookahead_;  // features = lookahead: the one-step clone
};

class AgentGame final : public Game {
 public:
  AgentGame(const UavGame& game, AgentView view) : game_(game), view_(view) {}
  std::unique_ptr<State> new_initial_state(std::uint64_t episode_seed) const override;
  void reset(State& state, std::uint64_t episode_seed) const override;
  int num_distinct_actions() const override { return game_.num_distinct_actions(); }
  std::vector<int> action_factors() const override { return game_.action_factors(); }
  int action_prior_offset() const override { return lookahead_offset(game_, view_.features); }
  int observation_size() const override { return agent_observation_size(game_, view_.features); }
  int horizon_slots() const override { return game_.horizon_slots(); }
  const UavGame& uav_game() const { return game_; }

 private:
  const UavGame& game_;
  AgentView view_;
};

}  // namespace uavnav::env
