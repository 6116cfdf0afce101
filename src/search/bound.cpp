// search/bound.cpp: the simplicity-aware bound of a partial path (docs/search.md): whether to
// try it (continuation_touches, inherited witnesses), its A* over directed edges
// (simple_bound), the search passing some vertices once at most (conflict_search), witnesses
// and dead regions.
#include <algorithm>
#include <bit>
#include <cstddef>
#include <utility>
#include <vector>

#include "search/search_impl.hpp"

namespace taut::detail {

bool Search::continuation_touches(uint32_t id) const {
  const PartialPath& pp = ws_.arena[id];
  EdgeId x = pp.in_edge;
  Point a = pp.at();
  // A very long continuation is not followed to its end: the answer only decides whether a
  // bound is tried.
  for (uint32_t n = 0; n < kLongContinuation; ++n) {
    const bool first = n == 0;
    // h strictly decreases along via, so the walk ends at the goal.
    const uint32_t y = ws_.h.via(x);
    const Point b = y == kGoal ? t_ : g_.node(g_.target(y)).point();
    if (touches_path(id, a, b, first)) return true;
    if (y == kGoal) return false;
    a = b;
    x = y;
  }
  return false;
}

bool Search::inherits_witness(uint32_t id, uint64_t key) {
  const PartialPath& pp = ws_.arena[id];
  if (pp.parent == kNone) return false;
  const auto it = ws_.witness_of.find(pp.parent);
  if (it == ws_.witness_of.end()) return false;
  const Workspace::Impl::Witness w = it->second;
  const auto& pool = ws_.witness_pool;
  if (pool[w.at] != pp.in_edge || RadixHeap::key_of(w.length) > key) return false;
  // The rest avoids the parent's path; its segments but the first (which shares this path's
  // last point) must miss this path's last segment too.
  const Point c = ws_.arena[pp.parent].at(), d = pp.at();
  Point a = d;
  for (uint32_t i = w.at + 1;; ++i) {
    const uint32_t y = pool[i];
    const Point b = y == kGoal ? t_ : g_.node(g_.target(y)).point();
    if (i > w.at + 1 && segments_touch(a, b, c, d)) return false;
    if (y == kGoal) break;
    a = b;
  }
  ws_.witness_of[id] = {w.at + 1, w.length};
  return true;
}

double Search::simple_bound(uint32_t id, double floor, uint64_t budget, bool& exact) {
  // An A* with h admissible but not consistent (edges the backward search has not settled have
  // a lower bound only), made monotone by pathmax: a key below the one being expanded is raised
  // to it, which is still a lower bound of every completion through that edge. So the keys never
  // decrease (a radix heap serves), the first completion taken is the shortest, and the key
  // taken is a lower bound of every completion not found yet.
  exact = false;
  BoundScratch& sc = ws_.bound;
  RadixHeap& open = ws_.bound_open;
  sc.reset(g_.edge_slots());
  open.clear();
  ++res_.stats.simple_bounds;
  const PartialPath& pp = ws_.arena[id];
  const EdgeId e = pp.in_edge;
  const NodeId v = pp.vertex;
  double goal_cost = kInf;  // the best completion found, and its last edge
  EdgeId goal_from = kNone;
  auto& segs = ws_.bound_path;
  segs.clear();
  if (pp.depth <= kFlatDepth) load_chain(id);
  int64_t bx0 = s_.x, by0 = s_.y, bx1 = s_.x, by1 = s_.y;  // the box of the whole path
  for (size_t i = 1; pp.depth <= kFlatDepth && i < ws_.chain.size(); ++i) {
    const Point c = ws_.chain[i - 1], d = ws_.chain[i];
    segs.push_back(
        {std::min(c.x, d.x), std::min(c.y, d.y), std::max(c.x, d.x), std::max(c.y, d.y), c, d});
    bx0 = std::min(bx0, d.x), by0 = std::min(by0, d.y);
    bx1 = std::max(bx1, d.x), by1 = std::max(by1, d.y);
  }
  // Does segment ab touch the path, its last segment excepted when ab starts at v? A long path
  // is walked in the arena (its blocks' boxes), a short one in a local copy with bins.
  const bool deep = pp.depth > kFlatDepth;
  auto& bins = ws_.bound_bins;
  if (!deep) bins.build(segs, bx0, by0, bx1, by1);
  auto touches = [&](Point a, Point b, bool from_v) {
    if (deep) return touches_path(id, a, b, from_v);
    const int64_t x0 = std::min(a.x, b.x), x1 = std::max(a.x, b.x);
    const int64_t y0 = std::min(a.y, b.y), y1 = std::max(a.y, b.y);
    if (x1 < bx0 || x0 > bx1 || y1 < by0 || y0 > by1) return false;
    uint64_t m = bins.candidates(x0, y0, x1, y1);
    if (from_v) m &= ~(uint64_t{1} << (segs.size() - 1));
    for (; m; m &= m - 1) {
      const Workspace::Impl::Segment& q = segs[size_t(std::countr_zero(m))];
      if (q.x1 < x0 || q.x0 > x1 || q.y1 < y0 || q.y0 > y1) continue;
      if (segments_touch(a, b, q.c, q.d)) return true;
    }
    return false;
  };
  // Does the segment of directed edge y (from node `from`) touch the path? Cached per edge.
  auto blocked = [&](EdgeId y, NodeId from, Point a) {
    BoundScratch::Touch t = sc.touch(y);
    if (t == BoundScratch::untested) {
      const NodeId to = g_.target(y);
      t = touches(a, g_.node(to).point(), from == v) ? BoundScratch::touches : BoundScratch::clear;
      // (Only y's own answer is kept: writing the reverse's too, a slot far away, cost a cache
      // miss more often than the reverse was asked.)
      sc.set_touch(y, t);
    }
    return t == BoundScratch::touches;
  };
  // A region shown dead for another path, walled in by this one too?
  for (size_t i = 0; e != kNone && i < ws_.dead_regions_used; ++i) {
    const Workspace::Impl::DeadRegion& r = ws_.dead_regions[i];
    if (!std::binary_search(r.edges.begin(), r.edges.end(), e)) continue;
    bool closed = true;
    for (size_t j = 0; closed && j < r.walls.size(); ++j) {
      const NodeId from = g_.target(g_.reverse(r.walls[j]));
      closed = blocked(r.walls[j], from, g_.node(from).point());
    }
    for (size_t j = 0; closed && j < r.finishes.size(); ++j) {
      const NodeId b = g_.target(r.finishes[j]);
      closed = touches(g_.node(b).point(), t_, b == v);
    }
    if (closed) return kInf;
  }
  auto& taken = ws_.bound_taken;
  auto& walls = ws_.bound_walls;
  auto& finishes = ws_.bound_finishes;
  taken.clear(), walls.clear(), finishes.clear();
  seed_continuations(pp, blocked, [&](EdgeId y, double cost, double key) {
    if (y == kGoal) {
      goal_cost = cost;
    } else {
      sc.set_cost(y, cost, kNone);
    }
    open.push(RadixHeap::key_of(key), y);
  });
  // Alongside, one step each, a search back from the goal and one forward from v, over nodes
  // and segments that miss the path, ignoring tautness (so each reaches at least what a taut
  // continuation can): when either runs out before they meet, the path and the obstacles
  // separate v from the goal and no continuation exists. Whichever side is smaller decides,
  // where the A* would have to exhaust v's side edge by edge.
  auto& seen = ws_.bound_node_seen;
  auto& back = ws_.bound_back;
  auto& fwd = ws_.bound_fwd;
  if (seen.size() < g_.node_count()) {
    seen.assign(g_.node_count(), 0);
    ws_.bound_node_stamp = 0;
  }
  if (ws_.bound_node_stamp > UINT32_MAX - 2) {
    std::fill(seen.begin(), seen.end(), 0);
    ws_.bound_node_stamp = 0;
  }
  const uint32_t stamp = ws_.bound_node_stamp + 1, fstamp = stamp + 1;  // back, forward
  ws_.bound_node_stamp = fstamp;
  back.clear();
  fwd.clear();
  size_t seeds = 0, head = 0, fhead = 0;
  bool apart = true;  // false once the two searches met
  // Marks node n reached from the goal; false when the forward search has it (they met).
  auto reach = [&](NodeId n) {
    if (seen[n] == fstamp) return apart = false;
    seen[n] = stamp;
    back.push_back(n);
    return true;
  };
  // Marks node n reached from v; false when it meets the search back or sees the goal.
  auto reach_fwd = [&](NodeId n) {
    if (seen[n] == stamp || (ws_.sees_goal[n] && !touches(g_.node(n).point(), t_, n == v)))
      return apart = false;
    seen[n] = fstamp;
    fwd.push_back(n);
    return true;
  };
  reach_fwd(v);
  // Each returns false when its side is exhausted while they are apart.
  auto back_step = [&] {
    while (seeds < ws_.goal_nodes.size()) {
      const NodeId b = ws_.goal_nodes[seeds++];
      if (seen[b] == stamp || touches(g_.node(b).point(), t_, b == v)) continue;
      reach(b);
      return true;
    }
    if (head == back.size()) return false;
    const NodeId a = back[head++];
    for (EdgeId z = g_.first_edge(a); z < g_.end_edge(a); ++z) {
      const NodeId c = g_.target(z);
      if (seen[c] == stamp || blocked(g_.reverse(z), c, g_.node(c).point())) continue;
      if (!reach(c)) return true;
    }
    return true;
  };
  auto fwd_step = [&] {
    if (fhead == fwd.size()) return false;
    const NodeId a = fwd[fhead++];
    const Point pa = g_.node(a).point();
    for (EdgeId z = g_.first_edge(a); z < g_.end_edge(a); ++z) {
      const NodeId c = g_.target(z);
      if (seen[c] == fstamp || blocked(z, a, pa)) continue;
      if (!reach_fwd(c)) return true;
    }
    return true;
  };
  // Has a side run out while they are apart? The search back starts once the A* has not
  // finished within its first budget.
  auto separated = [&](uint64_t pops) {
    return apart && pops >= kBoundBudget && (!back_step() || (apart && !fwd_step()));
  };
  // A path whose earlier bound (or its parent's) found a continuation passing a vertex twice is
  // searched with those vertices passed once at most.
  auto& of = ws_.conflicts_of;
  auto it = of.empty() ? of.end() : of.find(id);
  if (it == of.end() && pp.parent != kNone && !of.empty()) it = of.find(pp.parent);
  if (it != of.end()) {
    const std::vector<NodeId> conflicts = it->second;
    ++res_.stats.vertex_bounds;
    bool ex = false;
    const size_t at = ws_.witness_pool.size();  // where an exact search leaves its continuation
    const double r = conflict_search(id, floor, budget, ex, conflicts, blocked, touches, separated);
    if (stopped_ || r == kInf || !ex) return r;
    return accept_witness(id, r, at, conflicts, exact);
  }
  for (uint64_t pops = 0;; ++pops) {
    // (separated(pops), written out: the loop is hot.)
    if (apart && pops >= kBoundBudget && (!back_step() || (apart && !fwd_step()))) return kInf;
    if ((pops & 63) == 63 && stop_now()) return floor;
    // The next entry. Edges are queued before their segments are tested against the path (most
    // queued ones are never taken) and tested when they come out: one that touches it is a
    // wall, set aside without counting as a step. Seeds (no edge before) were tested already.
    RadixHeap::Entry top{};
    bool next = false;
    while (!next && !open.empty()) {
      top = open.pop();
      next = top.id == kGoal || sc.pred(top.id) == kNone;
      if (next) break;
      const NodeId from = g_.target(sc.pred(top.id));
      next = !blocked(top.id, from, g_.node(from).point());
      if (!next) walls.push_back(top.id);
    }
    if (!next) break;
    // Every key left is at least this one. Stop early only with a raise in hand.
    const double f = RadixHeap::value_of(top.key);
    if (pops >= budget && f > floor) return f;
    if (top.id == kGoal) {
      // The witness: the edges after e, back from the last one, then the goal.
      auto& pool = ws_.witness_pool;
      const size_t at = pool.size();
      for (uint32_t x = goal_from; x != kNone && x != e; x = sc.pred(x)) pool.push_back(x);
      std::reverse(pool.begin() + ptrdiff_t(at), pool.end());
      pool.push_back(kGoal);
      return accept_witness(id, goal_cost, at, {}, exact);
    }
    const EdgeId x = top.id;
    if (sc.expanded(x)) continue;  // taken already at this cost
    sc.set_expanded(x);
    taken.push_back(x);
    const double cost_x = sc.cost(x);
    ++res_.stats.simple_bound_steps;
    const NodeId b = g_.target(x);
    const Point pb = g_.node(b).point();
    // Segments from v are the continuation's first: they may share v with the path's last one.
    const bool first = b == v;
    if (ws_.sees_goal[b] &&
        taut_turn(g_.node(g_.target(g_.reverse(x))).point(), pb, t_, g_.node(b).quadrant)) {
      if (touches(pb, t_, first)) {
        finishes.push_back(x);
      } else {
        const double cost = cost_x + map_length(pb, t_);
        if (cost < goal_cost) {
          goal_cost = cost;
          goal_from = x;
          open.push(RadixHeap::key_of(cost), kGoal);
        }
      }
    }
    for_live(b, g_.succ_begin(x), g_.succ_end(x), [&](EdgeId y) {
      const double cost = cost_x + g_.length(y);
      if (cost >= sc.cost(y)) return;
      const double hy = best_h(y, g_.target(y));
      if (hy == kInf || cost + hy >= goal_cost) return;  // (never taken before the goal)
      if (sc.touch(y) == BoundScratch::touches) {  // known already (here or by a search beside)
        walls.push_back(y);
        return;
      }
      sc.set_cost(y, cost, x);
      open.push(RadixHeap::key_of(cost + hy), y);
    });
  }
  // Every taut continuation from e stays among the edges taken, or meets a wall or a finish
  // that touches the path (an edge with h infinite has no continuation at all): kept for
  // other paths ending in the region (docs/search.md).
  if (e != kNone) remember_dead_region();
  return kInf;
}

double Search::accept_witness(uint32_t id, double value, size_t at, std::vector<NodeId> conflicts,
                              bool& exact) {
  auto& pool = ws_.witness_pool;
  if (conflicts.size() < kConflicts &&
      (!conflicts.empty() ||
       res_.stats.expansions - expansions_at_path_ >= opt_.vertex_bound_after)) {
    const NodeId p = repeated_vertex(at);
    if (p != kNone) {
      // The continuation passes p twice: a lower bound only. The path is queued again at it
      // and, taken again, searched with p passed once at most.
      pool.resize(at);
      conflicts.push_back(p);
      ws_.conflicts_of[id] = std::move(conflicts);
      exact = false;
      return value;
    }
  }
  ws_.witness_of[id] = {uint32_t(at), value};
  exact = true;
  return value;
}

NodeId Search::repeated_vertex(size_t at) {
  auto& vs = ws_.bound_vertices;
  vs.clear();
  for (size_t i = at; ws_.witness_pool[i] != kGoal; ++i)
    vs.push_back(g_.target(ws_.witness_pool[i]));
  std::sort(vs.begin(), vs.end());
  const auto it = std::adjacent_find(vs.begin(), vs.end());
  return it == vs.end() ? kNone : *it;
}

template <class Blocked, class Seed>
void Search::seed_continuations(const PartialPath& pp, Blocked& blocked, Seed&& seed) {
  const EdgeId e = pp.in_edge;
  const NodeId v = pp.vertex;
  if (e != kNone) {
    // A lower bound (e may not be settled yet: a waiting path's), never a tentative value.
    seed(e, pp.g, pp.g + best_h(e, v));
    return;
  }
  // A first segment: the continuations start with the start's taut range at v.
  const Point pv = pp.at();
  if (ws_.sees_goal[v] && taut_turn(s_, pv, t_, g_.node(v).quadrant)) {
    const double cost = pp.g + map_length(pv, t_);
    seed(kGoal, cost, cost);
  }
  const auto [first, end] = g_.taut_range(s_, v);
  for (EdgeId y = first; y < end; ++y) {
    const double hy = best_h(y, g_.target(y));
    if (hy == kInf || blocked(y, v, pv)) continue;
    seed(y, pp.g + g_.length(y), pp.g + g_.length(y) + hy);
  }
}

template <class Blocked, class Touches, class Separated>
double Search::conflict_search(uint32_t id, double floor, uint64_t budget, bool& exact,
                               const std::vector<NodeId>& conflicts, Blocked& blocked,
                               Touches& touches, Separated& separated) {
  exact = false;
  RadixHeap& open = ws_.bound_open;
  open.clear();
  auto& states = ws_.conflict_states;
  auto& heads = ws_.conflict_heads;
  states.clear();
  heads.reset(g_.edge_slots());
  const PartialPath& pp = ws_.arena[id];
  const EdgeId e = pp.in_edge;
  const NodeId v = pp.vertex;
  auto state = [&](EdgeId y, uint32_t m) {
    auto& h = heads[y];
    if (h.stamp != heads.stamp()) h = {heads.stamp(), kNone};
    for (uint32_t i = h.first; i != kNone; i = states[i].next)
      if (states[i].mask == m) return i;
    states.push_back({y, m, kInf, kNone, h.first, false});
    return h.first = uint32_t(states.size() - 1);
  };
  auto bit = [&](NodeId n) {
    for (size_t k = 0; k < conflicts.size(); ++k)
      if (conflicts[k] == n) return uint32_t{1} << k;
    return uint32_t{0};
  };
  double goal_cost = kInf;
  uint32_t goal_from = kNone;
  uint32_t seed = kNone;  // the state of e
  seed_continuations(pp, blocked, [&](EdgeId y, double cost, double key) {
    uint32_t id = kGoal;
    if (y == kGoal) {
      goal_cost = cost;
    } else {
      id = state(y, y == e ? 0 : bit(g_.target(y)));
      states[id].cost = cost;
      if (y == e) seed = id;
    }
    open.push(RadixHeap::key_of(key), id);
  });
  for (uint64_t pops = 0; !open.empty(); ++pops) {
    if (separated(pops)) return kInf;
    if ((pops & 63) == 63 && stop_now()) return floor;
    const RadixHeap::Entry top = open.pop();
    const double f = RadixHeap::value_of(top.key);
    if (pops >= budget && f > floor) return f;
    if (top.id == kGoal) {
      auto& pool = ws_.witness_pool;
      const size_t at = pool.size();
      for (uint32_t x = goal_from; x != kNone && x != seed; x = states[x].pred)
        pool.push_back(states[x].edge);
      std::reverse(pool.begin() + ptrdiff_t(at), pool.end());
      pool.push_back(kGoal);
      exact = true;
      return goal_cost;
    }
    const uint32_t sx = top.id;
    if (states[sx].expanded) continue;
    states[sx].expanded = true;
    const EdgeId x = states[sx].edge;
    const uint32_t m = states[sx].mask;
    const double cost_x = states[sx].cost;
    ++res_.stats.simple_bound_steps;
    const NodeId b = g_.target(x);
    const Point pb = g_.node(b).point();
    const bool first = b == v;
    if (ws_.sees_goal[b] &&
        taut_turn(g_.node(g_.target(g_.reverse(x))).point(), pb, t_, g_.node(b).quadrant) &&
        !touches(pb, t_, first)) {
      const double cost = cost_x + map_length(pb, t_);
      if (cost < goal_cost) {
        goal_cost = cost;
        goal_from = sx;
        open.push(RadixHeap::key_of(cost), kGoal);
      }
    }
    for_live(b, g_.succ_begin(x), g_.succ_end(x), [&](EdgeId y) {
      const NodeId w = g_.target(y);
      const uint32_t bw = bit(w);
      if (m & bw) return;
      const double cost = cost_x + g_.length(y);
      const double hy = best_h(y, w);
      if (hy == kInf || blocked(y, b, pb)) return;
      const uint32_t sy = state(y, m | bw);
      if (cost >= states[sy].cost) return;
      states[sy].cost = cost;
      states[sy].pred = sx;
      states[sy].expanded = false;
      open.push(RadixHeap::key_of(cost + hy), sy);
    });
  }
  return kInf;
}

void Search::remember_dead_region() {
  ladder_ = 0;
  Workspace::Impl::DeadRegion& r = ws_.dead_regions[ws_.dead_region_next];
  ws_.dead_region_next = (ws_.dead_region_next + 1) % ws_.dead_regions.size();
  ws_.dead_regions_used = std::min(ws_.dead_regions_used + 1, ws_.dead_regions.size());
  auto sorted = [](std::vector<uint32_t>& from, std::vector<uint32_t>& to) {
    std::sort(from.begin(), from.end());
    from.erase(std::unique(from.begin(), from.end()), from.end());
    to.swap(from);  // the region keeps the buffer; the bound gets the region's old one
  };
  sorted(ws_.bound_taken, r.edges);
  sorted(ws_.bound_walls, r.walls);
  sorted(ws_.bound_finishes, r.finishes);
}

}  // namespace taut::detail
