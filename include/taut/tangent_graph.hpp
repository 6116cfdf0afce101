// taut/tangent_graph.hpp: the tangent graph of a grid map (MODEL.md, "Tangent graph").
//
// Nodes are the convex corners; an edge joins two corners whose segment is legal and tangent at
// both ends. Each node's out-edges are sorted by angle so that the taut successors of any incoming
// direction form one contiguous range, precomputed per directed edge. Immutable once built.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "taut/geometry.hpp"
#include "taut/grid.hpp"
#include "taut/large_vector.hpp"
#include "taut/visibility.hpp"

namespace taut {

using NodeId = uint32_t;
using EdgeId = uint32_t;  ///< Index of a directed edge in the CSR arrays.

struct UpdateDelta;    // what an update changed (graph_update.cpp)
struct UpdateScratch;  // an update's working memory (graph_update.cpp)

/// Holds the working memory an update used, for the next update made in the same graph's
/// memory; a copy of a graph starts without any (it is memory, not data).
struct UpdateScratchHolder {
  UpdateScratchHolder() noexcept;
  UpdateScratchHolder(const UpdateScratchHolder&) noexcept;
  UpdateScratchHolder(UpdateScratchHolder&&) noexcept;
  UpdateScratchHolder& operator=(const UpdateScratchHolder&) noexcept;
  UpdateScratchHolder& operator=(UpdateScratchHolder&&) noexcept;
  ~UpdateScratchHolder();
  std::unique_ptr<UpdateScratch> memory;
};

/// @brief A tangent-graph node: a convex corner at grid vertex (vx, vy).
struct Node {
  int32_t vx = 0;
  int32_t vy = 0;
  Quadrant quadrant;
  Point point() const { return vertex_point(vx, vy); }
  friend bool operator==(const Node&, const Node&) = default;
};

/// @brief Options of the graph build.
struct BuildOptions {
  /// Worker threads; 0 means all hardware threads.
  unsigned threads = 0;
  /// Memory budget of the graph in bytes (graph_bytes); 0 means none. build() throws
  /// GraphTooLarge before the edge arrays are allocated when the graph would exceed it.
  uint64_t max_bytes = 0;
};

/// Bytes a graph with `nodes` nodes and `directed_edges` directed edges takes while it is built
/// and after (48 per node, 28 per directed edge: the CSR arrays, lengths, successor ranges,
/// reverses, and the build's per-node lists), without the map's own planes.
constexpr uint64_t graph_bytes(uint64_t nodes, uint64_t directed_edges) {
  return 48 * nodes + 28 * directed_edges;
}

/// @brief Thrown by TangentGraph::build when the graph would exceed BuildOptions::max_bytes.
/// The builder knows it from a sample of the nodes (every n/1024-th one, scanned first: an
/// estimate), or from the edges found so far while scanning (a lower bound).
class GraphTooLarge : public std::runtime_error {
 public:
  GraphTooLarge(uint64_t nodes, uint64_t directed_edges, uint64_t budget, bool lower_bound)
      : std::runtime_error("the tangent graph is larger than its memory budget"),
        nodes(nodes),
        directed_edges(directed_edges),
        budget_bytes(budget),
        lower_bound(lower_bound) {}
  uint64_t bytes() const { return graph_bytes(nodes, directed_edges); }
  uint64_t nodes;
  uint64_t directed_edges;  ///< estimated (or, with lower_bound, found so far)
  uint64_t budget_bytes;
  bool lower_bound;  ///< true: at least this large (the scan stopped); false: an estimate
};

/// @brief The tangent graph with its taut-successor ranges; shareable across threads.
class TangentGraph {
 public:
  TangentGraph() = default;

  /// Builds the graph with the row-band visibility scan, in parallel over nodes. Throws
  /// GraphTooLarge when options.max_bytes is set and the graph would exceed it.
  static TangentGraph build(const Grid& grid, const BuildOptions& options = {});
  /// Assembles a graph from its parts (used by the file loader and the reference builder); the
  /// adjacency lists are sorted and the successor ranges derived here. Each list in `adjacency`
  /// holds the neighbours of the node with the same index.
  static TangentGraph from_adjacency(const Grid& grid, std::vector<Node> nodes,
                                     const std::vector<std::vector<NodeId>>& adjacency);

  /// Assembles a graph from arrays saved by a previous build (the graph file loader): the lists
  /// must already be sorted and `succ` hold the successor ranges (2 per directed edge). Checks
  /// every size and index and throws std::invalid_argument when one is out of range; it does not
  /// re-derive the geometry (the file's checksum guards that).
  static TangentGraph from_parts(const Grid& grid, std::vector<Node> nodes,
                                 std::vector<EdgeId> offsets, std::vector<NodeId> targets,
                                 std::vector<EdgeId> succ);
  /// The same with each edge's reverse saved too (2 per directed edge in `succ`, 1 in
  /// `reverse`): nothing is derived but the lengths. Checks, besides from_parts' checks, that
  /// every list is strictly in angular order and that `reverse` pairs each edge u -> v with an
  /// edge v -> u whose reverse it is; throws std::invalid_argument otherwise.
  static TangentGraph from_saved(const Grid& grid, std::vector<Node> nodes,
                                 LargeVector<EdgeId> offsets, LargeVector<NodeId> targets,
                                 LargeVector<EdgeId> succ, LargeVector<EdgeId> reverse);

  const Grid& grid() const { return grid_; }
  const LineOfSight& line_of_sight() const { return los_; }
  const VisibilityScanner& scanner() const { return scanner_; }
  const Regions& regions() const { return regions_; }

  size_t node_count() const { return nodes_.size(); }
  /// Number of unordered edges.
  size_t edge_count() const { return live_edges_ / 2; }
  /// Bound on the directed edge ids (the size of an array indexed by them). It is
  /// 2 * edge_count() in the compact layout; a graph made by update_graph may have unused slots.
  size_t edge_slots() const { return targets_.size(); }
  /// The compact layout, which every build and the graph file have: node ids are the corners'
  /// row-major ranks and each list starts where the one before ends. A graph made by
  /// update_graph keeps the ids of what did not change instead (docs/dynamic.md): a new corner
  /// takes a free id, a list that grows may move to the end of the edge arrays.
  bool compact() const { return compact_; }
  /// This graph in the compact layout (itself when it has it): the same nodes, lists, successor
  /// ranges and reverses, renumbered; equal to a fresh build of its map, array for array.
  TangentGraph compacted() const;
  const Node& node(NodeId id) const { return nodes_[id]; }
  std::span<const Node> nodes() const { return nodes_; }
  /// Node at grid vertex (vx, vy), or -1.
  int64_t node_at(int vx, int vy) const;

  /// Directed out-edges of u: ids first_edge(u) .. end_edge(u) - 1, sorted by angle (in the
  /// compact layout end_edge(u) == first_edge(u + 1)).
  EdgeId first_edge(NodeId u) const { return offsets_[u]; }
  EdgeId end_edge(NodeId u) const { return ends_[u]; }
  NodeId target(EdgeId e) const { return targets_[e]; }
  double length(EdgeId e) const { return lengths_[e]; }
  std::span<const NodeId> neighbours(NodeId u) const {
    return {targets_.data() + offsets_[u], targets_.data() + ends_[u]};
  }
  /// Taut successors of directed edge e = (u -> v): the out-edges of v with ids in
  /// [succ_begin(e), succ_end(e)), every one w with u -> v -> w a taut turn.
  EdgeId succ_begin(EdgeId e) const { return succ_[2 * size_t{e}]; }
  EdgeId succ_end(EdgeId e) const { return succ_[2 * size_t{e} + 1]; }
  /// The directed edge v -> u of e = (u -> v). A turn u -> v -> w is taut exactly when
  /// w -> v -> u is, so the edges e with f among their successors are the reverses of the
  /// successors of reverse(f) (the search's backward Dijkstra over directed edges uses this).
  EdgeId reverse(EdgeId e) const { return reverse_[e]; }
  /// Taut successor range at node v for a path arriving from point `from` (any point with a
  /// tangent segment to v, such as a query's start).
  std::pair<EdgeId, EdgeId> taut_range(Point from, NodeId v) const;

  /// Raw arrays, for the graph file writer: the file's layout when compact() (offsets() then
  /// has node_count() + 1 entries, the last edge_slots()); otherwise use compacted().
  std::span<const EdgeId> offsets() const { return offsets_; }
  std::span<const NodeId> targets() const { return targets_; }
  std::span<const EdgeId> successor_ranges() const { return succ_; }
  std::span<const EdgeId> reverses() const { return reverse_; }

 private:
  friend class GraphUpdater;  // the incremental update (graph_update.hpp) assembles a graph too
  // Sets the grid and everything derived from its cells alone: predicates, scanner, regions,
  // the node lookup.
  void init_geometry(const Grid& grid);
  // Derives the node lookup (word_prefix_) from the scanner's corner plane.
  void index_corners();
  // The row-major rank of the corner at grid vertex (vx, vy), which must be one.
  uint32_t corner_rank(int vx, int vy) const;
  // Sorts the lists, derives lengths, successor ranges and reverses (with `paired`, reverse_
  // already holds each edge's reverse before the sort, as the builder made them).
  void finish(unsigned threads, bool paired = false);
  // Sets what the compact layout implies: ends_ from offsets_, every slot live, the ids ranks;
  // with_reach false leaves each node's reach to the caller (set_reach).
  void set_compact(bool with_reach = true);
  // Derives reverse_; throws std::invalid_argument when an edge has no reverse.
  void derive_reverse();
  // Moves saved arrays in after checking every size, index and range (from_parts, from_saved);
  // derives the lengths, and with `with_reverse` checks reverse_ instead of deriving it.
  static TangentGraph assemble_saved(const Grid& grid, std::vector<Node> nodes,
                                     LargeVector<EdgeId> offsets, LargeVector<NodeId> targets,
                                     LargeVector<EdgeId> succ, LargeVector<EdgeId> reverse,
                                     bool with_reverse);

  Grid grid_;
  LineOfSight los_;
  VisibilityScanner scanner_;
  Regions regions_;
  std::vector<Node> nodes_;
  // The per-edge arrays are huge-page backed when large (taut/large_vector.hpp): most of the
  // cost of filling them with 4 KiB pages would be the page faults.
  LargeVector<EdgeId> offsets_;
  LargeVector<NodeId> targets_;
  LargeVector<double> lengths_;
  LargeVector<EdgeId> succ_;
  LargeVector<EdgeId> reverse_;
  std::vector<uint32_t> word_prefix_;  // corners before each word of the corner plane
  // The layout an update leaves (docs/dynamic.md). ends_[u] ends u's list (offsets_[u + 1] in
  // the compact layout); slot_end_[u] ends the slot it may grow into (empty: ends_);
  // rank_node_[r] is the node of the r-th corner in row-major order (empty: the identity).
  std::vector<EdgeId> ends_;
  // Per node, the bounding box of it and its neighbours (grid vertices): every edge at it lies
  // inside, so an update skips the nodes whose box misses a change.
  struct Reach {
    int32_t x0, y0, x1, y1;
  };
  std::vector<Reach> reach_;
  void set_reach(NodeId u);
  std::vector<EdgeId> slot_end_;
  std::vector<NodeId> rank_node_;
  // Ranges [begin, end) of the edge arrays that no slot holds (the slots lists moved out of, of
  // corners gone), for lists that outgrow theirs; the largest few, unordered (empty: compact).
  std::vector<std::pair<EdgeId, EdgeId>> free_slots_;
  size_t live_edges_ = 0;  // directed edges in the lists
  bool compact_ = true;
  // Which graph this is and what an update changed, so that an update made in the memory of a
  // spare copies only what differs (graph_update.cpp). Shared by copies, which are equal.
  std::shared_ptr<const char> version_;
  std::shared_ptr<const UpdateDelta> delta_;
  UpdateScratchHolder scratch_;
};

/// The convex corners of a grid in row-major vertex order (the node order of every builder).
std::vector<Node> convex_corners(const Grid& grid);

}  // namespace taut
