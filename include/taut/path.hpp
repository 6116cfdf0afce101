// taut/path.hpp: a path as the library returns it.
#pragma once

#include <cstddef>
#include <vector>

#include "taut/geometry.hpp"

namespace taut {

/// @brief A point in map units: x the column coordinate, y the row coordinate; cell (c, r) is
/// the square [c, c + 1] x [r, r + 1], its centre (c + 0.5, r + 0.5).
struct MapPoint {
  double x = 0, y = 0;
  bool operator==(const MapPoint&) const = default;
};

/// @brief A polyline from the start cell's centre to the goal cell's centre. Points are in
/// doubled coordinates (bends are convex corners: even; the ends are centres: odd). Map units
/// are points[i].x / 2.0. A path whose start equals its goal has two equal points.
struct Path {
  std::vector<Point> points;
  double length = 0;  ///< sum of the segment lengths, in map units
  /// Milliseconds from the start of the search call until it found this path (0 when the path
  /// did not come from a search). The first K found are what a search for K would return.
  double found_ms = 0;

  /// Number of points (at least two in every path the library returns).
  size_t size() const { return points.size(); }
  /// Point i in map units (exact: every coordinate is a whole or a half number).
  MapPoint point(size_t i) const { return {points[i].x / 2.0, points[i].y / 2.0}; }
  /// Every point in map units.
  std::vector<MapPoint> map_points() const {
    std::vector<MapPoint> out;
    out.reserve(points.size());
    for (size_t i = 0; i < points.size(); ++i) out.push_back(point(i));
    return out;
  }
};

/// Sum of the segment lengths of a polyline, in map units.
double polyline_length(const std::vector<Point>& points);

}  // namespace taut
