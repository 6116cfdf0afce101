// homotopy.cpp: obstacle components, their rays, and crossing words.
#include "taut/homotopy.hpp"

#include <algorithm>
#include <array>

namespace taut {

HomotopyWords::HomotopyWords(const Grid& grid, size_t min_cells)
    : width_(grid.width()), slope_(2 * int64_t{grid.height()} + 3) {
  const int w = grid.width(), h = grid.height();
  std::vector<bool> seen(size_t(w) * size_t(h), false);
  std::vector<Cell> stack;
  // Row-major scan: the first cell met of a component is its topmost (then leftmost) cell.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!grid.blocked(x, y) || seen[size_t(y) * w + x]) continue;
      bool touches_border = false;
      size_t cells = 0;
      seen[size_t(y) * w + x] = true;
      stack.push_back({x, y});
      while (!stack.empty()) {
        const Cell c = stack.back();
        stack.pop_back();
        ++cells;
        if (c.x == 0 || c.y == 0 || c.x == w - 1 || c.y == h - 1) touches_border = true;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = c.x + dx, ny = c.y + dy;
            if (!grid.in_bounds(nx, ny) || !grid.blocked(nx, ny)) continue;
            const size_t k = size_t(ny) * w + nx;
            if (seen[k]) continue;
            seen[k] = true;
            stack.push_back({nx, ny});
          }
      }
      if (!touches_border && cells >= min_cells) rays_.push_back(centre_point({x, y}));
    }

  // Within the map a ray stays in its cell column, so bucket by column; inside a column keep
  // the lowest rays (largest y) first, since a segment can only meet rays that start below it.
  col_begin_.assign(size_t(w) + 1, 0);
  for (const Point& p : rays_) ++col_begin_[size_t(p.x / 2) + 1];
  for (int c = 0; c < w; ++c) col_begin_[c + 1] += col_begin_[c];
  col_rays_.resize(rays_.size());
  std::vector<uint32_t> fill(col_begin_.begin(), col_begin_.end() - 1);
  for (uint32_t i = 0; i < rays_.size(); ++i) col_rays_[fill[size_t(rays_[i].x / 2)]++] = i;
  for (int c = 0; c < w; ++c)
    std::sort(col_rays_.begin() + col_begin_[c], col_rays_.begin() + col_begin_[c + 1],
              [&](uint32_t i, uint32_t j) { return rays_[i].y > rays_[j].y; });
}

void HomotopyWords::append_segment(Word& w, Point a, Point b) const {
  if (rays_.empty() || a == b) return;
  const Point d{1, -slope_};
  const int64_t xmin = std::min(a.x, b.x), xmax = std::max(a.x, b.x);
  const int64_t ymin = std::min(a.y, b.y);
  // The ray of column c covers doubled x in [2c+1, 2c+2): it can meet the segment only when
  // xmin < 2c + 2 and 2c + 1 <= xmax.
  const int64_t c0 = std::max<int64_t>(0, xmin >= 0 ? xmin / 2 : 0);
  const int64_t c1 = std::min<int64_t>(width_ - 1, xmax >= 1 ? (xmax - 1) / 2 : -1);
  const int64_t along = cross(d, b - a);  // same for every ray: all crossings share one sign

  struct Hit {
    int64_t key;  // orders the crossings along a -> b
    int32_t letter;
  };
  std::array<Hit, 32> small;
  std::vector<Hit> big;
  size_t n = 0;
  auto add = [&](Hit h) {
    if (n < small.size()) {
      small[n++] = h;
      return;
    }
    if (big.empty()) big.assign(small.begin(), small.end());
    big.push_back(h);
    ++n;
  };

  for (int64_t c = c0; c <= c1; ++c)
    for (uint32_t k = col_begin_[c]; k < col_begin_[c + 1]; ++k) {
      const uint32_t i = col_rays_[k];
      const Point p = rays_[i];
      if (p.y <= ymin) break;  // this ray and the rest of the column start above the segment
      const int64_t sa = cross(d, a - p), sb = cross(d, b - p);
      if ((sa < 0) == (sb < 0) || sa == 0 || sb == 0) continue;  // same side of the line
      // The line is crossed; the crossing is on the ray (t > 0) when these signs agree.
      if (sign(cross(b - a, a - p)) != sign(cross(b - a, d))) continue;
      const int32_t letter = sa < 0 ? int32_t(i) + 1 : -(int32_t(i) + 1);
      add({along > 0 ? -sa : sa, letter});
    }

  Hit* hits = n <= small.size() ? small.data() : big.data();
  if (n > 1) std::sort(hits, hits + n, [](const Hit& x, const Hit& y) { return x.key < y.key; });
  for (size_t k = 0; k < n; ++k) {
    const int32_t l = hits[k].letter;
    if (!w.empty() && w.back() == -l)
      w.pop_back();
    else
      w.push_back(l);
  }
}

HomotopyWords::Word HomotopyWords::word(std::span<const Point> polyline) const {
  Word w;
  for (size_t i = 1; i < polyline.size(); ++i) append_segment(w, polyline[i - 1], polyline[i]);
  return w;
}

HomotopyWords::Word HomotopyWords::word_scaled(std::span<const Point> polyline,
                                               int64_t scale) const {
  Word w;
  if (rays_.empty() || polyline.size() < 2) return w;
  using Wide = __int128;
  const Point d{1, -slope_};
  auto wide_cross = [](Point a, Point b) { return Wide(a.x) * b.y - Wide(a.y) * b.x; };
  auto wide_sign = [](Wide v) { return (v > 0) - (v < 0); };
  struct Hit {
    Wide key;
    int32_t letter;
  };
  std::vector<Hit> hits;
  const int64_t span = 2 * scale;  // one cell column in scaled units
  for (size_t s = 1; s < polyline.size(); ++s) {
    const Point a = polyline[s - 1], b = polyline[s];
    if (a == b) continue;
    const int64_t xmin = std::min(a.x, b.x), xmax = std::max(a.x, b.x);
    const int64_t ymin = std::min(a.y, b.y);
    // The ray of column c lies in scaled x [(2c+1) scale, (2c+2) scale) within the map; a
    // column more on each side costs a test and keeps the bounds simple.
    const int64_t c0 = std::max<int64_t>(0, floor_div(xmin, span) - 1);
    const int64_t c1 = std::min<int64_t>(width_ - 1, floor_div(xmax, span));
    const Wide along = wide_cross(d, b - a);
    const Point ab = b - a;
    const int dir = wide_sign(wide_cross(ab, d));
    hits.clear();
    for (int64_t c = c0; c <= c1; ++c)
      for (uint32_t k = col_begin_[c]; k < col_begin_[c + 1]; ++k) {
        const uint32_t i = col_rays_[k];
        const Point p{rays_[i].x * scale, rays_[i].y * scale};
        if (p.y <= ymin) break;  // this ray and the rest of the column start above the segment
        const Wide sa = wide_cross(d, a - p), sb = wide_cross(d, b - p);
        if ((sa < 0) == (sb < 0)) continue;  // same side; a point on the line is on the right
        if (wide_sign(wide_cross(ab, a - p)) != dir) continue;  // meets the line below p
        const int32_t letter = sa < 0 ? int32_t(i) + 1 : -(int32_t(i) + 1);
        hits.push_back({along > 0 ? -sa : sa, letter});
      }
    if (hits.size() > 1)
      std::sort(hits.begin(), hits.end(), [](const Hit& x, const Hit& y) { return x.key < y.key; });
    for (const Hit& h : hits) {
      if (!w.empty() && w.back() == -h.letter)
        w.pop_back();
      else
        w.push_back(h.letter);
    }
  }
  return w;
}

std::string HomotopyWords::signature(std::span<const Point> polyline) const {
  if (polyline.size() < 2) return {};
  // The loop from the goal: straight back to the start, then the path.
  Word w;
  append_segment(w, polyline.back(), polyline.front());
  for (size_t i = 1; i < polyline.size(); ++i) append_segment(w, polyline[i - 1], polyline[i]);
  std::string out;
  for (const int32_t l : w) {
    const Point p = rays_[size_t(l > 0 ? l : -l) - 1];
    if (!out.empty()) out += ' ';
    out += l > 0 ? '+' : '-';
    out += std::to_string((p.x - 1) / 2);
    out += ',';
    out += std::to_string((p.y - 1) / 2);
  }
  return out;
}

}  // namespace taut
