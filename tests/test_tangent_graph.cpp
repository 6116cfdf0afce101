// test_tangent_graph.cpp: node and edge counts on hand-made maps, the fast builder against the
// all-pairs reference, the paper's node counts, and the taut-successor ranges.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "reference.hpp"
#include "taut/io/movingai.hpp"
#include "taut/tangent_graph.hpp"

namespace taut {
namespace {

Grid load(const std::string& name) {
  return io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/" + name + ".map");
}

void expect_same_graph(const TangentGraph& fast, const TangentGraph& ref, const std::string& what) {
  ASSERT_EQ(fast.node_count(), ref.node_count()) << what;
  const auto fe = test::edge_list(fast), re = test::edge_list(ref);
  if (fe != re) {
    std::vector<std::pair<NodeId, NodeId>> missing, extra;
    std::set_difference(re.begin(), re.end(), fe.begin(), fe.end(), std::back_inserter(missing));
    std::set_difference(fe.begin(), fe.end(), re.begin(), re.end(), std::back_inserter(extra));
    auto show = [&](const std::vector<std::pair<NodeId, NodeId>>& v) {
      std::string s;
      for (size_t i = 0; i < std::min<size_t>(v.size(), 5); ++i) {
        const Node &a = fast.node(v[i].first), &b = fast.node(v[i].second);
        s += " (" + std::to_string(a.vx) + "," + std::to_string(a.vy) + ")-(" +
             std::to_string(b.vx) + "," + std::to_string(b.vy) + ")";
      }
      return s;
    };
    FAIL() << what << ": " << missing.size() << " edges missing:" << show(missing) << "; "
           << extra.size() << " extra:" << show(extra);
  }
}

struct Counts {
  size_t nodes, edges;
};
Counts counts(const std::vector<std::string>& rows) {
  const TangentGraph g = TangentGraph::build(test::grid_from_rows(rows));
  const TangentGraph r = test::build_reference(test::grid_from_rows(rows));
  expect_same_graph(g, r, "hand-made map");
  return {g.node_count(), g.edge_count()};
}

// Hand-worked counts. Vertex (X, Y) is the corner between cells (X-1..X, Y-1..Y).
TEST(TangentGraphHandMade, SingleBlockedCell) {
  // The four corners of the cell; the four sides are edges, the diagonals cross the cell.
  const Counts c = counts({"...", ".@.", "..."});
  EXPECT_EQ(c.nodes, 4u);
  EXPECT_EQ(c.edges, 4u);
}

TEST(TangentGraphHandMade, EmptyAndFullAndTiny) {
  EXPECT_EQ(counts({"....", "....", "...."}).nodes, 0u);
  EXPECT_EQ(counts({"@@@", "@@@"}).nodes, 0u);
  EXPECT_EQ(counts({"."}).nodes, 0u);
  EXPECT_EQ(counts({"@"}).nodes, 0u);
}

TEST(TangentGraphHandMade, ObstacleTouchingBorder) {
  // A blocked cell on the border: only its two inner corners are convex, joined by its side.
  const Counts c = counts({".@.", "...", "..."});
  EXPECT_EQ(c.nodes, 2u);
  EXPECT_EQ(c.edges, 1u);
}

TEST(TangentGraphHandMade, OneCellCorridor) {
  // Walls above and below a corridor of one cell: no vertex has exactly one blocked cell.
  const Counts c = counts({"@@@@", "....", "@@@@"});
  EXPECT_EQ(c.nodes, 0u);
  EXPECT_EQ(c.edges, 0u);
}

TEST(TangentGraphHandMade, PinchPair) {
  // Cells (1,1) and (2,2) touch at the pinch vertex (2,2), which is no node. Six corners remain:
  // A(1,1) B(2,1) C(1,2) of the first cell, D(3,2) E(2,3) F(3,3) of the second. Six edges:
  // - the outer sides A-B, A-C, D-F, E-F;
  // - B(2,1)-D(3,2), the diagonal of the free cell (2,1), tangent at both ends (direction
  //   (+1,+1); the blocked cell of B and that of D both lie towards (-1,+1)), and likewise
  //   C(1,2)-E(2,3) through the free cell (1,2).
  // No other pair: B(2,1)-E(2,3) runs along x=2 between the two blocked cells' sides through the
  // pinch vertex, and C(1,2)-D(3,2) along y=2 the same way; A-F, B-C and E-D cross a blocked
  // cell; A-D, A-E, C-F and B-F are not tangent.
  const Counts c = counts({"....", ".@..", "..@.", "...."});
  EXPECT_EQ(c.nodes, 6u);
  EXPECT_EQ(c.edges, 6u);
}

TEST(TangentGraphHandMade, CollinearCorners) {
  // Two single cells on one row: their top corners (1,1) (2,1) (4,1) (5,1) lie on one line; all
  // six pairs among them are legal axis edges. The same below: 6 more. Verticals: 2 per cell.
  // Between the facing sides, (2,1)-(4,2) and (2,2)-(4,1) cross free cells (2,1), (3,1) and are
  // tangent at both ends; every other diagonal fails tangency at one end.
  const Counts c = counts({".......", ".@..@..", "......."});
  EXPECT_EQ(c.nodes, 8u);
  EXPECT_EQ(c.edges, 6u + 6u + 4u + 2u);
}

TEST(TangentGraph, MatchesReferenceOnRandomMaps) {
  for (unsigned seed = 0; seed < 300; ++seed) {
    const int w = 1 + int(seed * 7 % 23), h = 1 + int(seed * 13 % 19);
    const double density = 0.05 + 0.05 * (seed % 9);
    const Grid grid = test::random_grid(w, h, density, seed);
    expect_same_graph(TangentGraph::build(grid), test::build_reference(grid),
                      "random map seed " + std::to_string(seed));
    if (HasFatalFailure()) return;
  }
}

TEST(TangentGraph, ThreadCountDoesNotChangeTheGraph) {
  const Grid grid = load("random-64-64-20");
  const TangentGraph one = TangentGraph::build(grid, {1});
  const TangentGraph two = TangentGraph::build(grid, {2});
  EXPECT_EQ(std::vector<NodeId>(one.targets().begin(), one.targets().end()),
            std::vector<NodeId>(two.targets().begin(), two.targets().end()));
}

class BundledMap : public ::testing::TestWithParam<std::string> {};

TEST_P(BundledMap, FastEqualsReference) {
  const Grid grid = load(GetParam());
  expect_same_graph(TangentGraph::build(grid), test::build_reference(grid), GetParam());
}

INSTANTIATE_TEST_SUITE_P(Maps, BundledMap,
                         ::testing::Values("Berlin_1_256", "Boston_2_256", "Milan_2_256",
                                           "Moscow_2_256", "Sydney_1_256", "Denver_2_512",
                                           "London_2_512", "Paris_0_512", "London_0_256",
                                           "empty-48-48", "maze-128-128-2", "random-64-64-20",
                                           "room-64-64-8"));

// The build's arrays exactly as the reference assembly (from_adjacency: its own sort, every
// successor range by taut_range's binary searches, every reverse by derive_reverse's search)
// makes them: the build's faster steps (the one-sweep successor ranges, the reverses kept from
// the scan) change no byte of the graph, and neither does the thread count.
void expect_identical_arrays(const TangentGraph& a, const TangentGraph& b,
                             const std::string& what) {
  ASSERT_TRUE(std::ranges::equal(a.nodes(), b.nodes())) << what;
  ASSERT_TRUE(std::ranges::equal(a.offsets(), b.offsets())) << what;
  ASSERT_TRUE(std::ranges::equal(a.targets(), b.targets())) << what;
  ASSERT_TRUE(std::ranges::equal(a.successor_ranges(), b.successor_ranges())) << what;
  ASSERT_TRUE(std::ranges::equal(a.reverses(), b.reverses())) << what;
  for (EdgeId e = 0; e < a.targets().size(); ++e) ASSERT_EQ(a.length(e), b.length(e)) << what;
}

TEST(TangentGraph, BuildEqualsTheReferenceAssemblyArrayByArray) {
  std::vector<std::pair<std::string, Grid>> maps;
  for (const char* name : {"Berlin_1_256", "Denver_2_512", "Paris_0_512", "maze-128-128-2",
                           "random-64-64-20", "room-64-64-8", "empty-48-48"})
    maps.emplace_back(name, load(name));
  for (unsigned seed = 0; seed < 60; ++seed)
    maps.emplace_back("random seed " + std::to_string(seed),
                      test::random_grid(2 + int(seed * 7 % 31), 2 + int(seed * 13 % 29),
                                        0.05 + 0.05 * (seed % 9), seed));
  for (const auto& [what, grid] : maps) {
    const TangentGraph built = TangentGraph::build(grid, {1});
    const TangentGraph ref = test::build_reference(grid);
    expect_identical_arrays(built, ref, what);
    expect_identical_arrays(TangentGraph::build(grid, {2}), ref, what + ", 2 threads");
    if (HasFatalFailure()) return;
  }
}

TEST(TangentGraph, PaperTableOneNodeCounts) {
  const std::map<std::string, size_t> expected{
      {"Berlin_1_256", 1631}, {"Boston_2_256", 1190}, {"Milan_2_256", 2054}, {"Moscow_2_256", 2332},
      {"Sydney_1_256", 673},  {"Denver_2_512", 448},  {"London_2_512", 7919}};
  for (const auto& [name, n] : expected) EXPECT_EQ(convex_corners(load(name)).size(), n) << name;
}

TEST(TangentGraph, SuccessorRangesAreExactlyTheTautTurns) {
  for (const char* name : {"Berlin_1_256", "random-64-64-20", "room-64-64-8"}) {
    const TangentGraph g = TangentGraph::build(load(name));
    for (NodeId u = 0; u < g.node_count(); ++u)
      for (EdgeId e = g.first_edge(u); e < g.end_edge(u); ++e) {
        const NodeId v = g.target(e);
        for (EdgeId f = g.first_edge(v); f < g.end_edge(v); ++f) {
          const bool in_range = f >= g.succ_begin(e) && f < g.succ_end(e);
          const bool taut = taut_turn(g.node(u).point(), g.node(v).point(),
                                      g.node(g.target(f)).point(), g.node(v).quadrant);
          ASSERT_EQ(in_range, taut) << name;
        }
      }
  }
}

// reverse(e) is the same edge the other way, from every way a graph is made; the backward search
// of best-first relies on it and on the symmetry of taut turns.
TEST(TangentGraph, ReverseEdgesAndSymmetricTurns) {
  for (const char* name : {"Berlin_1_256", "random-64-64-20", "room-64-64-8"}) {
    const Grid grid = load(name);
    const TangentGraph built = TangentGraph::build(grid);
    const TangentGraph ref = test::build_reference(grid);
    const TangentGraph parts = TangentGraph::from_parts(
        grid, std::vector<Node>(built.nodes().begin(), built.nodes().end()),
        std::vector<EdgeId>(built.offsets().begin(), built.offsets().end()),
        std::vector<NodeId>(built.targets().begin(), built.targets().end()),
        std::vector<EdgeId>(built.successor_ranges().begin(), built.successor_ranges().end()));
    for (const TangentGraph* g : {&built, &ref, &parts})
      for (NodeId u = 0; u < g->node_count(); ++u)
        for (EdgeId e = g->first_edge(u); e < g->end_edge(u); ++e) {
          const EdgeId r = g->reverse(e);
          const NodeId v = g->target(e);
          ASSERT_TRUE(r >= g->first_edge(v) && r < g->end_edge(v)) << name;
          ASSERT_EQ(g->target(r), u) << name;
          ASSERT_EQ(g->reverse(r), e) << name;
          // u -> v -> w taut exactly when w -> v -> u is.
          for (EdgeId f = g->succ_begin(e); f < g->succ_end(e); ++f) {
            const EdgeId back = g->reverse(f);
            ASSERT_TRUE(r >= g->succ_begin(back) && r < g->succ_end(back)) << name;
          }
        }
  }
}

TEST(TangentGraph, FromPartsRejectsAnEdgeWithoutItsReverse) {
  // A loaded graph whose lists are consistent in every size and index but not symmetric.
  const Grid grid = load("room-64-64-8");
  const TangentGraph g = TangentGraph::build(grid);
  std::vector<Node> nodes(g.nodes().begin(), g.nodes().end());
  std::vector<EdgeId> offsets(g.offsets().begin(), g.offsets().end());
  std::vector<NodeId> targets(g.targets().begin(), g.targets().end());
  std::vector<EdgeId> succ(g.successor_ranges().begin(), g.successor_ranges().end());
  // Point node 0's first edge at another neighbour of its target: the degrees still agree but
  // the neighbour sets no longer do.
  ASSERT_GT(g.end_edge(0), g.first_edge(0));
  NodeId other = 0;
  for (NodeId v = 1; v < g.node_count() && other == 0; ++v)
    if (std::find(targets.begin() + offsets[0], targets.begin() + offsets[1], v) ==
        targets.begin() + offsets[1])
      other = v;
  ASSERT_NE(other, 0u);
  targets[offsets[0]] = other;
  for (EdgeId e = 0; e < succ.size() / 2; ++e) succ[2 * e] = succ[2 * e + 1] = offsets[targets[e]];
  try {
    (void)TangentGraph::from_parts(grid, nodes, offsets, targets, succ);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("reverse"), std::string::npos) << e.what();
  }
}

// A map of diagonal pinch pairs every 4 cells: few corners, and almost every pair of them an edge.
Grid pinch_map(int w) {
  std::vector<std::string> rows(size_t(w), std::string(size_t(w), '.'));
  for (int y = 0; y + 1 < w; y += 4)
    for (int x = 0; x + 1 < w; x += 4)
      rows[size_t(y)][size_t(x)] = rows[size_t(y + 1)][size_t(x + 1)] = '@';
  return test::grid_from_rows(rows);
}

TEST(TangentGraph, MemoryBudgetIsEnforcedBeforeTheEdgesAreAllocated) {
  const Grid big = pinch_map(128);  // 6017 nodes, 572293 edges, 31 MB
  try {
    (void)TangentGraph::build(big, {2, 4u << 20});
    FAIL() << "a graph of about 31 MB passed a budget of 4 MB";
  } catch (const GraphTooLarge& e) {
    EXPECT_FALSE(e.lower_bound);  // the sampled estimate
    EXPECT_EQ(e.nodes, 6017u);
    EXPECT_NEAR(double(e.directed_edges), 2 * 572293.0, 0.05 * 2 * 572293);
  }
  const Grid small = pinch_map(64);  // 1473 nodes (too few to sample): the scan stops
  try {
    (void)TangentGraph::build(small, {1, 1u << 20});
    FAIL();
  } catch (const GraphTooLarge& e) {
    EXPECT_TRUE(e.lower_bound);
    EXPECT_GT(e.bytes(), uint64_t{1} << 20);
  }
  // Within the budget the graph is the same as without one.
  const TangentGraph free = TangentGraph::build(small, {1});
  const TangentGraph capped = TangentGraph::build(small, {2, graph_bytes(1473, 2 * 68037)});
  EXPECT_TRUE(std::ranges::equal(free.targets(), capped.targets()));
  EXPECT_TRUE(std::ranges::equal(free.successor_ranges(), capped.successor_ranges()));
}

}  // namespace
}  // namespace taut
