// baselines/rhcf.hpp: RHCF, random walks on a Voronoi graph for distinct homotopy classes.
//
// After RHCF (Palmieri et al., as compared in the paper: random walks on a Voronoi graph, edge
// weights discounted after use). The graph is the generalised Voronoi diagram of the obstacle
// pieces (the frame and every 8-connected blocked component): a brushfire (chamfer distance
// transform) labels each free cell with its nearest piece, and the grid edges between differently
// labelled cells are the ridges; ridge junctions are the nodes, ridge chains the edges. Ridge
// components that do not meet (an obstacle in another's courtyard) are joined by shortest free-cell
// bridges, and dead ends are pruned. A query attaches start and goal to the nearest ridge and
// walks from start to goal at random: self-avoiding, stepping back at dead ends, biased towards
// the goal, each used edge's weight discounted. Each walk becomes an 8-grid polyline on cell
// centres; it is kept when its homotopy word is new, after string pulling that keeps its class.
#pragma once

#include <cstddef>
#include <memory>

#include "options.hpp"
#include "taut/grid.hpp"
#include "taut/search.hpp"

namespace taut::baselines {

/// @brief The Voronoi graph of a map and the query's random walks (immutable once built).
class Rhcf {
 public:
  /// Builds the brushfire labels and the Voronoi graph of the map.
  explicit Rhcf(const Grid& grid);
  ~Rhcf();
  Rhcf(Rhcf&&) noexcept;
  Rhcf& operator=(Rhcf&&) noexcept;

  /// Up to options.k paths from the centre of `start` to the centre of `goal` in distinct classes,
  /// found by random walks seeded with options.seed. Stops at K paths (k_reached), the time limit,
  /// the cancel flag, or after options.max_idle_walks walks in a row brought no new class
  /// (exhausted: a give-up, not a proof). Throws std::invalid_argument like taut::find_paths.
  QueryResult find_paths(Cell start, Cell goal, const BaselineOptions& options) const;

  const Grid& grid() const;
  /// Voronoi graph size after pruning: junction nodes, and edges (ridge chains and bridges).
  size_t node_count() const;
  size_t edge_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace taut::baselines
