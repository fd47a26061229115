// The sum-tree of proportional prioritised replay (Schaul et al. 2016, Appendix B.2.1): leaf
// i holds priority p_i >= 0, every inner node the sum of its children, so the total is read
// in O(1) and the leaf at a prefix sum is found, and a priority changed, in O(log n). Sums
// are kept in double precision and every inner node is recomputed from its two children, so
// the tree holds the same bits whatever order the updates came in.
#pragma once

#include <vector>

namespace uavnav::rl {

class SumTree {
 public:
  explicit SumTree(int capacity);

  int capacity() const { return capacity_; }
  double total() const { return nodes_[1]; }
  double priority(int i) const { return nodes_[leaves_ + i]; }
  // Sets p_i (finite, >= 0) and the sums above it.
  void set(int i, double priority);
  // The smallest leaf i with p_0 + ... + p_i > prefix among the leaves with p > 0 (prefix is
  // clamped to [0, total)); -1 when every priority is 0.
  int find(double prefix) const;
  // Every priority back to 0.
  void clear();

 private:
  int capacity_;
  int leaves_;                 // a power of two >= capacity_; leaf i is node leaves_ + i
  std::vector<double> nodes_;  // 1-based heap layout, nodes_[1] is the root
};

}  // namespace uavnav::rl
