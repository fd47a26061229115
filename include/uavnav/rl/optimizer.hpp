// First-order optimisers over a flat parameter vector (Mlp::params()): SGD with optional
// momentum (the paper's choice, Sec. V-C) and Adam. The state is plain data so that a
// checkpoint restores it exactly.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "uavnav/rl/simd_kernels.hpp"

namespace uavnav::rl {

enum class OptimizerKind { kSgd, kAdam };
OptimizerKind parse_optimizer(const std::string& name);  // "sgd" | "adam"; ConfigError

struct OptimizerState {
  Eigen::VectorXf m;       // SGD: momentum buffer; Adam: first moment
  Eigen::VectorXf v;       // Adam: second moment (empty for SGD)
  std::int64_t steps = 0;  // updates applied
  double beta1_pow = 1.0;  // Adam: beta1^steps (bias correction, kept exactly)
  double beta2_pow = 1.0;  // Adam: beta2^steps
};

class Optimizer {
 public:
  // SGD: v <- mu v + g; theta <- theta - lr v (PyTorch's form; mu = 0 is plain SGD).
  // Adam (Kingma & Ba): beta1 0.9, beta2 0.999, eps 1e-8, PyTorch's bias-corrected form.
  Optimizer(OptimizerKind kind, double learning_rate, double momentum, Eigen::Index num_params);

  // One step; `grad` is dL/dtheta. No allocation.
  void step(Eigen::VectorXf& params, const Eigen::VectorXf& grad);

  OptimizerKind kind() const { return kind_; }
  const OptimizerState& state() const { return state_; }
  OptimizerState& state() { return state_; }

  static constexpr double kBeta1 = 0.9;
  static constexpr double kBeta2 = 0.999;
  static constexpr double kEps = 1e-8;

 private:
  OptimizerKind kind_;
  double lr_;
  double momentum_;
  const detail::SimdKernels* kernels_;  // the selected level's (the same bits at any width)
  OptimizerState state_;
};

}  // namespace uavnav::rl
