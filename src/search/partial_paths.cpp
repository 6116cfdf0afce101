// search/partial_paths.cpp: walks of the partial-path tree: a path's points, and the no-loop
// test of a new segment against a path (boxes of Fenwick blocks, jumps); set_box and add are
// inline in search_impl.hpp.
#include <algorithm>

#include "search/search_impl.hpp"

namespace taut::detail {

void Search::load_chain(uint32_t id) {
  auto& chain = ws_.chain;
  const Arena& arena = ws_.arena;
  chain.resize(arena[id].depth + 1);
  Point* out = chain.data() + chain.size();
  for (uint32_t k = id; k != kNone; k = arena[k].parent) *--out = arena[k].at();
  chain[0] = s_;
}

bool Search::simple_after(uint32_t from, Point p) const {
  // The segment into `from` shares only the bend; every earlier one is tested.
  return from == kNone || !touches_path(from, ws_.arena[from].at(), p, true);
}

bool Search::touches_path(uint32_t id, Point a, Point b, bool skip_last) const {
  // One arena read a segment, no chain to load: walks from the leaf, segment (c, d) into node k,
  // and skips the block of a node whose box misses the segment's box, so a long path costs
  // about log^2 of its length where its far parts lie elsewhere.
  const Arena& arena = ws_.arena;
  const int64_t x0 = std::min(a.x, b.x), x1 = std::max(a.x, b.x);
  const int64_t y0 = std::min(a.y, b.y), y1 = std::max(a.y, b.y);
  uint32_t k = id;
  if (skip_last) k = arena[k].parent;
  while (k != kNone) {
    const PartialPath& node = arena[k];
    if (node.x1 < x0 || node.x0 > x1 || node.y1 < y0 || node.y0 > y1) {
      if (node.depth <= kFlatBoxDepth) return false;  // the box holds every point down to the start
      k = ws_.jumps[k];
      continue;
    }
    const uint32_t up = node.parent;
    const Point c = up == kNone ? s_ : arena[up].at(), d = node.at();
    if (!(std::max(c.x, d.x) < x0 || std::min(c.x, d.x) > x1 || std::max(c.y, d.y) < y0 ||
          std::min(c.y, d.y) > y1) &&
        segments_touch(a, b, c, d))
      return true;
    k = up;
  }
  return false;
}

}  // namespace taut::detail
