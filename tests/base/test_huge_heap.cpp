// SPDX-License-Identifier: MIT
// The tools' heap (huge_heap.hpp): the advice is seen by the kernel (/proc/self/smaps, read
// independently of the code that gave it), blocks below malloc's mapping limit come from the
// advised heap, and allocation stays sound with two threads on the one arena. Each test runs
// in its own process (ctest runs the suites' tests one by one), so the settings touch no other.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "skinmesh/base/huge_heap.hpp"

namespace {

struct Mapping {
  bool found = false;
  std::string name;   // the path column ("[heap]" for the brk heap)
  std::string flags;  // VmFlags
};

// The mapping of /proc/self/smaps that holds address a.
Mapping mapping_of(const void* a) {
  const auto x = reinterpret_cast<std::uintptr_t>(a);
  std::ifstream in("/proc/self/smaps");
  Mapping m;
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    const auto dash = line.find('-');
    const auto space = line.find(' ');
    if (dash != std::string::npos && space != std::string::npos && dash < space &&
        line.find_first_not_of("0123456789abcdef") == dash) {
      const auto lo = std::stoull(line.substr(0, dash), nullptr, 16);
      const auto hi = std::stoull(line.substr(dash + 1, space - dash - 1), nullptr, 16);
      inside = lo <= x && x < hi;
      if (inside) {
        m.found = true;
        std::istringstream fields(line);
        std::string f;
        for (int k = 0; k < 5 && fields >> f; ++k) {
        }
        fields >> m.name;
      }
    } else if (inside && line.rfind("VmFlags:", 0) == 0) {
      m.flags = line.substr(8);
      return m;
    }
  }
  return m;
}

bool has_flag(const std::string& flags, const std::string& f) {
  std::istringstream in(flags);
  std::string x;
  while (in >> x)
    if (x == f) return true;
  return false;
}

#if defined(__linux__) && defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
constexpr bool kExpected = true;
#else
constexpr bool kExpected = false;
#endif

TEST(HugeHeap, TheKernelSeesTheAdviceOnTheHeap) {
  if (!std::ifstream("/proc/self/smaps")) GTEST_SKIP() << "no /proc/self/smaps";
  const bool given = skinmesh::base::use_huge_page_heap();
  ASSERT_EQ(given, kExpected);
  if (!given) GTEST_SKIP() << "not glibc on Linux, or a sanitizer's allocator";
  // A block of 16 MB: mapped on its own by default (above 128 kB), from the heap now.
  void* big = std::malloc(std::size_t{16} << 20);
  ASSERT_NE(big, nullptr);
  std::memset(big, 1, std::size_t{16} << 20);
  const Mapping m = mapping_of(big);
  ASSERT_TRUE(m.found);
  EXPECT_EQ(m.name, "[heap]");
  EXPECT_TRUE(has_flag(m.flags, "hg")) << "VmFlags:" << m.flags;
  std::free(big);
}

TEST(HugeHeap, BlocksStaySoundOnTwoThreads) {
  (void)skinmesh::base::use_huge_page_heap();
  // Blocks of 1 B to 32 MB made, marked at both ends, and freed in turn (the oldest first),
  // each checked to hold its marks when freed.
  auto work = [](unsigned seed, bool* ok) {
    struct Block {
      unsigned char* p;
      std::size_t n;
      unsigned char mark;
    };
    std::vector<Block> blocks;
    std::uint64_t x = seed * 0x9e3779b97f4a7c15ull + 1;
    for (unsigned k = 0; k < 400; ++k) {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      const std::size_t n = std::size_t{1} << (x % 26);
      auto* p = static_cast<unsigned char*>(std::malloc(n));
      if (p == nullptr) {
        *ok = false;
        return;
      }
      const auto mark = static_cast<unsigned char>(k * 7 + seed);
      p[0] = mark;
      p[n - 1] = mark;
      blocks.push_back({p, n, mark});
      if (x % 3 == 0) {
        const Block b = blocks.front();
        if (b.p[0] != b.mark || b.p[b.n - 1] != b.mark) *ok = false;
        std::free(b.p);
        blocks.erase(blocks.begin());
      }
    }
    for (const Block& b : blocks) {
      if (b.p[0] != b.mark || b.p[b.n - 1] != b.mark) *ok = false;
      std::free(b.p);
    }
  };
  bool ok1 = true, ok2 = true;
  std::thread t(work, 2u, &ok2);
  work(1u, &ok1);
  t.join();
  EXPECT_TRUE(ok1);
  EXPECT_TRUE(ok2);
}

}  // namespace
