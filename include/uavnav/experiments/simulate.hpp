// Running policies over episodes and summarising their metrics (`uavnav simulate`).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "uavnav/core/random.hpp"
#include "uavnav/core/stats.hpp"
#include "uavnav/env/metrics.hpp"
#include "uavnav/env/policy.hpp"

namespace uavnav::env {
class UavGame;
}

namespace uavnav::experiments {

// Plays `episodes` episodes of `policy`; episode k uses derive_seed(seed, stream, k) for the
// environment and for the policy's own stream. Deterministic for a given seed.
std::vector<env::EpisodeMetrics> run_episodes(const env::UavGame& game, env::Policy& policy,
                                              int episodes, std::uint64_t seed,
                                              Stream stream = Stream::kTestEpisode);

// Mean and 95% CI of each metric of metric_infos(), in that order.
struct MetricSummary {
  std::string name;
  MeanCi value;
};
std::vector<MetricSummary> summarise(const std::vector<env::EpisodeMetrics>& episodes);

}  // namespace uavnav::experiments
