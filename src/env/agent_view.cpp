// The agents' view of the UAV environment (agent_view.hpp).
#include "uavnav/env/agent_view.hpp"

#include <algorithm>
#include <stdexcept>

#include "uavnav/core/error.hpp"
#include "uavnav/env/shaping.hpp"

namespace uavnav::env {

ActionSet parse_action_set(const std::string& name) {
  if (name == "safe") return ActionSet::kSafe;
  if (name == "valid") return ActionSet::kValid;
  throw ConfigError("agent.action_set = '" + name + "': allowed values are 'safe' and 'valid'");
}

std::string action_set_name(ActionSet set) { return set == ActionSet::kSafe ? "safe" : "valid"; }

Shaping parse_shaping(const std::string& name) {
  if (name == "coverage") return Shaping::kCoverage;
  if (name == "none") return Shaping::kNone;
  throw ConfigError("agent.reward_shaping = '" + name +
                    "': allowed values are 'coverage' and 'none'");
}

Features parse_features(const std::string& name) {
  if (name == "moves") return Features::kMoves;
  if (name == "env") return Features::kEnv;
  if (name == "lookahead") return Features::kLookahead;
  throw ConfigError("agent.features = '" + name +
                    "': allowed values are 'moves', 'env' and 'lookahead'");
}

AgentView agent_view(const AgentConfig& config) {
  return {parse_action_set(config.action_set), parse_shaping(config.reward_shaping),
          parse_features(config.features), config.aoi_miss_ee_weight};
}

namespace {
constexpr int kMoveFeatures = 6;
}  // namespace

int agent_observation_size(const UavGame& game, Features features) {
  const int moves = game.num_uavs() * game.moves_per_uav() * kMoveFeatures;
  switch (features) {
    case Features::kEnv:
      return game.observation_size();
    case Features::kMoves:
      return game.observation_size() + moves;
    case Features::kLookahead:
      return game.observation_size() + moves + game.num_distinct_actions();
  }
  return game.observation_size();
}

int lookahead_offset(const UavGame& game, Features features) {
  return features == Features::kLookahead ? agent_observation_size(game, Features::kMoves) : -1;
}

void agent_observation(const UavState& state, const AgentView& view, std::span<float> out,
                       UavState* scratch) {
  const Features features = view.features;
  const UavGame& game = state.game();
  const int base = game.observation_size();
  state.observation(out.first(static_cast<std::size_t>(base)));
  if (features == Features::kEnv) return;
  if (features == Features::kLookahead) {
    // The one-step reward of every action of the agent's set, as the agent is paid it (shaped
    // or not): what greedy (greedy-shaped) ranks the actions by; 0 elsewhere and at the end.
    if (scratch == nullptr)
      throw std::invalid_argument("agent_observation: lookahead needs a scratch state");
    const int offset = lookahead_offset(game, features);
    float* prior = out.data() + offset;
    const int n = game.num_distinct_actions();
    std::fill(prior, prior + n, 0.0f);
    if (!state.is_terminal()) {
      std::uint8_t mask[kMaxJointActions];
      agent_action_mask(state, view.action_set, std::span<std::uint8_t>(mask, n));
      const int before = state.uncovered_points();
      for (int a = 0; a < n; ++a) {
        if (mask[a] == 0) continue;
        prior[a] = static_cast<float>(
            one_step_reward(state, a, view.shaping == Shaping::kCoverage ? 1.0 : 0.0, before,
                            *scratch, view.aoi_miss_ee_weight));
      }
    }
  }
  const Config& c = game.config();
  const auto& graph = game.graph();
  const int P = game.num_points();
  // Data waiting at each point: its devices' buffers, normalised by what a point with an
  // average share of the devices holds when full (capped at 1).
  float pending[256];
  const int np = std::min(P, 256);
  std::fill(pending, pending + np, 0.0f);
  const auto& devices = state.layout().devices;
  for (std::size_t i = 0; i < devices.size(); ++i) {
    if (devices[i].point < np) {
      pending[devices[i].point] +=
          static_cast<float>(state.device_buffer_bits(static_cast<int>(i)));
    }
  }
  const double full =
      c.data.device_buffer_bits * std::max<double>(1.0, devices.size()) / std::max(1, P - 1);
  const double max_link = c.propulsion.max_speed_mps * c.scenario.slot_s;
  float* f = out.data() + base;
  for (int u = 0; u < game.num_uavs(); ++u) {
    const int at = state.uav_point(u);
    for (int k = 0; k < game.moves_per_uav(); ++k) {
      const int to = game.move_target(at, k);
      if (to < 0 || to >= np) {
        std::fill(f, f + kMoveFeatures, 0.0f);
      } else {
        f[0] = 1.0f;
        f[1] = static_cast<float>(std::min(1.0, pending[to] / full));
        f[2] = static_cast<float>(state.normalised_aoi(to));
        f[3] = state.point_visited(to) ? 0.0f : 1.0f;
        f[4] = to == scenario::kBsPoint ? 1.0f : 0.0f;
        f[5] = k == 0 ? 0.0f
                      : static_cast<float>(std::min(1.0, graph.link_length_m(at, to) / max_link));
      }
      f += kMoveFeatures;
    }
  }
}

void agent_action_mask(const UavState& state, ActionSet set, std::span<std::uint8_t> mask) {
  if (set == ActionSet::kValid) {
    state.legal_actions_mask(mask);
  } else {
    state.safe_actions_mask(mask);
  }
}

AgentState::AgentState(std::unique_ptr<UavState> base, AgentView view)
    : base_(std::move(base)), view_(view), scratch_(base_->num_distinct_actions()) {
  if (view_.features == Features::kLookahead) {
    lookahead_ = std::make_unique<UavState>(base_->game());
  }
}

void AgentState::observation(std::span<float> out) const {
  agent_observation(*base_, view_, out, lookahead_.get());
}

void AgentState::legal_actions_mask(std::span<std::uint8_t> mask) const {
  agent_action_mask(*base_, view_.action_set, mask);
}

bool AgentState::is_legal(int joint_action) const {
  if (joint_action < 0 || joint_action >= num_distinct_actions()) return false;
  agent_action_mask(*base_, view_.action_set, scratch_);
  return scratch_[joint_action] != 0;
}

double AgentState::apply_action(int joint_action) {
  const bool coverage = view_.shaping == Shaping::kCoverage;
  const int before = coverage ? base_->uncovered_points() : 0;
  const double reward = base_->apply_action(joint_action);
  return training_reward(*base_, reward, coverage ? 1.0 : 0.0, before, view_.aoi_miss_ee_weight);
}

std::unique_ptr<State> AgentState::clone() const {
  auto copy = std::make_unique<UavState>(base_->game());
  copy->copy_from(*base_);
  return std::make_unique<AgentState>(std::move(copy), view_);
}

void AgentState::copy_from(const State& other) {
  const auto* o = dynamic_cast<const AgentState*>(&other);
  if (o == nullptr) throw std::invalid_argument("AgentState::copy_from: not an AgentState");
  base_->copy_from(*o->base_);
  view_ = o->view_;
  if (view_.features == Features::kLookahead && !lookahead_) {
    lookahead_ = std::make_unique<UavState>(base_->game());
  }
}

std::unique_ptr<State> AgentGame::new_initial_state(std::uint64_t episode_seed) const {
  return std::make_unique<AgentState>(game_.new_state(episode_seed), view_);
}

void AgentGame::reset(State& state, std::uint64_t episode_seed) const {
  game_.reset(dynamic_cast<AgentState&>(state).base(), episode_seed);
}

}  // namespace uavnav::env
