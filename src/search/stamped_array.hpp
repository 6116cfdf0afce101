// search/stamped_array.hpp: per-edge and per-node arrays that a new query (or bound) starts
// without clearing them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>

#include "search/constants.hpp"
#include "taut/large_vector.hpp"

namespace taut::detail {

// Per-edge entries allocated zeroed by the system (pages are mapped when first written), grown
// only and reused by later queries, with a stamp that each entry compares with its own to tell
// whether the current use wrote it: starting a use neither clears nor touches the entries it
// does not use. Stamps run 1 .. kStamps - 1; when they wrap the array is cleared once. A big
// array is a huge-page mapping (taut/large_vector.hpp): a query on a 1024^2 map touches entries
// all over 10-20 MB of them, and in 4 KiB pages the first queries in a workspace paid a fault
// for each (tens of milliseconds on a VM).
template <class Entry>
class StampedArray {
 public:
  static constexpr uint32_t kStamps = 1u << 31;
  // Starts a use over `n` entries.
  void reset(size_t n) {
    if (n > size_) {
      release();
      if (n > size_t(-1) / sizeof(Entry)) throw std::bad_alloc();
      const size_t bytes = n * sizeof(Entry);
      data_ = static_cast<Entry*>(bytes >= kLargeAllocationBytes ? map_large(bytes)
                                                                 : std::calloc(n, sizeof(Entry)));
      if (!data_) throw std::bad_alloc();
      size_ = n;
      stamp_ = 0;
    }
    if (++stamp_ == kStamps) {
      std::memset(static_cast<void*>(data_), 0, size_ * sizeof(Entry));
      stamp_ = 1;
    }
  }
  uint32_t stamp() const { return stamp_; }
  Entry& operator[](size_t e) { return data_[e]; }
  const Entry& operator[](size_t e) const { return data_[e]; }
  size_t bytes() const { return size_ * sizeof(Entry); }
  StampedArray() = default;
  StampedArray(const StampedArray&) = delete;
  StampedArray& operator=(const StampedArray&) = delete;
  ~StampedArray() { release(); }

 private:
  // Frees the entries; the array is empty after (also when a larger allocation then fails).
  void release() {
    if (data_ && size_ * sizeof(Entry) >= kLargeAllocationBytes) {
      unmap_large(data_, size_ * sizeof(Entry));
    } else {
      std::free(data_);
    }
    data_ = nullptr;
    size_ = 0;
  }
  Entry* data_ = nullptr;
  size_t size_ = 0;
  uint32_t stamp_ = 0;
};

// The heuristic's values per directed edge, stamped with the query that wrote them.
class EdgeValues {
 public:
  struct Entry {
    double h;            // valid when seen == the current stamp
    uint32_t seen : 31;  // stamp of the query that set h
    uint32_t done : 1;   // and that query settled the edge
    uint32_t via;        // the successor edge that gave h (kGoal: finishing at the goal)
  };
  // Starts a query over `n` edges: every value unset, nothing settled.
  void reset(size_t n) { a_.reset(n); }
  double h(size_t e) const { return a_[e].seen == a_.stamp() ? a_[e].h : kInf; }
  uint32_t via(size_t e) const { return a_[e].via; }
  size_t bytes() const { return a_.bytes(); }
  bool settled(size_t e) const { return a_[e].seen == a_.stamp() && a_[e].done; }
  void set(size_t e, double h, uint32_t via) {
    Entry& x = a_[e];
    if (x.seen != a_.stamp()) x.done = 0;
    x.h = h;
    x.seen = a_.stamp();
    x.via = via;
  }
  void settle(size_t e) { a_[e].done = 1; }

 private:
  StampedArray<Entry> a_;
};

// Per directed edge, for one simplicity-aware bound at a time (Search::simple_bound): the best
// cost found and whether the edge's segment touches the path being bounded, stamped with the
// bound that wrote them.
class BoundScratch {
 public:
  enum Touch : uint8_t { untested = 0, clear = 1, touches = 2 };
  // Starts a bound over `n` directed edges.
  void reset(size_t n) { a_.reset(n); }
  double cost(size_t e) const { return mine(e) ? a_[e].cost : kInf; }
  size_t bytes() const { return a_.bytes(); }
  uint32_t pred(size_t e) const { return a_[e].pred; }  // valid where cost is
  Touch touch(size_t e) const { return mine(e) ? a_[e].touch : untested; }
  void set_touch(size_t e, Touch t) { fresh(e).touch = t; }
  void set_cost(size_t e, double c, uint32_t pred) {
    Slot& x = fresh(e);
    x.cost = c;
    x.pred = pred;
    x.expanded = false;
  }
  // Expanded at its current cost (a later, cheaper way opens it again).
  bool expanded(size_t e) const { return mine(e) && a_[e].expanded; }
  void set_expanded(size_t e) { a_[e].expanded = true; }

 private:
  struct Slot {
    double cost;
    uint32_t stamp;
    uint32_t pred;  // the edge before, on the cheapest way found
    Touch touch;
    bool expanded;
  };
  bool mine(size_t e) const { return a_[e].stamp == a_.stamp(); }
  Slot& fresh(size_t e) {
    if (!mine(e)) a_[e] = {kInf, a_.stamp(), kNone, untested, false};
    return a_[e];
  }
  StampedArray<Slot> a_;
};

// Per node, for one query: whether a per-query value of it has been derived.
struct NodeStamp {
  uint32_t stamp;
};

// Per node, for one query: its distances from the start and to the goal.
struct NodeDistances {
  double from_start, to_goal;
  uint32_t stamp;
};

}  // namespace taut::detail
