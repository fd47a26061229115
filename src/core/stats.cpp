#include "uavnav/core/stats.hpp"

#include <cmath>

namespace uavnav {

double student_t95(int dof) {
  // Two-sided 97.5% quantiles of Student's t (standard tables) for dof 1..30.
  static constexpr double kTable[30] = {
      12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
      2.2010,  2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
      2.0796,  2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423};
  if (dof < 1) return 0.0;
  if (dof <= 30) return kTable[dof - 1];
  // Cornish-Fisher expansion around the normal quantile; error < 1e-4 for dof > 30.
  const double z = 1.959963984540054;
  const double n = dof;
  return z + (z * z * z + z) / (4 * n) + (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * n * n);
}

MeanCi mean_ci95(std::span<const double> values) {
  MeanCi out;
  out.n = static_cast<int>(values.size());
  if (out.n == 0) return out;
  double sum = 0.0;
  for (double v : values) sum += v;
  out.mean = sum / out.n;
  if (out.n < 2) return out;
  double squares = 0.0;
  for (double v : values) squares += (v - out.mean) * (v - out.mean);
  const double stddev = std::sqrt(squares / (out.n - 1));
  out.ci95_half_width = student_t95(out.n - 1) * stddev / std::sqrt(static_cast<double>(out.n));
  return out;
}

}  // namespace uavnav
