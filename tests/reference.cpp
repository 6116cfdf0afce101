// reference.cpp: the slow references used by the tests.
#include "reference.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <random>

namespace taut::test {

namespace {

using i128 = __int128;

struct Frac {  // num / den, den > 0
  i128 num, den;
};
bool frac_less(Frac a, Frac b) {
  return a.num * b.den < b.num * a.den;
}
bool frac_eq(Frac a, Frac b) {
  return a.num * b.den == b.num * a.den;
}

i128 floor_div(i128 a, i128 b) {
  i128 q = a / b;
  if (a % b != 0 && ((a < 0) != (b < 0))) --q;
  return q;
}

// Exact classification of the point p + t (q - p).
bool point_ok(const Grid& g, Point p, Point q, Frac t) {
  const i128 xn = i128(p.x) * t.den + t.num * (q.x - p.x);  // x = xn / t.den
  const i128 yn = i128(p.y) * t.den + t.num * (q.y - p.y);
  const bool xline = xn % (2 * t.den) == 0, yline = yn % (2 * t.den) == 0;
  const int cx = int(floor_div(xn, 2 * t.den)), cy = int(floor_div(yn, 2 * t.den));
  if (xline && yline) return !g.is_blocked_vertex(cx, cy);
  if (xline) return !(g.blocked(cx - 1, cy) && g.blocked(cx, cy));
  if (yline) return !(g.blocked(cx, cy - 1) && g.blocked(cx, cy));
  return !g.blocked(cx, cy);
}

}  // namespace

bool legal_reference(const Grid& grid, Point p, Point q) {
  const int64_t dx = q.x - p.x, dy = q.y - p.y;
  std::vector<Frac> ts{{0, 1}, {1, 1}};
  auto add_crossings = [&](int64_t from, int64_t d) {
    if (d == 0) return;
    const int64_t lo = std::min(from, from + d), hi = std::max(from, from + d);
    for (int64_t line = (lo + 1) / 2 * 2; line <= hi; line += 2) {
      if (line < lo) continue;
      Frac t{line - from, d};
      if (t.den < 0) t = {-t.num, -t.den};
      ts.push_back(t);
    }
  };
  add_crossings(p.x, dx);
  add_crossings(p.y, dy);
  std::sort(ts.begin(), ts.end(), frac_less);
  ts.erase(std::unique(ts.begin(), ts.end(), frac_eq), ts.end());
  for (size_t i = 0; i < ts.size(); ++i) {
    if (!point_ok(grid, p, q, ts[i])) return false;
    if (i + 1 < ts.size()) {
      const Frac mid{ts[i].num * ts[i + 1].den + ts[i + 1].num * ts[i].den,
                     2 * ts[i].den * ts[i + 1].den};
      if (!point_ok(grid, p, q, mid)) return false;
    }
  }
  return true;
}

TangentGraph build_reference(const Grid& grid) {
  std::vector<Node> nodes = convex_corners(grid);
  const LineOfSight los(grid);
  std::vector<std::vector<NodeId>> adj(nodes.size());
  for (size_t u = 0; u < nodes.size(); ++u)
    for (size_t v = u + 1; v < nodes.size(); ++v) {
      const Point d = nodes[v].point() - nodes[u].point();
      if (!tangent_direction(nodes[u].quadrant, d) || !tangent_direction(nodes[v].quadrant, d))
        continue;
      if (!los.legal(nodes[u].point(), nodes[v].point())) continue;
      adj[u].push_back(NodeId(v));
      adj[v].push_back(NodeId(u));
    }
  return TangentGraph::from_adjacency(grid, std::move(nodes), adj);
}

std::vector<std::pair<NodeId, NodeId>> edge_list(const TangentGraph& g) {
  std::vector<std::pair<NodeId, NodeId>> out;
  for (NodeId u = 0; u < g.node_count(); ++u)
    for (NodeId v : g.neighbours(u))
      if (u < v) out.emplace_back(u, v);
  std::sort(out.begin(), out.end());
  return out;
}

Grid random_grid(int width, int height, double density, unsigned seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution blocked(density);
  Grid g(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (blocked(rng)) g.set_blocked(x, y, true);
  return g;
}

Grid grid_from_rows(const std::vector<std::string>& rows) {
  Grid g(int(rows.at(0).size()), int(rows.size()));
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const char c = rows[y].at(x);
      if (c == '@' || c == 'O' || c == 'T' || c == 'W' || c == '#') g.set_blocked(x, y, true);
    }
  return g;
}

std::vector<Cell> obstacle_cells(const Grid& g, Cell c) {
  std::vector<Cell> out, todo{c};
  std::vector<uint8_t> seen(size_t(g.width()) * size_t(g.height()), 0);
  seen[size_t(c.y) * size_t(g.width()) + size_t(c.x)] = 1;
  while (!todo.empty()) {
    const Cell a = todo.back();
    todo.pop_back();
    out.push_back(a);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Cell b{a.x + dx, a.y + dy};
        if (!g.in_bounds(b) || !g.blocked(b)) continue;
        uint8_t& s = seen[size_t(b.y) * size_t(g.width()) + size_t(b.x)];
        if (!s) {
          s = 1;
          todo.push_back(b);
        }
      }
  }
  return out;
}

VisibilityGraph::VisibilityGraph(const Grid& grid) : los_(grid) {
  for (int vy = 0; vy <= grid.height(); ++vy)
    for (int vx = 0; vx <= grid.width(); ++vx)
      if (grid.is_convex_corner(vx, vy)) pts_.push_back(vertex_point(vx, vy));
  adj_.resize(pts_.size());
  for (uint32_t a = 0; a < pts_.size(); ++a)
    for (uint32_t b = a + 1; b < pts_.size(); ++b)
      if (los_.legal(pts_[a], pts_[b])) {
        adj_[a].push_back(b);
        adj_[b].push_back(a);
      }
}

double VisibilityGraph::shortest(Cell start, Cell goal) const {
  const Point s = centre_point(start), g = centre_point(goal);
  if (los_.legal(s, g)) return map_length(s, g);
  const size_t n = pts_.size();
  std::vector<double> to_goal(n, -1);
  for (size_t i = 0; i < n; ++i)
    if (los_.legal(pts_[i], g)) to_goal[i] = map_length(pts_[i], g);
  std::vector<double> dist(n, INFINITY);
  using Item = std::pair<double, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (uint32_t i = 0; i < n; ++i)
    if (los_.legal(s, pts_[i])) {
      dist[i] = map_length(s, pts_[i]);
      open.push({dist[i], i});
    }
  double best = INFINITY;
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    if (d > dist[u]) continue;
    if (d >= best) break;
    if (to_goal[u] >= 0) best = std::min(best, d + to_goal[u]);
    for (uint32_t v : adj_[u]) {
      const double nd = d + map_length(pts_[u], pts_[v]);
      if (nd < dist[v]) {
        dist[v] = nd;
        open.push({nd, v});
      }
    }
  }
  return best;
}

}  // namespace taut::test
