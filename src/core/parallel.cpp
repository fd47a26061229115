#include "uavnav/core/parallel.hpp"

#include <algorithm>
#include <exception>
#include <iostream>
#include <system_error>
#include <thread>
#include <vector>

namespace uavnav {

std::size_t start_threads(std::vector<std::thread>& pool, std::size_t count,
                          const std::function<std::thread(std::size_t)>& make) {
  for (std::size_t w = 0; w < count; ++w) {
    try {
      pool.push_back(make(w));
    } catch (const std::system_error& e) {
      // The work is claimed from a queue, so fewer threads give the same results; never a
      // joinable std::thread destroyed (std::terminate).
      std::cerr << "uavnav: started " << pool.size() + 1 << " of " << count + 1 << " threads ("
                << e.what() << "); going on with those\n";
      break;
    }
  }
  return pool.size();
}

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
  start_threads(pool, count - 1, [&](std::size_t w) { return std::thread(run, w + 1); });
  run(0);
  for (auto& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace uavnav
