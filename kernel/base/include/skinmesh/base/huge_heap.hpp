// SPDX-License-Identifier: MIT
// The tools' heap on transparent huge pages. Why: on the VMs we measure on, the first touch of
// a fresh 4 kB page costs about 6.6 us (a paravirtualized fault), and a crambin volume run
// touched 11,700 of them: 77 ms of CPU, 8% of the run, spread over every std::vector that
// grows and every block malloc hands back to the system and maps again (docs/performance.md).
// LargeArrayAllocator covers the few arrays of hundreds of megabytes; this covers the rest.
//
// What it does, once, at the start of a tool's main (before any second thread):
//   * malloc keeps blocks up to its limit (32 MB) in the heap instead of mapping each one, and
//     never gives the heap's top back below 1 GB: freed memory is reused, not faulted again;
//   * one arena, so that the second thread's blocks (base::Background) come from the same heap;
//   * the heap is grown once by 512 MB of address space (no memory until touched) and marked
//     MADV_HUGEPAGE, so that the kernel backs it with 2 MB pages as it is touched.
// The advice is only advice: with THP off, on other systems, under the sanitizers (which have
// their own allocator) or when glibc refuses a setting, the heap is the ordinary heap. A heap
// that outgrows the 512 MB grows on ordinary pages. Returns whether the advice was given.
#pragma once

namespace skinmesh::base {

bool use_huge_page_heap();

}  // namespace skinmesh::base
