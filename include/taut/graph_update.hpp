// taut/graph_update.hpp: the tangent graph of a changed map, derived from the graph before the
// change (docs/dynamic.md).
//
// The update recomputes visibility only where a change can matter: the corners at the changed
// areas are scanned in full, the corners that may see an area where cells became free (found by
// scans from its sides) only toward it, and the old edges through an area are re-checked. The old
// graph is not touched (queries on it may run while an update runs); the result is a new,
// independent graph equal to a fresh build of the changed map, array for array.
#pragma once

#include <cstddef>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "taut/grid.hpp"
#include "taut/tangent_graph.hpp"

namespace taut {

/// @brief What an update did (for the benchmark, the CLI's replay and tests).
struct UpdateStats {
  size_t changed_cells = 0;    ///< cells whose state changed
  size_t areas = 0;            ///< rectangles the changed cells were grouped into
  size_t rescanned_nodes = 0;  ///< corners at the changed areas, scanned in every direction
  size_t cone_scans = 0;       ///< (corner, area) pairs scanned toward an area with freed cells
  size_t checked_edges = 0;    ///< old edges through an area, re-checked or dropped
  size_t changed_lists = 0;    ///< adjacency lists that differ from the old graph's
  size_t slots = 0;            ///< the result's edge_slots() (unused ones included)
  size_t moved_lists = 0;      ///< changed lists that outgrew their slot and moved
  size_t refilled_slots = 0;   ///< of those, the ones that moved into slots freed before
  size_t compactions = 0;      ///< 1 when the lists were moved together again (in place)
};

/// The graph of `graph.grid()` with the cells in `blocked` blocked and those in `freed` free.
/// A listed cell that already has the new state is no change. Throws std::invalid_argument
/// when a cell lies outside the map or is listed in both.
///
/// `spare`, when given, is a graph nobody uses any more (no query runs on it, as the graph
/// before the previous update in a replanning loop): the result is made in its memory and
/// *spare is left empty. Fresh memory costs page faults, which on the 2-core VM of the README's
/// figures cost far more than the update itself (docs/dynamic.md).
///
/// `threads`: 1 does everything on the calling thread; 0 (all hardware threads, as for
/// TangentGraph::build) or more lets a large update bring the spare's memory up to date on a
/// second thread beside the rest (docs/dynamic.md). The result is the same.
TangentGraph update_graph(const TangentGraph& graph, std::span<const Cell> blocked,
                          std::span<const Cell> freed, UpdateStats* stats = nullptr,
                          TangentGraph* spare = nullptr, unsigned threads = 0);

/// The graph of `new_grid`, a map of the same size as graph.grid() (std::invalid_argument
/// otherwise), from the cells in which the two differ.
TangentGraph update_graph(const TangentGraph& graph, const Grid& new_grid,
                          UpdateStats* stats = nullptr, TangentGraph* spare = nullptr,
                          unsigned threads = 0);

/// The cells blocked in `to` but not in `from` and those free in `to` but blocked in `from`, in
/// row-major order. Throws std::invalid_argument when the sizes differ.
void diff_maps(const Grid& from, const Grid& to, std::vector<Cell>& blocked,
               std::vector<Cell>& freed);

/// @brief Spares for graphs shared between threads as std::shared_ptr<const TangentGraph> (a
/// version per update, each query holding the one it started on): a graph shared through
/// share() comes back to its pool when its last holder lets it go, and take() hands it to the
/// next update_graph as its spare. So a loop that updates the latest version gets the graph
/// before the one it updates, as a replanning loop passes it, and a graph still held anywhere
/// is never reused. Holds at most one graph (the last given back); safe from any thread.
class SparePool {
 public:
  /// g, shared; when the last copy of the result is destroyed, g's memory goes to `pool`.
  static std::shared_ptr<const TangentGraph> share(TangentGraph&& g,
                                                   std::shared_ptr<SparePool> pool);
  /// The graph given back last, or null; taken, so no other update gets it.
  std::unique_ptr<TangentGraph> take();

 private:
  std::mutex mutex_;
  std::unique_ptr<TangentGraph> spare_;
};

/// Empty when the two graphs are equal: the same map, nodes, lists (in order), successor
/// ranges, reverses and lengths; otherwise the first difference, in words (the update's tests,
/// its fuzz target and `taut replay --check` compare an updated graph with a fresh build).
std::string graph_difference(const TangentGraph& a, const TangentGraph& b);

}  // namespace taut
