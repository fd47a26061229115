#include "uavnav/env/planner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "uavnav/core/error.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/env/shaping.hpp"

namespace uavnav::env {

PlannerOptions planner_options(const Config& config) {
  PlannerOptions options;
  const PlannerConfig& planner = config.planner;
  if (planner.method == "rollout") {
    options.method = PlannerMethod::kRollout;
  } else if (planner.method == "mcts") {
    options.method = PlannerMethod::kMcts;
  } else {
    throw ConfigError("planner.method = '" + planner.method +
                      "': allowed values are 'rollout' and 'mcts'");
  }
  const std::string& base = planner.base_policy;
  if (base != "greedy-shaped" && base != "greedy") {
    throw ConfigError("planner.base_policy = '" + base +
                      "': allowed values are 'greedy-shaped' and 'greedy'");
  }
  options.base.coverage_shaping = base == "greedy-shaped";
  options.base.shaping_weight = config.baseline.shaping_weight;
  options.base.tie_break = parse_tie_break(config.baseline.greedy_tie_break);
  options.candidates = planner.candidates;
  options.depth_slots = planner.depth_slots;
  options.mcts_iterations = planner.mcts_iterations;
  options.mcts_exploration = planner.mcts_exploration;
  return options;
}

std::unique_ptr<Policy> make_planner(const UavGame& game) {
  return std::make_unique<RolloutPlanner>(planner_options(game.config()));
}

void RolloutPlanner::begin_episode(std::uint64_t episode_seed) {
  episode_seed_ = episode_seed;
  base_.begin_episode(derive_seed(episode_seed, Stream::kPolicy));
  if (rollout_policy_) rollout_policy_->begin_episode(derive_seed(episode_seed, Stream::kPolicy));
  plan_.clear();
  plan_start_ = -1;
}

void RolloutPlanner::rank(const UavState& state, std::vector<Candidate>& out) {
  mask_.resize(static_cast<std::size_t>(state.num_distinct_actions()));
  state.safe_actions_mask(mask_);
  out.clear();
  const bool shaped = options_.base.coverage_shaping;
  const int uncovered_before = shaped ? state.uncovered_points() : 0;
  for (std::size_t a = 0; a < mask_.size(); ++a) {
    if (mask_[a] == 0) continue;
    const double reward =
        one_step_reward(state, static_cast<int>(a), shaped ? options_.base.shaping_weight : 0.0,
                        uncovered_before, *sim_);
    const StepRecord& step = sim_->last_step();
    out.push_back({static_cast<int>(a), {reward, step.ee_bit_per_j, step.mean_normalised_aoi}});
  }
  if (out.empty()) throw std::logic_error("planner: state has no valid joint action");
  const bool by_reward_only = options_.base.tie_break == TieBreak::kFirst;
  std::stable_sort(
      out.begin(), out.end(), [by_reward_only](const Candidate& x, const Candidate& y) {
        return by_reward_only ? x.score.reward > y.score.reward : ee_rule_prefers(x.score, y.score);
      });
}

int RolloutPlanner::base_action(const UavState& state) {
  return rollout_policy_ ? rollout_policy_->select_action(state) : base_.select_action(state);
}

double RolloutPlanner::finish(int slots, bool record, double total) {
  for (int played = 0; !sim_->is_terminal() && (slots <= 0 || played < slots); ++played) {
    const int action = base_action(*sim_);
    const double reward = sim_->apply_action(action);
    total += reward;
    if (record) {
      line_actions_.push_back(action);
      line_rewards_.push_back(reward);
    }
  }
  return total;
}

double RolloutPlanner::rollout(const UavState& from, int first, bool record) {
  sim_->copy_from(from);
  if (options_.base.tie_break == TieBreak::kRandom) {  // own stream per (slot, candidate)
    base_.begin_episode(derive_seed(episode_seed_, Stream::kPolicy,
                                    static_cast<std::uint64_t>(from.time_slot()) * 65536u +
                                        static_cast<std::uint64_t>(first) + 1u));
  }
  if (record) {
    line_actions_.assign(1, first);
    line_rewards_.clear();
  }
  const double reward = sim_->apply_action(first);
  if (record) line_rewards_.push_back(reward);
  const int depth = options_.depth_slots;
  if (depth == 1) return reward;
  return finish(depth > 0 ? depth - 1 : 0, record, reward);
}

double RolloutPlanner::search_rollout(const UavState& state, int known_action,
                                      double known_return) {
  std::size_t count = candidates_.size();
  if (options_.candidates > 0) count = std::min<std::size_t>(count, options_.candidates);
  double best_return = 0.0;
  int rollouts = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const int first = candidates_[k].action;
    const bool known = first == known_action;
    // The known line's return is the rollout's, summed in the same order (see select_action).
    const double value = known ? known_return : rollout(state, first, true);
    rollouts += known ? 0 : 1;
    if (k == 0 || value > best_return) {  // ties: the base policy's order
      best_return = value;
      if (known) {
        const auto from = static_cast<std::ptrdiff_t>(state.time_slot() - plan_start_);
        best_actions_.assign(plan_.begin() + from, plan_.end());
        best_rewards_.assign(plan_rewards_.begin() + from, plan_rewards_.end());
      } else {
        std::swap(best_actions_, line_actions_);  // the recorded line: no second rollout
        std::swap(best_rewards_, line_rewards_);
      }
    }
  }
  last_rollouts_ = rollouts;
  std::swap(line_actions_, best_actions_);
  std::swap(line_rewards_, best_rewards_);
  return best_return;
}

double RolloutPlanner::search_mcts(const UavState& state) {
  const UavGame& game = state.game();
  nodes_.clear();
  const auto new_node = [&](const UavState& from, int action) {
    const std::size_t index = nodes_.size();
    if (node_states_.size() <= index) node_states_.push_back(std::make_unique<UavState>(game));
    UavState& s = *node_states_[index];
    s.copy_from(from);
    Node node;
    if (action >= 0) node.reward = s.apply_action(action);
    node.action = action;
    node.terminal = s.is_terminal();
    nodes_.push_back(std::move(node));
    return static_cast<int>(index);
  };
  new_node(state, -1);
  nodes_[0].ranked = candidates_;
  nodes_[0].ranked_done = true;
  const double exploration = options_.mcts_exploration * game.config().mdp.alpha1;
  std::vector<int> best_actions;
  std::vector<double> best_rewards;
  double best_return = 0.0;
  for (int iteration = 0; iteration < options_.mcts_iterations; ++iteration) {
    path_.assign(1, 0);
    line_actions_.clear();
    line_rewards_.clear();
    int node = 0;
    double leaf_return = 0.0;
    while (!nodes_[static_cast<std::size_t>(node)].terminal) {
      Node* n = &nodes_[static_cast<std::size_t>(node)];
      if (!n->ranked_done) {
        rank(*node_states_[static_cast<std::size_t>(node)], n->ranked);
        n->ranked_done = true;
      }
      // Progressive widening: 1 + floor(sqrt(visits)) children, the base policy's best first.
      const std::size_t allowed = std::min<std::size_t>(
          n->ranked.size(),
          1 + static_cast<std::size_t>(std::sqrt(static_cast<double>(n->visits))));
      if (n->children.size() < allowed) {
        const int action = n->ranked[n->children.size()].action;
        const int child = new_node(*node_states_[static_cast<std::size_t>(node)], action);
        n = &nodes_[static_cast<std::size_t>(node)];  // new_node may move the nodes
        n->children.push_back(child);
        path_.push_back(child);
        line_actions_.push_back(action);
        line_rewards_.push_back(nodes_[static_cast<std::size_t>(child)].reward);
        if (!nodes_[static_cast<std::size_t>(child)].terminal) {
          sim_->copy_from(*node_states_[static_cast<std::size_t>(child)]);
          if (options_.base.tie_break == TieBreak::kRandom) {
            base_.begin_episode(
                derive_seed(episode_seed_, Stream::kPolicy,
                            static_cast<std::uint64_t>(state.time_slot()) * 1048576u +
                                static_cast<std::uint64_t>(iteration) + 1u));
          }
          leaf_return = finish(options_.depth_slots, true, 0.0);
        }
        break;
      }
      // UCB1 on the mean return through each child.
      const double log_visits = std::log(static_cast<double>(n->visits));
      int chosen = -1;
      double chosen_score = 0.0;
      for (const int c : n->children) {
        const Node& child = nodes_[static_cast<std::size_t>(c)];
        const double mean = child.reward + child.value_sum / child.visits;
        const double score = mean + exploration * std::sqrt(log_visits / child.visits);
        if (chosen < 0 || score > chosen_score) {
          chosen = c;
          chosen_score = score;
        }
      }
      node = chosen;
      path_.push_back(node);
      line_actions_.push_back(nodes_[static_cast<std::size_t>(node)].action);
      line_rewards_.push_back(nodes_[static_cast<std::size_t>(node)].reward);
    }
    // Back up the line's return-to-go at every node of the path.
    double value = leaf_return;
    for (std::size_t k = path_.size(); k-- > 0;) {
      Node& n = nodes_[static_cast<std::size_t>(path_[k])];
      ++n.visits;
      n.value_sum += value;
      value += n.reward;
    }
    // The line's return from the root, summed in play order (as the episode will sum it).
    double line_return = 0.0;
    for (const double r : line_rewards_) line_return += r;
    if (iteration == 0 || line_return > best_return) {
      best_return = line_return;
      best_actions = line_actions_;
      best_rewards = line_rewards_;
    }
  }
  last_rollouts_ = options_.mcts_iterations;
  line_actions_ = std::move(best_actions);
  line_rewards_ = std::move(best_rewards);
  return best_return;
}

int RolloutPlanner::select_action(const State& state) {
  const UavState* uav = &UavState::of(state, "planner");
  if (state.is_terminal()) throw std::invalid_argument("planner: the state is terminal");
  if (!sim_ || &sim_->game() != &uav->game()) {
    sim_ = std::make_unique<UavState>(uav->game());
    node_states_.clear();
    plan_.clear();
    plan_start_ = -1;
  }
  const int t = uav->time_slot();
  rank(*uav, candidates_);
  if (rollout_policy_) {  // its own choice first: the first line is its own trajectory
    const int own = rollout_policy_->select_action(*uav);
    const auto it = std::find_if(candidates_.begin(), candidates_.end(),
                                 [own](const Candidate& c) { return c.action == own; });
    if (it != candidates_.end()) std::rotate(candidates_.begin(), it, it + 1);
  }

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
  // The plan's line from here is the rollout of its action at this slot (the base policy from
  // the same state, to the end), so search_rollout need not play it again; not with random
  // ties, whose stream depends on the slot of the rollout.
  const int known_action = have_plan && options_.base.tie_break != TieBreak::kRandom
                               ? plan_[static_cast<std::size_t>(t - plan_start_)]
                               : -1;
  const double best_return = options_.method == PlannerMethod::kMcts
                                 ? search_mcts(*uav)
                                 : search_rollout(*uav, known_action, plan_tail);
  if (!full_depth) {
    last_planned_return_ = best_return;
    return line_actions_.front();
  }
  if (have_plan && plan_tail >= best_return) {  // fortified: keep the better known plan
    last_planned_return_ = plan_tail;
    return plan_[static_cast<std::size_t>(t - plan_start_)];
  }
  plan_ = line_actions_;  // adopt the best line found
  plan_rewards_ = line_rewards_;
  plan_start_ = t;
  last_planned_return_ = best_return;
  return plan_.front();
}

}  // namespace uavnav::env
