// A loop over independent items on a few threads, for the reconstruct stages that work
// photo by photo or voxel slab by slab.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace ulr {

// Runs body(i) for i in [0, count) on `threads` threads, each taking every n-th index:
// no index is touched by two threads. The first exception a body throws stops the
// other threads at their next index and is rethrown here (an exception escaping a
// std::thread would end the program).
template <typename Body>
void ParallelFor(size_t count, int threads, const Body& body) {
  const size_t n = static_cast<size_t>(std::max(1, threads));
  std::atomic<bool> failed{false};
  std::exception_ptr first_error;
  std::mutex error_mutex;
  const auto stride = [&](size_t first) {
    for (size_t i = first; i < count && !failed.load(std::memory_order_relaxed); i += n) {
      try {
        body(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> workers;
  for (size_t t = 1; t < n; ++t) workers.emplace_back(stride, t);
  stride(0);
  for (std::thread& w : workers) w.join();
  if (first_error) std::rethrow_exception(first_error);
}

}  // namespace ulr
