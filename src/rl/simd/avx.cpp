// AVX (this file is compiled with -mavx): 8 lanes, the last vector of a block masked.
#if defined(__x86_64__)
#include <immintrin.h>

#include <cstdint>

#include "rl/simd/kernels.hpp"

namespace uavnav::rl::detail::simd {
namespace {

// 8 entries from kMaskTable + 8 - k: k leading all-ones lanes (AVX has no integer compare).
alignas(32) constexpr std::int32_t kMaskTable[16] = {-1, -1, -1, -1, -1, -1, -1, -1,
                                                     0,  0,  0,  0,  0,  0,  0,  0};

struct Avx {
  using V = __m256;
  using Mask = __m256i;
  static constexpr Index kLanes = 8;
  static constexpr bool kMasked = true;
  static constexpr int kRowsOne = 8;    // 16 vector registers: 8 accumulators + 8 of A
  static constexpr int kRowsBatch = 2;  // 2 x 4 accumulators
  static V set1(float x) { return _mm256_set1_ps(x); }
  static V zero() { return _mm256_setzero_ps(); }
  static V load(const float* p) { return _mm256_loadu_ps(p); }
  static void store(float* p, V x) { _mm256_storeu_ps(p, x); }
  static V add(V a, V b) { return _mm256_add_ps(a, b); }
  static V sub(V a, V b) { return _mm256_sub_ps(a, b); }
  static V mul(V a, V b) { return _mm256_mul_ps(a, b); }
  static V div(V a, V b) { return _mm256_div_ps(a, b); }
  static V sqrt(V a) { return _mm256_sqrt_ps(a); }
  static Mask first_lanes(int k) {
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(kMaskTable + 8 - k));
  }
  static Mask all_lanes() { return first_lanes(8); }
  // Masked-off lanes touch no memory.
  static V load_masked(const float* p, Mask m) { return _mm256_maskload_ps(p, m); }
  static void store_masked(float* p, Mask m, V x) { _mm256_maskstore_ps(p, m, x); }
};

constexpr SimdKernels kAvx = kernels_of<Avx>();

}  // namespace

const SimdKernels& avx_kernels() { return kAvx; }

}  // namespace uavnav::rl::detail::simd
#endif
