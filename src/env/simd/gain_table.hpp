// The per-episode table of received powers (eqs. 1-3) of every device at every UAV over every
// point, filled at each reset by interpolation in the scenario's per-altitude table (UavGame).
// It is most of a reset's work, so it has a vector version. Every version performs the same
// IEEE-754 operations per element, in the same order, and never fuses a multiply-add (the
// files are compiled with -ffp-contract=off), so all give the same bits.
#pragma once

#include <cstddef>

namespace uavnav::env::simd {

inline constexpr double kGainStepM = 0.5;  // grid of the per-altitude table

// Cubic Lagrange interpolation at ground_m on a grid of `size` nodes (power at k * kGainStepM):
// nodes b..b+3 at t = -1, 0, 1, 2, one-sided at the origin, where the elevation angle has a
// kink as a function of the signed distance. The weights depend on the distance only, so the
// UAVs' rows share them.
struct Interpolation {
  int node;  // b
  double w0, w1, w2, w3;
};
// False beyond the grid (or for a NaN or negative distance).
inline bool interpolation_at(int size, double ground_m, Interpolation* out) {
  const double x = ground_m * (1.0 / kGainStepM);
  if (!(x < size) || !(ground_m >= 0.0)) return false;
  const int k = static_cast<int>(x);
  double t = x - k;
  int b = k - 1;
  if (b < 0) {
    b = 0;
    t -= 1.0;
  }
  if (b + 3 >= size) return false;
  const double tm1 = t - 1.0, tm2 = t - 2.0, tp1 = t + 1.0;
  *out = {b, -(t * tm1 * tm2) * (1.0 / 6.0), (tp1 * tm1 * tm2) * 0.5, -(tp1 * t * tm2) * 0.5,
          (tp1 * t * tm1) * (1.0 / 6.0)};
  return true;
}
inline double interpolate(const double* row, const Interpolation& in) {
  const double* g = row + in.node;
  return in.w0 * g[0] + in.w1 * g[1] + in.w2 * g[2] + in.w3 * g[3];
}
// The two in one: *out = the interpolated power, or false (*out untouched) beyond the grid.
inline bool interpolate_gain(const double* row, int size, double ground_m, double* out) {
  Interpolation in;
  if (!interpolation_at(size, ground_m, &in)) return false;
  *out = interpolate(row, in);
  return true;
}

// The scenario's table: rows of `size` nodes, one per UAV, row u at nodes + u * size.
struct GainTable {
  const double* nodes;
  int size;
  int num_uavs;
};

// For the n devices at (x[i], y[i]): out[u * out_stride + i] = the interpolated power at UAV u
// of device i at ground distance sqrt(dx^2 + dy^2), dx = x[i] - px. False when one is beyond
// the table: then out is incomplete, and the caller evaluates those devices exactly.
using FillGainsFn = bool (*)(const GainTable& table, double px, double py, const double* x,
                             const double* y, int n, double* out, std::size_t out_stride);
bool fill_gains_scalar(const GainTable& table, double px, double py, const double* x,
                       const double* y, int n, double* out, std::size_t out_stride);
#if defined(__x86_64__)
bool fill_gains_avx512(const GainTable& table, double px, double py, const double* x,
                       const double* y, int n, double* out, std::size_t out_stride);
#endif

}  // namespace uavnav::env::simd
