#include "uavnav/env/baselines.hpp"

#include <algorithm>
#include <bit>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "uavnav/core/error.hpp"
#include "uavnav/env/shaping.hpp"
#include "uavnav/env/uav_env.hpp"
#include "uavnav/scenario/scenario.hpp"

namespace uavnav::env {
namespace {

// Fills `candidates` with the valid joint actions of `state`.
void valid_actions(const State& state, std::vector<std::uint8_t>& mask,
                   std::vector<int>& candidates) {
  mask.resize(static_cast<std::size_t>(state.num_distinct_actions()));
  state.legal_actions_mask(mask);
  candidates.clear();
  for (std::size_t a = 0; a < mask.size(); ++a) {
    if (mask[a] != 0) candidates.push_back(static_cast<int>(a));
  }
  if (candidates.empty()) throw std::logic_error("state has no valid joint action");
}

// Every baseline refuses a terminal state the same way (an episode that is over has no
// action; stay and patrol would otherwise return one).
void require_live(const State& state, const char* who) {
  if (state.is_terminal()) {
    throw std::logic_error(std::string(who) + ": the episode is over (terminal state at slot " +
                           std::to_string(state.time_slot()) + "); no action to choose");
  }
}

}  // namespace

// ---- random -------------------------------------------------------------------------------

void RandomPolicy::begin_episode(std::uint64_t episode_seed) {
  rng_.reseed(derive_seed(episode_seed, Stream::kPolicy));
}

int RandomPolicy::select_action(const State& state) {
  require_live(state, "random policy");
  valid_actions(state, mask_, candidates_);
  return candidates_[rng_.uniform_int(static_cast<std::uint32_t>(candidates_.size()))];
}

// ---- stay ---------------------------------------------------------------------------------

int StayPolicy::select_action(const State& state) {
  require_live(state, "stay policy");
  return 0;
}

// ---- greedy -------------------------------------------------------------------------------

TieBreak parse_tie_break(const std::string& name) {
  if (name == "ee") return TieBreak::kEe;
  if (name == "random") return TieBreak::kRandom;
  if (name == "first") return TieBreak::kFirst;
  throw ConfigError("baseline.greedy_tie_break = '" + name +
                    "': allowed values are 'ee', 'random' and 'first'");
}

bool ee_rule_prefers(const GreedyScore& candidate, const GreedyScore& incumbent) {
  if (candidate.reward != incumbent.reward) return candidate.reward > incumbent.reward;
  if (candidate.ee_bit_per_j != incumbent.ee_bit_per_j) {
    return candidate.ee_bit_per_j > incumbent.ee_bit_per_j;
  }
  return candidate.mean_aoi < incumbent.mean_aoi;
}

void GreedyPolicy::begin_episode(std::uint64_t episode_seed) {
  rng_.reseed(derive_seed(episode_seed, Stream::kPolicy));
}

int GreedyPolicy::select_action(const State& state) {
  require_live(state, "greedy policy");
  const UavState* uav = &UavState::of(state, "greedy policy");
  if (!scratch_ || &scratch_->game() != &uav->game()) {
    scratch_ = std::make_unique<UavState>(uav->game());
  }
  // The agents' action set A_{s_t} (Sec. V-A).
  mask_.resize(static_cast<std::size_t>(state.num_distinct_actions()));
  uav->safe_actions_mask(mask_);
  const int uncovered_before = options_.coverage_shaping ? uav->uncovered_points() : 0;
  int best_action = -1;
  double best_reward = 0.0, best_ee = 0.0, best_aoi = 0.0;
  std::uint32_t ties = 0;  // actions seen at best_reward (random tie-break)
  for (std::size_t a = 0; a < mask_.size(); ++a) {
    if (mask_[a] == 0) continue;
    const double reward = one_step_reward(
        *uav, static_cast<int>(a), options_.coverage_shaping ? options_.shaping_weight : 0.0,
        uncovered_before, *scratch_, options_.ee_credit ? options_.aoi_miss_ee_weight : 0.0);
    const StepRecord& step = scratch_->last_step();
    bool take = best_action < 0 || reward > best_reward;
    if (!take && reward == best_reward) {
      switch (options_.tie_break) {
        case TieBreak::kEe:
          take = ee_rule_prefers({reward, step.ee_bit_per_j, step.mean_normalised_aoi},
                                 {best_reward, best_ee, best_aoi});
          break;
        case TieBreak::kRandom:  // reservoir sampling: each tied action kept with prob. 1/k
          take = rng_.uniform_int(ties + 1) == 0;
          break;
        case TieBreak::kFirst:
          break;
      }
      ++ties;
    } else if (take) {
      ties = 1;
    }
    if (take) {
      best_action = static_cast<int>(a);
      best_reward = reward;
      best_ee = step.ee_bit_per_j;
      best_aoi = step.mean_normalised_aoi;
    }
  }
  if (best_action < 0) throw std::logic_error("greedy: state has no valid joint action");
  last_best_reward_ = best_reward;
  last_best_ee_ = best_ee;
  last_best_aoi_ = best_aoi;
  return best_action;
}

// ---- random-safe --------------------------------------------------------------------------

RandomSafePolicy::RandomSafePolicy(const UavGame& game) : game_(game) {}

void RandomSafePolicy::begin_episode(std::uint64_t episode_seed) {
  rng_.reseed(derive_seed(episode_seed, Stream::kPolicy));
}

int RandomSafePolicy::select_action(const State& state) {
  require_live(state, "random-safe policy");
  const UavState& uav = UavState::of(state, "random-safe policy");
  if (&uav.game() != &game_) throw std::invalid_argument("random-safe: state of another game");
  valid_actions(state, mask_, candidates_);
  targets_.clear();
  for (const int a : candidates_) {
    if (!uav.would_violate_trajectory(a)) targets_.push_back(a);
  }
  if (targets_.empty()) return 0;  // all-stay enters no point
  return targets_[rng_.uniform_int(static_cast<std::uint32_t>(targets_.size()))];
}

// ---- patrol -------------------------------------------------------------------------------

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Dijkstra from `source` where entering point q costs the link length plus entry_cost[q]
// (infinite: forbidden); ties go to the lower point index. parent[source] = -1, unreachable
// points -2.
void shortest_path_tree(const scenario::TrajectoryGraph& graph, int source,
                        const std::vector<double>& entry_cost, std::vector<int>& parent,
                        std::vector<double>& dist) {
  const int n = graph.num_points();
  parent.assign(static_cast<std::size_t>(n), -2);
  dist.assign(static_cast<std::size_t>(n), kInf);
  std::vector<std::uint8_t> done(static_cast<std::size_t>(n), 0);
  dist[source] = 0.0;
  parent[source] = -1;
  for (int iter = 0; iter < n; ++iter) {
    int best = -1;
    for (int p = 0; p < n; ++p) {
      if (done[p] == 0 && dist[p] < kInf && (best < 0 || dist[p] < dist[best])) best = p;
    }
    if (best < 0) break;
    done[best] = 1;
    for (const scenario::Link& link : graph.adjacency[best]) {
      if (entry_cost[link.to] == kInf || done[link.to] != 0) continue;
      const double d = dist[best] + link.length_m + entry_cost[link.to];
      if (d < dist[link.to] || (d == dist[link.to] && best < parent[link.to])) {
        dist[link.to] = d;
        parent[link.to] = best;
      }
    }
  }
}

// Path from p up to the root of `parent` (excluding p, including the root).
std::vector<int> path_to_root(const std::vector<int>& parent, int p) {
  std::vector<int> path;
  for (int q = parent[p]; q >= 0; q = parent[q]) path.push_back(q);
  return path;
}

}  // namespace

PatrolPolicy::PatrolPolicy(const UavGame& game, int dwell_slots)
    : game_(game), dwell_slots_(dwell_slots) {
  if (dwell_slots < 1) {
    throw ConfigError("baseline.patrol_dwell_slots = " + std::to_string(dwell_slots) +
                      ": must be >= 1");
  }
}

void PatrolPolicy::begin_episode(std::uint64_t episode_seed) {
  (void)episode_seed;
  planned_ = false;
}

// Partition of the non-b points into one region per UAV (each region plus b connected and
// holding the UAV's start point), then one cycle per UAV over its region.
void PatrolPolicy::plan(const UavState& state) {
  const scenario::TrajectoryGraph& graph = game_.graph();
  const int n = graph.num_points();
  const int num_uavs = game_.num_uavs();
  const int b = scenario::kBsPoint;
  constexpr int kNobody = -2;  // visited on the way to b, patrolled by nobody
  std::vector<int> region(static_cast<std::size_t>(n), -1);  // patrolling UAV per point
  std::vector<std::uint32_t> visitors(static_cast<std::size_t>(n), 0);
  std::vector<int> start(static_cast<std::size_t>(num_uavs));
  for (int u = 0; u < num_uavs; ++u) {
    start[u] = state.uav_point(u);
    visitors[start[u]] |= 1u << u;
  }
  std::vector<int> parent;
  std::vector<double> dist;
  std::vector<double> cost(static_cast<std::size_t>(n));
  approach_.assign(static_cast<std::size_t>(num_uavs), {});
  // 1. Each UAV's way to b: the shortest path through the fewest points that other UAVs
  //    start at or pass on their way. A point two UAVs visit is patrolled by nobody (any
  //    further entry would break (15)); so (15) can break only on these first flights.
  constexpr double kForeignCost = 1e9;
  for (int u = 0; u < num_uavs; ++u) {
    if (start[u] == b) continue;
    for (int p = 0; p < n; ++p) {
      cost[p] = (p == b || (visitors[p] & ~(1u << u)) == 0) ? 0.0 : kForeignCost;
    }
    shortest_path_tree(graph, b, cost, parent, dist);
    approach_[u] = path_to_root(parent, start[u]);
    for (const int q : approach_[u]) visitors[q] |= 1u << u;
  }
  for (int p = 0; p < n; ++p) {
    if (p == b || visitors[p] == 0) continue;
    const bool single = (visitors[p] & (visitors[p] - 1)) == 0;
    region[p] = single ? std::countr_zero(visitors[p]) : kNobody;
  }
  // A UAV patrols only what it reaches through b and its own points.
  for (int u = 0; u < num_uavs; ++u) {
    for (int p = 0; p < n; ++p) cost[p] = (p == b || region[p] == u) ? 0.0 : kInf;
    shortest_path_tree(graph, b, cost, parent, dist);
    for (int p = 0; p < n; ++p) {
      if (region[p] == u && parent[p] == -2) region[p] = kNobody;
    }
  }
  // 2. Grow the regions: the UAV with the fewest points takes its frontier point closest to
  //    b (ties: lower UAV, then lower point index).
  std::fill(cost.begin(), cost.end(), 0.0);
  shortest_path_tree(graph, b, cost, parent, dist);
  const std::vector<double> dist_to_b = dist;
  std::vector<int> load(static_cast<std::size_t>(num_uavs), 0);
  for (int p = 0; p < n; ++p) {
    if (region[p] >= 0) ++load[region[p]];
  }
  for (;;) {
    int best_uav = -1;
    int best_point = -1;
    for (int u = 0; u < num_uavs; ++u) {
      int frontier = -1;
      for (int p = 0; p < n; ++p) {
        if (p != b && region[p] != u) continue;
        for (const scenario::Link& link : graph.adjacency[p]) {
          const int q = link.to;
          if (q == b || region[q] != -1) continue;
          if (frontier < 0 || dist_to_b[q] < dist_to_b[frontier] ||
              (dist_to_b[q] == dist_to_b[frontier] && q < frontier)) {
            frontier = q;
          }
        }
      }
      if (frontier >= 0 && (best_uav < 0 || load[u] < load[best_uav])) {
        best_uav = u;
        best_point = frontier;
      }
    }
    if (best_uav < 0) break;
    region[best_point] = best_uav;
    ++load[best_uav];
  }
  // 3. Per UAV: shortest-path tree of its region plus b, rooted at b; targets in depth-first
  //    preorder (children by index); per target: fly b -> p, stay, fly p -> b.
  assigned_points_.assign(static_cast<std::size_t>(num_uavs), {});
  cycles_.assign(static_cast<std::size_t>(num_uavs), {});
  cursor_.assign(static_cast<std::size_t>(num_uavs), 0);
  on_cycle_.assign(static_cast<std::size_t>(num_uavs), false);
  for (int u = 0; u < num_uavs; ++u) {
    for (int p = 0; p < n; ++p) cost[p] = (p == b || region[p] == u) ? 0.0 : kInf;
    shortest_path_tree(graph, b, cost, parent, dist);
    std::vector<std::vector<int>> children(static_cast<std::size_t>(n));
    for (int p = 0; p < n; ++p) {
      if (parent[p] >= 0) children[parent[p]].push_back(p);
    }
    std::vector<int> stack = {b};
    while (!stack.empty()) {
      const int p = stack.back();
      stack.pop_back();
      if (p != b) assigned_points_[u].push_back(p);
      for (auto it = children[p].rbegin(); it != children[p].rend(); ++it) stack.push_back(*it);
    }
    for (const int target : assigned_points_[u]) {
      const std::vector<int> up = path_to_root(parent, target);  // parent(target), ..., b
      for (auto it = up.rbegin() + 1; it != up.rend(); ++it) cycles_[u].push_back(*it);
      for (int k = 0; k < dwell_slots_; ++k) cycles_[u].push_back(target);
      for (const int q : up) cycles_[u].push_back(q);
    }
  }
  planned_ = true;
}

int PatrolPolicy::next_point(int uav, int current_point) {
  if (!on_cycle_[uav]) {
    if (cursor_[uav] < approach_[uav].size()) return approach_[uav][cursor_[uav]++];
    on_cycle_[uav] = true;
    cursor_[uav] = 0;
  }
  const std::vector<int>& cycle = cycles_[uav];
  if (cycle.empty()) return current_point;
  const int next = cycle[cursor_[uav]];
  cursor_[uav] = (cursor_[uav] + 1) % cycle.size();
  return next;
}

int PatrolPolicy::select_action(const State& state) {
  require_live(state, "patrol policy");
  const UavState& uav = UavState::of(state, "patrol policy");
  if (&uav.game() != &game_) throw std::invalid_argument("patrol: state of another game");
  if (!planned_ || state.time_slot() == 0) plan(uav);
  const scenario::TrajectoryGraph& graph = game_.graph();
  std::vector<int>& moves = moves_;
  moves.assign(static_cast<std::size_t>(game_.num_uavs()), 0);
  for (int u = 0; u < game_.num_uavs(); ++u) {
    const int here = uav.uav_point(u);
    const int next = next_point(u, here);
    if (next == here || uav.num_moves(u) <= 1) continue;
    const std::vector<scenario::Link>& links = graph.adjacency[here];
    for (std::size_t k = 0; k < links.size(); ++k) {
      if (links[k].to == next) moves[u] = static_cast<int>(k) + 1;
    }
  }
  return game_.encode_action(moves);
}

// ---- factory ------------------------------------------------------------------------------

const std::vector<std::string>& baseline_policy_names() {
  static const std::vector<std::string> kNames = {
      "random", "random-safe", "stay", "patrol", "greedy", "greedy-shaped", "greedy-credit"};
  return kNames;
}

std::unique_ptr<Policy> make_baseline_policy(const std::string& name, const UavGame& game) {
  const BaselineConfig& config = game.config().baseline;
  if (name == "greedy" || name == "greedy-shaped") {
    return std::make_unique<GreedyPolicy>(GreedyOptions{parse_tie_break(config.greedy_tie_break),
                                                        name == "greedy-shaped", false, 0.0,
                                                        config.shaping_weight});
  }
  if (name == "greedy-credit") {  // the uavnav agent's training reward, its weight included
    return std::make_unique<GreedyPolicy>(
        GreedyOptions{parse_tie_break(config.greedy_tie_break), true, true,
                      game.config().agent_uavnav.aoi_miss_ee_weight});
  }
  if (name == "random") return std::make_unique<RandomPolicy>();
  if (name == "random-safe") return std::make_unique<RandomSafePolicy>(game);
  if (name == "stay") return std::make_unique<StayPolicy>();
  if (name == "patrol") return std::make_unique<PatrolPolicy>(game, config.patrol_dwell_slots);
  std::ostringstream allowed;
  for (std::size_t k = 0; k < baseline_policy_names().size(); ++k) {
    allowed << (k > 0 ? ", " : "") << baseline_policy_names()[k];
  }
  throw ConfigError("policy '" + name + "' is unknown; allowed: " + allowed.str());
}

}  // namespace uavnav::env
