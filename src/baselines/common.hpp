// common.hpp (private to the baselines): query checks, the time/cancel budget, path assembly.
#pragma once

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

#include "options.hpp"
#include "taut/geometry.hpp"
#include "taut/grid.hpp"
#include "taut/path.hpp"
#include "taut/search.hpp"

namespace taut::baselines::detail {

inline void validate_query(const Grid& grid, Cell start, Cell goal, const BaselineOptions& o) {
  auto check = [&](Cell c, const char* what) {
    if (!grid.in_bounds(c))
      throw std::invalid_argument(std::string(what) + " (" + std::to_string(c.x) + "," +
                                  std::to_string(c.y) + ") is outside the map");
    if (grid.blocked(c))
      throw std::invalid_argument(std::string(what) + " (" + std::to_string(c.x) + "," +
                                  std::to_string(c.y) + ") is blocked");
  };
  check(start, "start");
  check(goal, "goal");
  if (o.k < 1) throw std::invalid_argument("k must be at least 1");
}

/// Wall-clock and cancel budget, polled cheaply: the clock is read every `stride` polls.
class Budget {
 public:
  explicit Budget(const BaselineOptions& o, unsigned stride = 256)
      : t0_(std::chrono::steady_clock::now()),
        limit_ms_(o.budget.time_limit_ms),
        cancel_(o.budget.cancel),
        stride_(stride) {}
  /// True when the search must stop; `why` is set to time_limit or cancelled.
  bool stop(Status& why) {
    if (++polls_ < stride_) return false;
    polls_ = 0;
    return stop_now(why);
  }
  bool stop_now(Status& why) {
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

/// A Path from polyline points: drops interior points where the polyline runs straight on (the
/// merged segment is the union of legal segments, so still legal, and crosses the same rays), and
/// keeps two points for a start equal to its goal. `found_ms`: when the search found it.
inline Path make_path(const std::vector<Point>& pts, double found_ms) {
  Path p;
  p.found_ms = found_ms;
  for (const Point& q : pts) {
    if (!p.points.empty() && p.points.back() == q) continue;
    while (p.points.size() >= 2) {
      const Point a = p.points[p.points.size() - 2], b = p.points.back();
      if (cross(b - a, q - b) == 0 && dot(b - a, q - b) > 0)
        p.points.pop_back();
      else
        break;
    }
    p.points.push_back(q);
  }
  if (p.points.size() == 1) p.points.push_back(p.points[0]);
  for (size_t i = 1; i < p.points.size(); ++i) p.length += map_length(p.points[i - 1], p.points[i]);
  return p;
}

/// The eight 8-grid steps: four orthogonal, then four diagonal.
inline constexpr int kStepX[8] = {1, -1, 0, 0, 1, 1, -1, -1};
inline constexpr int kStepY[8] = {0, 0, 1, -1, 1, -1, 1, -1};

/// An 8-grid step from a free cell: the target is free and, for a diagonal, both orthogonal
/// neighbours are free (no corner cutting).
inline bool step_allowed(const Grid& g, int x, int y, int d) {
  const int nx = x + kStepX[d], ny = y + kStepY[d];
  if (g.blocked(nx, ny)) return false;
  return d < 4 || (!g.blocked(nx, y) && !g.blocked(x, ny));
}

}  // namespace taut::baselines::detail
