// The inner loops of the DQN update and of acting: Adam's element-wise update and the matrix
// products of the network's layers. One version per instruction set (scalar, SSE2, AVX,
// AVX-512F), chosen at run time; we build without -march=native, so Eigen would be SSE2
// only, and its products' summation order depends on the vector width. Every version here
// performs the same IEEE-754 operations (mul, add, sqrt, div, each correctly rounded) in the
// same order per output element and never fuses a multiply-add (the file is compiled with
// -ffp-contract=off), so all of them give the same bits: a model trained on a CPU with
// AVX-512 is byte-identical to one trained on an SSE2-only CPU. Vector width only changes
// how many independent elements are computed at once. Used by Optimizer and network.cpp.
//
// Each kernel is one template over an instruction-set traits struct (src/rl/simd/kernels.hpp),
// compiled once per instruction set; dispatch is a table of function pointers, looked up once.
// The environment variable UAVNAV_SIMD (scalar, sse2, avx, avx512f) narrows the level the
// library picks (core/simd_level.hpp).
#pragma once

#include <cstddef>
#include <span>

#include "uavnav/core/simd_level.hpp"

namespace uavnav::rl::detail {

// The levels live in core (the environment's gain table uses them too).
using uavnav::best_simd_level;
using uavnav::selected_simd_level;
using uavnav::simd_level_from;
using uavnav::simd_level_name;
using uavnav::SimdLevel;
using uavnav::supported_simd_levels;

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

// C = A B for the network's layers: A is m x k, column-major with leading dimension lda;
// B(kk, j) = b[kk * b_row_stride + j * b_col_stride] (any layout, so B may be a transpose);
// C is m x n, column-major with leading dimension ldc. Every element is one sum in a fixed
// order: acc = 0; for kk = 0, 1, ..., k-1: acc = acc + A(i, kk) B(kk, j); C(i, j) = acc.
// So a column of C does not depend on the other columns (one state and a batch give the
// same bits) nor on the vector width.
struct GemmArgs {
  const float* a;
  std::ptrdiff_t lda;
  const float* b;
  std::ptrdiff_t b_row_stride;
  std::ptrdiff_t b_col_stride;
  float* c;
  std::ptrdiff_t ldc;
  std::ptrdiff_t m, n, k;
};
void gemm(SimdLevel level, const GemmArgs& args);

// One instruction set's kernels, with the contracts above.
struct SimdKernels {
  void (*adam)(const AdamCoefficients& c, float* params, float* m, float* v, const float* grad,
               std::ptrdiff_t n);
  void (*gemm)(const GemmArgs& args);
};
// `level` must be one of supported_simd_levels() (else std::invalid_argument).
const SimdKernels& simd_kernels(SimdLevel level);
// simd_kernels(selected_simd_level()), resolved once.
const SimdKernels& selected_simd_kernels();

// While it lives, the calling thread treats denormal (subnormal) floating-point inputs as zero
// and flushes denormal results to zero (x86-64: MXCSR's DAZ and FTZ bits, which every SSE,
// AVX and AVX-512 instruction, scalar or vector, obeys alike; elsewhere a no-op); the
// thread's previous mode comes back at the end of the scope. Why: Adam's moments of a weight
// whose gradient is 0 (a dead ReLU, an output row the loss does not touch) decay through the
// denormal range, and an Intel core takes a microcode assist of about 100 cycles for every
// operation on a denormal: the paper's agents trained 2-8x slower for it. A denormal float is
// below 1.2e-38, under the resolution of any weight or Q value the networks hold; the goldens
// and the trained models we checked are byte-identical with and without it.
class FlushDenormalsScope {
 public:
  FlushDenormalsScope();
  ~FlushDenormalsScope();
  FlushDenormalsScope(const FlushDenormalsScope&) = delete;
  FlushDenormalsScope& operator=(const FlushDenormalsScope&) = delete;

 private:
  unsigned saved_ = 0;
};

}  // namespace uavnav::rl::detail
