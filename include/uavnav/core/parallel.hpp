// Independent tasks on a few threads, for work whose result does not depend on which thread
// does what: episodes, each seeded by its index (simulate, evaluate, the demonstrations).
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <thread>
#include <vector>

namespace uavnav {

// The indices 0..n-1, each handed out once, to whichever worker asks first.
class IndexQueue {
 public:
  explicit IndexQueue(std::size_t n) : n_(n) {}
  // Sets k to the next index and returns true, or returns false when none is left.
  bool claim(std::size_t& k) {
    k = next_.fetch_add(1);
    return k < n_;
  }
  void stop() { next_ = n_; }

 private:
  std::size_t n_;
  std::atomic<std::size_t> next_{0};
};

// Appends up to `count` threads make(0), make(1), ... to `pool`, stopping at the first that
// the system refuses to start (memory, thread limits), with a line on stderr. Returns how many
// started. For pools whose work is claimed from a queue, where fewer threads give the same
// results.
std::size_t start_threads(std::vector<std::thread>& pool, std::size_t count,
                          const std::function<std::thread(std::size_t)>& make);

// `threads` resolved: 0 = all cores (at least 1); negative values are the caller's to refuse.
int resolve_threads(int threads);

// Runs worker(queue) on min(resolve_threads(threads), n) threads (the calling thread is one of
// them), each worker claiming indices from one queue over [0, n), and waits for all. An
// exception in a worker stops the claiming; the first worker's (by thread number) is rethrown
// here after all have finished.
void run_workers(std::size_t n, int threads, const std::function<void(IndexQueue&)>& worker);

}  // namespace uavnav
