// Helpers of the table-driven reference tests (tests/channel, tests/energy).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace uavnav::testing {

// Relative tolerance of the reference tables (tests/reference/physics_reference.py agrees
// with the code to about 1e-14; this leaves room for other libm versions).
inline constexpr double kRelTol = 1e-12;
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// Within kRelTol of `expected`, relatively; zeros are compared exactly.
inline void ExpectRel(double actual, double expected, const std::string& what) {
  if (expected == 0.0) {
    EXPECT_EQ(actual, 0.0) << what;
  } else {
    EXPECT_NEAR(actual, expected, kRelTol * std::fabs(expected)) << what;
  }
}

// Message of the std::invalid_argument that fn throws, or "" when it does not throw.
template <typename Fn>
std::string InvalidArgumentMessage(Fn fn) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace uavnav::testing
