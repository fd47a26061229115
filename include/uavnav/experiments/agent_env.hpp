// A trained network acting on the UAV environment through the agents' view of it
// (env/agent_view.hpp: the action set, reward shaping and features of agent.*).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "uavnav/core/config.hpp"
#include "uavnav/env/agent_view.hpp"
#include "uavnav/env/policy.hpp"
#include "uavnav/env/uav_env.hpp"
#include "uavnav/rl/network.hpp"
#include "uavnav/rl/q_head.hpp"

namespace uavnav::experiments {

// A stored network acting greedily on Q over the agent's action set (Alg. 1, step 3).
class ModelPolicy final : public env::Policy {
 public:
  ModelPolicy(rl::Mlp net, env::AgentView view, std::string name, rl::QHead head);
  int select_action(const env::State& state) override;
  std::string name() const override { return name_; }

 private:
  rl::Mlp net_;
  env::AgentView view_;
  std::string name_;
  rl::Workspace ws_;
  rl::QHead head_;
  std::vector<std::uint8_t> mask_;
  std::vector<float> scratch_;
  std::unique_ptr<env::UavState> lookahead_;
};

// Test-time search (docs/planner.md, "The agent as the rollout policy"): the rollout planner of
// config.planner (method rollout, its depth and tie rule) trying `candidates` joint actions per
// decision, each line finished by `agent`, whose own choice is the first candidate. With one
// candidate it plays the agent; at full depth it never scores below it on an episode.
std::unique_ptr<env::Policy> with_search(std::unique_ptr<env::Policy> agent, const Config& config,
                                         int candidates);
// "uavnav+search4": how reports name an agent that searches with `candidates`.
std::string search_policy_name(const std::string& agent, int candidates);
// ConfigError naming `option` unless 0 (no search) <= candidates <= kMaxJointActions.
void check_search_candidates(int candidates, const std::string& option = "--search-candidates");

}  // namespace uavnav::experiments
