// The configuration sections the learning layer owns (core/config_schema.hpp).
#pragma once

#include "uavnav/core/config_schema.hpp"

namespace uavnav::rl {

// [agent]: the paper's agents. Its check: the batch fits the memory, exploration decays.
ConfigSection agent_config_section();
// [agent_uavnav]: the uavnav agent, the same keys and check.
ConfigSection uavnav_agent_config_section();

// A training rule, not a config rule (simulate and the Python env never train): the
// demonstrations, kept in the replay memory for the whole run, must leave room for the rest.
// `train` and every learning job of a sweep check it before they start; ConfigError naming
// the three keys.
void check_demonstrations_fit(const std::string& section, const AgentConfig& agent,
                              int horizon_slots);

}  // namespace uavnav::rl
