// test_parallel.cpp: the library's thread helpers (src/parallel.hpp): every item done once, the
// worker indices within worker_count, exceptions rethrown on the calling thread after every
// worker stopped (never a terminate), and the two-part split.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "parallel.hpp"

namespace taut::detail {
namespace {

TEST(Parallel, WorkerCount) {
  EXPECT_EQ(worker_count(0, 4, 64), 1u);
  EXPECT_EQ(worker_count(100, 4, 64), 1u);
  EXPECT_EQ(worker_count(200, 4, 64), 3u);
  EXPECT_EQ(worker_count(10000, 4, 64), 4u);
  EXPECT_EQ(worker_count(5, 8, 1), 5u);
  EXPECT_EQ(worker_count(5, 1, 0), 1u);  // a grain of 0 counts as 1
  EXPECT_GE(worker_count(10000, 0, 1), 1u);
}

TEST(Parallel, EveryItemOnceOnAValidWorker) {
  for (const unsigned threads : {0u, 1u, 2u, 7u})
    for (const size_t grain : {size_t{1}, size_t{3}, size_t{64}}) {
      const size_t n = 1000;
      const unsigned workers = worker_count(n, threads, grain);
      std::vector<std::atomic<int>> seen(n);
      std::atomic<bool> bad_worker{false};
      parallel_for(n, threads, grain, [&](size_t i, unsigned w) {
        if (w >= workers) bad_worker = true;
        ++seen[i];
      });
      EXPECT_FALSE(bad_worker);
      for (size_t i = 0; i < n; ++i) ASSERT_EQ(seen[i].load(), 1) << i;
    }
}

TEST(Parallel, AThrowingBodyIsRethrownAfterAllStopped) {
  std::atomic<int> running{0}, after{0};
  EXPECT_THROW(parallel_for(100000, 4, 1,
                            [&](size_t i, unsigned) {
                              ++running;
                              if (i == 5000) throw std::runtime_error("item 5000");
                              --running;
                            }),
               std::runtime_error);
  // Every worker has returned: only the item that threw is still counted as running.
  EXPECT_EQ(running.load(), 1);
  // On one thread, too.
  EXPECT_THROW(parallel_for(10, 1, 1,
                            [&](size_t i, unsigned) {
                              if (i == 3) throw std::logic_error("item 3");
                              ++after;
                            }),
               std::logic_error);
  EXPECT_EQ(after.load(), 3);
}

TEST(Parallel, TwoParts) {
  for (const bool two : {false, true}) {
    std::vector<int> part_of(10, -1);
    run_in_parts(two, 4, 10, [&](int part, size_t b, size_t e) {
      for (size_t i = b; i < e; ++i) part_of[i] = part;
    });
    for (size_t i = 0; i < 10; ++i) EXPECT_EQ(part_of[i], two && i >= 4 ? 1 : 0) << i;
  }
  // The second part's exception reaches the caller.
  EXPECT_THROW(run_in_parts(true, 1, 2,
                            [](int part, size_t, size_t) {
                              if (part == 1) throw std::runtime_error("second part");
                            }),
               std::runtime_error);
}

}  // namespace
}  // namespace taut::detail
