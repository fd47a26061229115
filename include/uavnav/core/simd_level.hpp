// Which instruction-set level the vector kernels run at (rl's DQN update kernels, env's gain
// table). Every level gives the same bits; the level only changes how many independent
// elements are computed at once. The environment variable UAVNAV_SIMD (scalar, sse2, avx,
// avx512f) narrows the level, for debugging and for checking the bits on one machine.
#pragma once

#include <span>

namespace uavnav {

enum class SimdLevel { kScalar, kSse2, kAvx, kAvx512 };

// The widest level this CPU and build can run; computed once.
SimdLevel best_simd_level();
// The level the library runs: UAVNAV_SIMD when it is set, else best_simd_level(); read once.
// An unknown name, or a level this CPU cannot run, throws ConfigError naming UAVNAV_SIMD.
SimdLevel selected_simd_level();
// The parse behind selected_simd_level, for its tests: `value` is UAVNAV_SIMD's text (null:
// unset).
SimdLevel simd_level_from(const char* value);
// Levels this CPU and build can run, narrowest first (always starts with kScalar).
std::span<const SimdLevel> supported_simd_levels();
bool simd_level_supported(SimdLevel level);
const char* simd_level_name(SimdLevel level);

}  // namespace uavnav
