// taut/verify.hpp: an independent check of a query's answer against the model (MODEL.md), used
// by `taut check` and by the tests. It shares no code with the search.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "taut/grid.hpp"
#include "taut/path.hpp"

namespace taut {

/// Problems listed per path, and in all (see verify_answer).
inline constexpr size_t kMaxProblemsPerPath = 20;
inline constexpr size_t kMaxProblems = 200;

/// @brief The outcome of verify_answer: one line per defect found, none when the answer is valid.
struct VerifyReport {
  bool ok() const { return problems.empty(); }
  std::vector<std::string> problems;
};

/// @brief Checks that `paths` is a valid answer of the query start -> goal on `grid`.
///
/// Checks: start and goal are in the map and free; every path runs from the centre of start to
/// the centre of goal (when start == goal the only legal path is the two points [s, s]); every
/// point is in the map; every segment is legal; every interior point is a convex corner, both its
/// segments are tangent there and the turn is taut; no point occurs twice; no two non-adjacent
/// segments touch; the stored length is the sum of the segment lengths (relative 1e-9); the paths
/// come in non-decreasing length; no two paths have the same reduced homotopy word. An empty list
/// is accepted: whether it is right depends on the search's constraints and budgets.
///
/// Each problem is one line such as "path 3: segment 2 (12,7)-(20,9) crosses a blocked cell or
/// a pinch vertex", with paths, segments and points numbered from 0 and coordinates in map units.
/// A path's check stops after kMaxProblemsPerPath problems, and no further path is checked once
/// kMaxProblems are listed (a line says so each time), so a broken answer gets a report of
/// bounded size.
VerifyReport verify_answer(const Grid& grid, Cell start, Cell goal, const std::vector<Path>& paths);

/// @brief The first `limit` pairs (i, j), j >= i + 2, of non-adjacent segments p[i]p[i+1] and
/// p[j]p[j+1] of a polyline that touch (segments_touch), in lexicographic order: what the
/// all-pairs test finds, exactly. Segments are filed in a uniform grid of buckets (about one per
/// segment) and only segments sharing a bucket are compared, so a path whose segments spread over
/// the map is checked in about linear time (a 100,000-bend maze path in milliseconds, see
/// docs/errors.md); many segments crowding one bucket are compared pairwise.
std::vector<std::pair<size_t, size_t>> touching_segment_pairs(const std::vector<Point>& p,
                                                              size_t limit);

}  // namespace taut
