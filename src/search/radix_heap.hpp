// search/radix_heap.hpp: the searches' priority queues.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace taut::detail {

struct HeapEntry {
  double f;
  uint32_t id;
  // std heaps are max-heaps: "less" means lower priority, i.e. larger f, then later id.
  bool operator<(const HeapEntry& o) const { return f > o.f || (f == o.f && id > o.id); }
};

// A monotone priority queue (a radix heap): no key pushed is below the last one popped, which
// holds for best-first f = g + h with a consistent h, and for A* with a consistent estimate.
// Keys are the bits of non-negative doubles (ordered like the doubles); among equal keys the
// smallest id comes first (the order of a binary heap on (f, id)), or with ties_by_id false the
// last pushed (A*, whose distances do not depend on it). A push is one bucket append; an entry
// moves to a lower bucket at most once per bit of its key.
class RadixHeap {
 public:
  explicit RadixHeap(bool ties_by_id) : ties_by_id_(ties_by_id) {}
  struct Entry {
    uint64_t key;
    uint32_t id;
  };
  // A bucket: a vector whose append is inlined wherever the heap is pushed (std::vector's is
  // left out of line at some of the bound's call sites, at a few percent of a short query).
  class Bucket {
   public:
    [[gnu::always_inline]] void push_back(const Entry& e) {
      if (size_ == items_.size()) [[unlikely]]
        grow();
      items_[size_++] = e;
    }
    bool empty() const { return size_ == 0; }
    size_t size() const { return size_; }
    void clear() { size_ = 0; }
    void pop_back() { --size_; }
    Entry& back() { return items_[size_ - 1]; }
    Entry& operator[](size_t i) { return items_[i]; }
    const Entry* begin() const { return items_.data(); }
    const Entry* end() const { return items_.data() + size_; }

   private:
    [[gnu::noinline]] void grow() { items_.resize(std::max<size_t>(16, 2 * items_.size())); }
    std::vector<Entry> items_;  // its size is the capacity; the first size_ are in use
    size_t size_ = 0;
  };
  static uint64_t key_of(double f) { return std::bit_cast<uint64_t>(f + 0.0); }
  static double value_of(uint64_t key) { return std::bit_cast<double>(key); }
  void clear() {
    for (auto& b : buckets_) b.clear();
    last_ = 0;
    size_ = 0;
    used_ = 0;
  }
  bool empty() const { return size_ == 0; }
  size_t size() const { return size_; }
  uint64_t last() const { return last_; }  ///< key of the last entry popped (0 before any)
  // A key below the last popped one (an f a rounding error below its parent's) is raised to it.
  [[gnu::always_inline]] void push(uint64_t key, uint32_t id) {
    key = std::max(key, last_);
    const size_t b = bucket(key);
    buckets_[b].push_back({key, id});
    used_ |= uint64_t{b != 0} << ((b - 1) & 63);
    ++size_;
  }
  [[gnu::always_inline]] Entry pop() {
    if (buckets_[0].empty()) {
      // The lowest non-empty bucket; its smallest key becomes the new last, and its entries
      // all land in lower buckets.
      const size_t i = size_t(std::countr_zero(used_)) + 1;
      used_ &= used_ - 1;
      Bucket& b = buckets_[i];
      uint64_t m = b[0].key;
      for (const Entry& e : b) m = std::min(m, e.key);
      last_ = m;
      for (const Entry& e : b) {
        const size_t to = bucket(e.key);
        buckets_[to].push_back(e);
        used_ |= uint64_t{to != 0} << ((to - 1) & 63);
      }
      b.clear();
    }
    Bucket& z = buckets_[0];
    size_t best = z.size() - 1;
    if (ties_by_id_)
      for (size_t j = 0; j + 1 < z.size(); ++j)
        if (z[j].id < z[best].id) best = j;
    const Entry e = z[best];
    z[best] = z.back();
    z.pop_back();
    --size_;
    return e;
  }

 private:
  size_t bucket(uint64_t key) const {
    return key == last_ ? 0 : size_t(64 - std::countl_zero(key ^ last_));
  }
  std::array<Bucket, 65> buckets_;
  uint64_t last_ = 0;
  size_t size_ = 0;
  uint64_t used_ = 0;  // bit b - 1 set: bucket b (1..64) is not empty
  bool ties_by_id_;
};

}  // namespace taut::detail
