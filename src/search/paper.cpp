// search/paper.cpp: the paper's strategy (Algorithm 11): breadth-first in layers with
// priority limitation.
#include <algorithm>

#include "search/expand.hpp"

namespace taut::detail {

void Search::paper() {
  // Algorithm 11 as the authors' code runs it: one queue of every partial path made, ordered by
  // f = g + |v t| (never cleared); each round takes the K - r cheapest of it (r: paths found so
  // far) as its layer and expands all of them, their children joining the queue. A complete
  // path is recorded when its parent's layer makes it (its f is its parent's: the straight line
  // is exact for a finish the goal sees). The first layer is every segment from the start.
  auto& layer = ws_.layer;
  auto& open = ws_.secondary;
  auto take = [&](uint32_t child, double f) {
    if (ws_.arena[child].vertex == kGoal) {
      if (res_.paths.size() < want_) record(child);
      return;
    }
    open.push_back({f, child});
    std::push_heap(open.begin(), open.end());
  };
  layer.clear();
  for (const HeapEntry& e : ws_.heap) {
    if (ws_.arena[e.id].vertex == kGoal) {
      record(e.id);
    } else {
      layer.push_back(e.id);
    }
  }
  ws_.heap.clear();
  while (res_.paths.size() < want_) {
    for (const uint32_t id : layer) {
      if (stop_now()) return;
      expand_any(id, false, take);
      if (res_.paths.size() >= want_) break;
    }
    if (res_.paths.size() >= want_) break;
    layer.clear();
    const size_t width = std::min<size_t>(want_ - res_.paths.size(), size_t(1) << 20);
    while (layer.size() < width && !open.empty()) {
      std::pop_heap(open.begin(), open.end());
      layer.push_back(open.back().id);
      open.pop_back();
    }
    if (layer.empty()) {
      res_.status = Status::exhausted;
      return;
    }
  }
  res_.status = Status::k_reached;
}

}  // namespace taut::detail
