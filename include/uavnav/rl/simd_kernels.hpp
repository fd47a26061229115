// The two inner loops that dominate what Eigen's SSE2 build leaves on the table: Adam's
// element-wise update and the one-state forward pass of a dense layer (action selection and
// bootstrap values). One version per instruction set, chosen at run time. Every version
// performs the same IEEE-754 operations (mul, add, sqrt, div, each correctly rounded) in the
// same order per output element and never fuses a multiply-add (the file is compiled with
// -ffp-contract=off), so all of them give the same bits: a model trained on a CPU with
// AVX-512 is byte-identical to one trained on an SSE2-only CPU. Vector width only changes
// how many independent elements are computed at once.
#pragma once

#include <cstddef>
#include <span>

namespace uavnav::rl::detail {

enum class SimdLevel { kScalar, kSse2, kAvx, kAvx512 };

// The widest level this CPU and build can run; computed once.
SimdLevel best_simd_level();
// Levels this CPU and build can run, narrowest first (always starts with kScalar).
std::span<const SimdLevel> supported_simd_levels();
const char* simd_level_name(SimdLevel level);

struct AdamCoefficients {
  float beta1;                      // b1
  float one_minus_beta1;            // 1 - b1
  float beta2;                      // b2
  float one_minus_beta2;            // 1 - b2
  float step_size;                  // lr / (1 - b1^t)
  float inv_sqrt_bias_correction2;  // 1 / sqrt(1 - b2^t)
  float eps;
};

// For i < n: m <- b1 m + (1-b1) g; v <- b2 v + (1-b2) (g g);
// p <- p - (step_size m) / (sqrt(v) inv_sqrt_bias_correction2 + eps).
// `level` must be one of supported_simd_levels().
void adam_update(SimdLevel level, const AdamCoefficients& c, float* params, float* m, float* v,
                 const float* grad, std::ptrdiff_t n);

// One state through a dense layer: y = W x + b, then max(y, 0) when `relu`; W is
// rows x cols, column-major. Per output i the order is Eigen's column-major GEMV and
// colwise bias add (the batched path of network.cpp), so both give the same bits:
// acc = sum_j W(i, j) x(j), j ascending from 0; y = (acc + 0) + b(i); relu as std::max(y, 0).
void dense_forward(SimdLevel level, const float* w, const float* b, const float* x, float* y,
                   std::ptrdiff_t rows, std::ptrdiff_t cols, bool relu);

}  // namespace uavnav::rl::detail
