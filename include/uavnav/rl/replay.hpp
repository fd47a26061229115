// Experience replay memory M of Algorithm 1 (lines 9-10): a ring buffer of transitions
// (s, a, R, s', mask(s'), done) with uniform sampling, eq. (27)'s U(M). Storage is allocated
// once at construction; push and sample do not allocate.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "uavnav/core/random.hpp"

namespace uavnav::rl {

// A minibatch in column layout (batch as columns), sized for at most max_batch samples.
struct Batch {
  Batch(int obs_size, int num_actions, int max_batch);
  Eigen::MatrixXf obs;                   // obs_size x max_batch
  Eigen::MatrixXf next_obs;              // obs_size x max_batch
  std::vector<int> actions;              // max_batch
  Eigen::VectorXf rewards;               // max_batch
  std::vector<std::uint8_t> done;        // max_batch
  std::vector<std::uint8_t> next_masks;  // num_actions x max_batch, column j = mask of s'_j
  int size = 0;                          // samples filled
};

class ReplayMemory {
 public:
  ReplayMemory(int capacity, int obs_size, int num_actions);

  int capacity() const { return capacity_; }
  int size() const { return size_; }
  int obs_size() const { return obs_size_; }
  int num_actions() const { return num_actions_; }
  // Slot the next push writes (the oldest transition once full).
  int next_index() const { return next_; }

  // Stores a transition, overwriting the oldest when full.
  void push(std::span<const float> obs, int action, float reward, std::span<const float> next_obs,
            std::span<const std::uint8_t> next_mask, bool done);

  // n indices uniform with replacement over the stored transitions (n draws of rng), gathered
  // into `out`. Requires size() > 0 and n <= out's max batch.
  void sample(Rng& rng, int n, Batch& out) const;
  // Copies the transition at slot i into column j of `out` (does not change out.size).
  void gather(int i, int j, Batch& out) const;

  // Raw storage, slot-indexed, for checkpoints.
  Eigen::MatrixXf& obs() { return obs_; }
  Eigen::MatrixXf& next_obs() { return next_obs_; }
  std::vector<int>& actions() { return actions_; }
  Eigen::VectorXf& rewards() { return rewards_; }
  std::vector<std::uint8_t>& done() { return done_; }
  std::vector<std::uint8_t>& next_masks() { return next_masks_; }
  // Restores the ring position after the storage was filled from a checkpoint.
  void set_position(int size, int next);

 private:
  int capacity_, obs_size_, num_actions_;
  int size_ = 0;
  int next_ = 0;
  Eigen::MatrixXf obs_, next_obs_;
  std::vector<int> actions_;
  Eigen::VectorXf rewards_;
  std::vector<std::uint8_t> done_;
  std::vector<std::uint8_t> next_masks_;
};

}  // namespace uavnav::rl
