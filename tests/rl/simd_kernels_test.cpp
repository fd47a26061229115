// The SIMD kernels' versions (scalar, SSE2, AVX, AVX-512) give bit-identical results, so a
// trained model does not depend on the CPU it was trained on: Adam's parameters and moments,
// and a dense layer's outputs for one state, which also equal Eigen's product bit for bit.
// The dispatched Adam update matches a double-precision Adam across vector body and tail.
#include "uavnav/rl/simd_kernels.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>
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
  if (a.size() != b.size()) return false;
  return a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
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
        detail::adam_update(level, coefficients(t), a.p.data(), a.m.data(), a.v.data(), a.g.data(),
                            n);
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

// Shapes: below and above every vector width and the 8-vector block, the paper's layers, our
// 138-input layer (Eigen sums columns in blocks of 16 from 128 columns), and a tall layer
// (blocks of 4 once a column is 32,000 bytes).
const std::pair<int, int> kDenseShapes[] = {{1, 1},     {3, 5},     {13, 7},    {17, 30},
                                            {100, 13},  {100, 16},  {100, 100}, {125, 100},
                                            {100, 138}, {130, 129}, {257, 200}, {8100, 130}};

struct DenseCase {
  Eigen::MatrixXf w;
  Eigen::VectorXf b, x;
};

DenseCase random_dense(int rows, int cols, std::uint64_t seed) {
  Rng rng(seed);
  DenseCase c{Eigen::MatrixXf(rows, cols), Eigen::VectorXf(rows), Eigen::VectorXf(cols)};
  for (Eigen::Index i = 0; i < c.w.size(); ++i) c.w.data()[i] = float(rng.uniform(-1, 1));
  for (int i = 0; i < rows; ++i) c.b[i] = float(rng.uniform(-0.5, 0.5));
  for (int j = 0; j < cols; ++j) c.x[j] = j % 5 == 0 ? 0.0f : float(rng.uniform(-1, 1));
  return c;
}

bool same_bits(const Eigen::VectorXf& a, const Eigen::VectorXf& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(DenseKernel, EveryVectorWidthGivesTheScalarBits) {
  for (const auto& [rows, cols] : kDenseShapes) {
    const DenseCase c = random_dense(rows, cols, 1000 + rows + cols);
    for (const bool relu : {false, true}) {
      Eigen::VectorXf reference(rows);
      detail::dense_forward(SimdLevel::kScalar, c.w.data(), c.b.data(), c.x.data(),
                            reference.data(), rows, cols, relu);
      for (const SimdLevel level : detail::supported_simd_levels()) {
        Eigen::VectorXf y = Eigen::VectorXf::Constant(rows, -7.0f);
        detail::dense_forward(level, c.w.data(), c.b.data(), c.x.data(), y.data(), rows, cols,
                              relu);
        EXPECT_TRUE(same_bits(y, reference))
            << detail::simd_level_name(level) << " " << rows << " x " << cols << " relu " << relu;
      }
    }
  }
}

// The batched path (network.cpp) uses Eigen's product; one state must get the same bits, so
// that acting and bootstrap values do not depend on which path computed them. Eigen uses a
// coefficient-wise product below rows + cols + 1 = 20, which the network's layers never are.
TEST(DenseKernel, MatchesEigensProductBitForBit) {
  for (const auto& [rows, cols] : kDenseShapes) {
    if (rows + cols + 1 < 20) continue;
    const DenseCase c = random_dense(rows, cols, 2000 + rows + cols);
    Eigen::MatrixXf eigen(rows, 2);
    eigen.leftCols(1).noalias() = c.w * c.x;
    const Eigen::VectorXf linear = eigen.col(0) + c.b;
    const Eigen::VectorXf relu = linear.cwiseMax(0.0f);
    Eigen::VectorXf y(rows);
    detail::dense_forward(detail::best_simd_level(), c.w.data(), c.b.data(), c.x.data(), y.data(),
                          rows, cols, false);
    EXPECT_TRUE(same_bits(y, linear)) << rows << " x " << cols;
    detail::dense_forward(detail::best_simd_level(), c.w.data(), c.b.data(), c.x.data(), y.data(),
                          rows, cols, true);
    EXPECT_TRUE(same_bits(y, relu)) << rows << " x " << cols << " relu";
  }
}

TEST(SimdKernels, RefuseALevelThisCpuCannotRun) {
  const auto levels = detail::supported_simd_levels();
  if (levels.back() == SimdLevel::kAvx512) GTEST_SKIP() << "this CPU runs every level";
  float x = 0.0f;
  EXPECT_THROW(detail::adam_update(SimdLevel::kAvx512, coefficients(1), &x, &x, &x, &x, 1),
               std::invalid_argument);
  EXPECT_THROW(detail::dense_forward(SimdLevel::kAvx512, &x, &x, &x, &x, 1, 1, false),
               std::invalid_argument);
}

}  // namespace
}  // namespace uavnav::rl
