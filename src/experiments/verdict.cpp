#include "uavnav/experiments/verdict.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace uavnav::experiments {

bool lower_is_better(const std::string& metric) {
  return metric == "mean_aoi" || metric.find("violations") != std::string::npos ||
         metric == "uncovered_points" || metric == "energy_j";
}

bool has_relative_gap(const std::string& metric) {
  return metric == "mean_aoi" || metric == "mean_ee_normalised" || metric == "mean_ee_bit_per_j" ||
         metric == "bandwidth_efficiency" || metric == "resource_utilisation";
}

PairedGap paired_gap(const std::string& metric, std::span<const double> proposal,
                     std::span<const double> baseline) {
  if (proposal.size() != baseline.size()) {
    throw std::invalid_argument("paired_gap: " + std::to_string(proposal.size()) +
                                " proposal values against " + std::to_string(baseline.size()) +
                                " baseline values");
  }
  double scale = 0.0;
  for (std::size_t s = 0; s < proposal.size(); ++s) {
    if (!std::isfinite(proposal[s]) || !std::isfinite(baseline[s])) {
      throw std::invalid_argument("paired_gap: non-finite value of '" + metric + "'");
    }
    scale = std::max({scale, std::abs(proposal[s]), std::abs(baseline[s])});
  }
  PairedGap out;
  out.kind = has_relative_gap(metric) ? GapKind::kRelativePercent : GapKind::kAbsolute;
  if (out.kind == GapKind::kRelativePercent) {
    for (const double b : baseline) {
      if (std::abs(b) < 1e-6 * scale || scale == 0.0) out.baseline_near_zero = true;
    }
    if (out.baseline_near_zero) out.kind = GapKind::kAbsolute;
  }
  const double sign = lower_is_better(metric) ? -1.0 : 1.0;
  std::vector<double> gaps(proposal.size());
  for (std::size_t s = 0; s < proposal.size(); ++s) {
    const double d = sign * (proposal[s] - baseline[s]);
    gaps[s] = out.kind == GapKind::kRelativePercent ? 100.0 * d / std::abs(baseline[s]) : d;
  }
  out.gap = mean_ci95(gaps);
  return out;
}

const char* outcome_name(Outcome outcome) {
  switch (outcome) {
    case Outcome::kSupported:
      return "supported";
    case Outcome::kContradicted:
      return "contradicted";
    case Outcome::kInconclusive:
      return "inconclusive";
  }
  return "?";
}

Outcome judge(const MeanCi& gap, int claim_sign) {
  if (gap.n < 2) return Outcome::kInconclusive;
  const double lo = gap.mean - gap.ci95_half_width, hi = gap.mean + gap.ci95_half_width;
  const bool above = lo > 0.0, below = hi < 0.0;
  if (!above && !below) return Outcome::kInconclusive;
  return (above == (claim_sign > 0)) ? Outcome::kSupported : Outcome::kContradicted;
}

Outcome judge_all(const std::vector<Outcome>& parts) {
  if (parts.empty()) return Outcome::kInconclusive;
  if (std::find(parts.begin(), parts.end(), Outcome::kContradicted) != parts.end()) {
    return Outcome::kContradicted;
  }
  const bool all =
      std::all_of(parts.begin(), parts.end(), [](Outcome o) { return o == Outcome::kSupported; });
  return all ? Outcome::kSupported : Outcome::kInconclusive;
}

std::string magnitude_note(const PairedGap& ours, double paper_gap_percent) {
  if (ours.kind == GapKind::kAbsolute) return "not comparable (absolute)";
  if (ours.gap.n == 0) return "n/a";
  if (std::abs(ours.gap.mean - paper_gap_percent) <= ours.gap.ci95_half_width) {
    // A CI that covers 0 as well says nothing about the size.
    return std::abs(ours.gap.mean) <= ours.gap.ci95_half_width ? "unresolved (CI covers 0 too)"
                                                               : "near the paper's";
  }
  return ours.gap.mean > paper_gap_percent ? "larger than the paper's" : "smaller than the paper's";
}

std::string gap_text(const PairedGap& gap) {
  if (gap.gap.n == 0) return "n/a";
  char buffer[96];
  if (gap.kind == GapKind::kRelativePercent) {
    std::snprintf(buffer, sizeof buffer, "%+.3g%% ± %.2g%%", gap.gap.mean, gap.gap.ci95_half_width);
  } else {
    std::snprintf(buffer, sizeof buffer, "%+.3g ± %.2g", gap.gap.mean, gap.gap.ci95_half_width);
  }
  return buffer;
}

}  // namespace uavnav::experiments
