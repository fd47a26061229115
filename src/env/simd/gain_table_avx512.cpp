// fill_gains with AVX-512F: eight devices at once, the table nodes by gather, the tail by a lane
// mask. Lane by lane the operations of interpolate_gain in its order (this file is compiled
// with -mavx512f -ffp-contract=off: no FMA). The maskz forms also keep GCC 12's intrinsics free
// of a maybe-uninitialized false positive. Called only on a CPU with AVX-512F, which implies
// AVX2 (used for the eight int32 node indices).
#if defined(__x86_64__)
#include <immintrin.h>

#include "env/simd/gain_table.hpp"

namespace uavnav::env::simd {

bool fill_gains_avx512(const GainTable& table, double px, double py, const double* x,
                       const double* y, int n, double* out, std::size_t out_stride) {
  const __m512d vpx = _mm512_set1_pd(px), vpy = _mm512_set1_pd(py);
  const __m512d inv_step = _mm512_set1_pd(1.0 / kGainStepM);
  const __m512d size = _mm512_set1_pd(static_cast<double>(table.size));
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
  const __m512d two = _mm512_set1_pd(2.0), half = _mm512_set1_pd(0.5);
  const __m512d sixth = _mm512_set1_pd(1.0 / 6.0), minus_one = _mm512_set1_pd(-1.0);
  const __m256i last_node = _mm256_set1_epi32(table.size - 4);  // b + 3 < size
  const __m256i izero = _mm256_setzero_si256(), ione = _mm256_set1_epi32(1);
  for (int i = 0; i < n; i += 8) {
    const auto m = static_cast<__mmask8>(n - i >= 8 ? 0xFFu : (1u << (n - i)) - 1u);
    const __m512d dx = _mm512_sub_pd(_mm512_maskz_loadu_pd(m, x + i), vpx);
    const __m512d dy = _mm512_sub_pd(_mm512_maskz_loadu_pd(m, y + i), vpy);
    const __m512d ground =
        _mm512_maskz_sqrt_pd(m, _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)));
    const __m512d xs = _mm512_mul_pd(ground, inv_step);
    const __mmask8 inside =
        _mm512_cmp_pd_mask(xs, size, _CMP_LT_OQ) & _mm512_cmp_pd_mask(ground, zero, _CMP_GE_OQ);
    if ((inside & m) != m) return false;
    const __m256i k = _mm512_maskz_cvttpd_epi32(m, xs);
    const __m512d kd = _mm512_maskz_cvtepi32_pd(m, k);
    // b = k - 1; at the origin (k = 0) b = 0 and t - 1.
    const __mmask8 origin = _mm512_cmp_pd_mask(kd, one, _CMP_LT_OQ);
    const __m512d t = _mm512_mask_sub_pd(_mm512_sub_pd(xs, kd), origin, _mm512_sub_pd(xs, kd), one);
    const __m256i b = _mm256_max_epi32(_mm256_sub_epi32(k, ione), izero);
    const int beyond = _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(b, last_node)));
    if ((beyond & m) != 0) return false;
    const __m512d tm1 = _mm512_sub_pd(t, one), tm2 = _mm512_sub_pd(t, two);
    const __m512d tp1 = _mm512_add_pd(t, one);
    // -(a) is a * -1 exactly.
    const __m512d w0 =
        _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(t, tm1), tm2), minus_one), sixth);
    const __m512d w1 = _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(tp1, tm1), tm2), half);
    const __m512d w2 =
        _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(tp1, t), tm2), minus_one), half);
    const __m512d w3 = _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(tp1, t), tm1), sixth);
    for (int u = 0; u < table.num_uavs; ++u) {
      const double* row = table.nodes + static_cast<std::size_t>(u) * table.size;
      const __m512d g0 = _mm512_mask_i32gather_pd(zero, m, b, row, 8);
      const __m512d g1 = _mm512_mask_i32gather_pd(zero, m, b, row + 1, 8);
      const __m512d g2 = _mm512_mask_i32gather_pd(zero, m, b, row + 2, 8);
      const __m512d g3 = _mm512_mask_i32gather_pd(zero, m, b, row + 3, 8);
      __m512d r = _mm512_add_pd(_mm512_mul_pd(w0, g0), _mm512_mul_pd(w1, g1));
      r = _mm512_add_pd(r, _mm512_mul_pd(w2, g2));
      r = _mm512_add_pd(r, _mm512_mul_pd(w3, g3));
      _mm512_mask_storeu_pd(out + u * out_stride + i, m, r);
    }
  }
  return true;
}

}  // namespace uavnav::env::simd
#endif  // __x86_64__
