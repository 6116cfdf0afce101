// search/partial_paths.hpp: the prefix tree of partial paths (a node per path, its parent link,
// the box of a Fenwick block of its points) and the arena that stores them. The walks over it
// (Search::touches_path, set_box, load_chain) are in partial_paths.cpp and search_impl.hpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "search/constants.hpp"
#include "taut/geometry.hpp"

namespace taut::detail {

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
  // of the path; from the start up to depth kFlatBoxDepth) to here; Search::jump gives the partial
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

}  // namespace taut::detail
