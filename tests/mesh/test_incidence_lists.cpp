// SPDX-License-Identifier: MIT
// The mesher's pooled per-sample lists against a plain vector-of-vectors model: the same
// entries in the same order after random pushes and erases (the mesher's output depends on
// the order, through the front's tie-breaks).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "../../mesh/src/incidence_lists.hpp"
#include "support/test_random.hpp"

namespace {

namespace test = skinmesh::test;
using skinmesh::mesh::detail::IncidenceLists;
using Entry = IncidenceLists::Entry;

void expect_same(const IncidenceLists& lists, const std::vector<std::vector<Entry>>& model) {
  ASSERT_EQ(lists.lists(), model.size());
  for (std::uint32_t v = 0; v < model.size(); ++v) {
    const auto got = lists.at(v);
    ASSERT_EQ(got.size(), model[v].size()) << "list " << v;
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k], model[v][k]) << "list " << v << " entry " << k;
    }
  }
}

TEST(IncidenceLists, MatchesVectorModelUnderRandomPushAndErase) {
  test::Rng rng;
  IncidenceLists lists;
  std::vector<std::vector<Entry>> model;
  for (int step = 0; step < 200000; ++step) {
    const auto op = rng.index(10);
    if (model.empty() || op == 0) {
      lists.add_list();
      model.emplace_back();
      continue;
    }
    const auto v = static_cast<std::uint32_t>(rng.index(model.size()));
    // Few distinct values, so that erases hit and lists reach the larger block classes.
    const Entry e{static_cast<std::uint32_t>(rng.index(40)),
                  static_cast<std::uint32_t>(rng.index(3))};
    if (op < 6) {
      lists.push(v, e);
      model[v].push_back(e);
    } else {
      auto& m = model[v];
      const auto it = std::find(m.begin(), m.end(), e);
      const bool present = it != m.end();
      if (present) m.erase(it);
      EXPECT_EQ(lists.erase(v, e), present);
    }
    if (step % 20000 == 0) expect_same(lists, model);
  }
  expect_same(lists, model);
  std::size_t longest = 0;
  for (const auto& m : model) longest = std::max(longest, m.size());
  EXPECT_GT(longest, 16u);  // the test did exercise block moves beyond the first classes
}

TEST(IncidenceLists, ErasedBlocksAreReusedNotLeaked) {
  // One list grown to 64 entries and emptied, many times: the pool stops growing once the
  // blocks of each size are on their free lists.
  IncidenceLists lists;
  for (int i = 0; i < 8; ++i) lists.add_list();
  std::size_t bytes_after_first = 0;
  for (int round = 0; round < 50; ++round) {
    for (std::uint32_t v = 0; v < 8; ++v) {
      for (std::uint32_t k = 0; k < 64; ++k) lists.push(v, {k, v});
      for (std::uint32_t k = 0; k < 64; ++k) ASSERT_TRUE(lists.erase(v, {k, v}));
      ASSERT_TRUE(lists.at(v).empty());
    }
    if (round == 0) bytes_after_first = lists.bytes();
  }
  // The lists keep their big blocks after emptying, so later rounds allocate nothing.
  EXPECT_EQ(lists.bytes(), bytes_after_first);
}

}  // namespace

// erase_unordered takes {a, b} in either order, the first such entry, and keeps the others'
// order (the mesher keeps a candidate's witness orientation in the order of one entry).
// Not inlined: with every push in view GCC 12 warns about the free-list branch it proves dead.
[[gnu::noinline]] void push_all(IncidenceLists& lists, std::uint32_t v,
                                std::initializer_list<Entry> entries) {
  for (const Entry e : entries) lists.push(v, e);
}

TEST(IncidenceLists, EraseUnorderedTakesEitherOrder) {
  IncidenceLists lists;
  lists.add_list();
  push_all(lists, 0, {{1, 2}, {4, 3}, {5, 6}, {3, 4}});
  EXPECT_TRUE(lists.erase_unordered(0, 3, 4));  // the entry {4, 3}, the first of the two
  expect_same(lists, {{{1, 2}, {5, 6}, {3, 4}}});
  EXPECT_TRUE(lists.erase_unordered(0, 2, 1));
  EXPECT_FALSE(lists.erase_unordered(0, 1, 2));
  EXPECT_FALSE(lists.erase_unordered(0, 7, 5));
  EXPECT_EQ(lists.at(0).size(), 2u);
}
