#include "uavnav/core/parallel.hpp"

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace uavnav {

int resolve_threads(int threads) {
  if (threads > 0) return threads;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

void run_workers(std::size_t n, int threads, const std::function<void(IndexQueue&)>& worker) {
  if (n == 0) return;
  const auto count = std::min<std::size_t>(static_cast<std::size_t>(resolve_threads(threads)), n);
  IndexQueue queue(n);
  std::vector<std::exception_ptr> errors(count);
  const auto run = [&](std::size_t w) {
    try {
      worker(queue);
    } catch (...) {
      errors[w] = std::current_exception();
      queue.stop();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(count - 1);
  for (std::size_t w = 1; w < count; ++w) pool.emplace_back(run, w);
  run(0);
  for (auto& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace uavnav
