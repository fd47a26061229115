// The Adam kernel's versions (scalar, SSE2, AVX, AVX-512) give bit-identical parameters and
// moments, so a trained model does not depend on the CPU it was trained on; and the
// dispatched update matches a double-precision Adam at lengths that use the vector body and
// the scalar tail.
#include "uavnav/rl/adam_kernel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "uavnav/core/random.hpp"
#include "uavnav/rl/optimizer.hpp"

namespace uavnav::rl {
namespace {

using detail::AdamCoefficients;
using detail::SimdLevel;

struct AdamArrays {
  std::vector<float> p, m, v, g;
};

// Gradients over many magnitudes, exact zeros and subnormals, so that sqrt and the division
// see the awkward cases too.
AdamArrays random_arrays(std::ptrdiff_t n, std::uint64_t seed) {
  Rng rng(seed);
  AdamArrays a{std::vector<float>(n), std::vector<float>(n), std::vector<float>(n),
               std::vector<float>(n)};
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    a.p[i] = static_cast<float>(rng.uniform(-1.0, 1.0));
    a.m[i] = static_cast<float>(rng.uniform(-0.1, 0.1));
    a.v[i] = static_cast<float>(rng.uniform(0.0, 0.01));
    const double scale = std::pow(10.0, rng.uniform(-30.0, 3.0));
    a.g[i] = static_cast<float>(rng.uniform(-scale, scale));
    if (i % 13 == 0) a.g[i] = 0.0f;
    if (i % 17 == 0) a.g[i] = std::numeric_limits<float>::denorm_min() * 3.0f;
  }
  return a;
}

AdamCoefficients coefficients(int t) {
  AdamCoefficients c{};
  c.beta1 = 0.9f;
  c.beta2 = 0.999f;
  c.one_minus_beta1 = 1.0f - c.beta1;
  c.one_minus_beta2 = 1.0f - c.beta2;
  c.step_size = static_cast<float>(1e-3 / (1.0 - std::pow(0.9, t)));
  c.inv_sqrt_bias_correction2 = static_cast<float>(1.0 / std::sqrt(1.0 - std::pow(0.999, t)));
  c.eps = 1e-8f;
  return c;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(AdamKernel, EveryVectorWidthGivesTheScalarBits) {
  const auto levels = detail::supported_simd_levels();
  ASSERT_FALSE(levels.empty());
  EXPECT_EQ(levels.front(), SimdLevel::kScalar);
  EXPECT_EQ(levels.back(), detail::best_simd_level());
  // 0, short lengths that only use the tail, lengths around every width, and the paper's
  // 16 -> 100 -> 100 -> 125 network (24,425 parameters).
  for (const std::ptrdiff_t n : {0, 1, 3, 4, 7, 8, 15, 16, 17, 31, 33, 1001, 24425}) {
    AdamArrays reference = random_arrays(n, 100 + n);
    for (int t = 1; t <= 3; ++t) {
      detail::adam_update(SimdLevel::kScalar, coefficients(t), reference.p.data(),
                          reference.m.data(), reference.v.data(), reference.g.data(), n);
    }
    for (const SimdLevel level : levels) {
      AdamArrays a = random_arrays(n, 100 + n);
      for (int t = 1; t <= 3; ++t) {
        detail::adam_update(level, coefficients(t), a.p.data(), a.m.data(), a.v.data(),
                            a.g.data(), n);
      }
      const char* name = detail::simd_level_name(level);
      EXPECT_TRUE(same_bits(a.p, reference.p)) << name << " params, n " << n;
      EXPECT_TRUE(same_bits(a.m, reference.m)) << name << " first moment, n " << n;
      EXPECT_TRUE(same_bits(a.v, reference.v)) << name << " second moment, n " << n;
    }
  }
}

TEST(AdamKernel, OptimizerMatchesDoubleAdamAcrossTheVectorBodyAndTail) {
  constexpr int kSize = 37;  // 2 x 16 + 5: vector body and scalar tail at every width
  Eigen::VectorXf p(kSize), g(kSize);
  std::vector<double> rp(kSize), rm(kSize, 0.0), rv(kSize, 0.0);
  Rng rng(7);
  for (int i = 0; i < kSize; ++i) rp[i] = p[i] = static_cast<float>(rng.uniform(-1.0, 1.0));
  Optimizer adam(OptimizerKind::kAdam, 1e-2, 0.0, kSize);
  for (int t = 1; t <= 20; ++t) {
    for (int i = 0; i < kSize; ++i) g[i] = static_cast<float>(rng.uniform(-2.0, 2.0));
    adam.step(p, g);
    for (int i = 0; i < kSize; ++i) {
      rm[i] = 0.9 * rm[i] + 0.1 * g[i];
      rv[i] = 0.999 * rv[i] + 0.001 * g[i] * g[i];
      const double m_hat = rm[i] / (1.0 - std::pow(0.9, t));
      const double v_hat = rv[i] / (1.0 - std::pow(0.999, t));
      rp[i] -= 1e-2 * m_hat / (std::sqrt(v_hat) + 1e-8);
      // float32 state over 20 steps: 1e-5 absolute on parameters of order 1.
      ASSERT_NEAR(p[i], rp[i], 1e-5) << "t " << t << " i " << i;
    }
  }
}

TEST(AdamKernel, RefusesALevelThisCpuCannotRun) {
  const auto levels = detail::supported_simd_levels();
  if (levels.back() == SimdLevel::kAvx512) GTEST_SKIP() << "this CPU runs every level";
  float x = 0.0f;
  EXPECT_THROW(detail::adam_update(SimdLevel::kAvx512, coefficients(1), &x, &x, &x, &x, 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace uavnav::rl
