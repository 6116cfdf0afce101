// angle_order.hpp (private): the angular order of a node's adjacency list, shared by the graph
// build and the incremental update (graph_update.cpp), which must sort lists identically.
#pragma once

#include "taut/geometry.hpp"

namespace taut {

// Angular order around a corner, starting at the direction away from its blocked cell.
struct AngleLess {
  Point ref;
  int half(Point a) const {
    const int64_t c = cross(ref, a);
    return (c > 0 || (c == 0 && dot(ref, a) > 0)) ? 0 : 1;
  }
  bool operator()(Point a, Point b) const {
    const int ha = half(a), hb = half(b);
    if (ha != hb) return ha < hb;
    return cross(a, b) > 0;
  }
  // The order of an adjacency list: by angle, collinear targets nearer first.
  bool list_less(Point a, Point b) const {
    const int ha = half(a), hb = half(b);
    if (ha != hb) return ha < hb;
    const int64_t c = cross(a, b);
    if (c != 0) return c > 0;
    return dot(a, a) < dot(b, b);
  }
};

}  // namespace taut
