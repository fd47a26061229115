// `uavnav train` (Algorithm 1, step 2): the one training setup (AgentTraining) and the
// training command with its directory (model, config, training.csv, timing.json, resume).
// Model directories are in model_dir.cpp, `uavnav evaluate` in evaluate.cpp.
#include "uavnav/experiments/train.hpp"

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "uavnav/core/atomic_file.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/env/uav_env.hpp"
#include "uavnav/experiments/agent_env.hpp"
#include "uavnav/experiments/config_io.hpp"
#include "uavnav/experiments/demonstrations.hpp"
#include "uavnav/rl/config_rules.hpp"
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

std::string csv_row(const rl::EpisodeStats& s, const env::EpisodeMetrics& m) {
  return std::to_string(s.episode) + "," + fmt(m.cumulative_reward) + "," +
         fmt(m.mean_normalised_aoi) + "," + fmt(m.mean_normalised_ee) + "," + fmt(s.epsilon) + "," +
         fmt(s.mean_loss) + "\n";
}

// The config as stored in a model, with the budget normalised so that a resumed run with a
// larger --episodes still matches its checkpoint.
std::string config_key(Config config) {
  config.agent.train_episodes = 1;
  config.agent_uavnav.train_episodes = 1;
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

namespace {
// The planner as the teacher (its rollouts cut to the agent's demo_candidates, if set), with
// the seeds of the demonstration episodes.
std::unique_ptr<env::Policy> make_teacher(const env::UavGame& game, const AgentConfig& config,
                                          std::uint64_t seed, int threads) {
  if (!taught_by_planner(config)) return nullptr;
  std::vector<std::uint64_t> seeds;
  for (int e = 0; e < std::min(config.demo_episodes, config.train_episodes); ++e) {
    seeds.push_back(rl::training_episode_seed(seed, e));
  }
  env::PlannerOptions options = env::planner_options(game.config());
  if (config.demo_candidates > 0) options.candidates = config.demo_candidates;
  return std::make_unique<DemonstrationTeacher>(game, std::move(seeds), threads, options);
}
}  // namespace

AgentTraining::AgentTraining(const env::UavGame& game, const std::string& algo, int episodes,
                             std::uint64_t seed, int threads)
    : config_([&] {
        AgentConfig c = rl::agent_config(game.config(), rl::parse_algo(algo));
        c.train_episodes = episodes;
        return c;
      }()),
      view_(env::agent_view(config_)),
      agent_game_(game, view_),
      agent_(rl::parse_algo(algo), config_, agent_game_.observation_size(),
             game.num_distinct_actions(), seed, agent_game_.action_factors(),
             agent_game_.action_prior_offset()),
      teacher_(make_teacher(game, config_, seed, threads)),
      trainer_(agent_game_, agent_, seed, teacher_.get()) {}

const env::UavState& AgentTraining::state() const {
  return env::UavState::of(trainer_.state(), "AgentTraining");
}

namespace {

// A fresh run into `dir`: a run already there (a finished model, or a checkpoint to resume)
// is refused unless `overwrite`; with it, the old run's files are removed before the new run
// writes any, the model first, so an interruption leaves the old run's files without its
// model, or nothing: never two runs' files side by side.
void clear_previous_run(const fs::path& dir, bool overwrite) {
  const bool has_model = fs::exists(dir / kModelFile);
  const bool has_checkpoint = fs::exists(dir / kCheckpointFile);
  if ((has_model || has_checkpoint) && !overwrite) {
    throw ConfigError("--out '" + dir.string() + "' holds " +
                      (has_model ? "a finished model (" + std::string(kModelFile) + ")"
                                 : "an unfinished run (" + std::string(kCheckpointFile) + ")") +
                      "; pass --resume to continue that run, --overwrite to replace it, or "
                      "choose another directory");
  }
  for (const char* name : {kModelFile, kTimingJson, kCheckpointFile, kTrainingCsv, kConfigFile}) {
    std::error_code ec;
    fs::remove(dir / name, ec);
    if (ec) throw RunError("cannot remove '" + (dir / name).string() + "': " + ec.message());
  }
}

}  // namespace

void refuse_unread_agent_keys(const Config& config, const std::string& algo_name) {
  const rl::Algo algo = rl::parse_algo(algo_name);
  const std::string read = rl::agent_section(algo);
  const std::string unread = algo == rl::Algo::kUavnav ? "agent" : "agent_uavnav";
  const nlohmann::json mine = config_to_json(config)[unread];
  const nlohmann::json defaults = config_to_json(Config{})[unread];
  for (const auto& [key, value] : mine.items()) {
    if (defaults.contains(key) && defaults[key] == value) continue;
    throw ConfigError(unread + "." + key + " = " + value.dump() + ": --algo " + algo_name +
                      " reads [" + read + "], not [" + unread + "]; set " + read + "." + key +
                      " instead, or leave " + unread + ".* at its defaults");
  }
}

TrainResult train(const TrainOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const rl::Algo algo = rl::parse_algo(o.algo);
  if (o.out_dir.empty()) throw ConfigError("--out: a directory is required");
  Config config = o.config;
  AgentConfig& agent_section = algo == rl::Algo::kUavnav ? config.agent_uavnav : config.agent;
  const int episodes = o.episodes > 0 ? o.episodes : agent_section.train_episodes;
  if (episodes < 1) throw ConfigError("--episodes must be >= 1");
  if (o.checkpoint_every < 0) throw ConfigError("--checkpoint-every must be >= 0 (0: auto)");
  // Auto: every 25 episodes, but at most about 4 checkpoints a run: a checkpoint holds the
  // replay memory (114 MB for the uavnav agent's; 16 of them cost 24 s against its 33 s of
  // training), and resuming redoes at most a quarter of the run.
  const int checkpoint_every =
      o.checkpoint_every > 0 ? o.checkpoint_every : std::max(25, (episodes + 3) / 4);
  agent_section.train_episodes = episodes;
  validate_config(config);
  rl::validate_agent_config(agent_section, algo);
  rl::check_demonstrations_fit(rl::agent_section(algo), agent_section,
                               config.scenario.horizon_slots);

  const fs::path dir(o.out_dir);
  const DirectoryLock lock(o.out_dir);  // one writer per model directory
  remove_stale_temp_files(o.out_dir);
  if (!o.resume || !fs::exists(dir / kCheckpointFile)) clear_previous_run(dir, o.overwrite);
  const env::UavGame game(config, o.seed);
  if (o.threads < 0) throw ConfigError("--threads must be >= 0 (0: all cores)");
  AgentTraining training(game, o.algo, episodes, o.seed, o.threads);
  rl::DqnAgent& agent = training.agent();
  rl::ModelMeta meta;
  meta.algo = rl::algo_name(algo);
  meta.layer_sizes = agent.online().layer_sizes();
  meta.layout = model_layout(game, agent_section, o.seed);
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
    if ((e + 1) % checkpoint_every == 0 && e + 1 < episodes) save_progress(e + 1);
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

}  // namespace uavnav::experiments
