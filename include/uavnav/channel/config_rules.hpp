// The configuration sections the channel layer owns (core/config_schema.hpp).
#pragma once

#include "uavnav/core/config_schema.hpp"

namespace uavnav::channel {

ConfigSection uplink_config_section();    // [uplink]: the air-to-ground channel, eqs. (1)-(5)
ConfigSection backhaul_config_section();  // [backhaul]: the mmWave link, eqs. (6)-(8)

}  // namespace uavnav::channel
