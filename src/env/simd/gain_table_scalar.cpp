// The reference version of fill_gains (gain_table.hpp): interpolate_gain's arithmetic, with
// the weights of a distance shared by the UAVs' rows.
#include <cmath>

#include "env/simd/gain_table.hpp"

namespace uavnav::env::simd {

bool fill_gains_scalar(const GainTable& table, double px, double py, const double* x,
                       const double* y, int n, double* out, std::size_t out_stride) {
  for (int i = 0; i < n; ++i) {
    const double dx = x[i] - px, dy = y[i] - py;
    const double ground_m = std::sqrt(dx * dx + dy * dy);
    const double xs = ground_m * (1.0 / kGainStepM);
    if (!(xs < table.size) || !(ground_m >= 0.0)) return false;
    const int k = static_cast<int>(xs);
    double t = xs - k;
    int b = k - 1;
    if (b < 0) {
      b = 0;
      t -= 1.0;
    }
    if (b + 3 >= table.size) return false;
    const double tm1 = t - 1.0, tm2 = t - 2.0, tp1 = t + 1.0;
    const double w0 = -(t * tm1 * tm2) * (1.0 / 6.0), w1 = (tp1 * tm1 * tm2) * 0.5;
    const double w2 = -(tp1 * t * tm2) * 0.5, w3 = (tp1 * t * tm1) * (1.0 / 6.0);
    for (int u = 0; u < table.num_uavs; ++u) {
      const double* g = table.nodes + static_cast<std::size_t>(u) * table.size + b;
      out[u * out_stride + i] = w0 * g[0] + w1 * g[1] + w2 * g[2] + w3 * g[3];
    }
  }
  return true;
}

}  // namespace uavnav::env::simd
