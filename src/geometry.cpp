// geometry.cpp: exact segment predicates and the row-by-row legality walk.
#include "taut/geometry.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace taut {

namespace {

bool on_segment(Point a, Point b, Point p) {  // p collinear with ab
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

// Cells plane and blocked-vertex plane in one orientation (plain or transposed).
struct Planes {
  const BitPlane& cells;
  const BitPlane& vertices;
};

bool point_legal(const Planes& pl, Point p) {
  const bool ex = (p.x & 1) == 0, ey = (p.y & 1) == 0;
  if (ex && ey) return !pl.vertices.get(int(p.x / 2), int(p.y / 2));
  if (ex) {
    const int r = int((p.y - 1) / 2), c = int(p.x / 2);
    return !(pl.cells.get(c - 1, r) && pl.cells.get(c, r));
  }
  if (ey) {
    const int c = int((p.x - 1) / 2), r = int(p.y / 2);
    return !(pl.cells.get(c, r - 1) && pl.cells.get(c, r));
  }
  return !pl.cells.get(int((p.x - 1) / 2), int((p.y - 1) / 2));
}

// Legality of a segment with |dx| >= |dy|, walked row by row.
bool legal_shallow(const Planes& pl, Point p, Point q) {
  if (p.y > q.y || (p.y == q.y && p.x > q.x)) std::swap(p, q);
  if (!point_legal(pl, p) || !point_legal(pl, q)) return false;
  const int64_t dx = q.x - p.x, dy = q.y - p.y;
  if (dx == 0 && dy == 0) return true;
  if (dy == 0) {  // horizontal, p.x < q.x
    const int c0 = int(floor_div(p.x, 2)), c1 = int(ceil_div(q.x, 2)) - 1;
    if (p.y & 1) return !pl.cells.any_in_row(int((p.y - 1) / 2), c0, c1);
    const int j = int(p.y / 2);
    // Along grid line j: no edge with blocked cells on both sides, no blocked vertex.
    for (int c = pl.cells.find_set_in_row(j - 1, c0, c1); c <= c1;
         c = pl.cells.find_set_in_row(j - 1, c + 1, c1))
      if (pl.cells.get(c, j)) return false;
    return !pl.vertices.any_in_row(j, int(ceil_div(p.x, 2)), int(floor_div(q.x, 2)));
  }
  // General position: dy > 0, dx != 0. Rows crossed by the open segment.
  const int r0 = int(floor_div(p.y, 2)), r1 = int(ceil_div(q.y, 2)) - 1;
  for (int r = r0; r <= r1; ++r) {
    const int64_t ylo = std::max<int64_t>(p.y, 2 * r), yhi = std::min<int64_t>(q.y, 2 * r + 2);
    // X(Y) = p.x + dx (Y - p.y) / dy, as numerators over dy.
    int64_t na = p.x * dy + dx * (ylo - p.y), nb = p.x * dy + dx * (yhi - p.y);
    if (na > nb) std::swap(na, nb);
    const int c0 = int(floor_div(na, 2 * dy)), c1 = int(ceil_div(nb, 2 * dy)) - 1;
    if (pl.cells.any_in_row(r, c0, c1)) return false;
  }
  // Grid vertices on the segment: the pinch rule.
  const int64_t g = std::gcd(dx < 0 ? -dx : dx, dy);
  const int64_t sx = dx / g, sy = dy / g;
  if ((sx & 1) == 0 && (sy & 1) == 0) return true;  // cannot happen with g the gcd
  for (int64_t k = 1; k < g; ++k) {
    const int64_t x = p.x + k * sx, y = p.y + k * sy;
    if ((x & 1) == 0 && (y & 1) == 0 && pl.vertices.get(int(x / 2), int(y / 2))) return false;
  }
  return true;
}

}  // namespace

bool segments_touch(Point a, Point b, Point c, Point d) {
  // Most pairs tested are apart: c and d strictly on one side of line ab (or a and b of cd).
  const int o1 = orient(a, b, c), o2 = orient(a, b, d);
  if (o1 == o2 && o1 != 0) return false;
  const int o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o3 == o4 && o3 != 0) return false;
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
         (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}

Quadrant corner_quadrant(const Grid& grid, int vx, int vy) {
  switch (grid.around(vx, vy)) {
    case 1u:
      return {-1, -1};
    case 2u:
      return {1, -1};
    case 4u:
      return {-1, 1};
    case 8u:
      return {1, 1};
    default:
      throw std::invalid_argument("corner_quadrant: vertex is not a convex corner");
  }
}

LineOfSight::LineOfSight(const Grid& grid) : cells_(grid.cells()) {
  vertices_ = grid.blocked_vertex_plane();
  cells_t_ = cells_.transposed();
  vertices_t_ = vertices_.transposed();
}

bool LineOfSight::legal_point(Point p) const {
  return point_legal({cells_, vertices_}, p);
}

bool LineOfSight::legal(Point p, Point q) const {
  const int64_t adx = q.x > p.x ? q.x - p.x : p.x - q.x;
  const int64_t ady = q.y > p.y ? q.y - p.y : p.y - q.y;
  if (adx >= ady) return legal_shallow({cells_, vertices_}, p, q);
  return legal_shallow({cells_t_, vertices_t_}, {p.y, p.x}, {q.y, q.x});
}

}  // namespace taut
