// search/connect.cpp: connecting start and goal to the tangent graph, and seeding the
// heuristic's backward search (run to the end first when a length bound needs the optimum).
#include <algorithm>

#include "search/search_impl.hpp"
#include "visibility_impl.hpp"

namespace taut::detail {

void Search::connect() {
  // Emptied first: the budget checks below read its size, and a reused workspace may still hold
  // the previous query's partial paths.
  ws_.arena.clear();
  const size_t n = g_.node_count();
  ws_.sees_goal.assign(n, 0);
  ws_.start_nodes.clear();
  ws_.goal_nodes.clear();
  auto collect = [&](Point src, std::vector<NodeId>& out) {
    g_.scanner().scan_all(src, ws_.scan, [&](int vx, int vy) {
      const int64_t v = g_.node_at(vx, vy);
      if (v >= 0 && tangent_direction(g_.node(NodeId(v)).quadrant, vertex_point(vx, vy) - src))
        out.push_back(NodeId(v));
    });
    std::sort(out.begin(), out.end());
  };
  collect(s_, ws_.start_nodes);
  collect(t_, ws_.goal_nodes);
  for (NodeId v : ws_.goal_nodes) ws_.sees_goal[v] = 1;
  sees_directly_ = g_.line_of_sight().legal(s_, t_);
  // When the start sees the goal, every other class loops back to it: the bound is tried from
  // the first expansion. Far apart, once a second class is found (best_first), the bound waits
  // 4x the usual count.
  bound_after_ = sees_directly_ ? 0 : opt_.simple_bound_after;
  // A bound's first budget in edges taken: kBoundBudget on a graph of up to kSparseDegree edges
  // a corner, less in proportion on a denser one, where each edge taken looks at more
  // successors (the 1024 x 1024 street maps, 40-44 edges a corner: 46-51).
  const double degree = double(g_.edge_count()) / double(std::max<size_t>(1, g_.node_count()));
  first_budget_ = uint64_t(double(kBoundBudget) * kSparseDegree / std::max(kSparseDegree, degree));
  res_.stats.start_neighbours = ws_.start_nodes.size();
  res_.stats.goal_neighbours = ws_.goal_nodes.size();

  // The heuristic: exact over taut paths, so consistent. Its backward search starts here and
  // advances on demand; the length bound needs the optimum first, so with it the search runs to
  // the end.
  ws_.node_dist.reset(g_.node_count());
  ws_.node_live.reset(g_.node_count());
  if (ws_.live_bits.size() < g_.edge_slots() / 64 + 1)
    ws_.live_bits.resize(g_.edge_slots() / 64 + 1);
  RadixHeap& pq = ws_.backward;
  pq.clear();
  if (opt_.search == SearchKind::best || c_.max_length_ratio > 0) {
    ws_.h.reset(g_.edge_slots());
    // Seeds: every edge u -> v after which the path can finish at the goal with a taut turn.
    // The turn u -> v -> goal is taut exactly when goal -> v -> u is, so the edges v -> u are the
    // taut range at v of a path arriving from the goal (two binary searches, not a test per
    // edge: a goal in the open sees hundreds of corners of ~100 edges each on a 1024^2 map).
    for (NodeId v : ws_.goal_nodes) {
      const double d = straight_h(v), key = d + from_start(v);
      const auto [b, end] = g_.taut_range(t_, v);
      for (EdgeId x = b; x < end; ++x) {
        const EdgeId e = g_.reverse(x);
        if (d < ws_.h.h(e)) {
          ws_.h.set(e, d, kGoal);
          pq.push(RadixHeap::key_of(key), e);
        }
      }
    }
    if (c_.max_length_ratio > 0) {
      // On a big map this search alone can outlast a short time limit (730 ms on a 1024^2
      // map with 11 million edges): the budget and the cancel flag cover it too, and the
      // search then stops at its first check.
      while (backward_step()) {
      }
      if (stopped_) return;
      double best = sees_directly_ ? map_length(s_, t_) : kInf;
      for (NodeId v : ws_.start_nodes) {
        const Point pv = g_.node(v).point();
        const double sv = map_length(s_, pv);
        if (ws_.sees_goal[v] && taut_turn(s_, pv, t_, g_.node(v).quadrant))
          best = std::min(best, sv + map_length(pv, t_));
        const auto [b, e] = g_.taut_range(s_, v);
        for (EdgeId f = b; f < e; ++f) best = std::min(best, sv + g_.length(f) + ws_.h.h(f));
      }
      bound_ = best * c_.max_length_ratio * (1 + 1e-12);
    }
  }
}

}  // namespace taut::detail
