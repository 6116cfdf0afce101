// common.hpp (private to the baselines): query checks, the time/cancel budget, path assembly.
#pragma once

#include <vector>

#include "options.hpp"
#include "taut/geometry.hpp"
#include "taut/grid.hpp"
#include "taut/path.hpp"
#include "taut/query.hpp"
#include "taut/search.hpp"
#include "termination.hpp"

namespace taut::baselines::detail {

/// The query contract's checks (taut/query.hpp): free ends, k >= 1.
inline void validate_query(const Grid& grid, Cell start, Cell goal, const BaselineOptions& o) {
  QueryOptions q;
  q.k = o.k;
  query::validate(grid, start, goal, q);
}

/// The time and cancel budget, as every search polls it.
using Termination = taut::detail::Termination;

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
