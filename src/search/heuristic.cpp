// search/heuristic.cpp: the backward A* over directed edges behind best-first's heuristic
// (Search::h_of, best_h and advance are inline in search_impl.hpp).

#include "search/search_impl.hpp"

namespace taut::detail {

bool Search::backward_step() {
  RadixHeap& pq = ws_.backward;
  while (!pq.empty()) {
    if (stop_now()) return false;
    const EdgeId f = pq.pop().id;
    // The first time f comes out its h is final (the estimate is consistent); later entries
    // of f are stale.
    if (ws_.h.settled(f)) continue;
    ws_.h.settle(f);
    ++res_.stats.heuristic_steps;
    // f = v -> w; the edges e = u -> v with f a taut successor are the reverses of the
    // successors of w -> v, and continue along f. They all end at v.
    const double nd = ws_.h.h(f) + g_.length(f);
    const EdgeId r = g_.reverse(f);
    const uint64_t key = RadixHeap::key_of(nd + from_start(g_.target(r)));
    for (EdgeId x = g_.succ_begin(r); x < g_.succ_end(r); ++x) {
      const EdgeId e = g_.reverse(x);
      if (nd < ws_.h.h(e)) {
        ws_.h.set(e, nd, f);
        pq.push(key, e);
      }
    }
    return true;
  }
  return false;
}

}  // namespace taut::detail
