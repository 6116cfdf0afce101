// rhcf.cpp: the brushfire Voronoi graph of the obstacle components and RHCF's random walks.
#include "rhcf.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <random>
#include <unordered_map>
#include <unordered_set>

#include "common.hpp"
#include "taut/geometry.hpp"
#include "taut/homotopy.hpp"
#include "word_table.hpp"

namespace taut::baselines {

using detail::kStepX;
using detail::kStepY;

namespace {

constexpr uint32_t kNone = UINT32_MAX;
// Goal bias of a walk step: a step that adds a detour (its length plus the remaining distance,
// minus the distance before it) of a tenth of the start-goal distance is e^-4 times as likely as
// a step on a shortest route. Each use multiplies an edge's weight by kDiscount. (Tuned on the
// city maps: weaker bias or stronger discount give longer paths, not more classes.)
constexpr double kBias = 40.0;
constexpr double kDiscount = 0.8;

}  // namespace

struct Rhcf::Impl {
  Grid grid;
  HomotopyWords words;
  LineOfSight los;
  Regions regions;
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

  explicit Impl(const Grid& g);
  struct Bridge {
    uint32_t from, to;        // ridge vertices at its ends
    std::vector<Cell> cells;  // free cells from a cell at `from` to a cell at `to`
  };
  std::vector<Bridge> find_bridges() const;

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
    const bool f1 = !grid.blocked(c1), f2 = !grid.blocked(c2);
    if (f1 && f2) return dist[pidx(c1.x, c1.y)] > dist[pidx(c2.x, c2.y)] ? c1 : c2;
    return f1 ? c1 : c2;
  }
  // The first ridge edge of a free cell (top, bottom, left, right), or kNone.
  uint32_t ridge_of_cell(Cell c) const {
    const uint32_t e[4] = {hedge(c.x, c.y), hedge(c.x, c.y + 1), vedge(c.x, c.y),
                           vedge(c.x + 1, c.y)};
    for (uint32_t i : e)
      if (ridge[i] && live[edge_chain[i]]) return i;
    return kNone;
  }
};

Rhcf::Impl::Impl(const Grid& g)
    : grid(g), words(g), los(g), regions(g), w(g.width()), h(g.height()) {
  const int pw = w + 2, ph = h + 2;
  const size_t n = size_t(pw) * ph;
  label.assign(n, -1);
  dist.assign(n, INT32_MAX);
  // Obstacle pieces: the frame around the map is piece 0, the 8-connected components of blocked
  // map cells the others. Obstacles touching the border stay pieces of their own (not merged
  // with the frame, unlike HomotopyWords' obstacles): the ridges between them and the frame keep
  // the Voronoi graph of each free region connected.
  int32_t comps = 1;
  for (int y = -1; y <= h; ++y)
    for (int x = -1; x <= w; ++x)
      if (x < 0 || y < 0 || x >= w || y >= h) label[pidx(x, y)] = 0;
  std::vector<size_t> stack;
  auto flood = [&](int x0, int y0) {
    if (label[pidx(x0, y0)] >= 0) return;
    label[pidx(x0, y0)] = comps;
    stack.assign(1, pidx(x0, y0));
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      const int x = int(i % size_t(pw)) - 1, y = int(i / size_t(pw)) - 1;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (!g.in_bounds(nx, ny) || !g.blocked(nx, ny)) continue;
          const size_t j = pidx(nx, ny);
          if (label[j] < 0) {
            label[j] = comps;
            stack.push_back(j);
          }
        }
    }
    ++comps;
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (g.blocked(x, y)) flood(x, y);

  // Brushfire: chamfer 5-7 distance from the blocked cells, carrying their component.
  using Item = std::pair<int32_t, size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (int y = -1; y <= h; ++y)
    for (int x = -1; x <= w; ++x)
      if (g.blocked(x, y)) {
        dist[pidx(x, y)] = 0;
        open.push({0, pidx(x, y)});
      }
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > dist[i]) continue;
    const int x = int(i % size_t(pw)) - 1, y = int(i / size_t(pw)) - 1;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kStepX[k], ny = y + kStepY[k];
      if (nx < 0 || ny < 0 || nx >= w || ny >= h || g.blocked(nx, ny)) continue;
      const size_t j = pidx(nx, ny);
      const int32_t nd = d + (k < 4 ? 5 : 7);
      if (nd < dist[j]) {
        dist[j] = nd;
        label[j] = label[i];
        open.push({nd, j});
      }
    }
  }

  // Ridges: edges between differently labelled cells, at least one of them free (two blocked
  // cells of different pieces meet only where an obstacle touches the frame).
  hcount = size_t(w) * (h + 1);
  const size_t edges = hcount + size_t(w + 1) * h;
  ridge.assign(edges, 0);
  for (int Y = 0; Y <= h; ++Y)
    for (int x = 0; x < w; ++x)
      ridge[hedge(x, Y)] =
          label[pidx(x, Y - 1)] != label[pidx(x, Y)] && !(g.blocked(x, Y - 1) && g.blocked(x, Y));
  for (int y = 0; y < h; ++y)
    for (int X = 0; X <= w; ++X)
      ridge[vedge(X, y)] =
          label[pidx(X - 1, y)] != label[pidx(X, y)] && !(g.blocked(X - 1, y) && g.blocked(X, y));

  // Nodes: vertices where the ridges branch (3 or 4 ridge edges) or end (1, where an obstacle
  // touches the frame), and the ends of the bridges.
  const size_t vertices = size_t(w + 1) * (h + 1);
  vertex_node.assign(vertices, -1);
  uint32_t around[4];
  for (uint32_t v = 0; v < vertices; ++v)
    if (const int d = ridge_edges_at(v, around); d != 0 && d != 2) {
      vertex_node[v] = int32_t(node_vertex.size());
      node_vertex.push_back(v);
    }
  const std::vector<Bridge> bridges = find_bridges();
  for (const Bridge& b : bridges)
    for (uint32_t v : {b.from, b.to})
      if (vertex_node[v] < 0) {
        vertex_node[v] = int32_t(node_vertex.size());
        node_vertex.push_back(v);
      }
  // Chains: from every node along every unvisited ridge edge until the next node; then the
  // closed loops without a junction, each given a node of its own.
  edge_chain.assign(edges, kNone);
  edge_pos.assign(edges, 0);
  auto walk_chain = [&](uint32_t start_vertex, uint32_t first_edge) {
    Chain c{uint32_t(vertex_node[start_vertex]), 0, uint32_t(chain_vertices.size()), 0, false};
    const uint32_t id = uint32_t(chains.size());
    chain_vertices.push_back(start_vertex);
    uint32_t v = start_vertex, e = first_edge;
    while (true) {
      edge_chain[e] = id;
      edge_pos[e] = ++c.edges;
      v = other_end(e, v);
      chain_vertices.push_back(v);
      if (vertex_node[v] >= 0) break;
      uint32_t nb[4];
      ridge_edges_at(v, nb);  // two of them: v is not a node
      e = nb[0] == e ? nb[1] : nb[0];
    }
    c.b = uint32_t(vertex_node[v]);
    chains.push_back(c);
  };
  for (size_t i = 0; i < node_vertex.size(); ++i) {
    const uint32_t v = node_vertex[i];
    const int d = ridge_edges_at(v, around);
    for (int k = 0; k < d; ++k)
      if (edge_chain[around[k]] == kNone) walk_chain(v, around[k]);
  }
  for (uint32_t e = 0; e < edges; ++e) {
    if (!ridge[e] || edge_chain[e] != kNone) continue;
    // A loop without a junction: its edge's first vertex becomes a node.
    // (The second cell of an edge has the edge's first vertex as its top-left corner.)
    const Cell c2 = edge_cells(e).second;
    const uint32_t first = vertex_id(c2.x, c2.y);
    vertex_node[first] = int32_t(node_vertex.size());
    node_vertex.push_back(first);
    walk_chain(first, e);
  }
  for (const Bridge& b : bridges) {
    chains.push_back({uint32_t(vertex_node[b.from]), uint32_t(vertex_node[b.to]),
                      uint32_t(bridge_cells.size()), uint32_t(b.cells.size()), true});
    bridge_cells.insert(bridge_cells.end(), b.cells.begin(), b.cells.end());
  }
  // Adjacency (a loop chain appears twice at its node, once per direction).
  adj_first.assign(node_vertex.size() + 1, 0);
  for (const Chain& c : chains) {
    ++adj_first[c.a + 1];
    ++adj_first[c.b + 1];
  }
  for (size_t i = 1; i < adj_first.size(); ++i) adj_first[i] += adj_first[i - 1];
  adj.assign(adj_first.back(), 0);
  std::vector<uint32_t> fill(adj_first.begin(), adj_first.end() - 1);
  for (uint32_t i = 0; i < chains.size(); ++i) {
    adj[fill[chains[i].a]++] = 2 * i;
    adj[fill[chains[i].b]++] = 2 * i + 1;
  }
  // Prune dead ends: a chain ending in a node of degree 1 lies on no simple route between two
  // other places and only traps walks. Trees of ridges disappear entirely; what remains is the
  // union of the cycles (each around an obstacle) and the chains between them.
  live.assign(chains.size(), 1);
  std::vector<uint32_t> degree(node_vertex.size());
  for (size_t u = 0; u < node_vertex.size(); ++u) degree[u] = adj_first[u + 1] - adj_first[u];
  std::vector<uint32_t> leaves;
  for (uint32_t u = 0; u < degree.size(); ++u)
    if (degree[u] == 1) leaves.push_back(u);
  while (!leaves.empty()) {
    const uint32_t u = leaves.back();
    leaves.pop_back();
    for (uint32_t i = adj_first[u]; i < adj_first[u + 1]; ++i) {
      const uint32_t c = adj[i] >> 1;
      if (!live[c]) continue;
      live[c] = 0;
      --degree[u];
      const uint32_t v = (adj[i] & 1) ? chains[c].a : chains[c].b;
      if (--degree[v] == 1) leaves.push_back(v);
    }
  }
  for (uint32_t u = 0; u < degree.size(); ++u) live_nodes += degree[u] > 0;
  for (uint8_t l : live) live_chains += l;
}

// The discrete Voronoi diagram of obstacle components is not always connected inside one free
// region: an obstacle in the courtyard of another is ringed by a ridge that meets no other. Such
// ridge components are joined by bridges: a breadth-first search over free cells from every
// ridge, each cell taking the component of the ridge it was reached from, gives the cheapest
// meeting point of every pair of components; a minimum spanning tree over those picks the
// bridges. A bridge adds no cycle, so it creates no class of its own.
std::vector<Rhcf::Impl::Bridge> Rhcf::Impl::find_bridges() const {
  const size_t vertices = size_t(w + 1) * (h + 1);
  std::vector<uint32_t> uf(vertices);
  for (uint32_t v = 0; v < vertices; ++v) uf[v] = v;
  const auto find = [&uf](uint32_t v) {
    while (uf[v] != v) v = uf[v] = uf[uf[v]];
    return v;
  };
  const auto first_vertex = [this](uint32_t e) {
    const Cell c2 = edge_cells(e).second;  // its top-left corner is the edge's first vertex
    return vertex_id(c2.x, c2.y);
  };
  for (uint32_t e = 0; e < ridge.size(); ++e)
    if (ridge[e]) {
      const uint32_t a = find(first_vertex(e)), b = find(other_end(e, first_vertex(e)));
      if (a != b) uf[a] = b;
    }
  // Multi-source search from the free cells beside ridge edges.
  const size_t cells = size_t(w) * h;
  std::vector<uint32_t> seed(cells, kNone), parent(cells, kNone), depth(cells, 0);
  std::vector<uint32_t> queue;
  const auto cidx = [this](Cell c) { return uint32_t(c.y) * uint32_t(w) + uint32_t(c.x); };
  for (uint32_t e = 0; e < ridge.size(); ++e) {
    if (!ridge[e]) continue;
    const auto [c1, c2] = edge_cells(e);
    for (const Cell c : {c1, c2})
      if (!grid.blocked(c) && seed[cidx(c)] == kNone) {
        seed[cidx(c)] = first_vertex(e);
        queue.push_back(cidx(c));
      }
  }
  for (size_t i = 0; i < queue.size(); ++i) {
    const uint32_t c = queue[i];
    const int x = int(c % uint32_t(w)), y = int(c / uint32_t(w));
    for (int d = 0; d < 4; ++d) {
      const int nx = x + kStepX[d], ny = y + kStepY[d];
      if (grid.blocked(nx, ny)) continue;
      const uint32_t n = cidx({nx, ny});
      if (seed[n] != kNone) continue;
      seed[n] = seed[c];
      parent[n] = c;
      depth[n] = depth[c] + 1;
      queue.push_back(n);
    }
  }
  // Cheapest meeting of each pair of components: adjacent cells reached from different ones.
  struct Meet {
    uint32_t cost, c, d;
  };
  std::unordered_map<uint64_t, Meet> meets;
  for (uint32_t c = 0; c < cells; ++c) {
    if (seed[c] == kNone) continue;
    const int x = int(c % uint32_t(w)), y = int(c / uint32_t(w));
    for (const Cell nb : {Cell{x + 1, y}, Cell{x, y + 1}}) {
      if (grid.blocked(nb)) continue;
      const uint32_t d = cidx(nb);
      uint32_t a = find(seed[c]), b = find(seed[d]);
      if (a == b) continue;
      const uint32_t cost = depth[c] + depth[d] + 1;
      const uint64_t key = a < b ? uint64_t(a) << 32 | b : uint64_t(b) << 32 | a;
      const auto it = meets.find(key);
      if (it == meets.end() || cost < it->second.cost ||
          (cost == it->second.cost && c < it->second.c))
        meets[key] = {cost, c, d};
    }
  }
  std::vector<Meet> sorted;
  for (const auto& [key, m] : meets) sorted.push_back(m);
  std::sort(sorted.begin(), sorted.end(), [](const Meet& p, const Meet& q) {
    return p.cost != q.cost ? p.cost < q.cost : p.c != q.c ? p.c < q.c : p.d < q.d;
  });
  std::vector<Bridge> out;
  for (const Meet& m : sorted) {
    const uint32_t a = find(seed[m.c]), b = find(seed[m.d]);
    if (a == b) continue;
    uf[a] = b;
    Bridge br{seed[m.c], seed[m.d], {}};
    for (uint32_t c = m.c; c != kNone; c = parent[c])
      br.cells.push_back({int(c % uint32_t(w)), int(c / uint32_t(w))});
    std::reverse(br.cells.begin(), br.cells.end());
    for (uint32_t c = m.d; c != kNone; c = parent[c])
      br.cells.push_back({int(c % uint32_t(w)), int(c / uint32_t(w))});
    out.push_back(std::move(br));
  }
  return out;
}

Rhcf::Rhcf(const Grid& grid) : impl_(std::make_unique<Impl>(grid)) {}
Rhcf::~Rhcf() = default;
Rhcf::Rhcf(Rhcf&&) noexcept = default;
Rhcf& Rhcf::operator=(Rhcf&&) noexcept = default;
const Grid& Rhcf::grid() const {
  return impl_->grid;
}
size_t Rhcf::node_count() const {
  return impl_->live_nodes;
}

size_t Rhcf::edge_count() const {
  return impl_->live_chains;
}

namespace {

// Breadth-first search over 8-grid steps from `from` until `done(cell)`; the cell path from
// `from` to the first such cell, or empty when none is reached within `max_cells` cells.
template <class Done>
std::vector<Cell> grid_bfs(const Grid& g, Cell from, Done done, size_t max_cells) {
  std::vector<Cell> order{from};
  std::vector<uint32_t> parent{kNone};
  std::unordered_set<uint64_t> seen{uint64_t(uint32_t(from.y)) << 32 | uint32_t(from.x)};
  for (size_t i = 0; i < order.size() && order.size() <= max_cells; ++i) {
    const Cell c = order[i];
    if (done(c)) {
      std::vector<Cell> path;
      for (uint32_t j = uint32_t(i); j != kNone; j = parent[j]) path.push_back(order[j]);
      std::reverse(path.begin(), path.end());
      return path;
    }
    for (int d = 0; d < 8; ++d) {
      if (!detail::step_allowed(g, c.x, c.y, d)) continue;
      const Cell n{c.x + kStepX[d], c.y + kStepY[d]};
      if (!seen.insert(uint64_t(uint32_t(n.y)) << 32 | uint32_t(n.x)).second) continue;
      order.push_back(n);
      parent.push_back(uint32_t(i));
    }
  }
  return {};
}

// Appends cell c to an 8-grid cell path so that every step is allowed; false when c cannot be
// reached from the path's last cell nearby.
bool append_cell(const Grid& g, std::vector<Cell>& path, Cell c) {
  if (g.blocked(c)) return false;  // cannot happen: ridge edges have a free side
  if (path.empty()) {
    path.push_back(c);
    return true;
  }
  const Cell p = path.back();
  const int dx = c.x - p.x, dy = c.y - p.y;
  if (dx == 0 && dy == 0) return true;
  if (std::abs(dx) <= 1 && std::abs(dy) <= 1) {
    if (dx == 0 || dy == 0) {
      path.push_back(c);
      return true;
    }
    const bool fx = !g.blocked(p.x + dx, p.y), fy = !g.blocked(p.x, p.y + dy);
    if (fx && fy) {
      path.push_back(c);
      return true;
    }
    if (fx || fy) {
      path.push_back(fx ? Cell{p.x + dx, p.y} : Cell{p.x, p.y + dy});
      path.push_back(c);
      return true;
    }
  }
  // Across a pinch (or further apart): a short detour over free cells.
  const std::vector<Cell> detour = grid_bfs(
      g, p, [c](Cell q) { return q == c; }, 4096);
  if (detour.empty()) return false;
  path.insert(path.end(), detour.begin() + 1, detour.end());
  return true;
}

// Greedy string pulling that keeps the class: from each kept point, the farthest later point in
// sight (scanning until the first one out of sight) whose straight segment has the same word as
// the polyline it replaces; equal words between the same two points mean homotopic pieces.
std::vector<Point> shorten_in_class(const LineOfSight& los, const HomotopyWords& hw,
                                    const std::vector<Point>& pts) {
  std::vector<Point> out{pts.front()};
  HomotopyWords::Word piece, straight;
  for (size_t i = 0; i + 1 < pts.size();) {
    size_t best = i + 1;
    piece.clear();
    hw.append_segment(piece, pts[i], pts[i + 1]);
    for (size_t j = i + 2; j < pts.size(); ++j) {
      hw.append_segment(piece, pts[j - 1], pts[j]);
      if (!los.legal(pts[i], pts[j])) break;
      straight.clear();
      hw.append_segment(straight, pts[i], pts[j]);
      if (straight == piece) best = j;
    }
    out.push_back(pts[best]);
    i = best;
  }
  return out;
}

}  // namespace

QueryResult Rhcf::find_paths(Cell start, Cell goal, const BaselineOptions& options) const {
  const Impl& m = *impl_;
  const Grid& g = m.grid;
  detail::validate_query(g, start, goal, options);
  detail::Termination budget(options.budget, 16);
  QueryResult result;
  result.status = Status::exhausted;
  if (m.regions.label(start) != m.regions.label(goal)) {
    result.reachable = false;
    return result;
  }
  if (start == goal) {
    result.paths.push_back(
        detail::make_path({centre_point(start), centre_point(goal)}, budget.elapsed_ms()));
    result.stats.search_ms = budget.elapsed_ms();
    return result;
  }
  const auto to_points = [](const std::vector<Cell>& cells) {
    std::vector<Point> pts;
    pts.reserve(cells.size());
    for (const Cell& c : cells) pts.push_back(centre_point(c));
    return pts;
  };
  // One class only (no ridge reachable, or the ridges near start and goal not connected): the
  // breadth-first path.
  const auto single_path = [&]() {
    const std::vector<Cell> cells = grid_bfs(
        g, start, [goal](Cell c) { return c == goal; }, SIZE_MAX);
    result.paths.push_back(detail::make_path(to_points(cells), budget.elapsed_ms()));
    result.status = Status::exhausted;
    result.stats.search_ms = budget.elapsed_ms();
    return result;
  };

  // Attach start and goal to the nearest ridge edge.
  const auto on_ridge = [&m](Cell c) { return m.ridge_of_cell(c) != kNone; };
  const std::vector<Cell> s_cells = grid_bfs(g, start, on_ridge, SIZE_MAX);
  const std::vector<Cell> g_cells = grid_bfs(g, goal, on_ridge, SIZE_MAX);
  if (s_cells.empty() || g_cells.empty()) return single_path();
  const uint32_t s_edge = m.ridge_of_cell(s_cells.back()), g_edge = m.ridge_of_cell(g_cells.back());

  // Overlay graph: the Voronoi nodes, then S and G; the chains holding the attachment edges are
  // replaced by virtual chains from the split points to their ends.
  const uint32_t nn = uint32_t(m.node_vertex.size());
  const uint32_t S = nn, G = nn + 1;
  struct Virtual {
    uint32_t from, to;
    std::vector<uint32_t> vertices;  // from the split vertex (S side) or to it (G side)
  };
  std::vector<Virtual> virt;
  const uint32_t cs = m.edge_chain[s_edge], cg = m.edge_chain[g_edge];
  const uint32_t ps = m.edge_pos[s_edge], pg = m.edge_pos[g_edge];
  const auto chain_vertex = [&m](uint32_t c, uint32_t i) {
    return m.chain_vertices[m.chains[c].first + i];
  };
  const auto piece = [&](uint32_t c, uint32_t from_pos, uint32_t to_pos) {
    std::vector<uint32_t> v;
    if (from_pos <= to_pos)
      for (uint32_t i = from_pos; i <= to_pos; ++i) v.push_back(chain_vertex(c, i));
    else
      for (uint32_t i = from_pos + 1; i-- > to_pos;) v.push_back(chain_vertex(c, i));
    return v;
  };
  const uint32_t ms = m.chains[cs].edges, mg = m.chains[cg].edges;
  virt.push_back({S, m.chains[cs].a, piece(cs, ps, 0)});
  virt.push_back({S, m.chains[cs].b, piece(cs, ps, ms)});
  virt.push_back({m.chains[cg].a, G, piece(cg, 0, pg)});
  virt.push_back({m.chains[cg].b, G, piece(cg, mg, pg)});
  if (cs == cg) virt.push_back({S, G, piece(cs, ps, pg)});
  const uint32_t nc = uint32_t(m.chains.size());
  const auto is_virtual = [nc](uint32_t id) { return id >= nc; };
  const auto length_of = [&](uint32_t id) {
    return is_virtual(id) ? double(virt[id - nc].vertices.size() - 1) : double(m.chains[id].edges);
  };
  // Out-steps of a node: (chain id, reversed) pairs, chain ids >= nc being virtual.
  struct Step {
    uint32_t chain;
    bool reversed;
    uint32_t to;
  };
  const auto steps_of = [&](uint32_t u, std::vector<Step>& out) {
    out.clear();
    if (u < nn)
      for (uint32_t i = m.adj_first[u]; i < m.adj_first[u + 1]; ++i) {
        const uint32_t c = m.adj[i] >> 1;
        if (c == cs || c == cg || !m.live[c]) continue;
        const bool rev = m.adj[i] & 1;
        out.push_back({c, rev, rev ? m.chains[c].a : m.chains[c].b});
      }
    for (uint32_t i = 0; i < virt.size(); ++i)
      if (virt[i].from == u) out.push_back({nc + i, false, virt[i].to});
  };

  // Distance to the goal over the overlay (undirected chains, virtual ones towards G).
  std::vector<double> to_goal(nn + 2, INFINITY);
  {
    std::vector<std::vector<std::pair<uint32_t, double>>> into(nn + 2);
    for (uint32_t i = 0; i < virt.size(); ++i)
      into[virt[i].to].push_back({virt[i].from, length_of(nc + i)});
    using Item = std::pair<double, uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    to_goal[G] = 0;
    open.push({0, G});
    while (!open.empty()) {
      // Not a structured binding: clang before 16 cannot capture one in the lambda below.
      const double d = open.top().first;
      const uint32_t u = open.top().second;
      open.pop();
      if (d > to_goal[u]) continue;
      const auto relax = [&](uint32_t v, double len) {
        if (d + len < to_goal[v]) {
          to_goal[v] = d + len;
          open.push({to_goal[v], v});
        }
      };
      for (const auto& [v, len] : into[u]) relax(v, len);
      if (u < nn)
        for (uint32_t i = m.adj_first[u]; i < m.adj_first[u + 1]; ++i) {
          const uint32_t c = m.adj[i] >> 1;
          if (c == cs || c == cg || !m.live[c]) continue;
          relax((m.adj[i] & 1) ? m.chains[c].a : m.chains[c].b, double(m.chains[c].edges));
        }
    }
  }
  if (!std::isfinite(to_goal[S])) return single_path();

  std::mt19937_64 rng(options.seed);
  const auto uniform = [&rng]() { return double(rng() >> 11) * 0x1.0p-53; };
  std::vector<double> log_weight(nc + virt.size(), 0.0);
  std::vector<uint32_t> visited(nn + 2, 0);
  uint32_t walk_no = 0;
  std::unordered_set<HomotopyWords::Word, detail::WordHash> classes;
  std::vector<Step> steps, walk;
  std::vector<double> score;
  std::vector<Cell> cells;
  const double scale = std::max(1.0, to_goal[S]);

  size_t idle = 0;
  Status why = Status::exhausted;
  while (true) {
    if (budget.stop(why)) break;
    if (idle >= options.max_idle_walks) {
      why = Status::exhausted;
      break;
    }
    ++idle;
    ++walk_no;
    ++result.stats.expansions;
    // One self-avoiding random walk from S to G; at a dead end it steps back (the dead node
    // stays visited), so it reaches G whenever G is reachable.
    walk.clear();
    uint32_t u = S;
    visited[S] = walk_no;
    bool reached = false;
    while (true) {
      steps_of(u, steps);
      // Scores in the log domain, relative to the best step, so that neither tiny weights nor
      // large detours underflow to an apparent dead end.
      score.clear();
      double top = -INFINITY;
      for (const Step& s : steps) {
        double l = -INFINITY;
        if (visited[s.to] != walk_no && std::isfinite(to_goal[s.to])) {
          const double detour = length_of(s.chain) + to_goal[s.to] - to_goal[u];
          l = log_weight[s.chain] - kBias * detour / scale;
        }
        score.push_back(l);
        top = std::max(top, l);
      }
      double total = 0;
      for (double& l : score) total += (l = std::isfinite(l) ? std::exp(l - top) : 0.0);
      if (total <= 0) {
        if (walk.empty()) break;
        walk.pop_back();
        u = walk.empty() ? S : walk.back().to;
        continue;
      }
      double r = uniform() * total;
      size_t pick = steps.size();
      for (size_t i = 0; i < steps.size(); ++i) {
        if (score[i] <= 0) continue;
        pick = i;  // the last positive one absorbs rounding
        if (r < score[i]) break;
        r -= score[i];
      }
      walk.push_back(steps[pick]);
      u = steps[pick].to;
      visited[u] = walk_no;
      if (u == G) {
        reached = true;
        break;
      }
    }
    if (!reached) continue;
    for (const Step& s : walk) log_weight[s.chain] += std::log(kDiscount);

    // The walk as an 8-grid cell path: start's way to the ridge, the ridge edges' free cells,
    // the goal's way from the ridge.
    cells.clear();
    bool ok = true;
    for (const Cell& c : s_cells) ok = ok && append_cell(g, cells, c);
    for (const Step& s : walk) {
      uint32_t prev = kNone;
      const auto visit = [&](uint32_t v) {
        if (prev != kNone) ok = ok && append_cell(g, cells, m.walk_cell(m.edge_between(prev, v)));
        prev = v;
      };
      if (is_virtual(s.chain)) {
        for (uint32_t v : virt[s.chain - nc].vertices) visit(v);
      } else if (const Impl::Chain& c = m.chains[s.chain]; c.bridge) {
        for (uint32_t i = 0; i < c.edges; ++i)
          ok = ok &&
               append_cell(g, cells, m.bridge_cells[c.first + (s.reversed ? c.edges - 1 - i : i)]);
      } else {
        if (!s.reversed)
          for (uint32_t i = 0; i <= c.edges; ++i) visit(m.chain_vertices[c.first + i]);
        else
          for (uint32_t i = c.edges + 1; i-- > 0;) visit(m.chain_vertices[c.first + i]);
      }
    }
    for (size_t i = g_cells.size(); i-- > 0;) ok = ok && append_cell(g, cells, g_cells[i]);
    if (!ok) continue;
    std::vector<Point> pts = to_points(cells);
    HomotopyWords::Word word = m.words.word(pts);
    if (!classes.insert(std::move(word)).second) continue;
    idle = 0;
    result.paths.push_back(
        detail::make_path(shorten_in_class(m.los, m.words, pts), budget.elapsed_ms()));
    if (int(result.paths.size()) >= options.k) {
      why = Status::k_reached;
      break;
    }
  }
  std::sort(result.paths.begin(), result.paths.end(),
            [](const Path& a, const Path& b) { return a.length < b.length; });
  result.status = why;
  result.stats.search_ms = budget.elapsed_ms();
  return result;
}

}  // namespace taut::baselines
