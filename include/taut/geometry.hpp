// taut/geometry.hpp: exact predicates on doubled integer coordinates (MODEL.md, "Exactness").
//
// Every coordinate is doubled: grid vertex (X, Y) is the point (2X, 2Y) and the centre of cell
// (x, y) is (2x+1, 2y+1). All predicates are integer computations; nothing here uses floating
// point.
#pragma once

#include <cmath>
#include <cstdint>

#include "taut/grid.hpp"

namespace taut {

/// @brief A point or vector in doubled coordinates.
struct Point {
  int64_t x = 0;
  int64_t y = 0;
  friend bool operator==(const Point&, const Point&) = default;
  friend constexpr Point operator-(Point a, Point b) { return {a.x - b.x, a.y - b.y}; }
  friend constexpr Point operator+(Point a, Point b) { return {a.x + b.x, a.y + b.y}; }
  friend constexpr Point operator-(Point a) { return {-a.x, -a.y}; }
};

/// Doubled coordinates of grid vertex (vx, vy) and of the centre of a cell.
constexpr Point vertex_point(int vx, int vy) {
  return {2 * int64_t{vx}, 2 * int64_t{vy}};
}
constexpr Point centre_point(Cell c) {
  return {2 * int64_t{c.x} + 1, 2 * int64_t{c.y} + 1};
}

/// Floor and ceiling of a / b for b != 0 (C++ '/' truncates toward zero).
constexpr int64_t floor_div(int64_t a, int64_t b) {
  const int64_t q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}
constexpr int64_t ceil_div(int64_t a, int64_t b) {
  return -floor_div(-a, b);
}

constexpr int64_t cross(Point a, Point b) {
  return a.x * b.y - a.y * b.x;
}
constexpr int64_t dot(Point a, Point b) {
  return a.x * b.x + a.y * b.y;
}
constexpr int sign(int64_t v) {
  return (v > 0) - (v < 0);
}
/// Orientation of c relative to the directed line a->b: +1, -1 or 0 (collinear).
constexpr int orient(Point a, Point b, Point c) {
  return sign(cross(b - a, c - a));
}

/// Euclidean length in map units (half the doubled length). The only floating point: a result.
inline double map_length(Point a, Point b) {
  const double dx = double(b.x - a.x), dy = double(b.y - a.y);
  return 0.5 * std::sqrt(dx * dx + dy * dy);
}

/// True when the closed segments ab and cd share at least one point.
bool segments_touch(Point a, Point b, Point c, Point d);

/// @brief The quadrant of a convex corner's blocked cell, as signs: the cell lies in the
/// direction (qx, qy) from the corner.
struct Quadrant {
  int8_t qx = 1;
  int8_t qy = 1;
  constexpr int type() const { return qx * qy; }
  constexpr Point dir() const { return {qx, qy}; }
  friend bool operator==(const Quadrant&, const Quadrant&) = default;
};

/// The blocked quadrant of convex corner (vx, vy); the vertex must be a convex corner.
Quadrant corner_quadrant(const Grid& grid, int vx, int vy);

/// A segment leaving convex corner with blocked quadrant q in direction d neither enters the
/// blocked cell nor, continued backwards past the corner, would enter it: d lies in the closed
/// quadrants beside the blocked one (MODEL.md, edge tangency; the same test at either end).
constexpr bool tangent_direction(Quadrant q, Point d) {
  return sign(d.x) * sign(d.y) * q.type() <= 0 && (d.x != 0 || d.y != 0);
}

/// Taut turn u -> v -> w at convex corner v with blocked quadrant qv: the blocked cell lies
/// strictly inside the cone at v spanned by the directions to u and to w (angle below 180).
constexpr bool taut_turn(Point u, Point v, Point w, Quadrant qv) {
  const Point a = u - v, b = w - v, q = qv.dir();
  const int s = sign(cross(a, b));
  return s != 0 && sign(cross(a, q)) == s && sign(cross(q, b)) == s;
}

/// @brief Exact segment legality on a grid: a segment is legal when it never meets the interior
/// of the union of blocked cells nor a blocked vertex (pinch or four blocked cells).
///
/// Holds bit planes of cells and blocked vertices, and their transposes so that steep segments
/// are walked row by row too; a legality test costs O(min(|dx|, |dy|)) word operations.
class LineOfSight {
 public:
  LineOfSight() = default;
  explicit LineOfSight(const Grid& grid);

  /// Legal segment between two points of the closed map rectangle (doubled coordinates).
  bool legal(Point p, Point q) const;
  /// A single point is legal: not inside a blocked cell, on an edge between two blocked cells,
  /// or on a blocked vertex.
  bool legal_point(Point p) const;

  const BitPlane& cells() const { return cells_; }
  /// Bit (vx, vy) set when vertex (vx, vy) is blocked (pinch or four blocked cells).
  const BitPlane& blocked_vertices() const { return vertices_; }

 private:
  friend class GraphUpdater;  // patches the planes of an updated map (graph_update.hpp)
  BitPlane cells_, cells_t_;
  BitPlane vertices_, vertices_t_;
};

}  // namespace taut
