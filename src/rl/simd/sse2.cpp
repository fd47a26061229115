// SSE2, the x86-64 baseline: 4 lanes, no masked loads (the last m % 4 rows go scalar).
#if defined(__x86_64__)
#include <immintrin.h>

#include "rl/simd/kernels.hpp"

namespace uavnav::rl::detail::simd {
namespace {

struct Sse2 {
  using V = __m128;
  struct Mask {};
  static constexpr Index kLanes = 4;
  static constexpr bool kMasked = false;
  static constexpr int kRowsOne = 2;
  static constexpr int kRowsBatch = 2;
  static V set1(float x) { return _mm_set1_ps(x); }
  static V zero() { return _mm_setzero_ps(); }
  static V load(const float* p) { return _mm_loadu_ps(p); }
  static void store(float* p, V x) { _mm_storeu_ps(p, x); }
  static V add(V a, V b) { return _mm_add_ps(a, b); }
  static V sub(V a, V b) { return _mm_sub_ps(a, b); }
  static V mul(V a, V b) { return _mm_mul_ps(a, b); }
  static V div(V a, V b) { return _mm_div_ps(a, b); }
  static V sqrt(V a) { return _mm_sqrt_ps(a); }
  static Mask all_lanes() { return {}; }
  static V load_masked(const float* p, Mask) { return _mm_loadu_ps(p); }
  static void store_masked(float* p, Mask, V x) { _mm_storeu_ps(p, x); }
};

constexpr SimdKernels kSse2 = kernels_of<Sse2>();

}  // namespace

const SimdKernels& sse2_kernels() { return kSse2; }

}  // namespace uavnav::rl::detail::simd
#endif
