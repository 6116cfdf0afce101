// taut/path.hpp: a path as the library returns it.
#pragma once

#include <vector>

#include "taut/geometry.hpp"

namespace taut {

/// @brief A polyline from the start cell's centre to the goal cell's centre. Points are in
/// doubled coordinates (bends are convex corners: even; the ends are centres: odd). Map units
/// are points[i].x / 2.0. A path whose start equals its goal has two equal points.
struct Path {
  std::vector<Point> points;
  double length = 0;  ///< sum of the segment lengths, in map units
  /// Milliseconds from the start of the search call until it found this path (0 when the path
  /// did not come from a search). The first K found are what a search for K would return.
  double found_ms = 0;
};

/// Sum of the segment lengths of a polyline, in map units.
double polyline_length(const std::vector<Point>& points);

}  // namespace taut
