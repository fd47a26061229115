// The configuration sections the learning layer owns (core/config_schema.hpp).
#pragma once

#include "uavnav/core/config_schema.hpp"

namespace uavnav::rl {

// [agent]: the paper's agents. Its check: the batch fits the memory, exploration decays.
ConfigSection agent_config_section();
// [agent_uavnav]: the uavnav agent, the same keys and check.
ConfigSection uavnav_agent_config_section();

}  // namespace uavnav::rl
