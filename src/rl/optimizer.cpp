#include "uavnav/rl/optimizer.hpp"

#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
  // Written out instead of with Eigen's array sqrt: under EIGEN_FAST_MATH (its default) that
  // is an rsqrt approximation, which differs between CPU vendors. These are IEEE-exact
  // operations in a fixed order, so SSE2 and scalar code give the same bits.
  state_.beta1_pow *= kBeta1;
  state_.beta2_pow *= kBeta2;
  const auto b1 = static_cast<float>(kBeta1);
  const auto b2 = static_cast<float>(kBeta2);
  const float c1 = 1.0f - b1;
  const float c2 = 1.0f - b2;
  const auto step_size = static_cast<float>(lr_ / (1.0 - state_.beta1_pow));
  const auto inv_sqrt_bc2 = static_cast<float>(1.0 / std::sqrt(1.0 - state_.beta2_pow));
  const auto eps = static_cast<float>(kEps);
  float* pp = params.data();
  float* mp = state_.m.data();
  float* vp = state_.v.data();
  const float* gp = grad.data();
  const Eigen::Index n = params.size();
  Eigen::Index i = 0;
#if defined(__SSE2__)
  const __m128 vb1 = _mm_set1_ps(b1), vc1 = _mm_set1_ps(c1), vb2 = _mm_set1_ps(b2),
               vc2 = _mm_set1_ps(c2), vstep = _mm_set1_ps(step_size),
               vbc = _mm_set1_ps(inv_sqrt_bc2), veps = _mm_set1_ps(eps);
  for (; i + 4 <= n; i += 4) {
    const __m128 g4 = _mm_loadu_ps(gp + i);
    const __m128 m4 = _mm_add_ps(_mm_mul_ps(vb1, _mm_loadu_ps(mp + i)), _mm_mul_ps(vc1, g4));
    const __m128 v4 =
        _mm_add_ps(_mm_mul_ps(vb2, _mm_loadu_ps(vp + i)), _mm_mul_ps(vc2, _mm_mul_ps(g4, g4)));
    const __m128 denom = _mm_add_ps(_mm_mul_ps(_mm_sqrt_ps(v4), vbc), veps);
    const __m128 p4 = _mm_sub_ps(_mm_loadu_ps(pp + i), _mm_div_ps(_mm_mul_ps(vstep, m4), denom));
    _mm_storeu_ps(mp + i, m4);
    _mm_storeu_ps(vp + i, v4);
    _mm_storeu_ps(pp + i, p4);
  }
#endif
  for (; i < n; ++i) {
    const float g = gp[i];
    mp[i] = b1 * mp[i] + c1 * g;
    vp[i] = b2 * vp[i] + c2 * (g * g);
    pp[i] -= (step_size * mp[i]) / (std::sqrt(vp[i]) * inv_sqrt_bc2 + eps);
  }
}

}  // namespace uavnav::rl
