// test_graph_update.cpp: the incremental graph update against a fresh build after random sequences
// of changes (single cells, blocks, whole obstacles appearing and vanishing, the map border,
// pinches), on random and real maps; hand-made counts; the old graph left as it was; bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <memory>
#include <random>

#include "reference.hpp"
#include "taut/graph_update.hpp"
#include "taut/io/movingai.hpp"
#include "taut/tangent_graph.hpp"

namespace taut {
namespace {

Grid load(const std::string& name) {
  return io::read_movingai_map(std::string(TAUT_DATA_DIR) + "/maps/" + name + ".map");
}

// One random change of the kinds the update must handle; fills blocked and freed.
void random_change(const Grid& g, std::mt19937& rng, std::vector<Cell>& blocked,
                   std::vector<Cell>& freed) {
  blocked.clear();
  freed.clear();
  const int w = g.width(), h = g.height();
  auto pick = [&](int n) { return int(rng() % unsigned(n)); };
  auto toggle = [&](Cell c) {
    if (!g.in_bounds(c)) return;
    (g.blocked(c) ? freed : blocked).push_back(c);
  };
  switch (pick(7)) {
    case 0:  // one cell anywhere
      toggle({pick(w), pick(h)});
      break;
    case 1: {  // a block, set or cleared
      const int bw = 1 + pick(std::min(w, 9)), bh = 1 + pick(std::min(h, 9));
      const int x0 = pick(w - bw + 1), y0 = pick(h - bh + 1);
      const bool block = rng() & 1;
      for (int y = y0; y < y0 + bh; ++y)
        for (int x = x0; x < x0 + bw; ++x)
          if (g.blocked(x, y) != block) (block ? blocked : freed).push_back({x, y});
      break;
    }
    case 2: {  // a whole obstacle vanishes (or a free cell's neighbourhood fills)
      const Cell c{pick(w), pick(h)};
      if (g.blocked(c)) {
        freed = test::obstacle_cells(g, c);
      } else {
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const Cell b{c.x + dx, c.y + dy};
            if (g.in_bounds(b) && !g.blocked(b)) blocked.push_back(b);
          }
      }
      break;
    }
    case 3: {  // at the border
      const int side = pick(4);
      const Cell c = side == 0   ? Cell{pick(w), 0}
                     : side == 1 ? Cell{pick(w), h - 1}
                     : side == 2 ? Cell{0, pick(h)}
                                 : Cell{w - 1, pick(h)};
      toggle(c);
      if (rng() & 1) toggle({c.x + (side >= 2 ? 0 : 1), c.y + (side >= 2 ? 1 : 0)});
      break;
    }
    case 4: {  // a pinch: two diagonal cells blocked, the other two free (or the reverse)
      const int x = pick(std::max(1, w - 1)), y = pick(std::max(1, h - 1));
      const bool main = rng() & 1;
      const Cell a{x, y}, b{x + 1, y + 1}, c{x + 1, y}, d{x, y + 1};
      for (const Cell e : main ? std::vector<Cell>{a, b} : std::vector<Cell>{c, d})
        if (g.in_bounds(e) && !g.blocked(e)) blocked.push_back(e);
      for (const Cell e : main ? std::vector<Cell>{c, d} : std::vector<Cell>{a, b})
        if (g.in_bounds(e) && g.blocked(e)) freed.push_back(e);
      break;
    }
    case 5: {  // several scattered cells at once, blocked and freed
      for (int i = 0, k = 1 + pick(6); i < k; ++i) toggle({pick(w), pick(h)});
      std::sort(blocked.begin(), blocked.end(),
                [](Cell a, Cell b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
      blocked.erase(std::unique(blocked.begin(), blocked.end()), blocked.end());
      std::sort(freed.begin(), freed.end(),
                [](Cell a, Cell b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
      freed.erase(std::unique(freed.begin(), freed.end()), freed.end());
      break;
    }
    default: {  // a thin wall with or without a gap
      const bool vertical = rng() & 1;
      const int len = 2 + pick(std::max(1, (vertical ? h : w) - 1));
      const int x0 = pick(w), y0 = pick(h);
      for (int i = 0; i < len; ++i) {
        const Cell c = vertical ? Cell{x0, y0 + i} : Cell{x0 + i, y0};
        if (g.in_bounds(c) && !g.blocked(c) && i != len / 2) blocked.push_back(c);
      }
      break;
    }
  }
}

void expect_equal(const TangentGraph& updated, const Grid& grid, const std::string& what) {
  const TangentGraph fresh = TangentGraph::build(grid, {1});
  const std::string diff = graph_difference(updated, fresh);
  ASSERT_TRUE(diff.empty()) << what << ": " << diff;
}

TEST(GraphUpdate, SingleCellInAnEmptyMap) {
  const TangentGraph empty = TangentGraph::build(test::grid_from_rows({"...", "...", "..."}));
  EXPECT_EQ(empty.node_count(), 0u);
  const std::vector<Cell> cell{{1, 1}};
  const TangentGraph one = update_graph(empty, cell, {});
  // The cell's four corners, joined by its four sides (the diagonals cross the cell).
  EXPECT_EQ(one.node_count(), 4u);
  EXPECT_EQ(one.edge_count(), 4u);
  expect_equal(one, one.grid(), "one cell blocked");
  const TangentGraph back = update_graph(one, {}, cell);
  EXPECT_EQ(back.node_count(), 0u);
  expect_equal(back, back.grid(), "freed again");
}

TEST(GraphUpdate, HoleInAWallOpensEdgesThroughIt) {
  // A wall with one gap: freeing a second gap cell far from every corner of the wall's ends
  // opens edges between corners on both sides that pass through the new gap.
  const Grid g = test::grid_from_rows({"..........", "..@....@..", "..........", "@@@@@.@@@@",
                                       "..........", "...@...@..", ".........."});
  const TangentGraph before = TangentGraph::build(g);
  UpdateStats stats;
  const std::vector<Cell> hole{{3, 3}};
  const TangentGraph after = update_graph(before, {}, hole, &stats);
  expect_equal(after, after.grid(), "a second gap");
  EXPECT_EQ(stats.changed_cells, 1u);
  EXPECT_GT(stats.cone_scans, 0u);
  EXPECT_GT(after.edge_count(), before.edge_count());
}

TEST(GraphUpdate, FreeingFindsEdgesThroughTheAreaInEveryDirection) {
  // Edges through a freed cell or block: along its row (horizontal), its column (vertical),
  // diagonally through its corners, between corners on the same side of it, from corners beside
  // it and level with it; the area at the border and at pinches. Only the corners that may see
  // the area are scanned toward it (fewer than all).
  const std::vector<std::vector<std::string>> maps = {
      {"..........", ".@......@.", "..........", ".@..@@..@.", "..........", ".@......@.",
       ".........."},
      {"@.........", ".@......@.", "..@....@..", "...@@@@...", "..@....@..", ".@......@.",
       "@........."},
      {"....@.....", "....@.....", "@@@@@@@@@@", "....@.....", "....@....."},
      {"..@..", ".@.@.", "@...@", ".@.@.", "..@.."},
      {"@@@@@@@@", "@......@", "@.@@@@.@", "@......@", "@@@@@@@@"},
  };
  for (size_t m = 0; m < maps.size(); ++m) {
    const Grid g = test::grid_from_rows(maps[m]);
    const TangentGraph before = TangentGraph::build(g);
    // Every blocked cell freed on its own, and every blocked 2 x 2, 3 x 1 and 1 x 3 block.
    for (const auto& [bw, bh] : std::vector<std::pair<int, int>>{{1, 1}, {2, 2}, {3, 1}, {1, 3}})
      for (int y = 0; y + bh <= g.height(); ++y)
        for (int x = 0; x + bw <= g.width(); ++x) {
          std::vector<Cell> freed;
          for (int yy = y; yy < y + bh; ++yy)
            for (int xx = x; xx < x + bw; ++xx)
              if (g.blocked(xx, yy)) freed.push_back({xx, yy});
          if (freed.empty()) continue;
          const TangentGraph after = update_graph(before, {}, freed);
          expect_equal(after, after.grid(),
                       "map " + std::to_string(m) + ", " + std::to_string(bw) + "x" +
                           std::to_string(bh) + " at (" + std::to_string(x) + ", " +
                           std::to_string(y) + ")");
          if (HasFatalFailure()) return;
          // And blocked again: the graph before.
          EXPECT_TRUE(graph_difference(update_graph(after, freed, {}), before).empty());
        }
  }
  // On a larger random map, a freed cell is cone-scanned from a few corners, not from all.
  const TangentGraph big = TangentGraph::build(test::random_grid(80, 60, 0.25, 5));
  for (int y = 20; y < 40; ++y)
    for (int x = 30; x < 50; ++x)
      if (big.grid().blocked(x, y)) {
        UpdateStats stats;
        const std::vector<Cell> one{{x, y}};
        const TangentGraph after = update_graph(big, {}, one, &stats);
        expect_equal(after, after.grid(), "a cell of the random map");
        EXPECT_LT(stats.cone_scans, big.node_count() / 4);
        return;
      }
}

TEST(GraphUpdate, LargeFreedBlocksOnLargerMaps) {
  // Blocks wider than the pieces the freed areas' sides are cut into (8 cells), freed and
  // blocked on random maps of 40 to 72 cells a side, at the border too.
  for (unsigned seed = 1; seed <= 6; ++seed) {
    std::mt19937 rng(seed * 31);
    const int w = 40 + int(rng() % 33), h = 40 + int(rng() % 33);
    TangentGraph g = TangentGraph::build(test::random_grid(w, h, 0.1 + 0.05 * (seed % 4), seed));
    for (int step = 0; step < 8; ++step) {
      const int bw = 1 + int(rng() % 30), bh = 1 + int(rng() % 30);
      int x0 = int(rng() % unsigned(w - bw + 1)), y0 = int(rng() % unsigned(h - bh + 1));
      if (step % 4 == 3) x0 = 0;  // at the border
      if (step % 4 == 2) y0 = h - bh;
      std::vector<Cell> blocked, freed;
      const bool block = step % 2 == 1;
      for (int y = y0; y < y0 + bh; ++y)
        for (int x = x0; x < x0 + bw; ++x)
          if (g.grid().blocked(x, y) != block) (block ? blocked : freed).push_back({x, y});
      g = update_graph(g, blocked, freed);
      expect_equal(g, g.grid(), "seed " + std::to_string(seed) + " step " + std::to_string(step));
      if (HasFatalFailure()) return;
    }
  }
}

TEST(GraphUpdate, OldGraphIsLeftAsItWas) {
  const Grid g = test::random_grid(30, 20, 0.2, 7);
  const TangentGraph before = TangentGraph::build(g);
  const TangentGraph copy = before;
  std::vector<Cell> blocked;
  for (int y = 5; y < 12; ++y)
    for (int x = 8; x < 15; ++x)
      if (!g.blocked(x, y)) blocked.push_back({x, y});
  const TangentGraph after = update_graph(before, blocked, {});
  EXPECT_TRUE(graph_difference(before, copy).empty());
  EXPECT_EQ(before.grid(), g);
  EXPECT_NE(after.grid(), g);
  expect_equal(after, after.grid(), "block");
}

TEST(GraphUpdate, RandomSequencesEqualAFreshBuild) {
  for (unsigned seed = 1; seed <= 24; ++seed) {
    std::mt19937 rng(seed);
    const int w = 4 + int(rng() % 30), h = 4 + int(rng() % 24);
    const double density = 0.05 + 0.05 * double(rng() % 7);
    TangentGraph g = TangentGraph::build(test::random_grid(w, h, density, seed));
    // Every other seed makes each result in the memory of the graph before the one it is
    // updated from (the replanning loop's spare: its slots are copied from the graph updated
    // from where that one changed them).
    const bool with_spare = seed % 2 == 0;
    TangentGraph spare;
    std::vector<Cell> blocked, freed;
    for (int step = 0; step < 40; ++step) {
      random_change(g.grid(), rng, blocked, freed);
      TangentGraph next = update_graph(g, blocked, freed, nullptr, with_spare ? &spare : nullptr);
      if (with_spare) spare = std::move(g);
      g = std::move(next);
      expect_equal(g, g.grid(), "seed " + std::to_string(seed) + " step " + std::to_string(step));
      if (HasFatalFailure()) return;
    }
  }
}

TEST(GraphUpdate, RealMapBlocksAppearAndVanish) {
  const TangentGraph base = TangentGraph::build(load("Berlin_1_256"));
  std::mt19937 rng(42);
  TangentGraph g = base;
  for (int step = 0; step < 12; ++step) {
    const int side = std::array{1, 8, 16, 40}[size_t(step % 4)];
    const int x0 = int(rng() % unsigned(256 - side)), y0 = int(rng() % unsigned(256 - side));
    std::vector<Cell> blocked, freed;
    for (int y = y0; y < y0 + side; ++y)
      for (int x = x0; x < x0 + side; ++x)
        (g.grid().blocked(x, y) ? freed : blocked).push_back({x, y});
    const TangentGraph next = update_graph(g, blocked, freed);
    expect_equal(next, next.grid(), "step " + std::to_string(step));
    if (HasFatalFailure()) return;
    // And back: the map and the graph as before the change.
    const TangentGraph back = update_graph(next, freed, blocked);
    EXPECT_TRUE(graph_difference(back, g).empty()) << "undo of step " << step;
    g = next;
  }
  // To the original map by diffing.
  const TangentGraph restored = update_graph(g, base.grid());
  EXPECT_TRUE(graph_difference(restored, base).empty());
}

class SpareFromTheSameOrigin : public ::testing::TestWithParam<unsigned> {};

TEST_P(SpareFromTheSameOrigin, EqualsAFreshBuild) {
  // The benchmark's loop: every update from one graph, each made in the memory of the result
  // before (a graph updated from the same one): the spare's changed slots are copied back, on
  // the calling thread (1) or, when there are many, on a second one (2).
  const unsigned threads = GetParam();
  const TangentGraph base = TangentGraph::build(load("Berlin_1_256"));
  std::mt19937 rng(7);
  TangentGraph spare;
  for (int step = 0; step < 10; ++step) {
    const int side = std::array{1, 3, 8, 20, 40}[size_t(step % 5)];
    const int x0 = int(rng() % unsigned(256 - side)), y0 = int(rng() % unsigned(256 - side));
    std::vector<Cell> blocked, freed;
    for (int y = y0; y < y0 + side; ++y)
      for (int x = x0; x < x0 + side; ++x)
        (base.grid().blocked(x, y) ? freed : blocked).push_back({x, y});
    UpdateStats stats;
    TangentGraph next = update_graph(base, blocked, freed, &stats, &spare, threads);
    EXPECT_FALSE(next.compact());
    EXPECT_GE(next.edge_slots(), 2 * next.edge_count());
    expect_equal(next, next.grid(), "step " + std::to_string(step));
    if (HasFatalFailure()) return;
    spare = std::move(next);
  }
  // The benchmark's "free" loop: each block undone on its own graph (one made from base per
  // place), each result in the memory of the one before (made from another such graph: the spare
  // and the graph updated from are cousins, two updates from base each).
  std::vector<std::vector<Cell>> places;
  std::vector<TangentGraph> blocked_graphs;
  for (int step = 0; step < 6; ++step) {
    const int side = std::array{1, 8, 20}[size_t(step % 3)];
    const int x0 = int(rng() % unsigned(256 - side)), y0 = int(rng() % unsigned(256 - side));
    std::vector<Cell> cells;
    for (int y = y0; y < y0 + side; ++y)
      for (int x = x0; x < x0 + side; ++x)
        if (!base.grid().blocked(x, y)) cells.push_back({x, y});
    blocked_graphs.push_back(update_graph(base, cells, {}));
    places.push_back(std::move(cells));
  }
  spare = TangentGraph();
  for (int round = 0; round < 2; ++round)
    for (size_t p = 0; p < places.size(); ++p) {
      TangentGraph next = update_graph(blocked_graphs[p], {}, places[p], nullptr, &spare, threads);
      EXPECT_TRUE(graph_difference(next, base).empty()) << "place " << p << " round " << round;
      spare = std::move(next);
    }
}
INSTANTIATE_TEST_SUITE_P(GraphUpdate, SpareFromTheSameOrigin, ::testing::Values(1u, 2u));

TEST(GraphUpdate, LargeChangesOnTwoThreadsEqualAFreshBuild) {
  // Changes large enough for every part that may run on a second thread on a graph of this size
  // (the spare's copy, the cone search, the rescans of the area corners, the scans toward a
  // freed area): blocked and freed again.
  const TangentGraph base = TangentGraph::build(load("London_2_512"));
  const Grid& grid = base.grid();
  std::vector<std::pair<std::string, std::vector<Cell>>> cases;
  for (const auto& [x0, y0, side] : {std::array{200, 180, 64}, std::array{150, 150, 180}}) {
    std::vector<Cell> cells;
    for (int y = y0; y < y0 + side; ++y)
      for (int x = x0; x < x0 + side; ++x)
        if (!grid.blocked(x, y)) cells.push_back({x, y});
    cases.push_back({std::to_string(side) + " x " + std::to_string(side), std::move(cells)});
  }
  std::vector<Cell> scattered;  // free cells all over the map: many areas, many cones
  for (int y = 20; y < 512; y += 64)
    for (int x = 20; x < 512; x += 64)
      for (int d = 0; d < 16; ++d)
        if (!grid.blocked(x + d, y + d)) {
          scattered.push_back({x + d, y + d});
          break;
        }
  cases.push_back({"scattered cells", std::move(scattered)});
  for (const auto& [what, cells] : cases) {
    const TangentGraph blocked = update_graph(base, cells, {}, nullptr, nullptr, 2);
    expect_equal(blocked, blocked.grid(), what + " blocked");
    TangentGraph spare = update_graph(base, {}, {}, nullptr, nullptr, 2);
    const TangentGraph back = update_graph(blocked, {}, cells, nullptr, &spare, 2);
    EXPECT_TRUE(graph_difference(back, base).empty()) << what << " freed again";
    if (HasFatalFailure()) return;
  }
}

TEST(GraphUpdate, LargeChangesToALargeGraphOnTwoThreadsEqualAFreshBuild) {
  // On a graph of more than 2^20 edge slots the merge of the touched lists and the work on the
  // changed ones run in two parts too: blocked and freed again, both compared with a build.
  const TangentGraph base = TangentGraph::build(load("London_2_1024"));
  ASSERT_GE(base.edge_slots(), size_t{1} << 20);
  const Grid& grid = base.grid();
  for (const auto& [x0, y0, side] : {std::array{400, 360, 64}, std::array{512, 512, 24}}) {
    std::vector<Cell> cells;
    for (int y = y0; y < y0 + side; ++y)
      for (int x = x0; x < x0 + side; ++x)
        if (!grid.blocked(x, y)) cells.push_back({x, y});
    const std::string what = std::to_string(side) + " x " + std::to_string(side);
    UpdateStats stats;
    const TangentGraph blocked = update_graph(base, cells, {}, &stats, nullptr, 2);
    EXPECT_GT(stats.changed_lists, 100u) << what;
    expect_equal(blocked, blocked.grid(), what + " blocked");
    const TangentGraph back = update_graph(blocked, {}, cells, nullptr, nullptr, 2);
    EXPECT_TRUE(graph_difference(back, base).empty()) << what << " freed again";
    if (HasFatalFailure()) return;
  }
}

TEST(GraphUpdate, CompactedIsTheFreshBuildAndTheFileIsTheSame) {
  // Long sequences leave unused slots and renumbered nodes; compacted() (the graph file's
  // layout) is the fresh build array for array, whatever the update's layout.
  const Grid grid = test::random_grid(40, 30, 0.15, 11);
  TangentGraph g = TangentGraph::build(grid);
  std::mt19937 rng(3);
  std::vector<Cell> blocked, freed;
  size_t compactions = 0;
  for (int step = 0; step < 60; ++step) {
    random_change(g.grid(), rng, blocked, freed);
    UpdateStats stats;
    g = update_graph(g, blocked, freed, &stats);
    compactions += stats.compactions;
    const TangentGraph fresh = TangentGraph::build(g.grid(), {1});
    const TangentGraph c = g.compacted();
    ASSERT_TRUE(c.compact());
    ASSERT_EQ(c.node_count(), fresh.node_count());
    for (NodeId u = 0; u < c.node_count(); ++u) ASSERT_EQ(c.node(u), fresh.node(u));
    ASSERT_TRUE(std::equal(c.offsets().begin(), c.offsets().end(), fresh.offsets().begin(),
                           fresh.offsets().end()));
    ASSERT_TRUE(std::equal(c.targets().begin(), c.targets().end(), fresh.targets().begin(),
                           fresh.targets().end()));
    ASSERT_TRUE(std::equal(c.successor_ranges().begin(), c.successor_ranges().end(),
                           fresh.successor_ranges().begin(), fresh.successor_ranges().end()));
    ASSERT_TRUE(std::equal(c.reverses().begin(), c.reverses().end(), fresh.reverses().begin(),
                           fresh.reverses().end()));
    // Every node is found where it is, by its corner.
    for (NodeId u = 0; u < g.node_count(); ++u)
      ASSERT_EQ(g.node_at(g.node(u).vx, g.node(u).vy), int64_t{u});
  }
  EXPECT_GT(compactions, 0u);
}

TEST(GraphUpdate, ARollingLoopRefillsFreedSlotsAndDefragments) {
  // A replanning loop: each update made in the memory of the graph before the one it updates.
  // A moving obstacle makes lists outgrow their slots, later ones move into the slots those
  // left; random changes on a small map leave enough unused slots for the lists to be moved
  // together again, after which the next update copies the whole arrays into its spare.
  const auto roll = [](TangentGraph g, int steps, auto&& change, UpdateStats& total) {
    TangentGraph spare;
    for (int step = 0; step < steps; ++step) {
      std::vector<Cell> blocked, freed;
      change(g.grid(), blocked, freed);
      UpdateStats stats;
      TangentGraph next = update_graph(g, blocked, freed, &stats, &spare, 1);
      expect_equal(next, next.grid(), "step " + std::to_string(step));
      if (::testing::Test::HasFatalFailure()) return;
      total.moved_lists += stats.moved_lists;
      total.refilled_slots += stats.refilled_slots;
      total.compactions += stats.compactions;
      spare = std::move(g);
      g = std::move(next);
    }
  };
  UpdateStats walk;
  std::mt19937 rng(5);
  std::vector<Cell> before;
  const Grid berlin = load("Berlin_1_256");
  roll(
      TangentGraph::build(berlin), 120,
      [&](const Grid& g, std::vector<Cell>& blocked, std::vector<Cell>& freed) {
        freed = before;
        for (bool clear = false; !clear;) {
          const int x0 = int(rng() % 250u), y0 = int(rng() % 250u);
          blocked.clear();
          clear = true;
          for (int y = y0; y < y0 + 6; ++y)
            for (int x = x0; x < x0 + 6; ++x)
              if (!berlin.blocked(x, y)) {
                blocked.push_back({x, y});
                clear = clear && g.blocked(x, y) == false;
              }
        }
        before = blocked;
      },
      walk);
  if (HasFatalFailure()) return;
  EXPECT_GT(walk.moved_lists, 0u);
  EXPECT_GT(walk.refilled_slots, 0u);
  UpdateStats random;
  std::mt19937 rng2(9);
  roll(
      TangentGraph::build(test::random_grid(48, 40, 0.2, 4)), 250,
      [&](const Grid& g, std::vector<Cell>& blocked, std::vector<Cell>& freed) {
        random_change(g, rng2, blocked, freed);
      },
      random);
  if (HasFatalFailure()) return;
  EXPECT_GT(random.refilled_slots, 0u);
  EXPECT_GT(random.compactions, 0u);
}

TEST(GraphUpdate, ASparePoolHandsOnlyGraphsNoOneHolds) {
  auto pool = std::make_shared<SparePool>();
  const Grid grid = test::random_grid(30, 24, 0.2, 8);
  std::shared_ptr<const TangentGraph> first = SparePool::share(TangentGraph::build(grid), pool);
  EXPECT_EQ(pool->take(), nullptr);  // held: not given back
  std::shared_ptr<const TangentGraph> copy = first;
  first.reset();
  EXPECT_EQ(pool->take(), nullptr);  // still held by the copy
  const TangentGraph* at = copy.get();
  copy.reset();
  std::unique_ptr<TangentGraph> back = pool->take();
  ASSERT_NE(back, nullptr);
  EXPECT_EQ(back.get(), at);
  EXPECT_EQ(pool->take(), nullptr);  // taken once
  // A loop updating the latest version, each update in the pool's graph: every version equals
  // a fresh build, and the versions still held stay as they were.
  std::mt19937 rng(21);
  std::shared_ptr<const TangentGraph> latest = SparePool::share(std::move(*back), pool);
  std::vector<std::shared_ptr<const TangentGraph>> held;
  std::vector<Grid> held_grids;
  for (int step = 0; step < 40; ++step) {
    std::vector<Cell> blocked, freed;
    random_change(latest->grid(), rng, blocked, freed);
    const std::unique_ptr<TangentGraph> spare = pool->take();
    TangentGraph next = update_graph(*latest, blocked, freed, nullptr, spare.get(), 1);
    expect_equal(next, next.grid(), "step " + std::to_string(step));
    if (HasFatalFailure()) return;
    if (step % 10 == 3) {
      held.push_back(latest);
      held_grids.push_back(latest->grid());
    }
    latest = SparePool::share(std::move(next), pool);
  }
  for (size_t i = 0; i < held.size(); ++i) expect_equal(*held[i], held_grids[i], "held");
}

TEST(GraphUpdate, DiffMaps) {
  const Grid a = test::grid_from_rows({"..@.", "....", "@..."});
  const Grid b = test::grid_from_rows({"....", ".@..", "@..@"});
  std::vector<Cell> blocked, freed;
  diff_maps(a, b, blocked, freed);
  EXPECT_EQ(blocked, (std::vector<Cell>{{1, 1}, {3, 2}}));
  EXPECT_EQ(freed, (std::vector<Cell>{{2, 0}}));
  EXPECT_THROW(diff_maps(a, test::grid_from_rows({"...", "..."}), blocked, freed),
               std::invalid_argument);
}

TEST(GraphUpdate, BadCellsAreRefused) {
  const TangentGraph g = TangentGraph::build(test::grid_from_rows({"...", ".@.", "..."}));
  const std::vector<Cell> outside{{3, 0}}, negative{{0, -1}}, both{{0, 0}};
  EXPECT_THROW(update_graph(g, outside, {}), std::invalid_argument);
  EXPECT_THROW(update_graph(g, {}, negative), std::invalid_argument);
  EXPECT_THROW(update_graph(g, both, both), std::invalid_argument);
  // No change at all: the same graph.
  const std::vector<Cell> already{{1, 1}};
  UpdateStats stats;
  EXPECT_TRUE(graph_difference(update_graph(g, already, {}, &stats), g).empty());
  EXPECT_EQ(stats.changed_cells, 0u);
}

}  // namespace
}  // namespace taut
