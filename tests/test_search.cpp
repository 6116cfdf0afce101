// test_search.cpp: exact answers of both searches on hand-made maps, statuses and budgets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <thread>

#include "reference.hpp"
#include "taut/homotopy.hpp"
#include "taut/io/movingai.hpp"
#include "taut/search.hpp"

namespace taut {
namespace {

TangentGraph graph_of(const std::vector<std::string>& rows) {
  return TangentGraph::build(test::grid_from_rows(rows));
}

TEST(Search, AroundOneCellTwoClasses) {
  const TangentGraph g = graph_of({"...", ".@.", "..."});
  for (SearchKind kind : {SearchKind::best, SearchKind::paper}) {
    QueryOptions opt;
    opt.k = 10;
    opt.search = kind;
    const QueryResult r = find_paths(g, {0, 1}, {2, 1}, opt);
    EXPECT_EQ(r.status, Status::exhausted);
    ASSERT_EQ(r.paths.size(), 2u);
    for (const Path& p : r.paths) {
      EXPECT_NEAR(p.length, 1 + std::sqrt(2.0), 1e-12);
      EXPECT_EQ(p.points.size(), 4u);
      EXPECT_DOUBLE_EQ(p.length, polyline_length(p.points));
    }
    EXPECT_NE(r.paths[0].points[1], r.paths[1].points[1]);
  }
}

TEST(Search, StraightLineWhenStartSeesGoal) {
  const TangentGraph g = graph_of({".....", ".....", "....."});
  const QueryResult r = find_paths(g, {0, 0}, {4, 2});
  EXPECT_EQ(r.status, Status::exhausted);
  ASSERT_EQ(r.paths.size(), 1u);
  EXPECT_NEAR(r.paths[0].length, std::sqrt(16.0 + 4.0), 1e-12);
}

TEST(Search, SeesGoalAndStillFindsOtherClasses) {
  // Start and goal see each other under a single obstacle; the way over it is the second class.
  const TangentGraph g = graph_of({".....", "..@..", "....."});
  const QueryResult r = find_paths(g, {0, 2}, {4, 2});
  ASSERT_EQ(r.paths.size(), 2u);
  EXPECT_NEAR(r.paths[0].length, 4.0, 1e-12);
  EXPECT_EQ(r.paths[0].points.size(), 2u);
  EXPECT_GT(r.paths[1].length, 4.0);
}

TEST(Search, StartEqualsGoal) {
  const TangentGraph g = graph_of({"...", ".@.", "..."});
  const QueryResult r = find_paths(g, {0, 0}, {0, 0});
  ASSERT_EQ(r.paths.size(), 1u);
  EXPECT_EQ(r.paths[0].length, 0.0);
  EXPECT_EQ(r.paths[0].points.size(), 2u);
}

TEST(Search, UnreachableGoalIsReportedAtOnce) {
  const TangentGraph g = graph_of({"..@..", "..@..", "..@.."});
  const QueryResult r = find_paths(g, {0, 0}, {4, 2});
  EXPECT_FALSE(r.reachable);
  EXPECT_EQ(r.status, Status::exhausted);
  EXPECT_TRUE(r.paths.empty());
  EXPECT_EQ(r.stats.expansions, 0u);
}

TEST(Search, BadCellsAndOptionsThrow) {
  const TangentGraph g = graph_of({"...", ".@.", "..."});
  EXPECT_THROW(find_paths(g, {1, 1}, {0, 0}), std::invalid_argument);
  EXPECT_THROW(find_paths(g, {0, 0}, {3, 0}), std::invalid_argument);
  EXPECT_THROW(find_paths(g, {-1, 0}, {0, 0}), std::invalid_argument);
  QueryOptions opt;
  opt.k = 0;
  EXPECT_THROW(find_paths(g, {0, 0}, {2, 2}, opt), std::invalid_argument);
  opt.k = 1;
  opt.unlimited_k = true;
  EXPECT_THROW(find_paths(g, {0, 0}, {2, 2}, opt), std::invalid_argument);
}

TEST(Search, BestIsSortedAndKOneIsOptimal) {
  const Grid grid = io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/Berlin_1_256.map");
  const TangentGraph g = TangentGraph::build(grid);
  QueryOptions opt;
  opt.k = 200;
  const QueryResult r = find_paths(g, {59, 72}, {109, 214}, opt);
  EXPECT_EQ(r.status, Status::k_reached);
  ASSERT_EQ(r.paths.size(), 200u);
  for (size_t i = 1; i < r.paths.size(); ++i) EXPECT_LE(r.paths[i - 1].length, r.paths[i].length);
  opt.k = 1;
  const QueryResult one = find_paths(g, {59, 72}, {109, 214}, opt);
  ASSERT_EQ(one.paths.size(), 1u);
  EXPECT_EQ(one.paths[0].points, r.paths[0].points);
  EXPECT_EQ(one.status, Status::k_reached);
  // Optimal: the any-angle shortest path of an independent Dijkstra over every legal segment
  // between convex corners.
  EXPECT_NEAR(one.paths[0].length, test::VisibilityGraph(grid).shortest({59, 72}, {109, 214}),
              1e-9);
}

// A robot follows a path: its start moves along the path's first segment, cell by cell, and it
// queries again. The class it follows keeps its signature in every new answer, and the
// signatures of one answer are distinct.
TEST(Search, ClassSignaturesFollowAMovingStart) {
  struct Query {
    const char* map;
    Cell start, goal;
  };
  for (const Query& q :
       {Query{"Berlin_1_256", {59, 72}, {109, 214}}, Query{"room-64-64-8", {3, 3}, {60, 58}},
        Query{"lak303d", {10, 113}, {11, 112}}}) {
    SCOPED_TRACE(q.map);
    const Grid grid = io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/" + q.map + ".map");
    const TangentGraph g = TangentGraph::build(grid);
    const HomotopyWords words(grid);
    QueryOptions opt;
    opt.k = 10;
    auto distinct = [&](const QueryResult& r) {
      std::set<std::string> seen;
      for (const Path& p : r.paths) seen.insert(words.signature(p.points));
      return seen.size() == r.paths.size();
    };
    const QueryResult r0 = find_paths(g, q.start, q.goal, opt);
    ASSERT_EQ(r0.paths.size(), 10u);
    EXPECT_TRUE(distinct(r0));
    const Point goal{2 * q.goal.x + 1, 2 * q.goal.y + 1};
    size_t followed = 0, moves = 0;
    for (size_t rank = 0; rank < 3; ++rank) {
      const Path& p = r0.paths[rank];
      const std::string sig = words.signature(p.points);
      const Point a = p.points[0], b = p.points[1];
      for (int t = 1; t < 16; ++t) {
        const Point on{a.x + (b.x - a.x) * t / 16, a.y + (b.y - a.y) * t / 16};
        const Cell c{int(on.x / 2), int(on.y / 2)};
        const Point sc{2 * c.x + 1, 2 * c.y + 1};
        if (grid.blocked(c) || sc == a) continue;
        // Stable unless the segment from start to goal sweeps over a representative point.
        bool swept = false;
        for (size_t i = 0; i < words.obstacle_count(); ++i) {
          const Point r = words.representative(i);
          const int o1 = orient(a, sc, r), o2 = orient(sc, goal, r), o3 = orient(goal, a, r);
          swept = swept || ((o1 >= 0 && o2 >= 0 && o3 >= 0) || (o1 <= 0 && o2 <= 0 && o3 <= 0));
        }
        if (swept) continue;
        ++moves;
        std::vector<Point> moved = p.points;
        moved[0] = sc;
        EXPECT_EQ(words.signature(moved), sig);
        const QueryResult r1 = find_paths(g, c, q.goal, opt);
        EXPECT_TRUE(distinct(r1));
        for (const Path& n : r1.paths)
          if (std::equal(n.points.begin() + 1, n.points.end(), p.points.begin() + 1,
                         p.points.end())) {
            EXPECT_EQ(words.signature(n.points), sig)
                << "rank " << rank << " from " << c.x << "," << c.y;
            ++followed;
          }
      }
    }
    EXPECT_GE(moves, 8u);
    EXPECT_GT(followed, moves / 2);  // the class followed is usually still among the 10
  }
}

// With small obstacles merged, the answer is the first path of each group of classes that
// differ only around small obstacles, in the order of the full answer, and no two of its paths
// differ only by a small obstacle.
TEST(Search, SmallObstaclesMergeClasses) {
  const Grid grid = test::grid_from_rows({
      "............",
      "..@.....@...",
      "............",
      ".....###....",
      ".....###....",
      "............",
      "...@....@...",
      "............",
  });
  const TangentGraph g = TangentGraph::build(grid);
  const Cell s{0, 4}, t{11, 4};
  QueryOptions all;
  all.k = 400;
  const QueryResult full = find_paths(g, s, t, all);
  ASSERT_EQ(full.status, Status::exhausted);
  for (const size_t min_cells : {size_t{2}, size_t{6}, size_t{7}}) {
    SCOPED_TRACE(min_cells);
    const HomotopyWords merged(grid, min_cells);
    std::vector<const Path*> firsts;
    std::set<HomotopyWords::Word> seen;
    for (const Path& p : full.paths)
      if (seen.insert(merged.word(p.points)).second) firsts.push_back(&p);
    QueryOptions opt;
    opt.k = 5;
    opt.min_obstacle_cells = min_cells;
    const QueryResult r = find_paths(g, s, t, opt);
    ASSERT_EQ(r.paths.size(), std::min<size_t>(5, firsts.size()));
    std::set<HomotopyWords::Word> words;
    for (size_t i = 0; i < r.paths.size(); ++i) {
      EXPECT_EQ(r.paths[i].points, firsts[i]->points) << i;
      EXPECT_TRUE(words.insert(merged.word(r.paths[i].points)).second) << i;
    }
  }
  // From 2 to 6 cells only the big obstacle (6 cells) counts: around it above or below (simple
  // paths cannot wind around it), two groups, and the search proves there are no more.
  QueryOptions opt;
  opt.k = 5;
  opt.min_obstacle_cells = 6;
  const QueryResult r = find_paths(g, s, t, opt);
  EXPECT_EQ(r.paths.size(), 2u);
  EXPECT_EQ(r.status, Status::exhausted);
  opt.min_obstacle_cells = 7;  // no obstacle is large: one group
  EXPECT_EQ(find_paths(g, s, t, opt).paths.size(), 1u);
}

TEST(Search, BudgetsStopTheSearch) {
  const Grid grid = io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/Berlin_1_256.map");
  const TangentGraph g = TangentGraph::build(grid);
  QueryOptions opt;
  opt.k = 100000;
  opt.budget.max_partial_paths = 5000;
  const QueryResult mem = find_paths(g, {59, 72}, {109, 214}, opt);
  EXPECT_EQ(mem.status, Status::memory_limit);
  EXPECT_LE(mem.stats.peak_partial_paths, 5000u + 64u);
  opt.budget.max_partial_paths = 100'000'000;
  opt.budget.time_limit_ms = 20;
  // Whatever the machine's load, 100000 classes are not found in 20 ms: the limit must stop it
  // (how many paths it found first depends on the load, so that is not asserted).
  const QueryResult time = find_paths(g, {59, 72}, {109, 214}, opt);
  EXPECT_EQ(time.status, Status::time_limit);
  for (size_t i = 1; i < time.paths.size(); ++i)
    EXPECT_LE(time.paths[i - 1].length, time.paths[i].length);
}

// The memory cap counts what the query holds (partial paths, queues, per-edge arrays): a search
// that could not end stops near the cap, and QueryStats::memory_bytes says what it held.
TEST(Search, TheMemoryCapIsInMegabytes) {
  const Grid grid = io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/Berlin_1_256.map");
  const TangentGraph g = TangentGraph::build(grid);
  QueryOptions opt;
  opt.k = 100000;
  opt.budget.time_limit_ms = 0;
  opt.budget.max_memory_mb = 4;
  const QueryResult r = find_paths(g, {59, 72}, {109, 214}, opt);
  EXPECT_EQ(r.status, Status::memory_limit);
  EXPECT_GT(r.stats.memory_bytes, size_t{4} << 20);
  EXPECT_LT(r.stats.memory_bytes, size_t{5} << 20);  // checked every 32 expansions
  EXPECT_GT(r.paths.size(), 100u);
  // The defaults: the same for every front end.
  const Budget b;
  EXPECT_EQ(b.time_limit_ms, Budget::kDefaultTimeLimitMs);
  EXPECT_EQ(b.max_memory_mb, Budget::kDefaultMemoryMb);
  EXPECT_EQ(b.max_partial_paths, 0u);
  EXPECT_EQ(QueryOptions{}.budget.time_limit_ms, Budget::kDefaultTimeLimitMs);
}

TEST(Search, AWorkspaceReusedAfterTheMemoryLimitStartsAfresh) {
  const Grid grid = io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/Berlin_1_256.map");
  const TangentGraph g = TangentGraph::build(grid);
  Workspace ws;
  QueryOptions big;
  big.k = 100000;
  big.budget.max_partial_paths = 5000;
  EXPECT_EQ(find_paths(g, {59, 72}, {109, 214}, big, ws).status, Status::memory_limit);
  QueryOptions small;
  small.k = 5;
  small.budget.max_partial_paths = 5000;
  const QueryResult r = find_paths(g, {59, 72}, {109, 214}, small, ws);
  EXPECT_EQ(r.status, Status::k_reached);
  EXPECT_EQ(r.paths.size(), 5u);
}

TEST(Search, ParallelQueriesOnOneGraphAgree) {
  const Grid grid = io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/room-64-64-8.map");
  const TangentGraph g = TangentGraph::build(grid);
  QueryOptions opt;
  opt.k = 50;
  const QueryResult ref = find_paths(g, {1, 1}, {62, 62}, opt);
  std::vector<QueryResult> out(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] { out[t] = find_paths(g, {1, 1}, {62, 62}, opt); });
  for (auto& t : threads) t.join();
  for (const auto& r : out) {
    ASSERT_EQ(r.paths.size(), ref.paths.size());
    for (size_t i = 0; i < r.paths.size(); ++i) EXPECT_EQ(r.paths[i].points, ref.paths[i].points);
  }
}

}  // namespace
}  // namespace taut
