// test_geometry.cpp: exact predicates, and LineOfSight against the slow reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <random>

#include "reference.hpp"
#include "taut/geometry.hpp"

namespace taut {
namespace {

TEST(Geometry, SegmentsTouch) {
  EXPECT_TRUE(segments_touch({0, 0}, {4, 4}, {0, 4}, {4, 0}));   // proper crossing
  EXPECT_TRUE(segments_touch({0, 0}, {4, 0}, {4, 0}, {6, 2}));   // shared end
  EXPECT_TRUE(segments_touch({0, 0}, {4, 0}, {2, 0}, {2, 4}));   // T junction
  EXPECT_TRUE(segments_touch({0, 0}, {4, 0}, {2, 0}, {6, 0}));   // collinear overlap
  EXPECT_FALSE(segments_touch({0, 0}, {4, 0}, {5, 0}, {6, 0}));  // collinear apart
  EXPECT_FALSE(segments_touch({0, 0}, {4, 4}, {0, 2}, {2, 4}));  // parallel
  EXPECT_FALSE(segments_touch({0, 0}, {4, 0}, {2, 1}, {2, 4}));  // near miss
}

// segments_touch against enumeration: on a small integer grid, two closed segments ab and cd
// share a point exactly when some point a + (k / D)(b - a), k = 0..D, lies on cd, where D is
// |cross(b - a, d - c)| (every crossing parameter is a multiple of 1 / D) or, for parallel
// segments, one of the four end points lies on the other segment. Points are tested in
// integers scaled by D: collinear with cd and inside its box. No orientation signs involved.
bool touch_by_enumeration(Point a, Point b, Point c, Point d) {
  auto on = [](int64_t px, int64_t py, int64_t den, Point c, Point d) {
    // (px, py) / den on the closed segment cd?
    const int64_t ex = d.x - c.x, ey = d.y - c.y;
    if (ex * (py - den * c.y) != ey * (px - den * c.x)) return false;
    return std::min(c.x, d.x) * den <= px && px <= std::max(c.x, d.x) * den &&
           std::min(c.y, d.y) * den <= py && py <= std::max(c.y, d.y) * den;
  };
  if (a == b) return on(a.x, a.y, 1, c, d);
  if (c == d) return on(c.x, c.y, 1, a, b);
  const int64_t den = std::abs((b.x - a.x) * (d.y - c.y) - (b.y - a.y) * (d.x - c.x));
  if (den == 0)
    return on(a.x, a.y, 1, c, d) || on(b.x, b.y, 1, c, d) || on(c.x, c.y, 1, a, b) ||
           on(d.x, d.y, 1, a, b);
  for (int64_t k = 0; k <= den; ++k)
    if (on(a.x * den + k * (b.x - a.x), a.y * den + k * (b.y - a.y), den, c, d)) return true;
  return false;
}

TEST(Geometry, SegmentsTouchMatchesEnumeration) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coord(0, 6);
  size_t touching = 0;
  for (int i = 0; i < 200000; ++i) {
    const Point a{coord(rng), coord(rng)}, b{coord(rng), coord(rng)}, c{coord(rng), coord(rng)},
        d{coord(rng), coord(rng)};
    if (a == b || c == d) continue;
    const bool want = touch_by_enumeration(a, b, c, d);
    touching += want;
    ASSERT_EQ(segments_touch(a, b, c, d), want)
        << a.x << "," << a.y << " " << b.x << "," << b.y << " / " << c.x << "," << c.y << " " << d.x
        << "," << d.y;
  }
  EXPECT_GT(touching, 20000u);  // both outcomes are common
}

// The turn and tangency predicates against angles: every direction of a small integer vector,
// reduced by its gcd so that one direction always gives the same atan2, and distinct directions
// differ by far more than rounding.
double angle_of(Point d) {
  const int64_t g = std::gcd(std::abs(d.x), std::abs(d.y));
  return std::atan2(double(d.y / g), double(d.x / g));
}
// The signed angle from direction a to direction b, in (-pi, pi].
double turn_angle(Point a, Point b) {
  double t = angle_of(b) - angle_of(a);
  while (t <= -M_PI) t += 2 * M_PI;
  while (t > M_PI) t -= 2 * M_PI;
  return t;
}

TEST(Geometry, TautTurnAndTangencyMatchAngles) {
  constexpr double kSlack = 1e-9;  // distinct small directions are at least ~0.01 rad apart
  const Point v{0, 0};
  for (const Quadrant q : {Quadrant{1, 1}, Quadrant{-1, 1}, Quadrant{1, -1}, Quadrant{-1, -1}}) {
    for (int ax = -4; ax <= 4; ++ax)
      for (int ay = -4; ay <= 4; ++ay) {
        const Point a{ax, ay};
        if (a == v) continue;
        // Tangent: the direction lies in neither the blocked quadrant's open cone nor its
        // opposite's (within 45 degrees, exclusive, of q or of -q).
        const double to_q = std::abs(turn_angle(q.dir(), a));
        const bool tangent = !(to_q < M_PI / 4 - kSlack) && !(to_q > 3 * M_PI / 4 + kSlack);
        EXPECT_EQ(tangent_direction(q, a), tangent) << ax << "," << ay;
        for (int bx = -4; bx <= 4; ++bx)
          for (int by = -4; by <= 4; ++by) {
            const Point b{bx, by};
            if (b == v) continue;
            // Taut at v: the cone from a to b the short way (below 180 degrees) holds q's
            // direction strictly inside.
            const double ab = turn_angle(a, b), aq = turn_angle(a, q.dir());
            bool taut = false;
            if (std::abs(ab) > kSlack && std::abs(ab) < M_PI - kSlack)
              taut =
                  ab > 0 ? (aq > kSlack && aq < ab - kSlack) : (aq < -kSlack && aq > ab + kSlack);
            ASSERT_EQ(taut_turn(a, v, b, q), taut) << "q " << int(q.qx) << "," << int(q.qy) << " a "
                                                   << ax << "," << ay << " b " << bx << "," << by;
          }
      }
  }
}

TEST(Geometry, TangentDirection) {
  const Quadrant ne{1, 1};                        // blocked cell in +x +y
  EXPECT_FALSE(tangent_direction(ne, {2, 2}));    // into the cell
  EXPECT_FALSE(tangent_direction(ne, {-2, -2}));  // continuation enters the cell
  EXPECT_TRUE(tangent_direction(ne, {2, -2}));
  EXPECT_TRUE(tangent_direction(ne, {-2, 4}));
  EXPECT_TRUE(tangent_direction(ne, {2, 0}));  // along the cell's edge
  EXPECT_TRUE(tangent_direction(ne, {0, -2}));
}

TEST(Geometry, TautTurn) {
  // Corner v = (2,2) with blocked cell towards (-1,-1): path from up-left to down-right hugs it.
  const Quadrant sw{-1, -1};
  const Point v{2, 2};
  EXPECT_TRUE(taut_turn({-2, 4}, v, {4, -2}, sw));
  EXPECT_TRUE(taut_turn({4, -2}, v, {-2, 4}, sw));
  EXPECT_TRUE(taut_turn({0, 2}, v, {2, 0}, sw));     // along both edges: 90 degree wrap
  EXPECT_FALSE(taut_turn({-2, 4}, v, {6, 0}, sw));   // the cell is outside the turn
  EXPECT_FALSE(taut_turn({0, 2}, v, {4, 2}, sw));    // straight on
  EXPECT_FALSE(taut_turn({-2, 4}, v, {-4, 6}, sw));  // reversal
}

TEST(Geometry, PinchVertexBlocksDiagonal) {
  const Grid g = test::grid_from_rows({"@.", ".@"});
  const LineOfSight los(g);
  EXPECT_FALSE(los.legal({1, 3}, {3, 1}));  // centre to centre through the pinch
  EXPECT_FALSE(los.legal({0, 2}, {4, 2}));  // along the line through the pinch vertex
  EXPECT_TRUE(los.legal({1, 3}, {1, 3}));
  const Grid h = test::grid_from_rows({"@.", ".."});
  EXPECT_TRUE(LineOfSight(h).legal({1, 3}, {3, 1}));
}

TEST(Geometry, EdgeBetweenBlockedCells) {
  const Grid g = test::grid_from_rows({"....", ".@@.", "...."});
  const LineOfSight los(g);
  EXPECT_TRUE(los.legal({0, 2}, {8, 2}));   // along the top side of the block
  EXPECT_FALSE(los.legal({4, 2}, {4, 4}));  // along the shared edge of the two blocked cells
  EXPECT_TRUE(los.legal({2, 2}, {2, 4}));   // along the left side
  EXPECT_FALSE(los.legal({1, 3}, {7, 3}));  // through the cells
}

TEST(Geometry, MapBorder) {
  const Grid g(3, 2);
  const LineOfSight los(g);
  EXPECT_TRUE(los.legal({0, 0}, {6, 0}));  // along the border
  EXPECT_TRUE(los.legal({0, 0}, {6, 4}));
  EXPECT_FALSE(los.legal({0, 0}, {8, 0}));  // leaves the map
}

TEST(Geometry, LegalityMatchesReferenceOnRandomSegments) {
  std::mt19937 rng(12345);
  int checked = 0, legal = 0;
  for (int map = 0; map < 60; ++map) {
    const int w = 2 + int(rng() % 14), h = 2 + int(rng() % 14);
    const Grid g = test::random_grid(w, h, 0.1 + 0.05 * (map % 8), 1000 + map);
    const LineOfSight los(g);
    for (int k = 0; k < 400; ++k) {
      Point p{int64_t(rng() % (2 * w + 1)), int64_t(rng() % (2 * h + 1))};
      Point q{int64_t(rng() % (2 * w + 1)), int64_t(rng() % (2 * h + 1))};
      if (k % 4 == 0) q.y = p.y;  // axis-parallel cases
      if (k % 4 == 1) q.x = p.x;
      const bool fast = los.legal(p, q), ref = test::legal_reference(g, p, q);
      ASSERT_EQ(fast, ref) << "map " << map << " segment (" << p.x << "," << p.y << ")-(" << q.x
                           << "," << q.y << ")";
      ++checked;
      legal += ref;
    }
  }
  EXPECT_GT(legal, checked / 10);
  EXPECT_LT(legal, checked);
}

}  // namespace
}  // namespace taut
