// parallel.hpp (private to the library): the library's ways of using threads. None of them lets
// an exception escape a thread (which would terminate the process) and none needs the system to
// give a thread: work it does not get a thread for is done on the calling one.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <future>
#include <mutex>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

namespace taut::detail {

/// f() on a new thread (the future waits for it when destroyed, and get() rethrows what f
/// threw), or an invalid future when the system has no thread to give.
template <class F>
std::future<void> on_a_thread(F&& f) {
  try {
    return std::async(std::launch::async, std::forward<F>(f));
  } catch (const std::system_error&) {
    return {};
  }
}

/// part(0, 0, end) on this thread; with `two`, part(0, 0, split) here and part(1, split, end) on
/// a second thread, waited for (also when the first part throws: its exception is rethrown and
/// the second's dropped; otherwise the second's is rethrown).
template <class Part>
void run_in_parts(bool two, size_t split, size_t end, Part&& part) {
  std::future<void> other;
  if (two) other = on_a_thread([&] { part(1, split, end); });
  if (!other.valid()) {
    part(0, size_t{0}, end);
    return;
  }
  part(0, size_t{0}, split);
  other.get();
}

/// The workers parallel_for(n, threads, grain, ...) uses at most: `threads` (0: every hardware
/// thread), no more than one per `grain` items, at least 1. Per-worker state is sized by it.
inline unsigned worker_count(size_t n, unsigned threads, size_t grain) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  return unsigned(
      std::clamp<size_t>(threads, 1, std::max<size_t>(1, n / std::max<size_t>(1, grain))));
}

/// body(i, worker) for every i in [0, n), on worker_count(n, threads, grain) workers (worker 0
/// is the calling thread) taking chunks of `grain` items from a shared counter. Workers the
/// system gives no thread for are left out. The first exception a body throws stops the workers
/// from taking more chunks and is rethrown once every worker has stopped.
template <class Body>
void parallel_for(size_t n, unsigned threads, size_t grain, Body&& body) {
  grain = std::max<size_t>(1, grain);
  const unsigned workers = worker_count(n, threads, grain);
  if (workers <= 1) {
    for (size_t i = 0; i < n; ++i) body(i, 0u);
    return;
  }
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto work = [&](unsigned worker) {
    try {
      while (!failed.load(std::memory_order_relaxed)) {
        const size_t begin = next.fetch_add(grain, std::memory_order_relaxed);
        if (begin >= n) return;
        const size_t end = std::min(n, begin + grain);
        for (size_t i = begin; i < end; ++i) body(i, worker);
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      failed.store(true, std::memory_order_relaxed);
    }
  };
  std::vector<std::future<void>> pool;
  pool.reserve(workers - 1);
  for (unsigned w = 1; w < workers; ++w) {
    std::future<void> f = on_a_thread([&work, w] { work(w); });
    if (!f.valid()) break;  // no more threads: the workers started (and this one) do it all
    pool.push_back(std::move(f));
  }
  work(0);
  for (std::future<void>& f : pool) f.wait();
  if (error) std::rethrow_exception(error);
}

}  // namespace taut::detail
