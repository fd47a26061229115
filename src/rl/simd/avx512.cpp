// AVX-512F (this file is compiled with -mavx512f): 16 lanes, the last vector of a block masked.
#if defined(__x86_64__)
#include <immintrin.h>

#include "rl/simd/kernels.hpp"

// GCC 12's _mm512_sqrt_ps passes _mm512_undefined_ps() as its unused merge source, which
// -Wmaybe-uninitialized reports; the mask is all ones, so that value is never read.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

namespace uavnav::rl::detail::simd {
namespace {

struct Avx512 {
  using V = __m512;
  using Mask = __mmask16;
  static constexpr Index kLanes = 16;
  static constexpr bool kMasked = true;
  static constexpr int kRowsOne = 8;    // 32 vector registers
  static constexpr int kRowsBatch = 4;  // 4 x 4 accumulators
  static V set1(float x) { return _mm512_set1_ps(x); }
  static V zero() { return _mm512_setzero_ps(); }
  static V load(const float* p) { return _mm512_loadu_ps(p); }
  static void store(float* p, V x) { _mm512_storeu_ps(p, x); }
  static V add(V a, V b) { return _mm512_add_ps(a, b); }
  static V sub(V a, V b) { return _mm512_sub_ps(a, b); }
  static V mul(V a, V b) { return _mm512_mul_ps(a, b); }
  static V div(V a, V b) { return _mm512_div_ps(a, b); }
  static V sqrt(V a) { return _mm512_sqrt_ps(a); }
  static Mask first_lanes(int k) { return static_cast<Mask>((1u << k) - 1u); }
  static Mask all_lanes() { return 0xFFFF; }
  // Masked-off lanes touch no memory.
  static V load_masked(const float* p, Mask m) { return _mm512_maskz_loadu_ps(m, p); }
  static void store_masked(float* p, Mask m, V x) { _mm512_mask_storeu_ps(p, m, x); }
};

constexpr SimdKernels kAvx512 = kernels_of<Avx512>();

}  // namespace

const SimdKernels& avx512_kernels() { return kAvx512; }

}  // namespace uavnav::rl::detail::simd
#endif
