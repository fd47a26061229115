// `uavnav train` / `evaluate` on a small real scenario: reproducible directories, exact
// resume, model policies in simulate, and refusals of bad or mismatched models.
#include "uavnav/experiments/train.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "uavnav/core/atomic_file.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/env/uav_env.hpp"
#include "uavnav/experiments/agent_env.hpp"
#include "uavnav/experiments/config_io.hpp"
#include "uavnav/experiments/simulate.hpp"

namespace uavnav::experiments {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("uavnav_train_" + name);
  fs::remove_all(dir);
  return dir;
}

// A small scenario that trains in well under a second.
Config small_config() {
  Config c;
  c.scenario.num_points = 6;
  c.scenario.horizon_slots = 20;
  c.agent.learn_start_steps = 32;
  c.agent.epsilon_decay_episodes = 6;
  // The uavnav agent with every component on (prioritized replay: its priorities go into
  // checkpoints; demonstrations: the kept prefix too; labels: their expert actions), and a
  // memory sized for the test.
  c.agent_uavnav.learn_start_steps = 32;
  c.agent_uavnav.epsilon_decay_episodes = 6;
  c.agent_uavnav.replay_capacity = 500;
  c.agent_uavnav.hidden_units = 32;
  c.agent_uavnav.target = "double";
  c.agent_uavnav.head = "dueling";
  c.agent_uavnav.n_step = 3;
  c.agent_uavnav.replay = "prioritized";
  c.agent_uavnav.demo_episodes = 2;         // the planner's, kept in M (and in checkpoints)
  c.agent_uavnav.expert_label_rate = 0.25;  // the planner's labels, in checkpoints too
  return c;
}

TrainOptions options(const fs::path& dir, const std::string& algo, int episodes) {
  TrainOptions o;
  o.algo = algo;
  o.config = small_config();
  o.episodes = episodes;
  o.seed = 3;
  o.out_dir = dir.string();
  o.checkpoint_every = 2;
  return o;
}

std::string slurp(const fs::path& p) { return read_file(p.string()); }

TEST(Train, SameSeedGivesByteIdenticalDirectories) {
  for (const std::string algo : {"dqn-replay", "dqn", "uavnav"}) {
    const auto a = temp_dir("same_a_" + algo), b = temp_dir("same_b_" + algo);
    const TrainResult ra = train(options(a, algo, 5));
    train(options(b, algo, 5));
    EXPECT_TRUE(ra.finished);
    EXPECT_EQ(ra.episodes_done, 5);
    for (const char* f : {kModelFile, kTrainingCsv, kConfigFile, kCheckpointFile}) {
      EXPECT_EQ(slurp(a / f), slurp(b / f)) << algo << " " << f;
    }
    EXPECT_TRUE(fs::exists(a / kTimingJson));
    const std::string csv = slurp(a / kTrainingCsv);
    EXPECT_EQ(csv.rfind("episode,return,mean_aoi,mean_ee,epsilon,mean_loss\n", 0), 0u);
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6);
    // The config written is the one used, budget included.
    const Config written = config_from_toml(slurp(a / kConfigFile));
    EXPECT_EQ((algo == "uavnav" ? written.agent_uavnav : written.agent).train_episodes, 5);
  }
}

TEST(Train, ResumedRunEndsWithTheSameModel) {
  for (const std::string algo : {"dqn-replay", "dqn", "uavnav"}) {
    const auto whole = temp_dir("whole_" + algo), parts = temp_dir("parts_" + algo);
    train(options(whole, algo, 7));
    TrainOptions first = options(parts, algo, 7);
    first.stop_after = 3;  // "interrupted" after episode 3: last checkpoint at 3
    const TrainResult r1 = train(first);
    EXPECT_FALSE(r1.finished);
    EXPECT_FALSE(fs::exists(parts / kModelFile));
    TrainOptions second = options(parts, algo, 7);
    second.resume = true;
    const TrainResult r2 = train(second);
    EXPECT_EQ(r2.resumed_from, 3);
    EXPECT_TRUE(r2.finished);
    EXPECT_EQ(slurp(whole / kModelFile), slurp(parts / kModelFile)) << algo;
    EXPECT_EQ(slurp(whole / kTrainingCsv), slurp(parts / kTrainingCsv)) << algo;
    // Resuming with another configuration or seed is refused.
    TrainOptions other = options(parts, algo, 9);
    other.resume = true;
    (algo == "uavnav" ? other.config.agent_uavnav : other.config.agent).gamma = 0.5;
    EXPECT_THROW(train(other), ConfigError);
    other = options(parts, algo, 9);
    other.resume = true;
    other.seed = 4;
    EXPECT_THROW(train(other), ConfigError);
  }
}

TEST(Train, DemonstrationsPlayedAheadOnThreadsGiveTheSameBytes) {
  // The planner's demonstrations are played ahead (DemonstrationTeacher): on 1 or 3 threads,
  // and resumed in the middle of them, the run's bytes are the same.
  const auto one = temp_dir("demo_threads_1"), three = temp_dir("demo_threads_3"),
             parts = temp_dir("demo_threads_parts");
  const auto run = [](const fs::path& dir, int threads, int stop_after, bool resume) {
    TrainOptions o = options(dir, "uavnav", 6);
    o.config.agent_uavnav.demo_episodes = 4;
    o.threads = threads;
    o.stop_after = stop_after;
    o.resume = resume;
    return train(o);
  };
  run(one, 1, -1, false);
  run(three, 3, -1, false);
  EXPECT_FALSE(run(parts, 3, 2, false).finished);  // checkpoint at 2, inside the demonstrations
  EXPECT_EQ(run(parts, 2, -1, true).resumed_from, 2);
  for (const char* f : {kModelFile, kTrainingCsv, kCheckpointFile}) {
    EXPECT_EQ(slurp(one / f), slurp(three / f)) << f;
    EXPECT_EQ(slurp(one / f), slurp(parts / f)) << f;
  }
  TrainOptions bad = options(temp_dir("demo_threads_bad"), "uavnav", 2);
  bad.threads = -1;
  EXPECT_THROW(train(bad), ConfigError);
}

TEST(Train, DemoCandidatesSetTheTeachersRollouts) {
  // agent_uavnav.demo_candidates: 0 and planner.candidates are the same teacher (the same
  // training log, episode by episode); fewer candidates are another teacher (another log).
  // (The model file differs anyway: it carries the config text.)
  const auto run = [](const char* name, int demo_candidates) {
    const auto dir = temp_dir(name);
    TrainOptions o = options(dir, "uavnav", 4);
    o.config.agent_uavnav.demo_episodes = 3;
    o.config.agent_uavnav.demo_candidates = demo_candidates;
    o.threads = 1;
    train(o);
    return slurp(dir / kTrainingCsv);
  };
  const std::string planners = run("demo_cand_0", 0);
  EXPECT_EQ(run("demo_cand_16", Config().planner.candidates), planners);
  EXPECT_NE(run("demo_cand_1", 1), planners);
}

TEST(Train, ModelPolicyAndEvaluation) {
  const auto dir = temp_dir("policy");
  train(options(dir, "dqn-replay", 3));
  const env::UavGame game(small_config(), 3);
  auto policy = make_policy(dir.string(), game);
  EXPECT_EQ(policy->name(), "dqn-replay");
  const auto episodes = run_episodes(game, *policy, 3, 5);
  EXPECT_EQ(episodes.size(), 3u);
  const EvaluateReport r = evaluate(dir.string(), 4, 9);
  EXPECT_EQ(r.report.episodes, 4);
  EXPECT_EQ(r.train_seed, 3u);
  EXPECT_EQ(r.report.metrics.front().name, "cumulative_reward");
  EXPECT_EQ(r.report.metrics.front().value.n, 4);
  const auto j = nlohmann::json::parse(evaluate_report_json(r));
  EXPECT_EQ(j["command"], "evaluate");
  EXPECT_TRUE(j["metrics"].contains("cumulative_reward"));
  // Evaluation is deterministic and the test seed matters.
  const EvaluateReport again = evaluate(dir.string(), 4, 9);
  EXPECT_EQ(evaluate_report_json(again), evaluate_report_json(r));
  // On threads (each its own copy of the network), with the planner's gap too: the same.
  const EvaluateReport one = evaluate(dir.string(), 4, 9, {"planner"}, 1);
  const EvaluateReport three = evaluate(dir.string(), 4, 9, {"planner"}, 3);
  EXPECT_EQ(evaluate_report_json(three), evaluate_report_json(one));
  EXPECT_EQ(one.report.metrics.front().value.mean, r.report.metrics.front().value.mean);
  EXPECT_THROW(evaluate(dir.string(), 4, 9, {}, -1), ConfigError);
  // Another scenario shape, or another graph, is refused.
  Config bigger = small_config();
  bigger.scenario.num_points = 7;
  EXPECT_THROW(make_policy(dir.string(), env::UavGame(bigger, 3)), InputError);
  Config paper = small_config();
  paper.mdp.observation = "paper";
  EXPECT_THROW(make_policy(dir.string(), env::UavGame(paper, 3)), InputError);
  EXPECT_THROW(make_policy(dir.string(), env::UavGame(small_config(), 4)), InputError);
}

// Test-time search (--search-candidates): one candidate is the model alone, more never score
// below it on an episode, the report names it, threads do not change it, and a bad count is a
// ConfigError naming the option.
TEST(Train, SearchAtTestTime) {
  const auto dir = temp_dir("search");
  train(options(dir, "uavnav", 3));
  const EvaluateReport alone = evaluate(dir.string(), 4, 9);
  const EvaluateReport one = evaluate(dir.string(), 4, 9, {}, 1, 1);
  EXPECT_EQ(one.report.policy, "uavnav+search1");
  EXPECT_EQ(one.search_candidates, 1);
  for (std::size_t m = 0; m < alone.report.metrics.size(); ++m) {
    EXPECT_EQ(one.report.metrics[m].value.mean, alone.report.metrics[m].value.mean)
        << alone.report.metrics[m].name;
  }
  const EvaluateReport four = evaluate(dir.string(), 4, 9, {}, 1, 4);
  EXPECT_EQ(evaluate_report_json(evaluate(dir.string(), 4, 9, {}, 3, 4)),
            evaluate_report_json(four));
  EXPECT_EQ(nlohmann::json::parse(evaluate_report_json(four))["search_candidates"], 4);
  const env::UavGame game(small_config(), 3);
  auto model = make_policy(dir.string(), game);
  auto searching = with_search(make_policy(dir.string(), game), small_config(), 4);
  const auto own = run_episodes(game, *model, 6, 9);
  const auto searched = run_episodes(game, *searching, 6, 9);
  int better = 0;
  for (std::size_t k = 0; k < own.size(); ++k) {
    EXPECT_GE(searched[k].cumulative_reward, own[k].cumulative_reward) << "episode " << k;
    better += searched[k].cumulative_reward > own[k].cumulative_reward + 1e-9;
  }
  EXPECT_GT(better, 0);
  try {
    (void)evaluate(dir.string(), 4, 9, {}, 1, -1);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--search-candidates = -1"), std::string::npos);
  }
  EXPECT_THROW((void)evaluate(dir.string(), 4, 9, {}, 1, kMaxJointActions + 1), ConfigError);
}

// A model with a branching head acts through it: simulate and evaluate load it, its actions
// are in the agents' set, and its [agent_uavnav] section is fixed.
TEST(Train, BranchingModelActsThroughItsHead) {
  const auto dir = temp_dir("branching");
  TrainOptions o = options(dir, "uavnav", 3);
  o.config.agent_uavnav.head = "branching";
  train(o);
  const env::UavGame game(o.config, 3);
  auto policy = make_policy(dir.string(), game);
  EXPECT_EQ(policy->name(), "uavnav");
  auto state = game.new_initial_state(derive_seed(5, Stream::kTestEpisode, 0));
  std::vector<std::uint8_t> safe(game.num_distinct_actions());
  while (!state->is_terminal()) {
    const auto& uav = dynamic_cast<const env::UavState&>(*state);
    uav.safe_actions_mask(safe);
    const int a = policy->select_action(*state);
    ASSERT_EQ(safe[a], 1) << "slot " << state->time_slot();
    state->apply_action(a);
  }
  EXPECT_EQ(evaluate(dir.string(), 2, 9).report.metrics.front().value.n, 2);
  Config changed = o.config;
  changed.agent_uavnav.gamma = 0.5;
  EXPECT_THROW(make_policy(dir.string(), env::UavGame(changed, 3)), ConfigError);
}

// A model remembers agent.aoi_miss_ee_weight (its lookahead input depends on it); a model
// trained without it keeps the layout it always had.
TEST(Train, ModelLayoutCarriesTheAoiMissEeWeight) {
  Config c;
  c.scenario.num_points = 6;
  const env::UavGame game(c, 1);
  AgentConfig agent = uavnav_agent_defaults();
  agent.aoi_miss_ee_weight = 0.0;
  rl::ModelMeta meta;
  meta.layout = model_layout(game, agent, 1);
  EXPECT_FALSE(meta.layout.contains("aoi_miss_ee_weight"));
  EXPECT_EQ(model_view(meta, "m").aoi_miss_ee_weight, 0.0);
  agent.aoi_miss_ee_weight = 0.3;
  meta.layout = model_layout(game, agent, 1);
  EXPECT_EQ(model_view(meta, "m").aoi_miss_ee_weight, 0.3);
  meta.layout["aoi_miss_ee_weight"] = "0.3";
  EXPECT_THROW(model_view(meta, "m"), InputError);
}

struct CliResult {
  int status = -1;
  std::string out;
};

CliResult run_cli(const std::string& args) {
  const std::string command = std::string(UAVNAV_CLI_PATH) + " " + args + " 2>&1";
  CliResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    result.out.append(buffer.data(), n);
  }
  const int status = pclose(pipe);
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

TEST(TrainCli, TrainEvaluateSimulateAndRefusals) {
  const auto dir = temp_dir("cli");
  const std::string d = dir.string();
  const std::string small =
      " --points 6 --set scenario.horizon_slots=20 --set agent.learn_start_steps=32";
  const CliResult t = run_cli("train --algo dqn --episodes 3 --seed 2 --out " + d + small);
  ASSERT_EQ(t.status, 0) << t.out;
  EXPECT_NE(t.out.find("episode 3/3"), std::string::npos) << t.out;  // plain lines, no tty
  const CliResult e = run_cli("evaluate --model " + d + " --episodes 5 --seed 4 --json");
  ASSERT_EQ(e.status, 0) << e.out;
  const auto j = nlohmann::json::parse(e.out);
  EXPECT_EQ(j["algo"], "dqn");
  EXPECT_EQ(j["metrics"]["cumulative_reward"]["n"], 5);
  const CliResult s = run_cli("simulate --policy " + d + " --episodes 2 --seed 2" + small);
  EXPECT_EQ(s.status, 0) << s.out;
  const CliResult wrong = run_cli("simulate --policy " + d + " --episodes 2 --seed 2 --points 7");
  EXPECT_EQ(wrong.status, 2) << wrong.out;
  EXPECT_NE(wrong.out.find("was trained for"), std::string::npos) << wrong.out;
  // A corrupt model: exit status 2 and a clear message, no crash.
  std::string bytes = read_file((dir / kModelFile).string());
  bytes[bytes.size() / 2] ^= 0x10;
  write_file_atomic((dir / kModelFile).string(), bytes);
  const CliResult bad = run_cli("evaluate --model " + d);
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("checksum"), std::string::npos) << bad.out;
  write_file_atomic((dir / kModelFile).string(), bytes.substr(0, 100));
  const CliResult cut = run_cli("evaluate --model " + d);
  EXPECT_EQ(cut.status, 2) << cut.out;
  EXPECT_NE(cut.out.find("truncated"), std::string::npos) << cut.out;
  EXPECT_EQ(run_cli("train --algo ppo --out " + d).status, 2);
  const CliResult search = run_cli("evaluate --model " + d + " --search-candidates -3");
  EXPECT_EQ(search.status, 2) << search.out;
  EXPECT_NE(search.out.find("--search-candidates = '-3'"), std::string::npos) << search.out;
}

}  // namespace
}  // namespace uavnav::experiments
