// The verdict rules of the reproduction report on constructed inputs (docs/reproduce.md).
#include "uavnav/experiments/verdict.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace uavnav::experiments {
namespace {

// Student t, 2 degrees of freedom: 4.3027.
constexpr double kT2 = 4.3027;

TEST(PairedGap, RewardIsAnAbsoluteDifferencePairedBySeed) {
  const std::vector<double> ours = {5.0, -1.0, 2.0}, theirs = {4.0, -3.0, 2.5};
  const PairedGap g = paired_gap("cumulative_reward", ours, theirs);
  EXPECT_EQ(g.kind, GapKind::kAbsolute);
  // Differences 1, 2, -0.5: mean 0.8333, sd 1.2583, half width kT2 * sd / sqrt(3).
  EXPECT_NEAR(g.gap.mean, 2.5 / 3.0, 1e-12);
  EXPECT_NEAR(g.gap.ci95_half_width, kT2 * std::sqrt(4.75 / 3.0) / std::sqrt(3.0), 1e-4);
  EXPECT_EQ(g.gap.n, 3);
}

TEST(PairedGap, EeIsRelativePercentOfTheBaseline) {
  const PairedGap g = paired_gap("mean_ee_normalised", std::vector<double>{0.22, 0.30},
                                 std::vector<double>{0.20, 0.25});
  EXPECT_EQ(g.kind, GapKind::kRelativePercent);
  EXPECT_NEAR(g.gap.mean, (10.0 + 20.0) / 2.0, 1e-9);
}

// Lower AoI is better, so a proposal with lower AoI has a positive gap.
TEST(PairedGap, LowerAoiIsAPositiveGap) {
  const PairedGap g = paired_gap("mean_aoi", std::vector<double>{0.5, 0.6, 0.55},
                                 std::vector<double>{0.6, 0.7, 0.66});
  EXPECT_EQ(g.kind, GapKind::kRelativePercent);
  EXPECT_GT(g.gap.mean, 0.0);
  EXPECT_NEAR(g.gap.mean, 100.0 * (0.1 / 0.6 + 0.1 / 0.7 + 0.11 / 0.66) / 3.0, 1e-9);
  EXPECT_EQ(judge(g.gap), Outcome::kSupported);
  // The same numbers the other way round: the proposal's AoI is higher.
  const PairedGap worse = paired_gap("mean_aoi", std::vector<double>{0.6, 0.7, 0.66},
                                     std::vector<double>{0.5, 0.6, 0.55});
  EXPECT_LT(worse.gap.mean, 0.0);
  EXPECT_EQ(judge(worse.gap), Outcome::kContradicted);
}

// A relative metric whose baseline is 0 in a pair cannot give a percentage: absolute instead.
TEST(PairedGap, BaselineNearZeroFallsBackToTheAbsoluteDifference) {
  const PairedGap g = paired_gap("resource_utilisation", std::vector<double>{0.2, 0.3},
                                 std::vector<double>{1e-12, 0.1});
  EXPECT_TRUE(g.baseline_near_zero);
  EXPECT_EQ(g.kind, GapKind::kAbsolute);
  EXPECT_NEAR(g.gap.mean, (0.2 + 0.2) / 2.0, 1e-9);
  EXPECT_TRUE(std::isfinite(g.gap.ci95_half_width));
  EXPECT_EQ(magnitude_note(g, 9.26), "not comparable (absolute)");
  const PairedGap zeros = paired_gap("mean_ee_normalised", std::vector<double>{0.0, 0.0},
                                     std::vector<double>{0.0, 0.0});
  EXPECT_TRUE(zeros.baseline_near_zero);
  EXPECT_EQ(zeros.gap.mean, 0.0);
  EXPECT_EQ(judge(zeros.gap), Outcome::kInconclusive);
}

TEST(PairedGap, RefusesUnpairedOrNonFiniteInput) {
  EXPECT_THROW(
      paired_gap("cumulative_reward", std::vector<double>{1.0, 2.0}, std::vector<double>{1.0}),
      std::invalid_argument);
  EXPECT_THROW(paired_gap("mean_aoi", std::vector<double>{1.0}, std::vector<double>{NAN}),
               std::invalid_argument);
}

TEST(Judge, ThreeOutcomesByTheCi) {
  EXPECT_EQ(judge({1.0, 0.5, 3}), Outcome::kSupported);
  EXPECT_EQ(judge({-1.0, 0.5, 3}), Outcome::kContradicted);
  EXPECT_EQ(judge({0.3, 0.5, 3}), Outcome::kInconclusive);
  EXPECT_EQ(judge({-0.3, 0.5, 3}), Outcome::kInconclusive);
  EXPECT_EQ(judge({0.5, 0.5, 3}), Outcome::kInconclusive);  // touching 0 is not excluding it
  // One pair has no interval: never a verdict.
  EXPECT_EQ(judge({5.0, 0.0, 1}), Outcome::kInconclusive);
  EXPECT_EQ(judge({0.0, 0.0, 0}), Outcome::kInconclusive);
  // A claim that the proposal is worse (negative direction).
  EXPECT_EQ(judge({-1.0, 0.5, 3}, -1), Outcome::kSupported);
  EXPECT_EQ(judge({1.0, 0.5, 3}, -1), Outcome::kContradicted);
}

TEST(Judge, AllPartsMustHold) {
  using O = Outcome;
  EXPECT_EQ(judge_all({O::kSupported, O::kSupported}), O::kSupported);
  EXPECT_EQ(judge_all({O::kSupported, O::kInconclusive}), O::kInconclusive);
  EXPECT_EQ(judge_all({O::kSupported, O::kContradicted, O::kInconclusive}), O::kContradicted);
  EXPECT_EQ(judge_all({}), O::kInconclusive);
  EXPECT_STREQ(outcome_name(O::kSupported), "supported");
  EXPECT_STREQ(outcome_name(O::kContradicted), "contradicted");
  EXPECT_STREQ(outcome_name(O::kInconclusive), "inconclusive");
}

TEST(MagnitudeNote, NearWhenThePaperLiesInOurCi) {
  PairedGap g;
  g.kind = GapKind::kRelativePercent;
  g.gap = {4.0, 1.5, 5};
  EXPECT_EQ(magnitude_note(g, 5.08), "near the paper's");
  EXPECT_EQ(magnitude_note(g, 0.72), "larger than the paper's");
  EXPECT_EQ(magnitude_note(g, 9.26), "smaller than the paper's");
  EXPECT_EQ(gap_text(g), "+4% ± 1.5%");
  g.gap = {0.5, 1.5, 5};  // covers 0 and the paper's 0.72
  EXPECT_EQ(magnitude_note(g, 0.72), "unresolved (CI covers 0 too)");
  g.gap = {4.0, 1.5, 5};
  g.kind = GapKind::kAbsolute;
  EXPECT_EQ(gap_text(g), "+4 ± 1.5");
}

}  // namespace
}  // namespace uavnav::experiments
