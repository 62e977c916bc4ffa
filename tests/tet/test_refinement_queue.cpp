// SPDX-License-Identifier: MIT
// The refinement's bucketed queue (tet/src/refinement_queue.hpp) against std::priority_queue
// of the same entries: the same pops in the same order, under the refinement's pattern of a
// large first fill and pushes between pops, some above the current top, some tied, some far
// below (the mesh depends on this order: Algorithm 5.1's priority).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <queue>
#include <stdexcept>
#include <vector>

#include "../../tet/src/refinement_queue.hpp"
#include "support/test_random.hpp"

namespace {

namespace test = skinmesh::test;
using skinmesh::tet::detail::RefinementEntry;
using skinmesh::tet::detail::RefinementQueue;

// Keys as the refinement makes them (squared distances over several decades), with repeats
// and a few extremes.
double random_key(test::Rng& rng, const std::vector<double>& earlier) {
  const int kind = rng.uniform_int(0, 19);
  if (kind == 0 && !earlier.empty())
    return earlier[static_cast<std::size_t>(
        rng.uniform_int(0, static_cast<int>(earlier.size()) - 1))];  // a tie
  if (kind == 1) return 0.0;
  if (kind == 2) return std::numeric_limits<double>::infinity();
  if (kind == 3) return std::numeric_limits<double>::denorm_min();
  return std::exp(rng.uniform(-12, 6));
}

// A key of a cell an insertion makes: mostly below the key just popped, sometimes above every
// entry (the top bucket moves up).
double born_key(test::Rng& rng, const std::vector<double>& earlier) {
  return rng.uniform_int(0, 9) == 0 ? std::exp(rng.uniform(4, 8)) : random_key(rng, earlier);
}

void expect_same_pop(RefinementQueue& q, std::priority_queue<RefinementEntry>& model) {
  ASSERT_FALSE(q.empty());
  const RefinementEntry want = model.top();
  model.pop();
  const RefinementEntry got = *q.pop([](const RefinementEntry&) { return false; });
  EXPECT_EQ(got.priority, want.priority);
  EXPECT_EQ(got.cell, want.cell);
  EXPECT_EQ(got.generation, want.generation);
  EXPECT_EQ(q.size(), model.size());
}

TEST(RefinementQueue, PopsInTheOrderOfOneHeap) {
  test::Rng rng;
  for (int round = 0; round < 20; ++round) {
    RefinementQueue q;
    std::priority_queue<RefinementEntry> model;
    std::vector<double> keys;
    std::uint32_t next_cell = 0;
    auto push = [&](double key) {
      // Distinct (key, cell) pairs, as the refinement's live entries are; the generation
      // rides along.
      const RefinementEntry e{key, next_cell++, static_cast<std::uint32_t>(rng.uniform_int(0, 7))};
      keys.push_back(key);
      q.push(e);
      model.push(e);
    };
    const int first = rng.uniform_int(0, 3000);
    for (int i = 0; i < first; ++i) push(random_key(rng, keys));
    while (!model.empty()) {
      expect_same_pop(q, model);
      if (::testing::Test::HasFailure()) return;
      // Between pops the insertion's new cells: mostly below the key just popped, sometimes
      // above every entry (the top bucket moves up), sometimes none.
      const int born = rng.uniform_int(0, 3);
      for (int b = 0; b < born && next_cell < 20000; ++b) {
        push(born_key(rng, keys));
      }
      if (!model.empty() && q.next() != nullptr) {
        // next() names the top bucket's greatest entry, which the next pop takes.
        EXPECT_EQ(q.next()->cell, model.top().cell);
      }
    }
    EXPECT_TRUE(q.empty());
  }
}

// pop(stale) against the model popped in full with the stale entries skipped at their pop,
// as the refinement skips them: the same live entries in the same order, whatever became
// stale while it waited below the top bucket or in it. Staleness is permanent, as a reborn
// slot's is.
TEST(RefinementQueue, DroppingStaleEntriesKeepsTheLivePops) {
  test::Rng rng;
  for (int round = 0; round < 20; ++round) {
    RefinementQueue q;
    std::priority_queue<RefinementEntry> model;
    std::vector<double> keys;
    std::vector<char> dead;
    std::uint32_t next_cell = 0;
    auto push = [&](double key) {
      const RefinementEntry e{key, next_cell++, 0};
      keys.push_back(key);
      dead.push_back(0);
      q.push(e);
      model.push(e);
    };
    const auto stale = [&](const RefinementEntry& e) { return dead[e.cell] != 0; };
    const int first = rng.uniform_int(0, 3000);
    for (int i = 0; i < first; ++i) push(random_key(rng, keys));
    std::size_t live_pops = 0;
    for (;;) {
      // Some queued entries die (most of the refinement's do, at a later insertion).
      const int deaths = rng.uniform_int(0, 6);
      for (int k = 0; k < deaths && next_cell > 0; ++k)
        dead[static_cast<std::size_t>(rng.uniform_int(0, static_cast<int>(next_cell) - 1))] = 1;
      while (!model.empty() && stale(model.top())) model.pop();
      std::optional<RefinementEntry> got = q.pop(stale);
      while (got && stale(*got)) got = q.pop(stale);
      if (model.empty()) {
        EXPECT_FALSE(got.has_value());
        break;
      }
      ASSERT_TRUE(got.has_value());
      EXPECT_EQ(got->cell, model.top().cell);
      EXPECT_EQ(got->priority, model.top().priority);
      model.pop();
      ++live_pops;
      if (::testing::Test::HasFailure()) return;
      const int born = rng.uniform_int(0, 3);
      for (int b = 0; b < born && next_cell < 20000; ++b) {
        push(born_key(rng, keys));
      }
    }
    EXPECT_TRUE(q.empty());
    if (first > 100) {
      EXPECT_GT(live_pops, 0u);
    }
  }
}

TEST(RefinementQueue, RefusesANegativeKey) {
  RefinementQueue q;
  EXPECT_THROW(q.push({-1.0, 0, 0}), std::logic_error);
  EXPECT_THROW(q.push({-0.0, 0, 0}), std::logic_error);
  EXPECT_TRUE(q.empty());
}

}  // namespace
