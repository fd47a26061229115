// The configuration section the energy layer owns (core/config_schema.hpp).
#pragma once

#include "uavnav/core/config_schema.hpp"

namespace uavnav::energy {

// [propulsion]; its check refuses a model whose loiter speed exceeds the maximum speed.
ConfigSection propulsion_config_section();

}  // namespace uavnav::energy
