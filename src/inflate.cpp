// inflate.cpp: exact squared Euclidean distance transform and obstacle inflation.
#include "taut/inflate.hpp"

#include "taut/geometry.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

namespace taut {

namespace {

// Meijster, Roerdink and Hesselink's exact squared Euclidean distance transform on integers.
// Calls row_done(y, d2) with the squared distances of row y (w entries) for y = 0 .. h-1, so
// that callers need not keep the whole result. The grid must have a blocked cell.
template <class RowDone>
void distance_rows(const Grid& grid, RowDone&& row_done) {
  const int w = grid.width(), h = grid.height();
  // Phase 1, per column: g = vertical distance to the nearest blocked cell in that column, or
  // kInf. Sides are at most 2^15, so real vertical distances fit 16 bits, and kInf^2 exceeds
  // every real squared distance (2 * (2^15)^2), so it loses every comparison below. All columns
  // advance together, row by row, to read memory in order; 16 bits keep large maps small.
  constexpr int64_t kInf = 65535;
  static_assert(kInf * kInf > 2 * int64_t{Grid::kMaxSide} * Grid::kMaxSide);
  const size_t n = static_cast<size_t>(w) * h;
  const auto g = std::make_unique_for_overwrite<uint16_t[]>(n);
  for (int y = 0; y < h; ++y) {
    uint16_t* row = g.get() + static_cast<size_t>(y) * w;
    const uint16_t* above = y > 0 ? row - w : nullptr;
    for (int x = 0; x < w; ++x)
      row[x] = grid.blocked(x, y) ? 0 : (above && above[x] < kInf ? above[x] + 1 : kInf);
  }
  for (int y = h - 2; y >= 0; --y) {
    uint16_t* row = g.get() + static_cast<size_t>(y) * w;
    const uint16_t* below = row + w;
    for (int x = 0; x < w; ++x)
      if (below[x] + 1 < row[x]) row[x] = static_cast<uint16_t>(below[x] + 1);
  }

  // Phase 2, per row: lower envelope of the parabolas (x - i)^2 + g(i)^2, with integer
  // separation points, so the result is exact.
  std::vector<int64_t> s(w), t(w), out(w);
  for (int y = 0; y < h; ++y) {
    const uint16_t* gr = g.get() + static_cast<size_t>(y) * w;
    auto g2 = [gr](int64_t i) { return int64_t{gr[i]} * gr[i]; };
    auto f = [&](int64_t x, int64_t i) { return (x - i) * (x - i) + g2(i); };
    // Last column where parabola i is no worse than parabola u (i < u).
    auto sep = [&](int64_t i, int64_t u) {
      return floor_div(u * u - i * i + g2(u) - g2(i), 2 * (u - i));
    };
    int q = 0;
    s[0] = 0;
    t[0] = 0;
    for (int64_t u = 1; u < w; ++u) {
      while (q >= 0 && f(t[q], s[q]) > f(t[q], u)) --q;
      if (q < 0) {
        q = 0;
        s[0] = u;
      } else {
        const int64_t start = 1 + sep(s[q], u);
        if (start < w) {
          ++q;
          s[q] = u;
          t[q] = start;
        }
      }
    }
    for (int64_t x = w - 1; x >= 0; --x) {
      out[x] = f(x, s[q]);
      if (x == t[q]) --q;
    }
    row_done(y, out.data());
  }
}

}  // namespace

std::vector<int64_t> squared_distance_to_blocked(const Grid& grid) {
  const int w = grid.width();
  const size_t n = static_cast<size_t>(w) * grid.height();
  if (grid.blocked_count() == 0)
    return std::vector<int64_t>(n, std::numeric_limits<int64_t>::max());
  std::vector<int64_t> result(n);
  distance_rows(grid, [&](int y, const int64_t* d2) {
    std::copy(d2, d2 + w, result.begin() + static_cast<ptrdiff_t>(y) * w);
  });
  return result;
}

namespace {

// The largest integer n with r * r - n >= 0 (strict: > 0), exact: fma rounds r * r - n once,
// which keeps its sign.
int64_t largest_below_square(double r, bool strict) {
  if (!std::isfinite(r) || r < 0) throw std::invalid_argument("radius must be finite and >= 0");
  // Squared distances on a map never exceed 2 * kMaxSide^2 < 2^31; capping keeps n exact.
  constexpr double kCap = 1LL << 40;
  if (r * r >= kCap) return static_cast<int64_t>(kCap);
  auto fits = [r, strict](int64_t n) {
    const double d = std::fma(r, r, -static_cast<double>(n));
    return strict ? d > 0 : d >= 0;
  };
  int64_t n = static_cast<int64_t>(std::floor(r * r));
  while (n >= 0 && !fits(n)) --n;
  while (fits(n + 1)) ++n;
  return n;
}

}  // namespace

int64_t squared_radius_floor(double r) {
  return largest_below_square(r, false);
}

int64_t squared_radius_below(double r) {
  return largest_below_square(r, true);
}

Grid inflate(const Grid& grid, double radius_cells) {
  if (!std::isfinite(radius_cells) || radius_cells < 0)
    throw std::invalid_argument("inflation radius must be finite and >= 0, got " +
                                std::to_string(radius_cells));
  return inflate_within(grid, squared_radius_below(radius_cells));
}

Grid inflate_within(const Grid& grid, int64_t limit) {
  if (limit < 0 || grid.blocked_count() == 0) return grid;
  // The gap between cells c and b along an axis, max(0, |c - b| - 1), is the smallest
  // |c - b'| over b' in {b - 1, b, b + 1}. So the squared gap from c to the nearest blocked cell
  // is the squared centre distance from c to the nearest cell of the blocked cells grown by
  // their eight neighbours (clipped to the map: c is inside it, so clipping b' towards b never
  // makes it farther). Grow, then one exact centre-distance transform.
  const int w = grid.width(), h = grid.height();
  Grid grown = grid;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (grid.blocked(x, y))
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            if (grid.in_bounds(x + dx, y + dy)) grown.set_blocked(x + dx, y + dy, true);
  Grid out = grown;
  if (limit == 0) return out;
  distance_rows(grown, [&](int y, const int64_t* d2) {
    for (int x = 0; x < w; ++x)
      if (d2[x] <= limit && d2[x] > 0) out.set_blocked(x, y, true);
  });
  return out;
}

}  // namespace taut
