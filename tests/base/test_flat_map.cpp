// SPDX-License-Identifier: MIT
// The open-addressing map against std::map: the same members after random
// emplaces and erases (backward-shift erase keeps every probe run reachable), and for_each
// visits each member once and stops when asked.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>

#include "skinmesh/base/flat_map.hpp"
#include "support/test_random.hpp"

namespace {

using skinmesh::base::FlatMap;
using skinmesh::base::mix64;

struct Hash {
  std::uint64_t operator()(std::uint64_t k) const { return mix64(k); }
};
// Every key in one probe run: the worst case for erase.
struct Collide {
  std::uint64_t operator()(std::uint64_t) const { return 0; }
};

template <class H>
void check_against_map(std::uint64_t key_range, int steps) {
  FlatMap<std::uint64_t, std::uint32_t, H> m;
  std::map<std::uint64_t, std::uint32_t> model;
  skinmesh::test::Rng rng;
  for (int s = 0; s < steps; ++s) {
    const std::uint64_t k = rng.index(key_range);
    if (rng.index(3) == 0) {
      EXPECT_EQ(m.erase(k), model.erase(k) == 1) << "step " << s;
    } else {
      auto [v, fresh] = m.emplace(k);
      EXPECT_EQ(fresh, model.count(k) == 0) << "step " << s;
      *v = static_cast<std::uint32_t>(s);
      model[k] = static_cast<std::uint32_t>(s);
    }
  }
  ASSERT_EQ(m.size(), model.size());
  for (const auto& [k, v] : model) {
    const std::uint32_t* got = m.find(k);
    ASSERT_NE(got, nullptr) << k;
    EXPECT_EQ(*got, v) << k;
  }
  std::map<std::uint64_t, std::uint32_t> seen;
  m.for_each([&](std::uint64_t k, std::uint32_t v) {
    EXPECT_TRUE(seen.emplace(k, v).second) << "visited twice: " << k;
    return true;
  });
  EXPECT_EQ(seen, model);
  // Stopping: f returning false ends the walk at once.
  std::size_t calls = 0;
  m.for_each([&](std::uint64_t, std::uint32_t) { return ++calls < 3; });
  EXPECT_EQ(calls, std::min<std::size_t>(3, model.size()));
}

TEST(FlatMap, MatchesStdMapUnderRandomEmplaceAndErase) { check_against_map<Hash>(5000, 40000); }

TEST(FlatMap, MatchesStdMapWhenEveryKeyCollides) { check_against_map<Collide>(300, 3000); }

}  // namespace
