// test_inflate.cpp: the exact distance transform, inflation against brute force, and the
// clearance guarantee on real ROS maps: every point of every path is at least R from every cell
// blocked in the map as read, checked by an exact segment-to-square distance of its own.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "reference.hpp"
#include "taut/inflate.hpp"
#include "taut/io/map_loader.hpp"
#include "taut/search.hpp"
#include "taut/tangent_graph.hpp"

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace taut {
namespace {

// n <= r^2, decided with integers: r = m * 2^e exactly, so compare n * 2^-2e with m^2.
bool within_reference(int64_t n, double r) {
  int e = 0;
  const double frac = std::frexp(r, &e);                       // r = frac * 2^e, 0.5 <= frac < 1
  const auto m = static_cast<__int128>(std::ldexp(frac, 53));  // r = m * 2^(e-53)
  const int shift = -2 * (e - 53);                             // r^2 = m^2 / 2^shift
  if (shift < 0) return true;  // r >= 2^53: larger than any test distance
  return (static_cast<__int128>(n) << shift) <= m * m;
}

// n < r^2, decided with integers as above.
bool below_reference(int64_t n, double r) {
  if (r == 0) return false;
  int e = 0;
  const double frac = std::frexp(r, &e);
  const auto m = static_cast<__int128>(std::ldexp(frac, 53));
  const int shift = -2 * (e - 53);
  if (shift < 0) return true;
  return (static_cast<__int128>(n) << shift) < m * m;
}

// The definition, cell pair by cell pair: a cell is blocked when the distance between its closed
// square and a blocked cell's is below r (squared gap, an integer, against r^2).
Grid inflate_brute_force(const Grid& g, double r) {
  Grid out = g;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      for (int by = 0; by < g.height(); ++by)
        for (int bx = 0; bx < g.width(); ++bx)
          if (g.blocked(bx, by)) {
            const int64_t gx = std::max(0, std::abs(x - bx) - 1);
            const int64_t gy = std::max(0, std::abs(y - by) - 1);
            const int64_t gap2 = gx * gx + gy * gy;
            if (below_reference(gap2, r)) out.set_blocked(x, y, true);
          }
  return out;
}

TEST(Inflate, SquaredRadiusFloorIsExact) {
  EXPECT_EQ(squared_radius_floor(0), 0);
  EXPECT_EQ(squared_radius_floor(0.999), 0);
  EXPECT_EQ(squared_radius_floor(1), 1);
  EXPECT_EQ(squared_radius_floor(1.5), 2);
  EXPECT_EQ(squared_radius_floor(2), 4);
  EXPECT_EQ(squared_radius_floor(std::nextafter(2.0, 0.0)), 3);
  EXPECT_EQ(squared_radius_floor(std::sqrt(2.0)), 2);  // the double above sqrt(2)
  EXPECT_EQ(squared_radius_floor(std::nextafter(std::sqrt(2.0), 0.0)), 1);
  for (int n = 1; n < 2000; ++n) {
    const double r = std::sqrt(static_cast<double>(n));
    EXPECT_EQ(squared_radius_floor(r), within_reference(n, r) ? n : n - 1) << n;
  }
  EXPECT_THROW(squared_radius_floor(-1), std::invalid_argument);
  EXPECT_THROW(squared_radius_floor(std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
}

TEST(Inflate, SquaredRadiusBelowIsExact) {
  EXPECT_EQ(squared_radius_below(0), -1);
  EXPECT_EQ(squared_radius_below(0.001), 0);
  EXPECT_EQ(squared_radius_below(1), 0);
  EXPECT_EQ(squared_radius_below(std::nextafter(1.0, 2.0)), 1);
  EXPECT_EQ(squared_radius_below(1.5), 2);
  EXPECT_EQ(squared_radius_below(2), 3);
  EXPECT_EQ(squared_radius_below(std::sqrt(2.0)), 2);  // the double above sqrt(2)
  EXPECT_EQ(squared_radius_below(std::nextafter(std::sqrt(2.0), 0.0)), 1);
  for (int n = 1; n < 2000; ++n) {
    const double r = std::sqrt(static_cast<double>(n));
    EXPECT_EQ(squared_radius_below(r), below_reference(n, r) ? n : n - 1) << n;
  }
  EXPECT_THROW(squared_radius_below(-1), std::invalid_argument);
}

// One blocked cell: R <= 1 blocks its 8 neighbours, the disc of gaps grows from there.
TEST(Inflate, ClearanceBetweenSquares) {
  Grid g(9, 9);
  g.set_blocked(4, 4, true);
  EXPECT_EQ(inflate(g, 0.01).blocked_count(), 9);
  EXPECT_EQ(inflate(g, 1).blocked_count(), 9);      // a gap of exactly 1 is allowed
  EXPECT_EQ(inflate(g, 1.01).blocked_count(), 21);  // gaps (1, 0): a 5x5 square less its corners
  EXPECT_EQ(inflate(g, 1.5).blocked_count(), 25);   // and the gap (1, 1)
  EXPECT_EQ(inflate(g, 2).blocked_count(), 25);
  EXPECT_EQ(inflate(g, 2.5).blocked_count(), 45);  // gaps (2, 0), (2, 1): 7x7 less 4 corners
  EXPECT_EQ(inflate(g, 0), g);
  EXPECT_THROW(inflate(g, -0.5), std::invalid_argument);
  EXPECT_THROW(inflate(g, std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_EQ(inflate_within(g, -1), g);
  EXPECT_EQ(inflate_within(g, 0), inflate(g, 1));
}

TEST(Inflate, OutsideOfTheMapDoesNotInflate) {
  const Grid g = test::grid_from_rows({"@....", ".....", "....."});
  const Grid i = inflate(g, 1);
  EXPECT_EQ(i.blocked_count(), 4);
  EXPECT_TRUE(i.blocked(1, 0));
  EXPECT_TRUE(i.blocked(0, 1));
  EXPECT_TRUE(i.blocked(1, 1));
  EXPECT_FALSE(i.blocked(2, 0));
  EXPECT_FALSE(i.blocked(2, 2));
  const Grid empty(6, 4);
  EXPECT_EQ(inflate(empty, 3), empty);
  EXPECT_EQ(squared_distance_to_blocked(empty)[0], std::numeric_limits<int64_t>::max());
}

TEST(Inflate, MatchesBruteForceOnRandomMaps) {
  const double radii[] = {0.5, 1, 1.2, std::sqrt(2.0), 1.5, 2, std::sqrt(5.0), 2.5, 3, 3.7, 6, 40};
  for (unsigned seed = 0; seed < 12; ++seed) {
    const int w = 5 + static_cast<int>(seed * 7 % 31), h = 3 + static_cast<int>(seed * 5 % 23);
    const double density = seed % 3 == 0 ? 0.02 : (seed % 3 == 1 ? 0.1 : 0.4);
    const Grid g = test::random_grid(w, h, density, seed);
    const std::vector<int64_t> d2 = squared_distance_to_blocked(g);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        int64_t best = std::numeric_limits<int64_t>::max();
        for (int by = 0; by < h; ++by)
          for (int bx = 0; bx < w; ++bx)
            if (g.blocked(bx, by))
              best = std::min(best, int64_t{x - bx} * (x - bx) + int64_t{y - by} * (y - by));
        ASSERT_EQ(d2[static_cast<size_t>(y) * w + x], best) << seed << " " << x << "," << y;
      }
    for (double r : radii) EXPECT_EQ(inflate(g, r), inflate_brute_force(g, r)) << seed << " " << r;
  }
}

TEST(Inflate, LongThinMaps) {
  for (unsigned seed = 0; seed < 4; ++seed) {
    const Grid row = test::random_grid(200, 1, 0.03, seed);
    const Grid col = test::random_grid(1, 150, 0.03, seed);
    EXPECT_EQ(inflate(row, 4.5), inflate_brute_force(row, 4.5));
    EXPECT_EQ(inflate(col, 7), inflate_brute_force(col, 7));
  }
}

// ---- the clearance guarantee, checked on paths ----

using i128 = __int128;

// A rational bound on squared distances in doubled coordinates: (2R)^2 = num / den.
struct SquaredBound {
  i128 num = 0, den = 1;
};

// Squared distance from point c to segment pq (doubled coordinates) as a fraction n / d.
void point_segment(Point c, Point p, Point q, i128& n, i128& d) {
  const i128 dx = q.x - p.x, dy = q.y - p.y;
  const i128 cx = c.x - p.x, cy = c.y - p.y;
  const i128 len2 = dx * dx + dy * dy;
  const i128 t = cx * dx + cy * dy;
  if (len2 == 0 || t <= 0) {
    n = cx * cx + cy * cy;
    d = 1;
  } else if (t >= len2) {
    const i128 ex = c.x - q.x, ey = c.y - q.y;
    n = ex * ex + ey * ey;
    d = 1;
  } else {
    const i128 cross = dx * cy - dy * cx;
    n = cross * cross;
    d = len2;
  }
}

// Is the squared distance between segment pq and the closed square of cell (i, j) at least the
// bound? By separating axes for the intersection test, then the minimum over the square's corners
// to the segment and the segment's ends to the square (for disjoint convex sets the closest pair
// has a vertex of one of them).
bool far_enough(Point p, Point q, int i, int j, const SquaredBound& b) {
  const int64_t x0 = 2 * int64_t{i}, x1 = x0 + 2, y0 = 2 * int64_t{j}, y1 = y0 + 2;
  const Point corners[4] = {{x0, y0}, {x1, y0}, {x0, y1}, {x1, y1}};
  const bool x_overlap = std::max(p.x, q.x) >= x0 && std::min(p.x, q.x) <= x1;
  const bool y_overlap = std::max(p.y, q.y) >= y0 && std::min(p.y, q.y) <= y1;
  if (x_overlap && y_overlap) {
    int pos = 0, neg = 0;
    for (const Point& c : corners) {
      const i128 o = i128(q.x - p.x) * (c.y - p.y) - i128(q.y - p.y) * (c.x - p.x);
      pos += o > 0;
      neg += o < 0;
    }
    if (pos < 4 && neg < 4) return b.num <= 0;  // they meet: distance 0
  }
  auto at_least = [&](i128 n, i128 d) { return n * b.den >= b.num * d; };
  for (const Point& c : corners) {
    i128 n = 0, d = 1;
    point_segment(c, p, q, n, d);
    if (!at_least(n, d)) return false;
  }
  for (const Point& e : {p, q}) {
    const i128 gx = e.x < x0 ? x0 - e.x : (e.x > x1 ? e.x - x1 : 0);
    const i128 gy = e.y < y0 ? y0 - e.y : (e.y > y1 ? e.y - y1 : 0);
    if (!at_least(gx * gx + gy * gy, 1)) return false;
  }
  return true;
}

// Every cell blocked in `obstacles` that could be within `reach` cells of segment pq: a corridor
// row by row (a superset, computed in doubles with a margin).
template <class F>
void cells_near_segment(const Grid& obstacles, Point p, Point q, int reach, F&& visit) {
  const double ax = p.x / 2.0, ay = p.y / 2.0, bx = q.x / 2.0, by = q.y / 2.0;
  const int m = reach + 2;
  const int jlo = std::max(0, int(std::floor(std::min(ay, by))) - m);
  const int jhi = std::min(obstacles.height() - 1, int(std::ceil(std::max(ay, by))) + m);
  for (int j = jlo; j <= jhi; ++j) {
    double lo = std::min(ax, bx), hi = std::max(ax, bx);
    if (ay != by) {
      // x of the segment where y is in [j - m, j + 1 + m], clipped to the segment.
      const double t0 = std::clamp((j - m - ay) / (by - ay), 0.0, 1.0);
      const double t1 = std::clamp((j + 1 + m - ay) / (by - ay), 0.0, 1.0);
      const double xa = ax + t0 * (bx - ax), xb = ax + t1 * (bx - ax);
      lo = std::min(xa, xb);
      hi = std::max(xa, xb);
    }
    const int ilo = std::max(0, int(std::floor(lo)) - m);
    const int ihi = std::min(obstacles.width() - 1, int(std::ceil(hi)) + m);
    for (int i = ilo; i <= ihi; ++i)
      if (obstacles.blocked(i, j)) visit(i, j);
  }
}

// The smallest distance (in cells, for the message) and whether every path keeps the bound.
::testing::AssertionResult paths_keep_clearance(const Grid& obstacles,
                                                const std::vector<Path>& paths,
                                                const SquaredBound& b, int reach) {
  for (size_t r = 0; r < paths.size(); ++r) {
    const std::vector<Point>& pts = paths[r].points;
    for (size_t s = 0; s + 1 < pts.size(); ++s) {
      bool ok = true;
      int bad_i = 0, bad_j = 0;
      cells_near_segment(obstacles, pts[s], pts[s + 1], reach, [&](int i, int j) {
        if (ok && !far_enough(pts[s], pts[s + 1], i, j, b)) {
          ok = false;
          bad_i = i;
          bad_j = j;
        }
      });
      if (!ok)
        return ::testing::AssertionFailure()
               << "path " << r << " segment " << s << " (" << pts[s].x / 2.0 << ","
               << pts[s].y / 2.0 << ")-(" << pts[s + 1].x / 2.0 << "," << pts[s + 1].y / 2.0
               << ") comes closer than R to blocked cell " << bad_i << "," << bad_j;
    }
  }
  return ::testing::AssertionSuccess();
}

// The checker itself: a segment along an obstacle is at distance 0, one a cell away at 1.
TEST(Clearance, CheckerIsExact) {
  const SquaredBound one{4, 1};                           // R = 1 cell: (2R)^2 = 4
  EXPECT_FALSE(far_enough({0, 0}, {10, 0}, 2, 0, one));   // slides along the top edge
  EXPECT_TRUE(far_enough({0, -2}, {10, -2}, 2, 0, one));  // one cell above
  EXPECT_FALSE(far_enough({0, -1}, {10, -1}, 2, 0, one));
  EXPECT_FALSE(far_enough({2, 0}, {6, -4}, 1, 0, one));  // starts at the corner (1, 0)
  EXPECT_FALSE(far_enough({-2, 3}, {9, 3}, 1, 1, one));  // crosses the square
  // The corner (4, 4) of cell (1, 1) in doubled units is at distance sqrt(2) * 2 from (6, 6)...
  EXPECT_TRUE(far_enough({6, 6}, {6, 6}, 1, 1, {8, 1}));
  EXPECT_FALSE(far_enough({6, 6}, {6, 6}, 1, 1, {9, 1}));
  // ... and a segment passing by the corner diagonally: distance of (4,4) to the line x + y = 10.
  EXPECT_TRUE(far_enough({10, 0}, {0, 10}, 1, 1, {2, 1}));  // (4+4-10)^2 / 2 = 2
  EXPECT_FALSE(far_enough({10, 0}, {0, 10}, 1, 1, {3, 1}));
}

// Random maps: every path found on the inflated grid keeps the clearance from the original
// blocked cells, checked against every blocked cell.
TEST(Clearance, RandomMapsEveryPathKeepsR) {
  const double radii[] = {0.3, 1, 1.5, 2, 2.2};
  std::mt19937 rng(11);
  for (unsigned seed = 0; seed < 6; ++seed) {
    const Grid g = test::random_grid(40, 30, 0.03, seed);
    for (const double r : radii) {
      const Grid inflated = inflate(g, r);
      ASSERT_EQ(inflated, inflate_brute_force(g, r)) << seed << " " << r;
      const TangentGraph graph = TangentGraph::build(inflated);
      // (2r)^2 exactly: r = a / 10.
      const auto tenth = static_cast<i128>(std::llround(r * 10));
      const SquaredBound b{4 * tenth * tenth, 100};
      int queries = 0;
      for (int attempt = 0; attempt < 200 && queries < 3; ++attempt) {
        const Cell s{int(rng() % 40), int(rng() % 30)}, t{int(rng() % 40), int(rng() % 30)};
        if (inflated.blocked(s) || inflated.blocked(t)) continue;
        QueryOptions o;
        o.k = 8;
        const QueryResult res = find_paths(graph, s, t, o);
        if (res.paths.empty()) continue;
        ++queries;
        EXPECT_TRUE(paths_keep_clearance(g, res.paths, b, 40)) << seed << " r " << r;
      }
    }
  }
}

// The real ROS maps (data/ros): the paths of several queries and K keep R in metres from every
// cell blocked in the map as read (occupied, and unknown: blocked by default).
struct RosCase {
  const char* yaml;
  double resolution;  // metres per cell, as the YAML says
  long long r_num;    // R in cells = r_num / r_den
  long long r_den;
};

TEST(Clearance, RealRosMapsEveryPathKeepsR) {
  const RosCase cases[] = {
      {"depot.yaml", 0.05, 4, 1},             // 0.2 m: the Nav2 depot
      {"depot.yaml", 0.05, 12, 5},            // 0.12 m = 2.4 cells
      {"warehouse.yaml", 0.03, 5, 1},         // 0.15 m
      {"willow-full-0.05.yaml", 0.05, 5, 1},  // 0.25 m
  };
  const int ks[] = {1, 5, 20};
  for (const RosCase& c : cases) {
    io::MapLoadOptions o;
    o.inflate = double(c.r_num) / double(c.r_den) * c.resolution;
    const io::LoadedMap map = io::load_map(std::string(TAUT_DATA_DIR) + "/ros/" + c.yaml, o);
    const Grid& obstacles = map.grid_as_read();
    ASSERT_GT(map.grid.blocked_count(), obstacles.blocked_count()) << c.yaml;
    const TangentGraph graph = TangentGraph::build(map.grid);
    const SquaredBound b{4 * i128(c.r_num) * c.r_num, i128(c.r_den) * c.r_den};
    const int reach = int(c.r_num / c.r_den) + 1;
    // Free cells of the inflated grid, in a fixed pseudo-random order.
    std::vector<Cell> free;
    for (int y = 0; y < map.grid.height(); ++y)
      for (int x = 0; x < map.grid.width(); ++x)
        if (!map.grid.blocked(x, y)) free.push_back({x, y});
    ASSERT_FALSE(free.empty());
    std::mt19937 rng(5);
    int queries = 0;
    size_t checked_paths = 0;
    for (int attempt = 0; attempt < 60 && queries < 6; ++attempt) {
      const Cell s = free[rng() % free.size()], t = free[rng() % free.size()];
      QueryOptions q;
      q.k = ks[queries % 3];
      q.budget.time_limit_ms = 3000;
      const QueryResult res = find_paths(graph, s, t, q);
      if (res.paths.empty()) continue;
      ++queries;
      checked_paths += res.paths.size();
      EXPECT_TRUE(paths_keep_clearance(obstacles, res.paths, b, reach))
          << c.yaml << " R " << c.r_num << "/" << c.r_den << " cells, (" << s.x << "," << s.y
          << ") -> (" << t.x << "," << t.y << ") k " << q.k;
    }
    EXPECT_GE(queries, 3) << c.yaml;
    EXPECT_GE(checked_paths, size_t(queries)) << c.yaml;
    std::printf("%s, R = %lld/%lld cells: %d queries, %zu paths kept R\n", c.yaml, c.r_num, c.r_den,
                queries, checked_paths);
  }
}

// The checker has teeth: blocking the cells whose centres lie within R of a blocked cell's
// centre (the rule before the guarantee) lets paths come closer than R on the depot map.
TEST(Clearance, CentreDiscRuleFallsShortOnTheDepot) {
  const io::LoadedMap map = io::load_map(std::string(TAUT_DATA_DIR) + "/ros/depot.yaml");
  const int64_t r2 = 16;  // 0.2 m = 4 cells
  Grid disc = map.grid;
  const std::vector<int64_t> d2 = squared_distance_to_blocked(map.grid);
  for (int y = 0; y < disc.height(); ++y)
    for (int x = 0; x < disc.width(); ++x)
      if (d2[size_t(y) * disc.width() + x] <= r2) disc.set_blocked(x, y, true);
  const TangentGraph graph = TangentGraph::build(disc);
  std::vector<Cell> free;
  for (int y = 0; y < disc.height(); ++y)
    for (int x = 0; x < disc.width(); ++x)
      if (!disc.blocked(x, y)) free.push_back({x, y});
  std::mt19937 rng(5);
  int violations = 0;
  double closest = 1e9;  // cells, for the record only
  for (int attempt = 0; attempt < 20; ++attempt) {
    QueryOptions q;
    q.k = 5;
    const QueryResult res =
        find_paths(graph, free[rng() % free.size()], free[rng() % free.size()], q);
    violations += !paths_keep_clearance(map.grid, res.paths, {4 * r2, 1}, 5);
    for (const Path& p : res.paths)
      for (size_t s = 0; s + 1 < p.points.size(); ++s)
        cells_near_segment(map.grid, p.points[s], p.points[s + 1], 5, [&](int i, int j) {
          // Bisect the squared bound: the exact checker decides each step.
          i128 lo = 0, hi = 4 * r2 * 1000000;
          while (hi - lo > 1) {
            const i128 mid = (lo + hi) / 2;
            (far_enough(p.points[s], p.points[s + 1], i, j, {mid, 1000000}) ? lo : hi) = mid;
          }
          closest = std::min(closest, std::sqrt(double(lo) / 1e6) / 2);
        });
  }
  EXPECT_GT(violations, 0);
  std::printf("centre-disc rule, R = 0.2 m: %d of 20 queries come closer, down to %.4f m\n",
              violations, closest * 0.05);
}

}  // namespace
}  // namespace taut
