// rhcf.cpp: RHCF's query on the Voronoi graph (voronoi.hpp): start and goal attached to the
// nearest ridge, the overlay that splits the chains they join and its distances to the goal,
// the random walks, and each walk as a cell path in a new class.
#include "rhcf.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <random>
#include <unordered_set>

#include "common.hpp"
#include "taut/geometry.hpp"
#include "taut/homotopy.hpp"
#include "voronoi.hpp"
#include "word_table.hpp"

namespace taut::baselines {

using detail::kNoId;
using detail::kStepX;
using detail::kStepY;
using detail::VoronoiGraph;

struct Rhcf::Impl {
  explicit Impl(const Grid& g) : grid(g), words(grid), los(grid), regions(grid), voronoi(grid) {}
  Grid grid;
  HomotopyWords words;
  LineOfSight los;
  Regions regions;
  VoronoiGraph voronoi;  // refers to `grid`
};

Rhcf::Rhcf(const Grid& grid) : impl_(std::make_unique<Impl>(grid)) {}
Rhcf::~Rhcf() = default;
Rhcf::Rhcf(Rhcf&&) noexcept = default;
Rhcf& Rhcf::operator=(Rhcf&&) noexcept = default;
const Grid& Rhcf::grid() const {
  return impl_->grid;
}
size_t Rhcf::node_count() const {
  return impl_->voronoi.live_nodes;
}

size_t Rhcf::edge_count() const {
  return impl_->voronoi.live_chains;
}

namespace {

// Goal bias of a walk step: a step that adds a detour (its length plus the remaining distance,
// minus the distance before it) of a tenth of the start-goal distance is e^-4 times as likely as
// a step on a shortest route. Each use multiplies an edge's weight by kDiscount. (Tuned on the
// city maps: weaker bias or stronger discount give longer paths, not more classes.)
constexpr double kBias = 40.0;
constexpr double kDiscount = 0.8;

// Breadth-first search over 8-grid steps from `from` until `done(cell)`; the cell path from
// `from` to the first such cell, or empty when none is reached within `max_cells` cells.
template <class Done>
std::vector<Cell> grid_bfs(const Grid& g, Cell from, Done done, size_t max_cells) {
  std::vector<Cell> order{from};
  std::vector<uint32_t> parent{kNoId};
  std::unordered_set<uint64_t> seen{uint64_t(uint32_t(from.y)) << 32 | uint32_t(from.x)};
  for (size_t i = 0; i < order.size() && order.size() <= max_cells; ++i) {
    const Cell c = order[i];
    if (done(c)) {
      std::vector<Cell> path;
      for (uint32_t j = uint32_t(i); j != kNoId; j = parent[j]) path.push_back(order[j]);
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

// A step of a walk: along chain `chain` (reversed: from its end b to a) to node `to`.
struct Step {
  uint32_t chain;
  bool reversed;
  uint32_t to;
};

// The query's graph: the Voronoi nodes, then S and G; the chains holding the attachment edges are
// replaced by virtual chains (ids from the graph's chain count on) from the split points to their
// ends; and every node's distance to G over it.
class Overlay {
  const VoronoiGraph& m_;

 public:
  Overlay(const VoronoiGraph& m, uint32_t s_edge, uint32_t g_edge)
      : m_(m),
        nn(uint32_t(m.node_vertex.size())),
        S(nn),
        G(nn + 1),
        nc_(uint32_t(m.chains.size())),
        cs_(m.edge_chain[s_edge]),
        cg_(m.edge_chain[g_edge]) {
    const uint32_t ps = m.edge_pos[s_edge], pg = m.edge_pos[g_edge];
    const uint32_t ms = m.chains[cs_].edges, mg = m.chains[cg_].edges;
    virt_.push_back({S, m.chains[cs_].a, piece(cs_, ps, 0)});
    virt_.push_back({S, m.chains[cs_].b, piece(cs_, ps, ms)});
    virt_.push_back({m.chains[cg_].a, G, piece(cg_, 0, pg)});
    virt_.push_back({m.chains[cg_].b, G, piece(cg_, mg, pg)});
    if (cs_ == cg_) virt_.push_back({S, G, piece(cs_, ps, pg)});
    goal_distances();
  }

  const uint32_t nn, S, G;

  bool is_virtual(uint32_t id) const { return id >= nc_; }
  // The vertices of a virtual chain, from S's split vertex or to G's.
  const std::vector<uint32_t>& virtual_vertices(uint32_t id) const {
    return virt_[id - nc_].vertices;
  }
  double length_of(uint32_t id) const {
    return is_virtual(id) ? double(virt_[id - nc_].vertices.size() - 1)
                          : double(m_.chains[id].edges);
  }
  size_t chain_ids() const { return nc_ + virt_.size(); }
  double to_goal(uint32_t u) const { return to_goal_[u]; }
  // The steps out of node u.
  void steps_of(uint32_t u, std::vector<Step>& out) const {
    out.clear();
    if (u < nn)
      for (uint32_t i = m_.adj_first[u]; i < m_.adj_first[u + 1]; ++i) {
        const uint32_t c = m_.adj[i] >> 1;
        if (c == cs_ || c == cg_ || !m_.live[c]) continue;
        const bool rev = m_.adj[i] & 1;
        out.push_back({c, rev, rev ? m_.chains[c].a : m_.chains[c].b});
      }
    for (uint32_t i = 0; i < virt_.size(); ++i)
      if (virt_[i].from == u) out.push_back({nc_ + i, false, virt_[i].to});
  }

 private:
  struct Virtual {
    uint32_t from, to;
    std::vector<uint32_t> vertices;  // from the split vertex (S side) or to it (G side)
  };

  // The vertices of chain c from position from_pos to to_pos (either way round).
  std::vector<uint32_t> piece(uint32_t c, uint32_t from_pos, uint32_t to_pos) const {
    const auto chain_vertex = [&](uint32_t i) { return m_.chain_vertices[m_.chains[c].first + i]; };
    std::vector<uint32_t> v;
    if (from_pos <= to_pos)
      for (uint32_t i = from_pos; i <= to_pos; ++i) v.push_back(chain_vertex(i));
    else
      for (uint32_t i = from_pos + 1; i-- > to_pos;) v.push_back(chain_vertex(i));
    return v;
  }

  // Distance to the goal over the overlay (undirected chains, virtual ones towards G).
  void goal_distances() {
    to_goal_.assign(nn + 2, INFINITY);
    std::vector<std::vector<std::pair<uint32_t, double>>> into(nn + 2);
    for (uint32_t i = 0; i < virt_.size(); ++i)
      into[virt_[i].to].push_back({virt_[i].from, length_of(nc_ + i)});
    using Item = std::pair<double, uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    to_goal_[G] = 0;
    open.push({0, G});
    while (!open.empty()) {
      // Not a structured binding: clang before 16 cannot capture one in the lambda below.
      const double d = open.top().first;
      const uint32_t u = open.top().second;
      open.pop();
      if (d > to_goal_[u]) continue;
      const auto relax = [&](uint32_t v, double len) {
        if (d + len < to_goal_[v]) {
          to_goal_[v] = d + len;
          open.push({to_goal_[v], v});
        }
      };
      for (const auto& [v, len] : into[u]) relax(v, len);
      if (u < nn)
        for (uint32_t i = m_.adj_first[u]; i < m_.adj_first[u + 1]; ++i) {
          const uint32_t c = m_.adj[i] >> 1;
          if (c == cs_ || c == cg_ || !m_.live[c]) continue;
          relax((m_.adj[i] & 1) ? m_.chains[c].a : m_.chains[c].b, double(m_.chains[c].edges));
        }
    }
  }

  const uint32_t nc_, cs_, cg_;
  std::vector<Virtual> virt_;
  std::vector<double> to_goal_;
};

// The random walks over an overlay, with what they keep from one walk to the next: the
// discounted chain weights and the seeded generator.
class Walker {
 public:
  Walker(const Overlay& o, uint64_t seed)
      : o_(o),
        rng_(seed),
        log_weight_(o.chain_ids(), 0.0),
        visited_(o.nn + 2, 0),
        scale_(std::max(1.0, o.to_goal(o.S))) {}

  // One self-avoiding random walk from S to G into `walk`; at a dead end it steps back (the dead
  // node stays visited), so it reaches G whenever G is reachable. False when it did not.
  bool walk(std::vector<Step>& walk) {
    ++walk_no_;
    walk.clear();
    uint32_t u = o_.S;
    visited_[o_.S] = walk_no_;
    while (true) {
      o_.steps_of(u, steps_);
      // Scores in the log domain, relative to the best step, so that neither tiny weights nor
      // large detours underflow to an apparent dead end.
      score_.clear();
      double top = -INFINITY;
      for (const Step& s : steps_) {
        double l = -INFINITY;
        if (visited_[s.to] != walk_no_ && std::isfinite(o_.to_goal(s.to))) {
          const double detour = o_.length_of(s.chain) + o_.to_goal(s.to) - o_.to_goal(u);
          l = log_weight_[s.chain] - kBias * detour / scale_;
        }
        score_.push_back(l);
        top = std::max(top, l);
      }
      double total = 0;
      for (double& l : score_) total += (l = std::isfinite(l) ? std::exp(l - top) : 0.0);
      if (total <= 0) {
        if (walk.empty()) return false;
        walk.pop_back();
        u = walk.empty() ? o_.S : walk.back().to;
        continue;
      }
      double r = uniform() * total;
      size_t pick = steps_.size();
      for (size_t i = 0; i < steps_.size(); ++i) {
        if (score_[i] <= 0) continue;
        pick = i;  // the last positive one absorbs rounding
        if (r < score_[i]) break;
        r -= score_[i];
      }
      walk.push_back(steps_[pick]);
      u = steps_[pick].to;
      visited_[u] = walk_no_;
      if (u == o_.G) return true;
    }
  }

  // Every chain a walk that reached G used weighs kDiscount times less from now on.
  void discount(const std::vector<Step>& walk) {
    for (const Step& s : walk) log_weight_[s.chain] += std::log(kDiscount);
  }

 private:
  double uniform() { return double(rng_() >> 11) * 0x1.0p-53; }

  const Overlay& o_;
  std::mt19937_64 rng_;
  std::vector<double> log_weight_;
  std::vector<uint32_t> visited_;
  uint32_t walk_no_ = 0;
  double scale_;
  std::vector<Step> steps_;
  std::vector<double> score_;
};

// A walk as an 8-grid cell path: start's way to the ridge, the ridge edges' free cells, the
// goal's way from the ridge. False when a piece cannot be joined to the path so far.
bool walk_cells(const VoronoiGraph& m, const Overlay& o, const std::vector<Cell>& s_cells,
                const std::vector<Cell>& g_cells, const std::vector<Step>& walk,
                std::vector<Cell>& cells) {
  const Grid& g = m.grid();
  cells.clear();
  bool ok = true;
  for (const Cell& c : s_cells) ok = ok && append_cell(g, cells, c);
  for (const Step& s : walk) {
    uint32_t prev = kNoId;
    const auto visit = [&](uint32_t v) {
      if (prev != kNoId) ok = ok && append_cell(g, cells, m.walk_cell(m.edge_between(prev, v)));
      prev = v;
    };
    if (o.is_virtual(s.chain)) {
      for (uint32_t v : o.virtual_vertices(s.chain)) visit(v);
    } else if (const VoronoiGraph::Chain& c = m.chains[s.chain]; c.bridge) {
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
  return ok;
}

std::vector<Point> to_points(const std::vector<Cell>& cells) {
  std::vector<Point> pts;
  pts.reserve(cells.size());
  for (const Cell& c : cells) pts.push_back(centre_point(c));
  return pts;
}

}  // namespace

QueryResult Rhcf::find_paths(Cell start, Cell goal, const BaselineOptions& options) const {
  const Impl& im = *impl_;
  const VoronoiGraph& m = im.voronoi;
  const Grid& g = im.grid;
  detail::validate_query(g, start, goal, options);
  detail::Termination budget(options.budget, 16);
  QueryResult result;
  result.status = Status::exhausted;
  if (im.regions.label(start) != im.regions.label(goal)) {
    result.reachable = false;
    return result;
  }
  if (start == goal) {
    result.paths.push_back(
        detail::make_path({centre_point(start), centre_point(goal)}, budget.elapsed_ms()));
    result.stats.search_ms = budget.elapsed_ms();
    return result;
  }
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
  const auto on_ridge = [&m](Cell c) { return m.ridge_of_cell(c) != kNoId; };
  const std::vector<Cell> s_cells = grid_bfs(g, start, on_ridge, SIZE_MAX);
  const std::vector<Cell> g_cells = grid_bfs(g, goal, on_ridge, SIZE_MAX);
  if (s_cells.empty() || g_cells.empty()) return single_path();
  const Overlay overlay(m, m.ridge_of_cell(s_cells.back()), m.ridge_of_cell(g_cells.back()));
  if (!std::isfinite(overlay.to_goal(overlay.S))) return single_path();

  Walker walker(overlay, options.seed);
  std::unordered_set<HomotopyWords::Word, detail::WordHash> classes;
  std::vector<Step> walk;
  std::vector<Cell> cells;
  size_t idle = 0;
  Status why = Status::exhausted;
  while (true) {
    if (budget.stop(why)) break;
    if (idle >= options.max_idle_walks) {
      why = Status::exhausted;
      break;
    }
    ++idle;
    ++result.stats.expansions;
    if (!walker.walk(walk)) continue;
    walker.discount(walk);
    if (!walk_cells(m, overlay, s_cells, g_cells, walk, cells)) continue;
    std::vector<Point> pts = to_points(cells);
    HomotopyWords::Word word = im.words.word(pts);
    if (!classes.insert(std::move(word)).second) continue;
    idle = 0;
    result.paths.push_back(
        detail::make_path(shorten_in_class(im.los, im.words, pts), budget.elapsed_ms()));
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
