// parallel.hpp (private to the library): the library's ways of using threads. None of them lets
// an exception escape a thread (which would terminate the process) and none needs the system to
// give a thread: work it does not get a thread for is done on the calling one.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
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

/// Items [0, n) handed out in chunks of `grain` from a shared counter to the workers that ask,
/// until a body throws.
class Chunks {
 public:
  Chunks(size_t n, size_t grain) : n_(n), grain_(std::max<size_t>(1, grain)) {}
  /// body(i, worker) for every item of the chunks this worker takes; when a body throws, no
  /// worker takes another chunk and the exception is rethrown.
  template <class Body>
  void work(unsigned worker, Body& body) {
    try {
      while (!failed_.load(std::memory_order_relaxed)) {
        const size_t begin = next_.fetch_add(grain_, std::memory_order_relaxed);
        if (begin >= n_) return;
        const size_t end = std::min(n_, begin + grain_);
        for (size_t i = begin; i < end; ++i) body(i, worker);
      }
    } catch (...) {
      failed_.store(true, std::memory_order_relaxed);
      throw;
    }
  }

 private:
  const size_t n_, grain_;
  std::atomic<size_t> next_{0};
  std::atomic<bool> failed_{false};
};

/// A second thread for the length of one job (a graph update): tasks offered to it run there in
/// the order offered while the offering thread goes on, and a task the helper has not started
/// when the offering thread finishes it is taken back and run there. So each task is done once
/// either way, and on the offering thread when the system gives no thread.
///
/// The thread starts at the first offer (starting one costs 30 to 100 us on a 2-core VM) and
/// waits for the next task spinning (waking a sleeping thread costs about as much, longer than
/// many tasks); it ends after kIdle without a task (a later offer starts another) and is joined
/// by the destructor. A Task destroyed before it was finished (an exception unwinding the
/// offering thread) is waited for when running and withdrawn when not started.
class Helper {
 public:
  static constexpr std::chrono::microseconds kIdle{500};

  /// f(), offered with Helper::offer; f must outlive the Task (declare it first).
  class Task {
   public:
    template <class F>
    explicit Task(F& f) : run_(&call<F>), f_(&f) {}
    Task(const Task&) = delete;
    Task& operator=(const Task&) = delete;
    ~Task() {
      if (helper_) helper_->withdraw(*this);
    }

   private:
    friend class Helper;
    enum : int { kPending, kRunning, kDone, kTaken };
    template <class F>
    static void call(void* f) {
      (*static_cast<F*>(f))();
    }
    void (*run_)(void*);
    void* f_;
    Helper* helper_ = nullptr;
    size_t slot_ = 0;
    std::atomic<int> state_{kPending};
    std::exception_ptr error_;
  };

  Helper() = default;
  Helper(const Helper&) = delete;
  Helper& operator=(const Helper&) = delete;
  ~Helper() {
    stop_.store(true, std::memory_order_release);
    if (thread_.joinable()) thread_.join();
  }

  /// Offers t to the thread (started when none runs). Each Task is offered at most once.
  void offer(Task& t) {
    const std::lock_guard<std::mutex> lock(mutex_);
    t.helper_ = this;
    t.slot_ = queue_.size();
    queue_.push_back(&t);
    offered_.store(queue_.size(), std::memory_order_release);
    if (alive_) return;
    if (thread_.joinable()) thread_.join();  // one that ended idle (it holds no lock)
    try {
      thread_ = std::thread([this] { loop(); });
      alive_ = true;
    } catch (const std::system_error&) {  // no thread: finish() runs the task
    }
  }

  /// Whether the thread runs now: a task offered now costs no thread's start.
  bool running() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return alive_;
  }

  /// t done: run here when the thread has not started it (or it was never offered), else
  /// waited for; what it threw is rethrown.
  void finish(Task& t) {
    if (!t.helper_ || withdraw(t)) {
      t.helper_ = nullptr;
      t.run_(t.f_);
      return;
    }
    t.helper_ = nullptr;
    if (t.error_) std::rethrow_exception(t.error_);
  }

 private:
  // Takes t back (true) when the thread has not started it, else waits until it is done.
  bool withdraw(Task& t) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      int expected = Task::kPending;
      if (t.state_.compare_exchange_strong(expected, Task::kTaken, std::memory_order_acq_rel)) {
        queue_[t.slot_] = nullptr;
        return true;
      }
    }
    for (unsigned spins = 1; t.state_.load(std::memory_order_acquire) != Task::kDone; ++spins)
      pause(spins);
    return false;
  }

  // A moment's wait in a spin: now and then the processor is given up, so that on a machine
  // with fewer cores than threads (or a container's quota) the thread waited for gets to run.
  static void pause(unsigned spins) {
    if (spins % 64 == 0) {
      std::this_thread::yield();
      return;
    }
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#else
    std::this_thread::yield();
#endif
  }

  void loop() {
    auto idle_since = std::chrono::steady_clock::now();
    for (unsigned spins = 1;; ++spins) {
      Task* t = nullptr;
      if (stop_.load(std::memory_order_acquire)) {
        const std::lock_guard<std::mutex> lock(mutex_);
        alive_ = false;
        return;
      }
      if (offered_.load(std::memory_order_acquire) > taken_) {
        const std::lock_guard<std::mutex> lock(mutex_);
        t = queue_[taken_++];
        int expected = Task::kPending;
        if (t &&
            !t->state_.compare_exchange_strong(expected, Task::kRunning, std::memory_order_acq_rel))
          t = nullptr;
      }
      if (t) {
        try {
          t->run_(t->f_);
        } catch (...) {
          t->error_ = std::current_exception();
        }
        t->state_.store(Task::kDone, std::memory_order_release);
        idle_since = std::chrono::steady_clock::now();
        continue;
      }
      pause(spins);
      if (spins % 256 == 0 && std::chrono::steady_clock::now() - idle_since > kIdle) {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (offered_.load(std::memory_order_relaxed) == taken_) {  // an offer now starts another
          alive_ = false;
          return;
        }
      }
    }
  }

  std::mutex mutex_;
  std::vector<Task*> queue_;  // every task offered; withdrawn ones null (guarded by mutex_)
  size_t taken_ = 0;          // queue_ entries the thread has looked at (written by it alone)
  std::atomic<size_t> offered_{0};
  std::atomic<bool> stop_{false};
  bool alive_ = false;  // the thread runs its loop (guarded by mutex_)
  std::thread thread_;
};

/// part(0, 0, end) on this thread; with `two`, part(1, split, end) offered to the helper and
/// part(0, 0, split) here (the second part taken back when the helper has not started it).
/// The first part's exception is rethrown (the second part waited for or withdrawn first),
/// else the second's.
template <class Part>
void run_in_parts(Helper& helper, bool two, size_t split, size_t end, Part&& part) {
  if (!two) {
    part(0, size_t{0}, end);
    return;
  }
  auto second = [&] { part(1, split, end); };
  Helper::Task task(second);
  helper.offer(task);
  part(0, size_t{0}, split);
  helper.finish(task);
}

/// body(i, worker) for every i in [0, n): with `two`, in chunks of `grain` items taken from a
/// shared counter by this thread (worker 0) and the helper (worker 1), else all here. The first
/// exception a body throws stops the taking of chunks and is rethrown once both have stopped.
template <class Body>
void parallel_for(Helper& helper, bool two, size_t n, size_t grain, Body&& body) {
  grain = std::max<size_t>(1, grain);
  if (!two || n <= grain) {
    for (size_t i = 0; i < n; ++i) body(i, 0u);
    return;
  }
  Chunks chunks(n, grain);
  auto second = [&] { chunks.work(1, body); };
  Helper::Task task(second);
  helper.offer(task);
  try {
    chunks.work(0, body);
  } catch (...) {
    try {
      helper.finish(task);  // worker 1 stops at its next chunk
    } catch (...) {
    }
    throw;
  }
  helper.finish(task);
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
  Chunks chunks(n, grain);
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto work = [&](unsigned worker) {
    try {
      chunks.work(worker, body);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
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
