#include "uavnav/rl/replay.hpp"

#include <algorithm>
#include <stdexcept>

namespace uavnav::rl {

Batch::Batch(int obs_size, int max_batch)
    : obs(Eigen::MatrixXf::Zero(obs_size, max_batch)),
      actions(max_batch, 0),
      rewards(Eigen::VectorXf::Zero(max_batch)),
      next_values(Eigen::VectorXf::Zero(max_batch)),
      done(max_batch, 0) {}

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
}

int ReplayMemory::push(std::span<const float> obs, int action, float reward,
                       std::span<const float> next_obs, std::span<const std::uint8_t> next_mask,
                       bool done) {
  const int i = next_;
  std::copy(obs.begin(), obs.end(), obs_.col(i).data());
  std::copy(next_obs.begin(), next_obs.end(), next_obs_.col(i).data());
  actions_[i] = action;
  rewards_[i] = reward;
  next_values_[i] = 0.0f;
  done_[i] = done ? 1 : 0;
  std::copy(next_mask.begin(), next_mask.end(),
            next_masks_.begin() + static_cast<std::ptrdiff_t>(i) * num_actions_);
  next_ = (next_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
  return i;
}

void ReplayMemory::gather(int i, int j, Batch& out) const {
  out.obs.col(j) = obs_.col(i);
  out.actions[j] = actions_[i];
  out.rewards[j] = rewards_[i];
  out.next_values[j] = next_values_[i];
  out.done[j] = done_[i];
}

void ReplayMemory::sample(Rng& rng, int n, Batch& out) const {
  for (int j = 0; j < n; ++j) {
    gather(static_cast<int>(rng.uniform_int(static_cast<std::uint32_t>(size_))), j, out);
  }
  out.size = n;
}

void ReplayMemory::set_position(int size, int next) {
  if (size < 0 || size > capacity_ || next < 0 || next >= capacity_) {
    throw std::invalid_argument("ReplayMemory::set_position out of range");
  }
  size_ = size;
  next_ = next;
}

}  // namespace uavnav::rl
