// Experience replay memory M of Algorithm 1 (lines 9-10): a ring buffer of transitions
// (s, a, R, s', mask(s'), done) with uniform sampling, eq. (27)'s U(M). Storage is allocated
// once at construction; push and sample do not allocate.
//
// Each slot also holds its bootstrap value v = (1 - done) max_{a' valid in s'} Q(s', a';
// theta^-) of eq. (25). theta^- only changes at a target sync, so the agent computes v once
// when a transition is stored and refreshes every slot after each sync, instead of running
// the target network over every minibatch: the same targets, far less work.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "uavnav/core/random.hpp"
#include "uavnav/rl/sum_tree.hpp"

namespace uavnav::rl {

// A minibatch in column layout (batch as columns), sized for at most max_batch samples.
struct Batch {
  Batch(int obs_size, int max_batch);
  Eigen::MatrixXf obs;             // obs_size x max_batch
  std::vector<int> actions;        // max_batch
  Eigen::VectorXf rewards;         // max_batch
  Eigen::VectorXf next_values;     // max_batch, bootstrap value v of each sample
  std::vector<std::uint8_t> done;  // max_batch
  std::vector<int> slots;          // max_batch, the memory slot of each sample
  std::vector<int> experts;        // max_batch, the expert's action at s (-1: none)
  Eigen::VectorXf weights;         // max_batch, importance weights (prioritized draws only)
  bool weighted = false;           // weights apply
  int size = 0;                    // samples filled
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

  // Stores a transition, overwriting the oldest when full; returns its slot. Its bootstrap
  // value is 0 until set_next_value(). `expert`: the expert's action at obs (a label of the
  // agent's state), -1 for none; keep_first() sets the demonstrations' to their own.
  int push(std::span<const float> obs, int action, float reward, std::span<const float> next_obs,
           std::span<const std::uint8_t> next_mask, bool done, int expert = -1);
  int expert_at(int slot) const { return experts_[slot]; }
  void set_next_value(int slot, float value) { next_values_[slot] = value; }
  // s' and mask(s') of a slot.
  std::span<const float> next_obs_at(int slot) const {
    return {next_obs_.col(slot).data(), static_cast<std::size_t>(obs_size_)};
  }
  std::span<const std::uint8_t> next_mask_at(int slot) const {
    return {next_masks_.data() + static_cast<std::ptrdiff_t>(slot) * num_actions_,
            static_cast<std::size_t>(num_actions_)};
  }
  bool done_at(int slot) const { return done_[slot] != 0; }

  // n indices uniform with replacement over the stored transitions (n draws of rng), gathered
  // into `out`. Requires size() > 0 and n <= out's max batch.
  void sample(Rng& rng, int n, Batch& out) const;

  // Proportional prioritisation (Schaul et al. 2016, Alg. 1): after enable_priorities(),
  // push() gives a new transition the largest priority so far (1 at first), and
  // sample_prioritized() draws n slots stratified over the priority mass (segment j of n:
  // one rng.uniform()), with importance weights w = (size P(i))^-beta / max_batch w.
  void enable_priorities();
  bool prioritized() const { return tree_ != nullptr; }
  void sample_prioritized(Rng& rng, int n, double beta, Batch& out) const;
  // p_slot = (|td_error| + epsilon)^alpha, held as a float so checkpoints keep its bits.
  void set_priority(int slot, double td_error_abs, double alpha, double epsilon);
  float priority_at(int slot) const { return static_cast<float>(tree_->priority(slot)); }
  float max_priority() const { return max_priority_; }
  // Restores priorities from a checkpoint (size() values) and the running maximum.
  void restore_priorities(std::span<const float> priorities, float max_priority);
  // Copies the transition at slot i into column j of `out` (does not change out.size).
  void gather(int i, int j, Batch& out) const;

  // Raw storage, slot-indexed, for checkpoints.
  Eigen::MatrixXf& obs() { return obs_; }
  Eigen::MatrixXf& next_obs() { return next_obs_; }
  std::vector<int>& actions() { return actions_; }
  Eigen::VectorXf& rewards() { return rewards_; }
  Eigen::VectorXf& next_values() { return next_values_; }
  std::vector<std::uint8_t>& done() { return done_; }
  std::vector<std::uint8_t>& next_masks() { return next_masks_; }
  std::vector<int>& experts() { return experts_; }
  const Eigen::MatrixXf& obs() const { return obs_; }
  const Eigen::MatrixXf& next_obs() const { return next_obs_; }
  const std::vector<int>& actions() const { return actions_; }
  const Eigen::VectorXf& rewards() const { return rewards_; }
  const Eigen::VectorXf& next_values() const { return next_values_; }
  const std::vector<std::uint8_t>& done() const { return done_; }
  const std::vector<std::uint8_t>& next_masks() const { return next_masks_; }
  const std::vector<int>& experts() const { return experts_; }
  // Restores the ring position after the storage was filled from a checkpoint.
  void set_position(int size, int next, int kept = 0);

  // Demonstrations (DQfD): slots 0..count-1, all the memory holds so far, are kept for good;
  // once full, the ring cycles over count..capacity-1, and each is its own expert action
  // (expert_at = its action). Requires count == size() < capacity()
  // before the first wrap (std::invalid_argument otherwise).
  void keep_first(int count);
  int kept() const { return kept_; }
  bool is_kept(int slot) const { return slot < kept_; }

 private:
  int capacity_, obs_size_, num_actions_;
  int size_ = 0;
  int next_ = 0;
  int kept_ = 0;  // slots 0..kept_-1 are never overwritten (keep_first)
  Eigen::MatrixXf obs_, next_obs_;
  std::vector<int> actions_;
  Eigen::VectorXf rewards_;
  Eigen::VectorXf next_values_;
  std::vector<std::uint8_t> done_;
  std::vector<std::uint8_t> next_masks_;
  std::vector<int> experts_;       // the expert's action per slot, -1: none
  std::unique_ptr<SumTree> tree_;  // per-slot priorities (floats held as doubles); null: uniform
  float max_priority_ = 1.0f;
};

}  // namespace uavnav::rl
