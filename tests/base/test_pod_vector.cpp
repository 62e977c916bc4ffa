// SPDX-License-Identifier: MIT
// PodVector: growth by realloc keeps every value, reserve and shrink_to_fit change only the
// capacity, clear keeps it, emplace_back zeroes the slot it reuses, copies are deep.
#include <gtest/gtest.h>

#include <cstdint>
#include <utility>

#include "skinmesh/base/pod_vector.hpp"
#include "support/test_random.hpp"

namespace {

using skinmesh::base::PodVector;

struct Cell {
  std::uint32_t v[4];
  double w;
};

TEST(PodVector, GrowthKeepsContents) {
  skinmesh::test::Rng rng;
  PodVector<std::uint64_t> a;
  std::vector<std::uint64_t> model;
  std::size_t growths = 0, capacity = 0;
  for (int i = 0; i < 300000; ++i) {  // 2.4 MB: past glibc's mmap threshold, realloc by mremap
    const std::uint64_t x = rng.bits();
    a.push_back(x);
    model.push_back(x);
    growths += a.capacity() != capacity;
    capacity = a.capacity();
    ASSERT_GE(a.capacity(), a.size());
  }
  EXPECT_GT(growths, 10u);  // 8, 16, ..., 2^19: each one a realloc
  ASSERT_EQ(a.size(), model.size());
  for (std::size_t i = 0; i < model.size(); ++i) ASSERT_EQ(a[i], model[i]) << i;
  EXPECT_TRUE(std::equal(a.begin(), a.end(), model.begin()));
}

TEST(PodVector, ReserveAndShrinkChangeOnlyCapacity) {
  PodVector<int> a;
  EXPECT_TRUE(a.empty());
  EXPECT_EQ(a.capacity(), 0u);
  for (int i = 0; i < 5; ++i) a.push_back(i);
  a.reserve(1000);
  EXPECT_EQ(a.capacity(), 1000u);
  EXPECT_EQ(a.size(), 5u);
  a.reserve(10);  // never shrinks
  EXPECT_EQ(a.capacity(), 1000u);
  a.shrink_to_fit();
  EXPECT_EQ(a.capacity(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(a[static_cast<std::size_t>(i)], i);
  a.clear();
  a.shrink_to_fit();
  EXPECT_EQ(a.capacity(), 0u);
  EXPECT_EQ(a.data(), nullptr);
}

TEST(PodVector, ClearKeepsCapacityAndEmplaceBackZeroes) {
  PodVector<Cell> a;
  for (int i = 0; i < 100; ++i) {
    Cell& c = a.emplace_back();
    EXPECT_EQ(c.v[0] | c.v[1] | c.v[2] | c.v[3], 0u);
    EXPECT_EQ(c.w, 0.0);
    c = Cell{{1, 2, 3, 4}, 5.0};
  }
  const std::size_t cap = a.capacity();
  const Cell* data = a.data();
  a.clear();
  EXPECT_TRUE(a.empty());
  EXPECT_EQ(a.capacity(), cap);
  EXPECT_EQ(a.data(), data);
  // The slots hold the old values: emplace_back must zero them again.
  const Cell& c = a.emplace_back();
  EXPECT_EQ(c.v[0] | c.v[1] | c.v[2] | c.v[3], 0u);
  EXPECT_EQ(c.w, 0.0);
}

TEST(PodVector, CopiesAreDeepAndMovesSteal) {
  PodVector<int> a;
  for (int i = 0; i < 50; ++i) a.push_back(i);
  PodVector<int> b(a);
  b[0] = 99;
  EXPECT_EQ(a[0], 0);
  EXPECT_EQ(b.size(), 50u);
  PodVector<int> c;
  c.push_back(7);
  c = a;
  EXPECT_EQ(c.size(), 50u);
  EXPECT_EQ(c[49], 49);
  c = c;  // self-assignment keeps the values
  EXPECT_EQ(c[49], 49);
  const int* data = a.data();
  PodVector<int> d(std::move(a));
  EXPECT_EQ(d.data(), data);
  EXPECT_EQ(d.size(), 50u);
  PodVector<int> e;
  e = std::move(d);
  EXPECT_EQ(e.data(), data);
  EXPECT_EQ(e[10], 10);
}

}  // namespace
