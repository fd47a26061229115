#include "uavnav/rl/q_head.hpp"

#include <cstdint>
#include <stdexcept>

#include "uavnav/core/error.hpp"
#include "uavnav/rl/network.hpp"

namespace uavnav::rl {

HeadKind parse_head(const std::string& name) {
  if (name == "joint") return HeadKind::kJoint;
  if (name == "dueling") return HeadKind::kDueling;
  if (name == "branching") return HeadKind::kBranching;
  throw ConfigError("agent.head = '" + name +
                    "': allowed values are 'joint', 'dueling' and 'branching'");
}

std::string head_name(HeadKind kind) {
  switch (kind) {
    case HeadKind::kJoint:
      return "joint";
    case HeadKind::kDueling:
      return "dueling";
    case HeadKind::kBranching:
      return "branching";
  }
  return "joint";
}

QHead::QHead(HeadKind kind, std::vector<int> factors, int prior_offset)
    : kind_(kind), factors_(std::move(factors)), prior_offset_(prior_offset) {
  if (factors_.empty()) throw std::invalid_argument("QHead: no action factors");
  std::int64_t product = 1;
  int outputs = 1;  // V of branching
  for (const int m : factors_) {
    if (m < 1) throw std::invalid_argument("QHead: action factor < 1");
    branch_offset_.push_back(outputs);
    outputs += m;
    product *= m;
    if (product > (std::int64_t{1} << 30)) throw std::invalid_argument("QHead: too many actions");
  }
  num_actions_ = static_cast<int>(product);
  switch (kind_) {
    case HeadKind::kJoint:
      output_size_ = num_actions_;
      break;
    case HeadKind::kDueling:
      output_size_ = num_actions_ + 1;
      break;
    case HeadKind::kBranching:
      if (outputs - 1 > kMaxBranchOutputs || num_branches() > 64) {
        throw std::invalid_argument("QHead: too many branches or moves");
      }
      output_size_ = outputs;
      break;
  }
}

void QHead::joint_values(const float* out, const float* in, float* q) const {
  const int n = num_actions_;
  if (kind_ == HeadKind::kJoint) {
    for (int a = 0; a < n; ++a) q[a] = out[a];
  } else if (kind_ == HeadKind::kDueling) {
    float sum = 0.0f;
    for (int a = 0; a < n; ++a) sum += out[a];
    const float mean = sum / static_cast<float>(n);
    for (int a = 0; a < n; ++a) q[a] = (out[n] + out[a]) - mean;
  } else {
    // Branching: the branch values Q_u(s, m) - prior once, then for every a
    // Q(s, a) = mean_u (Q_u(s, m_u) + prior(a)), summed in branch order as value() does.
    float branch_q[kMaxBranchOutputs];
    for (int u = 0; u < num_branches(); ++u) {
      const int m = factors_[u];
      const float* adv = out + branch_offset_[u];
      float sum = 0.0f;
      for (int k = 0; k < m; ++k) sum += adv[k];
      const float mean = sum / static_cast<float>(m);
      for (int k = 0; k < m; ++k) branch_q[branch_offset_[u] - 1 + k] = (out[0] + adv[k]) - mean;
    }
    const float b = static_cast<float>(num_branches());
    for (int a = 0; a < n; ++a) {
      const float prior = prior_offset_ >= 0 ? in[prior_offset_ + a] : 0.0f;
      float sum = 0.0f;
      int rest = a;
      for (int u = 0; u < num_branches(); ++u) {
        sum += branch_q[branch_offset_[u] - 1 + rest % factors_[u]] + prior;
        rest /= factors_[u];
      }
      q[a] = sum / b;
    }
    return;
  }
  if (prior_offset_ >= 0) {
    for (int a = 0; a < n; ++a) q[a] += in[prior_offset_ + a];
  }
}

float QHead::value(const float* out, const float* in, int action) const {
  if (kind_ != HeadKind::kBranching) {
    float qc = 0.0f;
    component_values(out, in, action, &qc);
    return qc;
  }
  float qc[64];
  const int b = num_branches();
  if (b > 64) throw std::invalid_argument("QHead: more than 64 branches");
  component_values(out, in, action, qc);
  float sum = 0.0f;
  for (int u = 0; u < b; ++u) sum += qc[u];
  return sum / static_cast<float>(b);
}

int QHead::best_action(const float* out, const float* in, std::span<const std::uint8_t> mask,
                       float* scratch, float* value) const {
  if (kind_ == HeadKind::kJoint && prior_offset_ < 0) {  // Q is the output itself: no copy
    const int a = masked_argmax(out, mask);
    if (value != nullptr) *value = a < 0 ? 0.0f : out[a];
    return a;
  }
  joint_values(out, in, scratch);
  int best = -1;
  for (int a = 0; a < num_actions_; ++a) {
    if (mask[a] != 0 && (best < 0 || scratch[a] > scratch[best])) best = a;
  }
  if (value != nullptr) *value = best < 0 ? 0.0f : scratch[best];
  return best;
}

void QHead::component_values(const float* out, const float* in, int action, float* qc) const {
  const int n = num_actions_;
  const float prior = prior_offset_ >= 0 ? in[prior_offset_ + action] : 0.0f;
  switch (kind_) {
    case HeadKind::kJoint:
      qc[0] = out[action] + prior;
      return;
    case HeadKind::kDueling: {
      float sum = 0.0f;
      for (int a = 0; a < n; ++a) sum += out[a];
      qc[0] = ((out[n] + out[action]) - sum / static_cast<float>(n)) + prior;
      return;
    }
    case HeadKind::kBranching: {
      int rest = action;
      for (int u = 0; u < num_branches(); ++u) {
        const int m = factors_[u];
        const float* adv = out + branch_offset_[u];
        float sum = 0.0f;
        for (int k = 0; k < m; ++k) sum += adv[k];
        qc[u] = ((out[0] + adv[rest % m]) - sum / static_cast<float>(m)) + prior;
        rest /= m;
      }
      return;
    }
  }
}

void QHead::component_backward(int action, const float* dqc, float* dout) const {
  const int n = num_actions_;
  for (int i = 0; i < output_size_; ++i) dout[i] = 0.0f;
  switch (kind_) {
    case HeadKind::kJoint:
      dout[action] = dqc[0];
      return;
    case HeadKind::kDueling: {
      // dQ/dA_b = [b = a] - 1/n, dQ/dV = 1.
      const float share = dqc[0] / static_cast<float>(n);
      for (int a = 0; a < n; ++a) dout[a] = -share;
      dout[action] += dqc[0];
      dout[n] = dqc[0];
      return;
    }
    case HeadKind::kBranching: {
      int rest = action;
      for (int u = 0; u < num_branches(); ++u) {
        const int m = factors_[u];
        float* dadv = dout + branch_offset_[u];
        const float share = dqc[u] / static_cast<float>(m);
        for (int k = 0; k < m; ++k) dadv[k] = -share;
        dadv[rest % m] += dqc[u];
        dout[0] += dqc[u];
        rest /= m;
      }
      return;
    }
  }
}

}  // namespace uavnav::rl
