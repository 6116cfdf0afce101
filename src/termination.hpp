// termination.hpp (private): when a query must stop for its Budget's time limit or cancel flag,
// polled cheaply (the clock is read every `stride` polls). The baselines stop by it; a search
// adds its own memory count (partial paths for find_paths, states for HA*).
#pragma once

#include <atomic>
#include <chrono>

#include "taut/budget.hpp"
#include "taut/search.hpp"

namespace taut::detail {

class Termination {
 public:
  explicit Termination(const Budget& b, unsigned stride = 256)
      : t0_(std::chrono::steady_clock::now()),
        limit_ms_(b.time_limit_ms),
        cancel_(b.cancel),
        stride_(stride) {}
  /// True when the search must stop; `why` is set to time_limit or cancelled. Reads the clock
  /// and the flag once every `stride` calls.
  bool stop(Status& why) {
    if (++polls_ < stride_) return false;
    polls_ = 0;
    return stop_now(why);
  }
  /// The same, now: the cancel flag first, then the time limit.
  bool stop_now(Status& why) const {
    if (cancel_ && cancel_->load(std::memory_order_relaxed)) {
      why = Status::cancelled;
      return true;
    }
    if (limit_ms_ > 0 && elapsed_ms() >= limit_ms_) {
      why = Status::time_limit;
      return true;
    }
    return false;
  }
  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_)
        .count();
  }

 private:
  std::chrono::steady_clock::time_point t0_;
  double limit_ms_;
  const std::atomic<bool>* cancel_;
  unsigned stride_;
  unsigned polls_ = 0;
};

}  // namespace taut::detail
