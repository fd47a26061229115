// Trial counts of the randomised and exhaustive tests. The sanitizer build (CI's second pass)
// runs the same code at -O0 with every access checked, several times slower, so it runs the
// first quarter of each fixed-seed sequence; the release build runs every trial. The
// thresholds on what the trials saw scale with the count.
#pragma once

#include <algorithm>

namespace uavnav::test_support {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr int kTrialDivisor = 4;
#else
inline constexpr int kTrialDivisor = 1;
#endif

// n trials in the release build, n / 4 (at least 1) under the sanitizers.
constexpr int trials(int n) { return std::max(1, n / kTrialDivisor); }

}  // namespace uavnav::test_support
