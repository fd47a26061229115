// Unit conversions and physical constants (ns-3 style: units in every name).
#pragma once

#include <cmath>

namespace uavnav::channel {

inline constexpr double kSpeedOfLightMps = 299792458.0;
inline constexpr double kPi = 3.14159265358979323846;

inline double dbm_to_w(double power_dbm) { return std::pow(10.0, (power_dbm - 30.0) / 10.0); }
inline double w_to_dbm(double power_w) { return 10.0 * std::log10(power_w) + 30.0; }
inline double db_to_ratio(double gain_db) { return std::pow(10.0, gain_db / 10.0); }
inline double ratio_to_db(double ratio) { return 10.0 * std::log10(ratio); }

}  // namespace uavnav::channel
