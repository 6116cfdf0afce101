// search/find_paths.cpp: the query's entry point (checks, trivial answers, the two phases), the
// Search driver (run, recording paths, the budget) and the small public helpers of search.hpp.
#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>
#include <utility>

#include "search/search_impl.hpp"
#include "taut/query.hpp"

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
  return query::parse_search(s, "search");
}

double polyline_length(const std::vector<Point>& points) {
  double sum = 0;
  for (size_t i = 1; i < points.size(); ++i) sum += map_length(points[i - 1], points[i]);
  return sum;
}

Workspace::Workspace() : impl_(std::make_unique<Impl>()) {}
Workspace::~Workspace() = default;
Workspace::Workspace(Workspace&&) noexcept = default;
Workspace& Workspace::operator=(Workspace&&) noexcept = default;

namespace detail {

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
         (ws_.bound_back.size() + ws_.bound_fwd.size()) * sizeof(NodeId) + ws_.node_dist.bytes() +
         ws_.node_live.bytes() + ws_.live_bits.size() * sizeof(uint64_t) +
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

void Search::record(uint32_t id) {
  load_chain(id);
  // With small obstacles merged, a path whose word without them was taken already is skipped:
  // paths come out shortest first, so the one kept of each group is its shortest.
  if (merge_ && !merged_.insert(merge_->word(ws_.chain)).second) return;
  res_.paths.push_back({ws_.chain, ws_.arena[id].g, elapsed_ms()});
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

}  // namespace detail

QueryResult find_paths(const TangentGraph& graph, Cell start, Cell goal,
                       const QueryOptions& options, Workspace& workspace) {
  query::validate(graph.grid(), start, goal, options);
  // The heuristic's search tells its batches by the top bit of an edge id (search/heuristic.cpp):
  // 2^31 directed edges (some 60 GB of graph) are beyond it. The ids go up to edge_slots()
  // (2 * edge_count() but for an updated graph's unused slots).
  if (graph.edge_slots() >= detail::kBatch)
    throw std::length_error("the graph has " + std::to_string(graph.edge_slots()) +
                            " directed edge slots; the search takes fewer than 2^31");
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
  detail::Search search(graph, start, goal, options, *workspace.impl_, result);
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
