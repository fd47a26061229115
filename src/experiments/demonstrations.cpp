#include "uavnav/experiments/demonstrations.hpp"

#include <algorithm>
#include <stdexcept>

#include "uavnav/core/parallel.hpp"
#include "uavnav/env/planner.hpp"
#include "uavnav/env/uav_env.hpp"

namespace uavnav::experiments {

DemonstrationTeacher::DemonstrationTeacher(const env::UavGame& game,
                                           std::vector<std::uint64_t> episode_seeds, int threads,
                                           const env::PlannerOptions& options)
    : game_(game),
      seeds_(std::move(episode_seeds)),
      threads_(threads),
      options_(options),
      live_(std::make_unique<env::RolloutPlanner>(options)),
      actions_(seeds_.size()) {}

DemonstrationTeacher::~DemonstrationTeacher() = default;

std::string DemonstrationTeacher::name() const { return live_->name(); }

void DemonstrationTeacher::play_from(std::size_t first) {
  run_workers(seeds_.size() - first, threads_, [&](IndexQueue& queue) {
    const auto planner = std::make_unique<env::RolloutPlanner>(options_);
    const std::unique_ptr<env::UavState> state = game_.new_state(seeds_[first]);
    for (std::size_t i; queue.claim(i);) {
      const std::size_t k = first + i;
      game_.reset(*state, seeds_[k]);
      planner->begin_episode(seeds_[k]);
      std::vector<int>& line = actions_[k];  // this worker's alone
      while (!state->is_terminal()) {
        const int action = planner->select_action(*state);
        line.push_back(action);
        state->apply_action(action);
      }
    }
  });
  played_ += static_cast<int>(seeds_.size() - first);
}

void DemonstrationTeacher::begin_episode(std::uint64_t episode_seed) {
  const auto it = std::find(seeds_.begin(), seeds_.end(), episode_seed);
  if (it == seeds_.end()) {
    current_ = nullptr;
    live_->begin_episode(episode_seed);
    return;
  }
  const auto k = static_cast<std::size_t>(it - seeds_.begin());
  // Played ahead from the first demonstration that begins (a resumed run skips the earlier);
  // an episode has at least one slot after reset, so an empty line is one not played yet.
  if (actions_[k].empty()) play_from(k);
  current_ = &actions_[k];
  next_ = 0;
}

int DemonstrationTeacher::select_action(const env::State& state) {
  if (current_ == nullptr) return live_->select_action(state);
  if (next_ >= current_->size() || state.time_slot() != static_cast<int>(next_)) {
    throw std::logic_error(
        "DemonstrationTeacher: the state is not the next one of the demonstration played ahead");
  }
  return (*current_)[next_++];
}

}  // namespace uavnav::experiments
