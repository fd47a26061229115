// The episode gain table's kernels (src/env/simd/gain_table.hpp): every level gives the bits of
// interpolate_gain, element by element, for any batch length and at the origin's one-sided
// nodes; a device beyond the table is reported, not guessed.
#include "env/simd/gain_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "uavnav/core/random.hpp"
#include "uavnav/core/simd_level.hpp"

namespace uavnav::env::simd {
namespace {

struct Kernel {
  const char* name;
  FillGainsFn fill;
};

std::vector<Kernel> kernels() {
  std::vector<Kernel> out{{"scalar", fill_gains_scalar}};
#if defined(__x86_64__)
  if (simd_level_supported(SimdLevel::kAvx512)) out.push_back({"avx512f", fill_gains_avx512});
#endif
  return out;
}

TEST(GainTableKernels, EveryLevelGivesTheBitsOfInterpolateGain) {
  const int size = 400, U = 3;
  std::vector<double> nodes(static_cast<size_t>(U) * size);
  Rng rng(3);
  for (int u = 0; u < U; ++u)
    for (int k = 0; k < size; ++k)  // decaying like a path loss, with some noise
      nodes[u * size + k] = 1e-9 / (1.0 + 0.01 * k * (u + 1)) * (1.0 + 0.01 * rng.uniform());
  const GainTable table{nodes.data(), size, U};
  const double px = 100.0, py = 50.0;
  for (int n = 0; n <= 37; ++n) {
    std::vector<double> x(n), y(n);
    for (int i = 0; i < n; ++i) {
      // Distances from 0 (the origin's nodes) to near the table's end (199.5 m).
      const double r = i % 5 == 0 ? rng.uniform(0.0, 0.6) : rng.uniform(0.0, 195.0);
      const double a = rng.uniform(0.0, 6.283185307179586);
      x[i] = px + r * std::cos(a);
      y[i] = py + r * std::sin(a);
    }
    std::vector<double> want(static_cast<size_t>(U) * n);
    for (int i = 0; i < n; ++i) {
      const double dx = x[i] - px, dy = y[i] - py;
      for (int u = 0; u < U; ++u)
        ASSERT_TRUE(interpolate_gain(nodes.data() + u * size, size, std::sqrt(dx * dx + dy * dy),
                                     &want[u * n + i]));
    }
    for (const Kernel& k : kernels()) {
      std::vector<double> got(static_cast<size_t>(U) * n, -1.0);
      ASSERT_TRUE(k.fill(table, px, py, x.data(), y.data(), n, got.data(), n)) << k.name;
      if (n > 0) {  // (memcmp of an empty vector's null data is undefined)
        EXPECT_EQ(std::memcmp(got.data(), want.data(), got.size() * sizeof(double)), 0)
            << k.name << ", n = " << n;
      }
    }
  }
}

TEST(GainTableKernels, ADeviceBeyondTheTableIsReported) {
  const int size = 40;
  const std::vector<double> nodes(size, 1e-9);
  const GainTable table{nodes.data(), size, 1};
  for (int n = 1; n <= 9; ++n) {
    std::vector<double> x(n, 1.0), y(n, 0.0), out(n);
    x[n - 1] = 19.0;  // 38 nodes out: nodes b..b+3 would pass the end
    for (const Kernel& k : kernels())
      EXPECT_FALSE(k.fill(table, 0.0, 0.0, x.data(), y.data(), n, out.data(), n)) << k.name;
    double g;
    EXPECT_FALSE(interpolate_gain(nodes.data(), size, 19.0, &g));
    EXPECT_TRUE(interpolate_gain(nodes.data(), size, 18.0, &g));
  }
}

}  // namespace
}  // namespace uavnav::env::simd
