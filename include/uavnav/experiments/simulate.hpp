// Running policies over episodes and summarising their metrics (`uavnav simulate`).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "uavnav/core/config.hpp"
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

// A new policy, for each worker of the threaded run_episodes.
using PolicyFactory = std::function<std::unique_ptr<env::Policy>()>;
// run_episodes on `threads` threads (0: all cores), each worker with its own policy from
// `make_policy`. The metrics, in episode order, are the same whatever the count: a policy's
// play of an episode depends only on its begin_episode seed and the states (tested for every
// policy).
std::vector<env::EpisodeMetrics> run_episodes(const env::UavGame& game,
                                              const PolicyFactory& make_policy, int episodes,
                                              std::uint64_t seed, Stream stream, int threads);

// Mean and 95% CI of each metric of metric_infos(), in that order.
struct MetricSummary {
  std::string name;
  MeanCi value;
};
std::vector<MetricSummary> summarise(const std::vector<env::EpisodeMetrics>& episodes);

// The one place that maps a policy spec (`--policy`) to a policy for `game`: a built-in name
// (env::baseline_policy_names(), planner, oracle) or a model directory or file written by
// `uavnav train`. A name that is both a built-in and an existing path is refused (write
// ./NAME for the model): the two never share one namespace silently. Throws ConfigError
// naming what is allowed.
std::unique_ptr<env::Policy> make_policy(const std::string& spec, const env::UavGame& game);
// A built-in policy by name, whatever exists on disk (the --gap references, experiment files'
// algorithms). ConfigError for another name.
std::unique_ptr<env::Policy> make_builtin_policy(const std::string& name, const env::UavGame& game);

// A policy's paired gap to a reference policy (planner or oracle, docs/planner.md) on the
// same test episodes (`--gap`): per episode, the policy's value minus the reference's.
struct ReferenceGap {
  std::string reference;      // "planner" or "oracle"
  MeanCi reference_reward;    // the reference's cumulative reward (eq. 19)
  MeanCi reference_ee;        // its mean EE (eq. 12), bit/J
  MeanCi reward_gap;          // cumulative reward, policy minus reference
  MeanCi reward_gap_percent;  // the same, in percent of |the reference's mean return|
  MeanCi ee_gap_percent;      // mean EE, policy minus reference, percent of the reference's
  bool ee_reference_near_zero = false;  // then ee_gap_percent holds the absolute gap, bit/J
};

// "none", or a comma list of "planner" and "oracle"; ConfigError naming `--gap` otherwise.
std::vector<std::string> parse_gap_references(const std::string& list);

// Runs each reference on the episodes `policy_episodes` were played on (same game, seed and
// stream) and pairs them. The oracle refuses instances beyond its limits (ConfigError).
std::vector<ReferenceGap> reference_gaps(const env::UavGame& game,
                                         const std::vector<env::EpisodeMetrics>& policy_episodes,
                                         const std::vector<std::string>& references,
                                         std::uint64_t seed, int threads = 1);

// What `uavnav simulate` reports.
struct SimulateReport {
  std::string policy;
  std::uint64_t seed = 0;
  int episodes = 0;
  int num_points = 0;
  int num_uavs = 0;
  int horizon_slots = 0;
  std::vector<MetricSummary> metrics;
  std::vector<ReferenceGap> gaps;  // one per --gap reference
};

// `uavnav simulate`: the scenario of UavGame(config, seed) (its graph comes from the
// Stream::kGraph stream of seed), `episodes` test episodes (Stream::kTestEpisode), summarised;
// played on `threads` threads (0: all cores; the report does not depend on it).
SimulateReport simulate(const Config& config, const std::string& policy_spec, int episodes,
                        std::uint64_t seed, const std::vector<std::string>& gap_references = {},
                        int threads = 1);

// `uavnav simulate --playthrough`: the same episodes slot by slot, as CSV text with exact
// numbers (shortest round-trip form), for golden tests (tests/golden/): per slot the joint
// action, an FNV-1a hash of the observation before it, the reward, the normalised EE, the
// mean normalised AoI, the uplink and delivered bits, the energy and the (15)-(18) flags.
std::string playthrough_text(const Config& config, const std::string& policy_spec, int episodes,
                             std::uint64_t seed);

// The report as a JSON object whose first key is "command" (`evaluate` adds its own keys
// after it), as JSON text (fixed key order, deterministic, trailing newline) and as a table.
nlohmann::ordered_json simulate_report_object(const SimulateReport& report,
                                              const std::string& command);
std::string simulate_report_json(const SimulateReport& report);
std::string simulate_report_table(const SimulateReport& report);

}  // namespace uavnav::experiments
