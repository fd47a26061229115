#include "uavnav/rl/trainer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace uavnav::rl {

std::uint64_t training_episode_seed(std::uint64_t seed, int episode) {
  return derive_seed(seed, Stream::kTrainEpisode, static_cast<std::uint64_t>(episode));
}

Trainer::Trainer(const env::Game& game, DqnAgent& agent, std::uint64_t seed, env::Policy* teacher)
    : game_(game),
      agent_(agent),
      seed_(seed),
      teacher_(teacher),
      state_(game.new_initial_state(training_episode_seed(seed, 0))),
      obs_(game.observation_size()),
      next_obs_(game.observation_size()),
      mask_(game.num_distinct_actions()),
      next_mask_(game.num_distinct_actions()) {
  if (taught_by_planner(agent.config()) && teacher == nullptr) {
    throw std::invalid_argument(
        "Trainer: agent.demo_episodes > 0 or agent.expert_label_rate > 0 needs a teacher policy");
  }
}

EpisodeStats Trainer::run_episode(int episode) {
  const auto e = static_cast<std::uint64_t>(episode);
  Rng explore(derive_seed(seed_, Stream::kExploration, e));
  Rng replay(derive_seed(seed_, Stream::kReplay, e));
  EpisodeStats stats;
  stats.episode = episode;
  stats.epsilon = epsilon_at(agent_.config(), episode);
  agent_.begin_episode(episode);
  const std::uint64_t episode_seed = training_episode_seed(seed_, episode);
  const int demo_episodes = agent_.config().demo_episodes;
  stats.demonstration = episode < demo_episodes;
  if (stats.demonstration) teacher_->begin_episode(episode_seed);
  // DAgger-style labels of the agent's own states (none in a demonstration episode).
  const double label_rate = stats.demonstration ? 0.0 : agent_.config().expert_label_rate;
  Rng labels(derive_seed(seed_, Stream::kExpertLabel, e));
  game_.reset(*state_, episode_seed);
  state_->observation(obs_);
  state_->legal_actions_mask(mask_);
  double loss_sum = 0.0;
  while (!state_->is_terminal()) {
    // Alg. 1 line 8, or the teacher's move (which must be in the agent's set).
    const int a = stats.demonstration ? teacher_->select_action(*state_)
                                      : agent_.select_action(obs_, mask_, stats.epsilon, explore);
    const auto in_agents_set = [&](int x) {
      return x >= 0 && x < static_cast<int>(mask_.size()) &&
             mask_[static_cast<std::size_t>(x)] != 0;
    };
    if (!in_agents_set(a)) {
      throw std::logic_error("Trainer: the teacher chose an action outside the agent's set");
    }
    int expert = -1;  // a demonstration is its own expert action (end_demonstrations)
    if (label_rate > 0.0 && labels.uniform() < label_rate) {
      // A fresh search from this state: the teacher's plan of an earlier label does not apply.
      teacher_->begin_episode(episode_seed);
      expert = teacher_->select_action(*state_);
      if (!in_agents_set(expert)) {
        throw std::logic_error("Trainer: the teacher's label is outside the agent's set");
      }
      ++stats.labels;
    }
    const double r = state_->apply_action(a);  // line 9
    const bool done = state_->is_terminal();
    state_->observation(next_obs_);
    if (done) {
      std::fill(next_mask_.begin(), next_mask_.end(), 0);
    } else {
      state_->legal_actions_mask(next_mask_);
    }
    double loss = 0.0;
    if (agent_.observe(obs_, a, r, next_obs_, next_mask_, done, replay, &loss,
                       expert)) {  // 10-14
      loss_sum += loss;
      ++stats.updates;
    }
    stats.episode_return += r;
    ++stats.steps;
    std::swap(obs_, next_obs_);
    std::swap(mask_, next_mask_);
  }
  if (stats.demonstration && episode + 1 == demo_episodes) agent_.end_demonstrations();
  stats.mean_loss = stats.updates > 0 ? loss_sum / stats.updates : 0.0;
  if (!std::isfinite(stats.mean_loss) || !agent_.online().params().allFinite()) {
    const AgentConfig& c = agent_.config();
    const std::string k = agent_section(agent_.algo()) + ".";  // the section this agent reads
    throw TrainingDiverged("training diverged in episode " + std::to_string(episode + 1) +
                           " (non-finite loss or weights; " + k + "optimizer = " + c.optimizer +
                           ", " + k + "loss = " + c.loss + ", " + k +
                           "learning_rate = " + std::to_string(c.learning_rate) +
                           "): no model is written; lower " + k + "learning_rate or use " + k +
                           "loss = huber with " + k + "optimizer = adam");
  }
  return stats;
}

double greedy_return(const env::Game& game, DqnAgent& agent, int episodes, std::uint64_t seed,
                     Stream stream) {
  auto state = game.new_initial_state(derive_seed(seed, stream, 0));
  std::vector<float> obs(game.observation_size());
  std::vector<std::uint8_t> mask(game.num_distinct_actions());
  double total = 0.0;
  for (int k = 0; k < episodes; ++k) {
    game.reset(*state, derive_seed(seed, stream, static_cast<std::uint64_t>(k)));
    while (!state->is_terminal()) {
      state->observation(obs);
      state->legal_actions_mask(mask);
      total += state->apply_action(agent.greedy_action(obs, mask));
    }
  }
  return total / episodes;
}

}  // namespace uavnav::rl
