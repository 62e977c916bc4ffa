// SPDX-License-Identifier: MIT
// LargeVector: a buffer past the huge-page threshold is 2 MB aligned and holds its values;
// growth across the threshold (small allocator to aligned_alloc) keeps them; small ones work.
#include <gtest/gtest.h>

#include <cstdint>

#include "skinmesh/base/large_array.hpp"
#include "support/test_random.hpp"

namespace {

using skinmesh::base::LargeArrayAllocator;
using skinmesh::base::LargeVector;

TEST(LargeVector, BigAllocationIsAlignedAndHoldsItsValues) {
  constexpr std::size_t n = (std::size_t{24} << 20) / sizeof(std::uint32_t);  // 24 MB
  LargeVector<std::uint32_t> a(n);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a.data()) % LargeArrayAllocator<int>::kHugePage, 0u);
  for (std::size_t i = 0; i < n; ++i) a[i] = static_cast<std::uint32_t>(i * 2654435761u);
  for (std::size_t i = 0; i < n; i += 4093) {
    ASSERT_EQ(a[i], static_cast<std::uint32_t>(i * 2654435761u)) << i;
  }
  EXPECT_EQ(a.back(), static_cast<std::uint32_t>((n - 1) * 2654435761u));
}

TEST(LargeVector, GrowthAcrossTheThresholdKeepsContents) {
  skinmesh::test::Rng rng;
  LargeVector<std::uint64_t> a;
  std::vector<std::uint64_t> model;
  // 2^21 values of 8 bytes: 16 MB, so the buffer passes 8 MB on the way.
  for (std::size_t i = 0; i < (std::size_t{1} << 21); ++i) {
    const std::uint64_t x = rng.bits();
    a.push_back(x);
    model.push_back(x);
  }
  EXPECT_GE(a.capacity() * sizeof(std::uint64_t), LargeArrayAllocator<int>::kThreshold);
  EXPECT_TRUE(std::equal(a.begin(), a.end(), model.begin(), model.end()));
  a.resize(10);
  a.shrink_to_fit();  // back below the threshold: std::allocator again
  ASSERT_EQ(a.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(a[i], model[i]);
}

TEST(LargeVector, SmallVectorsAreOrdinary) {
  LargeVector<int> a{1, 2, 3};
  a.push_back(4);
  EXPECT_EQ(a.size(), 4u);
  EXPECT_EQ(a[3], 4);
  LargeVector<int> b = a;
  EXPECT_EQ(a, b);
  EXPECT_TRUE(LargeArrayAllocator<int>{} == LargeArrayAllocator<double>{});
}

}  // namespace
