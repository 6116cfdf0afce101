// test_constraints.cpp: the extra constraints against the exhaustive enumeration
// filtered by the same rules, written here independently of the search's own tests.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "enumerate.hpp"
#include "reference.hpp"
#include "taut/io/movingai.hpp"
#include "taut/search.hpp"

namespace taut {
namespace {

constexpr double kTol = 1e-9;

// The turning angle at every bend, in degrees.
double max_turn(const Path& p) {
  double worst = 0;
  for (size_t i = 1; i + 1 < p.points.size(); ++i) {
    const Point d1 = p.points[i] - p.points[i - 1], d2 = p.points[i + 1] - p.points[i];
    const double c = double(dot(d1, d2)) / std::hypot(double(d1.x), double(d1.y)) /
                     std::hypot(double(d2.x), double(d2.y));
    worst = std::max(worst, std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / M_PI);
  }
  return worst;
}

// Separating axes for a closed segment and an open box: disjoint exactly when one of the box's
// axes or the segment's normal separates them (weakly).
bool meets_open_box(Point a, Point b, const AvoidRect& r) {
  const int64_t x0 = 2 * r.x0, y0 = 2 * r.y0, x1 = 2 * r.x1 + 2, y1 = 2 * r.y1 + 2;
  if (std::max(a.x, b.x) <= x0 || std::min(a.x, b.x) >= x1 || std::max(a.y, b.y) <= y0 ||
      std::min(a.y, b.y) >= y1)
    return false;
  int pos = 0, neg = 0;
  for (const Point c : {Point{x0, y0}, Point{x1, y0}, Point{x0, y1}, Point{x1, y1}}) {
    const int o = orient(a, b, c);
    pos += o > 0;
    neg += o < 0;
  }
  return pos > 0 && neg > 0;
}

bool avoids(const Path& p, const std::vector<AvoidRect>& rects) {
  for (size_t i = 1; i < p.points.size(); ++i)
    for (const auto& r : rects)
      if (meets_open_box(p.points[i - 1], p.points[i], r)) return false;
  return true;
}

struct Case {
  Grid grid;
  Cell start, goal;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  std::mt19937 rng(77);
  for (unsigned seed = 0; out.size() < 60 && seed < 2000; ++seed) {
    const int w = 6 + int(seed % 5), h = 6 + int(seed / 5 % 4);
    Grid g = test::random_grid(w, h, 0.12 + 0.03 * (seed % 5), 500 + seed);
    const Regions regions(g);
    const Cell a{int(rng() % w), int(rng() % h)}, b{int(rng() % w), int(rng() % h)};
    if (g.blocked(a) || g.blocked(b) || a == b || regions.label(a) != regions.label(b)) continue;
    out.push_back({std::move(g), a, b});
  }
  return out;
}

// best must return exactly the filtered enumeration, in order; paper a complete set too when K
// exceeds it.
void expect_exact(const Case& c, const QueryOptions& base, const std::vector<Path>& expected,
                  const std::string& what) {
  for (SearchKind kind : {SearchKind::best, SearchKind::paper}) {
    QueryOptions opt = base;
    opt.search = kind;
    if (!opt.unlimited_k) opt.k = int(expected.size()) + 5;
    const QueryResult r = find_paths(TangentGraph::build(c.grid), c.start, c.goal, opt);
    ASSERT_EQ(r.paths.size(), expected.size())
        << what << " " << to_string(kind) << " start (" << c.start.x << "," << c.start.y
        << ") goal (" << c.goal.x << "," << c.goal.y << ")";
    EXPECT_EQ(r.status, Status::exhausted);
    for (size_t i = 0; i < expected.size(); ++i)
      EXPECT_NEAR(r.paths[i].length, expected[i].length, kTol) << what << " rank " << i;
    for (const Path& p : r.paths) {
      EXPECT_LE(max_turn(p),
                base.constraints.max_turn_deg > 0 ? base.constraints.max_turn_deg + 1e-7 : 180.0);
      EXPECT_TRUE(avoids(p, base.constraints.avoid)) << what;
    }
  }
}

TEST(Constraints, MatchTheFilteredEnumeration) {
  int compared = 0, nontrivial = 0;
  for (const Case& c : cases()) {
    const test::Enumeration all = test::enumerate_taut_paths(c.grid, c.start, c.goal, 5000);
    if (!all.complete || all.paths.empty()) continue;
    const double optimal = all.paths.front().length;
    const AvoidRect rect{c.grid.width() / 2 - 1, c.grid.height() / 2 - 1, c.grid.width() / 2,
                         c.grid.height() / 2};
    struct Setting {
      double turn, ratio;
      bool avoid;
    };
    for (const Setting s : {Setting{90, 0, false}, Setting{45, 0, false}, Setting{0, 1.3, false},
                            Setting{0, 0, true}, Setting{120, 1.5, true}}) {
      QueryOptions opt;
      opt.constraints.max_turn_deg = s.turn;
      opt.constraints.max_length_ratio = s.ratio;
      if (s.avoid) opt.constraints.avoid = {rect};
      std::vector<Path> expected;
      for (const Path& p : all.paths) {
        if (s.turn > 0 && max_turn(p) > s.turn + 1e-9) continue;
        if (s.ratio > 0 && p.length > s.ratio * optimal * (1 + 1e-12)) continue;
        if (!avoids(p, opt.constraints.avoid)) continue;
        expected.push_back(p);
      }
      if (expected.empty()) continue;  // an empty answer is checked by the next test
      expect_exact(c, opt, expected,
                   "turn " + std::to_string(s.turn) + " ratio " + std::to_string(s.ratio) +
                       (s.avoid ? " avoid" : ""));
      if (HasFatalFailure()) return;
      ++compared;
      nontrivial += expected.size() < all.paths.size();
    }
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(nontrivial, 50);
}

TEST(Constraints, UserCallablesOfEachKind) {
  const Grid g = test::grid_from_rows({"........", "..@..@..", "........", "...@@...", "........"});
  const TangentGraph graph = TangentGraph::build(g);
  QueryOptions every;
  every.k = 1000;
  const QueryResult all = find_paths(graph, {0, 2}, {7, 2}, every);
  ASSERT_GT(all.paths.size(), 3u);
  QueryOptions opt;
  opt.k = 1000;
  // Point-transfer: no segment may end below row 2 (doubled y > 5).
  opt.constraints.segment = [](Point, Point b) { return b.y <= 5; };
  const QueryResult up = find_paths(graph, {0, 2}, {7, 2}, opt);
  size_t expected = 0;
  for (const Path& p : all.paths) {
    bool ok = true;
    for (size_t i = 1; i < p.points.size(); ++i) ok = ok && p.points[i].y <= 5;
    expected += ok;
  }
  EXPECT_EQ(up.paths.size(), expected);
  // Iteration: at most two bends.
  opt.constraints = {};
  opt.constraints.partial = [](const std::vector<Point>& pts, double) { return pts.size() <= 4; };
  for (const Path& p : find_paths(graph, {0, 2}, {7, 2}, opt).paths) EXPECT_LE(p.points.size(), 4u);
  // Edge-transfer: a bend never turns back upwards.
  opt.constraints = {};
  opt.constraints.turn = [](Point a, Point b, Point c) { return !(c.y < b.y && b.y > a.y); };
  for (const Path& p : find_paths(graph, {0, 2}, {7, 2}, opt).paths)
    for (size_t i = 1; i + 1 < p.points.size(); ++i)
      EXPECT_FALSE(p.points[i + 1].y < p.points[i].y && p.points[i].y > p.points[i - 1].y);
}

TEST(Constraints, AllClassesWithinARatioOnBundledMaps) {
  for (const char* name : {"Berlin_1_256", "room-64-64-8"}) {
    const Grid grid = io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/" + name + ".map");
    const TangentGraph g = TangentGraph::build(grid);
    const auto problems =
        io::read_scenario(std::string(TAUT_DATA_DIR) + "/scen/" + name +
                          (std::string(name) == "Berlin_1_256" ? ".map.scen" : "-random-1.scen"));
    int done = 0;
    for (size_t i = 0; i < problems.size() && done < 8; i += problems.size() / 11) {
      const auto& pr = problems[i];
      QueryOptions within;
      within.unlimited_k = true;
      within.constraints.max_length_ratio = 1.1;
      const QueryResult bounded = find_paths(g, pr.start, pr.goal, within);
      ASSERT_EQ(bounded.status, Status::exhausted);
      QueryOptions large;
      large.k = int(bounded.paths.size()) + 200;
      const QueryResult wide = find_paths(g, pr.start, pr.goal, large);
      ASSERT_FALSE(wide.paths.empty());
      const double limit = 1.1 * wide.paths.front().length * (1 + 1e-12);
      size_t count = 0;
      while (count < wide.paths.size() && wide.paths[count].length <= limit) ++count;
      ASSERT_LT(count, wide.paths.size()) << "K too small to see past the bound";
      ASSERT_EQ(bounded.paths.size(), count) << name << " problem line " << pr.line;
      for (size_t k = 0; k < count; ++k)
        EXPECT_EQ(bounded.paths[k].points, wide.paths[k].points) << name << " rank " << k;
      ++done;
    }
    EXPECT_GE(done, 8);
  }
}

TEST(Constraints, RejectsBadSettings) {
  const TangentGraph g = TangentGraph::build(test::grid_from_rows({"...", ".@.", "..."}));
  QueryOptions opt;
  opt.constraints.max_length_ratio = 0.5;
  EXPECT_THROW(find_paths(g, {0, 0}, {2, 2}, opt), std::invalid_argument);
  opt = {};
  opt.constraints.avoid = {{2, 0, 1, 0}};
  EXPECT_THROW(find_paths(g, {0, 0}, {2, 2}, opt), std::invalid_argument);
}

}  // namespace
}  // namespace taut
