#include "uavnav/core/stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "uavnav/core/random.hpp"

namespace uavnav {
namespace {

TEST(Stats, MeanAndCiOfKnownSample) {
  // {1,2,3,4,5}: mean 3, sample sd sqrt(2.5), t(4) = 2.7764 -> half width 1.96314 (by hand).
  const std::vector<double> v{1, 2, 3, 4, 5};
  const MeanCi m = mean_ci95(v);
  EXPECT_EQ(m.n, 5);
  EXPECT_DOUBLE_EQ(m.mean, 3.0);
  EXPECT_NEAR(m.ci95_half_width, 2.7764 * std::sqrt(2.5) / std::sqrt(5.0), 1e-12);
}

TEST(Stats, SingleValueHasNoInterval) {
  const std::vector<double> v{7.5};
  const MeanCi m = mean_ci95(v);
  EXPECT_DOUBLE_EQ(m.mean, 7.5);
  EXPECT_DOUBLE_EQ(m.ci95_half_width, 0.0);
}

TEST(Stats, StudentTLargeDofApproachesNormal) {
  EXPECT_NEAR(student_t95(30), 2.0423, 1e-4);
  EXPECT_NEAR(student_t95(60), 2.0003, 1e-3);   // table value 2.0003
  EXPECT_NEAR(student_t95(120), 1.9799, 1e-3);  // table value 1.9799
}

TEST(Random, SameSeedSameStreamOtherSeedOther) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    EXPECT_NE(x, c.next_u64());
  }
}

TEST(Random, UniformIntIsInRangeAndCoversIt) {
  Rng rng(7);
  std::vector<int> counts(5, 0);
  for (int i = 0; i < 5000; ++i) {
    const auto k = rng.uniform_int(5);
    ASSERT_LT(k, 5u);
    ++counts[k];
  }
  for (int c : counts) EXPECT_GT(c, 850);  // expected 1000 each; 850 is > 4 sigma below
}

TEST(Random, DerivedSeedsDifferByStreamAndIndex) {
  EXPECT_NE(derive_seed(1, Stream::kGraph), derive_seed(1, Stream::kTrainEpisode));
  EXPECT_NE(derive_seed(1, Stream::kTrainEpisode, 0), derive_seed(1, Stream::kTrainEpisode, 1));
  EXPECT_NE(derive_seed(1, Stream::kGraph), derive_seed(2, Stream::kGraph));
}

}  // namespace
}  // namespace uavnav
