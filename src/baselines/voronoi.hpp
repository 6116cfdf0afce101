// voronoi.hpp (private to the baselines): RHCF's graph, the brushfire Voronoi graph of the
// obstacle pieces (rhcf.hpp says what it is; voronoi.cpp builds it in seven steps).
#pragma once

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "taut/grid.hpp"

namespace taut::baselines::detail {

inline constexpr uint32_t kNoId = UINT32_MAX;

/// @brief The generalised Voronoi diagram of a map's obstacle pieces as a graph: nodes are ridge
/// junctions (grid vertices), edges are chains of ridge edges and bridges. Immutable once built;
/// it refers to the grid it was built from, which must outlive it.
class VoronoiGraph {
 public:
  explicit VoronoiGraph(const Grid& g);

  const Grid& grid() const { return *grid_; }
  int w = 0, h = 0;
  // Padded cell arrays: index (y + 1) * (w + 2) + (x + 1), the frame being blocked.
  std::vector<int32_t> label;  // obstacle component (blocked) or nearest component (free)
  std::vector<int32_t> dist;   // chamfer 5-7 distance to the nearest blocked cell
  // Grid edges: horizontal (x, Y) from vertex (x, Y) to (x + 1, Y), id Y * w + x; vertical
  // (X, y) from (X, y) to (X, y + 1), id hcount + y * (w + 1) + X.
  size_t hcount = 0;
  std::vector<uint8_t> ridge;        // edge separates two differently labelled cells
  std::vector<uint32_t> edge_chain;  // chain of a ridge edge
  std::vector<uint32_t> edge_pos;    // 1-based position of the edge in its chain
  // Voronoi graph: nodes are ridge junctions (vertex ids), edges are chains of ridge edges.
  std::vector<uint32_t> node_vertex;
  std::vector<int32_t> vertex_node;  // vertex id -> node or -1
  struct Chain {
    uint32_t a, b;   // end nodes
    uint32_t first;  // offset of its vertices in chain_vertices (of its cells in bridge_cells)
    uint32_t edges;  // number of grid edges (bridge: cells), its length in map units
    bool bridge;     // a bridge: a cell path joining two otherwise separate ridge components
  };
  std::vector<Chain> chains;
  std::vector<uint32_t> chain_vertices;
  std::vector<Cell> bridge_cells;
  std::vector<uint32_t> adj_first;  // node -> offset in adj
  std::vector<uint32_t> adj;        // chain * 2 + (1 when walked from b to a)
  std::vector<uint8_t> live;        // chain not pruned (on a cycle or between cycles)
  size_t live_nodes = 0, live_chains = 0;

  size_t pidx(int x, int y) const { return size_t(y + 1) * size_t(w + 2) + size_t(x + 1); }
  uint32_t vertex_id(int X, int Y) const { return uint32_t(Y) * uint32_t(w + 1) + uint32_t(X); }
  int vx(uint32_t v) const { return int(v % uint32_t(w + 1)); }
  int vy(uint32_t v) const { return int(v / uint32_t(w + 1)); }
  uint32_t hedge(int x, int Y) const { return uint32_t(Y) * uint32_t(w) + uint32_t(x); }
  uint32_t vedge(int X, int y) const {
    return uint32_t(hcount) + uint32_t(y) * uint32_t(w + 1) + uint32_t(X);
  }
  // The two cells an edge separates.
  std::pair<Cell, Cell> edge_cells(uint32_t e) const {
    if (e < hcount) {
      const int x = int(e % uint32_t(w)), Y = int(e / uint32_t(w));
      return {Cell{x, Y - 1}, Cell{x, Y}};
    }
    const uint32_t r = e - uint32_t(hcount);
    const int X = int(r % uint32_t(w + 1)), y = int(r / uint32_t(w + 1));
    return {Cell{X - 1, y}, Cell{X, y}};
  }
  uint32_t edge_between(uint32_t u, uint32_t v) const {
    const int ux = vx(u), uy = vy(u), wx = vx(v), wy = vy(v);
    if (uy == wy) return hedge(std::min(ux, wx), uy);
    return vedge(ux, std::min(uy, wy));
  }
  // The up to four ridge edges at a vertex.
  int ridge_edges_at(uint32_t v, uint32_t out[4]) const {
    const int X = vx(v), Y = vy(v);
    int n = 0;
    if (Y > 0 && ridge[vedge(X, Y - 1)]) out[n++] = vedge(X, Y - 1);
    if (Y < h && ridge[vedge(X, Y)]) out[n++] = vedge(X, Y);
    if (X > 0 && ridge[hedge(X - 1, Y)]) out[n++] = hedge(X - 1, Y);
    if (X < w && ridge[hedge(X, Y)]) out[n++] = hedge(X, Y);
    return n;
  }
  uint32_t other_end(uint32_t e, uint32_t v) const {
    uint32_t a, b;
    if (e < hcount) {
      const int x = int(e % uint32_t(w)), Y = int(e / uint32_t(w));
      a = vertex_id(x, Y);
      b = vertex_id(x + 1, Y);
    } else {
      const uint32_t r = e - uint32_t(hcount);
      const int X = int(r % uint32_t(w + 1)), y = int(r / uint32_t(w + 1));
      a = vertex_id(X, y);
      b = vertex_id(X, y + 1);
    }
    return v == a ? b : a;
  }
  // The free cell beside a ridge edge on which a walk travels: the one farther from obstacles.
  Cell walk_cell(uint32_t e) const {
    const auto [c1, c2] = edge_cells(e);
    const bool f1 = !grid_->blocked(c1), f2 = !grid_->blocked(c2);
    if (f1 && f2) return dist[pidx(c1.x, c1.y)] > dist[pidx(c2.x, c2.y)] ? c1 : c2;
    return f1 ? c1 : c2;
  }
  // The first ridge edge of a free cell (top, bottom, left, right), or kNoId.
  uint32_t ridge_of_cell(Cell c) const {
    const uint32_t e[4] = {hedge(c.x, c.y), hedge(c.x, c.y + 1), vedge(c.x, c.y),
                           vedge(c.x + 1, c.y)};
    for (uint32_t i : e)
      if (ridge[i] && live[edge_chain[i]]) return i;
    return kNoId;
  }

 private:
  struct Bridge {
    uint32_t from, to;        // ridge vertices at its ends
    std::vector<Cell> cells;  // free cells from a cell at `from` to a cell at `to`
  };
  // The seven steps of the constructor, in order.
  void label_pieces();
  void brushfire();
  void mark_ridges();
  std::vector<Bridge> place_nodes();
  void trace_chains(const std::vector<Bridge>& bridges);
  void build_adjacency();
  void prune_dead_ends();
  std::vector<Bridge> find_bridges() const;

  const Grid* grid_;
};

}  // namespace taut::baselines::detail
