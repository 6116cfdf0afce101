// test_trajectory.cpp: trajectories checked by recomputation: clearance from every sample
// segment to every occupied square (floating point, brute force, independent of the library's
// integer check), curvature from the samples themselves (circumcircles of consecutive triples),
// the class by winding numbers around every obstacle (independent of the crossing words), exact
// lengths on hand-made maps, and classes that must be reported infeasible.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "reference.hpp"
#include "taut/io/map_loader.hpp"
#include "taut/io/movingai.hpp"
#include "taut/search.hpp"
#include "taut/tangent_graph.hpp"
#include "taut/trajectory.hpp"

namespace taut {
namespace {

struct V {
  double x, y;
};

double seg_point(V p, V a, V b) {
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  double u = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0;
  u = std::clamp(u, 0.0, 1.0);
  return std::hypot(p.x - a.x - u * dx, p.y - a.y - u * dy);
}

bool seg_cross(V a, V b, V c, V d) {
  auto o = [](V p, V q, V r) { return (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x); };
  const double d1 = o(a, b, c), d2 = o(a, b, d), d3 = o(c, d, a), d4 = o(c, d, b);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

// Distance from segment ab to the closed square [x, x+1] x [y, y+1]: 0 when they meet, else the
// least of the ends' distances to the square and the corners' distances to the segment.
double seg_square(V a, V b, int x, int y) {
  auto inside = [&](V p) { return p.x >= x && p.x <= x + 1 && p.y >= y && p.y <= y + 1; };
  if (inside(a) || inside(b)) return 0;
  const V c[4] = {
      {double(x), double(y)}, {x + 1.0, double(y)}, {x + 1.0, y + 1.0}, {double(x), y + 1.0}};
  for (int i = 0; i < 4; ++i)
    if (seg_cross(a, b, c[i], c[(i + 1) % 4])) return 0;
  auto box = [&](V p) {
    const double dx = std::max({x - p.x, 0.0, p.x - x - 1}),
                 dy = std::max({y - p.y, 0.0, p.y - y - 1});
    return std::hypot(dx, dy);
  };
  double d = std::min(box(a), box(b));
  for (const V& k : c) d = std::min(d, seg_point(k, a, b));
  return d;
}

std::vector<V> polyline(const Trajectory& t) {
  std::vector<V> v;
  for (const TrajectorySample& s : t.samples) v.push_back({s.x, s.y});
  return v;
}

// Smallest distance from the sampled polyline to an occupied square or the outside. With
// `all_cells` every occupied cell of the map is measured, else those within R + 2 of a segment's
// box (still brute force over that window, without the library's rings).
double clearance_of(const Grid& g, const std::vector<V>& p, double R, bool all_cells) {
  double best = 1e300;
  for (size_t i = 0; i + 1 < std::max<size_t>(p.size(), 2); ++i) {
    const V a = p[i], b = p[p.size() == 1 ? 0 : i + 1];
    for (const V& e : {a, b}) best = std::min({best, e.x, e.y, g.width() - e.x, g.height() - e.y});
    int x0 = 0, y0 = 0, x1 = g.width() - 1, y1 = g.height() - 1;
    if (!all_cells) {
      const int m = int(std::ceil(R)) + 2;
      x0 = std::max(0, int(std::floor(std::min(a.x, b.x))) - m);
      x1 = std::min(g.width() - 1, int(std::floor(std::max(a.x, b.x))) + m);
      y0 = std::max(0, int(std::floor(std::min(a.y, b.y))) - m);
      y1 = std::min(g.height() - 1, int(std::floor(std::max(a.y, b.y))) + m);
    }
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if (g.blocked(x, y)) best = std::min(best, seg_square(a, b, x, y));
  }
  return best;
}

// Curvature of the circle through three samples (0 when collinear).
double menger(V a, V b, V c) {
  const double cr = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  const double ab = std::hypot(b.x - a.x, b.y - a.y), bc = std::hypot(c.x - b.x, c.y - b.y),
               ca = std::hypot(a.x - c.x, a.y - c.y);
  return ab * bc * ca > 0 ? 2 * std::abs(cr) / (ab * bc * ca) : 0;
}

// Winding number of a closed polyline around q (q on no segment): signed crossings of the
// horizontal ray from q towards +x (Sunday's algorithm).
int winding(const std::vector<V>& loop, V q) {
  int w = 0;
  for (size_t i = 0; i + 1 < loop.size(); ++i) {
    const V a = loop[i], b = loop[i + 1];
    const double side = (b.x - a.x) * (q.y - a.y) - (q.x - a.x) * (b.y - a.y);
    if (a.y <= q.y) {
      if (b.y > q.y && side > 0) ++w;
    } else if (b.y <= q.y && side < 0) {
      --w;
    }
  }
  return w;
}

struct Checked {
  size_t feasible = 0, infeasible = 0;
};

// Every check on every trajectory of `paths`; returns the counts.
Checked check_all(const Grid& g, const std::vector<Path>& paths, const TrajectoryOptions& o,
                  bool all_cells, size_t min_obstacle = 0) {
  const TrajectoryPlanner planner(g, min_obstacle);
  const std::vector<Trajectory> ts = planner.plan_all(paths, o, 2);
  const HomotopyWords words(g, min_obstacle);
  Checked c;
  for (size_t i = 0; i < ts.size(); ++i) {
    const Trajectory& t = ts[i];
    SCOPED_TRACE("path " + std::to_string(i) + ": " + t.detail);
    EXPECT_EQ(t.taut_length, paths[i].length);
    if (!t.feasible()) {
      ++c.infeasible;
      EXPECT_FALSE(t.detail.empty());
      EXPECT_TRUE(t.samples.empty());
      continue;
    }
    ++c.feasible;
    const std::vector<V> p = polyline(t);
    EXPECT_GE(p.size(), 2u);
    if (p.size() < 2) continue;
    // Ends at the cell centres.
    EXPECT_EQ(p.front().x, paths[i].points.front().x / 2.0);
    EXPECT_EQ(p.front().y, paths[i].points.front().y / 2.0);
    EXPECT_EQ(p.back().x, paths[i].points.back().x / 2.0);
    EXPECT_EQ(p.back().y, paths[i].points.back().y / 2.0);
    // Clearance, recomputed.
    EXPECT_GE(clearance_of(g, p, o.clearance, all_cells), o.clearance - 1e-9);
    // Spacing and length: consecutive samples at most the spacing apart along the curve, the
    // polyline no longer than the curve, and the curve no shorter than the taut path.
    double poly = 0;
    for (size_t k = 1; k < p.size(); ++k) {
      const double step = std::hypot(p[k].x - p[k - 1].x, p[k].y - p[k - 1].y);
      poly += step;
      EXPECT_LE(step, o.sample_spacing + 1e-5);
      EXPECT_LE(t.samples[k].s - t.samples[k - 1].s, o.sample_spacing + 1e-12);
    }
    EXPECT_LE(poly, t.length + 1e-5);
    EXPECT_GE(t.length, paths[i].length - 1e-9);
    EXPECT_NEAR(t.samples.back().s, t.length, 1e-9);
    // Curvature: the stated one within 1/RHO, and the samples' own circles agree (the samples
    // are rounded to 2^-20, which moves a circle through points s apart by about 2^-20 / s^2).
    const double kmax = o.min_turn_radius > 0 ? 1 / o.min_turn_radius : 1e300;
    const double slack = 4.0 / (1 << 20) / (o.sample_spacing * o.sample_spacing) * 8;
    for (size_t k = 0; k < p.size(); ++k) {
      EXPECT_LE(std::abs(t.samples[k].curvature), kmax * (1 + 1e-12));
      const bool inner = k >= 1 && k + 1 < p.size();
      if (inner && t.samples[k + 1].s - t.samples[k].s > 0.5 * o.sample_spacing) {
        EXPECT_LE(menger(p[k - 1], p[k], p[k + 1]), kmax + slack) << "at sample " << k;
      }
      // Continuous tangent: the heading turns by at most spacing / RHO between samples.
      if (k >= 1 && o.min_turn_radius > 0) {
        double dh = t.samples[k].heading - t.samples[k - 1].heading;
        while (dh > std::numbers::pi) dh -= 2 * std::numbers::pi;
        while (dh < -std::numbers::pi) dh += 2 * std::numbers::pi;
        EXPECT_LE(std::abs(dh), o.sample_spacing * kmax + 1e-9) << "at sample " << k;
      }
    }
    // Class: the loop trajectory, then the taut path backwards, winds round no obstacle.
    std::vector<V> loop = p;
    for (size_t k = paths[i].points.size(); k-- > 0;)
      loop.push_back({paths[i].points[k].x / 2.0, paths[i].points[k].y / 2.0});
    for (size_t r = 0; r < words.obstacle_count(); ++r) {
      const Point q = words.representative(r);
      EXPECT_EQ(winding(loop, {q.x / 2.0, q.y / 2.0}), 0) << "around obstacle " << r;
    }
    // Time stamps, when asked: from rest to rest, never faster than the top speed, in order.
    if (o.max_speed > 0) {
      EXPECT_TRUE(t.timed);
      for (size_t k = 1; k < t.samples.size(); ++k) {
        EXPECT_GE(t.samples[k].t, t.samples[k - 1].t);
        EXPECT_LE(t.samples[k].speed, o.max_speed * (1 + 1e-12));
      }
      EXPECT_NEAR(t.samples.back().t, t.duration, 1e-9);
    }
  }
  return c;
}

std::vector<Path> query(const Grid& g, Cell s, Cell goal, int k) {
  const TangentGraph graph = TangentGraph::build(g);
  QueryOptions q;
  q.k = k;
  return find_paths(graph, s, goal, q).paths;
}

// The documented margin: R' = R + s^2 / (8 rho0) + 4 * 2^-20, rho0 = max(RHO, R/2 +
// sqrt(R^2/4 + s^2/8)); circles have radius max(RHO, R').
double margin_of(const TrajectoryOptions& o) {
  const double R = o.clearance, s = o.sample_spacing;
  const double rho0 = std::max(o.min_turn_radius, 0.5 * R + std::sqrt(0.25 * R * R + s * s / 8));
  return s * s / (8 * rho0) + 4.0 / (1 << 20);
}

// Length of the curve from S around a circle (centre c, radius r, turning towards positive
// cross products when side is +1) to G: the tangent from S, whose direction is c - S turned
// by asin(r / |c - S|) away from the centre, the arc, and the tangent to G, whose direction is
// G - c turned by asin(r / |G - c|) the other way; the arc turns by the angle between them.
double around_circle(V S, V c, double r, V G, int side) {
  const double d1 = std::hypot(S.x - c.x, S.y - c.y), d2 = std::hypot(G.x - c.x, G.y - c.y);
  auto turned = [](double x, double y, double a) {
    return V{std::cos(a) * x - std::sin(a) * y, std::sin(a) * x + std::cos(a) * y};
  };
  const V t1 = turned((c.x - S.x) / d1, (c.y - S.y) / d1, -side * std::asin(r / d1));
  const V t2 = turned((G.x - c.x) / d2, (G.y - c.y) / d2, side * std::asin(r / d2));
  double sweep = side * std::atan2(t1.x * t2.y - t1.y * t2.x, t1.x * t2.x + t1.y * t2.y);
  if (sweep < 0) sweep += 2 * std::numbers::pi;
  return std::sqrt(d1 * d1 - r * r) + std::sqrt(d2 * d2 - r * r) + r * sweep;
}

// A 3x3 block, cells 5..7 in both axes, of a 12x12 map.
Grid block_map() {
  std::vector<std::string> rows(12, std::string(12, '.'));
  for (int y = 5; y <= 7; ++y)
    for (int x = 5; x <= 7; ++x) rows[y][x] = '@';
  return test::grid_from_rows(rows);
}

// The shortest path from (1,1) to (10,6) bends once, at the block's corner (8,5): its curve is
// the tangent from the start, an arc around the corner, the tangent to the goal. Worked out:
// with RHO <= R' the circle is centred on the corner with radius R'; with RHO > R' its centre
// lies (RHO - R') from the corner along the bisector of the turn, into the block.
TEST(Trajectory, OneBendHasTheWorkedOutLength) {
  const Grid g = block_map();
  const std::vector<Path> paths = query(g, {1, 1}, {10, 6}, 3);
  ASSERT_FALSE(paths.empty());
  ASSERT_EQ(paths[0].points.size(), 3u);
  ASSERT_EQ(paths[0].points[1], (Point{16, 10}));
  const TrajectoryPlanner planner(g);
  const V S{1.5, 1.5}, v{8, 5}, G{10.5, 6.5};
  for (const double rho : {0.0, 0.3, 1.5, 2.5}) {
    TrajectoryOptions o;
    o.clearance = 0.5;
    o.min_turn_radius = rho;
    o.sample_spacing = 0.1;
    const Trajectory t = planner.plan(paths[0], o);
    ASSERT_TRUE(t.feasible()) << t.detail;
    EXPECT_EQ(t.arcs, 1u);
    const double Rp = o.clearance + margin_of(o), r = std::max(rho, Rp);
    const double ux = (S.x - v.x) / std::hypot(S.x - v.x, S.y - v.y) +
                      (G.x - v.x) / std::hypot(G.x - v.x, G.y - v.y);
    const double uy = (S.y - v.y) / std::hypot(S.x - v.x, S.y - v.y) +
                      (G.y - v.y) / std::hypot(G.x - v.x, G.y - v.y);
    const double un = std::hypot(ux, uy);
    const V c{v.x + (r - Rp) * ux / un, v.y + (r - Rp) * uy / un};
    const int side = (v.x - S.x) * (G.y - v.y) - (v.y - S.y) * (G.x - v.x) > 0 ? 1 : -1;
    EXPECT_NEAR(t.length, around_circle(S, c, r, G, side), 1e-9) << "RHO " << rho;
    EXPECT_GT(t.length, paths[0].length);
    // Every check, with the clearance measured to every occupied square of the map.
    const Checked k = check_all(g, {paths[0]}, o, true);
    EXPECT_EQ(k.feasible, 1u);
  }
}

// A wall across a 12x9 map in column 6, rows 0..6, with a one-cell slot in row 3: the class
// through the slot passes a gap of one cell.
Grid slot_map() {
  std::vector<std::string> rows(9, std::string(12, '.'));
  for (int y = 0; y <= 6; ++y)
    if (y != 3) rows[y][6] = '@';
  return test::grid_from_rows(rows);
}

TEST(Trajectory, ClassThroughANarrowGapIsInfeasibleOthersAreNot) {
  const Grid g = slot_map();
  const std::vector<Path> paths = query(g, {2, 3}, {10, 3}, 4);
  ASSERT_GE(paths.size(), 2u);
  ASSERT_EQ(paths[0].points.size(), 2u);  // straight through the slot
  TrajectoryOptions o;
  o.clearance = 0.6;  // the slot is 1 wide: it needs 1.2
  o.sample_spacing = 0.1;
  const TrajectoryPlanner planner(g);
  const std::vector<Trajectory> ts = planner.plan_all(paths, o, 1);
  EXPECT_EQ(ts[0].issue, TrajectoryIssue::gap_too_narrow) << ts[0].detail;
  EXPECT_TRUE(ts[0].samples.empty());
  // Below the wall's lower part (rows 4..6) the passage is two cells wide: it fits.
  bool below = false;
  for (size_t i = 1; i < paths.size(); ++i) below = below || ts[i].feasible();
  EXPECT_TRUE(below);
  const Checked c = check_all(g, paths, o, true);
  EXPECT_GE(c.feasible, 1u);
  EXPECT_GE(c.infeasible, 1u);
  // The winding check tells classes apart: a trajectory below the wall against the straight
  // path through the slot winds round the wall's lower part.
  const HomotopyWords words(g);
  for (size_t i = 1; i < ts.size(); ++i) {
    if (!ts[i].feasible()) continue;
    std::vector<V> loop = polyline(ts[i]);
    loop.push_back({paths[0].points.back().x / 2.0, paths[0].points.back().y / 2.0});
    loop.push_back({paths[0].points.front().x / 2.0, paths[0].points.front().y / 2.0});
    int wound = 0;
    for (size_t r = 0; r < words.obstacle_count(); ++r) {
      const Point q = words.representative(r);
      wound += winding(loop, {q.x / 2.0, q.y / 2.0}) != 0;
    }
    EXPECT_GE(wound, 1) << "trajectory " << i;
  }
}

TEST(Trajectory, UTurnTighterThanTheRadiusIsInfeasibleTheStraightClassIsNot) {
  const Grid g = slot_map();
  const std::vector<Path> paths = query(g, {2, 3}, {10, 3}, 4);
  TrajectoryOptions o;
  o.clearance = 0.3;
  o.min_turn_radius = 3;  // a U-turn of radius 3 needs 6 cells; below the wall there are 2
  o.sample_spacing = 0.1;
  const TrajectoryPlanner planner(g);
  const std::vector<Trajectory> ts = planner.plan_all(paths, o, 2);
  EXPECT_TRUE(ts[0].feasible()) << ts[0].detail;  // straight: no turn at all
  EXPECT_NEAR(ts[0].length, 8, 1e-12);
  size_t tight = 0;
  for (size_t i = 1; i < ts.size(); ++i) tight += ts[i].issue == TrajectoryIssue::turn_too_tight;
  EXPECT_GE(tight, 1u);
  check_all(g, paths, o, true);
}

TEST(Trajectory, EndsCloserThanTheClearanceAreReported) {
  const Grid g = slot_map();
  const std::vector<Path> paths = query(g, {5, 2}, {10, 3}, 2);  // start beside the wall
  ASSERT_FALSE(paths.empty());
  TrajectoryOptions o;
  o.clearance = 0.6;
  const TrajectoryPlanner planner(g);
  EXPECT_EQ(planner.plan(paths[0], o).issue, TrajectoryIssue::start_too_close);
  std::vector<Path> back = paths;
  for (Path& p : back) std::reverse(p.points.begin(), p.points.end());
  EXPECT_EQ(planner.plan(back[0], o).issue, TrajectoryIssue::goal_too_close);
  o.clearance = 0.4;
  EXPECT_TRUE(planner.plan(paths[0], o).feasible());
}

TEST(Trajectory, ThreadsDoNotChangeTheAnswer) {
  const Grid g = io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/Berlin_1_256.map");
  const std::vector<Path> paths = query(g, {59, 72}, {109, 214}, 60);
  TrajectoryOptions o;
  o.clearance = 0.25;
  o.min_turn_radius = 1;
  const TrajectoryPlanner planner(g);
  const std::vector<Trajectory> a = planner.plan_all(paths, o, 1),
                                b = planner.plan_all(paths, o, 3);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].issue, b[i].issue);
    EXPECT_EQ(a[i].length, b[i].length);
    ASSERT_EQ(a[i].samples.size(), b[i].samples.size());
    for (size_t k = 0; k < a[i].samples.size(); ++k) {
      EXPECT_EQ(a[i].samples[k].x, b[i].samples[k].x);
      EXPECT_EQ(a[i].samples[k].y, b[i].samples[k].y);
    }
  }
}

TEST(Trajectory, OptionsOutOfRangeAreRefused) {
  const TrajectoryPlanner planner(block_map());
  const Path p{{{3, 3}, {5, 3}}, 1, 0};
  auto bad = [&](auto change) {
    TrajectoryOptions o;
    change(o);
    EXPECT_THROW(planner.plan(p, o), std::invalid_argument);
  };
  bad([](TrajectoryOptions& o) { o.clearance = -1; });
  bad([](TrajectoryOptions& o) { o.clearance = std::nan(""); });
  bad([](TrajectoryOptions& o) { o.min_turn_radius = 1e9; });
  bad([](TrajectoryOptions& o) { o.sample_spacing = 0; });
  bad([](TrajectoryOptions& o) { o.sample_spacing = 17; });
  bad([](TrajectoryOptions& o) { o.max_accel = 1; });  // without a speed
  bad([](TrajectoryOptions& o) { o.max_speed = INFINITY; });
}

// The crossing word of a polyline on a finer lattice equals its word.
TEST(Trajectory, ScaledWordsEqualWords) {
  const Grid g = io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/Berlin_1_256.map");
  const std::vector<Path> paths = query(g, {59, 72}, {109, 214}, 50);
  const HomotopyWords h(g);
  for (const Path& p : paths)
    for (const int64_t scale : {int64_t{1}, int64_t{3}, int64_t{1} << 19}) {
      std::vector<Point> fine;
      for (const Point& q : p.points) fine.push_back({q.x * scale, q.y * scale});
      EXPECT_EQ(h.word_scaled(fine, scale), h.word(p.points));
    }
}

// A real ROS map (data/ros/depot.yaml, 0.05 m cells), in metres: R = 0.2 m, RHO = 0.3 m.
TEST(Trajectory, RosDepotMapAllChecksHold) {
  const io::LoadedMap map = io::load_map(std::string(TAUT_DATA_DIR) + "/ros/depot.yaml");
  ASSERT_TRUE(map.frame.has_value());
  const double res = map.frame->resolution;
  const std::vector<Path> paths =
      query(map.grid, map.frame->to_cell(2, 2), map.frame->to_cell(28, 13), 20);
  ASSERT_EQ(paths.size(), 20u);
  TrajectoryOptions o;
  o.clearance = 0.2 / res;
  o.min_turn_radius = 0.3 / res;
  o.sample_spacing = 0.05 / res;
  o.max_speed = 1 / res;
  o.max_accel = 0.5 / res;
  const Checked c = check_all(map.grid, paths, o, false);
  std::printf("depot: %zu feasible, %zu infeasible\n", c.feasible, c.infeasible);
  EXPECT_GE(c.feasible, 5u);
}

// The benchmark's problem: Berlin_1_256 (59,72) -> (109,214), 320 classes, R = 1, RHO = 2.
// Its streets are often exactly two cells wide, so at R = 1 most classes squeeze through a gap
// of at most 2R somewhere: the counts are what the construction finds, pinned from below so that
// a regression shows (every trajectory passes every check).
TEST(Trajectory, BerlinPaperQueryAllChecksHold) {
  const Grid g = io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/Berlin_1_256.map");
  const std::vector<Path> paths = query(g, {59, 72}, {109, 214}, 320);
  ASSERT_EQ(paths.size(), 320u);
  // {R, RHO, trajectories at least}: at R = 1 the shortest class already passes corners
  // (68,79) and (67,80), 1.41 apart; at smaller clearances every class has one.
  for (const auto& [R, rho, least] :
       {std::tuple{1.0, 2.0, 26u}, std::tuple{0.25, 1.0, 320u}, std::tuple{0.45, 0.0, 320u}}) {
    TrajectoryOptions o;
    o.clearance = R;
    o.min_turn_radius = rho;
    o.sample_spacing = 0.25;
    o.max_speed = 2;
    o.max_accel = 1;
    const Checked c = check_all(g, paths, o, false);
    std::printf("R=%g RHO=%g: %zu feasible, %zu infeasible\n", R, rho, c.feasible, c.infeasible);
    EXPECT_GE(c.feasible, least);
  }
}

}  // namespace
}  // namespace taut
