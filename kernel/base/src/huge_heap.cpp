// SPDX-License-Identifier: MIT
#include "skinmesh/base/huge_heap.hpp"

#include <cstdint>
#include <cstdlib>

#if defined(__linux__) && defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#define SKINMESH_HUGE_HEAP 1
#endif
#if defined(__SANITIZE_ADDRESS__)
#undef SKINMESH_HUGE_HEAP
#endif
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#undef SKINMESH_HUGE_HEAP
#endif
#endif

namespace skinmesh::base {

bool use_huge_page_heap() {
#if defined(SKINMESH_HUGE_HEAP) && defined(MADV_HUGEPAGE)
  constexpr int kMmapThreshold = 32 << 20;  // glibc's largest (HEAP_MAX_SIZE / 2 on 64 bits)
  constexpr int kTrimThreshold = 1 << 30;
  constexpr int kTopPad = 512 << 20;
  if (mallopt(M_MMAP_THRESHOLD, kMmapThreshold) == 0) return false;
  if (mallopt(M_TRIM_THRESHOLD, kTrimThreshold) == 0) return false;
  if (mallopt(M_ARENA_MAX, 1) == 0) return false;
  if (mallopt(M_TOP_PAD, kTopPad) == 0) return false;
  // A block larger than what the heap has left makes malloc grow it by the block and the pad;
  // the advice then covers everything from the block to the heap's new end.
  void* block = std::malloc(std::size_t{4} << 20);
  if (block == nullptr) return false;
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto from = reinterpret_cast<std::uintptr_t>(block) / page * page;
  const auto to = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const bool advised =
      to > from && madvise(reinterpret_cast<void*>(from), to - from, MADV_HUGEPAGE) == 0;
  std::free(block);
  return advised;
#else
  return false;
#endif
}

}  // namespace skinmesh::base
