// Fixed-wing propulsion, eqs. (9)-(11), Zeng & Zhang's model; docs/model.md (Modelling decisions).
#include "uavnav/energy/propulsion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "uavnav/core/require.hpp"

namespace uavnav::energy {

double fixed_wing_power_w(double speed_mps, double accel_mps2, const PropulsionConfig& prop) {
  // The k2/v term diverges at v = 0: a fixed-wing UAV cannot hover.
  require_positive("speed_mps", speed_mps);
  if (!std::isfinite(accel_mps2)) fail_argument("accel_mps2", accel_mps2, "finite");
  require_positive("gravity_mps2", prop.gravity_mps2);
  const double accel_g = accel_mps2 / prop.gravity_mps2;
  // E_prop of eq. (11): k1 v^3 + (k2 / v)(1 + a^2 / g^2).
  return prop.k1 * speed_mps * speed_mps * speed_mps +
         (prop.k2 / speed_mps) * (1.0 + accel_g * accel_g);
}

double min_power_speed_mps(const PropulsionConfig& prop) {
  require_positive("k1", prop.k1);
  require_nonneg("k2", prop.k2);
  // dP/dv = 3 k1 v^2 - k2 / v^2 = 0 at a = 0.
  return std::pow(prop.k2 / (3.0 * prop.k1), 0.25);
}

SlotFlight fly_slot(double link_length_m, double previous_speed_mps, double slot_s,
                    const PropulsionConfig& prop) {
  require_nonneg("link_length_m", link_length_m);
  require_nonneg("previous_speed_mps", previous_speed_mps);
  require_positive("slot_s", slot_s);
  SlotFlight f{};
  // Staying means loitering at the cheapest speed; moving covers the link in one slot.
  f.speed_mps = link_length_m == 0.0 ? min_power_speed_mps(prop) : link_length_m / slot_s;
  if (f.speed_mps > prop.max_speed_mps) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "link_length_m = %.17g needs speed %.17g m/s in a %.17g s slot: must be <= "
                  "max_speed_mps = %.17g",
                  link_length_m, f.speed_mps, slot_s, prop.max_speed_mps);
    throw std::invalid_argument(buf);
  }
  f.accel_mps2 =
      std::min(std::fabs(f.speed_mps - previous_speed_mps) / slot_s, prop.max_accel_mps2);
  f.power_w = fixed_wing_power_w(f.speed_mps, f.accel_mps2, prop);
  f.energy_j = f.power_w * slot_s;  // eq. (11) with units fixed: power times time
  return f;
}

}  // namespace uavnav::energy
