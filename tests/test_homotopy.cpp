// test_homotopy.cpp: exact crossing words on hand-made maps, obstacle components and their rays,
// and distinct words for all enumerated taut paths of random maps.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "enumerate.hpp"
#include "reference.hpp"
#include "taut/homotopy.hpp"

namespace taut {
namespace {

using Word = HomotopyWords::Word;

// Shorthand: polylines in doubled coordinates.
Word word_of(const HomotopyWords& h, std::vector<Point> pts) {
  return h.word(pts);
}

// One obstacle cell (2,2) in a 5x5 map: doubled square [4,6]^2, ray from (5,5) upwards.
const std::vector<std::string> kOne = {".....", ".....", "..@..", ".....", "....."};

TEST(Homotopy, OneObstacleAboveAndBelowDiffer) {
  const HomotopyWords h(test::grid_from_rows(kOne));
  ASSERT_EQ(h.obstacle_count(), 1u);
  EXPECT_EQ(h.representative(0), (Point{5, 5}));
  const Point s{1, 5}, g{9, 5};
  const Word above = word_of(h, {s, {4, 4}, {6, 4}, g});
  const Word below = word_of(h, {s, {4, 6}, {6, 6}, g});
  EXPECT_EQ(above, (Word{1}));  // eastwards on the row-0 side: +1
  EXPECT_EQ(below, (Word{}));
  EXPECT_FALSE(HomotopyWords::same_class(above, below));
  // The reverse path reads the inverse word.
  EXPECT_EQ(word_of(h, {g, {6, 4}, {4, 4}, s}), (Word{-1}));
}

TEST(Homotopy, GoingAroundAndBackReducesToTheDirectWord) {
  const HomotopyWords h(test::grid_from_rows(kOne));
  const Point s{1, 5}, g{9, 5};
  const Word direct_below = word_of(h, {s, {4, 6}, {6, 6}, g});
  // Over the obstacle to (7,3), back to (3,3), then below: +1 -1 cancels.
  const Word detour = word_of(h, {s, {7, 3}, {3, 3}, {3, 7}, g});
  EXPECT_EQ(detour, direct_below);
  // Above, once round the obstacle and above again: two windings, +1 +1.
  const Word above = word_of(h, {s, {4, 4}, {6, 4}, g});
  const Word loop = word_of(h, {s, {7, 3}, {7, 7}, {3, 7}, {3, 3}, {8, 3}, g});
  EXPECT_EQ(loop, (Word{1, 1}));
  EXPECT_EQ(word_of(h, {s, {7, 3}, {3, 3}, {8, 2}, g}), above);
}

TEST(Homotopy, LoopsCountWindings) {
  const HomotopyWords h(test::grid_from_rows(kOne));
  const std::vector<Point> ring = {{1, 1}, {9, 1}, {9, 9}, {1, 9}, {1, 1}};
  EXPECT_EQ(h.word(ring), (Word{1}));
  std::vector<Point> twice = ring;
  twice.insert(twice.end(), ring.begin() + 1, ring.end());
  EXPECT_EQ(h.word(twice), (Word{1, 1}));
  const std::vector<Point> back(ring.rbegin(), ring.rend());
  EXPECT_EQ(h.word(back), (Word{-1}));
  // A loop that does not enclose the obstacle.
  EXPECT_EQ(h.word(std::vector<Point>{{1, 1}, {3, 1}, {3, 9}, {1, 9}, {1, 1}}), (Word{}));
}

TEST(Homotopy, TwoObstaclesGiveFourClassesAndOrderedLetters) {
  // Cells (2,2) and (6,2): rays from (5,5) and (13,5).
  const HomotopyWords h(
      test::grid_from_rows({".........", ".........", "..@...@..", ".........", "........."}));
  ASSERT_EQ(h.obstacle_count(), 2u);
  const Point s{1, 5}, g{17, 5};
  const Point a_up{4, 4}, a_up2{6, 4}, a_dn{4, 6}, a_dn2{6, 6};
  const Point b_up{12, 4}, b_up2{14, 4}, b_dn{12, 6}, b_dn2{14, 6};
  std::set<Word> words;
  EXPECT_EQ(word_of(h, {s, a_up, a_up2, b_up, b_up2, g}), (Word{1, 2}));
  EXPECT_EQ(word_of(h, {s, a_up, a_up2, b_dn, b_dn2, g}), (Word{1}));
  EXPECT_EQ(word_of(h, {s, a_dn, a_dn2, b_up, b_up2, g}), (Word{2}));
  EXPECT_EQ(word_of(h, {s, a_dn, a_dn2, b_dn, b_dn2, g}), (Word{}));
  // One long segment crosses both rays in order along it.
  EXPECT_EQ(word_of(h, {{1, 1}, {17, 1}}), (Word{1, 2}));
  EXPECT_EQ(word_of(h, {{17, 1}, {1, 1}}), (Word{-2, -1}));
  // A steep segment crossing one ray, right to left.
  EXPECT_EQ(word_of(h, {{6, 0}, {4, 4}}), (Word{-1}));
}

TEST(Homotopy, RayThroughAnotherObstacle) {
  // Cell (2,1) (rep (5,3)) lies on the ray of cell (2,3) (rep (5,7)).
  const HomotopyWords h(test::grid_from_rows({".....", "..@..", ".....", "..@..", "....."}));
  ASSERT_EQ(h.obstacle_count(), 2u);
  EXPECT_EQ(h.representative(0), (Point{5, 3}));
  EXPECT_EQ(h.representative(1), (Point{5, 7}));
  // Around the upper obstacle only: +1 +2 on top, -2 below it.
  EXPECT_EQ(h.word(std::vector<Point>{{3, 1}, {8, 1}, {8, 5}, {3, 5}, {3, 1}}), (Word{1}));
  // Around the lower one only.
  EXPECT_EQ(h.word(std::vector<Point>{{3, 5}, {8, 5}, {8, 9}, {3, 9}, {3, 5}}), (Word{2}));
  // Around both.
  EXPECT_EQ(h.word(std::vector<Point>{{3, 1}, {8, 1}, {8, 9}, {3, 9}, {3, 1}}), (Word{1, 2}));
  // Between them, left to right: passes above the lower one only.
  EXPECT_EQ(h.word(std::vector<Point>{{1, 5}, {9, 5}}), (Word{2}));
}

TEST(Homotopy, ObstacleTouchingTheBorderGetsNoRay) {
  EXPECT_EQ(HomotopyWords(test::grid_from_rows({"..@..", "..@..", "....."})).obstacle_count(), 0u);
  EXPECT_EQ(HomotopyWords(test::grid_from_rows({".....", "@....", "....."})).obstacle_count(), 0u);
  EXPECT_EQ(HomotopyWords(test::grid_from_rows({".....", "....@", "....."})).obstacle_count(), 0u);
  EXPECT_EQ(HomotopyWords(test::grid_from_rows({".....", ".....", "...@."})).obstacle_count(), 0u);
  // Diagonally linked to a border cell: still part of the border.
  EXPECT_EQ(HomotopyWords(test::grid_from_rows({"@....", ".@...", "....."})).obstacle_count(), 0u);
  // One free cell away from the border: an obstacle.
  EXPECT_EQ(HomotopyWords(test::grid_from_rows({".....", ".@...", "....."})).obstacle_count(), 1u);
  EXPECT_EQ(HomotopyWords(test::grid_from_rows({"@@@", "@@@"})).obstacle_count(), 0u);
  EXPECT_EQ(HomotopyWords(test::grid_from_rows({"."})).obstacle_count(), 0u);
}

TEST(Homotopy, RingWithAHoleIsOneObstacle) {
  const std::vector<std::string> rows = {".......", ".@@@@@.", ".@...@.",
                                         ".@...@.", ".@@@@@.", "......."};
  const HomotopyWords h(test::grid_from_rows(rows));
  ASSERT_EQ(h.obstacle_count(), 1u);
  EXPECT_EQ(h.representative(0), (Point{3, 3}));
  // Outside: above and below differ.
  EXPECT_EQ(h.word(std::vector<Point>{{1, 7}, {2, 2}, {12, 2}, {13, 7}}), (Word{1}));
  EXPECT_EQ(h.word(std::vector<Point>{{1, 7}, {2, 10}, {12, 10}, {13, 7}}), (Word{}));
  // Inside the hole nothing is crossed.
  EXPECT_EQ(h.word(std::vector<Point>{{5, 5}, {9, 5}, {9, 7}, {5, 7}, {5, 5}}), (Word{}));
}

TEST(Homotopy, ObstacleInsideARing) {
  // A 7x7 ring with one cell (4,4) in its hole: the inner ray crosses the ring.
  const std::vector<std::string> rows = {".........", ".@@@@@@@.", ".@.....@.",
                                         ".@.....@.", ".@..@..@.", ".@.....@.",
                                         ".@.....@.", ".@@@@@@@.", "........."};
  const HomotopyWords h(test::grid_from_rows(rows));
  ASSERT_EQ(h.obstacle_count(), 2u);
  EXPECT_EQ(h.representative(1), (Point{9, 9}));
  // Inside, from the left of the inner cell to its right, above and below it.
  const Point s{5, 9}, g{13, 9};
  const Word above = h.word(std::vector<Point>{s, {8, 8}, {10, 8}, g});
  const Word below = h.word(std::vector<Point>{s, {8, 10}, {10, 10}, g});
  EXPECT_EQ(above, (Word{2}));
  EXPECT_EQ(below, (Word{}));
}

TEST(Homotopy, PinchConnectedDiagonalCellsAreOneObstacle) {
  const HomotopyWords h(test::grid_from_rows({"......", ".@....", "..@...", "...@..", "......"}));
  ASSERT_EQ(h.obstacle_count(), 1u);
  EXPECT_EQ(h.representative(0), (Point{3, 3}));
  // Two separate diagonal pairs are two obstacles.
  EXPECT_EQ(HomotopyWords(test::grid_from_rows(
                              {".......", ".@.....", "..@....", ".....@.", "....@..", "......."}))
                .obstacle_count(),
            2u);
  // Orthogonal neighbours join too; a free gap splits.
  EXPECT_EQ(HomotopyWords(test::grid_from_rows({"......", ".@@.@.", "......"})).obstacle_count(),
            2u);
}

TEST(Homotopy, WordsStayReducedAcrossSegments) {
  const HomotopyWords h(test::grid_from_rows(kOne));
  Word w;
  h.append_segment(w, {1, 1}, {9, 1});
  EXPECT_EQ(w, (Word{1}));
  h.append_segment(w, {9, 1}, {1, 3});
  EXPECT_EQ(w, (Word{}));
  h.append_segment(w, {1, 3}, {1, 3});  // a point: nothing
  EXPECT_EQ(w, (Word{}));
  h.append_segment(w, {1, 3}, {9, 3});
  h.append_segment(w, {9, 3}, {9, 9});
  EXPECT_EQ(w, (Word{1}));
}

// Many rays in one column: the bucket must order them along the segment.
TEST(Homotopy, StackedObstaclesInOneColumn) {
  std::vector<std::string> rows(11, ".....");
  for (int y = 1; y < 10; y += 2) rows[y] = "..@..";
  const HomotopyWords h(test::grid_from_rows(rows));
  ASSERT_EQ(h.obstacle_count(), 5u);
  // A horizontal segment at the top crosses all five rays, the upper obstacles' first.
  EXPECT_EQ(h.word(std::vector<Point>{{1, 1}, {9, 1}}), (Word{1, 2, 3, 4, 5}));
  // Just above the lowest obstacle: only its ray.
  EXPECT_EQ(h.word(std::vector<Point>{{9, 17}, {1, 17}}), (Word{-5}));
}

// Theory check tying two independent parts together: distinct simple taut paths lie in distinct
// homotopy classes (MODEL.md), so the enumerated paths have pairwise distinct words.
TEST(Homotopy, EnumeratedTautPathsHaveDistinctWords) {
  size_t checked = 0;
  for (unsigned seed = 1; seed <= 30; ++seed) {
    const int side = 7 + int(seed % 4);
    const Grid grid = test::random_grid(side, side, 0.15 + 0.01 * (seed % 10), seed);
    const Regions regions(grid);
    const HomotopyWords h(grid);
    std::vector<Cell> free;
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x)
        if (!grid.blocked(x, y)) free.push_back({x, y});
    if (free.size() < 2) continue;
    for (int k = 0; k < 3; ++k) {
      const Cell s = free[(seed * 7 + k * 13) % free.size()];
      const Cell g = free[(seed * 31 + k * 5 + 3) % free.size()];
      if (regions.label(s) != regions.label(g)) continue;
      const test::Enumeration e = test::enumerate_taut_paths(grid, s, g, 20000);
      if (!e.complete) continue;
      std::map<Word, size_t> seen;
      for (size_t i = 0; i < e.paths.size(); ++i) {
        const auto [it, fresh] = seen.emplace(h.word(e.paths[i].points), i);
        ASSERT_TRUE(fresh) << "seed " << seed << " paths " << it->second << " and " << i
                           << " share a word";
      }
      checked += e.paths.size();
    }
  }
  EXPECT_GT(checked, 500u);
}

// The column buckets against a plain scan of every ray with exact rational crossing points.
HomotopyWords::Word brute_word(const Grid& grid, const HomotopyWords& h,
                               const std::vector<Point>& pts) {
  using i128 = __int128;
  const Point d{1, -(2 * int64_t{grid.height()} + 3)};
  Word w;
  for (size_t k = 1; k < pts.size(); ++k) {
    const Point a = pts[k - 1], b = pts[k];
    std::vector<std::pair<std::pair<i128, i128>, int32_t>> hits;  // (u = num / den, letter)
    for (size_t i = 0; i < h.obstacle_count(); ++i) {
      const Point p = h.representative(i);
      // a + u (b - a) = p + t d, solved by Cramer's rule.
      const Point e = b - a, f = p - a;
      const i128 den = i128(cross(e, d));
      if (den == 0) continue;
      i128 un = i128(cross(f, d)), tn = i128(cross(f, e));
      i128 dd = den;
      if (dd < 0) un = -un, tn = -tn, dd = -dd;
      if (un < 0 || un > dd || tn < 0) continue;
      const int32_t letter = cross(d, a - p) < 0 ? int32_t(i) + 1 : -int32_t(i) - 1;
      hits.push_back({{un, dd}, letter});
    }
    std::sort(hits.begin(), hits.end(), [](const auto& x, const auto& y) {
      return x.first.first * y.first.second < y.first.first * x.first.second;
    });
    for (const auto& hit : hits) {
      if (!w.empty() && w.back() == -hit.second)
        w.pop_back();
      else
        w.push_back(hit.second);
    }
  }
  return w;
}

// A random point of the map: a grid vertex or a cell centre.
Point random_point(std::mt19937& rng, const Grid& g) {
  std::uniform_int_distribution<int> ux(0, 2 * g.width()), uy(0, 2 * g.height());
  for (;;) {
    const Point p{ux(rng), uy(rng)};
    if ((p.x & 1) == (p.y & 1)) return p;
  }
}

bool through_representative(const HomotopyWords& h, const std::vector<Point>& pts) {
  for (size_t i = 0; i < h.obstacle_count(); ++i)
    for (size_t k = 1; k < pts.size(); ++k)
      if (segments_touch(pts[k - 1], pts[k], h.representative(i), h.representative(i))) return true;
  return false;
}

TEST(Homotopy, BucketsAgreeWithAPlainScanOfAllRays) {
  size_t tested = 0, letters = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const int w = 6 + int(seed % 11), hgt = 5 + int(seed * 7 % 13);
    const Grid grid = test::random_grid(w, hgt, 0.1 + 0.02 * (seed % 12), seed);
    const HomotopyWords h(grid);
    std::mt19937 rng(seed);
    for (int n = 0; n < 200; ++n) {
      std::vector<Point> pts;
      const int len = 2 + int(rng() % 6);
      for (int k = 0; k < len; ++k) pts.push_back(random_point(rng, grid));
      if (through_representative(h, pts)) continue;  // the ray's origin: undefined
      const Word w = h.word(pts);
      ASSERT_EQ(w, brute_word(grid, h, pts)) << "seed " << seed << " polyline " << n;
      ++tested;
      letters += w.size();
    }
  }
  EXPECT_GT(tested, 5000u);
  EXPECT_GT(letters, 5000u);
}

// Replacing segment a-b of a path by a-c-b sweeps the triangle abc. With legal sides, an obstacle
// meets the triangle only by lying inside it, representative included. So the word stays the same
// exactly when no representative lies inside.
TEST(Homotopy, TriangleSweepsChangeTheWordExactlyAroundObstacles) {
  size_t same = 0, changed = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const int side = 10 + int(seed % 7);
    const Grid grid = test::random_grid(side, side, 0.08 + 0.01 * (seed % 10), seed);
    const LineOfSight los(grid);
    const HomotopyWords h(grid);
    std::mt19937 rng(seed * 977);
    for (int n = 0; n < 400; ++n) {
      const Point a = random_point(rng, grid), b = random_point(rng, grid),
                  c = random_point(rng, grid);
      if (orient(a, b, c) == 0 || !los.legal(a, b) || !los.legal(b, c) || !los.legal(c, a))
        continue;
      bool inside = false;
      for (size_t i = 0; i < h.obstacle_count(); ++i) {
        const Point p = h.representative(i);
        const int o1 = orient(a, b, p), o2 = orient(b, c, p), o3 = orient(c, a, p);
        inside |= (o1 == o2 && o2 == o3);
      }
      // A prefix and suffix so that the words are not trivially short.
      const Point pre = random_point(rng, grid), post = random_point(rng, grid);
      const std::vector<Point> direct{pre, a, b, post}, swept{pre, a, c, b, post};
      const bool equal = h.word(direct) == h.word(swept);
      ASSERT_EQ(equal, !inside) << "seed " << seed << " triangle " << n;
      ++(equal ? same : changed);
    }
  }
  EXPECT_GT(same, 200u);
  EXPECT_GT(changed, 50u);
}

TEST(Homotopy, SignaturesNameTheClassAroundItsLoop) {
  const HomotopyWords h(test::grid_from_rows(kOne));
  const Point s{1, 7}, g{9, 7};  // cell centres (0,3) and (4,3), below the obstacle
  // Above: the loop (the path, then straight back under the obstacle) crosses its ray once.
  EXPECT_EQ(h.signature(std::vector<Point>{s, {4, 4}, {6, 4}, g}), "+2,2");
  EXPECT_EQ(h.signature(std::vector<Point>{g, {6, 4}, {4, 4}, s}), "-2,2");
  // Below: the loop crosses nothing, the class of the straight segment.
  EXPECT_EQ(h.signature(std::vector<Point>{s, {4, 6}, {6, 6}, g}), "");
  EXPECT_EQ(h.signature(std::vector<Point>{s, g}), "");
  // The start moves across the ray, from cell (1,0) to (3,0), and the path keeps its class (down
  // the obstacle's left side to cell (4,4)): its word gains a letter, its signature stays.
  const Point g2{9, 9};
  const std::vector<Point> before{{3, 1}, {4, 6}, g2};
  const std::vector<Point> moved{{7, 1}, {4, 4}, {4, 6}, g2};
  EXPECT_EQ(h.word(before), (Word{}));
  EXPECT_EQ(h.word(moved), (Word{-1}));
  EXPECT_EQ(h.signature(before), "-2,2");
  EXPECT_EQ(h.signature(moved), "-2,2");
}

TEST(Homotopy, SignaturesOfTwoObstaclesKeepTheirOrder) {
  // Two obstacles; going around both the same way and around each one way differ.
  const HomotopyWords h(test::grid_from_rows({".......", ".@...@.", "......."}));
  ASSERT_EQ(h.obstacle_count(), 2u);
  const Point s{1, 5}, g{13, 5};  // cells (0,2) and (6,2)
  const std::string over_both = h.signature(std::vector<Point>{s, {2, 2}, {12, 2}, g});
  const std::string over_first =
      h.signature(std::vector<Point>{s, {2, 2}, {4, 2}, {4, 4}, {10, 4}, g});
  const std::string over_second = h.signature(std::vector<Point>{s, {10, 4}, {10, 2}, {12, 2}, g});
  EXPECT_EQ(over_both, "+1,1 +5,1");
  EXPECT_EQ(over_first, "+1,1");
  EXPECT_EQ(over_second, "+5,1");
}

}  // namespace
}  // namespace taut
