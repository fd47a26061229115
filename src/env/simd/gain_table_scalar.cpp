// The reference version of fill_gains (gain_table.hpp): the weights of a distance shared by
// the UAVs' rows.
#include <cmath>

#include "env/simd/gain_table.hpp"

namespace uavnav::env::simd {

bool fill_gains_scalar(const GainTable& table, double px, double py, const double* x,
                       const double* y, int n, double* out, std::size_t out_stride) {
  for (int i = 0; i < n; ++i) {
    const double dx = x[i] - px, dy = y[i] - py;
    const double ground_m = std::sqrt(dx * dx + dy * dy);
    Interpolation in;
    if (!interpolation_at(table.size, ground_m, &in)) return false;
    for (int u = 0; u < table.num_uavs; ++u)
      out[u * out_stride + i] =
          interpolate(table.nodes + static_cast<std::size_t>(u) * table.size, in);
  }
  return true;
}

}  // namespace uavnav::env::simd
