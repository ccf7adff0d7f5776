// The solvers' loop splitting (modeling/src/parallel.h) on its kept worker pool: every row of a
// range is visited exactly once, in the chunks the row count fixes, from the main thread, from
// two threads at once and from inside a chunk (nested calls get threads of their own rather than
// waiting on a pool they hold), and a failure in a chunk reaches the caller after the other
// chunks have finished.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "parallel.h"

namespace mock3d::modeling::detail {
namespace {

constexpr long long kWideRow = 1 << 16;  // a row cost that makes every range worth splitting

// Visits rows [0, n) with parallel_rows and returns how often each row was seen; also checks
// that the chunks are the consecutive ranges parallel_chunks promises.
std::vector<int> visit(int n) {
  std::vector<std::atomic<int>> seen(static_cast<std::size_t>(n));
  const int chunks = parallel_chunks(n, kWideRow);
  std::atomic<int> bad_chunks{0};
  parallel_rows(n, kWideRow, [&](int c, int v0, int v1) {
    if (v0 != int((long long)n * c / chunks) || v1 != int((long long)n * (c + 1) / chunks)) ++bad_chunks;
    for (int v = v0; v < v1; ++v) ++seen[std::size_t(v)];
  });
  EXPECT_EQ(bad_chunks.load(), 0);
  std::vector<int> out;
  for (const auto& s : seen) out.push_back(s.load());
  return out;
}

TEST(Parallel, EveryRowIsVisitedOnceAcrossRepeatedCalls) {
  for (int round = 0; round < 200; ++round) {
    const int n = 1 + round % 37;
    EXPECT_EQ(visit(n), std::vector<int>(std::size_t(n), 1)) << "round " << round;
  }
  // parallel_blocks: every fixed block once, whatever the thread count
  std::vector<std::atomic<int>> blocks(16);
  parallel_blocks(1000, kWideRow, 16, [&](int b, int, int) { ++blocks[std::size_t(b)]; });
  for (const auto& b : blocks) EXPECT_EQ(b.load(), 1);
}

TEST(Parallel, CallsFromTwoThreadsAndFromInsideAChunkComplete) {
  std::atomic<int> failures{0};
  auto many = [&] {
    for (int round = 0; round < 100; ++round)
      if (visit(64) != std::vector<int>(64, 1)) ++failures;
  };
  std::thread a(many), b(many);
  a.join();
  b.join();
  EXPECT_EQ(failures.load(), 0);
  // nested: each chunk splits a range of its own
  std::atomic<int> inner_rows{0};
  parallel_rows(8, kWideRow, [&](int, int v0, int v1) {
    for (int v = v0; v < v1; ++v)
      parallel_rows(10, kWideRow, [&](int, int w0, int w1) { inner_rows += w1 - w0; });
  });
  EXPECT_EQ(inner_rows.load(), 80);
}

TEST(Parallel, AFailureInTheCallersChunkReachesItAfterTheOthersFinish) {
  std::atomic<int> finished{0};
  EXPECT_THROW(parallel_rows(64, kWideRow,
                             [&](int c, int, int) {
                               if (c == 0) throw std::runtime_error("chunk 0");
                               std::this_thread::sleep_for(std::chrono::milliseconds(20));
                               ++finished;
                             }),
               std::runtime_error);
  EXPECT_EQ(finished.load(), parallel_chunks(64, kWideRow) - 1);
  EXPECT_EQ(visit(64), std::vector<int>(64, 1));  // the pool still serves the next call
}

}  // namespace
}  // namespace mock3d::modeling::detail
