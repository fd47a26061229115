// The two agents the paper compares (Sec. VI), on one implementation of Algorithm 1:
//   dqn-replay: replay memory M (ring buffer, capacity agent.replay_capacity = 200), a
//               minibatch of agent.batch_size drawn uniformly from M at every step (eq. 27);
//   dqn:        the baseline without replay memory: every step it learns from the newest
//               transition alone (a memory of capacity 1 and a batch of 1).
// Both have the same network, target network theta^- (synced every agent.target_sync_steps
// updates), optimiser, loss, learning rate and exploration schedule.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "uavnav/core/config.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/env/policy.hpp"
#include "uavnav/rl/network.hpp"
#include "uavnav/rl/optimizer.hpp"
#include "uavnav/rl/replay.hpp"

namespace uavnav::rl {

enum class Algo { kDqnReplay, kDqn };
Algo parse_algo(const std::string& name);  // "dqn-replay" | "dqn"; throws ConfigError
std::string algo_name(Algo algo);

// Checks the agent section (ranges the agent relies on); throws ConfigError naming the key.
void validate_agent_config(const AgentConfig& config);

// Network shape {obs, hidden_units x hidden_layers, actions}.
std::vector<int> network_shape(const AgentConfig& config, int obs_size, int num_actions);

// What an agent of this shape allocates, estimated from the config (networks, optimiser,
// workspaces, replay memory), and the check that it stays below kMaxAgentBytes: run before
// any allocation, so that agent.replay_capacity = 1e7 or 16 x 4096 hidden units end with a
// ConfigError naming the key instead of std::bad_alloc.
inline constexpr std::uint64_t kMaxAgentBytes = std::uint64_t{4} << 30;
std::uint64_t estimate_agent_bytes(Algo algo, const AgentConfig& config, int obs_size,
                                   int num_actions);
void check_agent_memory(Algo algo, const AgentConfig& config, int obs_size, int num_actions);

// Linear epsilon schedule: epsilon_start at episode 0 to epsilon_end at episode
// epsilon_decay_episodes, constant afterwards.
double epsilon_at(const AgentConfig& config, int episode);
// The decay length epsilon_at uses: agent.epsilon_decay_episodes, capped at
// max(1, floor(agent.epsilon_decay_max_fraction x agent.train_episodes)) when the fraction > 0.
int epsilon_decay_length(const AgentConfig& config);

// Masked argmax of the network's Q(s, .) over the valid joint actions, for one state.
// Owns its single-column buffers; no allocation per call.
class GreedyActor {
 public:
  explicit GreedyActor(const Mlp& net);
  int act(const Mlp& net, std::span<const float> obs, std::span<const std::uint8_t> mask);
  // Q(s, .) of the last act() call.
  const float* last_q() const { return ws_.output().data(); }

 private:
  Workspace ws_;
};

class DqnAgent {
 public:
  // theta from derive_seed(seed, Stream::kNetworkInit); theta^- = theta (Alg. 1, step 1).
  DqnAgent(Algo algo, const AgentConfig& config, int obs_size, int num_actions, std::uint64_t seed);

  // epsilon-greedy over the valid joint actions (Alg. 1, line 8): with probability epsilon
  // a uniform valid action, else the masked argmax of Q(s, .; theta). One rng.uniform()
  // per call, plus one uniform_int when exploring.
  int select_action(std::span<const float> obs, std::span<const std::uint8_t> mask, double epsilon,
                    Rng& rng);
  int greedy_action(std::span<const float> obs, std::span<const std::uint8_t> mask);

  // Alg. 1 line 9: stores the transition in M with its bootstrap value under theta^-.
  void remember(std::span<const float> obs, int action, double reward,
                std::span<const float> next_obs, std::span<const std::uint8_t> next_mask,
                bool done);

  // Alg. 1 lines 9-14: stores (s, a, R, s', mask(s'), done); once learn_start_steps
  // transitions were seen, draws a minibatch (dqn: the newest transition) and updates theta.
  // Returns true when an update happened, with its loss in *loss.
  bool observe(std::span<const float> obs, int action, double reward,
               std::span<const float> next_obs, std::span<const std::uint8_t> next_mask, bool done,
               Rng& replay_rng, double* loss);

  // One gradient step on `batch` (first batch.size columns): targets
  // y = R + gamma v, v = (1 - done) max_{a' valid in s'} Q(s', a'; theta^-) (eqs. 25-27, v
  // cached in M), loss on Q(s, a; theta) of the chosen action only; every
  // target_sync_steps updates theta^- <- theta and the cached values are refreshed.
  // Returns the loss.
  double update(const Batch& batch);

  // v of eq. (25) for one next state under the current theta^- (0 when done).
  float bootstrap_value(std::span<const float> next_obs, std::span<const std::uint8_t> next_mask,
                        bool done);
  // Recomputes v of every stored transition (after theta^- changed).
  void refresh_bootstrap_values();

  Algo algo() const { return algo_; }
  const AgentConfig& config() const { return config_; }
  int obs_size() const { return obs_size_; }
  int num_actions() const { return num_actions_; }
  int batch_size() const { return batch_size_; }
  Mlp& online() { return online_; }
  const Mlp& online() const { return online_; }
  Mlp& target() { return target_; }
  const Mlp& target() const { return target_; }
  Optimizer& optimizer() { return optimizer_; }
  const Optimizer& optimizer() const { return optimizer_; }
  ReplayMemory& memory() { return memory_; }
  const ReplayMemory& memory() const { return memory_; }
  std::int64_t env_steps() const { return env_steps_; }
  std::int64_t updates() const { return updates_; }
  void set_counters(std::int64_t env_steps, std::int64_t updates);

 private:
  Algo algo_;
  AgentConfig config_;
  int obs_size_, num_actions_, batch_size_;
  Loss loss_;
  float gamma_;
  Mlp online_, target_;
  Optimizer optimizer_;
  ReplayMemory memory_;
  Batch batch_;
  Workspace online_ws_;
  GreedyActor actor_, target_actor_;
  Eigen::VectorXf targets_;
  Eigen::VectorXf grad_;
  std::vector<int> valid_;  // scratch for exploration
  std::int64_t env_steps_ = 0;
  std::int64_t updates_ = 0;
};

}  // namespace uavnav::rl
