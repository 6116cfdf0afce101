// large_vector.cpp: 2 MiB aligned anonymous mappings with transparent-huge-page advice.
#include "taut/large_vector.hpp"

#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace taut::detail {

namespace {
constexpr size_t kHuge = size_t{2} << 20;
size_t rounded(size_t bytes) {
  return (bytes + kHuge - 1) / kHuge * kHuge;
}
}  // namespace

#if defined(__linux__) && defined(MADV_HUGEPAGE)

void* map_large(size_t bytes) {
  if (bytes > size_t(-1) - 2 * kHuge) throw std::bad_alloc();
  const size_t size = rounded(bytes);
  // Map one huge page more than needed and trim both ends to a 2 MiB boundary: only a 2 MiB
  // aligned range can be a huge page.
  void* raw =
      ::mmap(nullptr, size + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const uintptr_t begin = reinterpret_cast<uintptr_t>(raw);
  const uintptr_t aligned = (begin + kHuge - 1) / kHuge * kHuge;
  if (aligned > begin) ::munmap(raw, aligned - begin);
  const uintptr_t end = begin + size + kHuge, used_end = aligned + size;
  if (end > used_end) ::munmap(reinterpret_cast<void*>(used_end), end - used_end);
  void* p = reinterpret_cast<void*>(aligned);
  ::madvise(p, size, MADV_HUGEPAGE);  // advice only: without huge pages it still works
  return p;
}

void unmap_large(void* p, size_t bytes) noexcept {
  ::munmap(p, rounded(bytes));
}

#else

void* map_large(size_t bytes) {
  return ::operator new(bytes);
}
void unmap_large(void* p, size_t) noexcept {
  ::operator delete(p);
}

#endif

}  // namespace taut::detail
