// SPDX-License-Identifier: MIT
// UnionFind against a naive labelling (every element carries its set's label; a union relabels
// one whole set): same answers to every unite and every same-set query on random unions.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "skinmesh/base/union_find.hpp"
#include "support/test_random.hpp"

namespace {

using skinmesh::base::UnionFind;

struct NaiveSets {
  std::vector<std::size_t> label;
  explicit NaiveSets(std::size_t n) : label(n) {
    for (std::size_t i = 0; i < n; ++i) label[i] = i;
  }
  bool unite(std::size_t a, std::size_t b) {
    const std::size_t la = label[a], lb = label[b];
    if (la == lb) return false;
    for (std::size_t& l : label) l = l == lb ? la : l;
    return true;
  }
  std::size_t count() const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < label.size(); ++i) n += label[i] == i;
    return n;
  }
};

void check_same_sets(UnionFind& uf, const NaiveSets& naive, skinmesh::test::Rng& rng) {
  const std::size_t n = naive.label.size();
  for (int q = 0; q < 2000; ++q) {
    const auto a = static_cast<std::uint32_t>(rng.index(n));
    const auto b = static_cast<std::uint32_t>(rng.index(n));
    ASSERT_EQ(uf.find(a) == uf.find(b), naive.label[a] == naive.label[b]) << a << " " << b;
  }
  std::size_t roots = 0;
  for (std::uint32_t x = 0; x < n; ++x) roots += uf.find(x) == x;
  EXPECT_EQ(roots, naive.count());
}

TEST(UnionFind, MatchesNaiveLabellingOnRandomUnions) {
  skinmesh::test::Rng rng;
  for (const std::size_t n : {1u, 2u, 17u, 500u, 3000u}) {
    UnionFind uf(n);
    NaiveSets naive(n);
    ASSERT_EQ(uf.size(), n);
    for (std::size_t step = 0; step < n; ++step) {
      const auto a = static_cast<std::uint32_t>(rng.index(n));
      const auto b = static_cast<std::uint32_t>(rng.index(n));
      ASSERT_EQ(uf.unite(a, b), naive.unite(a, b)) << "n " << n << " step " << step;
      if (step % (n / 4 + 1) == 0) check_same_sets(uf, naive, rng);
    }
    check_same_sets(uf, naive, rng);
  }
}

TEST(UnionFind, AddAndReset) {
  UnionFind uf(3);
  EXPECT_TRUE(uf.unite(0, 1));
  EXPECT_FALSE(uf.unite(1, 0));
  EXPECT_EQ(uf.add(), 3u);
  EXPECT_EQ(uf.size(), 4u);
  EXPECT_EQ(uf.find(3), 3u);
  EXPECT_TRUE(uf.unite(3, 2));
  EXPECT_EQ(uf.find(2), uf.find(3));
  EXPECT_NE(uf.find(0), uf.find(2));
  uf.reset(4);
  for (std::uint32_t x = 0; x < 4; ++x) EXPECT_EQ(uf.find(x), x);
}

}  // namespace
