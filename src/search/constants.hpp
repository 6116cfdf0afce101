// search/constants.hpp: the sentinels and tuning constants the search's parts share.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

namespace taut::detail {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
constexpr uint32_t kGoal = kNone - 1;  // vertex id of a complete path's last entry
constexpr double kInf = std::numeric_limits<double>::infinity();
// The backward heuristic search's entries with this bit are batches (search/heuristic.cpp).
constexpr uint32_t kBatch = 1u << 31;
// PartialPath::level beyond the budget levels: the simplicity-aware bound is exact; the path has
// no simple completion; it was checked for that after its expansion and has one; one of its
// children was found dead.
constexpr uint32_t kExact = 255, kDead = 254, kChecked = 253, kOneDeadChild = 252;
// Partial paths up to this depth keep the box of all their points (one box test ends a walk);
// deeper ones the box of a Fenwick block, so a walk down a long path skips far parts.
constexpr uint32_t kFlatBoxDepth = 8;
// The simplicity-aware bound copies the segments of a path up to this depth (at most 64: one bit
// each in its bins); a deeper one is walked in the prefix tree.
constexpr uint32_t kFlatDepth = 64;
// continuation_touches follows at most this many segments.
constexpr uint32_t kLongContinuation = 4096;
// The simplicity-aware bound's search takes at least its budget of edges (4x that a try more)
// before it stops with a raise in hand: at first this many on graphs of up to kSparseDegree edges
// a corner on average, less in proportion on denser ones (search/connect.cpp). Its reachability
// searches start once it has taken this many.
constexpr uint64_t kBoundBudget = 256;
constexpr double kSparseDegree = 8;
// Start and goal at least this far apart (in cells) count as far apart: once the search has found
// two classes, the simplicity-aware bound waits for kFarBoundFactor times simple_bound_after
// expansions, whether or not the start sees the goal (search/best_first.cpp).
constexpr double kFarApart = 32;
constexpr uint64_t kFarBoundFactor = 4;
// A path proved dead in at least this many steps of its bound gets its ancestors checked at once
// (search/best_first.cpp), not after a second dead sibling.
constexpr uint64_t kLongProof = 4096;
// Raises at the third budget (without a new path or dead region) before that budget grows.
constexpr uint32_t kLadder = 4;
// simple_bound passes each of at most this many vertices at most once.
constexpr size_t kConflicts = 4;
// PartialPath::depth has 24 bits: a search that would go deeper stops with memory_limit.
constexpr uint32_t kMaxDepth = (1u << 24) - 1;

}  // namespace taut::detail
