// The configuration sections the environment layer owns (core/config_schema.hpp).
#pragma once

#include <string>

#include "uavnav/core/config_schema.hpp"

namespace uavnav::env {

ConfigSection data_config_section();      // [data]: device data generation and buffers
ConfigSection mdp_config_section();       // [mdp]: constraints, normalisation, reward (Sec. V)
ConfigSection baseline_config_section();  // [baseline]: greedy and patrol
ConfigSection planner_config_section();   // [planner]: the rollout planner
ConfigSection oracle_config_section();    // [oracle]: the hindsight oracle

// mdp.observation, parsed once, where the environment is built.
enum class ObservationKind { kRich, kPaper };
ObservationKind parse_observation(const std::string& name);

}  // namespace uavnav::env
