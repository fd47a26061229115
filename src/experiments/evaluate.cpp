// `uavnav evaluate` (Algorithm 1, step 3): a trained model on its own scenario's test
// episodes, with the optional gaps to the references. Split from train.cpp.
#include <iostream>
#include <string>
#include <vector>

#include "uavnav/core/error.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/env/uav_env.hpp"
#include "uavnav/experiments/agent_env.hpp"
#include "uavnav/experiments/config_io.hpp"
#include "uavnav/experiments/simulate.hpp"
#include "uavnav/experiments/train.hpp"
#include "uavnav/experiments/work_estimate.hpp"
#include "uavnav/rl/model_file.hpp"

namespace uavnav::experiments {

EvaluateReport evaluate(const std::string& model_dir, int episodes, std::uint64_t seed,
                        const std::vector<std::string>& gap_references, int threads,
                        int search_candidates) {
  check_search_candidates(search_candidates);
  if (episodes < 1) throw ConfigError("--episodes must be >= 1, got " + std::to_string(episodes));
  if (threads < 0) throw ConfigError("--threads must be >= 0 (0: all cores)");
  const std::string path = model_file_path(model_dir);
  rl::LoadedModel model = rl::load_model(path);
  const Config config = config_from_toml(model.meta.config_toml, path);
  const env::UavGame game(config, model.meta.seed);
  check_model_fits(model.meta, game, path);
  EvaluateReport out;
  out.model = path;
  out.algo = model.meta.algo;
  out.train_seed = model.meta.seed;
  out.train_episodes = model.meta.episodes;
  for (const auto& reference : gap_references)  // fail early
    (void)make_builtin_policy(reference, game);
  check_work(estimate_episode_work(config, out.algo, search_candidates), episodes, std::cerr);
  for (const auto& reference : gap_references)
    check_work(estimate_episode_work(config, reference), episodes, std::cerr);
  const rl::QHead head = model_head(model.meta, game, path);
  const env::AgentView view = model_view(model.meta, path);
  const PolicyFactory make = [&]() -> std::unique_ptr<env::Policy> {
    auto agent = std::make_unique<ModelPolicy>(model.net, view, model.meta.algo, head);
    if (search_candidates == 0) return agent;
    return with_search(std::move(agent), config, search_candidates);
  };
  SimulateReport& r = out.report;
  out.search_candidates = search_candidates;
  r.policy = search_candidates == 0 ? out.algo : search_policy_name(out.algo, search_candidates);
  r.seed = seed;
  r.episodes = episodes;
  r.num_points = game.num_points();
  r.num_uavs = game.num_uavs();
  r.horizon_slots = game.horizon_slots();
  const auto played = run_episodes(game, make, episodes, seed, Stream::kTestEpisode, threads);
  r.metrics = summarise(played);
  r.gaps = reference_gaps(game, played, gap_references, seed, threads);
  return out;
}

std::string evaluate_report_json(const EvaluateReport& report) {
  const nlohmann::ordered_json body = simulate_report_object(report.report, "evaluate");
  nlohmann::ordered_json out;
  out["command"] = "evaluate";
  out["model"] = report.model;
  out["algo"] = report.algo;
  out["train_seed"] = report.train_seed;
  out["train_episodes"] = report.train_episodes;
  out["search_candidates"] = report.search_candidates;
  out.update(body);  // the simulate fields follow in their order ("command" is kept first)
  return out.dump(2) + "\n";
}

std::string evaluate_report_table(const EvaluateReport& report) {
  return "model " + report.model + " (" + report.algo + ", trained " +
         std::to_string(report.train_episodes) + " episodes, seed " +
         std::to_string(report.train_seed) + ")" +
         (report.search_candidates == 0
              ? std::string()
              : ", searching with " + std::to_string(report.search_candidates) +
                    " candidates per decision") +
         "; test seed " + std::to_string(report.report.seed) + "\n" +
         simulate_report_table(report.report);
}

}  // namespace uavnav::experiments
