#include "uavnav/env/planner.hpp"

#include <algorithm>
#include <stdexcept>

#include "uavnav/core/error.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/env/shaping.hpp"

namespace uavnav::env {

PlannerOptions planner_options(const Config& config) {
  PlannerOptions options;
  const std::string& base = config.planner.base_policy;
  if (base != "greedy-shaped" && base != "greedy") {
    throw ConfigError("planner.base_policy = '" + base +
                      "': allowed values are 'greedy-shaped' and 'greedy'");
  }
  options.base.coverage_shaping = base == "greedy-shaped";
  options.base.tie_break = parse_tie_break(config.baseline.greedy_tie_break);
  options.candidates = config.planner.candidates;
  options.depth_slots = config.planner.depth_slots;
  return options;
}

std::unique_ptr<Policy> make_planner(const UavGame& game) {
  return std::make_unique<RolloutPlanner>(planner_options(game.config()));
}

void RolloutPlanner::begin_episode(std::uint64_t episode_seed) {
  episode_seed_ = episode_seed;
  base_.begin_episode(derive_seed(episode_seed, Stream::kPolicy));
  plan_.clear();
  plan_start_ = -1;
}

double RolloutPlanner::rollout(const UavState& from, int first, bool record) {
  sim_->copy_from(from);
  if (options_.base.tie_break == TieBreak::kRandom) {  // own stream per (slot, candidate)
    base_.begin_episode(derive_seed(episode_seed_, Stream::kPolicy,
                                    static_cast<std::uint64_t>(from.time_slot()) * 65536u +
                                        static_cast<std::uint64_t>(first) + 1u));
  }
  if (record) {
    rollout_actions_.clear();
    rollout_rewards_.clear();
  }
  double total = 0.0;
  int action = first;
  for (int played = 0;; ++played) {
    const double reward = sim_->apply_action(action);
    total += reward;
    if (record) {
      rollout_actions_.push_back(action);
      rollout_rewards_.push_back(reward);
    }
    if (sim_->is_terminal() || (options_.depth_slots > 0 && played + 1 >= options_.depth_slots))
      break;
    action = base_.select_action(*sim_);
  }
  return total;
}

int RolloutPlanner::select_action(const State& state) {
  const auto* uav = dynamic_cast<const UavState*>(&state);
  if (uav == nullptr) throw std::invalid_argument("planner needs a UavState");
  if (state.is_terminal()) throw std::invalid_argument("planner: the state is terminal");
  if (!sim_ || &sim_->game() != &uav->game()) {
    sim_ = std::make_unique<UavState>(uav->game());
    plan_.clear();
    plan_start_ = -1;
  }
  const int t = uav->time_slot();

  // Rank A_{s_t} by the base policy's one-slot score (its own order: the first is its choice).
  mask_.resize(static_cast<std::size_t>(state.num_distinct_actions()));
  uav->safe_actions_mask(mask_);
  candidates_.clear();
  const bool shaped = options_.base.coverage_shaping;
  const int uncovered_before = shaped ? uav->uncovered_points() : 0;
  for (std::size_t a = 0; a < mask_.size(); ++a) {
    if (mask_[a] == 0) continue;
    sim_->copy_from(*uav);
    double reward = sim_->apply_action(static_cast<int>(a));
    if (shaped) reward = coverage_shaped_reward(*sim_, reward, uncovered_before);
    const StepRecord& step = sim_->last_step();
    candidates_.push_back(
        {static_cast<int>(a), {reward, step.ee_bit_per_j, step.mean_normalised_aoi}});
  }
  if (candidates_.empty()) throw std::logic_error("planner: state has no valid joint action");
  const bool by_reward_only = options_.base.tie_break == TieBreak::kFirst;
  std::stable_sort(candidates_.begin(), candidates_.end(),
                   [by_reward_only](const Candidate& x, const Candidate& y) {
                     return by_reward_only ? x.score.reward > y.score.reward
                                           : ee_rule_prefers(x.score, y.score);
                   });
  std::size_t count = candidates_.size();
  if (options_.candidates > 0) count = std::min<std::size_t>(count, options_.candidates);

  const bool full_depth = options_.depth_slots == 0;
  // The plan still applies when this is the slot it expects (the same episode, our action).
  const bool have_plan = full_depth && plan_start_ >= 0 && t >= plan_start_ &&
                         t - plan_start_ < static_cast<int>(plan_.size());
  double plan_tail = 0.0;
  if (have_plan) {
    for (std::size_t k = static_cast<std::size_t>(t - plan_start_); k < plan_.size(); ++k) {
      plan_tail += plan_rewards_[k];
    }
  }

  int best = -1;
  double best_return = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    const double value = rollout(*uav, candidates_[k].action, false);
    if (best < 0 || value > best_return) {  // ties: the base policy's order
      best = static_cast<int>(k);
      best_return = value;
    }
  }
  last_rollouts_ = static_cast<int>(count);

  if (!full_depth) {
    last_planned_return_ = best_return;
    return candidates_[static_cast<std::size_t>(best)].action;
  }
  if (have_plan && plan_tail >= best_return) {  // fortified: keep the better known plan
    last_planned_return_ = plan_tail;
    return plan_[static_cast<std::size_t>(t - plan_start_)];
  }
  // Adopt the winning rollout as the plan (replayed once more to record it and its rewards).
  rollout(*uav, candidates_[static_cast<std::size_t>(best)].action, true);
  plan_ = rollout_actions_;
  plan_rewards_ = rollout_rewards_;
  plan_start_ = t;
  last_planned_return_ = best_return;
  return plan_.front();
}

}  // namespace uavnav::env
