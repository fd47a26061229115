// The SIMD kernels' versions (scalar, SSE2, AVX, AVX-512) give bit-identical results, so a
// trained model does not depend on the CPU it was trained on: Adam's parameters and moments,
// and the layers' matrix products. The products also match a double-precision reference
// (Adam's: Optimizer.AdamMatchesDoubleReference), and a column does not depend on the batch.
#include "uavnav/rl/simd_kernels.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "cli_run.hpp"
#include "uavnav/core/atomic_file.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/random.hpp"

namespace uavnav::rl {
namespace {

#if defined(__x86_64__)
constexpr bool kScopeFlushes = true;
#else
constexpr bool kScopeFlushes = false;  // the scope is a no-op: IEEE denormals stay
#endif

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

// (m, n, k): below and above every vector width and row block, the update's products
// (forward 100 x 32 x {13, 16, 138, 100}, dW 100 x {13, 100} x 32, W^T delta 100 x 32 x 100),
// one state (n = 1) and the output layer (125 rows).
struct GemmShape {
  int m, n, k;
};
const GemmShape kGemmShapes[] = {{1, 1, 1},     {3, 5, 2},      {7, 3, 9},      {17, 6, 30},
                                 {100, 32, 13}, {100, 32, 16},  {100, 32, 138}, {100, 32, 100},
                                 {100, 13, 32}, {100, 100, 32}, {125, 1, 100},  {125, 32, 100},
                                 {130, 7, 129}, {257, 5, 64}};

struct GemmCase {
  std::vector<float> a, b, c;
  detail::GemmArgs args;
};

// A column-major m x k; B stored k x n column-major, or (transposed) n x k column-major.
GemmCase random_gemm(const GemmShape& s, bool transposed_b, std::uint64_t seed) {
  Rng rng(seed);
  GemmCase g;
  g.a.resize(std::size_t(s.m) * s.k);
  g.b.resize(std::size_t(s.k) * s.n);
  g.c.assign(std::size_t(s.m) * s.n, -7.0f);
  for (auto& x : g.a) x = float(rng.uniform(-1, 1));
  for (std::size_t i = 0; i < g.b.size(); ++i) {
    g.b[i] = i % 7 == 0 ? 0.0f : float(rng.uniform(-1, 1));  // ReLU-like zeros
  }
  g.args = {
      g.a.data(), s.m, g.b.data(), transposed_b ? s.n : 1, transposed_b ? 1 : s.k, g.c.data(), s.m,
      s.m,        s.n, s.k};
  return g;
}

TEST(GemmKernel, EveryVectorWidthGivesTheScalarBits) {
  for (const GemmShape& s : kGemmShapes) {
    for (const bool transposed_b : {false, true}) {
      GemmCase reference = random_gemm(s, transposed_b, 1000 + s.m + s.n + s.k);
      detail::gemm(SimdLevel::kScalar, reference.args);
      for (const SimdLevel level : detail::supported_simd_levels()) {
        GemmCase g = random_gemm(s, transposed_b, 1000 + s.m + s.n + s.k);
        detail::gemm(level, g.args);
        EXPECT_TRUE(same_bits(g.c, reference.c))
            << detail::simd_level_name(level) << " " << s.m << " x " << s.n << " x " << s.k
            << (transposed_b ? " B^T" : "");
      }
    }
  }
}

TEST(GemmKernel, MatchesADoubleReference) {
  for (const GemmShape& s : kGemmShapes) {
    GemmCase g = random_gemm(s, false, 2000 + s.m);
    detail::gemm(detail::best_simd_level(), g.args);
    for (int j = 0; j < s.n; ++j) {
      for (int i = 0; i < s.m; ++i) {
        double exact = 0.0;
        for (int kk = 0; kk < s.k; ++kk) exact += double(g.a[i + kk * s.m]) * g.b[kk + j * s.k];
        // float32 sums of k products of magnitude <= 1: |error| <= k * 2^-24 * k.
        ASSERT_NEAR(g.c[i + j * s.m], exact, 6e-8 * s.k * s.k + 1e-7)
            << s.m << " x " << s.n << " x " << s.k << " at (" << i << ", " << j << ")";
      }
    }
  }
}

// What lets acting (one state) and the update (a batch) agree: column j of C is the same
// bits whether computed alone or with the others.
TEST(GemmKernel, AColumnDoesNotDependOnTheBatch) {
  for (const GemmShape& s : kGemmShapes) {
    GemmCase batch = random_gemm(s, false, 3000 + s.m);
    detail::gemm(detail::best_simd_level(), batch.args);
    for (int j = 0; j < s.n; ++j) {
      std::vector<float> column(s.m, -7.0f);
      detail::GemmArgs one = batch.args;
      one.b = batch.b.data() + std::size_t(j) * s.k;
      one.c = column.data();
      one.n = 1;
      detail::gemm(detail::best_simd_level(), one);
      const std::vector<float> expected(batch.c.begin() + std::size_t(j) * s.m,
                                        batch.c.begin() + std::size_t(j + 1) * s.m);
      EXPECT_TRUE(same_bits(column, expected))
          << s.m << " x " << s.n << " x " << s.k << " col " << j;
    }
  }
}

TEST(SimdKernels, RefuseALevelThisCpuCannotRun) {
  float x = 0.0f;
  const auto unknown = static_cast<SimdLevel>(99);
  EXPECT_THROW(detail::adam_update(unknown, coefficients(1), &x, &x, &x, &x, 1),
               std::invalid_argument);
  EXPECT_THROW(detail::gemm(unknown, {&x, 1, &x, 1, 1, &x, 1, 1, 1, 1}), std::invalid_argument);
  if (detail::best_simd_level() != SimdLevel::kAvx512) {
    EXPECT_THROW(detail::gemm(SimdLevel::kAvx512, {&x, 1, &x, 1, 1, &x, 1, 1, 1, 1}),
                 std::invalid_argument);
  }
}

TEST(SimdKernels, TheTableHoldsEachLevelsKernels) {
  // The public entry points go through the table: same kernels, so the same bits.
  for (const SimdLevel level : detail::supported_simd_levels()) {
    const detail::SimdKernels& k = detail::simd_kernels(level);
    ASSERT_NE(k.adam, nullptr) << detail::simd_level_name(level);
    ASSERT_NE(k.gemm, nullptr) << detail::simd_level_name(level);
  }
  // Each level has its own kernels (a table entry pointing at another level's would pass the
  // bit-identity tests while never running the wider code).
  const auto levels = detail::supported_simd_levels();
  for (std::size_t i = 0; i < levels.size(); ++i) {
    for (std::size_t k = 0; k < i; ++k) {
      EXPECT_NE(detail::simd_kernels(levels[i]).gemm, detail::simd_kernels(levels[k]).gemm);
      EXPECT_NE(detail::simd_kernels(levels[i]).adam, detail::simd_kernels(levels[k]).adam);
    }
  }
  EXPECT_THROW(detail::simd_kernels(static_cast<SimdLevel>(99)), std::invalid_argument);
}

TEST(SimdKernels, UavnavSimdNamesTheLevel) {
  EXPECT_EQ(detail::simd_level_from(nullptr), detail::best_simd_level());
  EXPECT_EQ(detail::simd_level_from(""), detail::best_simd_level());
  for (const SimdLevel level : detail::supported_simd_levels()) {
    EXPECT_EQ(detail::simd_level_from(detail::simd_level_name(level)), level);
  }
  try {
    detail::simd_level_from("avx9000");
    FAIL() << "an unknown level must be refused";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("UAVNAV_SIMD = 'avx9000'"), std::string::npos) << what;
    EXPECT_NE(what.find("allowed: scalar, sse2, avx, avx512f"), std::string::npos) << what;
  }
  if (detail::best_simd_level() != SimdLevel::kAvx512) {
    EXPECT_THROW(detail::simd_level_from("avx512f"), ConfigError);
  }
}

// The whole program under UAVNAV_SIMD=scalar trains the model the widest level trains, byte
// for byte; an unknown level is a usage error (exit 2) that names the variable.
TEST(SimdKernels, UavnavSimdScalarTrainsTheSameModel) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / "uavnav_simd_override";
  fs::remove_all(root);
  const std::string args =
      " --algo uavnav --points 6 --episodes 4 --seed 5 --quiet --set scenario.horizon_slots=20 "
      "--set agent_uavnav.learn_start_steps=16 --set agent_uavnav.replay_capacity=200 "
      "--set agent_uavnav.hidden_units=24 --set agent_uavnav.demo_episodes=2 --out ";
  const auto train = [&](const char* level, const std::string& dir) {
    if (level == nullptr) {
      unsetenv("UAVNAV_SIMD");
    } else {
      setenv("UAVNAV_SIMD", level, 1);
    }
    const auto run = cli_test::run_uavnav("train" + args + (root / dir).string());
    unsetenv("UAVNAV_SIMD");
    return run;
  };
  const auto widest = train(nullptr, "widest");
  ASSERT_EQ(widest.status, 0) << widest.output;
  const auto scalar = train("scalar", "scalar");
  ASSERT_EQ(scalar.status, 0) << scalar.output;
  EXPECT_EQ(read_file((root / "widest" / "model.uavnav").string()),
            read_file((root / "scalar" / "model.uavnav").string()));
  const auto bad = train("avx9000", "bad");
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("UAVNAV_SIMD = 'avx9000'"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(root / "bad" / "model.uavnav"));
  fs::remove_all(root);
}

TEST(FlushDenormals, FlushesInsideTheScopeAndRestoresTheModeAfter) {
  volatile float tiny = 1e-30f, scale = 1e-10f;  // volatile: computed at run time
  const float denormal = tiny * scale;           // 1e-40, below FLT_MIN
  ASSERT_GT(denormal, 0.0f);
  ASSERT_LT(denormal, std::numeric_limits<float>::min());
  volatile float denormal_in = denormal;
  const float flushed = kScopeFlushes ? 0.0f : denormal;  // what the scope makes of it
  {
    const detail::FlushDenormalsScope flush;
    {
      const detail::FlushDenormalsScope nested;
      EXPECT_EQ(tiny * scale, flushed);
    }
    EXPECT_EQ(tiny * scale, flushed);        // the outer scope's mode is back
    EXPECT_EQ(denormal_in * 1.0f, flushed);  // a denormal input counts as 0
    EXPECT_EQ(tiny * 2.0f, 2e-30f);          // normal numbers are untouched
  }
  EXPECT_EQ(tiny * scale, denormal);  // the thread's IEEE mode is back
}

}  // namespace
}  // namespace uavnav::rl
