// Table-driven reference cases (ns-3 style) for fixed-wing propulsion, eqs. (9)-(11) with
// Zeng & Zhang's model as docs/model.md fixes it. Expected values come from
// tests/reference/physics_reference.py (50-digit mpmath, written from docs/model.md, not from the
// C++ code); regenerate with
//   python3 tests/reference/physics_reference.py
// and paste the rows. Tolerance: relative 1e-12 (reference and code agree to about 1e-14
// here, so this leaves room for other libm versions); zeros are compared exactly.
#include "uavnav/energy/propulsion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "support/reference.hpp"
#include "uavnav/core/config.hpp"

namespace uavnav::energy {
namespace {

using uavnav::testing::ExpectRel;
using uavnav::testing::InvalidArgumentMessage;
using uavnav::testing::kInf;
using uavnav::testing::kNaN;
using uavnav::testing::kRelTol;

// (k2 / (3 k1))^(1/4) for the defaults, from the reference script.
constexpr double kLoiter = 29.999400029998200;

struct PowerCase {
  double speed_mps, accel_mps2, power_w;
};
const PowerCase kPower[] = {
    {10, 0, 225.92600000000000},
    {30, 0, 100.00200000000000},
    {58.333333333333336, 4.7222222222222223, 231.33398334633499},
    {100, 5, 954.35693461057893},
    {1, 0, 2250.0009260000000},     // slow flight is expensive: k2 / v dominates
    {30, -3, 107.03032153269471},   // deceleration costs like acceleration (a^2)
    {75, 9.8, 450.65625000000000},  // a = g doubles the induced term
};

TEST(Propulsion, PowerTable) {
  const PropulsionConfig prop;
  for (const auto& c : kPower) {
    ExpectRel(fixed_wing_power_w(c.speed_mps, c.accel_mps2, prop), c.power_w,
              "v=" + std::to_string(c.speed_mps) + " a=" + std::to_string(c.accel_mps2));
  }
}

TEST(Propulsion, MinPowerSpeedIsAbout30MpsAt100W) {
  const PropulsionConfig prop;
  const double v_mps = min_power_speed_mps(prop);
  ExpectRel(v_mps, kLoiter, "v_min");
  ExpectRel(fixed_wing_power_w(v_mps, 0.0, prop), 100.00199994000280, "P(v_min)");
  // It is a minimum: 1% either side costs more.
  EXPECT_GT(fixed_wing_power_w(0.99 * v_mps, 0.0, prop), fixed_wing_power_w(v_mps, 0.0, prop));
  EXPECT_GT(fixed_wing_power_w(1.01 * v_mps, 0.0, prop), fixed_wing_power_w(v_mps, 0.0, prop));
}

struct FlyCase {
  double link_length_m, previous_speed_mps, slot_s, speed_mps, accel_mps2, power_w, energy_j;
};
const FlyCase kFlySlot[] = {
    {0, kLoiter, 6, 29.999400029998200, 0.0, 100.00199994000280, 600.01199964001680},  // loiter
    // docs/model.md: 350 / 450 / 600 m links cost about 1.4 / 2.6 / 5.7 kJ from loitering.
    {350, kLoiter, 6, 58.333333333333333, 4.7223222172225222, 231.33436263762803,
     1388.0061758257682},
    {450, kLoiter, 6, 75.000000000000000, 5.0000000000000000, 428.46549614743857,
     2570.7929768846314},  // acceleration capped at 5 m/s^2
    {600, kLoiter, 6, 100.00000000000000, 5.0000000000000000, 954.35693461057893,
     5726.1416076634736},  // at v_max
    {0, 100, 6, 29.999400029998200, 5.0000000000000000, 119.52550575919327,
     717.15303455515960},  // slowing down to loiter
    {300, 50, 6, 50.000000000000000, 0.0, 160.75000000000000, 964.50000000000000},
    {350, 0, 6, 58.333333333333333, 5.0000000000000000, 232.41860086681255, 1394.5116052008753},
    {100, 20, 2, 50.000000000000000, 5.0000000000000000, 172.46386922115785, 344.92773844231570},
};

TEST(Propulsion, FlySlotTable) {
  const PropulsionConfig prop;
  for (const auto& c : kFlySlot) {
    const std::string what =
        "L=" + std::to_string(c.link_length_m) + " v0=" + std::to_string(c.previous_speed_mps);
    const SlotFlight f = fly_slot(c.link_length_m, c.previous_speed_mps, c.slot_s, prop);
    ExpectRel(f.speed_mps, c.speed_mps, what + " speed");
    ExpectRel(f.accel_mps2, c.accel_mps2, what + " accel");
    ExpectRel(f.power_w, c.power_w, what + " power");
    ExpectRel(f.energy_j, c.energy_j, what + " energy");
  }
}

TEST(Propulsion, FlySlotUsesConfiguredLimits) {
  PropulsionConfig prop;
  prop.max_accel_mps2 = 1.0;
  EXPECT_DOUBLE_EQ(fly_slot(450.0, 0.0, 6.0, prop).accel_mps2, 1.0);
  prop.max_speed_mps = 50.0;
  EXPECT_NO_THROW(fly_slot(300.0, 50.0, 6.0, prop));
  EXPECT_THROW(fly_slot(301.0, 50.0, 6.0, prop), std::invalid_argument);
}

TEST(Propulsion, InvalidInputsThrowNamingTheParameter) {
  const PropulsionConfig prop;
  EXPECT_NE(InvalidArgumentMessage([&] { fixed_wing_power_w(0.0, 0.0, prop); }).find("speed_mps"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([&] { fixed_wing_power_w(-5.0, 0.0, prop); }).find("speed_mps"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([&] { fixed_wing_power_w(kNaN, 0.0, prop); }).find("speed_mps"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([&] { fixed_wing_power_w(kInf, 0.0, prop); }).find("speed_mps"),
            std::string::npos);
  EXPECT_NE(
      InvalidArgumentMessage([&] { fixed_wing_power_w(30.0, kNaN, prop); }).find("accel_mps2"),
      std::string::npos);
  // 601 m in 6 s is 100.17 m/s > v_max.
  EXPECT_NE(InvalidArgumentMessage([&] { fly_slot(601.0, 30.0, 6.0, prop); }).find("max_speed_mps"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([&] { fly_slot(-1.0, 30.0, 6.0, prop); }).find("link_length_m"),
            std::string::npos);
  EXPECT_NE(
      InvalidArgumentMessage([&] { fly_slot(100.0, kNaN, 6.0, prop); }).find("previous_speed_mps"),
      std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([&] { fly_slot(100.0, 30.0, 0.0, prop); }).find("slot_s"),
            std::string::npos);
}

}  // namespace
}  // namespace uavnav::energy
