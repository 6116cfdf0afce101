// test_baselines.cpp: HA*, HTheta* and RHCF answer with legal paths between the right ends in
// pairwise distinct classes; HA*'s classes and lengths match an exhaustive reference on tiny maps.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <map>
#include <queue>
#include <random>
#include <set>

#include "baselines/hastar.hpp"
#include "baselines/rhcf.hpp"
#include "reference.hpp"
#include "taut/geometry.hpp"
#include "taut/homotopy.hpp"
#include "taut/io/movingai.hpp"

namespace taut {
namespace {

using baselines::BaselineOptions;
using baselines::GridMethod;
using baselines::HomotopyAStar;
using baselines::Rhcf;
using Word = HomotopyWords::Word;

const double kSqrt2 = std::sqrt(2.0);

Grid load(const std::string& name) {
  return io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/" + name + ".map");
}

// Checks one answer without trusting the search: ends, legality of every segment (with
// LineOfSight and, on small maps, the rational reference), the stated length, distinct words.
// Returns the words.
std::vector<Word> check_answer(const Grid& grid, Cell start, Cell goal, const QueryResult& r,
                               const std::string& what) {
  const LineOfSight los(grid);
  const HomotopyWords hw(grid);
  const bool small = grid.width() * grid.height() <= 64 * 64;
  std::vector<Word> words;
  std::set<Word> seen;
  for (size_t i = 0; i < r.paths.size(); ++i) {
    const Path& p = r.paths[i];
    const std::string where = what + ", path " + std::to_string(i);
    EXPECT_GE(p.points.size(), 2u) << where;
    if (p.points.size() < 2) continue;
    EXPECT_EQ(p.points.front(), centre_point(start)) << where;
    EXPECT_EQ(p.points.back(), centre_point(goal)) << where;
    double length = 0;
    for (size_t j = 1; j < p.points.size(); ++j) {
      const Point a = p.points[j - 1], b = p.points[j];
      EXPECT_TRUE(los.legal(a, b)) << where << ": segment " << j << " (" << a.x << "," << a.y
                                   << ")-(" << b.x << "," << b.y << ") is not legal";
      if (small) {
        EXPECT_TRUE(test::legal_reference(grid, a, b)) << where << ": segment " << j;
      }
      length += map_length(a, b);
    }
    EXPECT_NEAR(p.length, length, 1e-9) << where;
    Word w = hw.word(p.points);
    EXPECT_TRUE(seen.insert(w).second) << where << ": its class repeats an earlier path's";
    words.push_back(std::move(w));
  }
  for (size_t i = 1; i < r.paths.size(); ++i)
    EXPECT_LE(r.paths[i - 1].length, r.paths[i].length + 1e-9) << what << ": not sorted";
  return words;
}

// ---- exhaustive reference of HA*: Dijkstra over (cell, word) with words as std::map keys ----

struct RefClass {
  double cost;
  Word word;
};

// The cheapest cost of each class at the goal, in cost order, from a plain Dijkstra over
// (cell, reduced word) states on the 8-grid without corner cutting; no heuristic, no interning,
// words recomputed by HomotopyWords per step. Stops after `k` goal classes.
std::vector<RefClass> reference_classes(const Grid& grid, Cell start, Cell goal, size_t k) {
  const HomotopyWords hw(grid);
  using Key = std::pair<std::pair<int, int>, Word>;
  std::map<Key, double> best;
  std::set<Key> done;
  using Item = std::pair<double, Key>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const Key s{{start.x, start.y}, {}};
  best[s] = 0;
  open.push({0, s});
  std::vector<RefClass> out;
  while (!open.empty() && out.size() < k) {
    const auto [d, key] = open.top();
    open.pop();
    if (done.count(key)) continue;
    done.insert(key);
    const auto [x, y] = key.first;
    if (x == goal.x && y == goal.y) out.push_back({d, key.second});
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        if (dx == 0 && dy == 0) continue;
        const int nx = x + dx, ny = y + dy;
        if (grid.blocked(nx, ny)) continue;
        if (dx != 0 && dy != 0 && (grid.blocked(nx, y) || grid.blocked(x, ny))) continue;
        Word w = key.second;
        hw.append_segment(w, centre_point({x, y}), centre_point({nx, ny}));
        const Key nk{{nx, ny}, w};
        const double nd = d + ((dx != 0 && dy != 0) ? kSqrt2 : 1.0);
        const auto it = best.find(nk);
        if (it == best.end() || nd < it->second - 1e-12) {
          best[nk] = nd;
          open.push({nd, nk});
        }
      }
  }
  return out;
}

// Every simple 8-grid path (no cell twice) from start to goal, by depth-first search: the
// cheapest cost per word.
std::map<Word, double> simple_path_classes(const Grid& grid, Cell start, Cell goal) {
  const HomotopyWords hw(grid);
  std::map<Word, double> out;
  std::vector<std::vector<bool>> on(grid.height(), std::vector<bool>(grid.width(), false));
  std::vector<Point> pts{centre_point(start)};
  std::function<void(int, int, double)> dfs = [&](int x, int y, double cost) {
    if (x == goal.x && y == goal.y) {
      const Word w = hw.word(pts);
      auto it = out.find(w);
      if (it == out.end() || cost < it->second) out[w] = cost;
      return;
    }
    on[y][x] = true;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        if (dx == 0 && dy == 0) continue;
        const int nx = x + dx, ny = y + dy;
        if (grid.blocked(nx, ny) || on[ny][nx]) continue;
        if (dx != 0 && dy != 0 && (grid.blocked(nx, y) || grid.blocked(x, ny))) continue;
        pts.push_back(centre_point({nx, ny}));
        dfs(nx, ny, cost + ((dx != 0 && dy != 0) ? kSqrt2 : 1.0));
        pts.pop_back();
      }
    on[y][x] = false;
  };
  dfs(start.x, start.y, 0);
  return out;
}

// HA*'s K classes against the reference: the same sorted costs, and the same words among the
// classes strictly cheaper than the K-th (ties at the K-th cost may be broken either way).
void expect_hastar_matches_reference(const Grid& grid, Cell start, Cell goal, int k,
                                     const std::string& what) {
  const HomotopyAStar ha(grid);
  BaselineOptions o;
  o.k = k;
  const QueryResult r = ha.find_paths(start, goal, o, GridMethod::hastar);
  const std::vector<Word> words = check_answer(grid, start, goal, r, what);
  const std::vector<RefClass> ref = reference_classes(grid, start, goal, size_t(k));
  ASSERT_EQ(r.paths.size(), ref.size()) << what;
  for (size_t i = 0; i < ref.size(); ++i)
    EXPECT_NEAR(r.paths[i].length, ref[i].cost, 1e-9) << what << ", class " << i;
  const double kth = ref.back().cost;
  std::set<Word> mine, theirs;
  for (size_t i = 0; i < ref.size(); ++i) {
    if (ref[i].cost < kth - 1e-9) theirs.insert(ref[i].word);
    if (r.paths[i].length < kth - 1e-9) mine.insert(words[i]);
  }
  EXPECT_EQ(mine, theirs) << what;
  // Simple paths are among the paths HA* searches: a class with a simple path cheaper than the
  // K-th cost must be in the answer, at no more than that path's cost.
  if (grid.width() * grid.height() <= 16) {
    const std::map<Word, double> simple = simple_path_classes(grid, start, goal);
    for (const auto& [w, c] : simple) {
      if (c >= kth - 1e-9) continue;
      const auto it = std::find(words.begin(), words.end(), w);
      ASSERT_NE(it, words.end()) << what << ": a class with a simple path of cost " << c
                                 << " is missing";
      EXPECT_LE(r.paths[size_t(it - words.begin())].length, c + 1e-9) << what;
    }
  }
}

// ---- HA* ----

const std::vector<std::string> kOne = {".....", ".....", "..@..", ".....", "....."};

TEST(HAStar, OneObstacleAboveBelowAndAround) {
  const Grid grid = test::grid_from_rows(kOne);
  const HomotopyAStar ha(grid);
  EXPECT_EQ(ha.obstacle_count(), 1u);
  BaselineOptions o;
  o.k = 3;
  const Cell s{0, 2}, g{4, 2};
  const QueryResult r = ha.find_paths(s, g, o);
  EXPECT_EQ(r.status, Status::k_reached);
  ASSERT_EQ(r.paths.size(), 3u);
  const std::vector<Word> words = check_answer(grid, s, g, r, "one obstacle");
  // Above and below: two diagonals and two straight steps each.
  EXPECT_NEAR(r.paths[0].length, 2 + 2 * kSqrt2, 1e-12);
  EXPECT_NEAR(r.paths[1].length, 2 + 2 * kSqrt2, 1e-12);
  EXPECT_EQ(std::set<Word>(words.begin(), words.begin() + 2), (std::set<Word>{{}, {1}}));
  // Then once around the obstacle on either side.
  EXPECT_GT(r.paths[2].length, 2 + 2 * kSqrt2 + 1);
  EXPECT_TRUE(words[2] == Word({1, 1}) || words[2] == Word({-1}));
}

TEST(HAStar, MatchesExhaustiveReferenceOnTinyMaps) {
  expect_hastar_matches_reference(test::grid_from_rows({"....", ".@..", "....", "...."}), {0, 0},
                                  {3, 3}, 6, "4x4 one obstacle");
  expect_hastar_matches_reference(test::grid_from_rows({"....", ".@..", "..@.", "...."}), {0, 3},
                                  {3, 0}, 5, "4x4 diagonal pair (one component)");
  expect_hastar_matches_reference(test::grid_from_rows({".....", ".@.@.", ".....", "....."}),
                                  {0, 2}, {4, 0}, 8, "5x4 two obstacles");
  expect_hastar_matches_reference(test::grid_from_rows(kOne), {2, 0}, {2, 4}, 7, "5x5 one");
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const Grid grid = test::random_grid(7, 6, 0.25, seed);
    const Regions regions(grid);
    std::mt19937 rng(seed);
    for (int q = 0; q < 3; ++q) {
      Cell s{int(rng() % 7), int(rng() % 6)}, g{int(rng() % 7), int(rng() % 6)};
      if (grid.blocked(s) || grid.blocked(g) || regions.label(s) != regions.label(g)) continue;
      expect_hastar_matches_reference(
          grid, s, g, 6, "random 7x6 seed " + std::to_string(seed) + " query " + std::to_string(q));
    }
  }
}

TEST(HAStar, SimplePathsOnA4x4MapAreCovered) {
  // Exercises the brute force over simple paths (the 16-cell branch above) on two layouts.
  expect_hastar_matches_reference(test::grid_from_rows({"....", ".@..", "....", "...."}), {3, 0},
                                  {0, 3}, 4, "4x4 corner to corner");
  expect_hastar_matches_reference(test::grid_from_rows({"....", ".@..", "..@.", "...."}), {0, 0},
                                  {3, 3}, 4, "4x4 pair");
}

TEST(HAStar, NoObstacleMeansOneClassAndExhausted) {
  const Grid grid = test::grid_from_rows({"....", "....", "@..."});
  const HomotopyAStar ha(grid);
  BaselineOptions o;
  o.k = 5;
  const QueryResult r = ha.find_paths({0, 0}, {3, 2}, o);
  EXPECT_EQ(r.status, Status::exhausted);
  ASSERT_EQ(r.paths.size(), 1u);
  EXPECT_NEAR(r.paths[0].length, 1 + 2 * kSqrt2, 1e-12);
}

TEST(HAStar, StartEqualsGoal) {
  const Grid grid = test::grid_from_rows(kOne);
  const HomotopyAStar ha(grid);
  BaselineOptions o;
  o.k = 2;
  const QueryResult r = ha.find_paths({0, 0}, {0, 0}, o);
  ASSERT_EQ(r.paths.size(), 2u);
  EXPECT_EQ(r.paths[0].points, (std::vector<Point>{{1, 1}, {1, 1}}));
  EXPECT_EQ(r.paths[0].length, 0);
  check_answer(grid, {0, 0}, {0, 0}, r, "loop");  // the second one winds round the obstacle
}

TEST(HAStar, BadInputAndUnreachable) {
  const Grid grid = test::grid_from_rows({"..@..", "..@..", "..@.."});
  const HomotopyAStar ha(grid);
  BaselineOptions o;
  EXPECT_THROW(ha.find_paths({2, 0}, {0, 0}, o), std::invalid_argument);
  EXPECT_THROW(ha.find_paths({0, 0}, {5, 0}, o), std::invalid_argument);
  o.k = 0;
  EXPECT_THROW(ha.find_paths({0, 0}, {1, 0}, o), std::invalid_argument);
  o.k = 3;
  const QueryResult r = ha.find_paths({0, 0}, {4, 2}, o);
  EXPECT_FALSE(r.reachable);
  EXPECT_TRUE(r.paths.empty());
}

TEST(HAStar, BudgetsStopTheSearch) {
  const Grid grid = test::grid_from_rows(kOne);
  const HomotopyAStar ha(grid);
  BaselineOptions o;
  o.k = 1000000;
  std::atomic<bool> cancel{true};
  o.budget.cancel = &cancel;
  EXPECT_EQ(ha.find_paths({0, 2}, {4, 2}, o).status, Status::cancelled);
  o.budget.cancel = nullptr;
  o.max_states = 500;
  const QueryResult r = ha.find_paths({0, 2}, {4, 2}, o);
  EXPECT_EQ(r.status, Status::memory_limit);
  EXPECT_LE(r.stats.peak_partial_paths, 501u);
  check_answer(grid, {0, 2}, {4, 2}, r, "memory limit");
  o.max_states = 10'000'000;
  o.budget.time_limit_ms = 1e-6;
  EXPECT_EQ(ha.find_paths({0, 2}, {4, 2}, o).status, Status::time_limit);
}

// ---- HTheta* ----

TEST(HTheta, AnyAngleAndDistinct) {
  const Grid grid = test::grid_from_rows(kOne);
  const HomotopyAStar ha(grid);
  BaselineOptions o;
  o.k = 4;
  const Cell s{0, 2}, g{4, 2};
  const QueryResult r = ha.find_paths(s, g, o, GridMethod::htheta);
  ASSERT_EQ(r.paths.size(), 4u);
  const std::vector<Word> words = check_answer(grid, s, g, r, "htheta one obstacle");
  EXPECT_EQ(std::set<Word>(words.begin(), words.begin() + 2), (std::set<Word>{{}, {1}}));
  // Shorter than the 8-grid path (2 + 2 sqrt 2), no shorter than the taut one (1 + sqrt 10).
  EXPECT_LT(r.paths[0].length, 2 + 2 * kSqrt2 - 0.1);
  EXPECT_GE(r.paths[0].length, 1 + std::sqrt(10.0) - 1e-9);
}

TEST(HTheta, RandomMapsLegalAndDistinct) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Grid grid = test::random_grid(24, 20, 0.2, seed);
    const HomotopyAStar ha(grid);
    const Regions regions(grid);
    std::mt19937 rng(seed * 7);
    int done = 0;
    while (done < 3) {
      const Cell s{int(rng() % 24), int(rng() % 20)}, g{int(rng() % 24), int(rng() % 20)};
      if (grid.blocked(s) || grid.blocked(g) || regions.label(s) != regions.label(g)) continue;
      ++done;
      BaselineOptions o;
      o.k = 12;
      for (GridMethod m : {GridMethod::hastar, GridMethod::htheta}) {
        const QueryResult r = ha.find_paths(s, g, o, m);
        EXPECT_EQ(r.paths.size(), 12u);
        check_answer(grid, s, g, r,
                     std::string(m == GridMethod::hastar ? "hastar" : "htheta") + " seed " +
                         std::to_string(seed));
      }
    }
  }
}

// ---- RHCF ----

TEST(Rhcf, VoronoiGraphOfOneObstacleIsOneLoop) {
  // One interior obstacle: the ridge between it and the border is one closed loop.
  const Rhcf rh(test::grid_from_rows({".......", ".......", "...@...", ".......", "......."}));
  EXPECT_EQ(rh.node_count(), 1u);
  EXPECT_EQ(rh.edge_count(), 1u);
  // No obstacle: no ridge at all.
  const Rhcf empty(test::grid_from_rows({"....", "....", "...."}));
  EXPECT_EQ(empty.node_count(), 0u);
  EXPECT_EQ(empty.edge_count(), 0u);
}

TEST(Rhcf, VoronoiGraphOfTwoObstacles) {
  // Two obstacles side by side: the ridge between them meets the loop around both at two
  // junctions, giving three chains (above-around, between, below-around).
  const Rhcf rh(test::grid_from_rows(
      {".........", ".........", "..@...@..", "..@...@..", ".........", "........."}));
  EXPECT_EQ(rh.node_count(), 2u);
  EXPECT_EQ(rh.edge_count(), 3u);
}

TEST(Rhcf, FindsTheClassesAroundOneObstacle) {
  const Grid grid = test::grid_from_rows(kOne);
  const Rhcf rh(grid);
  BaselineOptions o;
  o.k = 2;
  const QueryResult r = rh.find_paths({0, 2}, {4, 2}, o);
  EXPECT_EQ(r.status, Status::k_reached);
  ASSERT_EQ(r.paths.size(), 2u);
  const std::vector<Word> words = check_answer(grid, {0, 2}, {4, 2}, r, "rhcf one obstacle");
  EXPECT_EQ(std::set<Word>(words.begin(), words.end()), (std::set<Word>{{}, {1}}));
  // Start and goal split the loop into four pieces, so a walk that visits each node at most
  // once has five routes: direct, or to the loop's node by either piece and on by either piece
  // (two of them winding once around). Asking for more gives up.
  o.k = 10;
  const QueryResult more = rh.find_paths({0, 2}, {4, 2}, o);
  EXPECT_EQ(more.status, Status::exhausted);
  EXPECT_GE(more.paths.size(), 3u);
  EXPECT_LE(more.paths.size(), 5u);
  check_answer(grid, {0, 2}, {4, 2}, more, "rhcf one obstacle, all");
}

TEST(Rhcf, DeterministicForASeed) {
  const Grid grid = test::random_grid(40, 30, 0.15, 3);
  const Rhcf rh(grid);
  const Regions regions(grid);
  Cell s{0, 0}, g{39, 29};
  std::mt19937 rng(5);
  while (grid.blocked(s) || grid.blocked(g) || regions.label(s) != regions.label(g)) {
    s = {int(rng() % 40), int(rng() % 30)};
    g = {int(rng() % 40), int(rng() % 30)};
  }
  BaselineOptions o;
  o.k = 15;
  o.seed = 42;
  const QueryResult a = rh.find_paths(s, g, o), b = rh.find_paths(s, g, o);
  ASSERT_EQ(a.paths.size(), b.paths.size());
  for (size_t i = 0; i < a.paths.size(); ++i) EXPECT_EQ(a.paths[i].points, b.paths[i].points);
  check_answer(grid, s, g, a, "rhcf random 40x30");
}

TEST(Rhcf, RandomMapsLegalAndDistinct) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const Grid grid = test::random_grid(32, 24, 0.25, seed);
    const Rhcf rh(grid);
    const Regions regions(grid);
    std::mt19937 rng(seed);
    for (int done = 0; done < 4;) {
      const Cell s{int(rng() % 32), int(rng() % 24)}, g{int(rng() % 32), int(rng() % 24)};
      if (grid.blocked(s) || grid.blocked(g) || regions.label(s) != regions.label(g)) continue;
      ++done;
      BaselineOptions o;
      o.k = 20;
      o.seed = seed;
      o.max_idle_walks = 500;
      const QueryResult r = rh.find_paths(s, g, o);
      EXPECT_FALSE(r.paths.empty());
      check_answer(grid, s, g, r, "rhcf random seed " + std::to_string(seed));
    }
  }
}

TEST(Rhcf, BadInputAndUnreachable) {
  const Grid grid = test::grid_from_rows({"..@..", "..@..", "..@.."});
  const Rhcf rh(grid);
  BaselineOptions o;
  EXPECT_THROW(rh.find_paths({2, 0}, {0, 0}, o), std::invalid_argument);
  EXPECT_THROW(rh.find_paths({-1, 0}, {0, 0}, o), std::invalid_argument);
  const QueryResult r = rh.find_paths({0, 0}, {4, 2}, o);
  EXPECT_FALSE(r.reachable);
  const QueryResult one = rh.find_paths({0, 0}, {1, 2}, o);  // no interior obstacle
  ASSERT_EQ(one.paths.size(), 1u);
  EXPECT_EQ(one.status, Status::exhausted);
  check_answer(grid, {0, 0}, {1, 2}, one, "rhcf single class");
}

// ---- bundled maps ----

TEST(BaselinesOnBundledMaps, BerlinAnswersAreLegalAndDistinct) {
  const Grid grid = load("Berlin_1_256");
  const HomotopyAStar ha(grid);
  const Rhcf rh(grid);
  const Cell queries[][2] = {{{59, 72}, {109, 214}}, {{10, 10}, {60, 40}}};
  for (const auto& q : queries) {
    if (grid.blocked(q[0]) || grid.blocked(q[1])) continue;
    BaselineOptions o;
    o.k = 5;
    for (GridMethod m : {GridMethod::hastar, GridMethod::htheta}) {
      const QueryResult r = ha.find_paths(q[0], q[1], o, m);
      EXPECT_EQ(r.status, Status::k_reached);
      EXPECT_EQ(r.paths.size(), 5u);
      check_answer(grid, q[0], q[1], r,
                   m == GridMethod::hastar ? "berlin hastar" : "berlin htheta");
    }
    o.k = 30;
    const QueryResult r = rh.find_paths(q[0], q[1], o);
    EXPECT_EQ(r.status, Status::k_reached);
    check_answer(grid, q[0], q[1], r, "berlin rhcf");
  }
}

TEST(BaselinesOnBundledMaps, SmallMapsAllMethods) {
  for (const char* name : {"random-64-64-20", "room-64-64-8"}) {
    const Grid grid = load(name);
    const HomotopyAStar ha(grid);
    const Rhcf rh(grid);
    const auto problems =
        io::read_scenario(std::string(TAUT_DATA_DIR) + "/scen/" + name + "-random-1.scen");
    for (size_t i = 0; i < problems.size(); i += problems.size() / 4) {
      const Cell s = problems[i].start, g = problems[i].goal;
      BaselineOptions o;
      o.k = 8;
      for (GridMethod m : {GridMethod::hastar, GridMethod::htheta})
        check_answer(grid, s, g, ha.find_paths(s, g, o, m), std::string(name) + " grid");
      o.k = 20;
      check_answer(grid, s, g, rh.find_paths(s, g, o), std::string(name) + " rhcf");
    }
  }
}

}  // namespace
}  // namespace taut
