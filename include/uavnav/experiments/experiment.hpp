// Experiments as data (configs/experiments/*.toml): a sweep axis with values, the algorithms,
// the seeds and the budget. Expanding an experiment gives independent jobs, one per
// (axis value, algorithm, seed); identical jobs of different experiments share one key.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "uavnav/core/config.hpp"

namespace uavnav::experiments {

struct Budget {
  int seeds = 5;
  int train_episodes = 500;
  int test_episodes = 100;
};

// A claim of the paper about one algorithm along the sweep axis ([[claim]] in the file):
// "best_at": its `metric` at axis value `axis_value` beats every other axis value, paired;
// "increasing": it improves from each axis value to the next, paired.
struct Claim {
  std::string kind;
  std::string metric;
  std::string algorithm;
  double axis_value = 0.0;  // best_at only
  std::string text;         // the claim in words, for the report
};

struct ExperimentSpec {
  std::string name;        // "table2", "fig3-7", ...
  std::string kind;        // "table" or "figure"
  std::string title;
  std::string axis;        // a config key, e.g. "agent.gamma"
  std::string axis_label;
  std::vector<double> values;
  std::vector<std::string> algorithms;
  std::vector<std::string> metrics;        // names from env::metric_infos()
  std::vector<std::string> figures;        // one per metric for figures
  std::vector<std::string> metric_labels;  // axis labels of the figures
  bool normalise_by_last = false;          // Table III: divide by the value at the last point
  std::vector<std::string> overrides;      // "key=value", applied before the axis value
  Budget budget;
  Budget quick;
  bool has_quick = false;  // the file has a [quick] section (else the built-in quick budget)
  // Published values: metric -> algorithm -> one value per axis value (tables).
  std::map<std::string, std::map<std::string, std::vector<double>>> paper_values;
  // Published gaps: metric -> "baseline@axis" -> percent (dqn-replay over the baseline;
  // positive = dqn-replay better, for AoI lower). Every name must be in algorithms and
  // every axis value in values.
  std::map<std::string, std::map<std::string, double>> paper_gaps;
  std::vector<Claim> claims;
  std::string source_path;
};

// Parses one experiment file; throws ConfigError naming the file and key on bad input.
ExperimentSpec load_experiment(const std::string& path);
// Every *.toml under `dir`, sorted by name.
std::vector<ExperimentSpec> load_experiments(const std::string& dir);

// dqn-replay, dqn, uavnav and uavnav+searchK train; every other algorithm is a policy without
// learning.
bool is_learning_algorithm(const std::string& algorithm);
// "uavnav+searchK", K in 1..kMaxJointActions written without leading zeros: the uavnav agent,
// trained exactly as "uavnav" is, then tested searching with K candidates per decision
// (agent_env.hpp, with_search). Returns K, or 0 for any other name.
int search_candidates_of(const std::string& algorithm);
// The algorithm whose training a job runs: "uavnav" for uavnav+searchK, else the name itself.
std::string trained_algorithm(const std::string& algorithm);
// planner and oracle are references (docs/planner.md), not baselines: the report measures
// every other algorithm's gap to them and never picks them as the strongest baseline.
bool is_reference_algorithm(const std::string& algorithm);

struct JobSpec {
  std::string key;          // stable id: hash of everything that determines the result
  std::string algorithm;    // "dqn-replay", "dqn", "greedy", "random", ...
  Config config;            // full config of this point (axis value applied)
  int seed_index = 0;
  std::uint64_t seed = 0;   // run seed (base seed + seed index): graph, training, test episodes
  int train_episodes = 0;
  int test_episodes = 0;
  bool record_trajectory = false;  // keep test episode 0's UAV paths (for the maps)
  std::string description;  // human-readable, for logs
};

// The jobs of one experiment in (axis value, algorithm, seed) order. base: the config every
// point starts from, below everything else (the defaults, or those with a --base-config file
// read over them).
std::vector<JobSpec> experiment_jobs(const ExperimentSpec& spec, bool quick,
                                     std::uint64_t base_seed, int seeds_override,
                                     const std::vector<std::string>& extra_overrides,
                                     const Config& base = Config{});

// The jobs of the given experiments, deduplicated by key, in a canonical order.
// base_seed is the user's seed; seed s of every point is base_seed + s (the seed that
// `uavnav train --seed` takes), so all algorithms at a point share graphs and test episodes
// (a paired comparison). A job's key covers only the sections its algorithm reads: a policy
// without learning ignores [agent] (one greedy job serves every gamma of Table II), and only
// the planner reads [planner].
std::vector<JobSpec> expand_jobs(const std::vector<ExperimentSpec>& experiments, bool quick,
                                 std::uint64_t base_seed, int seeds_override,
                                 const std::vector<std::string>& extra_overrides,
                                 const Config& base = Config{});
// expand_jobs from each experiment's experiment_jobs, already built: the first job of every
// key, in order.
std::vector<JobSpec> unique_jobs(const std::vector<std::vector<JobSpec>>& per_experiment);

// The config of an experiment point, validated: `base`, then the experiment's overrides, the
// extra overrides and the axis value, in order.
Config point_config(const ExperimentSpec& spec, double axis_value,
                    const std::vector<std::string>& extra_overrides, const Config& base = Config{});

// Formats an axis value as in the files ("0.7", "14").
std::string format_axis_value(double value);

}  // namespace uavnav::experiments
