// search/constraints.cpp: the extra constraints of a query (avoided rectangles, the largest
// turn, the caller's predicates) on a segment or a turn.
#include <cmath>
#include <utility>

#include "search/search_impl.hpp"

namespace taut::detail {

namespace {

// Does the closed segment pq meet the open rectangle of cells r? Exact, Liang-Barsky on rationals.
bool segment_meets_rect(Point p, Point q, const AvoidRect& r) {
  const int64_t lo[2] = {2 * int64_t{r.x0}, 2 * int64_t{r.y0}};
  const int64_t hi[2] = {2 * int64_t{r.x1} + 2, 2 * int64_t{r.y1} + 2};
  const int64_t pp[2] = {p.x, p.y}, d[2] = {q.x - p.x, q.y - p.y};
  // The open t-interval (ln/ld, un/ud) where the point is strictly inside, ld, ud > 0.
  int64_t ln = -1, ld = 1, un = 2, ud = 1;  // start wider than [0, 1]
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0) {
      if (!(lo[k] < pp[k] && pp[k] < hi[k])) return false;
      continue;
    }
    int64_t a = lo[k] - pp[k], b = hi[k] - pp[k], den = d[k];
    if (den < 0) {
      std::swap(a, b);
      a = -a;
      b = -b;
      den = -den;
    }
    if (a * ld > ln * den) ln = a, ld = den;  // max of lower bounds
    if (b * ud < un * den) un = b, ud = den;  // min of upper bounds
  }
  // Non-empty (L, U) overlapping [0, 1]: L < U, L < 1, U > 0.
  return ln * ud < un * ld && ln < ld && un > 0;
}

double turn_cosine(Point a, Point b, Point c) {
  const Point d1 = b - a, d2 = c - b;
  const double n = std::sqrt(double(dot(d1, d1))) * std::sqrt(double(dot(d2, d2)));
  return double(dot(d1, d2)) / n;
}

}  // namespace

bool Search::segment_allowed(Point a, Point b) const {
  for (const AvoidRect& r : c_.avoid)
    if (segment_meets_rect(a, b, r)) return false;
  return !c_.segment || c_.segment(a, b);
}

bool Search::turn_allowed(Point a, Point b, Point c) const {
  if (c_.max_turn_deg > 0 && c_.max_turn_deg < 180) {
    const double limit = std::cos(c_.max_turn_deg * M_PI / 180.0);
    if (turn_cosine(a, b, c) < limit - 1e-12) return false;
  }
  return !c_.turn || c_.turn(a, b, c);
}

}  // namespace taut::detail
