// reference.hpp: slow, obviously correct references the fast code is tested against.
#pragma once

#include <string>
#include <vector>

#include "taut/geometry.hpp"
#include "taut/grid.hpp"
#include "taut/tangent_graph.hpp"

namespace taut::test {

/// Segment legality by splitting at every grid-line crossing and classifying each crossing point
/// and each piece's midpoint with exact rational arithmetic.
bool legal_reference(const Grid& grid, Point p, Point q);

/// All-pairs tangent graph: every pair of convex corners tested for tangency at both ends and for
/// legality (with LineOfSight, itself checked against legal_reference).
TangentGraph build_reference(const Grid& grid);

/// Sorted unordered edge list (u < v) of a graph, for comparisons.
std::vector<std::pair<NodeId, NodeId>> edge_list(const TangentGraph& g);

/// A random W x H grid with the given blocked fraction, from a seed.
Grid random_grid(int width, int height, double density, unsigned seed);

/// A grid from rows of '.' and '@' (or any MovingAI characters).
Grid grid_from_rows(const std::vector<std::string>& rows);

/// The cells of the 8-connected obstacle (blocked cells) containing the blocked cell c.
std::vector<Cell> obstacle_cells(const Grid& g, Cell c);

/// The optimal any-angle length from cell centre to cell centre: plain Dijkstra on the visibility
/// graph of all convex corners (every pair joined by a legal segment, no tangency or tautness),
/// plus start and goal. Quadratic in the corners: for maps of a few thousand corners.
class VisibilityGraph {
 public:
  explicit VisibilityGraph(const Grid& grid);
  double shortest(Cell start, Cell goal) const;

 private:
  LineOfSight los_;
  std::vector<Point> pts_;
  std::vector<std::vector<uint32_t>> adj_;
};

}  // namespace taut::test
