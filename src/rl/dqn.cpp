#include "uavnav/rl/dqn.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "uavnav/core/error.hpp"

namespace uavnav::rl {

Algo parse_algo(const std::string& name) {
  if (name == "dqn-replay") return Algo::kDqnReplay;
  if (name == "dqn") return Algo::kDqn;
  throw ConfigError("--algo '" + name + "': allowed values are 'dqn-replay' and 'dqn'");
}

std::string algo_name(Algo algo) { return algo == Algo::kDqnReplay ? "dqn-replay" : "dqn"; }

namespace {
[[noreturn]] void bad(const std::string& key, const std::string& value,
                      const std::string& allowed) {
  throw ConfigError("agent." + key + " = " + value + ": must be " + allowed);
}
}  // namespace

void validate_agent_config(const AgentConfig& c) {
  if (c.hidden_layers < 1 || c.hidden_layers > 16)
    bad("hidden_layers", std::to_string(c.hidden_layers), "in [1, 16]");
  if (c.hidden_units < 1 || c.hidden_units > 4096)
    bad("hidden_units", std::to_string(c.hidden_units), "in [1, 4096]");
  if (!(c.gamma >= 0.0 && c.gamma <= 1.0)) bad("gamma", std::to_string(c.gamma), "in [0, 1]");
  (void)parse_optimizer(c.optimizer);
  (void)parse_loss(c.loss);
  if (!(c.learning_rate > 0.0 && std::isfinite(c.learning_rate)))
    bad("learning_rate", std::to_string(c.learning_rate), "> 0");
  if (!(c.momentum >= 0.0 && c.momentum < 1.0))
    bad("momentum", std::to_string(c.momentum), "in [0, 1)");
  if (c.replay_capacity < 1) bad("replay_capacity", std::to_string(c.replay_capacity), ">= 1");
  if (c.batch_size < 1) bad("batch_size", std::to_string(c.batch_size), ">= 1");
  if (c.target_sync_steps < 1)
    bad("target_sync_steps", std::to_string(c.target_sync_steps), ">= 1");
  if (!(c.epsilon_start >= 0.0 && c.epsilon_start <= 1.0))
    bad("epsilon_start", std::to_string(c.epsilon_start), "in [0, 1]");
  if (!(c.epsilon_end >= 0.0 && c.epsilon_end <= 1.0))
    bad("epsilon_end", std::to_string(c.epsilon_end), "in [0, 1]");
  if (c.epsilon_decay_episodes < 0)
    bad("epsilon_decay_episodes", std::to_string(c.epsilon_decay_episodes), ">= 0");
  if (c.train_episodes < 0) bad("train_episodes", std::to_string(c.train_episodes), ">= 0");
  if (c.learn_start_steps < 0)
    bad("learn_start_steps", std::to_string(c.learn_start_steps), ">= 0");
}

std::uint64_t estimate_agent_bytes(Algo algo, const AgentConfig& c, int obs_size, int num_actions) {
  const std::vector<int> shape = network_shape(c, obs_size, num_actions);
  std::uint64_t params = 0, widest = 0;
  for (std::size_t l = 1; l < shape.size(); ++l) {
    params += static_cast<std::uint64_t>(shape[l - 1]) * shape[l] + shape[l];
    widest = std::max<std::uint64_t>(widest, shape[l]);
  }
  const std::uint64_t batch = algo == Algo::kDqn ? 1 : static_cast<std::uint64_t>(c.batch_size);
  const std::uint64_t memory =
      algo == Algo::kDqn ? 1 : static_cast<std::uint64_t>(c.replay_capacity);
  // Online, target, gradient and the optimiser's two moments; workspaces per layer and batch
  // column; per transition two observations, the next mask and four scalars.
  const std::uint64_t network =
      5 * params * sizeof(float) + 3 * batch * (widest + obs_size) * shape.size() * sizeof(float);
  const std::uint64_t replay =
      memory * (2 * static_cast<std::uint64_t>(obs_size) * sizeof(float) + num_actions + 16);
  return network + replay;
}

void check_agent_memory(Algo algo, const AgentConfig& c, int obs_size, int num_actions) {
  const std::uint64_t bytes = estimate_agent_bytes(algo, c, obs_size, num_actions);
  if (bytes <= kMaxAgentBytes) return;
  AgentConfig no_replay = c;
  no_replay.replay_capacity = 1;
  const bool replay_dominates =
      estimate_agent_bytes(algo, no_replay, obs_size, num_actions) * 2 < bytes;
  const std::string mib = std::to_string(bytes >> 20) + " MiB";
  if (replay_dominates) {
    bad("replay_capacity", std::to_string(c.replay_capacity),
        "smaller: the agent would need about " + mib + " (" + std::to_string(obs_size) +
            " inputs per observation), more than the " + std::to_string(kMaxAgentBytes >> 30) +
            " GiB limit");
  }
  bad("hidden_units",
      std::to_string(c.hidden_units) +
          " with agent.hidden_layers = " + std::to_string(c.hidden_layers),
      "smaller: the network would need about " + mib + ", more than the " +
          std::to_string(kMaxAgentBytes >> 30) + " GiB limit");
}

std::vector<int> network_shape(const AgentConfig& config, int obs_size, int num_actions) {
  std::vector<int> shape{obs_size};
  for (int l = 0; l < config.hidden_layers; ++l) shape.push_back(config.hidden_units);
  shape.push_back(num_actions);
  return shape;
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

GreedyActor::GreedyActor(const Mlp& net) : ws_(net, 1) {}

int GreedyActor::act(const Mlp& net, std::span<const float> obs,
                     std::span<const std::uint8_t> mask) {
  std::copy(obs.begin(), obs.end(), ws_.input().data());
  forward(net, ws_, 1);
  return masked_argmax(ws_.output().data(), mask);
}

DqnAgent::DqnAgent(Algo algo, const AgentConfig& config, int obs_size, int num_actions,
                   std::uint64_t seed)
    : algo_(algo),
      config_((validate_agent_config(config),
               check_agent_memory(algo, config, obs_size, num_actions), config)),
      obs_size_(obs_size),
      num_actions_(num_actions),
      batch_size_(algo == Algo::kDqn ? 1 : config.batch_size),
      loss_(parse_loss(config.loss)),
      gamma_(static_cast<float>(config.gamma)),
      online_(network_shape(config, obs_size, num_actions)),
      target_(online_.layer_sizes()),
      optimizer_(parse_optimizer(config.optimizer), config.learning_rate, config.momentum,
                 online_.num_params()),
      memory_(algo == Algo::kDqn ? 1 : config.replay_capacity, obs_size, num_actions),
      batch_(obs_size, batch_size_),
      online_ws_(online_, batch_size_),
      actor_(online_),
      target_actor_(online_),
      targets_(Eigen::VectorXf::Zero(batch_size_)),
      grad_(Eigen::VectorXf::Zero(online_.num_params())) {
  online_.initialise(derive_seed(seed, Stream::kNetworkInit), Init::kHe);
  target_.params() = online_.params();
  valid_.reserve(num_actions);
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
  return best < 0 ? 0.0f : target_actor_.last_q()[best];
}

void DqnAgent::refresh_bootstrap_values() {
  for (int i = 0; i < memory_.size(); ++i) {
    memory_.set_next_value(
        i, bootstrap_value(memory_.next_obs_at(i), memory_.next_mask_at(i), memory_.done_at(i)));
  }
}

void DqnAgent::remember(std::span<const float> obs, int action, double reward,
                        std::span<const float> next_obs, std::span<const std::uint8_t> next_mask,
                        bool done) {
  const int slot = memory_.push(obs, action, static_cast<float>(reward), next_obs, next_mask, done);
  memory_.set_next_value(slot, bootstrap_value(next_obs, next_mask, done));
}

bool DqnAgent::observe(std::span<const float> obs, int action, double reward,
                       std::span<const float> next_obs, std::span<const std::uint8_t> next_mask,
                       bool done, Rng& replay_rng, double* loss) {
  remember(obs, action, reward, next_obs, next_mask, done);
  ++env_steps_;
  if (env_steps_ < config_.learn_start_steps) return false;
  memory_.sample(replay_rng, batch_size_, batch_);
  const double l = update(batch_);
  if (loss != nullptr) *loss = l;
  return true;
}

double DqnAgent::update(const Batch& batch) {
  const int n = batch.size;
  // Targets of eq. (25): v is the masked max over a' under theta^-, cached in M.
  targets_.head(n) = batch.rewards.head(n) + gamma_ * batch.next_values.head(n);
  // Eq. (27) on Q(s, a; theta) of the chosen actions, then one optimiser step.
  online_ws_.input().leftCols(n) = batch.obs.leftCols(n);
  const std::span<const int> actions(batch.actions.data(), n);
  forward_selected(online_, online_ws_, n, actions);
  const double l = td_loss(loss_, online_ws_, targets_, n);
  backward_selected(online_, online_ws_, n, actions, grad_);
  optimizer_.step(online_.params(), grad_);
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
