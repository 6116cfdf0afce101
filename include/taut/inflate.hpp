// taut/inflate.hpp: clearance for a robot of radius R: block every cell that comes closer than R
// to a blocked cell, decided exactly on integers (core, no I/O).
#pragma once

#include <cstdint>
#include <vector>

#include "taut/grid.hpp"

namespace taut {

/// @brief Squared Euclidean distance from every cell centre to the nearest blocked cell centre
/// inside the map (row-major, W * H entries; 0 on blocked cells), computed exactly on integers
/// (Meijster, Roerdink and Hesselink's linear-time transform). When the map has no blocked cell
/// every entry is INT64_MAX. Cells outside the map are not obstacles here (see inflate).
std::vector<int64_t> squared_distance_to_blocked(const Grid& grid);

/// @brief The largest integer n with n <= r * r, decided exactly (no rounding of r * r), for
/// a finite r >= 0.
int64_t squared_radius_floor(double r);

/// @brief The largest integer n with n < r * r, decided exactly, for a finite r >= 0 (-1 for
/// r = 0). Squared distances between cells are integers, so `d2 < r^2` iff `d2 <= this`.
int64_t squared_radius_below(double r);

/// @brief Clearance: the grid with every cell blocked whose closed square comes closer than
/// `radius_cells` to the closed square of a blocked cell (strictly closer: a cell at distance
/// exactly R stays free).
///
/// The guarantee, for paths of the model (MODEL.md) on the result: a path never enters the
/// interior of the blocked union, so every point of it lies in the closed square of a cell that
/// is free in the result, and every such square is at distance >= R from every blocked cell of
/// `grid`. So every point of every path is at least R from every blocked cell of `grid`, the
/// corners and edges the path touches included. R = 0 returns the grid unchanged; any R > 0
/// blocks at least the eight neighbours of every blocked cell (a path sliding along an obstacle
/// is at distance 0 from it).
///
/// The distance between the squares of cells offset by (dx, dy) is the Euclidean norm of the gap
/// (max(0, |dx| - 1), max(0, |dy| - 1)); a cell is blocked when its squared gap to some blocked
/// cell is below R^2.
///
/// Only blocked cells inside the map count. The outside of the map stays blocked for paths as
/// always, but it does not push obstacles inward: maps whose border is open space (a ROS map is
/// usually padded with unknown space, a MovingAI map is often walled anyway) would otherwise
/// lose a band of R cells along every side.
/// Throws std::invalid_argument when radius_cells is negative or not finite.
Grid inflate(const Grid& grid, double radius_cells);

/// @brief The same with the radius given as its squared-gap bound: blocks every cell whose
/// squared gap (above) to a blocked cell is at most `max_squared_gap` (< 0: none, the grid
/// unchanged). inflate(g, r) is inflate_within(g, squared_radius_below(r)).
Grid inflate_within(const Grid& grid, int64_t max_squared_gap);

}  // namespace taut
