#include "uavnav/rl/sum_tree.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace uavnav::rl {

SumTree::SumTree(int capacity) : capacity_(capacity), leaves_(1) {
  if (capacity <= 0) throw std::invalid_argument("SumTree: capacity must be > 0");
  while (leaves_ < capacity) leaves_ *= 2;
  nodes_.assign(static_cast<std::size_t>(2) * leaves_, 0.0);
}

void SumTree::set(int i, double priority) {
  if (i < 0 || i >= capacity_) throw std::invalid_argument("SumTree::set: index out of range");
  if (!(priority >= 0.0) || !std::isfinite(priority)) {
    throw std::invalid_argument("SumTree::set: priority must be finite and >= 0");
  }
  int node = leaves_ + i;
  nodes_[node] = priority;
  for (node /= 2; node >= 1; node /= 2) nodes_[node] = nodes_[2 * node] + nodes_[2 * node + 1];
}

int SumTree::find(double prefix) const {
  if (!(total() > 0.0)) return -1;
  prefix = std::clamp(prefix, 0.0, std::nextafter(total(), 0.0));
  // Every node entered has a positive sum, so the leaf reached holds p > 0.
  int node = 1;
  while (node < leaves_) {
    const int left = 2 * node;
    if (prefix < nodes_[left]) {
      node = left;
    } else if (nodes_[left + 1] > 0.0) {
      prefix -= nodes_[left];  // may exceed the right sum by rounding: the next level clamps
      node = left + 1;
    } else {
      prefix = std::nextafter(nodes_[left], 0.0);
      node = left;
    }
  }
  return node - leaves_;
}

void SumTree::clear() { std::fill(nodes_.begin(), nodes_.end(), 0.0); }

}  // namespace uavnav::rl
