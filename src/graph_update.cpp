// graph_update.cpp: the tangent graph of a changed map from the graph before the change
// (docs/dynamic.md gives the argument why every edge it does not look at is unchanged).
#include "taut/graph_update.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "angle_order.hpp"

namespace taut {

namespace {

constexpr NodeId kNone = std::numeric_limits<NodeId>::max();

// A rectangle of cells [x0, x1] x [y0, y1] (inclusive) holding changed cells.
struct Area {
  int x0, y0, x1, y1;
  bool freed = false;  // some cell in it became free
  // The closed rectangle in doubled coordinates.
  int64_t X0() const { return 2 * int64_t{x0}; }
  int64_t Y0() const { return 2 * int64_t{y0}; }
  int64_t X1() const { return 2 * int64_t{x1} + 2; }
  int64_t Y1() const { return 2 * int64_t{y1} + 2; }
  // Grid vertex (vx, vy) is a vertex of the closed rectangle (on it or inside).
  bool has_vertex(int vx, int vy) const {
    return vx >= x0 && vx <= x1 + 1 && vy >= y0 && vy <= y1 + 1;
  }
  // The closed segment pq meets the closed rectangle: the boxes overlap and the rectangle's
  // corners are not all strictly on one side of the line (exact, integers).
  bool touches(Point p, Point q) const {
    if (std::max(p.x, q.x) < X0() || std::min(p.x, q.x) > X1() || std::max(p.y, q.y) < Y0() ||
        std::min(p.y, q.y) > Y1())
      return false;
    const int a = orient(p, q, {X0(), Y0()}), b = orient(p, q, {X1(), Y0()}),
              c = orient(p, q, {X0(), Y1()}), d = orient(p, q, {X1(), Y1()});
    return !((a > 0 && b > 0 && c > 0 && d > 0) || (a < 0 && b < 0 && c < 0 && d < 0));
  }
};

// Groups changed cells into rectangles: the bounding box of the changes in each 16 x 16 tile,
// then boxes closer than one cell merged until none are. Rectangles that are not merged are at
// least one cell apart, so their vertex sets are disjoint.
std::vector<Area> group_changes(const std::vector<std::pair<Cell, bool>>& changes) {
  constexpr int kTile = 16;
  constexpr size_t kMaxAreas = 64;  // more: one box around all (the scans per area add up)
  std::vector<Area> areas;
  std::map<std::pair<int, int>, size_t> tiles;  // tile -> index in areas
  for (const auto& [c, freed] : changes) {
    const auto [it, fresh] = tiles.try_emplace({c.x / kTile, c.y / kTile}, areas.size());
    if (fresh) {
      areas.push_back({c.x, c.y, c.x, c.y, freed});
      continue;
    }
    Area& a = areas[it->second];
    a.x0 = std::min(a.x0, c.x);
    a.y0 = std::min(a.y0, c.y);
    a.x1 = std::max(a.x1, c.x);
    a.y1 = std::max(a.y1, c.y);
    a.freed = a.freed || freed;
  }
  if (areas.size() > kMaxAreas) {
    Area all = areas[0];
    for (const Area& a : areas)
      all = {std::min(all.x0, a.x0), std::min(all.y0, a.y0), std::max(all.x1, a.x1),
             std::max(all.y1, a.y1), all.freed || a.freed};
    return {all};
  }
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t i = 0; i < areas.size() && !merged; ++i)
      for (size_t j = i + 1; j < areas.size(); ++j) {
        Area& a = areas[i];
        const Area& b = areas[j];
        if (a.x0 - 1 <= b.x1 + 1 && b.x0 - 1 <= a.x1 + 1 && a.y0 - 1 <= b.y1 + 1 &&
            b.y0 - 1 <= a.y1 + 1) {
          a = {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1),
               std::max(a.y1, b.y1), a.freed || b.freed};
          areas.erase(areas.begin() + std::ptrdiff_t(j));
          merged = true;
          break;
        }
      }
  }
  return areas;
}

}  // namespace

// Assembles the updated graph; a friend of TangentGraph.
class GraphUpdater {
 public:
  static TangentGraph run(const TangentGraph& old, const Grid& grid,
                          const std::vector<std::pair<Cell, bool>>& changes, UpdateStats& stats);
};

TangentGraph GraphUpdater::run(const TangentGraph& old, const Grid& grid,
                               const std::vector<std::pair<Cell, bool>>& changes,
                               UpdateStats& stats) {
  const std::vector<Area> areas = group_changes(changes);
  stats.changed_cells = changes.size();
  stats.areas = areas.size();
  TangentGraph g;
  g.init_geometry(grid);
  const auto in_area = [&](int vx, int vy) {
    for (const Area& a : areas)
      if (a.has_vertex(vx, vy)) return true;
    return false;
  };

  // ---- nodes: the old corners away from the areas, and the corners at the areas now ----
  std::vector<Node> fresh;  // corners at the areas, row-major
  for (const Area& a : areas)
    for (int vy = a.y0; vy <= a.y1 + 1; ++vy)
      for (int vx = a.x0; vx <= a.x1 + 1; ++vx)
        if (grid.is_convex_corner(vx, vy)) fresh.push_back({vx, vy, corner_quadrant(grid, vx, vy)});
  std::sort(fresh.begin(), fresh.end(), [](const Node& a, const Node& b) {
    return a.vy != b.vy ? a.vy < b.vy : a.vx < b.vx;
  });
  const size_t n0 = old.nodes_.size();
  std::vector<NodeId> to_new(n0, kNone);
  std::vector<NodeId> to_old;  // per new node, or kNone
  std::vector<uint8_t> at_area;  // per new node: one of the fresh corners
  g.nodes_.reserve(n0 + fresh.size());
  to_old.reserve(n0 + fresh.size());
  at_area.reserve(n0 + fresh.size());
  {
    size_t f = 0;
    const auto flush_fresh_before = [&](const Node* limit) {
      while (f < fresh.size() &&
             (!limit || fresh[f].vy < limit->vy ||
              (fresh[f].vy == limit->vy && fresh[f].vx < limit->vx))) {
        g.nodes_.push_back(fresh[f++]);
        to_old.push_back(kNone);
        at_area.push_back(1);
      }
    };
    for (size_t u = 0; u < n0; ++u) {
      const Node& nu = old.nodes_[u];
      if (in_area(nu.vx, nu.vy)) continue;
      flush_fresh_before(&nu);
      to_new[u] = NodeId(g.nodes_.size());
      g.nodes_.push_back(nu);
      to_old.push_back(NodeId(u));
      at_area.push_back(0);
    }
    flush_fresh_before(nullptr);
  }
  // Old corners at the areas that are still the same corner keep their old list for comparison.
  for (size_t u = 0; u < n0; ++u) {
    const Node& nu = old.nodes_[u];
    if (to_new[u] != kNone || !in_area(nu.vx, nu.vy)) continue;
    const int64_t v = g.node_at(nu.vx, nu.vy);
    if (v >= 0 && g.nodes_[size_t(v)].quadrant == nu.quadrant) {
      to_new[u] = NodeId(v);
      to_old[size_t(v)] = NodeId(u);
    }
  }
  const size_t n = g.nodes_.size();

  // ---- edge changes: (a, b) pairs of new ids, both directions ----
  std::vector<std::pair<NodeId, NodeId>> removed, added;
  std::vector<uint8_t> touched(n, 0);  // a list that may have changed
  // Old edges through an area between corners away from the areas: dropped when the area has
  // freed cells (the cone scans below find them again if they are still edges), else kept when
  // still legal (blocking cells adds no legal segment and leaves the ends' quadrants).
  for (size_t u = 0; u < n0; ++u) {
    const NodeId nu = to_new[u];
    const bool u_area = nu == kNone || at_area[nu];
    const Point pu = old.nodes_[u].point();
    for (EdgeId e = old.offsets_[u]; e < old.offsets_[u + 1]; ++e) {
      const NodeId v = old.targets_[e];
      if (v < u) continue;
      const NodeId nv = to_new[v];
      const bool v_area = nv == kNone || at_area[nv];
      if (u_area || v_area) {  // the scans from the area corners decide
        if (!u_area) touched[nu] = 1;
        if (!v_area) touched[nv] = 1;
        continue;
      }
      const Point pv = old.nodes_[v].point();
      bool through = false, through_freed = false;
      for (const Area& a : areas)
        if (a.touches(pu, pv)) {
          through = true;
          through_freed = through_freed || a.freed;
        }
      if (!through) continue;
      ++stats.checked_edges;
      if (through_freed || !g.los_.legal(pu, pv)) {
        removed.push_back({nu, nv});
        removed.push_back({nv, nu});
        touched[nu] = touched[nv] = 1;
      }
    }
  }
  VisibilityScanner::ScanBuffer buf;
  const VisibilityScanner& scanner = g.scanner_;
  // Every direction from the corners at the areas (the tangent ones: the two side quadrants of
  // the blocked cell, their axes included, and both horizontal rays).
  for (NodeId u = 0; u < n; ++u) {
    if (!at_area[u]) continue;
    ++stats.rescanned_nodes;
    touched[u] = 1;
    const Point pu = g.nodes_[u].point();
    const int t = g.nodes_[u].quadrant.type();
    const auto visit = [&](int vx, int vy) {
      const int64_t w = g.node_at(vx, vy);
      if (w < 0 || NodeId(w) == u) return;
      const Point d = vertex_point(vx, vy) - pu;
      if (!tangent_direction(g.nodes_[u].quadrant, d) ||
          !tangent_direction(g.nodes_[size_t(w)].quadrant, d))
        return;
      added.push_back({u, NodeId(w)});
      if (!at_area[size_t(w)]) {  // an area corner's own scan adds the other direction
        added.push_back({NodeId(w), u});
        touched[size_t(w)] = 1;
      }
    };
    scanner.scan_quadrant(pu, -t, 1, true, buf, visit);
    scanner.scan_quadrant(pu, t, -1, true, buf, visit);
    scanner.scan_horizontal(pu, 1, visit);
    scanner.scan_horizontal(pu, -1, visit);
  }
  // The other corners toward each area with freed cells: the edges through it now.
  const int64_t W2 = 2 * int64_t{grid.width()}, H2 = 2 * int64_t{grid.height()};
  for (const Area& a : areas) {
    if (!a.freed) continue;
    for (NodeId u = 0; u < n; ++u) {
      if (at_area[u]) continue;
      ++stats.cone_scans;
      const Node& nu = g.nodes_[u];
      const Point pu = nu.point();
      const auto visit = [&](int vx, int vy) {
        const int64_t w = g.node_at(vx, vy);
        if (w < 0 || NodeId(w) == u || at_area[size_t(w)]) return;
        const Point pw = vertex_point(vx, vy), d = pw - pu;
        if (!a.touches(pu, pw) || !tangent_direction(nu.quadrant, d) ||
            !tangent_direction(g.nodes_[size_t(w)].quadrant, d))
          return;
        added.push_back({u, NodeId(w)});
        added.push_back({NodeId(w), u});
        touched[u] = touched[size_t(w)] = 1;
      };
      const int t = nu.quadrant.type();
      for (const int sy : {1, -1}) {
        const int sx = -t * sy;  // the side quadrants (-t, +1) and (t, -1)
        // The area and the source in the quadrant's canonical frame (dx >= 0, dy > 0).
        const int64_t x0 = sx > 0 ? pu.x : W2 - pu.x, y0 = sy > 0 ? pu.y : H2 - pu.y;
        const int64_t ax0 = sx > 0 ? a.X0() : W2 - a.X1(), ax1 = sx > 0 ? a.X1() : W2 - a.X0();
        const int64_t ay0 = sy > 0 ? a.Y0() : H2 - a.Y1(), ay1 = sy > 0 ? a.Y1() : H2 - a.Y0();
        if (ay1 <= y0 || ax1 < x0) continue;  // no point of the area in this quadrant
        // Slopes dx/dy over the area's part in the quadrant: smallest at the least dx and the
        // largest dy, largest at the largest dx and the least dy (infinite at dy = 0).
        const VisibilityScanner::Slope lo{std::max<int64_t>(ax0 - x0, 0), ay1 - y0};
        const VisibilityScanner::Slope hi =
            ay0 - y0 <= 0 ? VisibilityScanner::Slope{1, 0}
                          : VisibilityScanner::Slope{ax1 - x0, ay0 - y0};
        scanner.scan_cone(pu, sx, sy, lo, hi, buf, visit);
      }
      if (pu.y >= a.Y0() && pu.y <= a.Y1()) {
        if (a.X1() > pu.x) scanner.scan_horizontal(pu, 1, visit);
        if (a.X0() < pu.x) scanner.scan_horizontal(pu, -1, visit);
      }
    }
  }

  // ---- the new lists of the touched nodes; unchanged ones are not "changed" ----
  std::sort(removed.begin(), removed.end());
  std::sort(added.begin(), added.end());
  std::vector<uint8_t> changed(n, 0);
  std::vector<std::vector<NodeId>> lists(n);  // only for changed nodes
  std::vector<NodeId> ids;
  for (NodeId u = 0; u < n; ++u) {
    if (!touched[u]) continue;
    ids.clear();
    const NodeId ou = to_old[u];
    if (ou != kNone && !at_area[u])
      for (EdgeId e = old.offsets_[ou]; e < old.offsets_[ou + 1]; ++e) {
        const NodeId v = to_new[old.targets_[e]];
        if (v != kNone && !at_area[v]) ids.push_back(v);
      }
    std::sort(ids.begin(), ids.end());
    const auto rb = std::lower_bound(removed.begin(), removed.end(), std::pair{u, NodeId{0}});
    auto re = rb;
    while (re != removed.end() && re->first == u) ++re;
    if (rb != re) {
      std::vector<NodeId> rest;
      rest.reserve(ids.size());
      auto r = rb;
      for (NodeId v : ids) {
        while (r != re && r->second < v) ++r;
        if (r != re && r->second == v) continue;
        rest.push_back(v);
      }
      ids.swap(rest);
    }
    for (auto it = std::lower_bound(added.begin(), added.end(), std::pair{u, NodeId{0}});
         it != added.end() && it->first == u; ++it)
      ids.push_back(it->second);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    const Point pu = g.nodes_[u].point();
    const AngleLess order{-g.nodes_[u].quadrant.dir()};
    std::sort(ids.begin(), ids.end(), [&](NodeId a, NodeId b) {
      return order.list_less(g.nodes_[a].point() - pu, g.nodes_[b].point() - pu);
    });
    bool same = ou != kNone && old.nodes_[ou].quadrant == g.nodes_[u].quadrant &&
                old.offsets_[ou + 1] - old.offsets_[ou] == ids.size();
    for (size_t i = 0; same && i < ids.size(); ++i)
      same = to_new[old.targets_[old.offsets_[ou] + i]] == ids[i];
    if (same) continue;
    changed[u] = 1;
    lists[u] = ids;
    ++stats.changed_lists;
  }

  // ---- the arrays: unchanged lists copied (ids mapped, successor ranges and reverses shifted
  // by their list's move), changed ones written and their edges' ranges derived ----
  g.offsets_.assign(n + 1, 0);
  for (NodeId u = 0; u < n; ++u) {
    const uint64_t deg = changed[u] ? lists[u].size()
                                    : uint64_t{old.offsets_[to_old[u] + 1] - old.offsets_[to_old[u]]};
    const uint64_t end = uint64_t{g.offsets_[u]} + deg;
    if (end > std::numeric_limits<EdgeId>::max())
      throw GraphTooLarge(n, end, 0, true);
    g.offsets_[u + 1] = EdgeId(end);
  }
  const size_t m = g.offsets_[n];
  g.targets_.resize(m);
  g.lengths_.resize(m);
  g.succ_.resize(2 * m);
  g.reverse_.resize(m);
  // How far node v's list moved (new start minus old start), for unchanged lists.
  std::vector<int64_t> shift(n, 0);
  for (NodeId v = 0; v < n; ++v)
    if (!changed[v]) shift[v] = int64_t{g.offsets_[v]} - int64_t{old.offsets_[to_old[v]]};
  for (NodeId u = 0; u < n; ++u) {
    EdgeId e = g.offsets_[u];
    if (changed[u]) {
      const Point pu = g.nodes_[u].point();
      for (NodeId v : lists[u]) {
        g.targets_[e] = v;
        const Point d = g.nodes_[v].point() - pu;
        g.lengths_[e] = 0.5 * std::sqrt(double(dot(d, d)));
        ++e;
      }
      continue;
    }
    const NodeId ou = to_old[u];
    for (EdgeId oe = old.offsets_[ou]; oe < old.offsets_[ou + 1]; ++oe, ++e) {
      const NodeId v = to_new[old.targets_[oe]];
      g.targets_[e] = v;
      g.lengths_[e] = old.lengths_[oe];
      if (changed[v]) continue;  // set from v's side below
      const int64_t s = shift[v];
      g.succ_[2 * size_t{e}] = EdgeId(int64_t{old.succ_[2 * size_t{oe}]} + s);
      g.succ_[2 * size_t{e} + 1] = EdgeId(int64_t{old.succ_[2 * size_t{oe} + 1]} + s);
      g.reverse_[e] = EdgeId(int64_t{old.reverse_[oe]} + s);
    }
  }
  // Every edge at a changed list, both directions: its reverse found in the other end's list
  // by the lists' angular order, its successor range from the new lists.
  for (NodeId v = 0; v < n; ++v) {
    if (!changed[v]) continue;
    const Point pv = g.nodes_[v].point();
    for (EdgeId e = g.offsets_[v]; e < g.offsets_[v + 1]; ++e) {
      const NodeId u = g.targets_[e];
      const Point pu = g.nodes_[u].point(), d = pv - pu;
      const AngleLess order{-g.nodes_[u].quadrant.dir()};
      EdgeId lo = g.offsets_[u], hi = g.offsets_[u + 1];
      while (lo < hi) {
        const EdgeId mid = lo + (hi - lo) / 2;
        if (order.list_less(g.nodes_[g.targets_[mid]].point() - pu, d))
          lo = mid + 1;
        else
          hi = mid;
      }
      if (lo == g.offsets_[u + 1] || g.targets_[lo] != v)
        throw std::logic_error("graph update: an edge without its reverse");
      g.reverse_[e] = lo;
      g.reverse_[lo] = e;
      const auto [b, en] = g.taut_range(pu, v);
      g.succ_[2 * size_t{lo}] = b;
      g.succ_[2 * size_t{lo} + 1] = en;
      const auto [b2, en2] = g.taut_range(pv, u);
      g.succ_[2 * size_t{e}] = b2;
      g.succ_[2 * size_t{e} + 1] = en2;
    }
  }
  return g;
}

void diff_maps(const Grid& from, const Grid& to, std::vector<Cell>& blocked,
               std::vector<Cell>& freed) {
  if (from.width() != to.width() || from.height() != to.height())
    throw std::invalid_argument("the maps differ in size: " + std::to_string(from.width()) + "x" +
                                std::to_string(from.height()) + " and " +
                                std::to_string(to.width()) + "x" + std::to_string(to.height()));
  blocked.clear();
  freed.clear();
  const BitPlane& a = from.cells();
  const BitPlane& b = to.cells();
  for (int y = 0; y < from.height(); ++y) {
    const uint64_t* ra = a.row_words(y);
    const uint64_t* rb = b.row_words(y);
    for (size_t w = 0; w < a.stride(); ++w) {
      for (uint64_t x = ra[w] ^ rb[w]; x; x &= x - 1) {
        const int c = int(w * 64) + std::countr_zero(x) - 1;
        if (c < 0 || c >= from.width()) continue;  // the margin
        (b.get(c, y) ? blocked : freed).push_back({c, y});
      }
    }
  }
}

TangentGraph update_graph(const TangentGraph& graph, std::span<const Cell> blocked,
                          std::span<const Cell> freed, UpdateStats* stats) {
  const Grid& old = graph.grid();
  Grid grid = old;
  std::vector<std::pair<Cell, bool>> changes;  // (cell, freed)
  const auto check = [&](Cell c) {
    if (!old.in_bounds(c))
      throw std::invalid_argument("cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) +
                                  ") is outside the " + std::to_string(old.width()) + "x" +
                                  std::to_string(old.height()) + " map");
  };
  const auto row_major = [](Cell a, Cell b) { return a.y != b.y ? a.y < b.y : a.x < b.x; };
  std::vector<Cell> listed(blocked.begin(), blocked.end());
  std::sort(listed.begin(), listed.end(), row_major);
  for (const Cell c : blocked) {
    check(c);
    if (!grid.blocked(c)) {
      grid.set_blocked(c.x, c.y, true);
      changes.push_back({c, false});
    }
  }
  for (const Cell c : freed) {
    check(c);
    if (std::binary_search(listed.begin(), listed.end(), c, row_major))
      throw std::invalid_argument("cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) +
                                  ") is listed as blocked and as freed");
    if (grid.blocked(c)) {
      grid.set_blocked(c.x, c.y, false);
      changes.push_back({c, true});
    }
  }
  UpdateStats local;
  UpdateStats& s = stats ? *stats : local;
  s = {};
  if (changes.empty()) return graph;
  return GraphUpdater::run(graph, grid, changes, s);
}

std::string graph_difference(const TangentGraph& a, const TangentGraph& b) {
  if (!(a.grid() == b.grid())) return "the maps differ";
  if (a.node_count() != b.node_count())
    return std::to_string(a.node_count()) + " nodes against " + std::to_string(b.node_count());
  const auto at = [&](NodeId u) {
    const Node& nu = a.node(u);
    return "node " + std::to_string(u) + " (" + std::to_string(nu.vx) + "," +
           std::to_string(nu.vy) + ")";
  };
  for (NodeId u = 0; u < a.node_count(); ++u) {
    if (!(a.node(u) == b.node(u))) return at(u) + " differs";
    if (a.first_edge(u) != b.first_edge(u) || a.end_edge(u) != b.end_edge(u))
      return at(u) + ": edges " + std::to_string(a.first_edge(u)) + ".." +
             std::to_string(a.end_edge(u)) + " against " + std::to_string(b.first_edge(u)) +
             ".." + std::to_string(b.end_edge(u));
    for (EdgeId e = a.first_edge(u); e < a.end_edge(u); ++e) {
      const std::string edge = at(u) + ", edge " + std::to_string(e);
      if (a.target(e) != b.target(e))
        return edge + ": target " + std::to_string(a.target(e)) + " against " +
               std::to_string(b.target(e));
      if (a.succ_begin(e) != b.succ_begin(e) || a.succ_end(e) != b.succ_end(e))
        return edge + ": successors " + std::to_string(a.succ_begin(e)) + ".." +
               std::to_string(a.succ_end(e)) + " against " + std::to_string(b.succ_begin(e)) +
               ".." + std::to_string(b.succ_end(e));
      if (a.reverse(e) != b.reverse(e)) return edge + ": reverse differs";
      if (a.length(e) != b.length(e)) return edge + ": length differs";
    }
  }
  return {};
}

TangentGraph update_graph(const TangentGraph& graph, const Grid& new_grid, UpdateStats* stats) {
  std::vector<Cell> blocked, freed;
  diff_maps(graph.grid(), new_grid, blocked, freed);
  return update_graph(graph, blocked, freed, stats);
}

}  // namespace taut
