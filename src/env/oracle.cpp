#include "uavnav/env/oracle.hpp"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>

#include "uavnav/channel/units.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/format.hpp"

namespace uavnav::env {

void check_oracle_instance(const Config& config) {
  const auto refuse = [](const std::string& key, int value, int limit) {
    throw ConfigError("oracle: " + key + " = " + std::to_string(value) +
                      " is beyond what the exact search handles (at most " + std::to_string(limit) +
                      "; the oracle is for small instances, " + "docs/planner.md)");
  };
  if (config.scenario.num_uavs > kOracleMaxUavs)
    refuse("scenario.num_uavs", config.scenario.num_uavs, kOracleMaxUavs);
  if (config.scenario.num_points > kOracleMaxPoints)
    refuse("scenario.num_points", config.scenario.num_points, kOracleMaxPoints);
  if (config.scenario.horizon_slots > kOracleMaxHorizonSlots)
    refuse("scenario.horizon_slots", config.scenario.horizon_slots, kOracleMaxHorizonSlots);
}

RemainingRewardBound::RemainingRewardBound(const UavGame& game) : game_(game) {
  const int P = game.num_points(), U = game.num_uavs();
  const auto& graph = game.graph();
  constexpr int kFar = 1 << 29;
  hops_.assign(static_cast<std::size_t>(P) * P, kFar);
  std::vector<int> queue;
  for (int p = 0; p < P; ++p) {  // breadth-first from every point
    int* row = &hops_[static_cast<std::size_t>(p) * P];
    row[p] = 0;
    queue.assign(1, p);
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const int q = queue[head];
      for (const auto& link : graph.adjacency[q]) {
        if (row[link.to] == kFar) {
          row[link.to] = row[q] + 1;
          queue.push_back(link.to);
        }
      }
    }
  }
  backhaul_hops_.assign(static_cast<std::size_t>(U) * P, kFar);
  for (int u = 0; u < U; ++u)
    for (int p = 0; p < P; ++p)
      for (int q = 0; q < P; ++q)
        if (game.backhaul_capacity_bps(q, u) > 0.0) {
          int& h = backhaul_hops_[static_cast<std::size_t>(u) * P + p];
          h = std::min(h, hops_[static_cast<std::size_t>(p) * P + q]);
        }
  const Config& cfg = game.config();
  // Backhaul energy is tx power times airtime, at most the slot (channel::backhaul_energy_j).
  max_slot_energy_j_ = game.max_slot_flight_energy_j() +
                       channel::dbm_to_w(cfg.backhaul.tx_power_dbm) * cfg.scenario.slot_s;
  point_bits_.resize(static_cast<std::size_t>(P));
  point_devices_.resize(static_cast<std::size_t>(P));
}

double RemainingRewardBound::operator()(const UavState& state) const {
  if (state.is_terminal()) return 0.0;
  const Config& cfg = game_.config();
  const MdpConfig& mdp = cfg.mdp;
  const int P = game_.num_points(), U = game_.num_uavs();
  const int remaining = game_.horizon_slots() - state.time_slot();
  const double gen_bits = cfg.data.device_rate_bps * cfg.scenario.slot_s;
  const double cap_bits = cfg.data.device_buffer_bits;
  // Bits the devices covered by p hold now; their buffers grow by at most gen_bits a slot.
  double fullest = 0.0;
  for (int p = 0; p < P; ++p) {
    double bits = 0.0;
    const auto devices = state.devices_in_coverage(p);
    for (int i : devices) {
      bits += state.device_buffer_bits(i);
      fullest = std::max(fullest, state.device_buffer_bits(i));
    }
    point_bits_[static_cast<std::size_t>(p)] = bits;
    point_devices_[static_cast<std::size_t>(p)] = static_cast<int>(devices.size());
  }
  const bool cap_binds = fullest + gen_bits * remaining > cap_bits;
  const auto held_bits = [&](int p, int k) {  // at slot k ahead, before the uplink
    if (!cap_binds) return point_bits_[p] + gen_bits * k * point_devices_[p];
    double bits = 0.0;
    for (int i : state.devices_in_coverage(p))
      bits += std::min(cap_bits, state.device_buffer_bits(i) + gen_bits * k);
    return bits;
  };
  const double ee_ref = state.ee_ref_bit_per_j();
  const double min_energy_j = game_.min_slot_flight_energy_j();
  double carried[32], uplinked[32];  // per UAV: carried now, and the uplink bound so far
  int alive = 0;
  for (int u = 0; u < U; ++u) {
    carried[u] = state.carried_bits(u);
    uplinked[u] = 0.0;
    alive += state.uav_alive(u) ? 1 : 0;
  }
  double total = 0.0;
  for (int k = 1; k <= remaining; ++k) {
    double bits = 0.0;
    int flying = 0;       // UAVs surely alive during slot k
    bool played = false;  // slot k surely happens: some UAV surely alive after slot k - 1
    for (int u = 0; u < U; ++u) {
      if (!state.uav_alive(u)) continue;
      const double battery = state.battery_j(u);
      if (battery > (k - 1) * max_slot_energy_j_) played = true;
      if (battery > k * max_slot_energy_j_) ++flying;
      const int at = state.uav_point(u);
      double up = 0.0;
      for (int p = 0; p < P; ++p)
        if (hops_[static_cast<std::size_t>(at) * P + p] <= k) up = std::max(up, held_bits(p, k));
      uplinked[u] += up;
      bits += up;
      if (backhaul_hops_[static_cast<std::size_t>(u) * P + at] <= k)
        bits += carried[u] + uplinked[u];
    }
    const double energy_j = std::max(flying, 1) * min_energy_j;
    const double nee = energy_j > 0.0 ? std::min(1.0, bits / (ee_ref * energy_j)) : 1.0;
    double slot_bound = mdp.alpha1 * nee;
    if (nee < mdp.ee_threshold) slot_bound = -mdp.alpha1;  // (17) is surely broken
    total += played ? slot_bound : std::max(slot_bound, 0.0);
  }
  const int surely_uncovered = std::max(0, state.uncovered_points() - alive * remaining);
  return total - mdp.alpha1 * mdp.coverage_penalty_per_point * surely_uncovered;
}

double remaining_reward_upper_bound(const UavState& state) {
  return RemainingRewardBound(state.game())(state);
}

namespace {

// A bound below the incumbent by less than this is not trusted to cut (rounding of the sums).
constexpr double kCutMargin = 1e-9;

class BranchAndBound {
 public:
  BranchAndBound(const UavState& start, std::int64_t max_nodes)
      : game_(start.game()), bound_(start.game()), max_nodes_(max_nodes) {
    const int depth = game_.horizon_slots() - start.time_slot() + 1;
    for (int d = 0; d <= depth; ++d) {
      Level level;
      level.mask.resize(static_cast<std::size_t>(game_.num_distinct_actions()));
      levels_.push_back(std::move(level));
    }
    root_ = std::make_unique<UavState>(game_);
    root_->copy_from(start);
    path_.reserve(static_cast<std::size_t>(depth));
  }

  OracleResult solve(const std::vector<int>& warm_actions, double warm_return) {
    best_return_ = warm_return;
    best_actions_ = warm_actions;
    OracleResult result;
    result.warm_start_return = warm_return;
    search(*root_, 0, 0.0);
    result.best_return = best_return_;
    result.actions = best_actions_;
    result.nodes = nodes_;
    return result;
  }

 private:
  struct Child {
    int action = 0;
    double reward = 0.0;
    double bound = 0.0;  // reward + upper bound of what follows
    std::unique_ptr<UavState> state;
  };
  struct Level {
    std::vector<std::uint8_t> mask;
    std::vector<Child> children;
  };

  void search(const UavState& state, int depth, double accumulated) {
    Level& level = levels_[static_cast<std::size_t>(depth)];
    state.legal_actions_mask(level.mask);
    std::size_t n = 0;
    for (std::size_t a = 0; a < level.mask.size(); ++a) {
      if (level.mask[a] == 0) continue;
      if (n == level.children.size()) {
        level.children.push_back({0, 0.0, 0.0, std::make_unique<UavState>(game_)});
      }
      Child& c = level.children[n++];
      c.action = static_cast<int>(a);
      c.state->copy_from(state);
      c.reward = c.state->apply_action(c.action);
      if (++nodes_ > max_nodes_) {
        throw ConfigError("oracle: no proof of optimality within oracle.max_nodes = " +
                          shortest_double(static_cast<double>(max_nodes_)) +
                          " search nodes; raise oracle.max_nodes or shorten "
                          "scenario.horizon_slots");
      }
      c.bound = c.reward + bound_(*c.state);
    }
    // Most promising first (then the lower index): good sequences early, more cuts.
    std::stable_sort(level.children.begin(), level.children.begin() + static_cast<long>(n),
                     [](const Child& x, const Child& y) {
                       return x.bound != y.bound ? x.bound > y.bound : x.reward > y.reward;
                     });
    for (std::size_t k = 0; k < n; ++k) {
      Child& c = level.children[k];
      if (accumulated + c.bound <= best_return_ - kCutMargin) continue;  // cannot beat it
      path_.push_back(c.action);
      const double value = accumulated + c.reward;
      if (c.state->is_terminal()) {
        if (value > best_return_) {
          best_return_ = value;
          best_actions_ = path_;
        }
      } else {
        search(*c.state, depth + 1, value);
      }
      path_.pop_back();
    }
  }

  const UavGame& game_;
  RemainingRewardBound bound_;
  std::int64_t max_nodes_;
  std::vector<Level> levels_;
  std::unique_ptr<UavState> root_;
  std::vector<int> path_;
  std::vector<int> best_actions_;
  double best_return_ = 0.0;
  std::int64_t nodes_ = 0;
};

}  // namespace

OracleResult hindsight_optimum(const UavState& start) {
  const Config& config = start.game().config();
  check_oracle_instance(config);
  if (start.is_terminal()) throw std::invalid_argument("hindsight_optimum: terminal state");
  // Warm start: the full-depth planner over every action of A_{s_t}, played out.
  PlannerOptions warm = planner_options(config);
  warm.candidates = 0;
  warm.depth_slots = 0;
  RolloutPlanner planner(warm);
  planner.begin_episode(0);
  UavState sim(start.game());
  sim.copy_from(start);
  std::vector<int> warm_actions;
  double warm_return = 0.0;
  while (!sim.is_terminal()) {
    const int action = planner.select_action(sim);
    warm_actions.push_back(action);
    warm_return += sim.apply_action(action);
  }
  BranchAndBound search(start, static_cast<std::int64_t>(config.oracle.max_nodes));
  OracleResult result = search.solve(warm_actions, warm_return);
  result.root_upper_bound = RemainingRewardBound(start.game())(start);
  return result;
}

void OraclePolicy::begin_episode(std::uint64_t episode_seed) {
  (void)episode_seed;
  plan_start_ = -1;
}

int OraclePolicy::select_action(const State& state) {
  const UavState* uav = &UavState::of(state, "oracle");
  const int t = uav->time_slot();
  if (plan_start_ < 0 || t < plan_start_ ||
      t - plan_start_ >= static_cast<int>(solution_.actions.size())) {
    solution_ = hindsight_optimum(*uav);
    plan_start_ = t;
  }
  return solution_.actions[static_cast<std::size_t>(t - plan_start_)];
}

}  // namespace uavnav::env
