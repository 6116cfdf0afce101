// taut/large_vector.hpp: std::vector for the graph's big arrays, backed by transparent huge
// pages where the system has them.
//
// A fresh 4 KiB page costs a page fault on first touch: about 20-40 us each on the 2-core VM of
// the README's figures, so filling a 16 MB array page by page costs more than computing it. An
// allocation of at least kLargeAllocationBytes is mapped on its own, 2 MiB aligned and rounded
// up to whole 2 MiB, with MADV_HUGEPAGE: one fault per 2 MiB instead of 512. Smaller ones (and
// every allocation on a system without madvise) come from operator new. Where the kernel has no
// huge page to give, the mapping simply uses 4 KiB pages: the advice changes speed, never the
// contents.
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace taut {

namespace detail {
/// Allocations of at least this many bytes are mapped as huge pages.
inline constexpr size_t kLargeAllocationBytes = size_t{1} << 20;
/// Maps `bytes` (>= kLargeAllocationBytes) 2 MiB aligned with huge-page advice; throws
/// std::bad_alloc when the system refuses.
void* map_large(size_t bytes);
/// Unmaps what map_large(bytes) returned.
void unmap_large(void* p, size_t bytes) noexcept;
}  // namespace detail

/// @brief A stateless allocator: big blocks from detail::map_large, the rest from operator new.
/// All instances are equal, so vectors using it move and swap like plain ones.
template <class T>
struct LargeAllocator {
  using value_type = T;
  LargeAllocator() = default;
  template <class U>
  LargeAllocator(const LargeAllocator<U>&) noexcept {}

  T* allocate(size_t n) {
    if (n > size_t(-1) / sizeof(T)) throw std::bad_alloc();
    const size_t bytes = n * sizeof(T);
    if (bytes >= detail::kLargeAllocationBytes) return static_cast<T*>(detail::map_large(bytes));
    return static_cast<T*>(::operator new (bytes, std::align_val_t{alignof(T)}));
  }
  void deallocate(T* p, size_t n) noexcept {
    const size_t bytes = n * sizeof(T);
    if (bytes >= detail::kLargeAllocationBytes)
      detail::unmap_large(p, bytes);
    else
      ::operator delete (p, std::align_val_t{alignof(T)});
  }
  friend bool operator==(const LargeAllocator&, const LargeAllocator&) { return true; }
};

/// A vector whose big buffers are huge-page backed (see LargeAllocator).
template <class T>
using LargeVector = std::vector<T, LargeAllocator<T>>;

}  // namespace taut
