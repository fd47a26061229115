// `uavnav train` and `uavnav evaluate`: the learning agents (docs/agents.md).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "config_options.hpp"
#include "uavnav/experiments/train.hpp"

namespace uavnav::cli {
namespace {

struct TrainArgs {
  std::string algo = "dqn-replay";
  int points = 0;
  int episodes = 0;
  std::uint64_t seed = 1;
  std::string out;
  bool resume = false;
  bool overwrite = false;
  int checkpoint_every = 0;
  int threads = 0;
  bool quiet = false;
  ConfigOptions config;
};

void run_train(const TrainArgs& args) {
  experiments::TrainOptions o;
  o.algo = args.algo;
  o.config = args.config.build(args.points);
  o.episodes = args.episodes;
  o.seed = args.seed;
  o.out_dir = args.out;
  o.resume = args.resume;
  o.overwrite = args.overwrite;
  o.checkpoint_every = args.checkpoint_every;
  o.threads = args.threads;
  o.log = args.quiet ? nullptr : &std::cerr;
  o.progress_bar = isatty(fileno(stderr)) != 0;
  experiments::refuse_unread_agent_keys(o.config, o.algo);
  const experiments::TrainResult r = experiments::train(o);
  std::cout << "trained " << args.algo << " for " << r.episodes_done << " episodes in " << r.wall_s
            << " s: " << args.out << "/" << experiments::kModelFile << "\n";
}

struct EvaluateArgs {
  std::string model;
  int episodes = 100;
  std::uint64_t seed = 1;
  bool json = false;
  std::string gap = "none";
  int threads = 0;
  int search_candidates = 0;
};

}  // namespace

void register_agent_commands(CLI::App& app) {
  auto t = std::make_shared<TrainArgs>();
  CLI::App* train = app.add_subcommand(
      "train", "Train a DQN agent (Algorithm 1, step 2) and write a model directory");
  train
      ->add_option("--algo", t->algo,
                   "dqn-replay (the paper's proposal) | dqn (its baseline) | uavnav (Double DQN, "
                   "dueling, n-step, prioritized replay; section [agent_uavnav])")
      ->check(CLI::IsMember({"dqn-replay", "dqn", "uavnav"}))
      ->capture_default_str();
  train->add_option("--points", t->points, "|P|: overrides scenario.num_points")
      ->check(CLI::Range(2, 1000));
  train
      ->add_option("--episodes", t->episodes,
                   "training episodes (default: agent.train_episodes of the config)")
      ->check(CLI::Range(1, 100000000));
  add_seed_option(train, t->seed, "run seed: graph, network init, training episodes");
  train->add_option("--out", t->out, "output directory (model, config, training.csv)")->required();
  train->add_flag("--resume", t->resume, "continue from DIR/checkpoint.uavnav if present");
  train
      ->add_flag("--overwrite", t->overwrite,
                 "replace the run already in DIR (its model or checkpoint); without it such a "
                 "DIR is refused")
      ->excludes("--resume");
  train
      ->add_option("--checkpoint-every", t->checkpoint_every,
                   "episodes between checkpoints; 0 = auto: 25, or episodes / 4 when more")
      ->check(CLI::Range(0, 100000000))
      ->capture_default_str();
  add_threads_option(train, t->threads,
                     "the planner's demonstration episodes (agent.demo_episodes)");
  train->add_flag("--quiet", t->quiet, "no progress output");
  add_config_options(train, t->config);
  train->callback([t] { run_train(*t); });

  auto e = std::make_shared<EvaluateArgs>();
  CLI::App* evaluate = app.add_subcommand(
      "evaluate",
      "Test a trained model greedily (Algorithm 1, step 3) on its scenario; metrics with 95% CI");
  evaluate->add_option("--model", e->model, "model directory written by `uavnav train`")
      ->required();
  evaluate->add_option("--episodes", e->episodes, "test episodes")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  add_seed_option(evaluate, e->seed, "test seed (test episodes are disjoint from training)");
  evaluate->add_flag("--json", e->json, "print JSON instead of a table");
  add_gap_option(evaluate, e->gap);
  add_threads_option(evaluate, e->threads, "the test episodes (and the --gap references')");
  evaluate
      ->add_option("--search-candidates", e->search_candidates,
                   "test-time search: the rollout planner ([planner]) tries this many joint "
                   "actions per decision, the model's choice first, and the model finishes "
                   "every line; 0 = the model alone")
      ->check(decimal_digits("--search-candidates"))
      ->capture_default_str();
  evaluate->callback([e] {
    const experiments::EvaluateReport r = experiments::evaluate(
        e->model, e->episodes, e->seed, experiments::parse_gap_references(e->gap), e->threads,
        e->search_candidates);
    std::cout << (e->json ? experiments::evaluate_report_json(r)
                          : experiments::evaluate_report_table(r));
  });
}

}  // namespace uavnav::cli
