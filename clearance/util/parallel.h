#pragma once
// Deterministic parallel loop: work item i is computed by fn(i) whatever the thread count, so
// results stored by index are identical for any jobs value.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace clearance {

/// Number of hardware threads (at least 1).
inline int HardwareJobs() { return std::max(1u, std::thread::hardware_concurrency()); }

/// Runs fn(i) for i in [begin, end) on `jobs` threads (dynamic chunks of `chunk`). The first
/// exception thrown by any fn is rethrown after all threads stop.
inline void ParallelFor(std::int64_t begin, std::int64_t end, int jobs,
                        const std::function<void(std::int64_t)>& fn, std::int64_t chunk = 64) {
  if (end <= begin) return;
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>((end - begin + chunk - 1) / chunk)));
  if (jobs == 1) {
    for (std::int64_t i = begin; i < end; ++i) fn(i);
    return;
  }
  std::atomic<std::int64_t> next{begin};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (;;) {
      const std::int64_t lo = next.fetch_add(chunk);
      if (lo >= end) return;
      const std::int64_t hi = std::min(end, lo + chunk);
      try {
        for (std::int64_t i = lo; i < hi; ++i) fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next.store(end);
        return;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < jobs; ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace clearance
