// world_frame.cpp: the map <-> world transform of ROS occupancy maps.
#include "taut/world_frame.hpp"

#include <algorithm>
#include <cmath>

namespace taut {

namespace {

// World point -> (column, rows from the bottom edge) in cell units, before flipping y.
WorldPoint to_grid_up(const WorldFrame& f, double world_x, double world_y) {
  double gx = world_x - f.origin_x, gy = world_y - f.origin_y;
  if (f.yaw != 0) {
    const double c = std::cos(f.yaw), s = std::sin(f.yaw);
    const double rx = c * gx + s * gy, ry = -s * gx + c * gy;
    gx = rx;
    gy = ry;
  }
  return {gx / f.resolution, gy / f.resolution};
}

// floor() as an int, clamped so that far-away (or NaN) points stay far outside any map.
int floor_int(double v) {
  const double f = std::floor(v);
  if (!(f > -1e9)) return -1000000000;
  if (f > 1e9) return 1000000000;
  return static_cast<int>(f);
}

// A map coordinate snapped to the nearest grid line when within a relative 1e-9 of it.
double snapped(double v) {
  const double r = std::round(v);
  return std::fabs(v - r) <= 1e-9 * std::max(1.0, std::fabs(v)) ? r : v;
}

}  // namespace

WorldPoint WorldFrame::to_world(double map_x, double map_y) const {
  const double gx = map_x * resolution;
  const double gy = (height - map_y) * resolution;
  if (yaw == 0) return {origin_x + gx, origin_y + gy};
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {origin_x + c * gx - s * gy, origin_y + s * gx + c * gy};
}

WorldPoint WorldFrame::to_map(double world_x, double world_y) const {
  const WorldPoint g = to_grid_up(*this, world_x, world_y);
  return {g.x, height - g.y};
}

Cell WorldFrame::to_cell(double world_x, double world_y) const {
  // Like nav2's worldToMap: floor in the world's upward row order (row 0 at the bottom), so a
  // point on an edge between two rows belongs to the upper one; then flip to taut's rows.
  const WorldPoint g = to_grid_up(*this, world_x, world_y);
  const int up = floor_int(g.y);
  return {floor_int(g.x), up <= -1000000000 ? 1000000000 : height - 1 - up};
}

CellBox WorldFrame::cells_covering(double x0, double y0, double x1, double y1) const {
  const double xs[2] = {x0, x1}, ys[2] = {y0, y1};
  double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
  for (const double wx : xs)
    for (const double wy : ys) {
      const WorldPoint m = to_map(wx, wy);
      lo_x = std::min(lo_x, m.x);
      hi_x = std::max(hi_x, m.x);
      lo_y = std::min(lo_y, m.y);
      hi_y = std::max(hi_y, m.y);
    }
  // Cells floor(lo) .. ceil(hi) - 1 cover [lo, hi], and no fewer do.
  const auto ceil_int = [](double v) { return -floor_int(-v); };
  return {floor_int(snapped(lo_x)), floor_int(snapped(lo_y)), ceil_int(snapped(hi_x)) - 1,
          ceil_int(snapped(hi_y)) - 1};
}

}  // namespace taut
