// The small real scenario the environment and agent tests share: 6 points, 20 slots.
#pragma once

#include "uavnav/core/config.hpp"

namespace uavnav::testing {

inline Config small_scenario() {
  Config c;
  c.scenario.num_points = 6;
  c.scenario.horizon_slots = 20;
  return c;
}

}  // namespace uavnav::testing
