#include "uavnav/rl/optimizer.hpp"

#include <cmath>

#include "uavnav/core/error.hpp"
#include "uavnav/rl/simd_kernels.hpp"

namespace uavnav::rl {

OptimizerKind parse_optimizer(const std::string& name) {
  if (name == "sgd") return OptimizerKind::kSgd;
  if (name == "adam") return OptimizerKind::kAdam;
  throw ConfigError("agent.optimizer = '" + name + "': allowed values are 'sgd' and 'adam'");
}

Optimizer::Optimizer(OptimizerKind kind, double learning_rate, double momentum,
                     Eigen::Index num_params)
    : kind_(kind),
      lr_(learning_rate),
      momentum_(momentum),
      kernels_(&detail::selected_simd_kernels()) {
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
  // Not Eigen's array sqrt: under EIGEN_FAST_MATH (its default) that is an rsqrt
  // approximation, which differs between CPU vendors. The kernel's IEEE-exact operations give
  // the same bits on every CPU, at whatever vector width this one runs (simd_kernels.hpp).
  state_.beta1_pow *= kBeta1;
  state_.beta2_pow *= kBeta2;
  detail::AdamCoefficients c{};
  c.beta1 = static_cast<float>(kBeta1);
  c.beta2 = static_cast<float>(kBeta2);
  c.one_minus_beta1 = 1.0f - c.beta1;
  c.one_minus_beta2 = 1.0f - c.beta2;
  c.step_size = static_cast<float>(lr_ / (1.0 - state_.beta1_pow));
  c.inv_sqrt_bias_correction2 = static_cast<float>(1.0 / std::sqrt(1.0 - state_.beta2_pow));
  c.eps = static_cast<float>(kEps);
  kernels_->adam(c, params.data(), state_.m.data(), state_.v.data(), grad.data(), params.size());
}

}  // namespace uavnav::rl
