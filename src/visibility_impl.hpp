// visibility_impl.hpp (private): the template definitions of VisibilityScanner's scans
// (taut/visibility.hpp declares them): the graph's build and update and the search's connection
// of start and goal instantiate them with their own visitors.
#pragma once

#include "taut/visibility.hpp"

namespace taut {

namespace detail {
inline bool slope_less(VisibilityScanner::Slope a, VisibilityScanner::Slope b) {
  return a.num * b.den < b.num * a.den;
}
inline bool slope_equal(VisibilityScanner::Slope a, VisibilityScanner::Slope b) {
  return a.num * b.den == b.num * a.den;
}
}  // namespace detail

template <class Visit>
void VisibilityScanner::scan_quadrant(Point src, int sx, int sy, bool include_vertical,
                                      ScanBuffer& buf, Visit&& visit) const {
  const Frame& f = frame(sx, sy);
  const Point c{sx > 0 ? src.x : 2 * int64_t{width_} - src.x,
                sy > 0 ? src.y : 2 * int64_t{height_} - src.y};
  scan_canonical(f, c, include_vertical, buf, [&](int mx, int my) {
    visit(sx > 0 ? mx : width_ - mx, sy > 0 ? my : height_ - my);
  });
}

template <class Visit>
void VisibilityScanner::scan_cone(Point src, int sx, int sy, Slope lo, Slope hi, ScanBuffer& buf,
                                  Visit&& visit) const {
  const Frame& f = frame(sx, sy);
  const Point c{sx > 0 ? src.x : 2 * int64_t{width_} - src.x,
                sy > 0 ? src.y : 2 * int64_t{height_} - src.y};
  scan_canonical(f, c, Interval{lo, hi, true, hi.den != 0}, buf, [&](int mx, int my) {
    visit(sx > 0 ? mx : width_ - mx, sy > 0 ? my : height_ - my);
  });
}

template <class Visit>
void VisibilityScanner::scan_horizontal(Point src, int sx, Visit&& visit) const {
  if (src.y & 1) return;  // inside a row of cells: no corner lies on this ray
  const Frame& f = frame(sx, 1);
  const int64_t x0 = sx > 0 ? src.x : 2 * int64_t{width_} - src.x;
  const int j = int(src.y / 2);
  // Edges of the line start at the cell column whose left side is at or after x0.
  int c = int(ceil_div(x0, 2));
  if (x0 & 1) {  // starting inside an edge: the point itself must be legal
    const int ce = int(x0 / 2);
    if (f.cells.get(ce, j - 1) && f.cells.get(ce, j)) return;
  }
  for (; c <= width_; ++c) {
    if (2 * int64_t{c} > x0) {  // vertex c strictly past the source
      if (f.vertices.get(c, j)) return;
      if (f.corners.get(c, j)) visit(sx > 0 ? c : width_ - c, j);
    }
    if (f.cells.get(c, j - 1) && f.cells.get(c, j)) return;  // edge (c, c+1) along the line
  }
}

template <class Visit>
void VisibilityScanner::scan_canonical(const Frame& f, Point s, Interval start, ScanBuffer& buf,
                                       Visit&& visit) const {
  using detail::slope_equal;
  using detail::slope_less;
  const int64_t X0 = s.x, Y0 = s.y;
  const bool x_on_line = (X0 & 1) == 0;
  std::vector<Interval>& cur = buf.current;
  std::vector<Interval>& nxt = buf.next;
  cur.clear();
  cur.push_back(start);

  // Removes the open slope interval (a, b) from the last interval in nxt, splitting it.
  auto remove_open = [&nxt](Slope a, Slope b) {
    if (nxt.empty()) return;
    const Interval iv = nxt.back();
    if (!(slope_less(a, iv.hi) && slope_less(iv.lo, b))) return;
    nxt.pop_back();
    if (slope_less(iv.lo, a)) {
      nxt.push_back({iv.lo, a, iv.lo_closed, true});
    } else if (slope_equal(iv.lo, a) && iv.lo_closed) {
      nxt.push_back({iv.lo, iv.lo, true, true});
    }
    if (slope_less(b, iv.hi)) {
      nxt.push_back({b, iv.hi, true, iv.hi_closed});
    } else if (slope_equal(b, iv.hi) && iv.hi_closed && b.den != 0) {
      nxt.push_back({b, b, true, true});
    }
  };

  for (int r = int(floor_div(Y0, 2)); r < height_ + 1 && !cur.empty(); ++r) {
    const int64_t y_near = std::max<int64_t>(2 * int64_t{r}, Y0) - Y0;
    const int64_t y_far = 2 * int64_t{r} + 2 - Y0;
    nxt.clear();
    for (const Interval& iv : cur) {
      // Cells of row r that rays of this interval can reach within the band.
      const int64_t lx = X0 * iv.lo.den + iv.lo.num * y_near;  // over lo.den
      int c0 = int(floor_div(lx, 2 * iv.lo.den));
      int c1 = width_;
      if (iv.hi.den != 0) {
        const int64_t hx = X0 * iv.hi.den + iv.hi.num * y_far;
        c1 = int(std::min<int64_t>(width_, ceil_div(hx, 2 * iv.hi.den) - 1));
      }
      nxt.push_back(iv);
      for (int c = f.cells.find_set_in_row(r, c0, c1); c <= c1;) {
        const int ce = f.cells.find_clear_in_row(r, c, c1 + 1);  // run c..ce-1 blocked
        const int64_t x0 = 2 * int64_t{c} - X0, x1 = 2 * int64_t{ce} - X0;
        if (x1 > 0) {
          const Slope a{x0, y_far};
          const Slope b = y_near == 0 ? Slope{1, 0} : Slope{x1, y_near};
          remove_open(a, b);
        }
        if (ce > c1) break;
        c = f.cells.find_set_in_row(r, ce, c1);
      }
    }
    // The vertical ray along the line x = X0 runs on an edge between two blocked cells.
    if (x_on_line && !nxt.empty() && nxt.front().lo.num == 0 && nxt.front().lo_closed) {
      const int ce = int(X0 / 2);
      if (f.cells.get(ce - 1, r) && f.cells.get(ce, r)) {
        if (slope_less(Slope{0, 1}, nxt.front().hi)) {
          nxt.front().lo_closed = false;
        } else {
          nxt.erase(nxt.begin());
        }
      }
    }
    // Corners and blocked vertices on the far line y = 2r + 2: report the corners whose slope is
    // open, then split the intervals at the slopes of blocked vertices.
    const int vy = r + 1;
    cur.clear();
    for (const Interval& iv : nxt) {
      const int64_t ln = X0 * iv.lo.den + iv.lo.num * y_far;
      int64_t m0 = ceil_div(ln, 2 * iv.lo.den);
      if (!iv.lo_closed && 2 * m0 * iv.lo.den == ln) ++m0;
      int64_t m1 = width_;
      if (iv.hi.den != 0) {
        const int64_t hn = X0 * iv.hi.den + iv.hi.num * y_far;
        m1 = std::min<int64_t>(width_, floor_div(hn, 2 * iv.hi.den));
        if (!iv.hi_closed && 2 * m1 * iv.hi.den == hn) --m1;
      }
      Interval rest = iv;
      bool rest_empty = false;
      if (m0 <= m1) {
        for (int m = f.corners.find_set_in_row(vy, int(m0), int(m1)); m <= m1;
             m = f.corners.find_set_in_row(vy, m + 1, int(m1)))
          visit(m, vy);
        for (int m = f.vertices.find_set_in_row(vy, int(m0), int(m1)); m <= m1;
             m = f.vertices.find_set_in_row(vy, m + 1, int(m1))) {
          const Slope p{2 * int64_t{m} - X0, y_far};
          if (slope_less(rest.lo, p)) cur.push_back({rest.lo, p, rest.lo_closed, false});
          rest.lo = p;
          rest.lo_closed = false;
          if (!slope_less(p, rest.hi)) {
            rest_empty = true;
            break;
          }
        }
      }
      if (!rest_empty) cur.push_back(rest);
    }
  }
}

}  // namespace taut
