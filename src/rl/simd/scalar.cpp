// The scalar kernels: the reference every vector version must match bit for bit.
#include "rl/simd/kernels.hpp"

namespace uavnav::rl::detail::simd {
namespace {

struct Scalar {};

void adam_scalar(const AdamCoefficients& c, float* p, float* m, float* v, const float* g, Index n) {
  adam_elements<Scalar>(c, p, m, v, g, 0, n);
}

void gemm_scalar(const GemmArgs& g) { gemm_rows_scalar<Scalar>(g, 0); }

constexpr SimdKernels kScalar{&adam_scalar, &gemm_scalar};

}  // namespace

const SimdKernels& scalar_kernels() { return kScalar; }

}  // namespace uavnav::rl::detail::simd
