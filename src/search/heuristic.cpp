// search/heuristic.cpp: the backward A* over directed edges behind best-first's heuristic
// (Search::h_of, best_h and advance are inline in search_impl.hpp).

#include "search/search_impl.hpp"

namespace taut::detail {

// The backward search's entries are of two kinds. A seed is an edge that finishes at the goal
// with a taut turn, its h set by connect(). A batch (the id with kBatch set) is an edge f = v -> w
// just settled: the edges e = u -> v that f continues tautly are the reverses of the taut
// successors of w -> v, and they all get h(f) + |f| and end at v, so they share one key (h +
// |start v|) and one entry. Each is settled when the entry comes out, unless an entry with a
// smaller key settled it before: the first entry that reaches an edge gives its least value, as
// a relaxation per edge would, with one queue operation per settled edge instead of one per
// relaxation (a corner of a 1024^2 street map has about 90 edges).
uint32_t Search::backward_step() {
  RadixHeap& pq = ws_.backward;
  while (!pq.empty()) {
    if (stop_now()) return 0;
    const RadixHeap::Entry top = pq.pop();
    if ((top.id & kBatch) == 0) {  // a seed; a later one of the same edge is stale
      const EdgeId e = top.id;
      if (ws_.h.settled(e)) continue;
      ws_.h.settle(e);
      ++res_.stats.heuristic_steps;
      push_batch(e, top.key);
      return 1;
    }
    const EdgeId f = top.id & ~kBatch;
    const double nd = ws_.h.h(f) + g_.length(f);
    const EdgeId r = g_.reverse(f);
    uint32_t settled = 0;
    for (EdgeId x = g_.succ_begin(r); x < g_.succ_end(r); ++x) {
      const EdgeId e = g_.reverse(x);
      if (ws_.h.settled(e)) continue;
      ws_.h.set(e, nd, f);
      ws_.h.settle(e);
      push_batch(e, top.key);
      ++settled;
    }
    if (settled == 0) continue;
    res_.stats.heuristic_steps += settled;
    return settled;
  }
  return 0;
}

}  // namespace taut::detail
