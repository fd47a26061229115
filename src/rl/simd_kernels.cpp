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

// ---- dense_forward: the reference scalar loop, then the vector versions. Those keep 8
// vectors of rows in flight per pass over the columns, so that 8 independent sums hide the
// add latency; AVX and AVX-512 mask the vectors past the last row (masked loads do not touch
// memory in masked lanes), SSE2 leaves the last rows to dense_tail. max(0, y) with the zero
// first is std::max(y, 0), i.e. y < 0 ? 0 : y: maxps returns its second operand unless the
// first is larger.

float dense_output(float sum, float bias, bool relu) {
  const float out = sum + bias;
  return relu && out < 0.0f ? 0.0f : out;
}

// Eigen 3.4's column-major GEMV sums the columns in blocks (GeneralMatrixVector.h), each
// block's sum added to the result: y = 0; per block, y = (sum over the block) + y. We keep
// its blocking so that a state's Q-values are the bits Eigen's product gives.
Index column_block(Index rows, Index cols) {
  if (cols < 128) return cols > 0 ? cols : 1;
  return rows * static_cast<Index>(sizeof(float)) < 32000 ? 16 : 4;
}

void dense_scalar(const float* w, const float* b, const float* x, float* y, Index rows, Index cols,
                  bool relu) {
  const Index block = column_block(rows, cols);
  for (Index i = 0; i < rows; ++i) {
    float sum = 0.0f;
    for (Index j0 = 0; j0 < cols; j0 += block) {
      float acc = 0.0f;
      for (Index j = j0; j < std::min(j0 + block, cols); ++j) acc = acc + w[i + j * rows] * x[j];
      sum = acc + sum;
    }
    y[i] = dense_output(sum, b[i], relu);
  }
}

#if UAVNAV_X86
constexpr int kVectors = 8;  // accumulators in flight

// Rows [begin, rows), fewer than kVectors * 4: columns outermost, one sum per row.
void dense_tail(const float* w, const float* b, const float* x, float* y, Index begin, Index rows,
                Index cols, bool relu) {
  float sum[kVectors * 4] = {};
  float acc[kVectors * 4];
  const Index count = rows - begin;
  const Index block = column_block(rows, cols);
  for (Index j0 = 0; j0 < cols; j0 += block) {
    for (Index r = 0; r < count; ++r) acc[r] = 0.0f;
    for (Index j = j0; j < std::min(j0 + block, cols); ++j) {
      const float* col = w + j * rows + begin;
      for (Index r = 0; r < count; ++r) acc[r] = acc[r] + col[r] * x[j];
    }
    for (Index r = 0; r < count; ++r) sum[r] = acc[r] + sum[r];
  }
  for (Index r = 0; r < count; ++r) y[begin + r] = dense_output(sum[r], b[begin + r], relu);
}

void dense_sse2(const float* w, const float* b, const float* x, float* y, Index rows, Index cols,
                bool relu) {
  constexpr Index kLanes = 4;
  const Index block = column_block(rows, cols);
  Index i = 0;
  for (; i + kVectors * kLanes <= rows; i += kVectors * kLanes) {
    __m128 sum[kVectors], acc[kVectors];
    for (int r = 0; r < kVectors; ++r) sum[r] = _mm_setzero_ps();
    for (Index j0 = 0; j0 < cols; j0 += block) {
      for (int r = 0; r < kVectors; ++r) acc[r] = _mm_setzero_ps();
      for (Index j = j0; j < std::min(j0 + block, cols); ++j) {
        const __m128 xj = _mm_set1_ps(x[j]);
        const float* col = w + j * rows + i;
        for (int r = 0; r < kVectors; ++r) {
          acc[r] = _mm_add_ps(acc[r], _mm_mul_ps(_mm_loadu_ps(col + r * kLanes), xj));
        }
      }
      for (int r = 0; r < kVectors; ++r) sum[r] = _mm_add_ps(acc[r], sum[r]);
    }
    for (int r = 0; r < kVectors; ++r) {
      __m128 out = _mm_add_ps(sum[r], _mm_loadu_ps(b + i + r * kLanes));
      if (relu) out = _mm_max_ps(_mm_setzero_ps(), out);
      _mm_storeu_ps(y + i + r * kLanes, out);
    }
  }
  dense_tail(w, b, x, y, i, rows, cols, relu);
}

__attribute__((target("avx"))) void dense_avx(const float* w, const float* b, const float* x,
                                              float* y, Index rows, Index cols, bool relu) {
  constexpr Index kLanes = 8;
  const Index block = column_block(rows, cols);
  // Loading 8 entries from kMaskTable + 8 - k gives k leading all-ones lanes (AVX has no
  // integer compare to build them).
  static const std::int32_t kMaskTable[16] = {-1, -1, -1, -1, -1, -1, -1, -1,
                                              0,  0,  0,  0,  0,  0,  0,  0};
  for (Index i = 0; i < rows; i += kVectors * kLanes) {
    __m256i mask[kVectors];
    Index offset[kVectors];  // of vector r from row i; 0 where no lane is active
    for (int r = 0; r < kVectors; ++r) {
      const Index left = rows - i - r * kLanes;
      const int active = static_cast<int>(left < 0 ? 0 : left > kLanes ? kLanes : left);
      mask[r] = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(kMaskTable + 8 - active));
      offset[r] = active > 0 ? r * kLanes : 0;
    }
    __m256 sum[kVectors], acc[kVectors];
    for (int r = 0; r < kVectors; ++r) sum[r] = _mm256_setzero_ps();
    for (Index j0 = 0; j0 < cols; j0 += block) {
      for (int r = 0; r < kVectors; ++r) acc[r] = _mm256_setzero_ps();
      for (Index j = j0; j < std::min(j0 + block, cols); ++j) {
        const __m256 xj = _mm256_set1_ps(x[j]);
        const float* col = w + j * rows + i;
        for (int r = 0; r < kVectors; ++r) {
          acc[r] = _mm256_add_ps(acc[r],
                                 _mm256_mul_ps(_mm256_maskload_ps(col + offset[r], mask[r]), xj));
        }
      }
      for (int r = 0; r < kVectors; ++r) sum[r] = _mm256_add_ps(acc[r], sum[r]);
    }
    for (int r = 0; r < kVectors; ++r) {
      __m256 out = _mm256_add_ps(sum[r], _mm256_maskload_ps(b + i + offset[r], mask[r]));
      if (relu) out = _mm256_max_ps(_mm256_setzero_ps(), out);
      _mm256_maskstore_ps(y + i + offset[r], mask[r], out);
    }
  }
}

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // _mm512_max_ps, as above
__attribute__((target("avx512f"))) void dense_avx512(const float* w, const float* b, const float* x,
                                                     float* y, Index rows, Index cols, bool relu) {
  constexpr Index kLanes = 16;
  const Index block = column_block(rows, cols);
  for (Index i = 0; i < rows; i += kVectors * kLanes) {
    __mmask16 mask[kVectors];
    Index offset[kVectors];
    for (int r = 0; r < kVectors; ++r) {
      const Index left = rows - i - r * kLanes;
      const int active = static_cast<int>(left < 0 ? 0 : left > kLanes ? kLanes : left);
      mask[r] = static_cast<__mmask16>((1u << active) - 1u);
      offset[r] = active > 0 ? r * kLanes : 0;
    }
    __m512 sum[kVectors], acc[kVectors];
    for (int r = 0; r < kVectors; ++r) sum[r] = _mm512_setzero_ps();
    for (Index j0 = 0; j0 < cols; j0 += block) {
      for (int r = 0; r < kVectors; ++r) acc[r] = _mm512_setzero_ps();
      for (Index j = j0; j < std::min(j0 + block, cols); ++j) {
        const __m512 xj = _mm512_set1_ps(x[j]);
        const float* col = w + j * rows + i;
        for (int r = 0; r < kVectors; ++r) {
          acc[r] = _mm512_add_ps(
              acc[r], _mm512_mul_ps(_mm512_maskz_loadu_ps(mask[r], col + offset[r]), xj));
        }
      }
      for (int r = 0; r < kVectors; ++r) sum[r] = _mm512_add_ps(acc[r], sum[r]);
    }
    for (int r = 0; r < kVectors; ++r) {
      __m512 out = _mm512_add_ps(sum[r], _mm512_maskz_loadu_ps(mask[r], b + i + offset[r]));
      if (relu) out = _mm512_max_ps(_mm512_setzero_ps(), out);
      _mm512_mask_storeu_ps(y + i + offset[r], mask[r], out);
    }
  }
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

void dense_forward(SimdLevel level, const float* w, const float* b, const float* x, float* y,
                   std::ptrdiff_t rows, std::ptrdiff_t cols, bool relu) {
  require_supported(level, "dense_forward");
  switch (level) {
    case SimdLevel::kScalar:
      dense_scalar(w, b, x, y, rows, cols, relu);
      return;
#if UAVNAV_X86
    case SimdLevel::kSse2:
      dense_sse2(w, b, x, y, rows, cols, relu);
      return;
    case SimdLevel::kAvx:
      dense_avx(w, b, x, y, rows, cols, relu);
      return;
    case SimdLevel::kAvx512:
      dense_avx512(w, b, x, y, rows, cols, relu);
      return;
#endif
    default:
      break;
  }
}

}  // namespace uavnav::rl::detail
