// grid.cpp: bit planes, the map grid and its free-space regions.
#include "taut/grid.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>
#include <string>

#include "fnv1a.hpp"

namespace taut {

BitPlane::BitPlane(int width, int height, bool fill)
    : width_(width),
      height_(height),
      stride_((static_cast<size_t>(width) + 2 + 63) / 64),
      words_(stride_ * (static_cast<size_t>(height) + 2), fill ? ~uint64_t{0} : 0) {}

int BitPlane::count_before(int y, int x) const {
  const uint64_t* row = row_words(y);
  const int b = x + 1;
  int n = 0;
  for (int i = 0; i < (b >> 6); ++i) n += std::popcount(row[i]);
  if (b & 63) n += std::popcount(row[b >> 6] & ((uint64_t{1} << (b & 63)) - 1));
  return n;
}

bool BitPlane::any_in_row(int y, int x0, int x1) const {
  return find_set_in_row(y, x0, x1) <= x1;
}

namespace {
uint64_t reverse_bits(uint64_t v) {
  v = ((v >> 1) & 0x5555555555555555ull) | ((v & 0x5555555555555555ull) << 1);
  v = ((v >> 2) & 0x3333333333333333ull) | ((v & 0x3333333333333333ull) << 2);
  v = ((v >> 4) & 0x0F0F0F0F0F0F0F0Full) | ((v & 0x0F0F0F0F0F0F0F0Full) << 4);
  return __builtin_bswap64(v);
}
}  // namespace

BitPlane BitPlane::mirrored(bool flip_x, bool flip_y) const {
  BitPlane out(width_, height_, false);
  const size_t bits = static_cast<size_t>(width_) + 2;
  const int shift = int(stride_ * 64 - bits);  // unused high bits of a row
  std::vector<uint64_t> tmp(stride_ + 1, 0);
  for (int y = -1; y <= height_; ++y) {
    const uint64_t* src = words_.data() + static_cast<size_t>(y + 1) * stride_;
    const int ty = flip_y ? height_ - 1 - y : y;
    uint64_t* dst = out.words_.data() + static_cast<size_t>(ty + 1) * stride_;
    if (!flip_x) {
      std::copy(src, src + stride_, dst);
      continue;
    }
    // Reverse the whole row of stride*64 bits, then drop the unused bits off the low end.
    for (size_t k = 0; k < stride_; ++k) tmp[k] = reverse_bits(src[stride_ - 1 - k]);
    tmp[stride_] = 0;
    for (size_t k = 0; k < stride_; ++k)
      dst[k] = shift == 0 ? tmp[k] : (tmp[k] >> shift) | (tmp[k + 1] << (64 - shift));
    // Clear what lies beyond the row.
    const int last = int(bits & 63);
    if (last) dst[stride_ - 1] &= (uint64_t{1} << last) - 1;
  }
  return out;
}

namespace {
// Bit j of a[i] goes to bit i of a[j] (a 64 x 64 bit matrix, bit 0 = column 0).
void transpose64(uint64_t* a) {
  uint64_t m = 0x00000000ffffffffull;
  for (int j = 32; j != 0; j >>= 1, m ^= m << j)
    for (int k = 0; k < 64; k = ((k | j) + 1) & ~j) {
      const uint64_t t = ((a[k] >> j) ^ a[k | j]) & m;
      a[k] ^= t << j;
      a[k | j] ^= t;
    }
}
}  // namespace

// In 64 x 64 blocks: graph loading rebuilds the transposed planes of every map it reads.
BitPlane BitPlane::transposed() const {
  BitPlane out(height_, width_, false);
  const size_t rows = size_t(height_) + 2, cols = size_t(width_) + 2;  // margins included
  uint64_t block[64];
  for (size_t r0 = 0; r0 < rows; r0 += 64)
    for (size_t c = 0; c < stride_; ++c) {
      for (size_t i = 0; i < 64; ++i) block[i] = r0 + i < rows ? words_[(r0 + i) * stride_ + c] : 0;
      transpose64(block);
      // Row i of the block is source column c * 64 + i, holding source rows r0 ...
      for (size_t i = 0; i < 64 && c * 64 + i < cols; ++i)
        out.words_[(c * 64 + i) * out.stride_ + r0 / 64] = block[i];
    }
  return out;
}

Grid::Grid(int width, int height) : width_(width), height_(height) {
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide)
    throw std::invalid_argument("grid size " + std::to_string(width) + "x" +
                                std::to_string(height) + " is outside 1.." +
                                std::to_string(kMaxSide));
  cells_ = BitPlane(width, height, true);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) cells_.set(x, y, false);
}

Grid Grid::from_cells(int width, int height, std::span<const uint8_t> blocked) {
  Grid g(width, height);
  if (blocked.size() != static_cast<size_t>(width) * static_cast<size_t>(height))
    throw std::invalid_argument("cell array size does not match the grid size");
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (blocked[static_cast<size_t>(y) * width + x]) g.cells_.set(x, y, true);
  return g;
}

void Grid::set_blocked(int x, int y, bool value) {
  if (!in_bounds(x, y)) throw std::out_of_range("set_blocked outside the map");
  cells_.set(x, y, value);
}

int64_t Grid::blocked_count() const {
  int64_t n = 0;
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) n += blocked(x, y);
  return n;
}

uint64_t Grid::hash() const {
  uint64_t h = detail::kGridHashOffset;
  auto mix = [&h](uint64_t byte) { h = detail::fnv1a_step(h, byte); };
  for (int s = 0; s < 32; s += 8) mix((static_cast<uint32_t>(width_) >> s) & 0xff);
  for (int s = 0; s < 32; s += 8) mix((static_cast<uint32_t>(height_) >> s) & 0xff);
  // Each row as bytes of 8 cells, cell x at bit x % 8 of byte x / 8, read a word at a time.
  const size_t stride = cells_.stride();
  const size_t bytes = (static_cast<size_t>(width_) + 7) / 8;
  const uint64_t last_mask = width_ % 8 ? (uint64_t{1} << (width_ % 8)) - 1 : 0xff;
  for (int y = 0; y < height_; ++y) {
    const uint64_t* row = cells_.row_words(y);
    for (size_t k = 0; k < bytes; ++k) {
      const size_t i = k / 8;
      // Bits 1.. of the padded row are cells 0..; drop the margin bit.
      const uint64_t w = (row[i] >> 1) | (i + 1 < stride ? row[i + 1] << 63 : 0);
      uint64_t byte = (w >> (8 * (k % 8))) & 0xff;
      if (k + 1 == bytes) byte &= last_mask;
      mix(byte);
    }
  }
  return h;
}

namespace {

// For vertex row vy, calls out(i, la, ra, lb, rb) for each word i of a vertex-plane row (bit
// vx + 1 = vertex vx) with the four cells around each vertex: l = column vx - 1, r = column vx,
// a = row vy - 1, b = row vy. Bits past vertex W are garbage.
template <class Out>
void vertex_words(const BitPlane& cells, size_t vstride, int vy, Out&& out) {
  const uint64_t* a = cells.row_words(vy - 1);
  const uint64_t* b = cells.row_words(vy);
  const size_t cstride = cells.stride();
  uint64_t carry_a = 0, carry_b = 0;
  for (size_t i = 0; i < vstride; ++i) {
    const uint64_t wa = i < cstride ? a[i] : 0, wb = i < cstride ? b[i] : 0;
    // Cell x is bit x + 1 and vertex vx bit vx + 1: cell vx is r, cell vx - 1 (one bit lower) l.
    out(i, (wa << 1) | carry_a, wa, (wb << 1) | carry_b, wb);
    carry_a = wa >> 63;
    carry_b = wb >> 63;
  }
}

// Mask of the bits of vertices 0..W (bits 1..W+1) in word i of a vertex row.
uint64_t vertex_mask(size_t i, int width) {
  const int lo = 1, hi = width + 1, b0 = int(i) * 64;
  if (hi < b0 || lo > b0 + 63) return 0;
  const int from = std::max(lo, b0) - b0, to = std::min(hi, b0 + 63) - b0;
  return (to >= 63 ? ~uint64_t{0} : (uint64_t{1} << (to + 1)) - 1) & (~uint64_t{0} << from);
}

}  // namespace

BitPlane Grid::convex_corner_plane() const {
  BitPlane out(width_ + 1, height_ + 1, false);
  for (int vy = 0; vy <= height_; ++vy) {
    uint64_t* row = out.row_words(vy);
    vertex_words(cells_, out.stride(), vy,
                 [&](size_t i, uint64_t la, uint64_t ra, uint64_t lb, uint64_t rb) {
                   const uint64_t any = la | ra | lb | rb;
                   const uint64_t two =
                       (la & ra) | (la & lb) | (la & rb) | (ra & lb) | (ra & rb) | (lb & rb);
                   row[i] = any & ~two & vertex_mask(i, width_);
                 });
  }
  return out;
}

BitPlane Grid::blocked_vertex_plane() const {
  BitPlane out(width_ + 1, height_ + 1, true);
  for (int vy = 0; vy <= height_; ++vy) {
    uint64_t* row = out.row_words(vy);
    vertex_words(cells_, out.stride(), vy,
                 [&](size_t i, uint64_t la, uint64_t ra, uint64_t lb, uint64_t rb) {
                   // All four blocked, or exactly one diagonal pair (pinch).
                   const uint64_t blocked =
                       (la & ra & lb & rb) | (la & rb & ~ra & ~lb) | (ra & lb & ~la & ~rb);
                   const uint64_t m = vertex_mask(i, width_);
                   row[i] = (row[i] & ~m) | (blocked & m);
                 });
  }
  return out;
}

void Regions::assign(const Grid& grid) {
  width_ = grid.width();
  height_ = grid.height();
  count_ = 0;
  runs_.clear();
  const BitPlane& cells = grid.cells();
  std::vector<int32_t> parent;
  auto find = [&parent](int32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  row_start_.assign(1, 0);
  for (int y = 0; y < height_; ++y) {
    const uint32_t prev_begin = y > 0 ? row_start_[y - 1] : 0, prev_end = row_start_[y];
    uint32_t p = prev_begin;
    for (int x = cells.find_clear_in_row(y, 0, width_ - 1); x < width_;) {
      const int end = cells.find_set_in_row(y, x, width_ - 1);  // run x .. end-1
      const int32_t id = int32_t(runs_.size());
      runs_.push_back({x, end - 1, id});
      parent.push_back(id);
      // Runs of the row above that share at least one column: same region.
      while (p < prev_end && runs_[p].x1 < x) ++p;
      for (uint32_t q = p; q < prev_end && runs_[q].x0 <= end - 1; ++q) {
        const int32_t a = find(id), b = find(int32_t(q));
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
      if (end >= width_) break;
      x = cells.find_clear_in_row(y, end, width_ - 1);
    }
    row_start_.push_back(uint32_t(runs_.size()));
  }
  std::vector<int32_t> label_of_root(runs_.size(), -1);
  for (size_t i = 0; i < runs_.size(); ++i) {
    const int32_t r = find(int32_t(i));
    if (label_of_root[r] < 0) label_of_root[r] = count_++;
    runs_[i].label = label_of_root[r];
  }
}

bool Regions::assign_local(const Grid& grid, const Regions& before, int x0, int y0, int x1, int y1,
                           bool freed) {
  const int w = grid.width(), h = grid.height();
  if (before.width_ != w || before.height_ != h) return false;
  // The window: the rectangle grown by one cell, inside the map.
  const int wx0 = std::max(0, x0 - 1), wy0 = std::max(0, y0 - 1);
  const int wx1 = std::min(w - 1, x1 + 1), wy1 = std::min(h - 1, y1 + 1);
  const int ww = wx1 - wx0 + 1, wh = wy1 - wy0 + 1;
  if (int64_t{ww} * wh > (int64_t{1} << 16)) return false;
  // Before: every free cell of the window in one region (so none vanishes or appears).
  int32_t region = -1;
  for (int y = wy0; y <= wy1; ++y)
    for (int x = wx0; x <= wx1; ++x) {
      const int32_t l = before.label({x, y});
      if (l < 0) continue;
      if (region >= 0 && l != region) return false;
      region = l;
    }
  if (region < 0) return false;
  // After: the window's free cells connected within it (a flood fill, edge-adjacent cells).
  std::vector<uint8_t> seen(size_t(ww) * size_t(wh), 0);
  std::vector<int> stack;
  size_t free_cells = 0, reached = 0;
  for (int y = wy0; y <= wy1; ++y)
    for (int x = wx0; x <= wx1; ++x)
      if (!grid.blocked(x, y)) {
        ++free_cells;
        if (stack.empty() && reached == 0) {
          stack.push_back((y - wy0) * ww + (x - wx0));
          seen[size_t(stack.back())] = 1;
        }
      }
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    ++reached;
    const int x = wx0 + i % ww, y = wy0 + i / ww;
    const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
    for (int k = 0; k < 4; ++k) {
      if (nx[k] < wx0 || nx[k] > wx1 || ny[k] < wy0 || ny[k] > wy1) continue;
      const int j = (ny[k] - wy0) * ww + (nx[k] - wx0);
      if (seen[size_t(j)] || grid.blocked(nx[k], ny[k])) continue;
      seen[size_t(j)] = 1;
      stack.push_back(j);
    }
  }
  if (reached != free_cells) return false;
  // The region's first cell (labels are numbered by it): unchanged when it lies before the
  // rectangle's first row, or in it but before every changed cell and still free.
  const Run* first = nullptr;
  for (const Run& r : before.runs_)
    if (r.label == region) {
      first = &r;
      break;
    }
  if (!first) return false;
  const int first_y = int(std::upper_bound(before.row_start_.begin(), before.row_start_.end(),
                                           uint32_t(first - before.runs_.data())) -
                          before.row_start_.begin()) -
                      1;
  if (first_y >= y0) {
    // Blocking: the first cell must stay free; freeing: no freed cell may come before it. Both
    // hold when the first cell lies before the rectangle in row-major order and is free.
    const bool before_rect = first_y < y0 || (first_y == y0 && first->x0 < x0);
    if (!before_rect || grid.blocked(first->x0, first_y)) return false;
  }
  (void)freed;
  // The runs: those of the rectangle's rows found anew, labelled `region` when they meet the
  // window's columns and as before otherwise; the other rows' as they were.
  width_ = w;
  height_ = h;
  count_ = before.count_;
  runs_.assign(before.runs_.begin(), before.runs_.begin() + before.row_start_[size_t(y0)]);
  row_start_.assign(before.row_start_.begin(), before.row_start_.begin() + y0 + 1);
  const BitPlane& cells = grid.cells();
  for (int y = y0; y <= y1; ++y) {
    for (int x = cells.find_clear_in_row(y, 0, w - 1); x < w;) {
      const int end = cells.find_set_in_row(y, x, w - 1);  // run x .. end-1
      const bool meets = x <= wx1 && end - 1 >= wx0;
      const int32_t l = meets ? region : before.label({x, y});
      if (l < 0) return false;  // cannot happen: such a run was free before
      runs_.push_back({x, end - 1, l});
      if (end >= w) break;
      x = cells.find_clear_in_row(y, end, w - 1);
    }
    row_start_.push_back(uint32_t(runs_.size()));
  }
  const uint32_t tail = before.row_start_[size_t(y1) + 1];
  const int64_t shift = int64_t(runs_.size()) - int64_t(tail);
  runs_.insert(runs_.end(), before.runs_.begin() + tail, before.runs_.end());
  for (int y = y1 + 1; y < h; ++y)
    row_start_.push_back(uint32_t(int64_t{before.row_start_[size_t(y) + 1]} + shift));
  return true;
}

int32_t Regions::label(Cell c) const {
  if (c.x < 0 || c.y < 0 || c.x >= width_ || c.y >= height_) return -1;
  const auto begin = runs_.begin() + row_start_[c.y], end = runs_.begin() + row_start_[c.y + 1];
  const auto it = std::upper_bound(begin, end, c.x, [](int x, const Run& r) { return x < r.x0; });
  if (it == begin) return -1;
  const Run& r = *(it - 1);
  return c.x <= r.x1 ? r.label : -1;
}

}  // namespace taut
