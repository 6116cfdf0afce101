// test_parallel.cpp: the library's thread helpers (src/parallel.hpp): every item done once, the
// worker indices within worker_count, exceptions rethrown on the calling thread after every
// worker stopped (never a terminate), the update's helper thread (tasks run once, taken back
// when not started, waited for or withdrawn when left unfinished, a new thread after an idle
// one ended) and the two-part split on it.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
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

TEST(Parallel, TwoPartsOnAHelper) {
  Helper helper;
  for (const bool two : {false, true}) {
    std::vector<int> part_of(10, -1);
    run_in_parts(helper, two, 4, 10, [&](int part, size_t b, size_t e) {
      for (size_t i = b; i < e; ++i) part_of[i] = part;
    });
    for (size_t i = 0; i < 10; ++i) EXPECT_EQ(part_of[i], two && i >= 4 ? 1 : 0) << i;
  }
  // The second part's exception reaches the caller, whichever thread ran it.
  EXPECT_THROW(run_in_parts(helper, true, 1, 2,
                            [](int part, size_t, size_t) {
                              if (part == 1) throw std::runtime_error("second part");
                            }),
               std::runtime_error);
  // The first part's too, once the second is done or withdrawn (never left running).
  std::atomic<int> second_running{0};
  EXPECT_THROW(run_in_parts(helper, true, 1, 2,
                            [&](int part, size_t, size_t) {
                              if (part == 0) throw std::logic_error("first part");
                              ++second_running;
                              std::this_thread::sleep_for(std::chrono::milliseconds(5));
                              --second_running;
                            }),
               std::logic_error);
  EXPECT_EQ(second_running.load(), 0);
}

TEST(Parallel, AHelperRunsEachTaskOnceAndGivesBackWhatItHasNotStarted) {
  Helper helper;
  // A long task keeps the helper busy: the next one offered is taken back and run here.
  std::atomic<bool> release{false};
  std::atomic<int> long_runs{0}, short_runs{0};
  std::thread::id short_on;
  auto long_task = [&] {
    ++long_runs;
    while (!release.load()) std::this_thread::yield();
  };
  auto short_task = [&] {
    ++short_runs;
    short_on = std::this_thread::get_id();
  };
  Helper::Task a(long_task), b(short_task);
  helper.offer(a);
  while (long_runs.load() == 0) std::this_thread::yield();  // the helper has started it
  helper.offer(b);
  helper.finish(b);
  EXPECT_EQ(short_on, std::this_thread::get_id());
  release = true;
  helper.finish(a);
  EXPECT_EQ(long_runs.load(), 1);
  EXPECT_EQ(short_runs.load(), 1);
  // A task never offered runs at finish; one the helper ran has its exception rethrown.
  Helper::Task c(short_task);
  helper.finish(c);
  EXPECT_EQ(short_runs.load(), 2);
  auto throwing = [] { throw std::runtime_error("on the helper"); };
  Helper::Task d(throwing);
  helper.offer(d);
  EXPECT_THROW(helper.finish(d), std::runtime_error);
  // After the helper's thread ended idle, an offer starts another.
  std::this_thread::sleep_for(Helper::kIdle * 4);
  std::atomic<std::thread::id> ran_on{};
  auto where = [&] { ran_on = std::this_thread::get_id(); };
  Helper::Task e(where);
  helper.offer(e);
  while (ran_on.load() == std::thread::id()) std::this_thread::yield();
  helper.finish(e);
  EXPECT_NE(ran_on.load(), std::this_thread::get_id());
}

TEST(Parallel, ATaskLeftUnfinishedIsWaitedForOrWithdrawn) {
  std::atomic<int> runs{0};
  std::atomic<bool> started{false};
  {
    Helper helper;
    auto slow = [&] {
      started = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      ++runs;
    };
    auto never = [&] { runs += 100; };
    Helper::Task a(slow), b(never);
    helper.offer(a);
    helper.offer(b);
    while (!started.load()) std::this_thread::yield();
    // Leaving the scope without finishing (as an exception would): b is withdrawn before the
    // helper reaches it (it is busy with a), a is waited for.
  }
  EXPECT_EQ(runs.load(), 1);
}

TEST(Parallel, ParallelForOnAHelper) {
  Helper helper;
  for (const bool two : {false, true})
    for (const size_t grain : {size_t{1}, size_t{7}}) {
      const size_t n = 1000;
      std::vector<std::atomic<int>> seen(n);
      std::atomic<bool> bad_worker{false};
      parallel_for(helper, two, n, grain, [&](size_t i, unsigned w) {
        if (w > 1 || (!two && w != 0)) bad_worker = true;
        ++seen[i];
      });
      EXPECT_FALSE(bad_worker);
      for (size_t i = 0; i < n; ++i) ASSERT_EQ(seen[i].load(), 1) << i;
    }
  std::atomic<int> running{0};
  EXPECT_THROW(parallel_for(helper, true, 100000, 1,
                            [&](size_t i, unsigned) {
                              ++running;
                              if (i == 5000) throw std::runtime_error("item 5000");
                              --running;
                            }),
               std::runtime_error);
  EXPECT_EQ(running.load(), 1);  // both workers have stopped
}

}  // namespace
}  // namespace taut::detail
