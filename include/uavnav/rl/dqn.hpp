// The two agents the paper compares (Sec. VI), on one implementation of Algorithm 1:
//   dqn-replay: replay memory M (ring buffer, capacity agent.replay_capacity = 200), a
//               minibatch of agent.batch_size drawn uniformly from M at every step (eq. 27);
//   dqn:        the baseline without replay memory: every step it learns from the newest
//               transition alone (a memory of capacity 1 and a batch of 1).
// Both have the same network, target network theta^- (synced every agent.target_sync_steps
// updates), optimiser, loss, learning rate and exploration schedule.
//   uavnav:     the same Algorithm 1 with the components beyond the paper that the config
//               selects (agent.target, head, n_step, replay; docs/agents.md, "The uavnav
//               agent"), from the [agent_uavnav] section.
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
#include "uavnav/rl/q_head.hpp"
#include "uavnav/rl/replay.hpp"

namespace uavnav::rl {

enum class Algo { kDqnReplay, kDqn, kUavnav };
Algo parse_algo(const std::string& name);  // "dqn-replay" | "dqn" | "uavnav"; ConfigError
std::string algo_name(Algo algo);
// The config section an algorithm reads: [agent] for the paper's agents, [agent_uavnav].
const AgentConfig& agent_config(const Config& config, Algo algo);
std::string agent_section(Algo algo);

enum class TargetKind { kMax, kDouble };
TargetKind parse_target(const std::string& name);  // "max" | "double"; ConfigError
enum class ReplayKind { kUniform, kPrioritized };
ReplayKind parse_replay(const std::string& name);  // "uniform" | "prioritized"; ConfigError

// DQfD's large-margin loss (Hester et al. 2018, eq. 2) for one demonstration:
// J = max_a [Q(s, a) + margin [a != expert]] - Q(s, expert), over all `q` (the actions' Q).
// *best is the maximising action: the expert's when J = 0, else the lowest index of the ties.
float large_margin_loss(std::span<const float> q, int expert, float margin, int* best);

// Checks an agent section against its rows and rules in rl/config_rules.cpp (the limits of a
// config file): [agent_uavnav]'s for kUavnav, else [agent]'s; throws ConfigError naming the key.
void validate_agent_config(const AgentConfig& config, Algo algo = Algo::kDqnReplay);

// Network shape {obs, hidden_units x hidden_layers, outputs} (outputs: QHead::output_size()).
std::vector<int> network_shape(const AgentConfig& config, int obs_size, int outputs);
// The head agent.head makes for a game's action factors ({num_actions} when not factored).
QHead make_head(const AgentConfig& config, std::vector<int> action_factors, int prior_offset = -1);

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
  GreedyActor(const Mlp& net, QHead head);
  int act(const Mlp& net, std::span<const float> obs, std::span<const std::uint8_t> mask);
  // Q(s, a) of the action the last act() call chose (0 when none was valid).
  float last_value() const { return last_value_; }
  // The network's outputs of the last act() call (Q(s, .) for a joint head).
  const float* last_output() const { return ws_.output().data(); }
  const QHead& head() const { return head_; }

 private:
  Workspace ws_;
  QHead head_;
  std::vector<float> scratch_;
  float last_value_ = 0.0f;
};

class DqnAgent {
 public:
  // theta from derive_seed(seed, Stream::kNetworkInit); theta^- = theta (Alg. 1, step 1).
  // action_factors: the branch sizes of a joint action (empty: {num_actions}); a branching
  // head needs them. action_prior_offset: where the observation's per-action prior starts
  // (Game::action_prior_offset(); -1: none; rl/q_head.hpp).
  DqnAgent(Algo algo, const AgentConfig& config, int obs_size, int num_actions, std::uint64_t seed,
           std::vector<int> action_factors = {}, int action_prior_offset = -1);

  // Sets what depends on the training progress: the importance exponent beta of prioritized
  // replay, annealed linearly from agent.priority_beta_start at episode 0 to 1 at the last.
  void begin_episode(int episode);

  // epsilon-greedy over the valid joint actions (Alg. 1, line 8): with probability epsilon
  // a uniform valid action, else the masked argmax of Q(s, .; theta). One rng.uniform()
  // per call, plus one uniform_int when exploring.
  int select_action(std::span<const float> obs, std::span<const std::uint8_t> mask, double epsilon,
                    Rng& rng);
  int greedy_action(std::span<const float> obs, std::span<const std::uint8_t> mask);

  // Alg. 1 line 9: stores a (n-step) transition in M as is, with its bootstrap value under
  // theta^- (agent.target = max).
  void remember(std::span<const float> obs, int action, double reward,
                std::span<const float> next_obs, std::span<const std::uint8_t> next_mask, bool done,
                int expert = -1);

  // Alg. 1 lines 9-14: stores (s, a, R, s', mask(s'), done) -- with agent.n_step = n > 1 the
  // n-step transition (s_t, a_t, sum_{k<n} gamma^k R_{t+k}, s_{t+n}) once s_{t+n} is known, and
  // at the episode's end every pending one, with done; once learn_start_steps steps were
  // seen, draws a minibatch (dqn: the newest transition) and updates theta. Returns true when
  // an update happened, with its loss in *loss. An episode must end (done) before the next
  // begins. `expert`: the teacher's label of obs (agent.expert_label_rate; -1: none), stored
  // with the transition; the margin loss applies to it once margin_active().
  bool observe(std::span<const float> obs, int action, double reward,
               std::span<const float> next_obs, std::span<const std::uint8_t> next_mask, bool done,
               Rng& replay_rng, double* loss, int expert = -1);

  // One gradient step on `batch` (first batch.size columns): targets
  // y = R + gamma^n v, v = (1 - done) max_{a' valid in s'} Q(s', a'; theta^-) (eqs. 25-27, v
  // cached in M) or, with agent.target = double, Q(s', argmax_{a' valid} Q(s', a'; theta);
  // theta^-) computed now from the slots' s'; loss on the head's components of the chosen
  // action only, weighted by the importance weights of a prioritized draw, whose slots then
  // get priority (|y - Q(s, a)| + epsilon)^alpha. Every target_sync_steps updates
  // theta^- <- theta and the cached values are refreshed. Returns the loss.
  double update(const Batch& batch);

  // Demonstrations (agent.demo_episodes): every transition stored so far is one, and stays in
  // M for good (ReplayMemory::keep_first); updates add the margin loss on them.
  void end_demonstrations();
  // Whether updates add the margin loss on the transitions with an expert action: after the
  // demonstrations (kept in M), or from the start with labels and no demonstrations.
  bool margin_active() const;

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
  const QHead& head() const { return head_; }
  double priority_beta() const { return beta_; }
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
  void emit_pending(std::span<const float> next_obs, std::span<const std::uint8_t> next_mask,
                    bool done);
  void double_values(const Batch& batch);
  double general_loss(const Batch& batch);
  double margin_loss(const Batch& batch, int j, float* dout);  // sample j, a demonstration

  Algo algo_;
  AgentConfig config_;
  int obs_size_, num_actions_, batch_size_;
  Loss loss_;
  TargetKind target_kind_;
  ReplayKind replay_kind_;
  float gamma_n_;  // gamma^n, the bootstrap discount of an n-step transition
  QHead head_;
  Mlp online_, target_;
  Optimizer optimizer_;
  ReplayMemory memory_;
  Batch batch_;
  Workspace online_ws_;
  Workspace next_ws_;  // double targets: the batch's s' through theta and theta^-
  GreedyActor actor_, target_actor_;
  Eigen::VectorXf targets_;
  Eigen::VectorXf td_abs_;  // |y - Q(s, a)| per sample of the last update
  Eigen::VectorXf grad_;
  std::vector<float> scratch_;      // num_actions: joint values
  std::vector<float> qc_, dqc_;     // head components of one sample
  std::vector<float> margin_grad_;  // demonstrations: dL/d outputs of one action
  std::vector<int> valid_;          // scratch for exploration
  // n-step: the last steps not yet stored, a ring of n (s, a, R).
  Eigen::MatrixXf pending_obs_;
  std::vector<int> pending_actions_;
  std::vector<double> pending_rewards_;
  std::vector<int> pending_experts_;
  int pending_start_ = 0, pending_count_ = 0;
  std::vector<int> best_next_;  // double targets: a* per sample
  double beta_ = 1.0;
  std::int64_t env_steps_ = 0;
  std::int64_t updates_ = 0;
};

}  // namespace uavnav::rl
