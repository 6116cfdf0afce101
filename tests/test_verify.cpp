// test_verify.cpp: the answer verifier accepts valid answers and names each kind of defect.
#include <gtest/gtest.h>

#include <chrono>
#include <random>

#include "enumerate.hpp"
#include "reference.hpp"
#include "taut/verify.hpp"

namespace taut {
namespace {

Path make_path(std::vector<Point> pts) {
  Path p;
  p.points = std::move(pts);
  for (size_t i = 1; i < p.points.size(); ++i) p.length += map_length(p.points[i - 1], p.points[i]);
  return p;
}

// 5x4 map, one obstacle cell (2,1) (doubled square [4,6] x [2,4]).
const Grid& small_map() {
  static const Grid g = test::grid_from_rows({".....", "..@..", ".....", "....."});
  return g;
}
const Cell kS{0, 0}, kG{4, 0};  // centres (1,1) and (9,1)
const Path kDirect = make_path({{1, 1}, {9, 1}});
const Path kBelow = make_path({{1, 1}, {4, 4}, {6, 4}, {9, 1}});

std::string all(const VerifyReport& r) {
  std::string s;
  for (const auto& p : r.problems) s += p + "\n";
  return s;
}
bool mentions(const VerifyReport& r, const std::string& what) {
  for (const auto& p : r.problems)
    if (p.find(what) != std::string::npos) return true;
  return false;
}

TEST(Verify, AcceptsAGoodAnswer) {
  const VerifyReport r = verify_answer(small_map(), kS, kG, {kDirect, kBelow});
  EXPECT_TRUE(r.ok()) << all(r);
  EXPECT_TRUE(verify_answer(small_map(), kS, kG, {kDirect}).ok());
  EXPECT_TRUE(verify_answer(small_map(), kS, kG, {}).ok());
}

TEST(Verify, AcceptsTheEnumeratedAnswer) {
  const test::Enumeration e = test::enumerate_taut_paths(small_map(), kS, kG);
  ASSERT_TRUE(e.complete);
  ASSERT_EQ(e.paths.size(), 2u);
  EXPECT_EQ(e.paths[0].points, kDirect.points);
  EXPECT_EQ(e.paths[1].points, kBelow.points);
}

TEST(Verify, AcceptsEnumeratedAnswersOnRandomMaps) {
  size_t answers = 0;
  for (unsigned seed = 1; seed <= 25; ++seed) {
    const int side = 7 + int(seed % 5);
    const Grid grid = test::random_grid(side, side, 0.2, seed);
    const Regions regions(grid);
    for (int k = 0; k < 4; ++k) {
      const Cell s{int((seed * 3 + k * 5) % side), int((seed + k * 7) % side)};
      const Cell g{int((seed * 11 + k) % side), int((seed * 5 + k * 3 + 1) % side)};
      if (grid.blocked(s) || grid.blocked(g) || regions.label(s) != regions.label(g)) continue;
      const test::Enumeration e = test::enumerate_taut_paths(grid, s, g, 5000);
      if (!e.complete) continue;
      const VerifyReport r = verify_answer(grid, s, g, e.paths);
      EXPECT_TRUE(r.ok()) << "seed " << seed << "\n" << all(r);
      ++answers;
    }
  }
  EXPECT_GT(answers, 30u);
}

TEST(Verify, StartOutsideTheMap) {
  const VerifyReport r = verify_answer(small_map(), {5, 0}, kG, {kDirect});
  ASSERT_EQ(r.problems.size(), 1u) << all(r);
  EXPECT_EQ(r.problems[0], "start (5,0) is outside the 5x4 map");
}

TEST(Verify, GoalOnABlockedCell) {
  const VerifyReport r = verify_answer(small_map(), kS, {2, 1}, {});
  ASSERT_EQ(r.problems.size(), 1u) << all(r);
  EXPECT_EQ(r.problems[0], "goal (2,1) is a blocked cell");
}

TEST(Verify, WrongFirstPoint) {
  const VerifyReport r = verify_answer(small_map(), kS, kG, {make_path({{3, 1}, {9, 1}})});
  ASSERT_EQ(r.problems.size(), 1u) << all(r);
  EXPECT_EQ(r.problems[0], "path 0: starts at (1.5,0.5), not at the start centre (0.5,0.5)");
}

TEST(Verify, WrongLastPoint) {
  const VerifyReport r = verify_answer(small_map(), kS, kG, {make_path({{1, 1}, {7, 1}})});
  ASSERT_EQ(r.problems.size(), 1u) << all(r);
  EXPECT_EQ(r.problems[0], "path 0: ends at (3.5,0.5), not at the goal centre (4.5,0.5)");
}

TEST(Verify, TooFewPoints) {
  const VerifyReport r = verify_answer(small_map(), kS, kG, {make_path({{1, 1}})});
  ASSERT_EQ(r.problems.size(), 1u) << all(r);
  EXPECT_EQ(r.problems[0], "path 0: has 1 point(s), at least 2 are needed");
}

TEST(Verify, PointOutsideTheMap) {
  const VerifyReport r = verify_answer(small_map(), kS, kG, {make_path({{1, 1}, {0, -2}, {9, 1}})});
  ASSERT_EQ(r.problems.size(), 1u) << all(r);
  EXPECT_EQ(r.problems[0], "path 0: point 1 (0,-1) is outside the map");
}

TEST(Verify, SegmentThroughABlockedCell) {
  const VerifyReport r = verify_answer(small_map(), {0, 1}, {4, 1}, {make_path({{1, 3}, {9, 3}})});
  ASSERT_EQ(r.problems.size(), 1u) << all(r);
  EXPECT_EQ(r.problems[0],
            "path 0: segment 0 (0.5,1.5)-(4.5,1.5) crosses a blocked cell or a pinch vertex");
}

TEST(Verify, SegmentThroughAPinchVertex) {
  // Cells (1,1) and (2,2) meet at vertex (2,2); the anti-diagonal passes only that vertex.
  const Grid g = test::grid_from_rows({"....", ".@..", "..@.", "...."});
  const VerifyReport r = verify_answer(g, {0, 3}, {3, 0}, {make_path({{1, 7}, {7, 1}})});
  ASSERT_EQ(r.problems.size(), 1u) << all(r);
  EXPECT_EQ(r.problems[0],
            "path 0: segment 0 (0.5,3.5)-(3.5,0.5) crosses a blocked cell or a pinch vertex");
}

TEST(Verify, BendAtAPointThatIsNotAConvexCorner) {
  const VerifyReport r = verify_answer(small_map(), kS, kG, {make_path({{1, 1}, {5, 1}, {9, 1}})});
  ASSERT_EQ(r.problems.size(), 1u) << all(r);
  EXPECT_EQ(r.problems[0], "path 0: point 1 (2.5,0.5) is not a convex corner");
}

TEST(Verify, TurnThatIsNotTaut) {
  // At corner (2,2) (blocked cell up-right) the path comes from up-left and turns back up.
  const VerifyReport r =
      verify_answer(small_map(), kS, {1, 0}, {make_path({{1, 1}, {4, 4}, {3, 1}})});
  ASSERT_EQ(r.problems.size(), 1u) << all(r);
  EXPECT_EQ(r.problems[0],
            "path 0: point 1 (2,2): the turn is not taut (the corner's blocked cell is not inside "
            "it)");
}

TEST(Verify, SegmentNotTangentAtACorner) {
  // Arriving at corner (2,2) from the left-below side: continued, the segment would enter the
  // corner's blocked cell.
  const VerifyReport r =
      verify_answer(small_map(), {0, 2}, {4, 3}, {make_path({{1, 5}, {4, 4}, {9, 7}})});
  EXPECT_TRUE(mentions(r, "path 0: point 1 (2,2): segment 0 is not tangent to the corner"))
      << all(r);
}

TEST(Verify, RepeatedPoint) {
  const VerifyReport r =
      verify_answer(small_map(), kS, kG, {make_path({{1, 1}, {4, 4}, {6, 4}, {4, 4}, {9, 1}})});
  EXPECT_TRUE(mentions(r, "path 0: point 3 (2,2) repeats point 1")) << all(r);
}

TEST(Verify, NonAdjacentSegmentsTouch) {
  const VerifyReport r =
      verify_answer(small_map(), {0, 2}, {1, 3}, {make_path({{1, 5}, {8, 8}, {8, 4}, {3, 7}})});
  EXPECT_TRUE(mentions(r, "path 0: segments 0 (0.5,2.5)-(4,4) and 2 (4,2)-(1.5,3.5) touch"))
      << all(r);
}

TEST(Verify, WrongStoredLength) {
  Path p = kBelow;
  p.length += 1e-6;
  const VerifyReport r = verify_answer(small_map(), kS, kG, {kDirect, p});
  ASSERT_EQ(r.problems.size(), 1u) << all(r);
  EXPECT_TRUE(mentions(r, "path 1: stored length ")) << all(r);
  // Rounding noise well below the tolerance passes.
  p = kBelow;
  p.length *= 1 + 1e-12;
  EXPECT_TRUE(verify_answer(small_map(), kS, kG, {kDirect, p}).ok());
}

TEST(Verify, PathsOutOfOrder) {
  const VerifyReport r = verify_answer(small_map(), kS, kG, {kBelow, kDirect});
  ASSERT_EQ(r.problems.size(), 1u) << all(r);
  EXPECT_TRUE(mentions(r, "path 1 (length 4) is shorter than path 0")) << all(r);
}

TEST(Verify, TwoPathsInTheSameClass) {
  const VerifyReport r = verify_answer(small_map(), kS, kG, {kDirect, kDirect, kBelow});
  ASSERT_EQ(r.problems.size(), 1u) << all(r);
  EXPECT_EQ(r.problems[0], "path 1 is in the same homotopy class as path 0");
}

TEST(Verify, StartEqualsGoal) {
  const Path stay = make_path({{1, 1}, {1, 1}});
  EXPECT_TRUE(verify_answer(small_map(), kS, kS, {stay}).ok());
  const VerifyReport r =
      verify_answer(small_map(), kS, kS, {make_path({{1, 1}, {4, 4}, {6, 4}, {1, 1}})});
  ASSERT_EQ(r.problems.size(), 1u) << all(r);
  EXPECT_EQ(r.problems[0],
            "path 0: start equals goal: the only legal path is the two points [(0.5,0.5), "
            "(0.5,0.5)]");
  EXPECT_FALSE(verify_answer(small_map(), kS, kS, {stay, stay}).ok());
  // The two-point path is no answer when start and goal differ.
  EXPECT_FALSE(verify_answer(small_map(), kS, kG, {stay}).ok());
}

// A zigzag over two corners has a defect for nearly every pair of its segments: the report
// lists the first few per path, and stops checking paths once it is long, so that a broken
// answer of a few kilobytes cannot make a report of gigabytes (found by feeding taut check one).
TEST(Verify, ReportOfABrokenAnswerIsBounded) {
  std::vector<Point> zigzag = {{1, 1}};
  for (int i = 0; i < 2000; ++i) {
    zigzag.push_back({4, 4});
    zigzag.push_back({6, 4});
  }
  zigzag.push_back({9, 1});
  const VerifyReport one = verify_answer(small_map(), kS, kG, {make_path(zigzag)});
  ASSERT_EQ(one.problems.size(), kMaxProblemsPerPath + 1) << all(one);
  EXPECT_EQ(one.problems.back(), "path 0: further problems of this path are not listed");
  const VerifyReport many =
      verify_answer(small_map(), kS, kG, std::vector<Path>(100, make_path(zigzag)));
  EXPECT_LE(many.problems.size(), kMaxProblems + kMaxProblemsPerPath + 2);
  EXPECT_EQ(many.problems.back(), "further paths (10 to 99) are not checked");
}

// The bucketed touch test finds exactly the pairs of the all-pairs test, in order, on random
// polylines dense enough for many touches (collinear overlaps, shared points, crossings).
TEST(Verify, TouchingPairsEqualTheAllPairsTest) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int side = 2 + int(rng() % 60), n = 65 + int(rng() % 200);
    std::vector<Point> p;
    for (int i = 0; i < n; ++i) p.push_back({int64_t(rng() % side), int64_t(rng() % side)});
    std::vector<std::pair<size_t, size_t>> all_pairs;
    for (size_t i = 0; i + 1 < p.size(); ++i)
      for (size_t j = i + 2; j + 1 < p.size(); ++j)
        if (segments_touch(p[i], p[i + 1], p[j], p[j + 1])) all_pairs.push_back({i, j});
    ASSERT_EQ(touching_segment_pairs(p, SIZE_MAX), all_pairs) << "trial " << trial;
    all_pairs.resize(std::min<size_t>(all_pairs.size(), 20));
    ASSERT_EQ(touching_segment_pairs(p, 20), all_pairs) << "trial " << trial;
  }
  // Long sparse segments with a single touch far from the others.
  std::vector<Point> p = {{0, 0}};
  for (int64_t i = 1; i <= 200; ++i) p.push_back({i * 100, (i % 2) * 4000});
  p.push_back({150, 2000});  // meets segment 0..1 at (100, 4000)? no: ends inside segment 1
  std::vector<std::pair<size_t, size_t>> all_pairs;
  for (size_t i = 0; i + 1 < p.size(); ++i)
    for (size_t j = i + 2; j + 1 < p.size(); ++j)
      if (segments_touch(p[i], p[i + 1], p[j], p[j + 1])) all_pairs.push_back({i, j});
  EXPECT_EQ(touching_segment_pairs(p, SIZE_MAX), all_pairs);
}

// A serpentine maze: n walls one cell thick, their gaps alternately at the right and the left
// end; the shortest path wraps around every wall's end, two bends each. Checking it used to take
// quadratic time in its segments (28 s for 100,000 bends).
TEST(Verify, LongMazePathIsCheckedFast) {
  const int w = 8, n = 16000, h = 2 * n + 1;
  std::vector<std::string> rows(size_t(h), std::string(size_t(w), '.'));
  for (int k = 0; k < n; ++k) {
    std::string& row = rows[size_t(2 * k + 1)];
    for (int x = 0; x < w; ++x) row[size_t(x)] = (k % 2 == 0 ? x < w - 1 : x > 0) ? '@' : '.';
  }
  const Grid grid = test::grid_from_rows(rows);
  std::vector<Point> pts = {centre_point({0, 0})};
  for (int k = 0; k < n; ++k) {
    const int x = k % 2 == 0 ? w - 1 : 1;  // the wall's free end, as a vertex column
    pts.push_back(vertex_point(x, 2 * k + 1));
    pts.push_back(vertex_point(x, 2 * k + 2));
  }
  const Cell goal{n % 2 == 0 ? w - 1 : 0, h - 1};
  pts.push_back(centre_point(goal));
  const auto t0 = std::chrono::steady_clock::now();
  const VerifyReport r = verify_answer(grid, {0, 0}, goal, {make_path(pts)});
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(r.ok()) << all(r);
  EXPECT_LT(s, 5.0);  // about 0.01 s in a Release build; generous for the sanitizers
  // One more bend that touches an earlier segment is found.
  std::vector<Point> bad = pts;
  bad.insert(bad.end() - 1, pts[5]);
  EXPECT_FALSE(verify_answer(grid, {0, 0}, goal, {make_path(bad)}).ok());
}

}  // namespace
}  // namespace taut
