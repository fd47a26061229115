#include "uavnav/rl/replay.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace uavnav::rl {

Batch::Batch(int obs_size, int max_batch)
    : obs(Eigen::MatrixXf::Zero(obs_size, max_batch)),
      actions(max_batch, 0),
      rewards(Eigen::VectorXf::Zero(max_batch)),
      next_values(Eigen::VectorXf::Zero(max_batch)),
      done(max_batch, 0),
      slots(max_batch, 0),
      experts(max_batch, -1),
      weights(Eigen::VectorXf::Ones(max_batch)) {}

ReplayMemory::ReplayMemory(int capacity, int obs_size, int num_actions)
    : capacity_(capacity), obs_size_(obs_size), num_actions_(num_actions) {
  if (capacity <= 0 || obs_size <= 0 || num_actions <= 0) {
    throw std::invalid_argument("ReplayMemory: capacity, obs_size and num_actions must be > 0");
  }
  obs_ = Eigen::MatrixXf::Zero(obs_size, capacity);
  next_obs_ = Eigen::MatrixXf::Zero(obs_size, capacity);
  actions_.assign(capacity, 0);
  rewards_ = Eigen::VectorXf::Zero(capacity);
  next_values_ = Eigen::VectorXf::Zero(capacity);
  done_.assign(capacity, 0);
  next_masks_.assign(static_cast<std::size_t>(num_actions) * capacity, 0);
  experts_.assign(capacity, -1);
}

int ReplayMemory::push(std::span<const float> obs, int action, float reward,
                       std::span<const float> next_obs, std::span<const std::uint8_t> next_mask,
                       bool done, int expert) {
  if (expert < -1 || expert >= num_actions_) {
    throw std::invalid_argument("ReplayMemory::push: expert action out of range");
  }
  const int i = next_;
  std::copy(obs.begin(), obs.end(), obs_.col(i).data());
  std::copy(next_obs.begin(), next_obs.end(), next_obs_.col(i).data());
  actions_[i] = action;
  rewards_[i] = reward;
  next_values_[i] = 0.0f;
  done_[i] = done ? 1 : 0;
  experts_[i] = expert;
  std::copy(next_mask.begin(), next_mask.end(),
            next_masks_.begin() + static_cast<std::ptrdiff_t>(i) * num_actions_);
  next_ = next_ + 1 == capacity_ ? kept_ : next_ + 1;  // the kept prefix is never overwritten
  size_ = std::min(size_ + 1, capacity_);
  if (prioritized()) tree_->set(i, max_priority_);
  return i;
}

void ReplayMemory::gather(int i, int j, Batch& out) const {
  out.slots[j] = i;
  out.obs.col(j) = obs_.col(i);
  out.actions[j] = actions_[i];
  out.rewards[j] = rewards_[i];
  out.next_values[j] = next_values_[i];
  out.done[j] = done_[i];
  out.experts[j] = experts_[i];
}

void ReplayMemory::sample(Rng& rng, int n, Batch& out) const {
  for (int j = 0; j < n; ++j) {
    gather(static_cast<int>(rng.uniform_int(static_cast<std::uint32_t>(size_))), j, out);
  }
  out.size = n;
  out.weighted = false;
}

void ReplayMemory::enable_priorities() {
  if (prioritized()) return;
  tree_ = std::make_unique<SumTree>(capacity_);
  for (int i = 0; i < size_; ++i) tree_->set(i, max_priority_);
}

void ReplayMemory::sample_prioritized(Rng& rng, int n, double beta, Batch& out) const {
  if (!prioritized()) throw std::logic_error("sample_prioritized: priorities not enabled");
  const double total = tree_->total();
  const double segment = total / n;
  double max_weight = 0.0;
  for (int j = 0; j < n; ++j) {
    const int i = tree_->find((j + rng.uniform()) * segment);
    gather(i, j, out);
    // (size P(i))^-beta with P(i) = p_i / total.
    const double w = std::pow(static_cast<double>(size_) * tree_->priority(i) / total, -beta);
    out.weights[j] = static_cast<float>(w);
    max_weight = std::max(max_weight, w);
  }
  for (int j = 0; j < n; ++j) {
    out.weights[j] = static_cast<float>(out.weights[j] / max_weight);
  }
  out.size = n;
  out.weighted = true;
}

void ReplayMemory::set_priority(int slot, double td_error_abs, double alpha, double epsilon) {
  const auto p = static_cast<float>(std::pow(td_error_abs + epsilon, alpha));
  tree_->set(slot, p);
  max_priority_ = std::max(max_priority_, p);
}

void ReplayMemory::restore_priorities(std::span<const float> priorities, float max_priority) {
  if (!prioritized() || static_cast<int>(priorities.size()) != size_) {
    throw std::invalid_argument("restore_priorities: not prioritized or wrong size");
  }
  tree_->clear();
  for (int i = 0; i < size_; ++i) tree_->set(i, priorities[i]);
  max_priority_ = max_priority;
}

void ReplayMemory::set_position(int size, int next, int kept) {
  if (size < 0 || size > capacity_ || next < 0 || next >= capacity_ || kept < 0 || kept > size ||
      kept >= capacity_ || (kept > 0 && next < kept && size == capacity_)) {
    throw std::invalid_argument("ReplayMemory::set_position out of range");
  }
  size_ = size;
  next_ = next;
  kept_ = kept;
}

void ReplayMemory::keep_first(int count) {
  if (count < 0 || count != size_ || count >= capacity_ || next_ != size_) {
    throw std::invalid_argument(
        "ReplayMemory::keep_first: the kept slots must be all the memory holds, before it wraps, "
        "with room left");
  }
  kept_ = count;
  // A demonstration's expert action is its own.
  std::copy(actions_.begin(), actions_.begin() + count, experts_.begin());
}

}  // namespace uavnav::rl
