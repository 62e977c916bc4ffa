// SPDX-License-Identifier: MIT
// An allocator for the arrays that grow to hundreds of megabytes (one entry per simplex or
// per cell): blocks of 8 MB and more are aligned to 2 MB and marked MADV_HUGEPAGE, so that the
// kernel can back them with transparent huge pages. Why: the first touch of fresh memory is a
// page fault per 4 kB page, a large part of the alpha complex's time on big inputs
// (docs/performance.md); huge pages cut the number of faults by 512. The advice is only advice: where it is refused (THP off, not Linux) the memory is
// ordinary memory. Smaller blocks come from std::allocator.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace skinmesh::base {

template <class T>
struct LargeArrayAllocator {
  using value_type = T;
  static constexpr std::size_t kHugePage = std::size_t{2} << 20;
  static constexpr std::size_t kThreshold = std::size_t{8} << 20;

  LargeArrayAllocator() = default;
  template <class U>
  LargeArrayAllocator(const LargeArrayAllocator<U>&) noexcept {}  // NOLINT: rebinding

  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kThreshold) return std::allocator<T>{}.allocate(n);
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, rounded);
    if (p == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    (void)::madvise(p, rounded, MADV_HUGEPAGE);
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kThreshold) {
      std::allocator<T>{}.deallocate(p, n);
    } else {
      std::free(p);
    }
  }
  template <class U>
  friend bool operator==(const LargeArrayAllocator&, const LargeArrayAllocator<U>&) {
    return true;
  }
};

// A std::vector whose large buffers may live in huge pages.
template <class T>
using LargeVector = std::vector<T, LargeArrayAllocator<T>>;

}  // namespace skinmesh::base
