// Model directories and files of `uavnav train` (docs/agents.md, "Model file"): the layout a
// model records, the agent view it fixes, the checks that it fits a scenario, and loading it
// as a policy. Split from train.cpp (the training command) and evaluate.cpp.
#include <filesystem>
#include <memory>
#include <string>

#include "uavnav/core/error.hpp"
#include "uavnav/core/hash.hpp"
#include "uavnav/env/uav_env.hpp"
#include "uavnav/experiments/agent_env.hpp"
#include "uavnav/experiments/config_io.hpp"
#include "uavnav/experiments/train.hpp"
#include "uavnav/rl/model_file.hpp"

namespace uavnav::experiments {
namespace {

namespace fs = std::filesystem;

// FNV-1a of the graph: point coordinates, links and altitudes, as bytes.
std::uint64_t graph_fingerprint(const scenario::TrajectoryGraph& g) {
  std::string bytes;
  auto put = [&bytes](const auto& v) {
    bytes.append(reinterpret_cast<const char*>(&v), sizeof(v));
  };
  put(g.area_m);
  for (const auto& p : g.points) {
    put(p.x_m);
    put(p.y_m);
  }
  for (const auto& links : g.adjacency) {
    put(static_cast<std::int32_t>(links.size()));
    for (const auto& l : links) {
      put(static_cast<std::int32_t>(l.to));
      put(l.length_m);
    }
  }
  for (const double h : g.uav_altitudes_m) put(h);
  return fnv1a64(bytes);
}

}  // namespace

nlohmann::json model_layout(const env::UavGame& game, const AgentConfig& agent,
                            std::uint64_t graph_seed) {
  const Config& c = game.config();
  const env::AgentView view = env::agent_view(agent);
  nlohmann::json layout = {
      {"env", "uav"},
      {"observation", c.mdp.observation},
      {"env_observation_size", game.observation_size()},
      {"observation_fields",
       c.mdp.observation == "rich"
           ? "per UAV (x, y, h); b (x, y); running EE; running AoI; per point AoI; per "
             "point owner; per UAV battery; per UAV carried share; t/T"
           : "per UAV (x, y, h); b (x, y); running EE; running AoI"},
      {"features", agent.features},
      {"feature_fields",
       view.features == env::Features::kEnv
           ? "none"
           : std::string("then per UAV u, per move k: exists, data waiting at the target, "
                         "target AoI, target unvisited, target is b, link length / (v_max "
                         "slot)") +
                 (view.features == env::Features::kLookahead
                      ? "; then per joint action a: its one-step reward (shaped as "
                        "reward_shaping) when a is in the action set, else 0, added to Q(a)"
                      : "")},
      {"agent_observation_size", env::agent_observation_size(game, view.features)},
      {"action_set", agent.action_set},
      {"reward_shaping", agent.reward_shaping},
      {"head", agent.head},
      {"num_uavs", game.num_uavs()},
      {"num_points", game.num_points()},
      {"max_degree", c.scenario.max_degree},
      {"moves_per_uav", game.moves_per_uav()},
      {"num_actions", game.num_distinct_actions()},
      {"joint_action",
       "a = sum_u m_u * moves_per_uav^u; m_u = 0 stay, k = k-th neighbour of the UAV's point"},
      {"horizon_slots", game.horizon_slots()},
      {"graph_seed", graph_seed},
      {"graph_fingerprint", hex16(graph_fingerprint(game.graph()))}};
  // Only when set, so models trained without it keep their bytes.
  if (agent.aoi_miss_ee_weight != 0.0) layout["aoi_miss_ee_weight"] = agent.aoi_miss_ee_weight;
  return layout;
}

env::AgentView model_view(const rl::ModelMeta& meta, const std::string& source) {
  const auto& layout = meta.layout;
  auto field = [&](const char* key) {
    if (!layout.is_object() || !layout.contains(key) || !layout[key].is_string()) {
      throw InputError("model '" + source + "': layout." + key + " missing");
    }
    return layout[key].get<std::string>();
  };
  AgentConfig agent;
  agent.action_set = field("action_set");
  agent.reward_shaping = field("reward_shaping");
  agent.features = field("features");
  if (layout.contains("aoi_miss_ee_weight")) {
    if (!layout["aoi_miss_ee_weight"].is_number())
      throw InputError("model '" + source + "': layout.aoi_miss_ee_weight is not a number");
    agent.aoi_miss_ee_weight = layout["aoi_miss_ee_weight"].get<double>();
  }
  try {
    return env::agent_view(agent);
  } catch (const ConfigError& e) {
    throw InputError("model '" + source + "': " + e.what());
  }
}

void check_model_fits(const rl::ModelMeta& meta, const env::UavGame& game,
                      const std::string& source) {
  const nlohmann::json want = model_layout(game, game.config().agent, 0);
  const nlohmann::json& have = meta.layout;
  auto describe = [](const nlohmann::json& j) {
    return "|P| = " + j.value("num_points", nlohmann::json()).dump() +
           ", |U| = " + j.value("num_uavs", nlohmann::json()).dump() + ", observation " +
           j.value("observation", nlohmann::json()).dump() + " (size " +
           j.value("env_observation_size", nlohmann::json()).dump() + "), " +
           j.value("num_actions", nlohmann::json()).dump() + " joint actions";
  };
  for (const char* key : {"env", "observation", "env_observation_size", "num_uavs", "num_points",
                          "max_degree", "moves_per_uav", "num_actions"}) {
    if (!have.is_object() || !have.contains(key) || have[key] != want[key]) {
      throw InputError("model '" + source + "' was trained for " + describe(have) +
                       "; this scenario has " + describe(want) + " (field '" + key + "')");
    }
  }
  const env::AgentView view = model_view(meta, source);
  if (meta.layer_sizes.front() != env::agent_observation_size(game, view.features) ||
      meta.layer_sizes.back() != model_head(meta, game, source).output_size()) {
    throw InputError("model '" + source + "': network shape does not fit this scenario");
  }
  if (have.value("graph_fingerprint", std::string()) != want["graph_fingerprint"]) {
    throw InputError("model '" + source + "' was trained on the trajectory graph of seed " +
                     have.value("graph_seed", nlohmann::json()).dump() +
                     "; this scenario's graph differs (use that --seed and the model's config)");
  }
}

rl::QHead model_head(const rl::ModelMeta& meta, const env::UavGame& game,
                     const std::string& source) {
  // Models written before agent.head existed have none in their layout: the joint head.
  const std::string name =
      meta.layout.is_object() && meta.layout.contains("head") && meta.layout["head"].is_string()
          ? meta.layout["head"].get<std::string>()
          : std::string("joint");
  try {
    const int prior = env::lookahead_offset(game, model_view(meta, source).features);
    return rl::QHead(rl::parse_head(name), game.action_factors(), prior);
  } catch (const ConfigError& e) {
    throw InputError("model '" + source + "': " + e.what());
  }
}

std::string model_file_path(const std::string& dir_or_file) {
  if (fs::is_directory(dir_or_file)) return (fs::path(dir_or_file) / kModelFile).string();
  return dir_or_file;
}

bool is_model_spec(const std::string& spec) {
  std::error_code ec;
  return fs::is_directory(spec, ec) || (fs::is_regular_file(spec, ec) && spec.ends_with(".uavnav"));
}

std::unique_ptr<env::Policy> load_model_policy(const std::string& dir_or_file,
                                               const env::UavGame& game) {
  const std::string path = model_file_path(dir_or_file);
  rl::LoadedModel model = rl::load_model(path);
  check_model_fits(model.meta, game, path);
  // The model fixes its [agent] section: a key the user set (differs from the default) to a
  // value other than the model's would be silently ignored, so it is refused.
  const std::string section = rl::agent_section(rl::parse_algo(model.meta.algo));
  const nlohmann::json mine = config_to_json(game.config())[section];
  const nlohmann::json defaults = config_to_json(Config{})[section];
  const nlohmann::json trained =
      config_to_json(config_from_toml(model.meta.config_toml, path))[section];
  std::string ignored;
  for (auto it = mine.begin(); it != mine.end(); ++it) {
    if (*it != defaults[it.key()] && *it != trained[it.key()]) {
      ignored += (ignored.empty() ? "" : ", ") + section + "." + it.key() + " = " + it->dump() +
                 " (the model's: " + trained[it.key()].dump() + ")";
    }
  }
  if (!ignored.empty()) {
    throw ConfigError("--policy '" + dir_or_file + "': the model fixes its [" + section +
                      "] settings, so " + ignored + " would be ignored; remove them");
  }
  rl::QHead head = model_head(model.meta, game, path);
  return std::make_unique<ModelPolicy>(std::move(model.net), model_view(model.meta, path),
                                       model.meta.algo, std::move(head));
}

}  // namespace uavnav::experiments
