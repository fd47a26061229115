#include "uavnav/experiments/simulate.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "uavnav/core/error.hpp"
#include "uavnav/core/format.hpp"
#include "uavnav/core/hash.hpp"
#include "uavnav/core/parallel.hpp"
#include "uavnav/env/baselines.hpp"
#include "uavnav/env/oracle.hpp"
#include "uavnav/env/planner.hpp"
#include "uavnav/env/uav_env.hpp"
#include "uavnav/experiments/train.hpp"
#include "uavnav/experiments/verdict.hpp"
#include "uavnav/experiments/work_estimate.hpp"

namespace uavnav::experiments {

namespace {
// One episode of `policy` on `state` (made on first use, then reset).
env::EpisodeMetrics play_episode(const env::UavGame& game, env::Policy& policy,
                                 std::unique_ptr<env::UavState>& state,
                                 std::uint64_t episode_seed) {
  if (!state) {
    state = game.new_state(episode_seed);
  } else {
    game.reset(static_cast<env::State&>(*state), episode_seed);
  }
  policy.begin_episode(episode_seed);
  while (!state->is_terminal()) {
    const int action = policy.select_action(*state);
    if (!state->is_legal(action)) {
      throw std::logic_error("policy " + policy.name() + " chose invalid joint action " +
                             std::to_string(action) + " at slot " +
                             std::to_string(state->time_slot()));
    }
    state->apply_action(action);
  }
  return state->metrics();
}

void check_episodes(int episodes) {
  if (episodes < 0) throw ConfigError("episodes must be >= 0, got " + std::to_string(episodes));
}
}  // namespace

std::vector<env::EpisodeMetrics> run_episodes(const env::UavGame& game, env::Policy& policy,
                                              int episodes, std::uint64_t seed, Stream stream) {
  check_episodes(episodes);
  std::vector<env::EpisodeMetrics> out;
  out.reserve(static_cast<std::size_t>(episodes));
  std::unique_ptr<env::UavState> state;
  for (int k = 0; k < episodes; ++k) {
    out.push_back(play_episode(game, policy, state,
                               derive_seed(seed, stream, static_cast<std::uint64_t>(k))));
  }
  return out;
}

std::vector<env::EpisodeMetrics> run_episodes(const env::UavGame& game,
                                              const PolicyFactory& make_policy, int episodes,
                                              std::uint64_t seed, Stream stream, int threads) {
  check_episodes(episodes);
  std::vector<env::EpisodeMetrics> out(static_cast<std::size_t>(episodes));
  run_workers(out.size(), threads, [&](IndexQueue& queue) {
    const std::unique_ptr<env::Policy> policy = make_policy();
    std::unique_ptr<env::UavState> state;
    for (std::size_t k; queue.claim(k);) {
      out[k] = play_episode(game, *policy, state, derive_seed(seed, stream, k));
    }
  });
  return out;
}

std::vector<MetricSummary> summarise(const std::vector<env::EpisodeMetrics>& episodes) {
  std::vector<MetricSummary> out;
  std::vector<double> values(episodes.size());
  for (const env::MetricInfo& info : env::metric_infos()) {
    for (std::size_t k = 0; k < episodes.size(); ++k) values[k] = episodes[k].*(info.member);
    out.push_back({info.name, mean_ci95(values)});
  }
  return out;
}

namespace {

bool is_builtin_policy(const std::string& name) {
  const auto& names = env::baseline_policy_names();
  return name == "planner" || name == "oracle" ||
         std::find(names.begin(), names.end(), name) != names.end();
}

std::string builtin_policy_list() {
  std::string allowed;
  for (const auto& name : env::baseline_policy_names()) allowed += name + ", ";
  return allowed + "planner, oracle";
}

}  // namespace

std::unique_ptr<env::Policy> make_builtin_policy(const std::string& name,
                                                 const env::UavGame& game) {
  if (name == "planner") return env::make_planner(game);
  if (name == "oracle") {
    env::check_oracle_instance(game.config());
    return std::make_unique<env::OraclePolicy>();
  }
  if (!is_builtin_policy(name))
    throw ConfigError("policy '" + name + "' is not built in; allowed: " + builtin_policy_list());
  return env::make_baseline_policy(name, game);
}

std::unique_ptr<env::Policy> make_policy(const std::string& spec, const env::UavGame& game) {
  if (is_builtin_policy(spec)) {
    if (is_model_spec(spec)) {
      throw ConfigError("policy '" + spec + "' is both a built-in policy and a path here (" +
                        std::filesystem::absolute(spec).string() + "); write './" + spec +
                        "' for the model, or run from another directory for the built-in");
    }
    return make_builtin_policy(spec, game);
  }
  // A trained model: a directory written by `uavnav train`, or its model.uavnav.
  if (is_model_spec(spec)) return load_model_policy(spec, game);
  throw ConfigError("policy '" + spec + "' is unknown; allowed: " + builtin_policy_list() +
                    ", or a model directory written by `uavnav train`");
}

std::vector<std::string> parse_gap_references(const std::string& list) {
  std::vector<std::string> out;
  if (list == "none" || list.empty()) return out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string item = list.substr(start, comma - start);
    if (item != "planner" && item != "oracle") {
      throw ConfigError("--gap '" + list.substr(0, 100) + "': '" + item.substr(0, 40) +
                        "' is not a reference; allowed: none, planner, oracle, planner,oracle");
    }
    if (std::find(out.begin(), out.end(), item) == out.end()) out.push_back(item);
    start = comma + 1;
  }
  return out;
}

std::vector<ReferenceGap> reference_gaps(const env::UavGame& game,
                                         const std::vector<env::EpisodeMetrics>& policy_episodes,
                                         const std::vector<std::string>& references,
                                         std::uint64_t seed, int threads) {
  std::vector<ReferenceGap> out;
  const std::size_t n = policy_episodes.size();
  std::vector<double> policy_reward(n), policy_ee(n), ref_reward(n), ref_ee(n), gaps(n);
  for (std::size_t k = 0; k < n; ++k) {
    policy_reward[k] = policy_episodes[k].cumulative_reward;
    policy_ee[k] = policy_episodes[k].mean_energy_efficiency_bit_per_j;
  }
  for (const std::string& reference : references) {
    const auto episodes = run_episodes(
        game, [&] { return make_builtin_policy(reference, game); }, static_cast<int>(n), seed,
        Stream::kTestEpisode, threads);
    for (std::size_t k = 0; k < n; ++k) {
      ref_reward[k] = episodes[k].cumulative_reward;
      ref_ee[k] = episodes[k].mean_energy_efficiency_bit_per_j;
    }
    ReferenceGap gap;
    gap.reference = reference;
    gap.reference_reward = mean_ci95(ref_reward);
    gap.reference_ee = mean_ci95(ref_ee);
    for (std::size_t k = 0; k < n; ++k) gaps[k] = policy_reward[k] - ref_reward[k];
    gap.reward_gap = mean_ci95(gaps);
    const double scale = std::abs(gap.reference_reward.mean);
    for (std::size_t k = 0; k < n; ++k) gaps[k] *= scale > 0.0 ? 100.0 / scale : 0.0;
    gap.reward_gap_percent = mean_ci95(gaps);
    const PairedGap ee = paired_gap("mean_ee_bit_per_j", policy_ee, ref_ee);
    gap.ee_gap_percent = ee.gap;
    gap.ee_reference_near_zero = ee.kind != GapKind::kRelativePercent;
    out.push_back(gap);
  }
  return out;
}

SimulateReport simulate(const Config& config, const std::string& policy_spec, int episodes,
                        std::uint64_t seed, const std::vector<std::string>& gap_references,
                        int threads) {
  if (threads < 0) throw ConfigError("--threads must be >= 0 (0: all cores)");
  if (episodes < 1) throw ConfigError("--episodes must be >= 1, got " + std::to_string(episodes));
  const env::UavGame game(config, seed);
  (void)make_policy(policy_spec, game);  // fail early, before any thread
  for (const auto& reference : gap_references) (void)make_builtin_policy(reference, game);
  check_work(estimate_episode_work(config, policy_spec), episodes, std::cerr);
  for (const auto& reference : gap_references)
    check_work(estimate_episode_work(config, reference), episodes, std::cerr);
  SimulateReport report;
  report.policy = policy_spec;
  report.seed = seed;
  report.episodes = episodes;
  report.num_points = game.num_points();
  report.num_uavs = game.num_uavs();
  report.horizon_slots = game.horizon_slots();
  const auto played = run_episodes(
      game, [&] { return make_policy(policy_spec, game); }, episodes, seed, Stream::kTestEpisode,
      threads);
  report.metrics = summarise(played);
  report.gaps = reference_gaps(game, played, gap_references, seed, threads);
  return report;
}

std::string playthrough_text(const Config& config, const std::string& policy_spec, int episodes,
                             std::uint64_t seed) {
  if (episodes < 1) throw ConfigError("--episodes must be >= 1, got " + std::to_string(episodes));
  const env::UavGame game(config, seed);
  const std::unique_ptr<env::Policy> policy = make_policy(policy_spec, game);
  std::string out = "# uavnav playthrough: policy " + policy->name() + ", seed " +
                    std::to_string(seed) + ", |P| = " + std::to_string(game.num_points()) +
                    ", |U| = " + std::to_string(game.num_uavs()) + "\n" +
                    "episode,slot,action,obs_fnv,reward,normalised_ee,mean_aoi,uplink_bits,"
                    "delivered_bits,energy_j,violations_15_16_17_18\n";
  const auto exact = [](double v) { return shortest_double(v); };
  std::vector<float> obs(static_cast<std::size_t>(game.observation_size()));
  for (int k = 0; k < episodes; ++k) {
    const std::uint64_t episode_seed =
        derive_seed(seed, Stream::kTestEpisode, static_cast<std::uint64_t>(k));
    const std::unique_ptr<env::UavState> state = game.new_state(episode_seed);
    policy->begin_episode(episode_seed);
    while (!state->is_terminal()) {
      state->observation(obs);
      const std::uint64_t obs_hash = fnv1a64(
          std::string_view(reinterpret_cast<const char*>(obs.data()), obs.size() * sizeof(float)));
      const int action = policy->select_action(*state);
      const double reward = state->apply_action(action);
      const env::StepRecord& r = state->last_step();
      out += std::to_string(k) + "," + std::to_string(r.slot) + "," + std::to_string(action) + "," +
             hex16(obs_hash) + "," + exact(reward) + "," + exact(r.normalised_ee) + "," +
             exact(r.mean_normalised_aoi) + "," + exact(r.uplink_bits) + "," +
             exact(r.delivered_bits) + "," + exact(r.energy_j) + "," +
             (r.trajectory_violated ? "1" : "0") + (r.coverage_violated ? "1" : "0") +
             (r.energy_violated ? "1" : "0") + (r.aoi_violated ? "1" : "0") + "\n";
    }
  }
  return out;
}

nlohmann::ordered_json simulate_report_object(const SimulateReport& report,
                                              const std::string& command) {
  nlohmann::ordered_json j;
  j["command"] = command;
  j["policy"] = report.policy;
  j["seed"] = report.seed;
  j["episodes"] = report.episodes;
  j["num_points"] = report.num_points;
  j["num_uavs"] = report.num_uavs;
  j["horizon_slots"] = report.horizon_slots;
  nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
  for (const MetricSummary& m : report.metrics) {
    metrics[m.name] = {{"mean", m.value.mean}, {"ci95", m.value.ci95_half_width}, {"n", m.value.n}};
  }
  j["metrics"] = std::move(metrics);
  if (!report.gaps.empty()) {
    const auto ci = [](const MeanCi& v) {
      return nlohmann::ordered_json{{"mean", v.mean}, {"ci95", v.ci95_half_width}, {"n", v.n}};
    };
    nlohmann::ordered_json gaps = nlohmann::ordered_json::object();
    for (const ReferenceGap& g : report.gaps) {
      gaps[g.reference] = {
          {"reference_cumulative_reward", ci(g.reference_reward)},
          {"reference_mean_ee_bit_per_j", ci(g.reference_ee)},
          {"cumulative_reward_gap", ci(g.reward_gap)},
          {"cumulative_reward_gap_percent", ci(g.reward_gap_percent)},
          {g.ee_reference_near_zero ? "mean_ee_bit_per_j_gap" : "mean_ee_bit_per_j_gap_percent",
           ci(g.ee_gap_percent)}};
    }
    j["gaps"] = std::move(gaps);
  }
  return j;
}

std::string simulate_report_json(const SimulateReport& report) {
  return simulate_report_object(report, "simulate").dump(2) + "\n";
}

std::string simulate_report_table(const SimulateReport& report) {
  std::ostringstream out;
  out << "policy " << report.policy << ", seed " << report.seed << ", " << report.episodes
      << " episodes, |P| = " << report.num_points << ", |U| = " << report.num_uavs
      << ", T = " << report.horizon_slots << " slots\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-22s %14s %12s  %s\n", "metric", "mean", "ci95 (+/-)",
                "description");
  out << line;
  const auto& infos = env::metric_infos();
  for (std::size_t k = 0; k < report.metrics.size(); ++k) {
    const MetricSummary& m = report.metrics[k];
    std::snprintf(line, sizeof line, "%-22s %14.6g %12.4g  %s\n", m.name.c_str(), m.value.mean,
                  m.value.ci95_half_width, k < infos.size() ? infos[k].description : "");
    out << line;
  }
  for (const ReferenceGap& g : report.gaps) {
    out << "gap to the " << g.reference << " (same episodes, paired, policy minus " << g.reference
        << "; 95% CI):\n";
    std::snprintf(line, sizeof line,
                  "  cumulative_reward  %+.4g +/- %.3g  (%+.1f%% +/- %.1f%% of the %s's %.4g)\n",
                  g.reward_gap.mean, g.reward_gap.ci95_half_width, g.reward_gap_percent.mean,
                  g.reward_gap_percent.ci95_half_width, g.reference.c_str(),
                  g.reference_reward.mean);
    out << line;
    const char* unit = g.ee_reference_near_zero ? " bit/J" : "%";
    std::snprintf(line, sizeof line, "  mean_ee_bit_per_j  %+.4g%s +/- %.3g%s  (the %s's %.4g)\n",
                  g.ee_gap_percent.mean, unit, g.ee_gap_percent.ci95_half_width, unit,
                  g.reference.c_str(), g.reference_ee.mean);
    out << line;
  }
  return out.str();
}

}  // namespace uavnav::experiments
