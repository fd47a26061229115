// Replay memory M: ring order, capacity, uniform sampling.
#include "uavnav/rl/replay.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace uavnav::rl {
namespace {

void push_n(ReplayMemory& m, int first, int count) {
  std::vector<float> s(2), s2(2);
  std::vector<std::uint8_t> mask(3, 1);
  for (int k = first; k < first + count; ++k) {
    s = {static_cast<float>(k), 0.5f};
    s2 = {static_cast<float>(k + 1), 0.25f};
    m.push(s, k % 3, static_cast<float>(k), s2, mask, k % 2 == 0);
  }
}

TEST(Replay, RingOverwritesTheOldest) {
  ReplayMemory m(4, 2, 3);
  EXPECT_EQ(m.size(), 0);
  push_n(m, 0, 3);
  EXPECT_EQ(m.size(), 3);
  EXPECT_EQ(m.next_index(), 3);
  push_n(m, 3, 3);  // 4 and 5 overwrite slots 0 and 1
  EXPECT_EQ(m.size(), 4);
  EXPECT_EQ(m.next_index(), 2);
  EXPECT_EQ(m.rewards()[0], 4.0f);
  EXPECT_EQ(m.rewards()[1], 5.0f);
  EXPECT_EQ(m.rewards()[2], 2.0f);
  EXPECT_EQ(m.obs()(0, 1), 5.0f);
  EXPECT_EQ(m.next_obs()(0, 1), 6.0f);
  EXPECT_EQ(m.actions()[1], 2);
  EXPECT_FALSE(m.done_at(1));
  EXPECT_TRUE(m.done_at(0));
}

TEST(Replay, KeptDemonstrationsSurviveTheWrap) {
  ReplayMemory m(5, 2, 3);
  push_n(m, 0, 2);
  EXPECT_THROW(m.keep_first(1), std::invalid_argument);  // must be all it holds
  m.keep_first(2);
  EXPECT_EQ(m.kept(), 2);
  EXPECT_TRUE(m.is_kept(1));
  EXPECT_FALSE(m.is_kept(2));
  // 2, 3, 4 fill slots 2..4; then 5, 6, 7 cycle over 2..4 again, never 0 or 1.
  push_n(m, 2, 6);
  EXPECT_EQ(m.size(), 5);
  EXPECT_EQ(m.next_index(), 2);
  const float want[5] = {0, 1, 5, 6, 7};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(m.rewards()[i], want[i]) << "slot " << i;
  EXPECT_THROW(m.keep_first(5), std::invalid_argument);  // full and wrapped
  // A checkpoint's position is checked: a kept prefix larger than the memory is refused.
  EXPECT_THROW(m.set_position(5, 2, 6), std::invalid_argument);
  EXPECT_THROW(m.set_position(5, 1, 2), std::invalid_argument);  // next inside the kept slots
  m.set_position(5, 3, 2);
  EXPECT_EQ(m.kept(), 2);
}

TEST(Replay, ExpertActionsTravelWithTheirSlots) {
  // A label is stored with its transition and gathered with it; keep_first makes each
  // demonstration its own expert; an expert outside the actions is refused.
  ReplayMemory m(4, 2, 3);
  push_n(m, 0, 2);  // actions 0, 1, no expert
  m.keep_first(2);
  const std::vector<float> s = {9.0f, 0.0f};
  const std::vector<std::uint8_t> mask(3, 1);
  m.push(s, 1, 9.0f, s, mask, false, 2);  // slot 2: the agent played 1, the teacher says 2
  m.push(s, 0, 8.0f, s, mask, false);     // slot 3: unlabelled
  EXPECT_EQ(m.expert_at(0), 0);
  EXPECT_EQ(m.expert_at(1), 1);
  EXPECT_EQ(m.expert_at(2), 2);
  EXPECT_EQ(m.actions()[2], 1);
  EXPECT_EQ(m.expert_at(3), -1);
  Batch b(2, 4);
  for (int i = 0; i < 4; ++i) m.gather(i, 3 - i, b);
  EXPECT_EQ(b.experts[0], -1);
  EXPECT_EQ(b.experts[1], 2);
  EXPECT_EQ(b.experts[3], 0);
  m.push(s, 0, 7.0f, s, mask, false);  // wraps onto slot 2: its label goes with it
  EXPECT_EQ(m.expert_at(2), -1);
  EXPECT_THROW(m.push(s, 0, 0.0f, s, mask, false, 3), std::invalid_argument);
  EXPECT_THROW(m.push(s, 0, 0.0f, s, mask, false, -2), std::invalid_argument);
}

TEST(Replay, SamplingIsUniformWithReplacement) {
  ReplayMemory m(200, 2, 3);
  push_n(m, 0, 4);  // only 4 stored: samples come from those
  Batch b(2, 32);
  Rng rng(1);
  std::vector<int> counts(4, 0);
  for (int rep = 0; rep < 500; ++rep) {
    m.sample(rng, 32, b);
    ASSERT_EQ(b.size, 32);
    for (int j = 0; j < 32; ++j) {
      const int k = static_cast<int>(b.rewards[j]);
      ASSERT_GE(k, 0);
      ASSERT_LT(k, 4);
      ASSERT_EQ(b.obs(0, j), static_cast<float>(k));  // columns stay consistent
      ASSERT_EQ(b.actions[j], k % 3);
      ++counts[k];
    }
  }
  for (int c : counts) EXPECT_NEAR(c, 4000, 250);  // 16000 draws over 4 slots
}

TEST(Replay, CapacityOneAlwaysGivesTheNewest) {
  ReplayMemory m(1, 2, 3);
  Batch b(2, 1);
  Rng rng(2);
  for (int k = 0; k < 5; ++k) {
    push_n(m, k, 1);
    m.sample(rng, 1, b);
    EXPECT_EQ(b.rewards[0], static_cast<float>(k));
  }
}

}  // namespace
}  // namespace uavnav::rl
