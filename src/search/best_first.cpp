// search/best_first.cpp: the best-first strategy: partial paths in one monotone queue by
// f = g + h, with h advanced on demand and raised by the simplicity-aware bound.
#include <algorithm>

#include "search/expand.hpp"

namespace taut::detail {

void Search::best_first() {
  RadixHeap& open = ws_.open;
  open.clear();
  for (const HeapEntry& e : ws_.heap) open.push(RadixHeap::key_of(e.f), e.id);
  ws_.heap.clear();
  auto push = [&](uint32_t id, double f) { open.push(RadixHeap::key_of(f), id); };
  while (!open.empty()) {
    if (stop_now()) return;
    const RadixHeap::Entry entry = open.pop();
    const uint32_t top = entry.id;
    const PartialPath& pp = ws_.arena[top];
    // A path's f may be a lower bound (its edge not settled when it was queued, or a segment
    // from the start, which has no edge yet and is expanded as it is): advance the heuristic
    // and queue it again with the better value (the order is that of a backward search run to
    // the end first: equal f, smaller id first). Complete paths have no in-edge and an exact f.
    if (pp.in_edge != kNone) {
      const EdgeId e = pp.in_edge;
      if (!ws_.h.settled(e) && pp.level != kExact) {
        const double need = RadixHeap::value_of(entry.key) - pp.g;
        // A path whose edge the heuristic has not settled yet waits for it, at most
        // bound_after_waiting edges of the backward search at a time (a dead end's edge, whose h
        // is infinite, may wait for the whole map); past that, its simplicity-aware bound is
        // tried, and again each time it has waited 4x longer (as the bound's own budget grows:
        // neither search does much more than the other).
        const uint64_t wait = opt_.bound_after_waiting;
        uint64_t spent = 0;
        if (!advance(e, pp.vertex, need, wait ? wait : ~uint64_t{0}, spent)) return;
        const double h = h_of(e, pp.vertex);
        if (h == kInf) continue;
        // Only a path that waits long is remembered (most wait a few edges, and none is).
        auto it = ws_.waited.empty() ? ws_.waited.end() : ws_.waited.find(top);
        if (wait && it == ws_.waited.end() && spent >= wait / 64 && !ws_.h.settled(e))
          it = ws_.waited.emplace(top, 0).first;
        if (it != ws_.waited.end() &&
            (it->second += spent) >= wait << (2 * std::min<uint32_t>(pp.level, 20)) &&
            !ws_.h.settled(e)) {
          it->second = 0;
          // Still a long way to go: the bound may show the path dead (a pocket the path has
          // closed), or raise it, at a cost that does not grow with the map.
          set_box(top);
          bool exact = false;
          const uint32_t level = pp.level;
          const double b =
              simple_bound(top, RadixHeap::value_of(entry.key), bound_budget(level), exact);
          if (stopped_) return;
          if (b == kInf) continue;
          ws_.arena[top].level = level_after(exact, level);
          open.push(RadixHeap::key_of(std::max(b, pp.g + h)), top);
          continue;
        }
        open.push(RadixHeap::key_of(pp.g + h), top);
        continue;
      }
      if (ws_.h.settled(e)) {
        const uint64_t exact = RadixHeap::key_of(pp.g + ws_.h.h(e));
        if (exact > entry.key) {
          open.push(exact, top);
          continue;
        }
      }
    }
    if (!simple_after(pp.parent, pp.at())) continue;
    if (pp.parent != kNone && ws_.arena[pp.parent].level == kDead) {
      ws_.arena[top].level = kDead;  // so are its children still queued
      continue;
    }
    // When the start sees the goal, every class but the straight one loops back: the bound is
    // tried from the first expansion. A search that follows one long path takes about as many
    // expansions as the path has segments: beyond kFlatDepth, the bound waits twice that more.
    if (pp.in_edge != kNone && pp.level != kExact &&
        res_.stats.expansions - expansions_at_path_ >=
            bound_after_ + (bound_after_ && pp.depth > kFlatDepth ? 2 * uint64_t{pp.depth} : 0)) {
      // h ignores simplicity. When the cheapest continuation touches the path, raise f to the
      // simplicity-aware bound (in budgets growing 4x a try) and queue the path again, or drop it
      // when no simple completion exists; its subtree is not made until then.
      set_box(top);
      if (inherits_witness(top, entry.key)) {
        ws_.arena[top].level = kExact;
      } else if (continuation_touches(top)) {
        bool exact = false;
        const uint32_t level = pp.level;
        const uint64_t steps_before = res_.stats.simple_bound_steps;
        // Paths that die only when their whole region is searched climb the budgets in step
        // (their keys are alike), and the first dead region, which would end the others at
        // once, comes only after all of them have paid every budget: after a few raises at the
        // third budget without a new path or region, the third budget is the fourth's.
        const uint32_t try_level = level + (level == 2 && ladder_ >= kLadder);
        const double b =
            simple_bound(top, RadixHeap::value_of(entry.key), bound_budget(try_level), exact);
        if (stopped_) return;
        if (b != kInf && !exact && level >= 2) ++ladder_;
        if (b == kInf) {
          // Its siblings may all be dead for the same reason: once two of them are, or at once
          // when this proof was long (a sibling's would be as long), check the ancestors that
          // were expanded without a bound, each once, with a budget of twice what this proof
          // took, and mark the dead ones.
          if (pp.parent == kNone) continue;
          PartialPath& parent = ws_.arena[pp.parent];
          const uint64_t proof = res_.stats.simple_bound_steps - steps_before;
          if (parent.level == 0 && proof < kLongProof) {
            parent.level = kOneDeadChild;
            continue;
          }
          if (parent.level != kOneDeadChild && parent.level != 0) continue;
          const uint64_t budget = 2 * proof + kBoundBudget;
          for (uint32_t up = pp.parent;
               up != kNone && (ws_.arena[up].level == 0 || ws_.arena[up].level == kOneDeadChild);
               up = ws_.arena[up].parent) {
            bool up_exact = false;
            const bool dead = simple_bound(up, -1, budget, up_exact) == kInf;
            if (stopped_) return;
            ws_.arena[up].level = dead ? kDead : kChecked;
            if (!dead) break;
          }
          continue;
        }
        const uint64_t key = RadixHeap::key_of(b);
        if (key > entry.key) {
          ws_.arena[top].level = level_after(exact, level);
          open.push(key, top);
          continue;
        }
      }
    }
    if (ws_.arena[top].vertex == kGoal) {
      record(top);
      // Far apart, once a second class is found, the other classes are detours around the
      // obstacles along the way, found steadily, and bounds cost more than the expansions they
      // save (on a 1024^2 street map at K=320, 2-5x more): the bound waits 4x the usual count.
      // Before (whether a second class exists at all), it does not: a proof that none does
      // needs the bounds early.
      if (res_.paths.size() == 2 && map_length(s_, t_) >= kFarApart)
        bound_after_ = opt_.simple_bound_after * kFarBoundFactor;
      expansions_at_path_ = res_.stats.expansions;
      ladder_ = 0;
      if (res_.paths.size() >= want_) {
        res_.status = Status::k_reached;
        return;
      }
      continue;
    }
    expand_any(top, true, push);
  }
  res_.status = Status::exhausted;
}

}  // namespace taut::detail
