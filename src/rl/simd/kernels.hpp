// The kernels of simd_kernels.hpp, written once over an instruction-set traits struct and
// compiled once per instruction set: sse2.cpp (the x86-64 baseline), avx.cpp (-mavx) and
// avx512.cpp (-mavx512f), each with -ffp-contract=off. A traits struct T gives
//   V, kLanes, set1, zero, load, store, add, sub, mul, div, sqrt   (one vector of floats)
//   kMasked, Mask, all_lanes(), first_lanes(k), load_masked, store_masked
//   kRowsOne, kRowsBatch: vectors of rows per block for one column (n = 1) and for a batch.
// Everything here is a template over T, so each translation unit has its own instantiations
// and no copy compiled for a wider instruction set can stand in for a narrower one at link time.
// Only this header's own code and <immintrin.h> (whose functions are never emitted out of
// line) may be used here, for the same reason. Private to src/rl.
#pragma once

#include <cstddef>

#include "uavnav/rl/simd_kernels.hpp"

namespace uavnav::rl::detail::simd {

using Index = std::ptrdiff_t;

// Adam, the reference order of operations; the vector loop repeats it lane by lane.
template <class T>
void adam_elements(const AdamCoefficients& c, float* p, float* m, float* v, const float* g,
                   Index begin, Index n) {
  for (Index i = begin; i < n; ++i) {
    const float gi = g[i];
    m[i] = c.beta1 * m[i] + c.one_minus_beta1 * gi;
    v[i] = c.beta2 * v[i] + c.one_minus_beta2 * (gi * gi);
    p[i] =
        p[i] - (c.step_size * m[i]) / (__builtin_sqrtf(v[i]) * c.inv_sqrt_bias_correction2 + c.eps);
  }
}

template <class T>
void adam(const AdamCoefficients& c, float* p, float* m, float* v, const float* g, Index n) {
  using V = typename T::V;
  const V b1 = T::set1(c.beta1), c1 = T::set1(c.one_minus_beta1);
  const V b2 = T::set1(c.beta2), c2 = T::set1(c.one_minus_beta2);
  const V step = T::set1(c.step_size), bc = T::set1(c.inv_sqrt_bias_correction2);
  const V eps = T::set1(c.eps);
  Index i = 0;
  for (; i + T::kLanes <= n; i += T::kLanes) {
    const V gi = T::load(g + i);
    const V mi = T::add(T::mul(b1, T::load(m + i)), T::mul(c1, gi));
    const V vi = T::add(T::mul(b2, T::load(v + i)), T::mul(c2, T::mul(gi, gi)));
    const V denom = T::add(T::mul(T::sqrt(vi), bc), eps);
    T::store(m + i, mi);
    T::store(v + i, vi);
    T::store(p + i, T::sub(T::load(p + i), T::div(T::mul(step, mi), denom)));
  }
  adam_elements<T>(c, p, m, v, g, i, n);
}

// gemm, the reference: one sum per element of C, kk ascending from 0, rows from row_begin.
template <class T>
void gemm_rows_scalar(const GemmArgs& g, Index row_begin) {
  for (Index j = 0; j < g.n; ++j) {
    for (Index i = row_begin; i < g.m; ++i) {
      float acc = 0.0f;
      for (Index kk = 0; kk < g.k; ++kk) {
        acc = acc + g.a[i + kk * g.lda] * g.b[kk * g.b_row_stride + j * g.b_col_stride];
      }
      g.c[i + j * g.ldc] = acc;
    }
  }
}

// R vectors of rows (the last one masked by `last`) by C columns of C, R * C accumulators in
// registers: each loaded vector of A serves C columns.
template <class T, int R, int C>
inline __attribute__((always_inline)) void gemm_micro(const GemmArgs& g, Index i0, Index j,
                                                      typename T::Mask last) {
  using V = typename T::V;
  V acc[R][C];
  for (int r = 0; r < R; ++r)
    for (int q = 0; q < C; ++q) acc[r][q] = T::zero();
  const float* b = g.b + j * g.b_col_stride;
  for (Index kk = 0; kk < g.k; ++kk) {
    const float* a = g.a + kk * g.lda + i0;
    V av[R];
    for (int r = 0; r + 1 < R; ++r) av[r] = T::load(a + r * T::kLanes);
    av[R - 1] = T::load_masked(a + (R - 1) * T::kLanes, last);
    for (int q = 0; q < C; ++q) {
      const V bv = T::set1(b[kk * g.b_row_stride + q * g.b_col_stride]);
      for (int r = 0; r < R; ++r) acc[r][q] = T::add(acc[r][q], T::mul(av[r], bv));
    }
  }
  for (int q = 0; q < C; ++q) {
    float* c = g.c + (j + q) * g.ldc + i0;
    for (int r = 0; r + 1 < R; ++r) T::store(c + r * T::kLanes, acc[r][q]);
    T::store_masked(c + (R - 1) * T::kLanes, last, acc[R - 1][q]);
  }
}

// Rows i0 .. i0 + R * kLanes (the last vector masked by `last`), every column.
template <class T, int R>
void gemm_block(const GemmArgs& g, Index i0, typename T::Mask last) {
  Index j = 0;
  for (; j + 4 <= g.n; j += 4) gemm_micro<T, R, 4>(g, i0, j, last);
  for (; j < g.n; ++j) gemm_micro<T, R, 1>(g, i0, j, last);
}

// gemm_block<T, nv> for a run-time nv <= R (nv = 0: nothing).
template <class T, int R>
void gemm_tail(const GemmArgs& g, Index i0, int nv, typename T::Mask last) {
  if constexpr (R > 0) {
    if (nv == R) {
      gemm_block<T, R>(g, i0, last);
    } else {
      gemm_tail<T, R - 1>(g, i0, nv, last);
    }
  }
}

// Blocks of R vectors of rows, then the rest: masked where T can mask, else whole vectors and
// the last m % kLanes rows by the scalar loop.
template <class T, int R>
void gemm_by_blocks(const GemmArgs& g) {
  constexpr Index kLanes = T::kLanes;
  Index i0 = 0;
  for (; i0 + R * kLanes <= g.m; i0 += R * kLanes) gemm_block<T, R>(g, i0, T::all_lanes());
  const Index rest = g.m - i0;
  if (rest == 0) return;
  if constexpr (T::kMasked) {
    const int nv = static_cast<int>((rest + kLanes - 1) / kLanes);
    gemm_tail<T, R>(g, i0, nv, T::first_lanes(static_cast<int>(rest - (nv - 1) * kLanes)));
  } else {
    const int full = static_cast<int>(rest / kLanes);
    gemm_tail<T, R>(g, i0, full, T::all_lanes());
    gemm_rows_scalar<T>(g, i0 + full * kLanes);
  }
}

// Register budget: R x 4 accumulators for a batch, R x 1 for one column (which has no columns
// to reuse a vector of A for).
template <class T>
void gemm(const GemmArgs& g) {
  if (g.m <= 0 || g.n <= 0) return;
  if (g.n == 1) {
    gemm_by_blocks<T, T::kRowsOne>(g);
  } else {
    gemm_by_blocks<T, T::kRowsBatch>(g);
  }
}

// The table of one instruction set's kernels.
template <class T>
constexpr SimdKernels kernels_of() {
  return {&adam<T>, &gemm<T>};
}

// One table per instruction set, each defined in its own translation unit.
const SimdKernels& scalar_kernels();
#if defined(__x86_64__)
const SimdKernels& sse2_kernels();
const SimdKernels& avx_kernels();
const SimdKernels& avx512_kernels();
#endif

}  // namespace uavnav::rl::detail::simd
