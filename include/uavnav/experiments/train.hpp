// Training and evaluating the agents on the UAV environment (`uavnav train`, `uavnav
// evaluate`): composes env::UavGame with rl::DqnAgent / rl::Trainer, writes the model
// directory, checkpoints and resumes. docs/agents.md describes the directory and files.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "uavnav/core/config.hpp"
#include "uavnav/env/policy.hpp"
#include "uavnav/experiments/agent_env.hpp"
#include "uavnav/experiments/simulate.hpp"
#include "uavnav/rl/model_file.hpp"
#include "uavnav/rl/trainer.hpp"

namespace uavnav::env {
class UavGame;
}

namespace uavnav::experiments {

// Files of a model directory.
inline constexpr const char* kModelFile = "model.uavnav";            // theta, for testing
inline constexpr const char* kCheckpointFile = "checkpoint.uavnav";  // to resume training
inline constexpr const char* kConfigFile = "config.toml";            // the full config used
inline constexpr const char* kTrainingCsv = "training.csv";          // one row per episode
inline constexpr const char* kTimingJson = "timing.json";  // wall-clock (not reproducible)

// The one training setup of `uavnav train` and `uavnav reproduce` (Algorithm 1, step 2): the
// agent's view of the environment (agent_view), the DQN agent and rl::Trainer, built from the
// game's config section of the algorithm ([agent], or [agent_uavnav] for uavnav) with
// train_episodes set to the budget. Every budget-dependent
// schedule is a config key applied in rl (agent.epsilon_decay_max_fraction); nothing here
// changes the config.
class AgentTraining {
 public:
  // `threads`: for the planner's demonstration episodes (DemonstrationTeacher); 0 = all
  // cores. The trained bits do not depend on it.
  AgentTraining(const env::UavGame& game, const std::string& algo, int episodes, std::uint64_t seed,
                int threads = 1);
  AgentTraining(const AgentTraining&) = delete;
  AgentTraining& operator=(const AgentTraining&) = delete;

  // Training episode `episode` (0-based); throws rl::TrainingDiverged.
  rl::EpisodeStats run_episode(int episode) { return trainer_.run_episode(episode); }
  // The environment state of the episode just played (its metrics).
  const env::UavState& state() const;
  rl::DqnAgent& agent() { return agent_; }
  const env::AgentView& view() const { return view_; }
  const AgentConfig& config() const { return config_; }

 private:
  AgentConfig config_;
  env::AgentView view_;
  env::AgentGame agent_game_;
  rl::DqnAgent agent_;
  // The planner, when agent.demo_episodes or agent.expert_label_rate > 0 (a
  // DemonstrationTeacher), else none.
  std::unique_ptr<env::Policy> teacher_;
  rl::Trainer trainer_;
};

struct TrainOptions {
  std::string algo = "dqn-replay";  // "dqn-replay" | "dqn" | "uavnav"
  Config config;                    // the algo's train_episodes is set to the episode budget
  int episodes = 0;                 // 0: the algo's section's train_episodes
  std::uint64_t seed = 1;           // scenario graph, network init and all training streams
  std::string out_dir;
  bool resume = false;  // continue from out_dir/checkpoint.uavnav when present
  // Replace a run already in out_dir (a finished model or a checkpoint); without it, and
  // without resume, such a directory is refused: two runs' files never sit side by side.
  bool overwrite = false;
  int checkpoint_every = 0;     // episodes between checkpoints (and at the end); 0: auto
  int stop_after = -1;          // stop after this many episodes in this call (tests)
  int threads = 0;              // for the demonstrations (AgentTraining); 0: all cores
  std::ostream* log = nullptr;  // progress; nullptr: silent
  bool progress_bar = false;    // a bar redrawn in place (a terminal), else plain lines
};

struct TrainResult {
  int episodes_done = 0;        // in total, resumed ones included
  bool finished = false;        // reached the episode budget; model.uavnav written
  int resumed_from = -1;        // episode the run resumed at, or -1
  double wall_s = 0.0;          // this call
  std::vector<double> returns;  // per episode, all episodes so far
};

// Algorithm 1, step 2. Writes out_dir/{config.toml, training.csv, checkpoint.uavnav,
// model.uavnav, timing.json}. Throws ConfigError / InputError.
TrainResult train(const TrainOptions& options);

// The command's check before train(): a key of the agent section that `algo` does not read
// ([agent] for uavnav, [agent_uavnav] for dqn-replay and dqn), set away from its default,
// would be ignored in silence, so it is refused with a ConfigError naming the section that is
// read (docs/reliability.md, promise 12). A full config file carries both sections at their
// defaults, which passes.
void refuse_unread_agent_keys(const Config& config, const std::string& algo);

// The observation and action layout of `game` as stored in a model (plus a fingerprint of the
// trajectory graph), and the check that a model fits a game (InputError naming both).
nlohmann::json model_layout(const env::UavGame& game, const AgentConfig& agent,
                            std::uint64_t graph_seed);
void check_model_fits(const rl::ModelMeta& meta, const env::UavGame& game,
                      const std::string& source);

// How a model sees the environment (layout.action_set, reward_shaping, features);
// InputError if absent or unknown.
env::AgentView model_view(const rl::ModelMeta& meta, const std::string& source);
// The output head a model was trained with (its config's agent.head, over the game's action
// factors); InputError when it does not fit the network.
rl::QHead model_head(const rl::ModelMeta& meta, const env::UavGame& game,
                     const std::string& source);

// The model file of a model directory (DIR/model.uavnav), or the path itself if a file.
std::string model_file_path(const std::string& dir_or_file);
// True when `spec` names a model directory or file (for make_policy).
bool is_model_spec(const std::string& spec);

// A trained model acting greedily on Q (Alg. 1, step 3), checked against `game`.
std::unique_ptr<env::Policy> load_model_policy(const std::string& dir_or_file,
                                               const env::UavGame& game);

// `uavnav evaluate`: the model's own scenario (its config and training seed's graph), test
// episodes derive_seed(seed, Stream::kTestEpisode, k), disjoint from training's
// Stream::kTrainEpisode ones. report.seed is the test seed; report.gaps pairs the model with
// each of gap_references (simulate.hpp) on the same episodes.
// With search_candidates > 0 the model searches at test time (agent_env.hpp, with_search):
// report.policy is then search_policy_name(algo, search_candidates).
struct EvaluateReport {
  SimulateReport report;
  std::string model;  // the model file
  std::string algo;
  std::uint64_t train_seed = 0;
  std::int64_t train_episodes = 0;
  int search_candidates = 0;
};
EvaluateReport evaluate(const std::string& model_dir, int episodes, std::uint64_t seed,
                        const std::vector<std::string>& gap_references = {}, int threads = 1,
                        int search_candidates = 0);
std::string evaluate_report_json(const EvaluateReport& report);
std::string evaluate_report_table(const EvaluateReport& report);

}  // namespace uavnav::experiments
