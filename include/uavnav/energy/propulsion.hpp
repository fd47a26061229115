// Fixed-wing propulsion energy: eqs. (9)-(11), Zeng & Zhang 2017, as docs/model.md fixes them.
#pragma once

#include "uavnav/core/config.hpp"

namespace uavnav::energy {

// eq. (10): P(v, a) = k1 v^3 + (k2 / v)(1 + a^2 / g^2), v > 0 (throws otherwise).
double fixed_wing_power_w(double speed_mps, double accel_mps2, const PropulsionConfig& prop);

// Loiter speed that minimises P(v, 0): (k2 / (3 k1))^(1/4).
double min_power_speed_mps(const PropulsionConfig& prop);

// One slot of flight: fly a link of link_length_m (0 = stay and loiter) after flying at
// previous_speed_mps. Speed = length / slot_s (or the loiter speed); acceleration = change of
// speed over the slot, capped at max_accel_mps2; energy = P(v, a) slot_s (eq. (11), units fixed).
struct SlotFlight {
  double speed_mps;
  double accel_mps2;
  double power_w;
  double energy_j;
};
SlotFlight fly_slot(double link_length_m, double previous_speed_mps, double slot_s,
                    const PropulsionConfig& prop);

}  // namespace uavnav::energy
