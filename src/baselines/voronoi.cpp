// voronoi.cpp: the brushfire Voronoi graph of RHCF (voronoi.hpp), built in seven steps: the
// obstacle pieces, the brushfire labels, the ridges, the nodes (with the bridges between ridge
// components), the chains, the adjacency, and the pruning of dead ends.
#include "voronoi.hpp"

#include <algorithm>
#include <queue>
#include <unordered_map>

#include "common.hpp"

namespace taut::baselines::detail {

VoronoiGraph::VoronoiGraph(const Grid& g) : w(g.width()), h(g.height()), grid_(&g) {
  label_pieces();
  brushfire();
  mark_ridges();
  const std::vector<Bridge> bridges = place_nodes();
  trace_chains(bridges);
  build_adjacency();
  prune_dead_ends();
}

void VoronoiGraph::label_pieces() {
  const Grid& g = *grid_;
  const int pw = w + 2;
  const size_t n = size_t(pw) * size_t(h + 2);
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
}

void VoronoiGraph::brushfire() {
  const Grid& g = *grid_;
  const int pw = w + 2;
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
}

void VoronoiGraph::mark_ridges() {
  const Grid& g = *grid_;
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
}

std::vector<VoronoiGraph::Bridge> VoronoiGraph::place_nodes() {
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
  return bridges;
}

void VoronoiGraph::trace_chains(const std::vector<Bridge>& bridges) {
  const size_t edges = ridge.size();
  uint32_t around[4];
  // Chains: from every node along every unvisited ridge edge until the next node; then the
  // closed loops without a junction, each given a node of its own.
  edge_chain.assign(edges, kNoId);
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
      if (edge_chain[around[k]] == kNoId) walk_chain(v, around[k]);
  }
  for (uint32_t e = 0; e < edges; ++e) {
    if (!ridge[e] || edge_chain[e] != kNoId) continue;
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
}

void VoronoiGraph::build_adjacency() {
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
}

void VoronoiGraph::prune_dead_ends() {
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
std::vector<VoronoiGraph::Bridge> VoronoiGraph::find_bridges() const {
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
  std::vector<uint32_t> seed(cells, kNoId), parent(cells, kNoId), depth(cells, 0);
  std::vector<uint32_t> queue;
  const auto cidx = [this](Cell c) { return uint32_t(c.y) * uint32_t(w) + uint32_t(c.x); };
  for (uint32_t e = 0; e < ridge.size(); ++e) {
    if (!ridge[e]) continue;
    const auto [c1, c2] = edge_cells(e);
    for (const Cell c : {c1, c2})
      if (!grid_->blocked(c) && seed[cidx(c)] == kNoId) {
        seed[cidx(c)] = first_vertex(e);
        queue.push_back(cidx(c));
      }
  }
  for (size_t i = 0; i < queue.size(); ++i) {
    const uint32_t c = queue[i];
    const int x = int(c % uint32_t(w)), y = int(c / uint32_t(w));
    for (int d = 0; d < 4; ++d) {
      const int nx = x + kStepX[d], ny = y + kStepY[d];
      if (grid_->blocked(nx, ny)) continue;
      const uint32_t n = cidx({nx, ny});
      if (seed[n] != kNoId) continue;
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
    if (seed[c] == kNoId) continue;
    const int x = int(c % uint32_t(w)), y = int(c / uint32_t(w));
    for (const Cell nb : {Cell{x + 1, y}, Cell{x, y + 1}}) {
      if (grid_->blocked(nb)) continue;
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
    for (uint32_t c = m.c; c != kNoId; c = parent[c])
      br.cells.push_back({int(c % uint32_t(w)), int(c / uint32_t(w))});
    std::reverse(br.cells.begin(), br.cells.end());
    for (uint32_t c = m.d; c != kNoId; c = parent[c])
      br.cells.push_back({int(c % uint32_t(w)), int(c / uint32_t(w))});
    out.push_back(std::move(br));
  }
  return out;
}

}  // namespace taut::baselines::detail
