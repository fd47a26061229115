// The job of `uavnav reproduce`: one (experiment point, algorithm, seed).
#include <algorithm>
#include <nlohmann/json.hpp>

#include "uavnav/core/error.hpp"
#include "uavnav/env/baselines.hpp"
#include "uavnav/env/uav_env.hpp"
#include "uavnav/experiments/agent_env.hpp"
#include "uavnav/experiments/reproduce.hpp"
#include "uavnav/experiments/simulate.hpp"
#include "uavnav/experiments/train.hpp"
#include "uavnav/rl/dqn.hpp"
#include "uavnav/rl/trainer.hpp"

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

// Test episodes behind each point of the training curve (the first ones of the test stream).
constexpr int kCurveEpisodes = 5;
constexpr int kCurvePoints = 10;

// Mean eq. (19) return of the network acting greedily on the first test episodes.
double curve_return(const env::UavGame& game, const rl::Mlp& net, const env::AgentView& view,
                    const rl::QHead& head, const std::string& name, std::uint64_t seed) {
  ModelPolicy policy(net, view, name, head);
  double sum = 0.0;
  for (const auto& m : run_episodes(game, policy, kCurveEpisodes, seed)) sum += m.cumulative_reward;
  return sum / kCurveEpisodes;
}

// Algorithm 1, step 2 in memory, through the same AgentTraining as `uavnav train`: trains on
// job.train_episodes episodes and returns the network acting greedily on Q (step 3), plus
// the test-return curve; for uavnav+searchK the network searching with K candidates.
std::unique_ptr<env::Policy> train_agent(const env::UavGame& game, const JobSpec& job,
                                         nlohmann::json* curve) {
  AgentTraining training(game, trained_algorithm(job.algorithm), job.train_episodes, job.seed);
  rl::DqnAgent& agent = training.agent();
  const env::AgentView& view = training.view();
  const int every = std::max(1, job.train_episodes / kCurvePoints);
  *curve = nlohmann::json::array();
  curve->push_back({{"episode", 0},
                    {"test_return", curve_return(game, agent.online(), view, agent.head(),
                                                 job.algorithm, job.seed)}});
  for (int e = 0; e < job.train_episodes; ++e) {
    training.run_episode(e);
    if ((e + 1) % every == 0 || e + 1 == job.train_episodes) {
      curve->push_back({{"episode", e + 1},
                        {"test_return", curve_return(game, agent.online(), view, agent.head(),
                                                     job.algorithm, job.seed)}});
    }
  }
  auto policy = std::make_unique<ModelPolicy>(agent.online(), view, job.algorithm, agent.head());
  const int candidates = search_candidates_of(job.algorithm);  // the curve is the agent's alone
  if (candidates == 0) return policy;
  return with_search(std::move(policy), job.config, candidates);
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
  if (is_learning_algorithm(job.algorithm)) {
    nlohmann::json curve;
    policy = train_agent(game, job, &curve);
    result["train_episodes"] = job.train_episodes;
    result["training_curve"] = std::move(curve);
  } else {
    policy = make_builtin_policy(job.algorithm, game);
  }
  const auto episodes = run_episodes(game, *policy, job.test_episodes, job.seed);
  result["metrics"] = summary_json(episodes);
  if (job.record_trajectory) result["trajectory"] = record_trajectory(game, *policy, job.seed);
  return result;
}

}  // namespace uavnav::experiments
