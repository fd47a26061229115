// How the network's output layer becomes action values Q(s, a) over the joint actions
// (agent.head). A joint action is a mixed-radix number a = sum_u m_u prod_{v<u} M_v over its
// branches (for the UAV game: one branch per UAV over its M = max_degree + 1 moves).
//   joint:     one output per joint action, Q(s, a) = o_a (the paper's network, Sec. VI);
//   dueling:   outputs [A_0 .. A_{n-1}, V], Q(s, a) = V + A_a - mean_b A_b (Wang et al. 2016,
//              eq. 9), the two streams sharing the hidden layers;
//   branching: outputs [V, A_{u,m} for every branch u and move m], one value per branch
//              Q_u(s, m) = V + A_{u,m} - mean_k A_{u,k} (Tavakoli et al. 2018, BDQ), and the
//              joint value Q(s, a) = mean_u Q_u(s, m_u): 1 + sum_u M_u outputs instead of
//              prod_u M_u. Acting and the bootstrap maximise Q(s, a) over the valid joint
//              actions, so the masks apply to joint actions exactly.
// The loss sees the head's components of the chosen action: Q(s, a) itself for joint and
// dueling, the branch values Q_u(s, m_u) for branching (each regressed to the common target,
// BDQ's mean-operator loss).
// An action prior (prior_offset >= 0): the network's input holds a value r(s, a) per joint
// action from index prior_offset on (for the UAV game: each action's one-step reward,
// agent.features = "lookahead"), and every Q above becomes r(s, a) + that Q (every
// component too), so the network learns only what a one-step lookahead misses; the prior is
// an input, not a parameter, so the gradients are those of the head without it.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace uavnav::rl {

enum class HeadKind { kJoint, kDueling, kBranching };
HeadKind parse_head(const std::string& name);  // "joint" | "dueling" | "branching"; ConfigError
std::string head_name(HeadKind kind);

class QHead {
 public:
  // Branching: at most this many moves over all branches (6 UAVs x 64 moves fit).
  static constexpr int kMaxBranchOutputs = 512;

  // factors: the branch sizes M_u (their product is the number of joint actions); a joint or
  // dueling head may be given {num_actions}.
  QHead(HeadKind kind, std::vector<int> factors, int prior_offset = -1);

  HeadKind kind() const { return kind_; }
  int num_actions() const { return num_actions_; }
  int output_size() const { return output_size_; }
  // Values the loss regresses per sample: 1, or the number of branches.
  int components() const { return kind_ == HeadKind::kBranching ? num_branches() : 1; }
  int num_branches() const { return static_cast<int>(factors_.size()); }
  const std::vector<int>& factors() const { return factors_; }
  int prior_offset() const { return prior_offset_; }

  // Every method reads one output column `out` (output_size() values) and the network input
  // `in` of the same state (read only with a prior).
  // Q(s, a) for every joint action.
  void joint_values(const float* out, const float* in, float* q) const;
  // The masked argmax of Q(s, .) (ties: lowest index), -1 when no action is valid; the value
  // in *value. `scratch` holds num_actions() floats.
  int best_action(const float* out, const float* in, std::span<const std::uint8_t> mask,
                  float* scratch, float* value) const;
  // Q(s, a) of one joint action.
  float value(const float* out, const float* in, int action) const;
  // The components of action `action` (components() values).
  void component_values(const float* out, const float* in, int action, float* qc) const;
  // dL/d out (output_size() values, overwritten) from dL/d components of `action`.
  void component_backward(int action, const float* dqc, float* dout) const;

 private:
  HeadKind kind_;
  std::vector<int> factors_;
  std::vector<int> branch_offset_;  // branching: first output of branch u (after V)
  int prior_offset_ = -1;
  int num_actions_ = 0;
  int output_size_ = 0;
};

}  // namespace uavnav::rl
