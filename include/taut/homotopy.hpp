// taut/homotopy.hpp: an independent, complete homotopy invariant of paths (MODEL.md, "Paths and
// topology"): the reduced word of signed crossings of one ray per interior obstacle.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "taut/geometry.hpp"
#include "taut/grid.hpp"

namespace taut {

/// @brief Reduced crossing words of polylines on a grid map; two paths with the same end points
/// are homotopic in the free space exactly when their words are equal.
///
/// Obstacles are the 8-connected components of blocked cells that touch no border cell (a cell
/// in row 0, row H-1, column 0 or column W-1); components touching the border are part of the
/// outer boundary and need no ray. Obstacle i is represented by the centre P of its topmost cell
/// (smallest y, then smallest x) and cut by the ray P + t (1, -M), t >= 0, M = 2H + 3, in doubled
/// coordinates: upwards (towards row 0), slanted right by less than half a cell over the map
/// height, so within the map it stays inside the doubled x range [P.x, P.x + 1) of its cell
/// column. Hence no two rays meet, no grid vertex or cell centre other than P lies on a ray, and
/// no segment between such points is parallel to one: every crossing is proper and decided by
/// exact integer orientation tests.
///
/// Sign: looking along a ray (upwards on the map, y decreasing), a segment crossing ray i from
/// its left (smaller x) to its right (larger x) appends letter +(i + 1), the other way -(i + 1).
/// So passing an obstacle above (on the row-0 side) heading towards larger x gives +(i + 1).
/// Obstacles are numbered in the order of their representative points (row-major).
class HomotopyWords {
 public:
  using Word = std::vector<int32_t>;

  /// Obstacles of fewer than `min_cells` cells get no ray: words then ignore them, so paths
  /// that differ only around such small obstacles have equal words (QueryOptions::
  /// min_obstacle_cells).
  explicit HomotopyWords(const Grid& grid, size_t min_cells = 0);

  /// Number of obstacles (rays).
  size_t obstacle_count() const { return rays_.size(); }
  /// Representative point (doubled coordinates) of obstacle i.
  Point representative(size_t i) const { return rays_[i]; }

  /// Appends the letters of segment a -> b (doubled coordinates, inside the map) in the order the
  /// segment meets the rays, keeping `w` reduced (a letter cancels an inverse letter on top).
  /// Costs one test per ray in the cell columns the segment spans.
  void append_segment(Word& w, Point a, Point b) const;
  /// The reduced word of a polyline.
  Word word(std::span<const Point> polyline) const;
  /// @brief The reduced word of a polyline on a finer lattice: its points are in doubled
  /// coordinates times `scale` (1 <= scale <= 2^20), inside the map, none on an obstacle's
  /// representative point. Equal to word() for scale 1 and the same rays. A point may lie on a
  /// ray's line: it counts as lying on the ray's right (a fixed symbolic perturbation of each
  /// point), so the crossings of consecutive segments stay consistent. Used for sampled curves
  /// (trajectory.hpp); exact, on 128-bit integers.
  Word word_scaled(std::span<const Point> polyline, int64_t scale) const;
  /// Same homotopy class, for two paths with the same end points.
  static bool same_class(const Word& a, const Word& b) { return a == b; }

  /// @brief A name of a path's class that survives moves of its start (docs/integration.md,
  /// "Replanning").
  ///
  /// The reduced word of the loop from the path's last point (the goal): the straight segment
  /// back to its first point (through obstacles if need be), then the path; written as letters
  /// "+x,y" or "-x,y" separated by spaces, each obstacle named by its representative cell (column
  /// x, row y: its topmost cell, the leftmost of those) with the sign rule above; "" for the
  /// class of the straight segment. For fixed ends it is as exact as the word (equal exactly
  /// for homotopic paths). When the start moves, the word of the straight segment and the path's
  /// gain or lose the same letters at the start, which cancel: the signature stays as long as
  /// the straight segment from start to goal does not sweep over a representative cell's centre.
  /// A goal that moves across a ray changes it (by a letter at each end).
  std::string signature(std::span<const Point> polyline) const;

 private:
  int width_ = 0;
  int64_t slope_ = 0;                // M
  std::vector<Point> rays_;          // representative point per obstacle
  std::vector<uint32_t> col_begin_;  // CSR by cell column: rays of column c are
  std::vector<uint32_t> col_rays_;   //   col_rays_[col_begin_[c] .. col_begin_[c + 1])
};

}  // namespace taut
