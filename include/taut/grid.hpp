// taut/grid.hpp: the map as cells, its corners, and the padded bit planes the predicates read.
#pragma once

#include <bit>
#include <cstdint>
#include <span>
#include <vector>

namespace taut {

/// @brief A grid cell: x is the column (0..W-1), y the row (0..H-1), MovingAI convention.
struct Cell {
  int x = 0;
  int y = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

/// @brief A rectangle of bits with a one-bit blocked margin on every side, stored row-major in
/// 64-bit words so that a run of bits in one row is tested with a few word operations.
class BitPlane {
 public:
  BitPlane() = default;
  /// Creates a plane of `width` x `height` addressable bits, indices -1..width and -1..height;
  /// every bit, margin included, starts as `fill`.
  BitPlane(int width, int height, bool fill);

  int width() const { return width_; }
  int height() const { return height_; }

  /// Bit (x, y) for -1 <= x <= width, -1 <= y <= height.
  bool get(int x, int y) const {
    const int bx = x + 1;
    return (words_[static_cast<size_t>(y + 1) * stride_ + (bx >> 6)] >> (bx & 63)) & 1u;
  }
  void set(int x, int y, bool value) {
    const int bx = x + 1;
    uint64_t& w = words_[static_cast<size_t>(y + 1) * stride_ + (bx >> 6)];
    const uint64_t bit = uint64_t{1} << (bx & 63);
    w = value ? (w | bit) : (w & ~bit);
  }
  /// Words of row y (-1..height); bit x + 1 holds (x, y).
  const uint64_t* row_words(int y) const {
    return words_.data() + static_cast<size_t>(y + 1) * stride_;
  }
  uint64_t* row_words(int y) { return words_.data() + static_cast<size_t>(y + 1) * stride_; }
  size_t stride() const { return stride_; }
  /// Number of set bits in row y strictly before x (x within -1..width+1).
  int count_before(int y, int x) const;

  /// True when any bit (x, y) with x0 <= x <= x1 is set (x0, x1 within -1..width).
  bool any_in_row(int y, int x0, int x1) const;
  /// Smallest x in [x0, x1] with bit (x, y) set, or x1 + 1 when there is none.
  int find_set_in_row(int y, int x0, int x1) const { return find_in_row(row_words(y), x0, x1, 0); }
  /// Smallest x in [x0, x1] with bit (x, y) clear, or x1 + 1 when there is none.
  int find_clear_in_row(int y, int x0, int x1) const {
    return find_in_row(row_words(y), x0, x1, ~uint64_t{0});
  }

  /// The plane mirrored left-right and/or top-bottom, margins included.
  BitPlane mirrored(bool flip_x, bool flip_y) const;
  /// The plane with rows and columns exchanged.
  BitPlane transposed() const;

  friend bool operator==(const BitPlane&, const BitPlane&) = default;

 private:
  // The first column in x0..x1 of a padded row whose bit is `value` (x1 + 1 when none): one scan
  // for both searches, a word at a time; `flip` complements each word read (0 or all ones).
  // Inline: the visibility scan calls the two searches for every run of blocked cells.
  static int find_in_row(const uint64_t* row, int x0, int x1, uint64_t flip) {
    if (x0 > x1) return x1 + 1;
    const int b0 = x0 + 1, b1 = x1 + 1;
    int wi = b0 >> 6;
    const int wlast = b1 >> 6;
    uint64_t w = (row[wi] ^ flip) & (~uint64_t{0} << (b0 & 63));  // bits b0.. of the word
    while (true) {
      if (wi == wlast) w &= ~uint64_t{0} >> (63 - (b1 & 63));  // bits ..b1
      if (w) return wi * 64 + std::countr_zero(w) - 1;
      if (wi == wlast) return x1 + 1;
      w = row[++wi] ^ flip;
    }
  }

  int width_ = 0;
  int height_ = 0;
  size_t stride_ = 0;  // words per row
  std::vector<uint64_t> words_;
};

/// @brief A W x H map of free and blocked cells. Everything outside the map is blocked.
class Grid {
 public:
  Grid() = default;
  /// An all-free map of the given size (1 <= side <= kMaxSide).
  Grid(int width, int height);
  /// A map from row-major cells, nonzero meaning blocked.
  static Grid from_cells(int width, int height, std::span<const uint8_t> blocked);

  /// Largest accepted side: doubled coordinates and their products then fit in int64 easily.
  static constexpr int kMaxSide = 1 << 15;

  int width() const { return width_; }
  int height() const { return height_; }
  bool in_bounds(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  bool in_bounds(Cell c) const { return in_bounds(c.x, c.y); }
  /// Blocked cell test; cells outside the map are blocked.
  bool blocked(int x, int y) const { return cells_.get(x, y); }
  bool blocked(Cell c) const { return blocked(c.x, c.y); }
  void set_blocked(int x, int y, bool value);
  /// Number of blocked cells inside the map.
  int64_t blocked_count() const;

  /// The four cells around grid vertex (vx, vy), 0 <= vx <= W, 0 <= vy <= H, as a 4-bit mask:
  /// bit 0 = cell (vx-1, vy-1), bit 1 = (vx, vy-1), bit 2 = (vx-1, vy), bit 3 = (vx, vy).
  unsigned around(int vx, int vy) const {
    return unsigned(blocked(vx - 1, vy - 1)) | unsigned(blocked(vx, vy - 1)) << 1 |
           unsigned(blocked(vx - 1, vy)) << 2 | unsigned(blocked(vx, vy)) << 3;
  }
  /// Convex corner: exactly one of the four cells is blocked (a tangent-graph node).
  bool is_convex_corner(int vx, int vy) const {
    const unsigned m = around(vx, vy);
    return m != 0 && (m & (m - 1)) == 0;
  }
  /// A vertex no path may touch: all four cells blocked, or exactly two diagonal ones (pinch).
  bool is_blocked_vertex(int vx, int vy) const {
    const unsigned m = around(vx, vy);
    return m == 15u || m == 9u || m == 6u;
  }

  /// Vertex plane ((W+1) x (H+1)) with the convex corners set; the margin is clear.
  BitPlane convex_corner_plane() const;
  /// Vertex plane with the blocked vertices (is_blocked_vertex) set; the margin is set.
  BitPlane blocked_vertex_plane() const;

  /// The padded cell plane (bit set = blocked).
  const BitPlane& cells() const { return cells_; }

  /// A 64-bit hash of the size and the cells (FNV-1a over the rows), used to tie files to maps.
  uint64_t hash() const;

  friend bool operator==(const Grid&, const Grid&) = default;

 private:
  int width_ = 0;
  int height_ = 0;
  BitPlane cells_;
};

/// @brief Free-space regions: two free cells are connected exactly when they share an edge
/// (a diagonal step between two blocked cells would cross a pinch vertex, MODEL.md). Stored as
/// labelled horizontal runs of free cells, found with a union-find over the runs of adjacent rows.
class Regions {
 public:
  Regions() = default;
  explicit Regions(const Grid& grid) { assign(grid); }
  /// The regions of `grid`, reusing this object's memory (the graph update).
  void assign(const Grid& grid);
  /// The regions of `grid`, a map that differs from the one of `before` only in cells of the
  /// rectangle [x0, x1] x [y0, y1] (which only became blocked, or with `freed` only free), when
  /// they follow from `before` locally: the free cells of the rectangle grown by one cell all
  /// connected within it, and all of one region before; the region keeping its first cell in
  /// row-major order. Returns false otherwise (this object is then unspecified): assign() then.
  bool assign_local(const Grid& grid, const Regions& before, int x0, int y0, int x1, int y1,
                    bool freed);
  /// Region label of a free cell, or -1 for a blocked or outside cell.
  int32_t label(Cell c) const;
  int32_t count() const { return count_; }

 private:
  struct Run {
    int32_t x0, x1;  // inclusive
    int32_t label;
  };
  int width_ = 0;
  int height_ = 0;
  int32_t count_ = 0;
  std::vector<uint32_t> row_start_;  // runs of row y: row_start_[y] .. row_start_[y + 1] - 1
  std::vector<Run> runs_;
};

}  // namespace taut
