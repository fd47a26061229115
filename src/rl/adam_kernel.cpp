#include "uavnav/rl/adam_kernel.hpp"

#include <cmath>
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
__attribute__((target("avx512f"))) void adam_avx512(const AdamCoefficients& c, float* p,
                                                     float* m, float* v, const float* g,
                                                     Index n) {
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

void adam_update(SimdLevel level, const AdamCoefficients& c, float* params, float* m, float* v,
                 const float* grad, std::ptrdiff_t n) {
  bool supported = false;
  for (const SimdLevel l : levels()) supported = supported || l == level;
  if (!supported) {
    throw std::invalid_argument(std::string("adam_update: this CPU cannot run SIMD level '") +
                                simd_level_name(level) + "'");
  }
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

}  // namespace uavnav::rl::detail
