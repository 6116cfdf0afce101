// search/expand.hpp: successor generation, kept out of the strategies' loops: the children of
// a partial path that the tangent graph, the length bound, the constraints and the no-loop rule
// allow. Included by the two strategies (best_first.cpp, paper.cpp), which instantiate it.
#pragma once

#include <tuple>

#include "search/search_impl.hpp"

namespace taut::detail {

template <bool kConstrained, class Emit>
void Search::expand(uint32_t id, bool lazy, Emit&& emit) {
  if (ws_.arena[id].depth >= kMaxDepth) {
    res_.status = Status::memory_limit;
    stopped_ = true;
    return;
  }
  ++res_.stats.expansions;
  set_box(id);
  const PartialPath pp = ws_.arena[id];
  const NodeId v = pp.vertex;
  const Point pv = g_.node(v).point();
  const Point prev = pp.parent == kNone ? s_ : ws_.arena[pp.parent].at();
  const Quadrant qv = g_.node(v).quadrant;
  auto simple = [&](Point pw) { return lazy || simple_after(id, pw); };
  EdgeId b, e;
  if (pp.in_edge == kNone) {
    std::tie(b, e) = g_.taut_range(s_, v);
  } else {
    b = g_.succ_begin(pp.in_edge);
    e = g_.succ_end(pp.in_edge);
  }
  auto along = [&](EdgeId f) {
    const NodeId w = g_.target(f);
    const double hw = h_of(f, w);
    if (hw == kInf) return;
    const double gw = pp.g + g_.length(f);
    if (gw + hw > bound_) return;
    const Point pw = g_.node(w).point();
    if constexpr (kConstrained)
      if (!turn_allowed(prev, pv, pw) || !segment_allowed(pv, pw)) return;
    if (!simple(pw)) return;
    const uint32_t child = add(id, pp.depth + 1, w, f, gw, pw);
    if (kConstrained && c_.partial) {
      load_chain(child);
      if (!c_.partial(ws_.chain, gw)) return;
    }
    emit(child, gw + hw);
  };
  // Best-first's h is infinite on dead ends: only the edges that can continue are looked at.
  if (opt_.search == SearchKind::best) {
    for_live(v, b, e, along);
  } else {
    for (EdgeId f = b; f < e; ++f) along(f);
  }
  // Finishing at the goal; the path may also continue past v (handled above).
  if (ws_.sees_goal[v] && taut_turn(prev, pv, t_, qv)) {
    const double gt = pp.g + map_length(pv, t_);
    if (gt <= bound_ &&
        (!kConstrained || (turn_allowed(prev, pv, t_) && segment_allowed(pv, t_))) && simple(t_)) {
      const uint32_t child = add(id, pp.depth + 1, kGoal, kNone, gt, t_);
      bool keep = true;
      if (kConstrained && c_.partial) {
        load_chain(child);
        keep = c_.partial(ws_.chain, gt);
      }
      if (keep) emit(child, gt);
    }
  }
}

}  // namespace taut::detail
