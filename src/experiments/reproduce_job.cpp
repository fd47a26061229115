// The job of `uavnav reproduce`: one (experiment point, algorithm, seed).
#include <nlohmann/json.hpp>

#include "uavnav/core/error.hpp"
#include "uavnav/env/baselines.hpp"
#include "uavnav/env/uav_env.hpp"
#include "uavnav/experiments/reproduce.hpp"
#include "uavnav/experiments/simulate.hpp"

namespace uavnav::experiments {
namespace {

// Map data of test episode 0: the graph, the devices and each UAV's points slot by slot.
nlohmann::json record_trajectory(const env::UavGame& game, env::Policy& policy,
                                 std::uint64_t seed) {
  const std::uint64_t episode_seed = derive_seed(seed, Stream::kTestEpisode, 0);
  auto state = game.new_state(episode_seed);
  policy.begin_episode(episode_seed);
  const auto& graph = game.graph();
  nlohmann::json t;
  t["area_m"] = graph.area_m;
  for (const auto& p : graph.points) t["points"].push_back({{"x_m", p.x_m}, {"y_m", p.y_m}});
  t["links"] = nlohmann::json::array();
  for (int a = 0; a < graph.num_points(); ++a) {
    for (const auto& link : graph.adjacency[a]) {
      if (a < link.to) t["links"].push_back({a, link.to});
    }
  }
  t["devices"] = nlohmann::json::array();
  for (const auto& d : state->layout().devices) {
    t["devices"].push_back({{"x_m", d.x_m}, {"y_m", d.y_m}, {"point", d.point}});
  }
  std::vector<std::vector<int>> paths(game.num_uavs());
  for (int u = 0; u < game.num_uavs(); ++u) paths[u].push_back(state->uav_point(u));
  while (!state->is_terminal()) {
    state->apply_action(policy.select_action(*state));
    for (int u = 0; u < game.num_uavs(); ++u) paths[u].push_back(state->uav_point(u));
  }
  t["uav_paths"] = paths;
  t["cumulative_reward"] = state->metrics().cumulative_reward;
  return t;
}

nlohmann::json summary_json(const std::vector<env::EpisodeMetrics>& episodes) {
  nlohmann::json m;
  for (const auto& s : summarise(episodes)) m[s.name] = s.value.mean;
  return m;
}

}  // namespace

nlohmann::json run_reproduction_job(const JobSpec& job) {
  const env::UavGame game(job.config, job.seed);
  nlohmann::json result;
  result["algorithm"] = job.algorithm;
  result["seed_index"] = job.seed_index;
  result["seed"] = job.seed;
  result["test_episodes"] = job.test_episodes;
  std::unique_ptr<env::Policy> policy;
  if (job.algorithm == "dqn-replay" || job.algorithm == "dqn") {
    throw InputError("learning jobs are not wired yet");
  } else {
    policy = env::make_baseline_policy(job.algorithm, game);
  }
  const auto episodes = run_episodes(game, *policy, job.test_episodes, job.seed);
  result["metrics"] = summary_json(episodes);
  if (job.record_trajectory) result["trajectory"] = record_trajectory(game, *policy, job.seed);
  return result;
}

}  // namespace uavnav::experiments
