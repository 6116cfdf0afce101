// taut/search.hpp: K topologically distinct paths between two cells (MODEL.md).
//
// Implements and extends: Z. Yao, W. Wang, "An efficient tangent based topologically distinctive
// path finding for grid maps". Two searches over partial taut paths on the tangent graph:
//  - SearchKind::paper: the paper's breadth-first search with priority limitation (Algorithm 11);
//  - SearchKind::best: best-first with an exact, consistent heuristic (the shortest taut
//    continuation to the goal per directed edge, docs/search.md): complete paths come out in
//    non-decreasing length, so the result is exactly the K shortest homotopy classes of simple taut
//    paths, the first one optimal.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string_view>
#include <vector>

#include "taut/budget.hpp"
#include "taut/path.hpp"
#include "taut/tangent_graph.hpp"

namespace taut {

enum class SearchKind { best, paper };
/// Why a search stopped.
enum class Status {
  k_reached,     ///< K paths were found
  exhausted,     ///< fewer classes exist than asked for; all of them were returned
  time_limit,    ///< the time budget ran out; the paths found so far are returned
  memory_limit,  ///< the memory cap (or the cap on partial paths) was hit; the paths so far
                 ///< are returned
  cancelled,     ///< the caller's cancel flag was raised
};
std::string_view to_string(Status s);
std::string_view to_string(SearchKind s);
/// Parses "best" or "paper" (taut/query.hpp's parse_search); throws std::invalid_argument
/// otherwise.
SearchKind parse_search_kind(std::string_view s);

/// @brief A cell rectangle no segment may touch (inclusive cell bounds).
struct AvoidRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

/// @brief Constraints beyond the model's own (MODEL.md), in the paper's three kinds. Every path
/// that satisfies them is still a taut path, so the answers stay in distinct classes.
struct Constraints {
  /// Edge-transfer: the turning angle at every bend is at most this many degrees (<= 0: off).
  double max_turn_deg = 0;
  /// Iteration: every path is at most this times the optimal length (<= 0: off).
  double max_length_ratio = 0;
  /// Point-transfer: no segment may touch these cell rectangles.
  std::vector<AvoidRect> avoid;
  /// User point-transfer constraint on a segment (doubled coordinates); true keeps it.
  std::function<bool(Point from, Point to)> segment;
  /// User edge-transfer constraint on a bend a -> b -> c; true keeps it.
  std::function<bool(Point a, Point b, Point c)> turn;
  /// User iteration constraint on a whole partial path (its points so far, and its length in
  /// map units); true keeps it.
  std::function<bool(const std::vector<Point>& points, double length)> partial;

  bool empty() const {
    return max_turn_deg <= 0 && max_length_ratio <= 0 && avoid.empty() && !segment && !turn &&
           !partial;
  }
};

/// @brief What to search for, and the budgets.
struct QueryOptions {
  int k = 10;                ///< number of paths wanted (>= 1; see unlimited_k)
  bool unlimited_k = false;  ///< all classes (only with a bound: max_length_ratio)
  SearchKind search = SearchKind::best;
  Budget budget;  ///< time, memory, cancellation (taut/budget.hpp: the same defaults everywhere)
  /// best: the simplicity-aware bound (docs/search.md) is tried on partial paths taken after
  /// this many expansions without a new path (from the first one when the start sees the goal);
  /// once two paths are found, 4x this many when start and goal are 32 cells apart or more.
  /// 0 tries it on every one. A tuning knob: the answer is the same for every value.
  uint64_t simple_bound_after = 64;
  /// best: a partial path whose edge the heuristic has not settled waits at most this many
  /// edges of the heuristic's search before its simplicity-aware bound is tried (4x more at each
  /// later try); 0: it waits until the edge is settled. A tuning knob: the answer is the same
  /// for every value.
  uint64_t bound_after_waiting = 4096;
  /// best: when a bound's continuation passes a vertex twice (so is not simple), the path's
  /// next bound passes that vertex once at most (docs/search.md), once the search has made
  /// this many expansions without a new path; before, such a continuation is followed as it is.
  /// A tuning knob: the answer is the same for every value.
  uint64_t vertex_bound_after = 64;
  Constraints constraints;
  /// Paths that differ only around obstacles (8-connected groups of blocked cells not joined to
  /// the border) of fewer cells than this count as one class: of each such group of classes only
  /// the shortest path is returned, and k counts groups. 0 or 1: every obstacle counts (the
  /// default). Sensor specks on a SLAM map otherwise make classes a few centimetres apart.
  size_t min_obstacle_cells = 0;
};

/// @brief Counters of one query.
struct QueryStats {
  double connect_ms = 0;  ///< visibility of start and goal, reachability (and, with a length
                          ///< bound, the whole heuristic; else it advances during the search)
  double search_ms = 0;
  uint64_t expansions = 0;          ///< partial paths taken from the queue and extended
  size_t peak_partial_paths = 0;    ///< partial paths stored at the end (the arena only grows)
  size_t memory_bytes = 0;          ///< what Budget::max_memory_mb counts, at the end
  uint64_t simple_bounds = 0;       ///< simplicity-aware bounds computed (docs/search.md)
  uint64_t simple_bound_steps = 0;  ///< edges those bounds' searches took, all together
  uint64_t vertex_bounds = 0;       ///< of those bounds, searched passing some vertices once at
                                    ///< most (their earlier continuation passed one twice)
  uint64_t heuristic_steps = 0;     ///< edges best-first's backward heuristic search settled
  size_t start_neighbours = 0;
  size_t goal_neighbours = 0;
};

/// @brief The answer to one query.
struct QueryResult {
  Status status = Status::exhausted;
  bool reachable = true;    ///< false when start and goal lie in different free regions
  std::vector<Path> paths;  ///< in non-decreasing length, rank 0 first
  QueryStats stats;
};

/// @brief Reusable per-thread memory of the searches. One workspace serves one query at a time;
/// use one per thread to run queries on one graph in parallel.
class Workspace {
 public:
  Workspace();
  ~Workspace();
  Workspace(Workspace&&) noexcept;
  Workspace& operator=(Workspace&&) noexcept;
  struct Impl;  ///< private to the search (src/search/)

 private:
  friend QueryResult find_paths(const TangentGraph&, Cell, Cell, const QueryOptions&, Workspace&);
  std::unique_ptr<Impl> impl_;
};

/// Finds up to options.k paths from the centre of `start` to the centre of `goal`.
/// Throws std::invalid_argument when a cell is outside the map or blocked, or an option is
/// out of range (k < 1 without unlimited_k, unlimited_k without max_length_ratio), and
/// std::length_error for a graph of 2^31 directed edge slots or more.
QueryResult find_paths(const TangentGraph& graph, Cell start, Cell goal,
                       const QueryOptions& options, Workspace& workspace);
/// The same with a temporary workspace.
QueryResult find_paths(const TangentGraph& graph, Cell start, Cell goal,
                       const QueryOptions& options = {});

}  // namespace taut
