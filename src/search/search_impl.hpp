// search/search_impl.hpp: the query's state (Workspace::Impl) and the Search class, whose parts
// live in this folder: the query's driver (find_paths.cpp), connecting start and goal
// (connect.cpp), the backward heuristic (heuristic.cpp), the partial-path tree's walks
// (partial_paths.cpp), the constraint predicates (constraints.cpp), the simplicity-aware bound
// (bound.cpp), successor generation (expand.hpp) and the two strategies (best_first.cpp,
// paper.cpp). The helpers every loop calls are defined here, inline.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <set>
#include <unordered_map>
#include <vector>

#include "search/constants.hpp"
#include "search/partial_paths.hpp"
#include "search/radix_heap.hpp"
#include "search/stamped_array.hpp"
#include "taut/homotopy.hpp"
#include "taut/search.hpp"

namespace taut {

struct Workspace::Impl {
  detail::Arena arena;
  // heap: the segments from the start (Search::run), handed to the strategy; secondary: the
  // paper's queue of every partial path made (its layers are taken from it into `layer`).
  std::vector<detail::HeapEntry> heap, secondary;
  detail::RadixHeap open{true}, backward{false};  // best-first's queue; the heuristic's search
  std::vector<uint32_t> layer;
  // Per directed edge e = (u -> v): the length of the shortest taut continuation to the goal of
  // a path that arrived at v along e; final where settled (the backward search took e), else
  // tentative.
  detail::EdgeValues h;
  std::vector<uint8_t> sees_goal;
  std::vector<NodeId> start_nodes, goal_nodes;
  // Points of the partial path last loaded (Search::load_chain), start first.
  std::vector<Point> chain;
  VisibilityScanner::ScanBuffer scan;
  // The simplicity-aware bound's search: per-edge costs and its open list (edges; kGoal for
  // the best completion).
  detail::BoundScratch bound;
  detail::RadixHeap bound_open{false};
  // The bounded path's segments with their boxes, start first (tested against every new segment).
  struct Segment {
    int64_t x0, y0, x1, y1;
    Point c, d;
  };
  std::vector<Segment> bound_path;
  // Which of those (at most 64) segments a box can meet, by coordinate bins: per axis, the
  // segments whose low end's bin is at most b, and those whose high end's bin is at least b.
  // A box's candidates are the AND of four lookups, a superset of the segments whose boxes it
  // meets.
  struct SegmentBins {
    int64_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the path's box
    int shift_x = 0, shift_y = 0;
    std::array<uint64_t, 64> lo_x{}, hi_x{}, lo_y{}, hi_y{};
    static int shift_for(int64_t span) {
      int s = 0;
      while ((span >> s) >= 64) ++s;
      return s;
    }
    // Box x0..x1, y0..y1 of the path (every segment inside it).
    void build(const std::vector<Segment>& segs, int64_t bx0, int64_t by0, int64_t bx1,
               int64_t by1) {
      x0 = bx0, y0 = by0, x1 = bx1, y1 = by1;
      shift_x = shift_for(bx1 - bx0), shift_y = shift_for(by1 - by0);
      lo_x.fill(0), hi_x.fill(0), lo_y.fill(0), hi_y.fill(0);
      for (size_t i = 0; i < segs.size(); ++i) {
        const uint64_t bit = uint64_t{1} << i;
        lo_x[bin_x(segs[i].x0)] |= bit, hi_x[bin_x(segs[i].x1)] |= bit;
        lo_y[bin_y(segs[i].y0)] |= bit, hi_y[bin_y(segs[i].y1)] |= bit;
      }
      for (size_t b = 1; b < 64; ++b) lo_x[b] |= lo_x[b - 1], lo_y[b] |= lo_y[b - 1];
      for (size_t b = 63; b-- > 0;) hi_x[b] |= hi_x[b + 1], hi_y[b] |= hi_y[b + 1];
    }
    size_t bin_x(int64_t x) const { return size_t((x - x0) >> shift_x); }
    size_t bin_y(int64_t y) const { return size_t((y - y0) >> shift_y); }
    // The box must meet the path's box (so its clamped ends bin inside it).
    uint64_t candidates(int64_t qx0, int64_t qy0, int64_t qx1, int64_t qy1) const {
      return lo_x[bin_x(std::min(qx1, x1))] & hi_x[bin_x(std::max(qx0, x0))] &
             lo_y[bin_y(std::min(qy1, y1))] & hi_y[bin_y(std::max(qy0, y0))];
    }
  };
  SegmentBins bound_bins;
  std::vector<uint32_t> jumps;  // per partial path deeper than kFlatBoxDepth: Search::jump
  // Its reachability searches over nodes, back from the goal and forward from the path's end:
  // a stamp per node (two a bound: one a side) and a queue each.
  std::vector<uint32_t> bound_node_seen;
  uint32_t bound_node_stamp = 0;
  detail::StampedArray<detail::NodeDistances> node_dist;
  // One bit per directed edge slot: the edge can continue (it has a taut successor, or its
  // target sees the goal). A node's bits are written the first time a query asks for them
  // (node_live has the query's stamp then); the rest are stale and never read.
  std::vector<uint64_t> live_bits;
  detail::StampedArray<detail::NodeStamp> node_live;
  std::vector<NodeId> bound_back, bound_fwd;
  // Dead regions: when a bound's A* runs out, the edges it took (sorted), the edges it could not
  // take because they touch the path (walls), and the edges it took whose finish at the goal
  // touches the path. Another path whose last edge lies in the region and which touches every
  // wall and finish too is dead without a search (checked first in Search::simple_bound). The
  // last eight are kept.
  struct DeadRegion {
    std::vector<uint32_t> edges, walls, finishes;
  };
  std::array<DeadRegion, 8> dead_regions;
  size_t dead_regions_used = 0, dead_region_next = 0;
  std::vector<uint32_t> bound_taken, bound_walls, bound_finishes;  // of the current bound
  // Witnesses: the continuation an exact bound found, as edges ending with kGoal, in one pool;
  // per partial path the witness of its bound (or the rest of its parent's) and its length.
  struct Witness {
    uint32_t at;    // offset in witness_pool
    double length;  // of the whole completed path
  };
  std::vector<uint32_t> witness_pool;
  std::vector<NodeId> bound_vertices;  // repeated_vertex's
  // Search::conflict_search's states: an edge and which of the conflict vertices the way to it
  // passed; per edge the first of its states (a list through `next`, a few at most).
  struct ConflictState {
    EdgeId edge;
    uint32_t mask;
    double cost;
    uint32_t pred;  // the state before, on the cheapest way found
    uint32_t next;  // the edge's next state
    bool expanded;
  };
  struct ConflictHead {
    uint32_t stamp;
    uint32_t first;
  };
  std::vector<ConflictState> conflict_states;
  detail::StampedArray<ConflictHead> conflict_heads;
  // Per partial path whose continuation passed a vertex twice: the vertices its next bound
  // passes once at most (its children's bounds start from them too).
  std::unordered_map<uint32_t, std::vector<NodeId>> conflicts_of;
  std::unordered_map<uint32_t, Witness> witness_of;
  // Per partial path queued again for its edge's h: the backward search's edges since its last
  // bound (what Search::advance took for it, added up by best_first).
  std::unordered_map<uint32_t, uint64_t> waited;
};

namespace detail {

class Search {
 public:
  Search(const TangentGraph& graph, Cell start, Cell goal, const QueryOptions& options,
         Workspace::Impl& ws, QueryResult& result)
      : g_(graph),
        s_(centre_point(start)),
        t_(centre_point(goal)),
        opt_(options),
        c_(options.constraints),
        ws_(ws),
        res_(result),
        want_(options.unlimited_k ? std::numeric_limits<size_t>::max() : size_t(options.k)),
        clock_start_(std::chrono::steady_clock::now()) {
    if (options.min_obstacle_cells > 1)
      merge_ = std::make_unique<HomotopyWords>(graph.grid(), options.min_obstacle_cells);
  }

  void connect();
  void run();

 private:
  using Clock = std::chrono::steady_clock;
  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(Clock::now() - clock_start_).count();
  }
  bool segment_allowed(Point a, Point b) const;
  bool turn_allowed(Point a, Point b, Point c) const;
  // Collects the points of partial path id into ws_.chain (start first).
  void load_chain(uint32_t id);
  // The segment from the end of partial path `from` (kNone: the start) to p touches none of that
  // path's segments but the last one (the no-loop rule). Walks the prefix tree; every path on it
  // has been expanded, so has its box. The paper's search tests a segment when it makes it,
  // best-first when it takes the path from the queue.
  bool simple_after(uint32_t from, Point p) const;
  // Does segment ab touch a segment of partial path id (whose box is set), the last one excepted
  // with skip_last?
  bool touches_path(uint32_t id, Point a, Point b, bool skip_last) const;
  // Does the cheapest taut continuation of partial path id (its in-edge settled), followed along
  // the backward search's choices, touch the path? When it does not, that continuation avoids
  // the path and the bound below could not raise f: none is computed.
  bool continuation_touches(uint32_t id) const;
  // Does partial path id continue its parent's witness (the first edge of it), with the rest not
  // touching its last segment and no longer than `key`? Then that rest is its own witness: its
  // bound is exact at key without a search.
  bool inherits_witness(uint32_t id, uint64_t key);
  // A lower bound on the length of every simple completion of partial path id (arrived at a node
  // along a settled edge, or a start segment): with the shortest taut continuation none of whose
  // segments touches the path (docs/search.md), by an A* over directed edges with h as its
  // estimate. Returns that length (exact = true) when it reaches the goal, kInf when nothing is
  // left (no simple completion exists), or, once it has taken `budget` edges, the first key
  // taken above `floor` (a raised lower bound).
  double simple_bound(uint32_t id, double floor, uint64_t budget, bool& exact);
  // A vertex that the continuation at `at` in the witness pool (edges, then kGoal) passes twice;
  // kNone if none.
  NodeId repeated_vertex(size_t at);
  // An exact bound `value` whose continuation is at `at` in the witness pool becomes the path's
  // witness; or, when the continuation passes a vertex twice (and the search has gone on long
  // without a new path), a raise, the vertex added to `conflicts` for the path's next bound.
  [[gnu::noinline]] double accept_witness(uint32_t id, double value, size_t at,
                                          std::vector<NodeId> conflicts, bool& exact);
  // simple_bound's search again, over (edge, which of `conflicts` passed) so that each of those
  // vertices is passed at most once; its continuation at the end of the witness pool when exact.
  // (Not inlined: it is rare, and inlined it would crowd simple_bound's own hot loop.)
  template <class Blocked, class Touches, class Separated>
  [[gnu::noinline]] double conflict_search(uint32_t id, double floor, uint64_t budget, bool& exact,
                                           const std::vector<NodeId>& conflicts, Blocked& blocked,
                                           Touches& touches, Separated& separated);
  // The first steps of every continuation of partial path pp, for simple_bound's searches:
  // seed(edge, cost, key) for its own edge, or for a start segment seed(kGoal, ...) for
  // finishing at once and seed(y, ...) for each edge of the start's taut range at v whose
  // segment misses the path (`blocked`).
  template <class Blocked, class Seed>
  void seed_continuations(const PartialPath& pp, Blocked& blocked, Seed&& seed);
  void remember_dead_region();
  // The budget of a bound tried at `level` (4x more a level), and a path's level after it.
  uint64_t bound_budget(uint32_t level) const {
    return first_budget_ << (2 * std::min<uint32_t>(level, 20));
  }
  static uint32_t level_after(bool exact, uint32_t level) {
    return exact ? kExact : std::min<uint32_t>(level + 1, kOneDeadChild - 1);
  }
  // Has the budget run out (Budget)? The clock is read and the memory counted every 32 calls
  // (a few hundred partial paths, tens of kilobytes, can come between two counts).
  bool stop_now() {
    if (stopped_) return true;
    const std::atomic<bool>* c = opt_.budget.cancel;
    if ((++ticks_ & 31) != 0 && ws_.arena.size() < arena_cap_ &&
        !(c && c->load(std::memory_order_relaxed)))
      return false;
    return stop_slow();
  }
  [[gnu::noinline]] bool stop_slow();
  // What the query holds beyond the graph: partial paths, queues, per-edge and per-node arrays.
  size_t memory_bytes() const;
  size_t dead_region_bytes() const {
    size_t n = ws_.bound_taken.size() + ws_.bound_walls.size() + ws_.bound_finishes.size();
    for (size_t i = 0; i < ws_.dead_regions_used; ++i) {
      const auto& r = ws_.dead_regions[i];
      n += r.edges.size() + r.walls.size() + r.finishes.size();
    }
    return n * sizeof(uint32_t);
  }
  // A partial path one segment longer than parent (kNone: from the start) ending at vertex.
  [[gnu::always_inline]] inline uint32_t add(uint32_t parent, uint32_t depth, uint32_t vertex,
                                             uint32_t in_edge, double g, Point at);
  // The box of partial path id from its parent's (set when the parent was expanded); every
  // path a chain walk passes has been expanded, so has its box.
  [[gnu::always_inline]] inline void set_box(uint32_t id);
  // The partial path where the box of partial path id (expanded) begins; kNone: the start.
  uint32_t jump(uint32_t id) const {
    return ws_.arena[id].depth <= kFlatBoxDepth ? kNone : ws_.jumps[id];
  }
  // Extends partial path id with every allowed successor; calls emit(child id, f).
  // With lazy, the no-loop test is left to the caller (done when the child is taken).
  // kConstrained false compiles every extra-constraint test out: the default query pays nothing.
  template <bool kConstrained, class Emit>
  void expand(uint32_t id, bool lazy, Emit&& emit);
  template <class Emit>
  void expand_any(uint32_t id, bool lazy, Emit&& emit) {
    if (constrained_) {
      expand<true>(id, lazy, emit);
    } else {
      expand<false>(id, lazy, emit);
    }
  }
  void record(uint32_t id);
  // The heuristic of best-first for a path that arrived at w along directed edge e: the exact
  // length of the shortest taut continuation to the goal (simplicity aside), by a backward A*
  // over directed edges (towards the start: key h + |start w|, a consistent estimate) advanced
  // only as far as the search asks; a lower bound until then. The paper's search uses the
  // straight-line distance.
  [[gnu::always_inline]] inline double h_of(EdgeId e, NodeId w) const;
  // h_of of best-first (the simplicity-aware bound is best-first's only).
  [[gnu::always_inline]] inline double best_h(EdgeId e, NodeId w) const;
  // Calls f(y) for each edge y in [b, e) of node w's list that can continue (not a dead_end),
  // in order: the bits of w's list are derived once a query, and the dead ends, most of a
  // range on a street map, cost a bit each.
  template <class F>
  [[gnu::always_inline]] void for_live(NodeId w, EdgeId b, EdgeId e, F&& f) {
    if (b >= e) return;
    const uint64_t* bits = live_bits_of(w);
    const size_t last = (e - 1) >> 6;
    for (size_t i = b >> 6; i <= last; ++i) {
      uint64_t m = bits[i];
      if (i == b >> 6) m &= ~uint64_t{0} << (b & 63);
      if (i == last) m &= ~uint64_t{0} >> (63 - ((e - 1) & 63));
      for (; m; m &= m - 1) f(EdgeId(i << 6) + EdgeId(std::countr_zero(m)));
    }
  }
  const uint64_t* live_bits_of(NodeId w) {
    NodeStamp& k = ws_.node_live[w];
    if (k.stamp != ws_.node_live.stamp()) {
      k.stamp = ws_.node_live.stamp();
      uint64_t* bits = ws_.live_bits.data();
      for (EdgeId y = g_.first_edge(w); y < g_.end_edge(w); ++y) {
        const uint64_t bit = uint64_t{1} << (y & 63);
        if (dead_end(y, g_.target(y)))
          bits[y >> 6] &= ~bit;
        else
          bits[y >> 6] |= bit;
      }
    }
    return ws_.live_bits.data();
  }
  // Edge e into w has no taut successor and w does not see the goal: no continuation, so h is
  // infinite. Tested before the per-edge arrays are read: most successors of a bound's step on
  // a street map are such dead ends, and the two words of succ_ and the byte of sees_goal are
  // in cache where e's heuristic and scratch entries are not.
  [[gnu::always_inline]] bool dead_end(EdgeId e, NodeId w) const {
    return g_.succ_begin(e) == g_.succ_end(e) && !ws_.sees_goal[w];
  }
  double straight_h(NodeId w) const { return dist(w).to_goal; }
  [[gnu::always_inline]] double from_start(NodeId w) const { return dist(w).from_start; }
  // |start w| and |w goal|, computed once a query.
  [[gnu::always_inline]] const NodeDistances& dist(NodeId w) const {
    NodeDistances& d = ws_.node_dist[w];
    if (d.stamp != ws_.node_dist.stamp()) {
      const Point p = g_.node(w).point();
      d = {map_length(s_, p), map_length(p, t_), ws_.node_dist.stamp()};
    }
    return d;
  }
  // Runs the backward search until e (into w) is settled, or its lower bound passes `need`, or
  // it has taken `cap` edges (always one step at least), adding the edges it took to `steps`;
  // false when the budget stopped it.
  bool advance(EdgeId e, NodeId w, double need, uint64_t cap, uint64_t& steps);
  // Takes the backward search's next entry that settles an edge; returns how many edges it
  // settled, 0 when the search is over or the budget stopped it.
  uint32_t backward_step();
  // Queues the batch of the edges that settled edge e = u -> v continues (heuristic.cpp): they
  // end at u, so their key is h(e) + |u v| + |start u|; `floor`, the key that settled e, keeps
  // the queue monotone where rounding would put it below.
  void push_batch(EdgeId e, uint64_t floor) {
    const EdgeId r = g_.reverse(e);
    if (g_.succ_begin(r) == g_.succ_end(r)) return;  // nothing continues along e
    const uint64_t key = RadixHeap::key_of(ws_.h.h(e) + g_.length(e) + from_start(g_.target(r)));
    ws_.backward.push(std::max(key, floor), e | kBatch);
  }
  // Every edge not settled has key h + |start w| at least this.
  double frontier() const { return RadixHeap::value_of(ws_.backward.last()); }
  void best_first();
  void paper();

  const TangentGraph& g_;
  const Point s_, t_;
  const QueryOptions& opt_;
  const Constraints& c_;
  Workspace::Impl& ws_;
  QueryResult& res_;
  const size_t want_;
  const Clock::time_point clock_start_;
  bool sees_directly_ = false;
  double bound_ = kInf;  // max_length_ratio bound on any path length
  bool stopped_ = false;
  uint64_t expansions_at_path_ = 0;  // expansions when the last complete path was taken
  uint32_t ladder_ = 0;  // raises at the third budget or later since a new path or dead region
  // min_obstacle_cells: the words without the small obstacles, and those of the paths kept.
  std::unique_ptr<HomotopyWords> merge_;
  std::set<HomotopyWords::Word> merged_;
  uint64_t first_budget_ = kBoundBudget;  // bound_budget(0), set by connect()
  uint64_t bound_after_ = 0;              // simple_bound_after, or 0 when the start sees the goal
  uint32_t ticks_ = 0;                    // stop_now calls, for the clock check
  // Arena indices are 32-bit (two values are reserved): a larger cap is clamped to that.
  const size_t arena_cap_ = std::min<size_t>(
      opt_.budget.max_partial_paths ? opt_.budget.max_partial_paths : kGoal - 1, kGoal - 1);
  const bool constrained_ = !c_.empty();
};

// The helpers the loops of several files call, defined here so that every caller inlines them
// (the library is built without link-time optimisation).

inline uint32_t Search::add(uint32_t parent, uint32_t depth, uint32_t vertex, uint32_t in_edge,
                            double g, Point at) {
  ws_.arena.push_back(
      {parent, vertex, in_edge, depth, 0, g, int32_t(at.x), int32_t(at.y), 0, 0, 0, 0});
  return uint32_t(ws_.arena.size() - 1);
}

inline void Search::set_box(uint32_t id) {
  PartialPath& p = ws_.arena[id];
  const uint32_t d = p.depth, from = d <= kFlatBoxDepth ? 0 : d & (d - 1);
  int32_t x0 = p.x, y0 = p.y, x1 = p.x, y1 = p.y;
  // Points from depth `from` to d - 1: the blocks of the parent, its jump, ... down to `from`.
  uint32_t k = p.parent;
  while (k != kNone && ws_.arena[k].depth > from) {
    const PartialPath& q = ws_.arena[k];
    x0 = std::min(x0, q.x0), y0 = std::min(y0, q.y0);
    x1 = std::max(x1, q.x1), y1 = std::max(y1, q.y1);
    k = jump(k);
  }
  if (k == kNone) {  // the block starts at the start
    x0 = std::min(x0, int32_t(s_.x)), y0 = std::min(y0, int32_t(s_.y));
    x1 = std::max(x1, int32_t(s_.x)), y1 = std::max(y1, int32_t(s_.y));
  } else {
    x0 = std::min(x0, ws_.arena[k].x), y0 = std::min(y0, ws_.arena[k].y);
    x1 = std::max(x1, ws_.arena[k].x), y1 = std::max(y1, ws_.arena[k].y);
  }
  p.x0 = x0, p.y0 = y0, p.x1 = x1, p.y1 = y1;
  if (d > kFlatBoxDepth) {
    if (ws_.jumps.size() <= id) ws_.jumps.resize(size_t{id} + 1, kNone);
    ws_.jumps[id] = k;
  }
}

inline double Search::h_of(EdgeId e, NodeId w) const {
  if (opt_.search != SearchKind::best) return straight_h(w);
  return best_h(e, w);
}

inline double Search::best_h(EdgeId e, NodeId w) const {
  if (dead_end(e, w)) return kInf;
  if (ws_.h.settled(e)) return ws_.h.h(e);
  // Not taken yet: at least the frontier less |start w|, and at least the straight line;
  // infinite once the search is over, or for a dead end: no taut successor and no taut turn to
  // the goal (which would have set h).
  if (ws_.backward.empty() || (g_.succ_begin(e) == g_.succ_end(e) && ws_.h.h(e) == kInf))
    return kInf;
  return std::max(frontier() - from_start(w), straight_h(w));
}

inline bool Search::advance(EdgeId e, NodeId w, double need, uint64_t cap, uint64_t& steps) {
  const double limit = need + from_start(w);
  uint64_t n = 0;
  do {
    const uint32_t k = backward_step();
    if (k == 0) return !stopped_;
    n += k;
  } while (!ws_.h.settled(e) && frontier() <= limit && n < cap);
  steps += n;
  return true;
}

}  // namespace detail
}  // namespace taut
