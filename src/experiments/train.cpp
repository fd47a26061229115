#include "uavnav/experiments/train.hpp"

#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "uavnav/core/atomic_file.hpp"
#include "uavnav/core/config_io.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/hash.hpp"
#include "uavnav/env/uav_env.hpp"
#include "uavnav/experiments/agent_env.hpp"
#include "uavnav/rl/dqn.hpp"
#include "uavnav/rl/trainer.hpp"

namespace uavnav::experiments {
namespace {

namespace fs = std::filesystem;

constexpr const char* kCsvHeader = "episode,return,mean_aoi,mean_ee,epsilon,mean_loss\n";

std::string fmt(double x) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.9g", x);
  return buf;
}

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

std::string csv_row(const rl::EpisodeStats& s, const env::EpisodeMetrics& m) {
  return std::to_string(s.episode) + "," + fmt(m.cumulative_reward) + "," +
         fmt(m.mean_normalised_aoi) + "," + fmt(m.mean_normalised_ee) + "," + fmt(s.epsilon) + "," +
         fmt(s.mean_loss) + "\n";
}

// The config as stored in a model, with the budget normalised so that a resumed run with a
// larger --episodes still matches its checkpoint.
std::string config_key(Config config) {
  config.agent.train_episodes = 1;
  return config_to_toml(config);
}

class Progress {
 public:
  Progress(std::ostream* out, bool bar, int total) : out_(out), bar_(bar), total_(total) {}
  void update(int done, double ret, double mean_recent, double epsilon) {
    if (out_ == nullptr) return;
    if (bar_) {
      const int width = 30;
      const int filled = total_ > 0 ? width * done / total_ : width;
      char line[200];
      std::snprintf(line, sizeof(line),
                    "\r[%-*s] %d/%d return %.3f (mean of last 20: %.3f) eps %.3f", width,
                    std::string(filled, '#').c_str(), done, total_, ret, mean_recent, epsilon);
      *out_ << line << std::flush;
      if (done == total_) *out_ << "\n";
      return;
    }
    const int every = std::max(1, total_ / 20);
    if (done % every == 0 || done == total_) {
      char line[200];
      std::snprintf(line, sizeof(line),
                    "episode %d/%d return %.3f mean of last 20 %.3f epsilon %.3f\n", done, total_,
                    ret, mean_recent, epsilon);
      *out_ << line << std::flush;
    }
  }
  void note(const std::string& s) {
    if (out_ != nullptr) *out_ << s << "\n" << std::flush;
  }

 private:
  std::ostream* out_;
  bool bar_;
  int total_;
};

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line + "\n");
  return lines;
}

std::string join(const std::vector<std::string>& lines) {
  std::string out = kCsvHeader;
  for (const auto& l : lines) out += l;
  return out;
}

}  // namespace

nlohmann::json model_layout(const env::UavGame& game, std::uint64_t graph_seed) {
  const Config& c = game.config();
  const AgentView view = agent_view(c.agent);
  return {{"env", "uav"},
          {"observation", c.mdp.observation},
          {"env_observation_size", game.observation_size()},
          {"observation_fields",
           c.mdp.observation == "rich"
               ? "per UAV (x, y, h); b (x, y); running EE; running AoI; per point AoI; per "
                 "point owner; per UAV battery; per UAV carried share; t/T"
               : "per UAV (x, y, h); b (x, y); running EE; running AoI"},
          {"features", c.agent.features},
          {"feature_fields",
           view.features == Features::kMoves
               ? "then per UAV u, per move k: exists, data waiting at the target, target AoI, "
                 "target unvisited, target is b, link length / (v_max slot)"
               : "none"},
          {"agent_observation_size", agent_observation_size(game, view.features)},
          {"action_set", c.agent.action_set},
          {"reward_shaping", c.agent.reward_shaping},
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
}

AgentView model_view(const rl::ModelMeta& meta, const std::string& source) {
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
  try {
    return agent_view(agent);
  } catch (const ConfigError& e) {
    throw InputError("model '" + source + "': " + e.what());
  }
}

void check_model_fits(const rl::ModelMeta& meta, const env::UavGame& game,
                      const std::string& source) {
  const nlohmann::json want = model_layout(game, 0);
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
  const AgentView view = model_view(meta, source);
  if (meta.layer_sizes.front() != agent_observation_size(game, view.features) ||
      meta.layer_sizes.back() != game.num_distinct_actions()) {
    throw InputError("model '" + source + "': network shape does not fit this scenario");
  }
  if (have.value("graph_fingerprint", std::string()) != want["graph_fingerprint"]) {
    throw InputError("model '" + source + "' was trained on the trajectory graph of seed " +
                     have.value("graph_seed", nlohmann::json()).dump() +
                     "; this scenario's graph differs (use that --seed and the model's config)");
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
  const nlohmann::json mine = config_to_json(game.config())["agent"];
  const nlohmann::json defaults = config_to_json(Config{})["agent"];
  const nlohmann::json trained =
      config_to_json(config_from_toml(model.meta.config_toml, path))["agent"];
  std::string ignored;
  for (auto it = mine.begin(); it != mine.end(); ++it) {
    if (*it != defaults[it.key()] && *it != trained[it.key()]) {
      ignored += (ignored.empty() ? "" : ", ") + std::string("agent.") + it.key() + " = " +
                 it->dump() + " (the model's: " + trained[it.key()].dump() + ")";
    }
  }
  if (!ignored.empty()) {
    throw ConfigError("--policy '" + dir_or_file + "': the model fixes its [agent] settings, so " +
                      ignored + " would be ignored; remove them");
  }
  return std::make_unique<ModelPolicy>(std::move(model.net), model_view(model.meta, path),
                                       model.meta.algo);
}

AgentTraining::AgentTraining(const env::UavGame& game, const std::string& algo,
                             const AgentConfig& config, int episodes, std::uint64_t seed)
    : config_([&] {
        AgentConfig c = config;
        c.train_episodes = episodes;
        return c;
      }()),
      view_(agent_view(config_)),
      agent_game_(game, view_),
      agent_(rl::parse_algo(algo), config_, agent_game_.observation_size(),
             game.num_distinct_actions(), seed),
      trainer_(agent_game_, agent_, seed) {}

const env::UavState& AgentTraining::state() const {
  return dynamic_cast<const AgentState&>(trainer_.state()).base();
}

TrainResult train(const TrainOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const rl::Algo algo = rl::parse_algo(o.algo);
  if (o.out_dir.empty()) throw ConfigError("--out: a directory is required");
  Config config = o.config;
  const int episodes = o.episodes > 0 ? o.episodes : config.agent.train_episodes;
  if (episodes < 1) throw ConfigError("--episodes must be >= 1");
  if (o.checkpoint_every < 1) throw ConfigError("--checkpoint-every must be >= 1");
  config.agent.train_episodes = episodes;
  validate_config(config);
  rl::validate_agent_config(config.agent);

  const fs::path dir(o.out_dir);
  const DirectoryLock lock(o.out_dir);  // one writer per model directory
  remove_stale_temp_files(o.out_dir);
  const env::UavGame game(config, o.seed);
  AgentTraining training(game, o.algo, config.agent, episodes, o.seed);
  rl::DqnAgent& agent = training.agent();
  rl::ModelMeta meta;
  meta.algo = rl::algo_name(algo);
  meta.layer_sizes = agent.online().layer_sizes();
  meta.layout = model_layout(game, o.seed);
  meta.config_toml = config_to_toml(config);
  meta.seed = o.seed;

  const std::string checkpoint = (dir / kCheckpointFile).string();
  Progress progress(o.log, o.progress_bar, episodes);
  TrainResult result;
  std::vector<std::string> rows;
  int start = 0;
  if (o.resume && fs::exists(checkpoint)) {
    const rl::CheckpointInfo info = rl::load_checkpoint(checkpoint, agent);
    if (info.meta.seed != o.seed) {
      throw ConfigError("--resume: the checkpoint in '" + o.out_dir + "' was made with --seed " +
                        std::to_string(info.meta.seed) + ", not " + std::to_string(o.seed));
    }
    if (config_key(config_from_toml(info.meta.config_toml, checkpoint)) != config_key(config)) {
      throw ConfigError("--resume: the checkpoint in '" + o.out_dir +
                        "' was made with another configuration (see its config.toml)");
    }
    start = static_cast<int>(info.next_episode);
    if (start > episodes) {
      throw ConfigError("--resume: the checkpoint in '" + o.out_dir + "' has already trained " +
                        std::to_string(start) + " episodes; --episodes " +
                        std::to_string(episodes) + " is fewer, so there is nothing to train " +
                        "(pass --episodes >= " + std::to_string(start) + ")");
    }
    rows = split_lines(info.extra);
    if (static_cast<int>(rows.size()) != start) {
      throw InputError("checkpoint '" + checkpoint + "': training log does not match its episode");
    }
    result.resumed_from = start;
    progress.note("resuming " + meta.algo + " at episode " + std::to_string(start));
  } else if (o.resume) {
    progress.note("no checkpoint in '" + o.out_dir + "': starting from episode 0");
  }
  for (const auto& r : rows) {
    const auto comma = r.find(',');
    result.returns.push_back(std::stod(r.substr(comma + 1)));
  }
  write_file_atomic((dir / kConfigFile).string(), config_to_toml(config));

  auto save_progress = [&](int next_episode) {
    meta.episodes = next_episode;
    std::string log;
    for (const auto& r : rows) log += r;
    rl::save_checkpoint(checkpoint, agent, meta, next_episode, log);
    write_file_atomic((dir / kTrainingCsv).string(), join(rows));
  };
  int e = start;
  int ran = 0;
  const std::int64_t steps0 = agent.env_steps(), updates0 = agent.updates();
  for (; e < episodes && (o.stop_after < 0 || ran < o.stop_after); ++e, ++ran) {
    const rl::EpisodeStats stats = training.run_episode(e);
    const env::UavState& state = training.state();
    const env::EpisodeMetrics metrics = state.metrics();
    rows.push_back(csv_row(stats, metrics));
    result.returns.push_back(metrics.cumulative_reward);
    const std::size_t n = result.returns.size();
    const std::size_t k = std::min<std::size_t>(20, n);
    double recent = 0.0;
    for (std::size_t i = n - k; i < n; ++i) recent += result.returns[i];
    progress.update(e + 1, metrics.cumulative_reward, recent / static_cast<double>(k),
                    stats.epsilon);
    if ((e + 1) % o.checkpoint_every == 0 && e + 1 < episodes) save_progress(e + 1);
  }
  save_progress(e);
  result.episodes_done = e;
  result.finished = e >= episodes;
  if (start == episodes && ran == 0) {
    progress.note("the checkpoint already has all " + std::to_string(episodes) +
                  " episodes: nothing to train");
  }
  if (result.finished) {
    meta.episodes = e;
    rl::save_model((dir / kModelFile).string(), agent.online(), meta);
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double steps = static_cast<double>(agent.env_steps() - steps0);
  const double updates = static_cast<double>(agent.updates() - updates0);
  nlohmann::ordered_json timing;
  timing["wall_s"] = result.wall_s;
  timing["episodes_this_run"] = ran;
  timing["resumed_from_episode"] = result.resumed_from;
  timing["env_steps_this_run"] = steps;
  timing["updates_this_run"] = updates;
  timing["env_steps_per_s"] = result.wall_s > 0 ? steps / result.wall_s : 0.0;
  timing["finished"] = result.finished;
  write_file_atomic((dir / kTimingJson).string(), timing.dump(2) + "\n");
  return result;
}

EvaluateReport evaluate(const std::string& model_dir, int episodes, std::uint64_t seed,
                        const std::vector<std::string>& gap_references) {
  if (episodes < 1) throw ConfigError("--episodes must be >= 1, got " + std::to_string(episodes));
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
  for (const auto& reference : gap_references) (void)make_policy(reference, game);  // fail early
  ModelPolicy policy(std::move(model.net), model_view(model.meta, path), model.meta.algo);
  SimulateReport& r = out.report;
  r.policy = out.algo;
  r.seed = seed;
  r.episodes = episodes;
  r.num_points = game.num_points();
  r.num_uavs = game.num_uavs();
  r.horizon_slots = game.horizon_slots();
  const auto played = run_episodes(game, policy, episodes, seed, Stream::kTestEpisode);
  r.metrics = summarise(played);
  r.gaps = reference_gaps(game, played, gap_references, seed);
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
  out.update(body);  // the simulate fields follow in their order ("command" is kept first)
  return out.dump(2) + "\n";
}

std::string evaluate_report_table(const EvaluateReport& report) {
  return "model " + report.model + " (" + report.algo + ", trained " +
         std::to_string(report.train_episodes) + " episodes, seed " +
         std::to_string(report.train_seed) + "); test seed " + std::to_string(report.report.seed) +
         "\n" + simulate_report_table(report.report);
}

}  // namespace uavnav::experiments
