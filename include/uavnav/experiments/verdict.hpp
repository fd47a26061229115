// Paired comparisons and the verdicts of the reproduction report (docs/reproduce.md,
// "Verdicts"). One sign convention for every gap: positive means the proposal is better
// (for a metric where lower is better, such as AoI: lower).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "uavnav/core/stats.hpp"

namespace uavnav::experiments {

// Metrics where lower is better: AoI, violation fractions, uncovered points, energy.
bool lower_is_better(const std::string& metric);

// Relative gaps are taken only for metrics bounded away from 0 (EE, AoI, bandwidth
// efficiency, utilisation); cumulative reward, which can sit at or below 0, and every other
// metric are compared as absolute differences.
bool has_relative_gap(const std::string& metric);

enum class GapKind { kAbsolute, kRelativePercent };

struct PairedGap {
  MeanCi gap;  // over the pairs: proposal minus baseline (signed as above), or percent of it
  GapKind kind = GapKind::kAbsolute;
  // A relative metric whose baseline was near 0 in some pair (|b| < 1e-6 of the largest
  // magnitude): the gap falls back to the absolute difference.
  bool baseline_near_zero = false;
};

// proposal[s] and baseline[s] are the values of one seed (the same graph and test episodes).
// Throws std::invalid_argument when the spans differ in length or hold a non-finite value.
PairedGap paired_gap(const std::string& metric, std::span<const double> proposal,
                     std::span<const double> baseline);

enum class Outcome {
  kSupported,     // the paired 95% CI excludes 0 in the claim's direction
  kContradicted,  // it excludes 0 in the other direction
  kInconclusive,  // it covers 0, or fewer than 2 pairs
};
const char* outcome_name(Outcome outcome);  // "supported", "contradicted", "inconclusive"

// claim_sign: +1 when the claim is that the proposal is better (gap > 0), -1 worse.
Outcome judge(const MeanCi& gap, int claim_sign = +1);

// A claim made of several comparisons that must all hold (Table II's "0.7 beats every other
// gamma", Table III's "each threshold beats the one below"): supported when every part is,
// contradicted when any part is, else inconclusive.
Outcome judge_all(const std::vector<Outcome>& parts);

// Whether our gap's magnitude is near the paper's (percent, same sign convention): "near the
// paper's" when the paper's value lies in our 95% CI and 0 does not, "unresolved (CI covers 0
// too)" when both do, else "larger than the paper's" or "smaller than the paper's" (by mean);
// "not comparable (absolute)" for absolute gaps.
std::string magnitude_note(const PairedGap& ours, double paper_gap_percent);

// "+1.23% ± 0.45%" or "+0.123 ± 0.045" (absolute), "n/a" without pairs.
std::string gap_text(const PairedGap& gap);

}  // namespace uavnav::experiments
