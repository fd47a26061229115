// The [propulsion] section: the fixed-wing energy model's parameters (eqs. 9-11), and the
// rule that a UAV can loiter. Assembled with the other layers' sections in
// experiments/config_io.cpp.
#include "uavnav/energy/config_rules.hpp"

#include <cmath>
#include <string>

namespace uavnav::energy {
namespace {

void check_propulsion(const Config& c) {
  // Staying at a point means loitering at the minimum-power speed (k2 / (3 k1))^(1/4).
  const double loiter_mps = std::pow(c.propulsion.k2 / (3 * c.propulsion.k1), 0.25);
  if (!(loiter_mps <= c.propulsion.max_speed_mps)) {
    config_inconsistent(
        "propulsion.k1 = " + config_number_text(c.propulsion.k1) +
            ", propulsion.k2 = " + config_number_text(c.propulsion.k2) +
            ", propulsion.max_speed_mps = " + config_number_text(c.propulsion.max_speed_mps),
        "the loiter speed (k2 / (3 k1))^(1/4) = " + config_number_text(loiter_mps) +
            " m/s exceeds max_speed_mps");
  }
}

}  // namespace

ConfigSection propulsion_config_section() {
  return {"propulsion",
          "fixed-wing propulsion energy (eqs. 9-11)",
          {
              {UAVNAV_CONFIG_KEY(propulsion, k1), ConfigRange::open_closed(0, 100),
               "c1 of P(v) = k1 v^3 + (k2/v)(1 + a^2/g^2), kg/m (W per (m/s)^3)"},
              {UAVNAV_CONFIG_KEY(propulsion, k2), ConfigRange::open_closed(0, 1e9),
               "c2 of the same model, kg m^3/s^4"},
              {UAVNAV_CONFIG_KEY(propulsion, max_speed_mps), ConfigRange::open_closed(0, 1000),
               "v_max, m/s (Table I: 100)"},
              {UAVNAV_CONFIG_KEY(propulsion, max_accel_mps2), ConfigRange::open_closed(0, 1000),
               "largest acceleration, m/s^2 (Table I: 5)"},
              {UAVNAV_CONFIG_KEY(propulsion, gravity_mps2), ConfigRange::open_closed(0, 100),
               "g, m/s^2"},
              {UAVNAV_CONFIG_KEY(propulsion, battery_j), ConfigRange::open_closed(0, 1e15),
               "battery energy per UAV, J"},
          },
          &check_propulsion};
}

}  // namespace uavnav::energy
