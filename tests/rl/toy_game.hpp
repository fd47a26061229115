// A small Game for the agents' tests: two walkers on chains of `length` cells. Each walker
// stays, steps left or steps right (3^2 = 9 joint actions); stepping off a chain is masked.
// Reward per slot: the number of walkers on the last cell, minus 0.1 per walker that moves.
// Start cells are drawn from the episode seed. Observation: one-hot cells and t / horizon.
#pragma once

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <vector>

#include "uavnav/core/random.hpp"
#include "uavnav/env/game.hpp"

namespace uavnav::testing {

class ToyState final : public env::State {
 public:
  ToyState(int length, int horizon) : length_(length), horizon_(horizon) {}
  int num_distinct_actions() const override { return 9; }
  void legal_actions_mask(std::span<std::uint8_t> mask) const override {
    for (int a = 0; a < 9; ++a) mask[a] = is_legal(a) ? 1 : 0;
  }
  bool is_legal(int a) const override {
    if (a < 0 || a >= 9) return false;
    for (int w = 0; w < 2; ++w) {
      const int p = pos_[w] + delta(a, w);
      if (p < 0 || p >= length_) return false;
    }
    return true;
  }
  double apply_action(int a) override {
    if (terminal_ || !is_legal(a)) throw std::invalid_argument("ToyState: bad action");
    double r = 0.0;
    for (int w = 0; w < 2; ++w) {
      if (delta(a, w) != 0) r -= 0.1;
      pos_[w] += delta(a, w);
      if (pos_[w] == length_ - 1) r += 1.0;
    }
    terminal_ = ++t_ >= horizon_;
    return r;
  }
  bool is_terminal() const override { return terminal_; }
  int time_slot() const override { return t_; }
  void observation(std::span<float> out) const override {
    std::fill(out.begin(), out.end(), 0.0f);
    out[pos_[0]] = 1.0f;
    out[length_ + pos_[1]] = 1.0f;
    out[2 * length_] = static_cast<float>(t_) / horizon_;
  }
  std::unique_ptr<env::State> clone() const override { return std::make_unique<ToyState>(*this); }
  void copy_from(const env::State& other) override { *this = dynamic_cast<const ToyState&>(other); }

  void reset(std::uint64_t seed) {
    Rng rng(seed);
    for (int w = 0; w < 2; ++w) pos_[w] = static_cast<int>(rng.uniform_int(length_));
    t_ = 0;
    terminal_ = false;
  }
  int position(int w) const { return pos_[w]; }

 private:
  static int delta(int a, int w) { return (w == 0 ? a % 3 : a / 3) - 1; }  // 0: left, 1: stay
  int length_, horizon_;
  int pos_[2] = {0, 0};
  int t_ = 0;
  bool terminal_ = false;
};

class ToyGame final : public env::Game {
 public:
  explicit ToyGame(int length = 6, int horizon = 20) : length_(length), horizon_(horizon) {}
  std::unique_ptr<env::State> new_initial_state(std::uint64_t seed) const override {
    auto s = std::make_unique<ToyState>(length_, horizon_);
    s->reset(seed);
    return s;
  }
  void reset(env::State& state, std::uint64_t seed) const override {
    dynamic_cast<ToyState&>(state).reset(seed);
  }
  int num_distinct_actions() const override { return 9; }
  std::vector<int> action_factors() const override { return {3, 3}; }  // a = m_0 + 3 m_1
  int observation_size() const override { return 2 * length_ + 1; }
  int horizon_slots() const override { return horizon_; }

 private:
  int length_, horizon_;
};

}  // namespace uavnav::testing
