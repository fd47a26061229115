// Argument checks of the physics functions: a std::invalid_argument naming the parameter,
// its value and what is allowed ("height_m = -1: must be finite and >= 0").
#pragma once

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace uavnav {

[[noreturn]] inline void fail_argument(const char* name, double value, const char* allowed) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s = %.17g: must be %s", name, value, allowed);
  throw std::invalid_argument(buf);
}

inline void require_nonneg(const char* name, double value) {
  if (!std::isfinite(value) || value < 0.0) fail_argument(name, value, "finite and >= 0");
}

inline void require_positive(const char* name, double value) {
  if (!std::isfinite(value) || value <= 0.0) fail_argument(name, value, "finite and > 0");
}

inline void require_finite(const char* name, double value) {
  if (!std::isfinite(value)) fail_argument(name, value, "finite");
}

}  // namespace uavnav
