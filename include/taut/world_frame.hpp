// taut/world_frame.hpp: map units <-> world metres for maps placed in a robot's world frame.
#pragma once

#include "taut/grid.hpp"

namespace taut {

/// @brief A point in world coordinates (metres; x east, y north: y grows up).
struct WorldPoint {
  double x = 0;
  double y = 0;
};

/// @brief A rectangle of cells, bounds inclusive (x0 > x1 or y0 > y1: no cell).
struct CellBox {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  bool empty() const { return x0 > x1 || y0 > y1; }
};

/// @brief Where a map lies in the world, as ROS map_server defines it: `origin` is the pose of
/// the lower-left corner of the lower-left cell, `yaw` turns the map counter-clockwise about it.
///
/// Map units are taut's own: x is the column, y the row counted DOWN from the top edge of the
/// map (cell (x, y) covers [x, x+1] x [y, y+1]; row 0 is the image's first row, the top). The
/// world's y grows UP, so world = origin + R(yaw) * resolution * (map_x, height - map_y).
struct WorldFrame {
  double resolution = 1;  ///< metres per cell side (> 0)
  double origin_x = 0;    ///< world x of the map's lower-left corner
  double origin_y = 0;    ///< world y of the map's lower-left corner
  double yaw = 0;         ///< radians, counter-clockwise
  int height = 0;         ///< rows of the map (needed to flip y)

  /// Map units (x right, y down) to world metres.
  WorldPoint to_world(double map_x, double map_y) const;
  /// World metres to map units (the inverse of to_world).
  WorldPoint to_map(double world_x, double world_y) const;
  /// The cell containing a world point; it may lie outside the map. As in ROS, a point on an edge
  /// shared by two cells belongs to the one to its right (east) or above it (north).
  Cell to_cell(double world_x, double world_y) const;
  /// The cells that cover the world rectangle [x0, x1] x [y0, y1] (metres, axis-aligned in the
  /// world): the smallest cell rectangle whose union contains it, so a path that keeps out of
  /// the interior of those cells keeps out of the interior of the world rectangle. A cell is
  /// in it when its closed square meets the rectangle's interior: a rectangle side on a grid
  /// line does not take in the cells beyond it. With a yaw the map's grid is turned against the
  /// world, and the cells cover the rectangle's bounding box in map units (conservative). A map
  /// coordinate within a relative 1e-9 of a grid line is taken as on it, so that 30 m at 0.05 m
  /// per cell is the grid line 600 although 30 / 0.05 is not exact in binary. The box may
  /// reach outside the map (bounds are clamped to +-10^9).
  CellBox cells_covering(double x0, double y0, double x1, double y1) const;
  /// The world position of a cell's centre.
  WorldPoint cell_centre(Cell c) const { return to_world(c.x + 0.5, c.y + 0.5); }
};

}  // namespace taut
