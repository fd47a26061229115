#include "uavnav/rl/simd_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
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
void adam_sse2(const AdamCoefficients& c, float* p, float* m, float* v, const float* g, Index n) {
  const __m128 b1 = _mm_set1_ps(c.beta1), c1 = _mm_set1_ps(c.one_minus_beta1);
  const __m128 b2 = _mm_set1_ps(c.beta2), c2 = _mm_set1_ps(c.one_minus_beta2);
  const __m128 step = _mm_set1_ps(c.step_size), bc = _mm_set1_ps(c.inv_sqrt_bias_correction2);
  const __m128 eps = _mm_set1_ps(c.eps);
  Index i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m128 g4 = _mm_loadu_ps(g + i);
    const __m128 m4 = _mm_add_ps(_mm_mul_ps(b1, _mm_loadu_ps(m + i)), _mm_mul_ps(c1, g4));
    const __m128 v4 =
        _mm_add_ps(_mm_mul_ps(b2, _mm_loadu_ps(v + i)), _mm_mul_ps(c2, _mm_mul_ps(g4, g4)));
    const __m128 denom = _mm_add_ps(_mm_mul_ps(_mm_sqrt_ps(v4), bc), eps);
    _mm_storeu_ps(m + i, m4);
    _mm_storeu_ps(v + i, v4);
    _mm_storeu_ps(p + i, _mm_sub_ps(_mm_loadu_ps(p + i), _mm_div_ps(_mm_mul_ps(step, m4), denom)));
  }
  adam_scalar(c, p, m, v, g, i, n);
}

__attribute__((target("avx"))) void adam_avx(const AdamCoefficients& c, float* p, float* m,
                                             float* v, const float* g, Index n) {
  const __m256 b1 = _mm256_set1_ps(c.beta1), c1 = _mm256_set1_ps(c.one_minus_beta1);
  const __m256 b2 = _mm256_set1_ps(c.beta2), c2 = _mm256_set1_ps(c.one_minus_beta2);
  const __m256 step = _mm256_set1_ps(c.step_size);
  const __m256 bc = _mm256_set1_ps(c.inv_sqrt_bias_correction2), eps = _mm256_set1_ps(c.eps);
  Index i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m256 g8 = _mm256_loadu_ps(g + i);
    const __m256 m8 =
        _mm256_add_ps(_mm256_mul_ps(b1, _mm256_loadu_ps(m + i)), _mm256_mul_ps(c1, g8));
    const __m256 v8 = _mm256_add_ps(_mm256_mul_ps(b2, _mm256_loadu_ps(v + i)),
                                    _mm256_mul_ps(c2, _mm256_mul_ps(g8, g8)));
    const __m256 denom = _mm256_add_ps(_mm256_mul_ps(_mm256_sqrt_ps(v8), bc), eps);
    _mm256_storeu_ps(m + i, m8);
    _mm256_storeu_ps(v + i, v8);
    _mm256_storeu_ps(p + i, _mm256_sub_ps(_mm256_loadu_ps(p + i),
                                          _mm256_div_ps(_mm256_mul_ps(step, m8), denom)));
  }
  adam_scalar(c, p, m, v, g, i, n);
}

// GCC 12's _mm512_sqrt_ps passes _mm512_undefined_ps() as its unused merge source, which
// -Wmaybe-uninitialized reports; the mask is all ones, so that value is never read.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
__attribute__((target("avx512f"))) void adam_avx512(const AdamCoefficients& c, float* p, float* m,
                                                    float* v, const float* g, Index n) {
  const __m512 b1 = _mm512_set1_ps(c.beta1), c1 = _mm512_set1_ps(c.one_minus_beta1);
  const __m512 b2 = _mm512_set1_ps(c.beta2), c2 = _mm512_set1_ps(c.one_minus_beta2);
  const __m512 step = _mm512_set1_ps(c.step_size);
  const __m512 bc = _mm512_set1_ps(c.inv_sqrt_bias_correction2), eps = _mm512_set1_ps(c.eps);
  Index i = 0;
  for (; i + 16 <= n; i += 16) {
    const __m512 g16 = _mm512_loadu_ps(g + i);
    const __m512 m16 =
        _mm512_add_ps(_mm512_mul_ps(b1, _mm512_loadu_ps(m + i)), _mm512_mul_ps(c1, g16));
    const __m512 v16 = _mm512_add_ps(_mm512_mul_ps(b2, _mm512_loadu_ps(v + i)),
                                     _mm512_mul_ps(c2, _mm512_mul_ps(g16, g16)));
    const __m512 denom = _mm512_add_ps(_mm512_mul_ps(_mm512_sqrt_ps(v16), bc), eps);
    _mm512_storeu_ps(m + i, m16);
    _mm512_storeu_ps(v + i, v16);
    _mm512_storeu_ps(p + i, _mm512_sub_ps(_mm512_loadu_ps(p + i),
                                          _mm512_div_ps(_mm512_mul_ps(step, m16), denom)));
  }
  adam_scalar(c, p, m, v, g, i, n);
}
#pragma GCC diagnostic pop
#endif

// ---- gemm: C = A B with one sum per element, kk ascending from 0 (gemm_scalar is the
// reference). The vector versions compute R vectors of rows by 4 columns of C at a time
// (R * 4 accumulators in registers), reusing each loaded vector of A for 4 columns; AVX and
// AVX-512 mask the vectors past row m (masked lanes touch no memory), SSE2 leaves the last
// m % 4 rows to the scalar loop.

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
// One block: rows at a + off[r] (R vectors, lanes masked by Mask), columns j..j+C-1.
#define UAVNAV_GEMM_MICRO(NAME, TARGET, V, MASK, ZERO, LOAD, SET1, ADD, MUL, STORE)            \
  template <int R, int C>                                                                      \
  TARGET inline __attribute__((always_inline)) void NAME(const GemmArgs& g, Index j,           \
                                                         const MASK* mask, const Index* off) { \
    V acc[R][C];                                                                               \
    for (int r = 0; r < R; ++r)                                                                \
      for (int q = 0; q < C; ++q) acc[r][q] = ZERO();                                          \
    const float* b = g.b + j * g.b_col_stride;                                                 \
    for (Index kk = 0; kk < g.k; ++kk) {                                                       \
      V av[R];                                                                                 \
      for (int r = 0; r < R; ++r) av[r] = LOAD(g.a + kk * g.lda + off[r], mask[r]);            \
      for (int q = 0; q < C; ++q) {                                                            \
        const V bv = SET1(b[kk * g.b_row_stride + q * g.b_col_stride]);                        \
        for (int r = 0; r < R; ++r) acc[r][q] = ADD(acc[r][q], MUL(av[r], bv));                \
      }                                                                                        \
    }                                                                                          \
    for (int q = 0; q < C; ++q)                                                                \
      for (int r = 0; r < R; ++r) STORE(g.c + (j + q) * g.ldc + off[r], mask[r], acc[r][q]);   \
  }

struct NoMask {};
#define UAVNAV_SSE2_LOAD(p, m) _mm_loadu_ps(p)
#define UAVNAV_SSE2_STORE(p, m, v) _mm_storeu_ps(p, v)
#define UAVNAV_AVX_LOAD(p, m) _mm256_maskload_ps(p, m)
#define UAVNAV_AVX_STORE(p, m, v) _mm256_maskstore_ps(p, m, v)
#define UAVNAV_AVX512_LOAD(p, m) _mm512_maskz_loadu_ps(m, p)
#define UAVNAV_AVX512_STORE(p, m, v) _mm512_mask_storeu_ps(p, m, v)
#define UAVNAV_NO_TARGET
UAVNAV_GEMM_MICRO(micro_sse2, UAVNAV_NO_TARGET, __m128, NoMask, _mm_setzero_ps, UAVNAV_SSE2_LOAD,
                  _mm_set1_ps, _mm_add_ps, _mm_mul_ps, UAVNAV_SSE2_STORE)
UAVNAV_GEMM_MICRO(micro_avx, __attribute__((target("avx"))), __m256, __m256i, _mm256_setzero_ps,
                  UAVNAV_AVX_LOAD, _mm256_set1_ps, _mm256_add_ps, _mm256_mul_ps, UAVNAV_AVX_STORE)
UAVNAV_GEMM_MICRO(micro_avx512, __attribute__((target("avx512f"))), __m512, __mmask16,
                  _mm512_setzero_ps, UAVNAV_AVX512_LOAD, _mm512_set1_ps, _mm512_add_ps,
                  _mm512_mul_ps, UAVNAV_AVX512_STORE)

// Column blocks of 4, then single columns, for one block of rows.
#define UAVNAV_GEMM_COLUMNS(MICRO, R)                        \
  Index j = 0;                                               \
  for (; j + 4 <= g.n; j += 4) MICRO<R, 4>(g, j, mask, off); \
  for (; j < g.n; ++j) MICRO<R, 1>(g, j, mask, off);

void gemm_sse2(const GemmArgs& g) {
  constexpr int kR = 2;  // 8 accumulators of the 16 xmm registers
  constexpr Index kLanes = 4;
  const NoMask mask[kR] = {};
  Index i0 = 0;
  for (; i0 + kR * kLanes <= g.m; i0 += kR * kLanes) {
    const Index off[kR] = {i0, i0 + kLanes};
    UAVNAV_GEMM_COLUMNS(micro_sse2, kR)
  }
  for (; i0 + kLanes <= g.m; i0 += kLanes) {
    const Index off[1] = {i0};
    UAVNAV_GEMM_COLUMNS(micro_sse2, 1)
  }
  gemm_scalar(g, i0);
}

// One state (n = 1) has no columns to reuse a vector of A for, so it takes more rows at once.
template <int kR>
__attribute__((target("avx"))) void gemm_avx_rows(const GemmArgs& g) {
  constexpr Index kLanes = 8;
  // 8 entries from kMaskTable + 8 - k: k leading all-ones lanes (AVX has no integer compare).
  static const std::int32_t kMaskTable[16] = {-1, -1, -1, -1, -1, -1, -1, -1,
                                              0,  0,  0,  0,  0,  0,  0,  0};
  for (Index i0 = 0; i0 < g.m; i0 += kR * kLanes) {
    __m256i mask[kR];
    Index off[kR];  // where vector r starts; i0 where no lane is active (nothing is read)
    for (int r = 0; r < kR; ++r) {
      const Index left = g.m - i0 - r * kLanes;
      const int active = static_cast<int>(left < 0 ? 0 : left > kLanes ? kLanes : left);
      mask[r] = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(kMaskTable + 8 - active));
      off[r] = active > 0 ? i0 + r * kLanes : i0;
    }
    UAVNAV_GEMM_COLUMNS(micro_avx, kR)
  }
}

__attribute__((target("avx"))) void gemm_avx(const GemmArgs& g) {
  // 2 x 4 or 4 x 1 accumulators of the 16 ymm registers.
  if (g.n == 1) {
    gemm_avx_rows<4>(g);
  } else {
    gemm_avx_rows<2>(g);
  }
}

template <int kR>
__attribute__((target("avx512f"))) void gemm_avx512_rows(const GemmArgs& g) {
  constexpr Index kLanes = 16;
  for (Index i0 = 0; i0 < g.m; i0 += kR * kLanes) {
    __mmask16 mask[kR];
    Index off[kR];
    for (int r = 0; r < kR; ++r) {
      const Index left = g.m - i0 - r * kLanes;
      const int active = static_cast<int>(left < 0 ? 0 : left > kLanes ? kLanes : left);
      mask[r] = static_cast<__mmask16>((1u << active) - 1u);
      off[r] = active > 0 ? i0 + r * kLanes : i0;
    }
    UAVNAV_GEMM_COLUMNS(micro_avx512, kR)
  }
}

__attribute__((target("avx512f"))) void gemm_avx512(const GemmArgs& g) {
  // 4 x 4 or 8 x 1 accumulators of the 32 zmm registers.
  if (g.n == 1) {
    gemm_avx512_rows<8>(g);
  } else {
    gemm_avx512_rows<4>(g);
  }
}
#undef UAVNAV_GEMM_COLUMNS
#undef UAVNAV_GEMM_MICRO
#undef UAVNAV_SSE2_LOAD
#undef UAVNAV_SSE2_STORE
#undef UAVNAV_AVX_LOAD
#undef UAVNAV_AVX_STORE
#undef UAVNAV_AVX512_LOAD
#undef UAVNAV_AVX512_STORE
#undef UAVNAV_NO_TARGET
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
