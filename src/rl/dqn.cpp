#include "uavnav/rl/dqn.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "uavnav/core/config_schema.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/rl/config_rules.hpp"
#include "uavnav/rl/simd_kernels.hpp"

namespace uavnav::rl {

Algo parse_algo(const std::string& name) {
  if (name == "dqn-replay") return Algo::kDqnReplay;
  if (name == "dqn") return Algo::kDqn;
  if (name == "uavnav") return Algo::kUavnav;
  throw ConfigError("--algo '" + name + "': allowed values are 'dqn-replay', 'dqn' and 'uavnav'");
}

std::string algo_name(Algo algo) {
  switch (algo) {
    case Algo::kDqnReplay:
      return "dqn-replay";
    case Algo::kDqn:
      return "dqn";
    case Algo::kUavnav:
      return "uavnav";
  }
  return "dqn-replay";
}

const AgentConfig& agent_config(const Config& config, Algo algo) {
  return algo == Algo::kUavnav ? config.agent_uavnav : config.agent;
}

std::string agent_section(Algo algo) { return algo == Algo::kUavnav ? "agent_uavnav" : "agent"; }

TargetKind parse_target(const std::string& name) {
  if (name == "max") return TargetKind::kMax;
  if (name == "double") return TargetKind::kDouble;
  throw ConfigError("agent.target = '" + name + "': allowed values are 'max' and 'double'");
}

ReplayKind parse_replay(const std::string& name) {
  if (name == "uniform") return ReplayKind::kUniform;
  if (name == "prioritized") return ReplayKind::kPrioritized;
  throw ConfigError("agent.replay = '" + name +
                    "': allowed values are 'uniform' and 'prioritized'");
}

float large_margin_loss(std::span<const float> q, int expert, float margin, int* best) {
  int arg = expert;
  float top = q[expert];
  for (int a = 0; a < static_cast<int>(q.size()); ++a) {
    const float v = a == expert ? q[a] : q[a] + margin;
    if (v > top) {
      top = v;
      arg = a;
    }
  }
  if (best != nullptr) *best = arg;
  return top - q[expert];
}

void validate_agent_config(const AgentConfig& c, Algo algo) {
  // The section's own rows and check, so the limits are those of a config file.
  static const ConfigSchema kAgent({agent_config_section()});
  static const ConfigSchema kUavnav({uavnav_agent_config_section()});
  Config config;
  (algo == Algo::kUavnav ? config.agent_uavnav : config.agent) = c;
  // The demonstrations' room in M depends on the scenario's horizon, which the whole config
  // checks (validate_config); here only the agent's own limits.
  config.scenario.horizon_slots = 1;
  (algo == Algo::kUavnav ? kUavnav : kAgent).validate(config);
}

std::uint64_t estimate_agent_bytes(Algo algo, const AgentConfig& c, int obs_size, int num_actions) {
  // The joint head is the largest (dueling adds one output, branching needs fewer).
  const std::vector<int> shape = network_shape(c, obs_size, num_actions + 1);
  std::uint64_t params = 0, widest = 0;
  for (std::size_t l = 1; l < shape.size(); ++l) {
    params += static_cast<std::uint64_t>(shape[l - 1]) * shape[l] + shape[l];
    widest = std::max<std::uint64_t>(widest, shape[l]);
  }
  const std::uint64_t batch = algo == Algo::kDqn ? 1 : static_cast<std::uint64_t>(c.batch_size);
  const std::uint64_t memory =
      algo == Algo::kDqn ? 1 : static_cast<std::uint64_t>(c.replay_capacity);
  // Online, target, gradient and the optimiser's two moments; workspaces per layer and batch
  // column.
  const std::uint64_t network =
      5 * params * sizeof(float) + 3 * batch * (widest + obs_size) * shape.size() * sizeof(float);
  // Per transition two observations, the next mask, five scalars and the priority tree.
  const std::uint64_t replay =
      memory * (2 * static_cast<std::uint64_t>(obs_size) * sizeof(float) + num_actions + 40);
  return network + replay;
}

namespace {
[[noreturn]] void bad(Algo algo, const std::string& key, const std::string& value,
                      const std::string& allowed) {
  throw ConfigError(agent_section(algo) + "." + key + " = " + value + ": must be " + allowed);
}
}  // namespace

void check_agent_memory(Algo algo, const AgentConfig& c, int obs_size, int num_actions) {
  const std::uint64_t bytes = estimate_agent_bytes(algo, c, obs_size, num_actions);
  if (bytes <= kMaxAgentBytes) return;
  AgentConfig no_replay = c;
  no_replay.replay_capacity = 1;
  const bool replay_dominates =
      estimate_agent_bytes(algo, no_replay, obs_size, num_actions) * 2 < bytes;
  const std::string mib = std::to_string(bytes >> 20) + " MiB";
  if (replay_dominates) {
    bad(algo, "replay_capacity", std::to_string(c.replay_capacity),
        "smaller: the agent would need about " + mib + " (" + std::to_string(obs_size) +
            " inputs per observation), more than the " + std::to_string(kMaxAgentBytes >> 30) +
            " GiB limit");
  }
  bad(algo, "hidden_units",
      std::to_string(c.hidden_units) + " with " + agent_section(algo) +
          ".hidden_layers = " + std::to_string(c.hidden_layers),
      "smaller: the network would need about " + mib + ", more than the " +
          std::to_string(kMaxAgentBytes >> 30) + " GiB limit");
}

std::vector<int> network_shape(const AgentConfig& config, int obs_size, int outputs) {
  std::vector<int> shape{obs_size};
  for (int l = 0; l < config.hidden_layers; ++l) shape.push_back(config.hidden_units);
  shape.push_back(outputs);
  return shape;
}

QHead make_head(const AgentConfig& config, std::vector<int> action_factors, int prior_offset) {
  return QHead(parse_head(config.head), std::move(action_factors), prior_offset);
}

int epsilon_decay_length(const AgentConfig& c) {
  int length = c.epsilon_decay_episodes;
  if (c.epsilon_decay_max_fraction > 0.0 && c.train_episodes > 0) {
    // floor(fraction x budget), at least 1; the 1e-9 keeps 0.6 x 40 at 24, not 23.
    const int cap = std::max(
        1, static_cast<int>(std::floor(c.epsilon_decay_max_fraction * c.train_episodes + 1e-9)));
    length = std::min(length, cap);
  }
  return length;
}

double epsilon_at(const AgentConfig& c, int episode) {
  const int length = epsilon_decay_length(c);
  if (length <= 0 || episode >= length) return c.epsilon_end;
  const double f = static_cast<double>(episode) / length;
  return c.epsilon_start + f * (c.epsilon_end - c.epsilon_start);
}

GreedyActor::GreedyActor(const Mlp& net, QHead head)
    : ws_(net, 1), head_(std::move(head)), scratch_(head_.num_actions()) {
  if (net.output_size() != head_.output_size()) {
    throw std::invalid_argument("GreedyActor: network outputs do not fit the head");
  }
}

int GreedyActor::act(const Mlp& net, std::span<const float> obs,
                     std::span<const std::uint8_t> mask) {
  std::copy(obs.begin(), obs.end(), ws_.input().data());
  forward(net, ws_, 1);
  return head_.best_action(ws_.output().data(), ws_.input().data(), mask, scratch_.data(),
                           &last_value_);
}

namespace {
std::vector<int> factors_or_joint(std::vector<int> factors, int num_actions) {
  if (factors.empty()) factors = {num_actions};
  return factors;
}

// The loss of one TD error d and its derivative (eq. 27: d^2; Huber with delta 1).
float loss_and_slope(Loss loss, float d, float* slope) {
  if (loss == Loss::kMse) {
    *slope = 2.0f * d;
    return d * d;
  }
  const float ad = std::fabs(d);
  *slope = ad <= 1.0f ? d : std::copysign(1.0f, d);
  return ad <= 1.0f ? 0.5f * d * d : ad - 0.5f;
}
}  // namespace

DqnAgent::DqnAgent(Algo algo, const AgentConfig& config, int obs_size, int num_actions,
                   std::uint64_t seed, std::vector<int> action_factors, int action_prior_offset)
    : algo_(algo),
      config_((validate_agent_config(config, algo),
               check_agent_memory(algo, config, obs_size, num_actions), config)),
      obs_size_(obs_size),
      num_actions_(num_actions),
      batch_size_(algo == Algo::kDqn ? 1 : config.batch_size),
      loss_(parse_loss(config.loss)),
      target_kind_(parse_target(config.target)),
      replay_kind_(parse_replay(config.replay)),
      gamma_n_(static_cast<float>(std::pow(config.gamma, config.n_step))),
      head_(make_head(config, factors_or_joint(std::move(action_factors), num_actions),
                      action_prior_offset)),
      online_(network_shape(config, obs_size, head_.output_size())),
      target_(online_.layer_sizes()),
      optimizer_(parse_optimizer(config.optimizer), config.learning_rate, config.momentum,
                 online_.num_params()),
      memory_(algo == Algo::kDqn ? 1 : config.replay_capacity, obs_size, num_actions),
      batch_(obs_size, batch_size_),
      online_ws_(online_, batch_size_),
      next_ws_(online_, target_kind_ == TargetKind::kDouble ? batch_size_ : 1),
      actor_(online_, head_),
      target_actor_(online_, head_),
      targets_(Eigen::VectorXf::Zero(batch_size_)),
      td_abs_(Eigen::VectorXf::Zero(batch_size_)),
      grad_(Eigen::VectorXf::Zero(online_.num_params())),
      scratch_(num_actions),
      qc_(head_.components()),
      dqc_(head_.components()),
      margin_grad_(head_.output_size()),
      pending_obs_(Eigen::MatrixXf::Zero(obs_size, config.n_step)),
      pending_actions_(config.n_step, 0),
      pending_rewards_(config.n_step, 0.0),
      pending_experts_(config.n_step, -1),
      best_next_(batch_size_, -1) {
  if (head_.num_actions() != num_actions) {
    throw std::invalid_argument("DqnAgent: action factors do not multiply to num_actions");
  }
  if (algo == Algo::kDqn && config.demo_episodes > 0) {
    throw ConfigError(agent_section(algo) +
                      ".demo_episodes = " + std::to_string(config.demo_episodes) +
                      ": dqn has no replay memory to keep demonstrations in; allowed: 0");
  }
  if (algo == Algo::kDqn && config.expert_label_rate > 0.0) {
    throw ConfigError(agent_section(algo) +
                      ".expert_label_rate = " + config_number_text(config.expert_label_rate) +
                      ": dqn has no replay memory to keep labels in; allowed: 0");
  }
  online_.initialise(derive_seed(seed, Stream::kNetworkInit), Init::kHe);
  if (action_prior_offset >= 0) {
    // With an action prior the network learns a correction to it: the output layer starts
    // at 0, so the untrained agent acts on the prior alone (greedy on the one-step reward).
    const int last = online_.num_layers() - 1;
    online_.params()
        .segment(online_.weight_offset(last), online_.num_params() - online_.weight_offset(last))
        .setZero();
  }
  target_.params() = online_.params();
  valid_.reserve(num_actions);
  if (replay_kind_ == ReplayKind::kPrioritized) memory_.enable_priorities();
  begin_episode(0);
}

void DqnAgent::begin_episode(int episode) {
  const double last = std::max(1, config_.train_episodes - 1);
  const double progress = std::min(1.0, std::max(0, episode) / last);
  beta_ = config_.priority_beta_start + progress * (1.0 - config_.priority_beta_start);
}

int DqnAgent::greedy_action(std::span<const float> obs, std::span<const std::uint8_t> mask) {
  return actor_.act(online_, obs, mask);
}

int DqnAgent::select_action(std::span<const float> obs, std::span<const std::uint8_t> mask,
                            double epsilon, Rng& rng) {
  if (rng.uniform() < epsilon) {
    valid_.clear();
    for (int a = 0; a < num_actions_; ++a) {
      if (mask[a] != 0) valid_.push_back(a);
    }
    if (valid_.empty()) throw std::invalid_argument("select_action: no valid action");
    return valid_[rng.uniform_int(static_cast<std::uint32_t>(valid_.size()))];
  }
  const int a = greedy_action(obs, mask);
  if (a < 0) throw std::invalid_argument("select_action: no valid action");
  return a;
}

float DqnAgent::bootstrap_value(std::span<const float> next_obs,
                                std::span<const std::uint8_t> next_mask, bool done) {
  if (done) return 0.0f;
  const int best = target_actor_.act(target_, next_obs, next_mask);
  return best < 0 ? 0.0f : target_actor_.last_value();
}

void DqnAgent::refresh_bootstrap_values() {
  if (target_kind_ == TargetKind::kDouble) return;  // computed per update, not cached
  for (int i = 0; i < memory_.size(); ++i) {
    memory_.set_next_value(
        i, bootstrap_value(memory_.next_obs_at(i), memory_.next_mask_at(i), memory_.done_at(i)));
  }
}

void DqnAgent::remember(std::span<const float> obs, int action, double reward,
                        std::span<const float> next_obs, std::span<const std::uint8_t> next_mask,
                        bool done, int expert) {
  const int slot =
      memory_.push(obs, action, static_cast<float>(reward), next_obs, next_mask, done, expert);
  if (target_kind_ == TargetKind::kMax) {
    memory_.set_next_value(slot, bootstrap_value(next_obs, next_mask, done));
  }
}

void DqnAgent::emit_pending(std::span<const float> next_obs,
                            std::span<const std::uint8_t> next_mask, bool done) {
  const int n = config_.n_step;
  // sum_{k < count} gamma^k R_{t+k}, k ascending.
  double ret = 0.0, discount = 1.0;
  for (int k = 0; k < pending_count_; ++k) {
    ret += discount * pending_rewards_[(pending_start_ + k) % n];
    discount *= config_.gamma;
  }
  const int first = pending_start_;
  remember(std::span<const float>(pending_obs_.col(first).data(), obs_size_),
           pending_actions_[first], ret, next_obs, next_mask, done, pending_experts_[first]);
  pending_start_ = (pending_start_ + 1) % n;
  --pending_count_;
}

bool DqnAgent::observe(std::span<const float> obs, int action, double reward,
                       std::span<const float> next_obs, std::span<const std::uint8_t> next_mask,
                       bool done, Rng& replay_rng, double* loss, int expert) {
  const detail::FlushDenormalsScope flush;  // the stored values and the update
  const int n = config_.n_step;
  if (n == 1) {
    remember(obs, action, reward, next_obs, next_mask, done, expert);  // eq. (25) as in the paper
  } else {
    const int slot = (pending_start_ + pending_count_) % n;
    std::copy(obs.begin(), obs.end(), pending_obs_.col(slot).data());
    pending_actions_[slot] = action;
    pending_rewards_[slot] = reward;
    pending_experts_[slot] = expert;
    ++pending_count_;
    if (done) {
      while (pending_count_ > 0) emit_pending(next_obs, next_mask, true);
      pending_start_ = 0;
    } else if (pending_count_ == n) {
      emit_pending(next_obs, next_mask, false);
    }
  }
  ++env_steps_;
  if (env_steps_ < config_.learn_start_steps || memory_.size() == 0) return false;
  if (env_steps_ % config_.update_period != 0) return false;
  if (replay_kind_ == ReplayKind::kPrioritized) {
    memory_.sample_prioritized(replay_rng, batch_size_, beta_, batch_);
  } else {
    memory_.sample(replay_rng, batch_size_, batch_);
  }
  const double l = update(batch_);
  if (loss != nullptr) *loss = l;
  return true;
}

void DqnAgent::double_values(const Batch& batch) {
  // Double DQN: a* = argmax_{a' valid} Q(s', a'; theta), v = Q(s', a*; theta^-), computed for
  // the batch's s' now (theta changes every update, so nothing is cached).
  const int n = batch.size;
  for (int j = 0; j < n; ++j) {
    const auto next = memory_.next_obs_at(batch.slots[j]);
    std::copy(next.begin(), next.end(), next_ws_.input().col(j).data());
  }
  forward(online_, next_ws_, n);
  const QHead& head = head_;
  std::vector<int>& best = best_next_;
  std::fill(best.begin(), best.begin() + n, -1);
  for (int j = 0; j < n; ++j) {
    if (memory_.done_at(batch.slots[j])) continue;
    best[j] = head.best_action(next_ws_.output().col(j).data(), next_ws_.input().col(j).data(),
                               memory_.next_mask_at(batch.slots[j]), scratch_.data(), nullptr);
  }
  forward(target_, next_ws_, n);
  for (int j = 0; j < n; ++j) {
    const float v = best[j] < 0 ? 0.0f
                                : head.value(next_ws_.output().col(j).data(),
                                             next_ws_.input().col(j).data(), best[j]);
    targets_[j] = batch.rewards[j] + gamma_n_ * v;
  }
}

double DqnAgent::general_loss(const Batch& batch) {
  // Every output through the head: the mean over samples (and head components) of the
  // weighted loss, dL/d outputs into the workspace for backward().
  const int n = batch.size;
  const QHead& head = head_;
  const int c = head.components();
  const float scale = 1.0f / static_cast<float>(n * c);
  double total = 0.0;
  const bool margin = margin_active();
  for (int j = 0; j < n; ++j) {
    const float* out = online_ws_.output().col(j).data();
    head.component_values(out, online_ws_.input().col(j).data(), batch.actions[j], qc_.data());
    const float w = batch.weighted ? batch.weights[j] : 1.0f;
    float abs_sum = 0.0f;
    for (int u = 0; u < c; ++u) {
      const float d = qc_[u] - targets_[j];
      float slope = 0.0f;
      total += static_cast<double>(w) * loss_and_slope(loss_, d, &slope);
      dqc_[u] = slope * w * scale;
      abs_sum += std::fabs(d);
    }
    td_abs_[j] = abs_sum / static_cast<float>(c);
    float* dout = online_ws_.output_grad().col(j).data();
    head.component_backward(batch.actions[j], dqc_.data(), dout);
    if (margin && batch.experts[j] >= 0) {
      total += static_cast<double>(c) * margin_loss(batch, j, dout);
    }
  }
  return total / (static_cast<double>(n) * c);
}

double DqnAgent::margin_loss(const Batch& batch, int j, float* dout) {
  // lambda_E J of a demonstration (large_margin_loss over the joint Q through the head), and
  // its gradient lambda_E (dQ(s, best) - dQ(s, a_E)) / n added to dL/d outputs.
  const int n = batch.size;
  const QHead& head = head_;
  const float* out = online_ws_.output().col(j).data();
  const float* in = online_ws_.input().col(j).data();
  head.joint_values(out, in, scratch_.data());
  const int expert = batch.experts[j];
  int best = expert;
  const float lambda = static_cast<float>(config_.demo_loss_weight);
  const float loss =
      large_margin_loss(scratch_, expert, static_cast<float>(config_.demo_margin), &best);
  if (best == expert) return 0.0;
  // The joint Q is the mean of the head's c components, so each gets 1/c of the slope.
  const int c = head.components();
  const float g = lambda / static_cast<float>(n * c);
  const int m = head.output_size();
  for (const auto& [action, sign] : {std::pair<int, float>{best, 1.0f}, {expert, -1.0f}}) {
    std::fill(dqc_.begin(), dqc_.end(), sign * g);
    head.component_backward(action, dqc_.data(), margin_grad_.data());
    for (int i = 0; i < m; ++i) dout[i] += margin_grad_[i];
  }
  return static_cast<double>(lambda) * loss;
}

void DqnAgent::end_demonstrations() { memory_.keep_first(memory_.size()); }

bool DqnAgent::margin_active() const {
  if (config_.demo_loss_weight <= 0.0) return false;
  return memory_.kept() > 0 || (config_.demo_episodes == 0 && config_.expert_label_rate > 0.0);
}

double DqnAgent::update(const Batch& batch) {
  const detail::FlushDenormalsScope flush;  // nests in observe()'s
  const int n = batch.size;
  if (target_kind_ == TargetKind::kDouble) {
    double_values(batch);
  } else {
    // Targets of eq. (25): v is the masked max over a' under theta^-, cached in M.
    targets_.head(n) = batch.rewards.head(n) + gamma_n_ * batch.next_values.head(n);
  }
  online_ws_.input().leftCols(n) = batch.obs.leftCols(n);
  double l = 0.0;
  if (head_.kind() == HeadKind::kJoint && head_.prior_offset() < 0 && !margin_active()) {
    // Eq. (27) on Q(s, a; theta) of the chosen actions, then one optimiser step.
    const std::span<const int> actions(batch.actions.data(), n);
    forward_selected(online_, online_ws_, n, actions);
    l = td_loss(loss_, online_ws_, targets_, n, batch.weighted ? batch.weights.data() : nullptr);
    td_abs_.head(n) = (online_ws_.selected().head(n) - targets_.head(n)).cwiseAbs();
    backward_selected(online_, online_ws_, n, actions, grad_);
  } else {
    forward(online_, online_ws_, n);
    l = general_loss(batch);
    backward(online_, online_ws_, n, grad_);
  }
  optimizer_.step(online_.params(), grad_);
  if (memory_.prioritized()) {
    for (int j = 0; j < n; ++j) {
      // A non-finite error is left to the divergence check at the episode's end.
      if (std::isfinite(td_abs_[j])) {
        memory_.set_priority(batch.slots[j], td_abs_[j], config_.priority_alpha,
                             config_.priority_epsilon);
      }
    }
  }
  ++updates_;
  if (updates_ % config_.target_sync_steps == 0) {
    target_.params() = online_.params();
    refresh_bootstrap_values();
  }
  return l;
}

void DqnAgent::set_counters(std::int64_t env_steps, std::int64_t updates) {
  env_steps_ = env_steps;
  updates_ = updates;
}

}  // namespace uavnav::rl
