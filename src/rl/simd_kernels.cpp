// The dispatch table of the DQN kernels (the levels: core/simd_level.hpp). The kernels
// themselves are in src/rl/simd/.
#include "uavnav/rl/simd_kernels.hpp"

#include <stdexcept>
#include <string>
#if defined(__x86_64__)
#include <xmmintrin.h>
#endif

#include "rl/simd/kernels.hpp"
#include "uavnav/core/error.hpp"

namespace uavnav::rl::detail {

const SimdKernels& simd_kernels(SimdLevel level) {
  if (!simd_level_supported(level)) {
    throw std::invalid_argument(std::string("simd_kernels: this CPU cannot run SIMD level '") +
                                simd_level_name(level) + "'");
  }
  switch (level) {
#if defined(__x86_64__)
    case SimdLevel::kSse2:
      return simd::sse2_kernels();
    case SimdLevel::kAvx:
      return simd::avx_kernels();
    case SimdLevel::kAvx512:
      return simd::avx512_kernels();
#endif
    default:
      return simd::scalar_kernels();
  }
}

const SimdKernels& selected_simd_kernels() {
  static const SimdKernels& kernels = simd_kernels(selected_simd_level());
  return kernels;
}

void adam_update(SimdLevel level, const AdamCoefficients& c, float* params, float* m, float* v,
                 const float* grad, std::ptrdiff_t n) {
  simd_kernels(level).adam(c, params, m, v, grad, n);
}

void gemm(SimdLevel level, const GemmArgs& args) { simd_kernels(level).gemm(args); }

#if defined(__x86_64__)
namespace {
constexpr unsigned kFlushToZero = 0x8000;       // MXCSR.FTZ
constexpr unsigned kDenormalsAreZero = 0x0040;  // MXCSR.DAZ (every x86-64 CPU has it)
}  // namespace

FlushDenormalsScope::FlushDenormalsScope() : saved_(_mm_getcsr()) {
  _mm_setcsr(saved_ | kFlushToZero | kDenormalsAreZero);
}
FlushDenormalsScope::~FlushDenormalsScope() { _mm_setcsr(saved_); }
#else
FlushDenormalsScope::FlushDenormalsScope() = default;
FlushDenormalsScope::~FlushDenormalsScope() = default;
#endif

}  // namespace uavnav::rl::detail
