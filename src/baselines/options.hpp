// baselines/options.hpp: what the baseline searches are asked for, and their budgets.
//
// The baselines are the methods the paper compares against (its Section V): HA* and HTheta*
// (Bhattacharya, Kumar, Likhachev: "Search-based path planning with homotopy class constraints")
// and RHCF (Palmieri et al.: random walks on a Voronoi graph). They answer with the same
// QueryResult as taut::find_paths; their paths are legal, end at the cell centres and lie in
// pairwise distinct homotopy classes, but they are not taut.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "taut/budget.hpp"

namespace taut::baselines {

/// @brief Budgets and parameters of one baseline query.
struct BaselineOptions {
  int k = 10;  ///< number of classes wanted (>= 1)
  /// Time and cancellation, as for find_paths (taut/budget.hpp); the memory cap of HA* and
  /// HTheta* is max_states, RHCF's is its graph.
  Budget budget;
  /// HA*/HTheta*: cap on stored (cell, word) states (about 40 bytes each); reaching it ends the
  /// search with Status::memory_limit.
  size_t max_states = 10'000'000;
  /// RHCF: seed of the random walks; the same seed gives the same answer.
  uint64_t seed = 1;
  /// RHCF: consecutive walks without a new class after which it gives up (Status::exhausted).
  size_t max_idle_walks = 5000;
};

}  // namespace taut::baselines
