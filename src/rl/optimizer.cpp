#include "uavnav/rl/optimizer.hpp"

#include <cmath>

#include "uavnav/core/error.hpp"

namespace uavnav::rl {

OptimizerKind parse_optimizer(const std::string& name) {
  if (name == "sgd") return OptimizerKind::kSgd;
  if (name == "adam") return OptimizerKind::kAdam;
  throw ConfigError("agent.optimizer = '" + name + "': allowed values are 'sgd' and 'adam'");
}

Optimizer::Optimizer(OptimizerKind kind, double learning_rate, double momentum,
                     Eigen::Index num_params)
    : kind_(kind), lr_(learning_rate), momentum_(momentum) {
  state_.m = Eigen::VectorXf::Zero(num_params);
  if (kind_ == OptimizerKind::kAdam) state_.v = Eigen::VectorXf::Zero(num_params);
}

void Optimizer::step(Eigen::VectorXf& params, const Eigen::VectorXf& grad) {
  ++state_.steps;
  auto p = params.array();
  auto m = state_.m.array();
  const auto g = grad.array();
  if (kind_ == OptimizerKind::kSgd) {
    const auto lr = static_cast<float>(lr_);
    if (momentum_ == 0.0) {
      p -= lr * g;
    } else {
      m = static_cast<float>(momentum_) * m + g;
      p -= lr * m;
    }
    return;
  }
  // Adam: m <- b1 m + (1-b1) g; v <- b2 v + (1-b2) g^2;
  // theta <- theta - lr/(1-b1^t) * m / (sqrt(v)/sqrt(1-b2^t) + eps).
  state_.beta1_pow *= kBeta1;
  state_.beta2_pow *= kBeta2;
  auto v = state_.v.array();
  const auto b1 = static_cast<float>(kBeta1);
  const auto b2 = static_cast<float>(kBeta2);
  const auto step_size = static_cast<float>(lr_ / (1.0 - state_.beta1_pow));
  const auto inv_sqrt_bc2 = static_cast<float>(1.0 / std::sqrt(1.0 - state_.beta2_pow));
  const auto eps = static_cast<float>(kEps);
  m = b1 * m + (1.0f - b1) * g;
  v = b2 * v + (1.0f - b2) * g.square();
  p -= step_size * m / (v.sqrt() * inv_sqrt_bc2 + eps);
}

}  // namespace uavnav::rl
