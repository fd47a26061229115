// A trained network acting through the agents' view (agent_env.hpp).
#include "uavnav/experiments/agent_env.hpp"

#include <stdexcept>

#include "uavnav/core/error.hpp"
#include "uavnav/env/planner.hpp"

namespace uavnav::experiments {

ModelPolicy::ModelPolicy(rl::Mlp net, env::AgentView view, std::string name, rl::QHead head)
    : net_(std::move(net)),
      view_(view),
      name_(std::move(name)),
      ws_(net_, 1),
      head_(std::move(head)),
      mask_(head_.num_actions()),
      scratch_(head_.num_actions()) {
  if (net_.output_size() != head_.output_size()) {
    throw std::invalid_argument("ModelPolicy: network outputs do not fit the head");
  }
}

int ModelPolicy::select_action(const env::State& state) {
  const env::UavState& uav = env::UavState::of(state, "ModelPolicy");
  if (view_.features == env::Features::kLookahead &&
      (!lookahead_ || &lookahead_->game() != &uav.game())) {
    lookahead_ = std::make_unique<env::UavState>(uav.game());
  }
  env::agent_observation(uav, view_, std::span<float>(ws_.input().data(), net_.input_size()),
                         lookahead_.get());
  env::agent_action_mask(uav, view_.action_set, mask_);
  rl::forward(net_, ws_, 1);
  const int a =
      head_.best_action(ws_.output().data(), ws_.input().data(), mask_, scratch_.data(), nullptr);
  if (a < 0) throw std::invalid_argument("ModelPolicy: no valid action");
  return a;
}

void check_search_candidates(int candidates, const std::string& option) {
  if (candidates < 0 || candidates > kMaxJointActions) {
    throw ConfigError(option + " = " + std::to_string(candidates) +
                      ": allowed are 0 (no search) to " + std::to_string(kMaxJointActions) +
                      " joint actions per decision");
  }
}

std::unique_ptr<env::Policy> with_search(std::unique_ptr<env::Policy> agent, const Config& config,
                                         int candidates) {
  check_search_candidates(candidates);
  if (candidates == 0) throw std::invalid_argument("with_search: candidates must be >= 1");
  env::PlannerOptions options = env::planner_options(config);
  options.method = env::PlannerMethod::kRollout;
  options.candidates = candidates;
  return std::make_unique<env::RolloutPlanner>(options, std::move(agent));
}

std::string search_policy_name(const std::string& agent, int candidates) {
  return agent + "+search" + std::to_string(candidates);
}

}  // namespace uavnav::experiments
