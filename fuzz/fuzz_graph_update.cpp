// fuzz_graph_update.cpp: the incremental graph update (graph_update.hpp) on a random small map
// and a random sequence of changes; after every change the updated graph must equal a fresh build
// (graph_difference: its layout consistent, then array for array in the compact layout), and the
// graph before the change must be left as it was.
//
// Input: the map (fuzz_common.hpp small_grid, sides up to 16), then up to 24 changes of 4 bytes:
// kind, x, y, size. Kinds (kind % 6): 0 toggles one cell; 1 blocks and 2 frees a size x size
// block; 3 frees the whole 8-connected obstacle at (x, y); 4 makes a pinch at vertex (x, y) (its
// diagonal cells blocked, the other two free); 5 toggles `size` cells along the map border.
// The kind byte's higher bits (kind / 6) choose whether the update is made in the memory of a
// spare graph (bit 0) and, when not, whether the graph updated from becomes the spare anyway
// (bit 1): the spare is then the graph's parent, grandparent or an older one, or empty.
#include <algorithm>

#include "fuzz_common.hpp"
#include "reference.hpp"
#include "taut/graph_update.hpp"
#include "taut/tangent_graph.hpp"

using namespace taut;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::Bytes in(data, size);
  Grid grid = fuzz::small_grid(in, 16);
  TangentGraph g = TangentGraph::build(grid, {1});
  const int w = grid.width(), h = grid.height();
  TangentGraph spare;
  for (int step = 0; step < 24 && !in.empty(); ++step) {
    const int k = in.byte();
    const int kind = k % 6, x = in.byte() % w, y = in.byte() % h, s = 1 + in.byte() % 8;
    const bool use_spare = (k / 6) & 1, keep = (k / 12) & 1;
    std::vector<Cell> blocked, freed;
    const auto set = [&](Cell c, bool block) {
      if (grid.in_bounds(c) && grid.blocked(c) != block) (block ? blocked : freed).push_back(c);
    };
    switch (kind) {
      case 0:
        set({x, y}, !grid.blocked(x, y));
        break;
      case 1:
      case 2:
        for (int yy = y; yy < std::min(h, y + s); ++yy)
          for (int xx = x; xx < std::min(w, x + s); ++xx) set({xx, yy}, kind == 1);
        break;
      case 3:
        if (grid.blocked(x, y)) {
          const std::vector<Cell> cells = test::obstacle_cells(grid, {x, y});
          freed.insert(freed.end(), cells.begin(), cells.end());
        }
        break;
      case 4: {
        const bool main = s & 1;  // which diagonal is blocked
        set({x - 1, y - 1}, main);
        set({x, y}, main);
        set({x, y - 1}, !main);
        set({x - 1, y}, !main);
        break;
      }
      default: {
        const int perimeter = 2 * (w + h);
        for (int i = 0; i < s; ++i) {
          const int p = (x + y * w + i) % perimeter;
          const Cell c = p < w           ? Cell{p, 0}
                         : p < 2 * w     ? Cell{p - w, h - 1}
                         : p < 2 * w + h ? Cell{0, p - 2 * w}
                                         : Cell{w - 1, p - 2 * w - h};
          if (std::find(blocked.begin(), blocked.end(), c) == blocked.end() &&
              std::find(freed.begin(), freed.end(), c) == freed.end())
            set(c, !grid.blocked(c));
        }
        break;
      }
    }
    const TangentGraph before = g;
    TangentGraph next = update_graph(g, blocked, freed, nullptr, use_spare ? &spare : nullptr);
    fuzz::require(graph_difference(g, before).empty(), "the update changed the old graph");
    for (const Cell c : blocked) grid.set_blocked(c.x, c.y, true);
    for (const Cell c : freed) grid.set_blocked(c.x, c.y, false);
    fuzz::require(next.grid() == grid, "the updated graph's map is not the changed map");
    const std::string diff = graph_difference(next, TangentGraph::build(grid, {1}));
    fuzz::require(diff.empty(), "updated graph differs from a fresh build: " + diff);
    if (use_spare || keep) spare = std::move(g);
    g = std::move(next);
  }
  return 0;
}
