// baselines/hastar.hpp: HA* and HTheta*, A* and Theta* over (cell, homotopy word) states.
//
// After Bhattacharya, Kumar, Likhachev, "Search-based path planning with homotopy class
// constraints" (AAAI 2010), with the exact ray-crossing word of HomotopyWords as the H-signature.
// HA* searches the 8-connected graph of cell centres (a diagonal step needs both orthogonal
// neighbours free); each (goal, word) state closed is one new class, so the answer is the K
// cheapest classes of 8-grid paths in non-decreasing length. HTheta* adds Theta*'s any-angle
// shortcut to the parent's parent; a shortcut's word is the word of the straight segment, so every
// state's word is the exact word of its path.
#pragma once

#include <memory>

#include "options.hpp"
#include "taut/grid.hpp"
#include "taut/search.hpp"

namespace taut::baselines {

enum class GridMethod { hastar, htheta };

/// @brief The per-map tables of HA*/HTheta* (immutable; one object serves concurrent queries).
class HomotopyAStar {
 public:
  /// Builds the homotopy words of the map and the crossing letters of every 8-grid step.
  explicit HomotopyAStar(const Grid& grid);
  ~HomotopyAStar();
  HomotopyAStar(HomotopyAStar&&) noexcept;
  HomotopyAStar& operator=(HomotopyAStar&&) noexcept;

  /// Up to options.k paths from the centre of `start` to the centre of `goal`, each in its own
  /// homotopy class. Throws std::invalid_argument when a cell is outside the map or blocked, or
  /// options.k < 1. Status::exhausted means the state space was searched to the end (only when no
  /// obstacle can be wound around); start and goal in different regions give reachable = false.
  QueryResult find_paths(Cell start, Cell goal, const BaselineOptions& options,
                         GridMethod method = GridMethod::hastar) const;

  const Grid& grid() const;
  /// Number of obstacles a path can wind around (components not touching the border).
  size_t obstacle_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace taut::baselines
