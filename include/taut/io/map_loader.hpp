// taut/io/map_loader.hpp: one entry point that reads a map file of any supported kind.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "taut/grid.hpp"
#include "taut/io/ros_map.hpp"
#include "taut/world_frame.hpp"

namespace taut::io {

/// @brief How to read a map. Every field has a default that reads the file as it is, so new
/// options (inflation, unknown-cell policy, a world frame) are added without changing callers.
struct MapLoadOptions {
  /// "" detects the kind from the extension, then the content; "movingai" or "ros" forces it.
  std::string kind;
  /// Clearance radius R (taut/inflate.hpp): cells for a MovingAI map, metres for a ROS map; 0
  /// none. Every cell whose closed square comes closer than R to a blocked cell's is blocked, so
  /// every point of every path is at least R from every cell blocked in the map as read. Metres
  /// become cells by dividing by the resolution; when the squared result is within a relative
  /// 1e-9 of an integer it is taken as that integer, so that 0.15 m at 0.05 m per cell is
  /// exactly 3 cells although neither decimal is exact in binary.
  double inflate = 0;
  /// ROS maps: what unknown cells (-1) become on the grid.
  UnknownCells unknown = UnknownCells::blocked;
};

/// @brief A map as read: the grid the library works on, where it came from and what it was.
struct LoadedMap {
  Grid grid;
  std::string path;
  std::string kind;  ///< "movingai" or "ros"
  /// ROS maps: where the map lies in the world (metres); absent for MovingAI maps.
  std::optional<WorldFrame> frame;
  /// The inflation applied: cells whose squared gap to a blocked cell (taut/inflate.hpp) is at
  /// most this were blocked (-1: none).
  int64_t inflate_max_squared_gap = -1;
  /// The grid before inflation; empty (0 x 0) when there was none (then it is `grid`).
  Grid as_read;
  /// ROS maps: the cells map_server calls unknown (-1) as blocked bits, whatever `--unknown`
  /// made of them; empty (0 x 0) for maps without unknown cells (MovingAI).
  Grid unknown;
  /// The grid before inflation (`as_read`, or `grid` when nothing was inflated).
  const Grid& grid_as_read() const { return as_read.width() > 0 ? as_read : grid; }
  int64_t blocked_before_inflation = 0;  ///< blocked cells of the map as read
};

/// @brief A clearance radius in metres as the squared-gap bound that inflate_within takes (the
/// largest integer below R^2, R in cells), by the rule of MapLoadOptions::inflate (divide by the
/// resolution; a squared result within a relative 1e-9 of an integer m is m, giving m - 1); -1
/// for 0 m. Throws std::invalid_argument when `metres` is negative or not finite.
int64_t squared_cells_from_metres(double metres, double resolution);

/// @brief Reads a map file and applies the options (inflation last). Throws InputError naming the
/// file (and line) when it cannot be read or is malformed, or when its kind is not recognised;
/// std::invalid_argument when the inflation radius is negative or not finite.
LoadedMap load_map(const std::string& path, const MapLoadOptions& options = {});

}  // namespace taut::io
