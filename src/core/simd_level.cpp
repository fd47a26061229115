// The CPU's instruction-set levels and the UAVNAV_SIMD override (simd_level.hpp).
#include "uavnav/core/simd_level.hpp"

#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "uavnav/core/error.hpp"

namespace uavnav {

namespace {

std::vector<SimdLevel> detect_levels() {
  std::vector<SimdLevel> levels{SimdLevel::kScalar};
#if defined(__x86_64__)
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

bool supported_level(SimdLevel level) {
  for (const SimdLevel l : levels()) {
    if (l == level) return true;
  }
  return false;
}

std::string level_list() {
  std::string list;
  for (const SimdLevel l : levels())
    list += std::string(list.empty() ? "" : ", ") + simd_level_name(l);
  return list;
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

SimdLevel simd_level_from(const char* value) {
  if (value == nullptr || *value == '\0') return best_simd_level();
  const std::string_view name(value);
  for (const SimdLevel l :
       {SimdLevel::kScalar, SimdLevel::kSse2, SimdLevel::kAvx, SimdLevel::kAvx512}) {
    if (name != simd_level_name(l)) continue;
    if (!supported_level(l)) {
      throw ConfigError("UAVNAV_SIMD = '" + std::string(name) +
                        "': this CPU cannot run it; allowed here: " + level_list());
    }
    return l;
  }
  std::string shown(name.substr(0, 40));
  for (char& ch : shown)
    if (ch < 0x20 || ch > 0x7e) ch = '?';
  throw ConfigError(
      "UAVNAV_SIMD = '" + shown +
      "': unknown level; allowed: scalar, sse2, avx, avx512f (this CPU: " + level_list() + ")");
}

SimdLevel selected_simd_level() {
  static const SimdLevel selected = simd_level_from(std::getenv("UAVNAV_SIMD"));
  return selected;
}

bool simd_level_supported(SimdLevel level) { return supported_level(level); }

}  // namespace uavnav
