// The configuration section the scenario layer owns (core/config_schema.hpp).
#pragma once

#include "uavnav/core/config_schema.hpp"

namespace uavnav::scenario {

// [scenario]: the graph, the devices, altitudes and time; its check refuses graphs that cannot
// be built (points that do not fit, links not flyable in one slot, too small a degree).
ConfigSection scenario_config_section();

}  // namespace uavnav::scenario
