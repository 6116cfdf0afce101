// tangent_graph.cpp: building the tangent graph and deriving its taut-successor ranges.
#include "taut/tangent_graph.hpp"

#include "angle_order.hpp"
#include "parallel.hpp"
#include "visibility_impl.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace taut {

namespace {

// The build's loops over the nodes, in chunks of 64 (detail::parallel_for).
constexpr size_t kNodesPerChunk = 64;
template <class Body>
void parallel_for(size_t n, unsigned threads, Body&& body) {
  detail::parallel_for(n, threads, kNodesPerChunk, std::forward<Body>(body));
}

// A key for the angular order of an adjacency list (AngleLess::list_less without the collinear
// tie): of two directions d, e (doubled coordinates, |x|, |y| <= 2^16) around a corner with
// reference direction ref, d comes first exactly when angle_key(ref, d) < angle_key(ref, e), and
// the keys are equal exactly when the directions are. The half (AngleLess::half) is the top bit.
// Within a half, with p = dot(h, d) and r = cross(h, d) for h = ref (half 0) or -ref (half 1),
// r >= 0 and the angle from h, in [0, 180), grows as p / (|p| + r) falls (the "diamond angle").
// That fraction has a denominator D = |p| + r = 2 max(|d.x|, |d.y|) <= 2^17 (ref is diagonal),
// so two different ones differ by at least 2^-34, and floor(-p * 2^35 / D) tells them apart:
// an integer in [-2^35, 2^35), exact (|p| * 2^35 < 2^53 fits in int64).
inline uint64_t angle_key(Point ref, Point d) {
  int64_t p = dot(ref, d), r = cross(ref, d);
  const uint64_t half = (r > 0 || (r == 0 && p > 0)) ? 0 : 1;
  if (half) p = -p, r = -r;
  const int64_t a = floor_div(-p * (int64_t{1} << 35), (p < 0 ? -p : p) + r);
  return half << 36 | uint64_t(a + (int64_t{1} << 35));
}

// One worker's scratch memory on cache lines of its own. Two workers writing to one line make it
// travel between the cores at every write (false sharing): with the two scan buffers side by
// side (48 bytes each), every row band's interval lists grew and shrank on a shared line, and
// two threads scanned at about 0.7x the speed of one.
template <class T>
struct alignas(128) PerWorker {
  T value;
};

}  // namespace

std::vector<Node> convex_corners(const Grid& grid) {
  std::vector<Node> nodes;
  for (int vy = 0; vy <= grid.height(); ++vy)
    for (int vx = 0; vx <= grid.width(); ++vx)
      if (grid.is_convex_corner(vx, vy)) nodes.push_back({vx, vy, corner_quadrant(grid, vx, vy)});
  return nodes;
}

int64_t TangentGraph::node_at(int vx, int vy) const {
  if (vx < 0 || vy < 0 || vx > grid_.width() || vy > grid_.height()) return -1;
  const BitPlane& corners = scanner_.corners();
  if (!corners.get(vx, vy)) return -1;
  // In the compact layout a node's id is its rank among the corner bits.
  const uint32_t rank = corner_rank(vx, vy);
  return rank_node_.empty() ? int64_t{rank} : int64_t{rank_node_[rank]};
}

namespace {
// std::popcount, inline: for the baseline x86-64 (no POPCNT instruction) it is a call into
// libgcc, and the build asks a rank for every corner a scan reaches.
inline uint32_t popcount64(uint64_t x) {
  x = x - ((x >> 1) & 0x5555555555555555ull);
  x = (x & 0x3333333333333333ull) + ((x >> 2) & 0x3333333333333333ull);
  x = (x + (x >> 4)) & 0x0F0F0F0F0F0F0F0Full;
  return uint32_t((x * 0x0101010101010101ull) >> 56);
}
}  // namespace

uint32_t TangentGraph::corner_rank(int vx, int vy) const {
  const BitPlane& corners = scanner_.corners();
  const int b = vx + 1;
  const size_t w = static_cast<size_t>(vy + 1) * corners.stride() + size_t(b >> 6);
  const uint64_t below = (uint64_t{1} << (b & 63)) - 1;
  return word_prefix_[w] + popcount64(corners.row_words(-1)[w] & below);
}

void TangentGraph::set_reach(NodeId u) {
  Reach r{nodes_[u].vx, nodes_[u].vy, nodes_[u].vx, nodes_[u].vy};
  for (EdgeId e = offsets_[u]; e < ends_[u]; ++e) {
    const Node& v = nodes_[targets_[e]];
    r = {std::min(r.x0, v.vx), std::min(r.y0, v.vy), std::max(r.x1, v.vx), std::max(r.y1, v.vy)};
  }
  reach_[u] = r;
}

void TangentGraph::set_compact(bool with_reach) {
  ends_.assign(offsets_.begin() + 1, offsets_.end());
  reach_.resize(nodes_.size());
  if (with_reach)
    for (NodeId u = 0; u < nodes_.size(); ++u) set_reach(u);
  slot_end_.clear();
  rank_node_.clear();
  free_slots_.clear();
  live_edges_ = targets_.size();
  compact_ = true;
  delta_.reset();
}

TangentGraph TangentGraph::compacted() const {
  if (compact_) return *this;
  TangentGraph g;
  g.grid_ = grid_;
  g.los_ = los_;
  g.scanner_ = scanner_;
  g.regions_ = regions_;
  g.word_prefix_ = word_prefix_;
  g.version_ = std::make_shared<const char>();
  const size_t n = nodes_.size();
  // The compact order: nodes by rank, each list where the one before ends.
  std::vector<NodeId> order(n), rank(n);
  for (size_t r = 0; r < n; ++r) order[r] = rank_node_.empty() ? NodeId(r) : rank_node_[r];
  for (size_t r = 0; r < n; ++r) rank[order[r]] = NodeId(r);
  g.nodes_.resize(n);
  g.offsets_.assign(n + 1, 0);
  for (size_t r = 0; r < n; ++r) {
    g.nodes_[r] = nodes_[order[r]];
    g.offsets_[r + 1] = g.offsets_[r] + (ends_[order[r]] - offsets_[order[r]]);
  }
  const size_t m = g.offsets_[n];
  // Where each live slot goes.
  std::vector<EdgeId> to(targets_.size(), 0);
  for (size_t r = 0; r < n; ++r)
    for (EdgeId e = offsets_[order[r]], c = g.offsets_[r]; e < ends_[order[r]]; ++e, ++c) to[e] = c;
  g.targets_.resize(m);
  g.lengths_.resize(m);
  g.succ_.resize(2 * m);
  g.reverse_.resize(m);
  for (size_t r = 0; r < n; ++r)
    for (EdgeId e = offsets_[order[r]]; e < ends_[order[r]]; ++e) {
      const EdgeId c = to[e];
      const NodeId v = targets_[e];
      g.targets_[c] = rank[v];
      g.lengths_[c] = lengths_[e];
      g.reverse_[c] = to[reverse_[e]];
      // A successor range lies in v's list, its ends from v's first edge to v's end.
      const EdgeId base = g.offsets_[rank[v]];
      g.succ_[2 * size_t{c}] = base + (succ_[2 * size_t{e}] - offsets_[v]);
      g.succ_[2 * size_t{c} + 1] = base + (succ_[2 * size_t{e} + 1] - offsets_[v]);
    }
  g.set_compact();
  return g;
}

void TangentGraph::init_geometry(const Grid& grid) {
  grid_ = grid;
  version_ = std::make_shared<const char>();
  los_ = LineOfSight(grid_);
  scanner_ = VisibilityScanner(grid_, los_);
  regions_ = Regions(grid_);
  index_corners();
}

void TangentGraph::index_corners() {
  const BitPlane& corners = scanner_.corners();
  const size_t words = corners.stride() * (static_cast<size_t>(corners.height()) + 2);
  word_prefix_.assign(words, 0);
  const uint64_t* all = corners.row_words(-1);
  uint32_t count = 0;
  for (size_t w = 0; w < words; ++w) {
    word_prefix_[w] = count;
    count += popcount64(all[w]);
  }
}

std::pair<EdgeId, EdgeId> TangentGraph::taut_range(Point from, NodeId v) const {
  const Node& nv = nodes_[v];
  const Point pv = nv.point(), a = from - pv;
  const AngleLess order{-nv.quadrant.dir()};
  const EdgeId b0 = offsets_[v], b1 = ends_[v];
  // First out-edge in the second half of the angular order.
  EdgeId mid = b0;
  {
    EdgeId lo = b0, hi = b1;
    while (lo < hi) {
      const EdgeId m = lo + (hi - lo) / 2;
      if (order.half(nodes_[targets_[m]].point() - pv) == 0)
        lo = m + 1;
      else
        hi = m;
    }
    mid = lo;
  }
  auto taut = [&](EdgeId e) {
    return taut_turn(from, pv, nodes_[targets_[e]].point(), nv.quadrant);
  };
  if (order.half(a) == 0) {  // successors: a prefix of the second half
    EdgeId lo = mid, hi = b1;
    while (lo < hi) {
      const EdgeId m = lo + (hi - lo) / 2;
      if (taut(m))
        lo = m + 1;
      else
        hi = m;
    }
    return {mid, lo};
  }
  EdgeId lo = b0, hi = mid;  // successors: a suffix of the first half
  while (lo < hi) {
    const EdgeId m = lo + (hi - lo) / 2;
    if (!taut(m))
      lo = m + 1;
    else
      hi = m;
  }
  return {lo, mid};
}

TangentGraph TangentGraph::from_adjacency(const Grid& grid, std::vector<Node> nodes,
                                          const std::vector<std::vector<NodeId>>& adjacency) {
  if (adjacency.size() != nodes.size())
    throw std::invalid_argument("adjacency size does not match the node count");
  TangentGraph g;
  g.init_geometry(grid);
  g.nodes_ = std::move(nodes);
  g.offsets_.assign(g.nodes_.size() + 1, 0);
  for (size_t u = 0; u < adjacency.size(); ++u)
    g.offsets_[u + 1] = g.offsets_[u] + EdgeId(adjacency[u].size());
  g.targets_.reserve(g.offsets_.back());
  for (const auto& list : adjacency)
    for (NodeId v : list) {
      if (v >= g.nodes_.size()) throw std::invalid_argument("adjacency names a missing node");
      g.targets_.push_back(v);
    }
  g.finish(1);
  return g;
}

TangentGraph TangentGraph::from_parts(const Grid& grid, std::vector<Node> nodes,
                                      std::vector<EdgeId> offsets, std::vector<NodeId> targets,
                                      std::vector<EdgeId> succ) {
  return assemble_saved(grid, std::move(nodes), LargeVector<EdgeId>(offsets.begin(), offsets.end()),
                        LargeVector<NodeId>(targets.begin(), targets.end()),
                        LargeVector<EdgeId>(succ.begin(), succ.end()), {}, false);
}

TangentGraph TangentGraph::from_saved(const Grid& grid, std::vector<Node> nodes,
                                      LargeVector<EdgeId> offsets, LargeVector<NodeId> targets,
                                      LargeVector<EdgeId> succ, LargeVector<EdgeId> reverse) {
  return assemble_saved(grid, std::move(nodes), std::move(offsets), std::move(targets),
                        std::move(succ), std::move(reverse), true);
}

TangentGraph TangentGraph::assemble_saved(const Grid& grid, std::vector<Node> nodes,
                                          LargeVector<EdgeId> offsets, LargeVector<NodeId> targets,
                                          LargeVector<EdgeId> succ, LargeVector<EdgeId> reverse,
                                          bool with_reverse) {
  const size_t n = nodes.size(), m = targets.size();
  if (offsets.size() != n + 1 || offsets.front() != 0 || offsets.back() != m ||
      succ.size() != 2 * m || (with_reverse && reverse.size() != m))
    throw std::invalid_argument("graph arrays have inconsistent sizes");
  for (size_t u = 0; u < n; ++u) {
    const Node& nu = nodes[u];
    if (nu.vx < 0 || nu.vy < 0 || nu.vx > grid.width() || nu.vy > grid.height() ||
        !grid.is_convex_corner(nu.vx, nu.vy) || corner_quadrant(grid, nu.vx, nu.vy) != nu.quadrant)
      throw std::invalid_argument("graph node " + std::to_string(u) + " is not a convex corner");
    if (u > 0 &&
        (nodes[u - 1].vy > nu.vy || (nodes[u - 1].vy == nu.vy && nodes[u - 1].vx >= nu.vx)))
      throw std::invalid_argument("graph nodes are not in row-major order");
    if (offsets[u] > offsets[u + 1])
      throw std::invalid_argument("graph offsets decrease at node " + std::to_string(u));
  }
  LargeVector<double> lengths(m);
  // First every index and range (so that every later read is inside its array), the angular
  // order against the previous edge of the list, and each edge's squared length.
  const auto missing = [] {
    return std::invalid_argument(
        "graph has an edge without its reverse (or a list not in angular order)");
  };
  for (size_t u = 0; u < n; ++u) {
    const Point pu = nodes[u].point();
    const AngleLess order{-nodes[u].quadrant.dir()};
    Point previous{0, 0};
    for (EdgeId e = offsets[u]; e < offsets[u + 1]; ++e) {
      const NodeId v = targets[e];
      if (v >= n || v == u)
        throw std::invalid_argument("graph edge " + std::to_string(e) + " names a bad node");
      const EdgeId b = succ[2 * size_t{e}], en = succ[2 * size_t{e} + 1];
      if (b > en || b < offsets[v] || en > offsets[v + 1])
        throw std::invalid_argument("graph successor range of edge " + std::to_string(e) +
                                    " is out of range");
      const Point d = nodes[v].point() - pu;
      if (with_reverse && e > offsets[u] && !order.list_less(previous, d)) throw missing();
      previous = d;
      lengths[e] = double(dot(d, d));
    }
  }
  // The saved reverses: each edge u -> v names an edge of v's list whose reverse it is (as the
  // lists are disjoint, that edge then leads to u). reverse[r] is a read anywhere in the array,
  // so it is started well ahead: without that, most of this check's time is the waiting.
  if (with_reverse) {
    constexpr size_t kAhead = 32;
    for (size_t u = 0; u < n; ++u) {
      const EdgeId end = offsets[u + 1];
      for (EdgeId e = offsets[u]; e < end; ++e) {
        if (e + kAhead < m)
          __builtin_prefetch(reverse.data() + std::min<size_t>(reverse[e + kAhead], m - 1));
        const NodeId v = targets[e];
        const EdgeId r = reverse[e];
        if (r < offsets[v] || r >= offsets[v + 1] || reverse[r] != e) throw missing();
      }
    }
  }
  // dot(d, d) is an integer below 2^53, held exactly: the lengths are map_length's.
  for (double& l : lengths) l = 0.5 * std::sqrt(l);
  TangentGraph g;
  g.init_geometry(grid);
  // Strictly increasing convex corners, as many as the map has: exactly its corners, which the
  // rank-based node_at relies on.
  if (!g.word_prefix_.empty() &&
      n != g.word_prefix_.back() +
               size_t(std::popcount(g.scanner_.corners().row_words(-1)[g.word_prefix_.size() - 1])))
    throw std::invalid_argument("graph has " + std::to_string(n) +
                                " nodes, the map has a different number of convex corners");
  g.nodes_ = std::move(nodes);
  g.offsets_ = std::move(offsets);
  g.targets_ = std::move(targets);
  g.succ_ = std::move(succ);
  g.lengths_ = std::move(lengths);
  if (with_reverse)
    g.reverse_ = std::move(reverse);
  else
    g.derive_reverse();
  g.set_compact();
  return g;
}

void TangentGraph::derive_reverse() {
  // Each edge u -> v with u < v looks for u in v's list by the list's own angular order: no
  // memory beyond the result (a fresh page's fault can cost more than the search: about 20 us
  // on the 2-core VM of the README's figures).
  const size_t n = nodes_.size(), m = targets_.size();
  const auto missing = [] {
    return std::invalid_argument(
        "graph has an edge without its reverse (or a list not in angular order)");
  };
  constexpr EdgeId kUnset = std::numeric_limits<EdgeId>::max();
  reverse_.assign(m, kUnset);
  for (size_t u = 0; u < n; ++u) {
    const Point pu = nodes_[u].point();
    for (EdgeId e = offsets_[u]; e < offsets_[u + 1]; ++e) {
      const NodeId v = targets_[e];
      if (v < u) continue;  // found from the other end
      const Point pv = nodes_[v].point(), d = pu - pv;
      const AngleLess order{-nodes_[v].quadrant.dir()};
      const int hd = order.half(d);
      const int64_t dd = dot(d, d);
      // list_less(a, d) without branches, and a branch-free lower bound: the comparisons of a
      // binary search are unpredictable, and mispredictions were most of its cost.
      const auto before = [&](EdgeId x) {
        const Point a = nodes_[targets_[x]].point() - pv;
        const int ha = order.half(a);
        const int64_t c = cross(a, d);
        return (ha < hd) | ((ha == hd) & ((c > 0) | ((c == 0) & (dot(a, a) < dd))));
      };
      EdgeId lo = offsets_[v], len = offsets_[v + 1] - offsets_[v];
      while (len > 1) {
        const EdgeId half = len / 2;
        lo = before(lo + half - 1) ? lo + half : lo;
        len -= half;
      }
      if (len == 1 && before(lo)) ++lo;
      if (lo == offsets_[v + 1] || targets_[lo] != u || reverse_[lo] != kUnset) throw missing();
      reverse_[e] = lo;
      reverse_[lo] = e;
    }
  }
  for (EdgeId e = 0; e < m; ++e)
    if (reverse_[e] == kUnset) throw missing();
}

void TangentGraph::finish(unsigned threads, bool paired) {
  const size_t n = nodes_.size(), m = targets_.size();
  set_compact(false);  // each node's reach is set with its sorted list
  lengths_.resize(m);
  succ_.resize(2 * m);
  // With `paired`, where each edge lands when its list is sorted goes to succ_[0, m) until the
  // successor ranges are derived (no fresh pages: a page fault costs about 20 us on the 2-core VM
  // of the README's figures).
  EdgeId* const moved = succ_.data();
  // Sort each list by angle around its node, then derive lengths; then, with every list sorted,
  // the successor range of each directed edge.
  if (paired) {
    // The build sorts integer keys (angle_key, then the squared length): the order of
    // AngleLess::list_less exactly, with a fraction of the work of comparing cross products.
    struct Entry {
      uint64_t key;
      uint32_t dist;  // squared length of the direction halved (vertex points are even)
      EdgeId from;    // index before the sort
    };
    struct Scratch {
      std::vector<Entry> entries;
      std::vector<NodeId> targets;
    };
    std::vector<PerWorker<Scratch>> scratch(std::max(1u, threads));
    parallel_for(n, threads, [&](size_t u, unsigned worker) {
      const Point pu = nodes_[u].point(), ref = -nodes_[u].quadrant.dir();
      const EdgeId b0 = offsets_[u], b1 = offsets_[u + 1];
      auto& [entries, sorted] = scratch[worker].value;
      entries.resize(b1 - b0);
      for (EdgeId e = b0; e < b1; ++e) {
        const Point d = nodes_[targets_[e]].point() - pu, a{d.x / 2, d.y / 2};
        entries[e - b0] = {angle_key(ref, d), uint32_t(dot(a, a)), e};
      }
      std::sort(entries.begin(), entries.end(), [](const Entry& x, const Entry& y) {
        return x.key != y.key ? x.key < y.key : x.dist < y.dist;  // collinear: nearer first
      });
      sorted.resize(b1 - b0);
      for (EdgeId i = 0; i < b1 - b0; ++i) sorted[i] = targets_[entries[i].from];
      for (EdgeId i = 0; i < b1 - b0; ++i) {
        targets_[b0 + i] = sorted[i];
        lengths_[b0 + i] = 0.5 * std::sqrt(double(4 * int64_t{entries[i].dist}));
        moved[entries[i].from] = b0 + i;
      }
      set_reach(NodeId(u));
    });
  } else {
    struct Key {
      int half;
      Point d;
      NodeId v;
    };
    std::vector<PerWorker<std::vector<Key>>> scratch(std::max(1u, threads));
    parallel_for(n, threads, [&](size_t u, unsigned worker) {
      const Point pu = nodes_[u].point();
      const AngleLess order{-nodes_[u].quadrant.dir()};
      auto& keys = scratch[worker].value;
      keys.clear();
      for (EdgeId e = offsets_[u]; e < offsets_[u + 1]; ++e) {
        const Point d = nodes_[targets_[e]].point() - pu;
        keys.push_back({order.half(d), d, targets_[e]});
      }
      std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
        if (a.half != b.half) return a.half < b.half;
        const int64_t c = cross(a.d, b.d);
        if (c != 0) return c > 0;
        return dot(a.d, a.d) < dot(b.d, b.d);  // collinear: nearer first (AngleLess::list_less)
      });
      for (size_t i = 0; i < keys.size(); ++i) {
        targets_[offsets_[u] + i] = keys[i].v;
        lengths_[offsets_[u] + i] = 0.5 * std::sqrt(double(dot(keys[i].d, keys[i].d)));
      }
      set_reach(NodeId(u));
    });
  }
  if (paired) {
    // Each list was only permuted within its node's range, and only u's turn reads the old
    // reverses of u's range: they go to succ_[m, 2m) first and back into u's range of reverse_
    // (in the parallel pass, where a copy of all of them after it was serial).
    EdgeId* const fresh = succ_.data() + m;
    parallel_for(n, threads, [&](size_t u, unsigned) {
      const EdgeId b0 = offsets_[u], b1 = offsets_[u + 1];
      for (EdgeId e = b0; e < b1; ++e) fresh[moved[e]] = moved[reverse_[e]];
      std::copy(fresh + b0, fresh + b1, reverse_.begin() + b0);
    });
  }
  if (!paired) {
    // The assembly from parts (the reference builder): each range on its own, by taut_range.
    parallel_for(n, threads, [&](size_t u, unsigned) {
      for (EdgeId e = offsets_[u]; e < offsets_[u + 1]; ++e) {
        const auto [b, en] = taut_range(nodes_[u].point(), targets_[e]);
        succ_[2 * size_t{e}] = b;
        succ_[2 * size_t{e} + 1] = en;
      }
    });
    derive_reverse();
    return;
  }
  // The build: the ranges of all edges into v in one sweep of v's list. The edges into v are
  // the reverses of v's out-edges, so their directions (from v back to their sources) come in
  // the list's angular order. An edge arriving from direction a in the first half of the order
  // (angle t from the reference, the direction away from v's blocked cell) turns tautly exactly
  // to the out-edges of the second half with angles in (180, t + 180): a prefix of the second
  // half that grows with t. One arriving from the second half (angle t) turns to those of the
  // first half with angles in (t - 180, 180): a suffix that shrinks as t grows. So each bound
  // only moves forward, and the ranges are taut_range's (a test compares them edge by edge),
  // with O(degree) taut tests per node instead of two binary searches per edge.
  std::vector<PerWorker<std::vector<Point>>> dirs(std::max(1u, threads));
  parallel_for(n, threads, [&](size_t v, unsigned worker) {
    const Node& nv = nodes_[v];
    const Point pv = nv.point();
    const AngleLess order{-nv.quadrant.dir()};
    const EdgeId b0 = offsets_[v], b1 = offsets_[v + 1];
    auto& d = dirs[worker].value;
    d.resize(b1 - b0);
    for (EdgeId i = b0; i < b1; ++i) d[i - b0] = nodes_[targets_[i]].point() - pv;
    // taut_turn(source, v, w) from the directions a = source - v and b = w - v.
    const auto taut = [&nv](Point a, Point b) { return taut_turn(a, Point{0, 0}, b, nv.quadrant); };
    const EdgeId mid =
        b0 + EdgeId(std::partition_point(d.begin(), d.end(),
                                         [&](Point a) { return order.half(a) == 0; }) -
                    d.begin());
    EdgeId p = mid;
    for (EdgeId i = b0; i < mid; ++i) {
      while (p < b1 && taut(d[i - b0], d[p - b0])) ++p;
      const size_t e = reverse_[i];
      succ_[2 * e] = mid;
      succ_[2 * e + 1] = p;
    }
    p = b0;
    for (EdgeId i = mid; i < b1; ++i) {
      while (p < mid && !taut(d[i - b0], d[p - b0])) ++p;
      const size_t e = reverse_[i];
      succ_[2 * e] = p;
      succ_[2 * e + 1] = mid;
    }
  });
}

TangentGraph TangentGraph::build(const Grid& grid, const BuildOptions& options) {
  TangentGraph g;
  g.init_geometry(grid);
  {
    // The nodes in the bit order of the scanner's corner plane: row-major, convex_corners' order
    // and the ranks' (node_at), a word at a time instead of a test per vertex.
    const BitPlane& corners = g.scanner_.corners();
    const size_t words = g.word_prefix_.size(), stride = corners.stride();
    const uint64_t* all = corners.row_words(-1);
    g.nodes_.reserve(words ? g.word_prefix_.back() + popcount64(all[words - 1]) : 0);
    for (size_t w = 0; w < words; ++w)
      for (uint64_t bits = all[w]; bits; bits &= bits - 1) {
        const int vy = int(w / stride) - 1,
                  vx = int((w % stride) * 64) + std::countr_zero(bits) - 1;
        g.nodes_.push_back({vx, vy, corner_quadrant(grid, vx, vy)});
      }
  }
  const size_t n = g.nodes_.size();

  // As many as parallel_for uses, before anything is allocated per thread.
  const unsigned threads = detail::worker_count(n, options.threads, kNodesPerChunk);
  const uint64_t budget = options.max_bytes;
  if (budget && graph_bytes(n, 0) > budget) throw GraphTooLarge(n, 0, budget, true);
  // Each worker scans into a vector of its own, reused, and copies each node's lower neighbours
  // into lower[u] at once: one allocation per node, where growing lower[u] by push_back took
  // about ten.
  struct Worker {
    VisibilityScanner::ScanBuffer buffer;
    std::vector<NodeId> out;
  };
  std::vector<PerWorker<Worker>> workers(threads);
  std::vector<std::vector<NodeId>> lower(n);
  // Every edge is found once, from its upper end (or its left end when horizontal): a
  // non-horizontal edge joins two corners of the same type t, and from the upper one it lies in
  // the downward side quadrant (-t, +1); the other side quadrant points up.
  auto scan = [&](size_t u, std::vector<NodeId>& out, VisibilityScanner::ScanBuffer& buffer) {
    const Node& nu = g.nodes_[u];
    const Point pu = nu.point();
    auto visit = [&](int vx, int vy) {  // a convex corner of the map: its id is its rank
      const NodeId v = g.corner_rank(vx, vy);
      if (tangent_direction(g.nodes_[v].quadrant, vertex_point(vx, vy) - pu)) out.push_back(v);
    };
    g.scanner_.scan_quadrant(pu, -nu.quadrant.type(), 1, true, buffer, visit);
    g.scanner_.scan_horizontal(pu, 1, visit);
  };
  constexpr size_t kSamples = 1024;
  if (budget && n > 4 * kSamples) {
    // An estimate first from every (n / kSamples)-th node, about 1/1000 of the build's time, so
    // that a graph far above the budget is refused at once.
    const size_t stride = n / kSamples;
    Worker& w = workers[0].value;
    uint64_t found = 0, sampled = 0;
    for (size_t u = stride / 2; u < n; u += stride, ++sampled) {
      w.out.clear();
      scan(u, w.out, w.buffer);
      found += w.out.size();
    }
    const uint64_t estimate = 2 * found * n / std::max<uint64_t>(1, sampled);
    if (graph_bytes(n, estimate) > budget) throw GraphTooLarge(n, estimate, budget, false);
  }
  // While scanning, the edges found so far: the scan stops once they exceed the budget.
  std::atomic<uint64_t> found{0};
  std::atomic<bool> over{false};
  parallel_for(n, threads, [&](size_t u, unsigned worker) {
    if (over.load(std::memory_order_relaxed)) return;
    Worker& w = workers[worker].value;
    w.out.clear();
    scan(u, w.out, w.buffer);
    lower[u].assign(w.out.begin(), w.out.end());
    if (budget) {
      const uint64_t total = found.fetch_add(w.out.size()) + w.out.size();
      if (graph_bytes(n, 2 * total) > budget) over.store(true);
    }
  });
  if (over.load()) throw GraphTooLarge(n, 2 * found.load(), budget, true);
  uint64_t undirected = 0;
  for (const auto& list : lower) undirected += list.size();
  if (2 * undirected > std::numeric_limits<EdgeId>::max())  // edge ids are 32 bits
    throw GraphTooLarge(n, 2 * undirected, budget, false);
  std::vector<EdgeId> degree(n + 1, 0);
  for (size_t u = 0; u < n; ++u) {
    degree[u] += EdgeId(lower[u].size());
    for (NodeId v : lower[u]) ++degree[v];
  }
  g.offsets_.assign(n + 1, 0);
  for (size_t u = 0; u < n; ++u) g.offsets_[u + 1] = g.offsets_[u] + degree[u];
  g.targets_.resize(g.offsets_.back());
  std::vector<EdgeId> fill(g.offsets_.begin(), g.offsets_.end() - 1);
  g.reverse_.resize(g.targets_.size());  // each edge's reverse, as made here (finish sorts)
  for (size_t u = 0; u < n; ++u)
    for (NodeId v : lower[u]) {
      const EdgeId a = fill[u]++, b = fill[v]++;
      g.targets_[a] = v;
      g.targets_[b] = NodeId(u);
      g.reverse_[a] = b;
      g.reverse_[b] = a;
    }
  g.finish(threads, true);
  return g;
}

}  // namespace taut
