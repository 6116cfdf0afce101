// search.cpp: connecting start and goal, the heuristic, and the two searches over partial paths.
#include "taut/search.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <set>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "taut/homotopy.hpp"

namespace taut {

std::string_view to_string(Status s) {
  switch (s) {
    case Status::k_reached:
      return "k_reached";
    case Status::exhausted:
      return "exhausted";
    case Status::time_limit:
      return "time_limit";
    case Status::memory_limit:
      return "memory_limit";
    case Status::cancelled:
      return "cancelled";
  }
  return "unknown";
}
std::string_view to_string(SearchKind s) {
  return s == SearchKind::best ? "best" : "paper";
}
SearchKind parse_search_kind(std::string_view s) {
  if (s == "best") return SearchKind::best;
  if (s == "paper") return SearchKind::paper;
  throw std::invalid_argument("unknown search '" + std::string(s) + "' (expected best or paper)");
}

double polyline_length(const std::vector<Point>& points) {
  double sum = 0;
  for (size_t i = 1; i < points.size(); ++i) sum += map_length(points[i - 1], points[i]);
  return sum;
}

namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
constexpr uint32_t kGoal = kNone - 1;  // vertex id of a complete path's last entry
constexpr double kInf = std::numeric_limits<double>::infinity();
// PartialPath::level beyond the budget levels: the simplicity-aware bound is exact; the path has
// no simple completion; it was checked for that after its expansion and has one; one of its
// children was found dead.
constexpr uint32_t kExact = 255, kDead = 254, kChecked = 253, kOneDeadChild = 252;
// Partial paths up to this depth keep the box of all their points (one box test ends a walk);
// deeper ones the box of a Fenwick block, so a walk down a long path skips far parts.
constexpr uint32_t kFlatDepth = 64;
// continuation_touches follows at most this many segments.
constexpr uint32_t kLongContinuation = 4096;
// The simplicity-aware bound's search takes at least this many edges (4x that a try more) before
// it stops with a raise in hand.
constexpr uint64_t kBoundBudget = 256;
// Raises at the third budget (without a new path or dead region) before that budget grows.
constexpr uint32_t kLadder = 4;
// simple_bound passes each of at most this many vertices at most once.
constexpr size_t kConflicts = 4;
// PartialPath::depth has 24 bits: a search that would go deeper stops with memory_limit.
constexpr uint32_t kMaxDepth = (1u << 24) - 1;

// A partial path is a leaf of a prefix tree: its last vertex and a link to its parent.
struct PartialPath {
  uint32_t parent;      // kNone for a first segment (from the start)
  uint32_t vertex;      // graph node, or kGoal
  uint32_t in_edge;     // directed edge into vertex, or kNone when it comes from the start
  uint32_t depth : 24;  // segments so far
  // How far the simplicity-aware bound of this path has been computed (simple_bound): 0 never,
  // kExact, kDead or kChecked, else the budget level of the last try.
  uint32_t level : 8;
  double g;  // length so far, map units
  // The vertex's point (kept here so a chain walk touches only the arena) and, once the path is
  // expanded, the bounding box of a block of its points (set_box); doubled coordinates fit 32
  // bits (kMaxSide).
  int32_t x, y;
  int32_t x0, y0, x1, y1;
  // The box covers the path's points from depth `depth & (depth - 1)` (a Fenwick decomposition
  // of the path; from the start up to depth kFlatDepth) to here; Search::jump gives the partial
  // path at that depth, so a walk down the path skips a block whose box misses a segment.
  Point at() const { return {x, y}; }
};

// Partial paths in fixed-size blocks: growth never copies what is stored, so a large search
// keeps to its time limit (a doubling vector would stall for a copy of hundreds of megabytes).
class Arena {
 public:
  static constexpr uint32_t kShift = 15;
  PartialPath& operator[](uint32_t i) { return blocks_[i >> kShift][i & kMask]; }
  const PartialPath& operator[](uint32_t i) const { return blocks_[i >> kShift][i & kMask]; }
  size_t size() const { return size_; }
  void clear() { size_ = 0; }  // blocks are kept for the next query
  void push_back(const PartialPath& p) {
    if ((size_ >> kShift) == blocks_.size())
      blocks_.push_back(std::make_unique_for_overwrite<PartialPath[]>(size_t{1} << kShift));
    (*this)[uint32_t(size_)] = p;
    ++size_;
  }

 private:
  static constexpr uint32_t kMask = (1u << kShift) - 1;
  std::vector<std::unique_ptr<PartialPath[]>> blocks_;
  size_t size_ = 0;
};

struct HeapEntry {
  double f;
  uint32_t id;
  // std heaps are max-heaps: "less" means lower priority, i.e. larger f, then later id.
  bool operator<(const HeapEntry& o) const { return f > o.f || (f == o.f && id > o.id); }
};

// A monotone priority queue (a radix heap): no key pushed is below the last one popped, which
// holds for best-first f = g + h with a consistent h, and for A* with a consistent estimate.
// Keys are the bits of non-negative doubles (ordered like the doubles); among equal keys the
// smallest id comes first (the order of a binary heap on (f, id)), or with ties_by_id false the
// last pushed (A*, whose distances do not depend on it). A push is one bucket append; an entry
// moves to a lower bucket at most once per bit of its key.
class RadixHeap {
 public:
  explicit RadixHeap(bool ties_by_id) : ties_by_id_(ties_by_id) {}
  struct Entry {
    uint64_t key;
    uint32_t id;
  };
  // A bucket: a vector whose append is inlined wherever the heap is pushed (std::vector's is
  // left out of line at some of the bound's call sites, at a few percent of a short query).
  class Bucket {
   public:
    [[gnu::always_inline]] void push_back(const Entry& e) {
      if (size_ == items_.size()) [[unlikely]]
        grow();
      items_[size_++] = e;
    }
    bool empty() const { return size_ == 0; }
    size_t size() const { return size_; }
    void clear() { size_ = 0; }
    void pop_back() { --size_; }
    Entry& back() { return items_[size_ - 1]; }
    Entry& operator[](size_t i) { return items_[i]; }
    const Entry* begin() const { return items_.data(); }
    const Entry* end() const { return items_.data() + size_; }

   private:
    [[gnu::noinline]] void grow() { items_.resize(std::max<size_t>(16, 2 * items_.size())); }
    std::vector<Entry> items_;  // its size is the capacity; the first size_ are in use
    size_t size_ = 0;
  };
  static uint64_t key_of(double f) { return std::bit_cast<uint64_t>(f + 0.0); }
  static double value_of(uint64_t key) { return std::bit_cast<double>(key); }
  void clear() {
    for (auto& b : buckets_) b.clear();
    last_ = 0;
    size_ = 0;
    used_ = 0;
  }
  bool empty() const { return size_ == 0; }
  size_t size() const { return size_; }
  uint64_t last() const { return last_; }  ///< key of the last entry popped (0 before any)
  // A key below the last popped one (an f a rounding error below its parent's) is raised to it.
  [[gnu::always_inline]] void push(uint64_t key, uint32_t id) {
    key = std::max(key, last_);
    const size_t b = bucket(key);
    buckets_[b].push_back({key, id});
    used_ |= uint64_t{b != 0} << ((b - 1) & 63);
    ++size_;
  }
  [[gnu::always_inline]] Entry pop() {
    if (buckets_[0].empty()) {
      // The lowest non-empty bucket; its smallest key becomes the new last, and its entries
      // all land in lower buckets.
      const size_t i = size_t(std::countr_zero(used_)) + 1;
      used_ &= used_ - 1;
      Bucket& b = buckets_[i];
      uint64_t m = b[0].key;
      for (const Entry& e : b) m = std::min(m, e.key);
      last_ = m;
      for (const Entry& e : b) {
        const size_t to = bucket(e.key);
        buckets_[to].push_back(e);
        used_ |= uint64_t{to != 0} << ((to - 1) & 63);
      }
      b.clear();
    }
    Bucket& z = buckets_[0];
    size_t best = z.size() - 1;
    if (ties_by_id_)
      for (size_t j = 0; j + 1 < z.size(); ++j)
        if (z[j].id < z[best].id) best = j;
    const Entry e = z[best];
    z[best] = z.back();
    z.pop_back();
    --size_;
    return e;
  }

 private:
  size_t bucket(uint64_t key) const {
    return key == last_ ? 0 : size_t(64 - std::countl_zero(key ^ last_));
  }
  std::array<Bucket, 65> buckets_;
  uint64_t last_ = 0;
  size_t size_ = 0;
  uint64_t used_ = 0;  // bit b - 1 set: bucket b (1..64) is not empty
  bool ties_by_id_;
};

// Does the closed segment pq meet the open rectangle of cells r? Exact, Liang-Barsky on rationals.
bool segment_meets_rect(Point p, Point q, const AvoidRect& r) {
  const int64_t lo[2] = {2 * int64_t{r.x0}, 2 * int64_t{r.y0}};
  const int64_t hi[2] = {2 * int64_t{r.x1} + 2, 2 * int64_t{r.y1} + 2};
  const int64_t pp[2] = {p.x, p.y}, d[2] = {q.x - p.x, q.y - p.y};
  // The open t-interval (ln/ld, un/ud) where the point is strictly inside, ld, ud > 0.
  int64_t ln = -1, ld = 1, un = 2, ud = 1;  // start wider than [0, 1]
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0) {
      if (!(lo[k] < pp[k] && pp[k] < hi[k])) return false;
      continue;
    }
    int64_t a = lo[k] - pp[k], b = hi[k] - pp[k], den = d[k];
    if (den < 0) {
      std::swap(a, b);
      a = -a;
      b = -b;
      den = -den;
    }
    if (a * ld > ln * den) ln = a, ld = den;  // max of lower bounds
    if (b * ud < un * den) un = b, ud = den;  // min of upper bounds
  }
  // Non-empty (L, U) overlapping [0, 1]: L < U, L < 1, U > 0.
  return ln * ud < un * ld && ln < ld && un > 0;
}

double turn_cosine(Point a, Point b, Point c) {
  const Point d1 = b - a, d2 = c - b;
  const double n = std::sqrt(double(dot(d1, d1))) * std::sqrt(double(dot(d2, d2)));
  return double(dot(d1, d2)) / n;
}

}  // namespace

// Per-edge entries allocated zeroed by the system (calloc: pages are mapped when first written),
// grown only and reused by later queries, with a stamp that each entry compares with its own to
// tell whether the current use wrote it: starting a use neither clears nor touches the entries it
// does not use. Stamps run 1 .. kStamps - 1; when they wrap the array is cleared once.
template <class Entry>
class StampedArray {
 public:
  static constexpr uint32_t kStamps = 1u << 31;
  // Starts a use over `n` entries.
  void reset(size_t n) {
    if (n > size_) {
      std::free(data_);
      size_ = 0;  // stays empty if the allocation fails
      data_ = static_cast<Entry*>(std::calloc(n, sizeof(Entry)));
      if (!data_) throw std::bad_alloc();
      size_ = n;
      stamp_ = 0;
    }
    if (++stamp_ == kStamps) {
      std::memset(static_cast<void*>(data_), 0, size_ * sizeof(Entry));
      stamp_ = 1;
    }
  }
  uint32_t stamp() const { return stamp_; }
  Entry& operator[](size_t e) { return data_[e]; }
  const Entry& operator[](size_t e) const { return data_[e]; }
  size_t bytes() const { return size_ * sizeof(Entry); }
  StampedArray() = default;
  StampedArray(const StampedArray&) = delete;
  StampedArray& operator=(const StampedArray&) = delete;
  ~StampedArray() { std::free(data_); }

 private:
  Entry* data_ = nullptr;
  size_t size_ = 0;
  uint32_t stamp_ = 0;
};

// The heuristic's values per directed edge, stamped with the query that wrote them.
class EdgeValues {
 public:
  struct Entry {
    double h;            // valid when seen == the current stamp
    uint32_t seen : 31;  // stamp of the query that set h
    uint32_t done : 1;   // and that query settled the edge
    uint32_t via;        // the successor edge that gave h (kGoal: finishing at the goal)
  };
  // Starts a query over `n` edges: every value unset, nothing settled.
  void reset(size_t n) { a_.reset(n); }
  double h(size_t e) const { return a_[e].seen == a_.stamp() ? a_[e].h : kInf; }
  uint32_t via(size_t e) const { return a_[e].via; }
  size_t bytes() const { return a_.bytes(); }
  bool settled(size_t e) const { return a_[e].seen == a_.stamp() && a_[e].done; }
  void set(size_t e, double h, uint32_t via) {
    Entry& x = a_[e];
    if (x.seen != a_.stamp()) x.done = 0;
    x.h = h;
    x.seen = a_.stamp();
    x.via = via;
  }
  void settle(size_t e) { a_[e].done = 1; }

 private:
  StampedArray<Entry> a_;
};

// Per directed edge, for one simplicity-aware bound at a time (Search::simple_bound): the best
// cost found and whether the edge's segment touches the path being bounded, stamped with the
// bound that wrote them.
class BoundScratch {
 public:
  enum Touch : uint8_t { untested = 0, clear = 1, touches = 2 };
  // Starts a bound over `n` directed edges.
  void reset(size_t n) { a_.reset(n); }
  double cost(size_t e) const { return mine(e) ? a_[e].cost : kInf; }
  size_t bytes() const { return a_.bytes(); }
  uint32_t pred(size_t e) const { return a_[e].pred; }  // valid where cost is
  Touch touch(size_t e) const { return mine(e) ? a_[e].touch : untested; }
  void set_touch(size_t e, Touch t) { fresh(e).touch = t; }
  void set_cost(size_t e, double c, uint32_t pred) {
    Slot& x = fresh(e);
    x.cost = c;
    x.pred = pred;
    x.expanded = false;
  }
  // Expanded at its current cost (a later, cheaper way opens it again).
  bool expanded(size_t e) const { return mine(e) && a_[e].expanded; }
  void set_expanded(size_t e) { a_[e].expanded = true; }

 private:
  struct Slot {
    double cost;
    uint32_t stamp;
    uint32_t pred;  // the edge before, on the cheapest way found
    Touch touch;
    bool expanded;
  };
  bool mine(size_t e) const { return a_[e].stamp == a_.stamp(); }
  Slot& fresh(size_t e) {
    if (!mine(e)) a_[e] = {kInf, a_.stamp(), kNone, untested, false};
    return a_[e];
  }
  StampedArray<Slot> a_;
};

// Per node, for one query: its distances from the start and to the goal.
struct NodeDistances {
  double from_start, to_goal;
  uint32_t stamp;
};

struct Workspace::Impl {
  Arena arena;
  std::vector<HeapEntry> heap, secondary;  // heap: the start's segments, then paper's layers
  RadixHeap open{true}, backward{false};   // best-first's queue; the heuristic's search
  std::vector<uint32_t> layer;
  // Per directed edge e = (u -> v): the length of the shortest taut continuation to the goal of
  // a path that arrived at v along e; final where settled (the backward search took e), else
  // tentative.
  EdgeValues h;
  std::vector<uint8_t> sees_goal;
  std::vector<NodeId> start_nodes, goal_nodes;
  std::vector<Point> chain;  // points of the partial path being expanded, start first
  VisibilityScanner::ScanBuffer scan;
  // The simplicity-aware bound's search: per-edge costs and its open list (edges; kGoal for
  // the best completion).
  BoundScratch bound;
  RadixHeap bound_open{false};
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
  std::vector<uint32_t> jumps;  // per partial path deeper than kFlatDepth: Search::jump
  // Its reachability searches over nodes, back from the goal and forward from the path's end:
  // a stamp per node (two a bound: one a side) and a queue each.
  std::vector<uint32_t> bound_node_seen;
  uint32_t bound_node_stamp = 0;
  StampedArray<NodeDistances> node_dist;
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
  StampedArray<ConflictHead> conflict_heads;
  // Per partial path whose continuation passed a vertex twice: the vertices its next bound
  // passes once at most (its children's bounds start from them too).
  std::unordered_map<uint32_t, std::vector<NodeId>> conflicts_of;
  std::unordered_map<uint32_t, Witness> witness_of;
  // Per partial path queued again for its edge's h: the backward search's edges since its last
  // bound (Search::advance).
  std::unordered_map<uint32_t, uint64_t> waited;
};

Workspace::Workspace() : impl_(std::make_unique<Impl>()) {}
Workspace::~Workspace() = default;
Workspace::Workspace(Workspace&&) noexcept = default;
Workspace& Workspace::operator=(Workspace&&) noexcept = default;

namespace {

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
  void remember_dead_region();
  // The budget of a bound tried at `level` (4x more a level), and a path's level after it.
  static uint64_t bound_budget(uint32_t level) {
    return kBoundBudget << (2 * std::min<uint32_t>(level, 20));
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
    return ws_.arena[id].depth <= kFlatDepth ? kNone : ws_.jumps[id];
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
  bool backward_step();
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
  uint64_t bound_after_ = 0;         // simple_bound_after, or 0 when the start sees the goal
  uint32_t ticks_ = 0;               // stop_now calls, for the clock check
  // Arena indices are 32-bit (two values are reserved): a larger cap is clamped to that.
  const size_t arena_cap_ = std::min<size_t>(
      opt_.budget.max_partial_paths ? opt_.budget.max_partial_paths : kGoal - 1, kGoal - 1);
  const bool constrained_ = !c_.empty();
};

bool Search::segment_allowed(Point a, Point b) const {
  for (const AvoidRect& r : c_.avoid)
    if (segment_meets_rect(a, b, r)) return false;
  return !c_.segment || c_.segment(a, b);
}

bool Search::turn_allowed(Point a, Point b, Point c) const {
  if (c_.max_turn_deg > 0 && c_.max_turn_deg < 180) {
    const double limit = std::cos(c_.max_turn_deg * M_PI / 180.0);
    if (turn_cosine(a, b, c) < limit - 1e-12) return false;
  }
  return !c_.turn || c_.turn(a, b, c);
}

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
  bound_after_ = sees_directly_ ? 0 : opt_.simple_bound_after;
  res_.stats.start_neighbours = ws_.start_nodes.size();
  res_.stats.goal_neighbours = ws_.goal_nodes.size();

  // The heuristic: exact over taut paths, so consistent. Its backward search starts here and
  // advances on demand; the length bound needs the optimum first, so with it the search runs to
  // the end.
  ws_.node_dist.reset(g_.node_count());
  RadixHeap& pq = ws_.backward;
  pq.clear();
  if (opt_.search == SearchKind::best || c_.max_length_ratio > 0) {
    ws_.h.reset(g_.edge_count() * 2);
    // Seeds: every edge u -> v after which the path can finish at the goal with a taut turn.
    for (NodeId v : ws_.goal_nodes) {
      const Point pv = g_.node(v).point();
      const Quadrant qv = g_.node(v).quadrant;
      const double d = map_length(pv, t_), key = d + from_start(v);
      for (EdgeId x = g_.first_edge(v); x < g_.end_edge(v); ++x) {
        if (!taut_turn(g_.node(g_.target(x)).point(), pv, t_, qv)) continue;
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

bool Search::backward_step() {
  RadixHeap& pq = ws_.backward;
  while (!pq.empty()) {
    if (stop_now()) return false;
    const EdgeId f = pq.pop().id;
    // The first time f comes out its h is final (the estimate is consistent); later entries
    // of f are stale.
    if (ws_.h.settled(f)) continue;
    ws_.h.settle(f);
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

bool Search::advance(EdgeId e, NodeId w, double need, uint64_t cap, uint64_t& steps) {
  const double limit = need + from_start(w);
  uint64_t n = 0;
  do {
    if (!backward_step()) return !stopped_;
  } while (!ws_.h.settled(e) && frontier() <= limit && ++n < cap);
  steps += n + 1;
  return true;
}

double Search::h_of(EdgeId e, NodeId w) const {
  if (opt_.search != SearchKind::best) return straight_h(w);
  return best_h(e, w);
}

double Search::best_h(EdgeId e, NodeId w) const {
  if (ws_.h.settled(e)) return ws_.h.h(e);
  // Not taken yet: at least the frontier less |start w|, and at least the straight line;
  // infinite once the search is over, or for a dead end: no taut successor and no taut turn to
  // the goal (which would have set h).
  if (ws_.backward.empty() || (g_.succ_begin(e) == g_.succ_end(e) && ws_.h.h(e) == kInf))
    return kInf;
  return std::max(frontier() - from_start(w), straight_h(w));
}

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
      if (node.depth <= kFlatDepth) return false;  // the box holds every point down to the start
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

bool Search::continuation_touches(uint32_t id) const {
  const PartialPath& pp = ws_.arena[id];
  EdgeId x = pp.in_edge;
  Point a = pp.at();
  // A very long continuation is not followed to its end: the answer only decides whether a
  // bound is tried.
  for (uint32_t n = 0; n < kLongContinuation; ++n) {
    const bool first = n == 0;
    // h strictly decreases along via, so the walk ends at the goal.
    const uint32_t y = ws_.h.via(x);
    const Point b = y == kGoal ? t_ : g_.node(g_.target(y)).point();
    if (touches_path(id, a, b, first)) return true;
    if (y == kGoal) return false;
    a = b;
    x = y;
  }
  return false;
}

bool Search::inherits_witness(uint32_t id, uint64_t key) {
  const PartialPath& pp = ws_.arena[id];
  if (pp.parent == kNone) return false;
  const auto it = ws_.witness_of.find(pp.parent);
  if (it == ws_.witness_of.end()) return false;
  const Workspace::Impl::Witness w = it->second;
  const auto& pool = ws_.witness_pool;
  if (pool[w.at] != pp.in_edge || RadixHeap::key_of(w.length) > key) return false;
  // The rest avoids the parent's path; its segments but the first (which shares this path's
  // last point) must miss this path's last segment too.
  const Point c = ws_.arena[pp.parent].at(), d = pp.at();
  Point a = d;
  for (uint32_t i = w.at + 1;; ++i) {
    const uint32_t y = pool[i];
    const Point b = y == kGoal ? t_ : g_.node(g_.target(y)).point();
    if (i > w.at + 1 && segments_touch(a, b, c, d)) return false;
    if (y == kGoal) break;
    a = b;
  }
  ws_.witness_of[id] = {w.at + 1, w.length};
  return true;
}

double Search::simple_bound(uint32_t id, double floor, uint64_t budget, bool& exact) {
  // An A* with h admissible but not consistent (edges the backward search has not settled have
  // a lower bound only), made monotone by pathmax: a key below the one being expanded is raised
  // to it, which is still a lower bound of every completion through that edge. So the keys never
  // decrease (a radix heap serves), the first completion taken is the shortest, and the key
  // taken is a lower bound of every completion not found yet.
  exact = false;
  BoundScratch& sc = ws_.bound;
  RadixHeap& open = ws_.bound_open;
  sc.reset(g_.edge_count() * 2);
  open.clear();
  ++res_.stats.simple_bounds;
  const PartialPath& pp = ws_.arena[id];
  const EdgeId e = pp.in_edge;
  const NodeId v = pp.vertex;
  double goal_cost = kInf;  // the best completion found, and its last edge
  EdgeId goal_from = kNone;
  auto& segs = ws_.bound_path;
  segs.clear();
  if (pp.depth <= kFlatDepth) load_chain(id);
  int64_t bx0 = s_.x, by0 = s_.y, bx1 = s_.x, by1 = s_.y;  // the box of the whole path
  for (size_t i = 1; pp.depth <= kFlatDepth && i < ws_.chain.size(); ++i) {
    const Point c = ws_.chain[i - 1], d = ws_.chain[i];
    segs.push_back(
        {std::min(c.x, d.x), std::min(c.y, d.y), std::max(c.x, d.x), std::max(c.y, d.y), c, d});
    bx0 = std::min(bx0, d.x), by0 = std::min(by0, d.y);
    bx1 = std::max(bx1, d.x), by1 = std::max(by1, d.y);
  }
  // Does segment ab touch the path, its last segment excepted when ab starts at v? A long path
  // is walked in the arena (its blocks' boxes), a short one in a local copy with bins.
  const bool deep = pp.depth > kFlatDepth;
  auto& bins = ws_.bound_bins;
  if (!deep) bins.build(segs, bx0, by0, bx1, by1);
  auto touches = [&](Point a, Point b, bool from_v) {
    if (deep) return touches_path(id, a, b, from_v);
    const int64_t x0 = std::min(a.x, b.x), x1 = std::max(a.x, b.x);
    const int64_t y0 = std::min(a.y, b.y), y1 = std::max(a.y, b.y);
    if (x1 < bx0 || x0 > bx1 || y1 < by0 || y0 > by1) return false;
    uint64_t m = bins.candidates(x0, y0, x1, y1);
    if (from_v) m &= ~(uint64_t{1} << (segs.size() - 1));
    for (; m; m &= m - 1) {
      const Workspace::Impl::Segment& q = segs[size_t(std::countr_zero(m))];
      if (q.x1 < x0 || q.x0 > x1 || q.y1 < y0 || q.y0 > y1) continue;
      if (segments_touch(a, b, q.c, q.d)) return true;
    }
    return false;
  };
  // Does the segment of directed edge y (from node `from`) touch the path? Cached per edge.
  auto blocked = [&](EdgeId y, NodeId from, Point a) {
    BoundScratch::Touch t = sc.touch(y);
    if (t == BoundScratch::untested) {
      const NodeId to = g_.target(y);
      t = touches(a, g_.node(to).point(), from == v) ? BoundScratch::touches
                                                     : BoundScratch::clear;
      sc.set_touch(y, t);
      // The test is symmetric but for the exception at v: the reverse edge has the same answer.
      if (from != v && to != v) sc.set_touch(g_.reverse(y), t);
    }
    return t == BoundScratch::touches;
  };
  // A region shown dead for another path, walled in by this one too?
  for (size_t i = 0; e != kNone && i < ws_.dead_regions_used; ++i) {
    const Workspace::Impl::DeadRegion& r = ws_.dead_regions[i];
    if (!std::binary_search(r.edges.begin(), r.edges.end(), e)) continue;
    bool closed = true;
    for (size_t j = 0; closed && j < r.walls.size(); ++j) {
      const NodeId from = g_.target(g_.reverse(r.walls[j]));
      closed = blocked(r.walls[j], from, g_.node(from).point());
    }
    for (size_t j = 0; closed && j < r.finishes.size(); ++j) {
      const NodeId b = g_.target(r.finishes[j]);
      closed = touches(g_.node(b).point(), t_, b == v);
    }
    if (closed) return kInf;
  }
  auto& taken = ws_.bound_taken;
  auto& walls = ws_.bound_walls;
  auto& finishes = ws_.bound_finishes;
  taken.clear(), walls.clear(), finishes.clear();
  const Point pv = pp.at();
  if (e != kNone) {
    sc.set_cost(e, pp.g, kNone);
    // A lower bound (e may not be settled yet: a waiting path's), never a tentative value.
    open.push(RadixHeap::key_of(pp.g + best_h(e, v)), e);
  } else {
    // A first segment: the continuations start with the start's taut range at v.
    if (ws_.sees_goal[v] && taut_turn(s_, pv, t_, g_.node(v).quadrant)) {
      goal_cost = pp.g + map_length(pv, t_);
      open.push(RadixHeap::key_of(goal_cost), kGoal);
    }
    const auto [first, end] = g_.taut_range(s_, v);
    for (EdgeId y = first; y < end; ++y) {
      const double hy = best_h(y, g_.target(y));
      if (hy == kInf || blocked(y, v, pv)) continue;
      sc.set_cost(y, pp.g + g_.length(y), kNone);
      open.push(RadixHeap::key_of(pp.g + g_.length(y) + hy), y);
    }
  }
  // Alongside, one step each, a search back from the goal and one forward from v, over nodes
  // and segments that miss the path, ignoring tautness (so each reaches at least what a taut
  // continuation can): when either runs out before they meet, the path and the obstacles
  // separate v from the goal and no continuation exists. Whichever side is smaller decides,
  // where the A* would have to exhaust v's side edge by edge.
  auto& seen = ws_.bound_node_seen;
  auto& back = ws_.bound_back;
  auto& fwd = ws_.bound_fwd;
  if (seen.size() < g_.node_count()) {
    seen.assign(g_.node_count(), 0);
    ws_.bound_node_stamp = 0;
  }
  if (ws_.bound_node_stamp > UINT32_MAX - 2) {
    std::fill(seen.begin(), seen.end(), 0);
    ws_.bound_node_stamp = 0;
  }
  const uint32_t stamp = ws_.bound_node_stamp + 1, fstamp = stamp + 1;  // back, forward
  ws_.bound_node_stamp = fstamp;
  back.clear();
  fwd.clear();
  size_t seeds = 0, head = 0, fhead = 0;
  bool apart = true;  // false once the two searches met
  // Marks node n reached from the goal; false when the forward search has it (they met).
  auto reach = [&](NodeId n) {
    if (seen[n] == fstamp) return apart = false;
    seen[n] = stamp;
    back.push_back(n);
    return true;
  };
  // Marks node n reached from v; false when it meets the search back or sees the goal.
  auto reach_fwd = [&](NodeId n) {
    if (seen[n] == stamp ||
        (ws_.sees_goal[n] && !touches(g_.node(n).point(), t_, n == v)))
      return apart = false;
    seen[n] = fstamp;
    fwd.push_back(n);
    return true;
  };
  reach_fwd(v);
  // Each returns false when its side is exhausted while they are apart.
  auto back_step = [&] {
    while (seeds < ws_.goal_nodes.size()) {
      const NodeId b = ws_.goal_nodes[seeds++];
      if (seen[b] == stamp || touches(g_.node(b).point(), t_, b == v)) continue;
      reach(b);
      return true;
    }
    if (head == back.size()) return false;
    const NodeId a = back[head++];
    for (EdgeId z = g_.first_edge(a); z < g_.end_edge(a); ++z) {
      const NodeId c = g_.target(z);
      if (seen[c] == stamp || blocked(g_.reverse(z), c, g_.node(c).point())) continue;
      if (!reach(c)) return true;
    }
    return true;
  };
  auto fwd_step = [&] {
    if (fhead == fwd.size()) return false;
    const NodeId a = fwd[fhead++];
    const Point pa = g_.node(a).point();
    for (EdgeId z = g_.first_edge(a); z < g_.end_edge(a); ++z) {
      const NodeId c = g_.target(z);
      if (seen[c] == fstamp || blocked(z, a, pa)) continue;
      if (!reach_fwd(c)) return true;
    }
    return true;
  };
  // Has a side run out while they are apart? The search back starts once the A* has not
  // finished within its first budget.
  auto separated = [&](uint64_t pops) {
    return apart && pops >= kBoundBudget && (!back_step() || (apart && !fwd_step()));
  };
  // A path whose earlier bound (or its parent's) found a continuation passing a vertex twice is
  // searched with those vertices passed once at most.
  auto& of = ws_.conflicts_of;
  auto it = of.empty() ? of.end() : of.find(id);
  if (it == of.end() && pp.parent != kNone && !of.empty()) it = of.find(pp.parent);
  if (it != of.end()) {
    const std::vector<NodeId> conflicts = it->second;
    ++res_.stats.vertex_bounds;
    bool ex = false;
    const size_t at = ws_.witness_pool.size();  // where an exact search leaves its continuation
    const double r = conflict_search(id, floor, budget, ex, conflicts, blocked, touches, separated);
    if (stopped_ || r == kInf || !ex) return r;
    return accept_witness(id, r, at, conflicts, exact);
  }
  for (uint64_t pops = 0; !open.empty(); ++pops) {
    // (separated(pops), written out: the loop is hot.)
    if (apart && pops >= kBoundBudget && (!back_step() || (apart && !fwd_step()))) return kInf;
    if ((pops & 63) == 63 && stop_now()) return floor;
    const RadixHeap::Entry top = open.pop();
    // Every key left is at least this one. Stop early only with a raise in hand.
    const double f = RadixHeap::value_of(top.key);
    if (pops >= budget && f > floor) return f;
    if (top.id == kGoal) {
      // The witness: the edges after e, back from the last one, then the goal.
      auto& pool = ws_.witness_pool;
      const size_t at = pool.size();
      for (uint32_t x = goal_from; x != kNone && x != e; x = sc.pred(x)) pool.push_back(x);
      std::reverse(pool.begin() + ptrdiff_t(at), pool.end());
      pool.push_back(kGoal);
      return accept_witness(id, goal_cost, at, {}, exact);
    }
    const EdgeId x = top.id;
    if (sc.expanded(x)) continue;  // taken already at this cost
    sc.set_expanded(x);
    taken.push_back(x);
    const double cost_x = sc.cost(x);
    ++res_.stats.simple_bound_steps;
    const NodeId b = g_.target(x);
    const Point pb = g_.node(b).point();
    // Segments from v are the continuation's first: they may share v with the path's last one.
    const bool first = b == v;
    if (ws_.sees_goal[b] &&
        taut_turn(g_.node(g_.target(g_.reverse(x))).point(), pb, t_, g_.node(b).quadrant)) {
      if (touches(pb, t_, first)) {
        finishes.push_back(x);
      } else {
        const double cost = cost_x + map_length(pb, t_);
        if (cost < goal_cost) {
          goal_cost = cost;
          goal_from = x;
          open.push(RadixHeap::key_of(cost), kGoal);
        }
      }
    }
    for (EdgeId y = g_.succ_begin(x); y < g_.succ_end(x); ++y) {
      const double cost = cost_x + g_.length(y);
      if (cost >= sc.cost(y)) continue;
      const double hy = best_h(y, g_.target(y));
      if (hy == kInf) continue;
      if (blocked(y, b, pb)) {
        walls.push_back(y);
        continue;
      }
      sc.set_cost(y, cost, x);
      open.push(RadixHeap::key_of(cost + hy), y);
    }
  }
  // Every taut continuation from e stays among the edges taken, or meets a wall or a finish
  // that touches the path (an edge with h infinite has no continuation at all): kept for
  // other paths ending in the region (docs/search.md).
  if (e != kNone) remember_dead_region();
  return kInf;
}

double Search::accept_witness(uint32_t id, double value, size_t at,
                              std::vector<NodeId> conflicts, bool& exact) {
  auto& pool = ws_.witness_pool;
  if (conflicts.size() < kConflicts &&
      (!conflicts.empty() ||
       res_.stats.expansions - expansions_at_path_ >= opt_.vertex_bound_after)) {
    const NodeId p = repeated_vertex(at);
    if (p != kNone) {
      // The continuation passes p twice: a lower bound only. The path is queued again at it
      // and, taken again, searched with p passed once at most.
      pool.resize(at);
      conflicts.push_back(p);
      ws_.conflicts_of[id] = std::move(conflicts);
      exact = false;
      return value;
    }
  }
  ws_.witness_of[id] = {uint32_t(at), value};
  exact = true;
  return value;
}

NodeId Search::repeated_vertex(size_t at) {
  auto& vs = ws_.bound_vertices;
  vs.clear();
  for (size_t i = at; ws_.witness_pool[i] != kGoal; ++i)
    vs.push_back(g_.target(ws_.witness_pool[i]));
  std::sort(vs.begin(), vs.end());
  const auto it = std::adjacent_find(vs.begin(), vs.end());
  return it == vs.end() ? kNone : *it;
}

template <class Blocked, class Touches, class Separated>
double Search::conflict_search(uint32_t id, double floor, uint64_t budget, bool& exact,
                               const std::vector<NodeId>& conflicts, Blocked& blocked,
                               Touches& touches, Separated& separated) {
  exact = false;
  RadixHeap& open = ws_.bound_open;
  open.clear();
  auto& states = ws_.conflict_states;
  auto& heads = ws_.conflict_heads;
  states.clear();
  heads.reset(g_.edge_count() * 2);
  const PartialPath& pp = ws_.arena[id];
  const EdgeId e = pp.in_edge;
  const NodeId v = pp.vertex;
  const Point pv = pp.at();
  auto state = [&](EdgeId y, uint32_t m) {
    auto& h = heads[y];
    if (h.stamp != heads.stamp()) h = {heads.stamp(), kNone};
    for (uint32_t i = h.first; i != kNone; i = states[i].next)
      if (states[i].mask == m) return i;
    states.push_back({y, m, kInf, kNone, h.first, false});
    return h.first = uint32_t(states.size() - 1);
  };
  auto bit = [&](NodeId n) {
    for (size_t k = 0; k < conflicts.size(); ++k)
      if (conflicts[k] == n) return uint32_t{1} << k;
    return uint32_t{0};
  };
  double goal_cost = kInf;
  uint32_t goal_from = kNone;
  uint32_t seed = kNone;
  if (e != kNone) {
    seed = state(e, 0);
    states[seed].cost = pp.g;
    open.push(RadixHeap::key_of(pp.g + best_h(e, v)), seed);
  } else {
    if (ws_.sees_goal[v] && taut_turn(s_, pv, t_, g_.node(v).quadrant)) {
      goal_cost = pp.g + map_length(pv, t_);
      open.push(RadixHeap::key_of(goal_cost), kGoal);
    }
    const auto [first, end] = g_.taut_range(s_, v);
    for (EdgeId y = first; y < end; ++y) {
      const double hy = best_h(y, g_.target(y));
      if (hy == kInf || blocked(y, v, pv)) continue;
      const uint32_t sy = state(y, bit(g_.target(y)));
      states[sy].cost = pp.g + g_.length(y);
      open.push(RadixHeap::key_of(pp.g + g_.length(y) + hy), sy);
    }
  }
  for (uint64_t pops = 0; !open.empty(); ++pops) {
    if (separated(pops)) return kInf;
    if ((pops & 63) == 63 && stop_now()) return floor;
    const RadixHeap::Entry top = open.pop();
    const double f = RadixHeap::value_of(top.key);
    if (pops >= budget && f > floor) return f;
    if (top.id == kGoal) {
      auto& pool = ws_.witness_pool;
      const size_t at = pool.size();
      for (uint32_t x = goal_from; x != kNone && x != seed; x = states[x].pred)
        pool.push_back(states[x].edge);
      std::reverse(pool.begin() + ptrdiff_t(at), pool.end());
      pool.push_back(kGoal);
      exact = true;
      return goal_cost;
    }
    const uint32_t sx = top.id;
    if (states[sx].expanded) continue;
    states[sx].expanded = true;
    const EdgeId x = states[sx].edge;
    const uint32_t m = states[sx].mask;
    const double cost_x = states[sx].cost;
    ++res_.stats.simple_bound_steps;
    const NodeId b = g_.target(x);
    const Point pb = g_.node(b).point();
    const bool first = b == v;
    if (ws_.sees_goal[b] &&
        taut_turn(g_.node(g_.target(g_.reverse(x))).point(), pb, t_, g_.node(b).quadrant) &&
        !touches(pb, t_, first)) {
      const double cost = cost_x + map_length(pb, t_);
      if (cost < goal_cost) {
        goal_cost = cost;
        goal_from = sx;
        open.push(RadixHeap::key_of(cost), kGoal);
      }
    }
    for (EdgeId y = g_.succ_begin(x); y < g_.succ_end(x); ++y) {
      const NodeId w = g_.target(y);
      const uint32_t bw = bit(w);
      if (m & bw) continue;
      const double cost = cost_x + g_.length(y);
      const double hy = best_h(y, w);
      if (hy == kInf || blocked(y, b, pb)) continue;
      const uint32_t sy = state(y, m | bw);
      if (cost >= states[sy].cost) continue;
      states[sy].cost = cost;
      states[sy].pred = sx;
      states[sy].expanded = false;
      open.push(RadixHeap::key_of(cost + hy), sy);
    }
  }
  return kInf;
}

void Search::remember_dead_region() {
  ladder_ = 0;
  Workspace::Impl::DeadRegion& r = ws_.dead_regions[ws_.dead_region_next];
  ws_.dead_region_next = (ws_.dead_region_next + 1) % ws_.dead_regions.size();
  ws_.dead_regions_used = std::min(ws_.dead_regions_used + 1, ws_.dead_regions.size());
  auto sorted = [](std::vector<uint32_t>& from, std::vector<uint32_t>& to) {
    std::sort(from.begin(), from.end());
    from.erase(std::unique(from.begin(), from.end()), from.end());
    to.swap(from);  // the region keeps the buffer; the bound gets the region's old one
  };
  sorted(ws_.bound_taken, r.edges);
  sorted(ws_.bound_walls, r.walls);
  sorted(ws_.bound_finishes, r.finishes);
}

uint32_t Search::add(uint32_t parent, uint32_t depth, uint32_t vertex, uint32_t in_edge, double g,
                     Point at) {
  ws_.arena.push_back(
      {parent, vertex, in_edge, depth, 0, g, int32_t(at.x), int32_t(at.y), 0, 0, 0, 0});
  return uint32_t(ws_.arena.size() - 1);
}

void Search::set_box(uint32_t id) {
  PartialPath& p = ws_.arena[id];
  const uint32_t d = p.depth, from = d <= kFlatDepth ? 0 : d & (d - 1);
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
  if (d > kFlatDepth) {
    if (ws_.jumps.size() <= id) ws_.jumps.resize(size_t{id} + 1, kNone);
    ws_.jumps[id] = k;
  }
}

size_t Search::memory_bytes() const {
  return ws_.arena.size() * sizeof(PartialPath) +
         (ws_.open.size() + ws_.backward.size() + ws_.bound_open.size()) *
             sizeof(RadixHeap::Entry) +
         (ws_.heap.size() + ws_.secondary.size()) * sizeof(HeapEntry) +
         ws_.layer.size() * sizeof(uint32_t) + ws_.h.bytes() + ws_.bound.bytes() +
         ws_.witness_pool.size() * sizeof(uint32_t) +
         ws_.witness_of.size() * (sizeof(Workspace::Impl::Witness) + 2 * sizeof(void*)) +
         ws_.waited.size() * (sizeof(uint64_t) + 3 * sizeof(void*)) +
         (ws_.sees_goal.size() + ws_.bound_node_seen.size() * sizeof(uint32_t)) +
         (ws_.bound_back.size() + ws_.bound_fwd.size()) * sizeof(NodeId) +
         ws_.node_dist.bytes() +
         ws_.conflict_states.size() * sizeof(Workspace::Impl::ConflictState) +
         ws_.conflict_heads.bytes() +
         ws_.conflicts_of.size() * (kConflicts * sizeof(NodeId) + 6 * sizeof(void*)) +
         dead_region_bytes();
}

bool Search::stop_slow() {
  const Budget& b = opt_.budget;
  if (ws_.arena.size() >= arena_cap_ ||
      (b.max_memory_mb && memory_bytes() > (b.max_memory_mb << 20))) {
    res_.status = Status::memory_limit;
  } else if (b.cancel && b.cancel->load(std::memory_order_relaxed)) {
    res_.status = Status::cancelled;
  } else if (b.time_limit_ms > 0 && elapsed_ms() > b.time_limit_ms) {
    res_.status = Status::time_limit;
  } else {
    return false;
  }
  stopped_ = true;
  return true;
}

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
  for (EdgeId f = b; f < e; ++f) {
    const NodeId w = g_.target(f);
    const double hw = h_of(f, w);
    if (hw == kInf) continue;
    const double gw = pp.g + g_.length(f);
    if (gw + hw > bound_) continue;
    const Point pw = g_.node(w).point();
    if constexpr (kConstrained)
      if (!turn_allowed(prev, pv, pw) || !segment_allowed(pv, pw)) continue;
    if (!simple(pw)) continue;
    const uint32_t child = add(id, pp.depth + 1, w, f, gw, pw);
    if (kConstrained && c_.partial) {
      load_chain(child);
      if (!c_.partial(ws_.chain, gw)) continue;
    }
    emit(child, gw + hw);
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

void Search::record(uint32_t id) {
  load_chain(id);
  // With small obstacles merged, a path whose word without them was taken already is skipped:
  // paths come out shortest first, so the one kept of each group is its shortest.
  if (merge_ && !merged_.insert(merge_->word(ws_.chain)).second) return;
  res_.paths.push_back({ws_.chain, ws_.arena[id].g, elapsed_ms()});
}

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
          // Its siblings may all be dead for the same reason: once two of them are, check the
          // ancestors that were expanded without a bound, each once, with a budget of twice
          // what this proof took, and mark the dead ones.
          if (pp.parent == kNone) continue;
          PartialPath& parent = ws_.arena[pp.parent];
          if (parent.level == 0) {
            parent.level = kOneDeadChild;
            continue;
          }
          if (parent.level != kOneDeadChild) continue;
          const uint64_t budget = 2 * (res_.stats.simple_bound_steps - steps_before) + kBoundBudget;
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

void Search::run() {
  ws_.arena.clear();
  ws_.jumps.clear();
  ws_.witness_pool.clear();
  ws_.witness_of.clear();
  ws_.conflicts_of.clear();
  ws_.waited.clear();
  ws_.dead_regions_used = ws_.dead_region_next = 0;
  ws_.heap.clear();
  ws_.secondary.clear();
  if (stopped_) return;  // the budget ran out in connect(); the status says which
  // Segments from the start: to every node it sees tangentially, and straight to the goal.
  ws_.chain.assign(1, s_);
  for (NodeId v : ws_.start_nodes) {
    const double hv = straight_h(v);  // a lower bound for best-first too
    const Point pv = g_.node(v).point();
    const double gv = map_length(s_, pv);
    if (gv + hv > bound_ || !segment_allowed(s_, pv)) continue;
    const uint32_t id = add(kNone, 1, v, kNone, gv, pv);
    if (c_.partial && !c_.partial({s_, pv}, gv)) continue;
    ws_.heap.push_back({gv + hv, id});
  }
  if (sees_directly_) {
    const double d = map_length(s_, t_);
    if (d <= bound_ && segment_allowed(s_, t_) && (!c_.partial || c_.partial({s_, t_}, d))) {
      const uint32_t id = add(kNone, 1, kGoal, kNone, d, t_);
      ws_.heap.push_back({d, id});
    }
  }
  if (opt_.search == SearchKind::best) {
    best_first();
  } else {
    paper();
  }
  if (opt_.search == SearchKind::paper)
    std::stable_sort(res_.paths.begin(), res_.paths.end(),
                     [](const Path& a, const Path& b) { return a.length < b.length; });
  res_.stats.peak_partial_paths = ws_.arena.size();
  res_.stats.memory_bytes = memory_bytes();
}

}  // namespace

QueryResult find_paths(const TangentGraph& graph, Cell start, Cell goal,
                       const QueryOptions& options, Workspace& workspace) {
  const Grid& grid = graph.grid();
  for (const auto& [c, what] : {std::pair{start, "start"}, std::pair{goal, "goal"}}) {
    std::string where = "(";
    where += std::to_string(c.x);
    where += ',';
    where += std::to_string(c.y);
    where += ')';
    if (!grid.in_bounds(c))
      throw std::invalid_argument(std::string(what) + " " + where + " is outside the " +
                                  std::to_string(grid.width()) + "x" +
                                  std::to_string(grid.height()) + " map");
    if (grid.blocked(c))
      throw std::invalid_argument(std::string(what) + " " + where + " is blocked");
  }
  if (options.unlimited_k && options.constraints.max_length_ratio <= 0)
    throw std::invalid_argument("asking for all classes needs a length bound (max_length_ratio)");
  if (!options.unlimited_k && options.k < 1)
    throw std::invalid_argument("k must be at least 1, got " + std::to_string(options.k));
  if (options.constraints.max_length_ratio > 0 && options.constraints.max_length_ratio < 1)
    throw std::invalid_argument("max_length_ratio must be at least 1");
  for (const AvoidRect& r : options.constraints.avoid)
    if (r.x0 > r.x1 || r.y0 > r.y1)
      throw std::invalid_argument("avoid rectangle has x0 > x1 or y0 > y1");

  QueryResult result;
  const auto t0 = std::chrono::steady_clock::now();
  auto ms_since = [](auto t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
  };
  if (graph.regions().label(start) != graph.regions().label(goal)) {
    result.reachable = false;
    result.status = Status::exhausted;
    result.stats.connect_ms = ms_since(t0);
    return result;
  }
  if (start == goal) {
    const Point s = centre_point(start);
    result.paths.push_back({{s, s}, 0.0});
    result.status = options.unlimited_k || options.k > 1 ? Status::exhausted : Status::k_reached;
    result.stats.connect_ms = ms_since(t0);
    return result;
  }
  Search search(graph, start, goal, options, workspace.impl(), result);
  search.connect();
  result.stats.connect_ms = ms_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  search.run();
  result.stats.search_ms = ms_since(t1);
  return result;
}

QueryResult find_paths(const TangentGraph& graph, Cell start, Cell goal,
                       const QueryOptions& options) {
  Workspace ws;
  return find_paths(graph, start, goal, options, ws);
}

}  // namespace taut
