// clearance/util/parallel.h, the thread pool RGS and RSRA run on: every item once, the start
// hook once per worker, the first exception rethrown.
#include "clearance/util/parallel.h"

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace clearance {
namespace {

TEST(ParallelForChunks, RunsEveryItemOnceInChunksForAnyJobCount) {
  for (int jobs : {1, 2, 3, 8}) {
    std::vector<std::atomic<int>> hits(1000);
    std::atomic<int> bad_chunks{0};
    ParallelForChunks(0, 1000, jobs, 64, [&](int worker, std::int64_t lo, std::int64_t hi) {
      if (worker < 0 || worker >= ParallelWorkers(0, 1000, jobs, 64) || lo % 64 != 0 || hi - lo > 64) ++bad_chunks;
      for (std::int64_t i = lo; i < hi; ++i) ++hits[static_cast<std::size_t>(i)];
    });
    EXPECT_EQ(bad_chunks.load(), 0) << "jobs " << jobs;
    for (const auto& h : hits) ASSERT_EQ(h.load(), 1) << "jobs " << jobs;
  }
}

TEST(ParallelForChunks, CallsStartOncePerWorkerEvenWithoutAChunk) {
  // GIVEN 3 chunks on 3 workers, where one worker may take all of them
  std::vector<int> started(3, 0);
  ParallelForChunks(
      0, 3, 3, 1, [](int, std::int64_t, std::int64_t) {}, [&](int worker) { ++started[static_cast<std::size_t>(worker)]; });
  // THEN each worker ran its start hook exactly once
  EXPECT_EQ(started, (std::vector<int>{1, 1, 1}));
  EXPECT_EQ(ParallelWorkers(0, 3, 8, 1), 3);
  EXPECT_EQ(ParallelWorkers(0, 0, 8, 1), 1);
}

TEST(ParallelForChunks, RethrowsTheFirstExceptionOfABodyOrStart) {
  EXPECT_THROW(ParallelForChunks(0, 100, 2, 10,
                                 [](int, std::int64_t lo, std::int64_t) {
                                   if (lo == 50) throw std::runtime_error("chunk 5");
                                 }),
               std::runtime_error);
  EXPECT_THROW(ParallelForChunks(
                   0, 100, 2, 10, [](int, std::int64_t, std::int64_t) {},
                   [](int worker) {
                     if (worker == 1) throw std::logic_error("start");
                   }),
               std::logic_error);
}

}  // namespace
}  // namespace clearance
