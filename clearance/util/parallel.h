#pragma once
// Deterministic parallel loops: work item i is computed by fn(i) whatever the thread count, so
// results stored by index (or merged in an order-independent way) are identical for any jobs
// value. The one thread-pool mechanism of the core: methods do not start threads themselves.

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

/// Number of workers ParallelForChunks uses for [begin, end) in chunks of `chunk` with at most
/// `jobs` threads: min(jobs, number of chunks), at least 1. Lets a caller size per-worker state.
inline int ParallelWorkers(std::int64_t begin, std::int64_t end, int jobs, std::int64_t chunk) {
  if (end <= begin) return 1;
  return std::max(1, static_cast<int>(std::min<std::int64_t>(jobs, (end - begin + chunk - 1) / chunk)));
}

/// Splits [begin, end) into consecutive chunks [lo, hi) of `chunk` items (the last one shorter)
/// and runs body(worker, lo, hi) for each, on ParallelWorkers(begin, end, jobs, chunk) threads
/// (the caller's thread is worker 0). Each worker first calls start(worker) (when given) in its
/// own thread, once, even if it then gets no chunk: the place to make per-worker state such as
/// an evaluator. Chunks are handed out dynamically, so which worker gets which chunk, and in
/// which order, is unspecified; `worker` is in [0, workers) and one worker runs its chunks one
/// after the other, so state indexed by it needs no lock. After a start or body throws, no new
/// chunk starts; the first exception is rethrown after all threads stop.
inline void ParallelForChunks(std::int64_t begin, std::int64_t end, int jobs, std::int64_t chunk,
                              const std::function<void(int worker, std::int64_t lo, std::int64_t hi)>& body,
                              const std::function<void(int worker)>& start = nullptr) {
  if (end <= begin) return;
  const int workers = ParallelWorkers(begin, end, jobs, chunk);
  if (workers == 1) {
    if (start) start(0);
    for (std::int64_t lo = begin; lo < end; lo += chunk) body(0, lo, std::min(end, lo + chunk));
    return;
  }
  std::atomic<std::int64_t> next{begin};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&](int w) {
    try {
      if (start) start(w);
      for (;;) {
        const std::int64_t lo = next.fetch_add(chunk);
        if (lo >= end) return;
        body(w, lo, std::min(end, lo + chunk));
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next.store(end);
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(workers - 1));
  for (int t = 1; t < workers; ++t) threads.emplace_back(worker, t);
  worker(0);
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

/// Runs fn(i) for i in [begin, end) on `jobs` threads (dynamic chunks of `chunk`). The first
/// exception thrown by any fn is rethrown after all threads stop.
inline void ParallelFor(std::int64_t begin, std::int64_t end, int jobs,
                        const std::function<void(std::int64_t)>& fn, std::int64_t chunk = 64) {
  ParallelForChunks(begin, end, jobs, chunk, [&fn](int, std::int64_t lo, std::int64_t hi) {
    for (std::int64_t i = lo; i < hi; ++i) fn(i);
  });
}

}  // namespace clearance
