#include "uavnav/rl/simd_kernels.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

// x86-64: SSE2 is the baseline, AVX and AVX-512F are per-function targets. Elsewhere only
// the scalar versions exist.
#if defined(__x86_64__)
#include <immintrin.h>
#define UAVNAV_X86 1
#endif

namespace uavnav::rl::detail {

namespace {

using Index = std::ptrdiff_t;

// The reference order of operations; the vector versions below repeat it lane by lane.
void adam_scalar(const AdamCoefficients& c, float* p, float* m, float* v, const float* g,
                 Index begin, Index n) {
  for (Index i = begin; i < n; ++i) {
    const float gi = g[i];
    m[i] = c.beta1 * m[i] + c.one_minus_beta1 * gi;
    v[i] = c.beta2 * v[i] + c.one_minus_beta2 * (gi * gi);
    p[i] = p[i] - (c.step_size * m[i]) / (std::sqrt(v[i]) * c.inv_sqrt_bias_correction2 + c.eps);
  }
}

#if UAVNAV_X86
// NAME(c, p, m, v, g, n): adam_scalar's operations on LANES elements at a time, then the tail.
#define UAVNAV_ADAM_KERNEL(NAME, TARGET, V, LANES, SET1, LOAD, STORE, ADD, SUB, MUL, DIV, SQRT) \
  TARGET void NAME(const AdamCoefficients& c, float* p, float* m, float* v, const float* g,     \
                   Index n) {                                                                   \
    const V b1 = SET1(c.beta1), c1 = SET1(c.one_minus_beta1);                                   \
    const V b2 = SET1(c.beta2), c2 = SET1(c.one_minus_beta2);                                   \
    const V step = SET1(c.step_size), bc = SET1(c.inv_sqrt_bias_correction2);                   \
    const V eps = SET1(c.eps);                                                                  \
    Index i = 0;                                                                                \
    for (; i + (LANES) <= n; i += (LANES)) {                                                    \
      const V gi = LOAD(g + i);                                                                 \
      const V mi = ADD(MUL(b1, LOAD(m + i)), MUL(c1, gi));                                      \
      const V vi = ADD(MUL(b2, LOAD(v + i)), MUL(c2, MUL(gi, gi)));                             \
      const V denom = ADD(MUL(SQRT(vi), bc), eps);                                              \
      STORE(m + i, mi);                                                                         \
      STORE(v + i, vi);                                                                         \
      STORE(p + i, SUB(LOAD(p + i), DIV(MUL(step, mi), denom)));                                \
    }                                                                                           \
    adam_scalar(c, p, m, v, g, i, n);                                                           \
  }

UAVNAV_ADAM_KERNEL(adam_sse2, , __m128, 4, _mm_set1_ps, _mm_loadu_ps, _mm_storeu_ps, _mm_add_ps,
                   _mm_sub_ps, _mm_mul_ps, _mm_div_ps, _mm_sqrt_ps)
UAVNAV_ADAM_KERNEL(adam_avx, __attribute__((target("avx"))), __m256, 8, _mm256_set1_ps,
                   _mm256_loadu_ps, _mm256_storeu_ps, _mm256_add_ps, _mm256_sub_ps, _mm256_mul_ps,
                   _mm256_div_ps, _mm256_sqrt_ps)
// GCC 12's _mm512_sqrt_ps passes _mm512_undefined_ps() as its unused merge source, which
// -Wmaybe-uninitialized reports; the mask is all ones, so that value is never read.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
UAVNAV_ADAM_KERNEL(adam_avx512, __attribute__((target("avx512f"))), __m512, 16, _mm512_set1_ps,
                   _mm512_loadu_ps, _mm512_storeu_ps, _mm512_add_ps, _mm512_sub_ps, _mm512_mul_ps,
                   _mm512_div_ps, _mm512_sqrt_ps)
#pragma GCC diagnostic pop
#undef UAVNAV_ADAM_KERNEL
#endif

// ---- gemm: C = A B with one sum per element, kk ascending from 0 (gemm_scalar is the
// reference). The vector versions compute R vectors of rows by 4 columns of C at a time
// (R * 4 accumulators in registers), reusing each loaded vector of A for 4 columns. Only the
// last vector of a block may be partial: AVX and AVX-512 mask it (masked lanes touch no
// memory); SSE2 leaves the last m % 4 rows to the scalar loop.

void gemm_scalar(const GemmArgs& g, Index row_begin) {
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

#if UAVNAV_X86
// NAME_block<R>: rows i0 .. i0 + R * LANES (the last vector masked by `last`), all columns.
// NAME_tail<R>: NAME_block<nv> for a run-time nv <= R.
#define UAVNAV_GEMM_KERNELS(NAME, TARGET, V, LANES, MASK, ZERO, LOADU, LOADM, SET1, ADD, MUL, \
                            STOREU, STOREM)                                                   \
  template <int R, int C>                                                                     \
  TARGET inline __attribute__((always_inline)) void NAME##_micro(const GemmArgs& g, Index i0, \
                                                                 Index j, MASK last) {        \
    V acc[R][C];                                                                              \
    for (int r = 0; r < R; ++r)                                                               \
      for (int q = 0; q < C; ++q) acc[r][q] = ZERO();                                         \
    const float* b = g.b + j * g.b_col_stride;                                                \
    for (Index kk = 0; kk < g.k; ++kk) {                                                      \
      const float* a = g.a + kk * g.lda + i0;                                                 \
      V av[R];                                                                                \
      for (int r = 0; r + 1 < R; ++r) av[r] = LOADU(a + r * (LANES));                         \
      av[R - 1] = LOADM(a + (R - 1) * (LANES), last);                                         \
      for (int q = 0; q < C; ++q) {                                                           \
        const V bv = SET1(b[kk * g.b_row_stride + q * g.b_col_stride]);                       \
        for (int r = 0; r < R; ++r) acc[r][q] = ADD(acc[r][q], MUL(av[r], bv));               \
      }                                                                                       \
    }                                                                                         \
    for (int q = 0; q < C; ++q) {                                                             \
      float* c = g.c + (j + q) * g.ldc + i0;                                                  \
      for (int r = 0; r + 1 < R; ++r) STOREU(c + r * (LANES), acc[r][q]);                     \
      STOREM(c + (R - 1) * (LANES), last, acc[R - 1][q]);                                     \
    }                                                                                         \
  }                                                                                           \
  template <int R>                                                                            \
  TARGET void NAME##_block(const GemmArgs& g, Index i0, MASK last) {                          \
    Index j = 0;                                                                              \
    for (; j + 4 <= g.n; j += 4) NAME##_micro<R, 4>(g, i0, j, last);                          \
    for (; j < g.n; ++j) NAME##_micro<R, 1>(g, i0, j, last);                                  \
  }                                                                                           \
  template <int R>                                                                            \
  TARGET void NAME##_tail(const GemmArgs& g, Index i0, int nv, MASK last) {                   \
    if constexpr (R > 0) {                                                                    \
      if (nv == R) {                                                                          \
        NAME##_block<R>(g, i0, last);                                                         \
      } else {                                                                                \
        NAME##_tail<R - 1>(g, i0, nv, last);                                                  \
      }                                                                                       \
    }                                                                                         \
  }

struct NoMask {};
#define UAVNAV_SSE2_LOADM(p, m) ((void)(m), _mm_loadu_ps(p))
#define UAVNAV_SSE2_STOREM(p, m, v) ((void)(m), _mm_storeu_ps(p, v))
#define UAVNAV_AVX_LOADM(p, m) _mm256_maskload_ps(p, m)
#define UAVNAV_AVX_STOREM(p, m, v) _mm256_maskstore_ps(p, m, v)
#define UAVNAV_AVX512_LOADM(p, m) _mm512_maskz_loadu_ps(m, p)
#define UAVNAV_AVX512_STOREM(p, m, v) _mm512_mask_storeu_ps(p, m, v)
UAVNAV_GEMM_KERNELS(sse2, , __m128, 4, NoMask, _mm_setzero_ps, _mm_loadu_ps, UAVNAV_SSE2_LOADM,
                    _mm_set1_ps, _mm_add_ps, _mm_mul_ps, _mm_storeu_ps, UAVNAV_SSE2_STOREM)
UAVNAV_GEMM_KERNELS(avx, __attribute__((target("avx"))), __m256, 8, __m256i, _mm256_setzero_ps,
                    _mm256_loadu_ps, UAVNAV_AVX_LOADM, _mm256_set1_ps, _mm256_add_ps, _mm256_mul_ps,
                    _mm256_storeu_ps, UAVNAV_AVX_STOREM)
UAVNAV_GEMM_KERNELS(avx512, __attribute__((target("avx512f"))), __m512, 16, __mmask16,
                    _mm512_setzero_ps, _mm512_loadu_ps, UAVNAV_AVX512_LOADM, _mm512_set1_ps,
                    _mm512_add_ps, _mm512_mul_ps, _mm512_storeu_ps, UAVNAV_AVX512_STOREM)
#undef UAVNAV_GEMM_KERNELS
#undef UAVNAV_SSE2_LOADM
#undef UAVNAV_SSE2_STOREM
#undef UAVNAV_AVX_LOADM
#undef UAVNAV_AVX_STOREM
#undef UAVNAV_AVX512_LOADM
#undef UAVNAV_AVX512_STOREM

// Register budget: R x 4 accumulators (R x 1 for one state, n = 1, which has no columns to
// reuse a vector of A for). SSE2 and AVX have 16 vector registers, AVX-512 32.
void gemm_sse2(const GemmArgs& g) {
  constexpr int kR = 2;
  constexpr Index kLanes = 4;
  Index i0 = 0;
  for (; i0 + kR * kLanes <= g.m; i0 += kR * kLanes) sse2_block<kR>(g, i0, NoMask{});
  const int full = static_cast<int>((g.m - i0) / kLanes);
  sse2_tail<kR>(g, i0, full, NoMask{});
  gemm_scalar(g, i0 + full * kLanes);
}

template <int kR>
__attribute__((target("avx"))) void gemm_avx_rows(const GemmArgs& g) {
  constexpr Index kLanes = 8;
  // 8 entries from kMaskTable + 8 - k: k leading all-ones lanes (AVX has no integer compare).
  static const std::int32_t kMaskTable[16] = {-1, -1, -1, -1, -1, -1, -1, -1,
                                              0,  0,  0,  0,  0,  0,  0,  0};
  const __m256i all = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(kMaskTable));
  Index i0 = 0;
  for (; i0 + kR * kLanes <= g.m; i0 += kR * kLanes) avx_block<kR>(g, i0, all);
  const Index rest = g.m - i0;
  if (rest == 0) return;
  const int nv = static_cast<int>((rest + kLanes - 1) / kLanes);
  const Index active = rest - (nv - 1) * kLanes;
  avx_tail<kR>(g, i0, nv,
               _mm256_loadu_si256(reinterpret_cast<const __m256i*>(kMaskTable + 8 - active)));
}

__attribute__((target("avx"))) void gemm_avx(const GemmArgs& g) {
  if (g.n == 1) {
    gemm_avx_rows<8>(g);
  } else {
    gemm_avx_rows<2>(g);
  }
}

template <int kR>
__attribute__((target("avx512f"))) void gemm_avx512_rows(const GemmArgs& g) {
  constexpr Index kLanes = 16;
  Index i0 = 0;
  for (; i0 + kR * kLanes <= g.m; i0 += kR * kLanes) avx512_block<kR>(g, i0, 0xFFFF);
  const Index rest = g.m - i0;
  if (rest == 0) return;
  const int nv = static_cast<int>((rest + kLanes - 1) / kLanes);
  const auto active = static_cast<unsigned>(rest - (nv - 1) * kLanes);
  avx512_tail<kR>(g, i0, nv, static_cast<__mmask16>((1u << active) - 1u));
}

__attribute__((target("avx512f"))) void gemm_avx512(const GemmArgs& g) {
  if (g.n == 1) {
    gemm_avx512_rows<8>(g);
  } else {
    gemm_avx512_rows<4>(g);
  }
}
#endif

std::vector<SimdLevel> detect_levels() {
  std::vector<SimdLevel> levels{SimdLevel::kScalar};
#if UAVNAV_X86
  __builtin_cpu_init();
  if (__builtin_cpu_supports("sse2")) levels.push_back(SimdLevel::kSse2);
  if (__builtin_cpu_supports("avx")) levels.push_back(SimdLevel::kAvx);
  if (__builtin_cpu_supports("avx512f")) levels.push_back(SimdLevel::kAvx512);
#endif
  return levels;
}

const std::vector<SimdLevel>& levels() {
  static const std::vector<SimdLevel> detected = detect_levels();
  return detected;
}

}  // namespace

std::span<const SimdLevel> supported_simd_levels() { return levels(); }

SimdLevel best_simd_level() { return levels().back(); }

const char* simd_level_name(SimdLevel level) {
  switch (level) {
    case SimdLevel::kScalar:
      return "scalar";
    case SimdLevel::kSse2:
      return "sse2";
    case SimdLevel::kAvx:
      return "avx";
    case SimdLevel::kAvx512:
      return "avx512f";
  }
  return "unknown";
}

namespace {
void require_supported(SimdLevel level, const char* what) {
  for (const SimdLevel l : levels()) {
    if (l == level) return;
  }
  throw std::invalid_argument(std::string(what) + ": this CPU cannot run SIMD level '" +
                              simd_level_name(level) + "'");
}
}  // namespace

void adam_update(SimdLevel level, const AdamCoefficients& c, float* params, float* m, float* v,
                 const float* grad, std::ptrdiff_t n) {
  require_supported(level, "adam_update");
  switch (level) {
    case SimdLevel::kScalar:
      adam_scalar(c, params, m, v, grad, 0, n);
      return;
#if UAVNAV_X86
    case SimdLevel::kSse2:
      adam_sse2(c, params, m, v, grad, n);
      return;
    case SimdLevel::kAvx:
      adam_avx(c, params, m, v, grad, n);
      return;
    case SimdLevel::kAvx512:
      adam_avx512(c, params, m, v, grad, n);
      return;
#endif
    default:
      break;
  }
}

void gemm(SimdLevel level, const GemmArgs& args) {
  require_supported(level, "gemm");
  if (args.m <= 0 || args.n <= 0) return;
  switch (level) {
    case SimdLevel::kScalar:
      gemm_scalar(args, 0);
      return;
#if UAVNAV_X86
    case SimdLevel::kSse2:
      gemm_sse2(args);
      return;
    case SimdLevel::kAvx:
      gemm_avx(args);
      return;
    case SimdLevel::kAvx512:
      gemm_avx512(args);
      return;
#endif
    default:
      break;
  }
}

}  // namespace uavnav::rl::detail
