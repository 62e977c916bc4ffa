// SPDX-License-Identifier: MIT
// The incremental regular triangulation against the brute-force oracle (tests/support), the
// exact validity check after every insertion, degenerate families, and independence from the
// locator and the insertion order.
#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <iterator>
#include <tuple>

#include "skinmesh/delaunay/regular_triangulation.hpp"
#include "skinmesh/kernel/constructions_exact.hpp"
#include "skinmesh/kernel/predicates.hpp"
#include "support/brute_force_regular.hpp"
#include "support/test_random.hpp"

namespace skinmesh::delaunay {
namespace {

using test::brute_force_regular_cells;
using test::CellQuad;

std::vector<WeightedPoint> random_spheres(skinmesh::test::Rng& rng, std::size_t n,
                                          double max_radius) {
  std::vector<WeightedPoint> s(n);
  for (auto& b : s) {
    b.p = {rng.unit(), rng.unit(), rng.unit()};
    const double r = rng.uniform(0, max_radius);
    b.w = r * r;
  }
  return s;
}

std::vector<CellQuad> sorted_cells(const RegularTriangulation& t) {
  std::vector<CellQuad> out;
  for (auto c : t.finite_cells()) {
    std::sort(c.begin(), c.end());
    out.push_back(c);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::uint32_t> redundant(const RegularTriangulation& t) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < t.size(); ++i) {
    if (t.state(i) == RegularTriangulation::State::kRedundant) out.push_back(i);
  }
  return out;
}

::testing::AssertionResult valid(const RegularTriangulation& t) {
  std::string why;
  if (!t.is_valid(&why)) return ::testing::AssertionFailure() << why;
  return ::testing::AssertionSuccess();
}

// V - E + F - C over the finite cells: 1 for a triangulated ball (sorted vectors: the 100k
// case has millions of faces).
long long finite_euler(const RegularTriangulation& t) {
  std::vector<std::uint32_t> v;
  std::vector<std::uint64_t> e;
  std::vector<std::array<std::uint32_t, 3>> f;
  std::size_t c = 0;
  for (auto q : t.finite_cells()) {
    std::sort(q.begin(), q.end());
    ++c;
    for (int i = 0; i < 4; ++i) {
      const auto qi = q[static_cast<std::size_t>(i)];
      v.push_back(qi);
      for (int j = i + 1; j < 4; ++j) {
        e.push_back(static_cast<std::uint64_t>(qi) << 32 | q[static_cast<std::size_t>(j)]);
      }
      std::array<std::uint32_t, 3> tri;
      for (int k = 0, n = 0; k < 4; ++k) {
        if (k != i) tri[static_cast<std::size_t>(n++)] = q[static_cast<std::size_t>(k)];
      }
      f.push_back(tri);
    }
  }
  auto distinct = [](auto& x) {
    std::sort(x.begin(), x.end());
    return static_cast<long long>(std::unique(x.begin(), x.end()) - x.begin());
  };
  return distinct(v) - distinct(e) + distinct(f) - static_cast<long long>(c);
}

// The spheres inserted in a random order (seeded by `set`) give the brute force's cells and
// redundant spheres; true when some sphere is redundant.
bool expect_brute_force(const std::vector<WeightedPoint>& s, int set) {
  RegularTriangulation t({Locator::kWalk, InsertionOrder::kRandom, static_cast<std::uint64_t>(set)});
  t.insert_all(s);
  EXPECT_TRUE(valid(t)) << "set " << set;
  const auto expected = brute_force_regular_cells(s);
  EXPECT_EQ(sorted_cells(t), expected) << "set " << set;
  EXPECT_EQ(redundant(t), test::vertices_of_no_cell(s, expected)) << "set " << set;
  return !redundant(t).empty();
}

TEST(RegularTriangulation, EqualsBruteForceOnSmallSets) {
  skinmesh::test::Rng rng;
  int with_redundant = 0;
  for (int set = 0; set < 60; ++set) {
    const bool weighted = set % 3 != 0;
    const auto s = random_spheres(rng, 5 + rng.index(26), weighted ? 0.6 : 0.0);
    with_redundant += expect_brute_force(s, set);
  }
  EXPECT_GT(with_redundant, 0);
}

// Most spheres weightless, a few weighted (the volume mesher's pumped mesh): the conflict
// tests take the in-sphere polynomial wherever a cell's corners and the sphere have no weight
// and the power test elsewhere; the triangulation is the brute force's, on grid points too
// (coplanar and cospherical sets, where the perturbation decides).
TEST(RegularTriangulation, MixedZeroWeightsEqualBruteForce) {
  skinmesh::test::Rng rng;
  int with_redundant = 0;
  for (int set = 0; set < 40; ++set) {
    auto s = random_spheres(rng, 8 + rng.index(23), 0.5);
    if (set % 2) {
      for (auto& b : s)
        b.p = {static_cast<double>(rng.index(3)), static_cast<double>(rng.index(3)),
               static_cast<double>(rng.index(3))};
      std::sort(s.begin(), s.end(), [](const WeightedPoint& a, const WeightedPoint& b) {
        return std::tie(a.p.x, a.p.y, a.p.z) < std::tie(b.p.x, b.p.y, b.p.z);
      });
      s.erase(std::unique(s.begin(), s.end(),
                          [](const WeightedPoint& a, const WeightedPoint& b) { return a.p == b.p; }),
              s.end());
      if (s.size() < 5) continue;
    }
    for (std::size_t i = 0; i < s.size(); ++i)
      if (rng.index(4) != 0) s[i].w = 0;  // three in four weightless
    with_redundant += expect_brute_force(s, set);
  }
  EXPECT_GT(with_redundant, 0);
}

TEST(RegularTriangulation, ValidAfterEveryInsertion) {
  skinmesh::test::Rng rng;
  for (int set = 0; set < 50; ++set) {
    const bool weighted = set % 2 == 0;
    const auto s = random_spheres(rng, 20 + rng.index(181), weighted ? 0.3 : 0.0);
    RegularTriangulation t({set % 4 == 0 ? Locator::kDag : Locator::kWalk, InsertionOrder::kInput,
                            static_cast<std::uint64_t>(set)});
    for (const auto& b : s) {
      t.insert(b);
      ASSERT_TRUE(valid(t)) << "set " << set << " after " << t.size() << " spheres";
    }
    EXPECT_EQ(t.dimension(), 3);
  }
}

TEST(RegularTriangulation, DegenerateFamilies) {
  // The 10 x 10 x 10 grid, unweighted: co-spherical and co-planar everywhere.
  {
    std::vector<WeightedPoint> s;
    for (int i = 0; i < 1000; ++i) {
      s.push_back({{static_cast<double>(i % 10), static_cast<double>((i / 10) % 10),
                    static_cast<double>(i / 100)},
                   0.0});
    }
    RegularTriangulation t;
    t.insert_all(s);
    EXPECT_TRUE(valid(t));
    EXPECT_EQ(t.redundant_count(), 0u);
    EXPECT_EQ(finite_euler(t), 1);
    mpq_class volume = 0;
    for (const auto& q : t.finite_cells()) {
      const Point3 &a = s[q[0]].p, &b = s[q[1]].p, &c = s[q[2]].p, &d = s[q[3]].p;
      const mpq_class bx = mpq_class(b.x) - a.x, by = mpq_class(b.y) - a.y,
                      bz = mpq_class(b.z) - a.z;
      const mpq_class cx = mpq_class(c.x) - a.x, cy = mpq_class(c.y) - a.y,
                      cz = mpq_class(c.z) - a.z;
      const mpq_class dx = mpq_class(d.x) - a.x, dy = mpq_class(d.y) - a.y,
                      dz = mpq_class(d.z) - a.z;
      volume += bx * (cy * dz - cz * dy) - by * (cx * dz - cz * dx) + bz * (cx * dy - cy * dx);
    }
    EXPECT_EQ(volume, 6 * 729);  // six times the volume of the 9 x 9 x 9 box
  }
  // The 8 corners of a cube with equal weights, and the 3 x 3 x 3 grid: against brute force.
  {
    std::vector<WeightedPoint> s;
    for (int i = 0; i < 8; ++i) {
      s.push_back({{static_cast<double>(i & 1), static_cast<double>((i >> 1) & 1),
                    static_cast<double>((i >> 2) & 1)},
                   0.25});
    }
    for (const auto order :
         {InsertionOrder::kInput, InsertionOrder::kRandom, InsertionOrder::kHilbert}) {
      RegularTriangulation t({Locator::kWalk, order, 3});
      t.insert_all(s);
      EXPECT_TRUE(valid(t));
      EXPECT_EQ(sorted_cells(t), brute_force_regular_cells(s));
    }
    std::vector<WeightedPoint> g;
    for (int i = 0; i < 27; ++i) {
      g.push_back({{static_cast<double>(i % 3), static_cast<double>((i / 3) % 3),
                    static_cast<double>(i / 9)},
                   0.0});
    }
    RegularTriangulation t({Locator::kDag, InsertionOrder::kRandom, 5});
    t.insert_all(g);
    EXPECT_TRUE(valid(t));
    EXPECT_EQ(sorted_cells(t), brute_force_regular_cells(g));
  }
  // Duplicate centres with different weights: the smaller is redundant, whichever comes first.
  {
    skinmesh::test::Rng rng;
    auto s = random_spheres(rng, 20, 0.2);
    std::vector<WeightedPoint> d = s;
    for (std::size_t i = 0; i < 10; ++i) d.push_back({s[i].p, s[i].w + 0.01});
    for (std::size_t i = 10; i < 15; ++i) d.push_back({s[i].p, s[i].w * 0.5});
    for (const auto order : {InsertionOrder::kInput, InsertionOrder::kRandom}) {
      RegularTriangulation t({Locator::kWalk, order, 9});
      t.insert_all(d);
      EXPECT_TRUE(valid(t));
      for (std::uint32_t i = 0; i < 10; ++i) {
        EXPECT_EQ(t.state(i), RegularTriangulation::State::kRedundant) << i;
        EXPECT_EQ(t.state(20 + i), RegularTriangulation::State::kVertex) << i;
      }
      for (std::uint32_t i = 10; i < 15; ++i) {
        EXPECT_EQ(t.state(i), RegularTriangulation::State::kVertex) << i;
        EXPECT_EQ(t.state(20 + i), RegularTriangulation::State::kRedundant) << i;
      }
      EXPECT_EQ(sorted_cells(t), brute_force_regular_cells(d));
    }
  }
  // A large ball containing 100 small ones.
  {
    skinmesh::test::Rng rng;
    auto s = random_spheres(rng, 100, 0.05);
    s.push_back({{0.5, 0.5, 0.5}, 4.0});
    RegularTriangulation t;
    t.insert_all(s);
    EXPECT_TRUE(valid(t));
    EXPECT_GT(t.redundant_count(), 50u);
  }
}

// Without weights only a point at a vertex's centre hides it (the insertion skips the search
// for hidden vertices otherwise): exact duplicates of unweighted points, inserted after and
// among the others, leave one vertex per centre, the cells of the brute-force construction.
TEST(RegularTriangulation, UnweightedDuplicatesHideOneOfEachPair) {
  skinmesh::test::Rng rng;
  const auto s = random_spheres(rng, 40, 0.0);
  std::vector<WeightedPoint> d = s;
  for (std::size_t i = 0; i < 40; i += 3) d.push_back(s[i]);
  for (const auto order :
       {InsertionOrder::kInput, InsertionOrder::kRandom, InsertionOrder::kHilbert}) {
    for (const auto insertion : {Insertion::kCavity, Insertion::kFlips}) {
      TriangulationOptions o{Locator::kWalk, order, 11};
      o.insertion = insertion;
      RegularTriangulation t(o);
      t.insert_all(d);
      EXPECT_TRUE(valid(t));
      for (std::uint32_t k = 40; k < d.size(); ++k) {
        const std::uint32_t i = (k - 40) * 3;
        const bool a = t.state(i) == RegularTriangulation::State::kVertex;
        const bool b = t.state(k) == RegularTriangulation::State::kVertex;
        EXPECT_NE(a, b) << "sphere " << i << " and its copy " << k;
      }
      EXPECT_EQ(t.redundant_count(), d.size() - 40);
      EXPECT_EQ(sorted_cells(t), brute_force_regular_cells(d));
    }
  }
}

TEST(RegularTriangulation, EveryLocatorAndOrderGivesTheSameCells) {
  skinmesh::test::Rng rng;
  for (int set = 0; set < 6; ++set) {
    const auto s = random_spheres(rng, 500, set % 2 ? 0.08 : 0.0);
    std::vector<CellQuad> reference;
    for (const auto locator : {Locator::kWalk, Locator::kDag}) {
      for (const auto order : {InsertionOrder::kInput, InsertionOrder::kRandom,
                               InsertionOrder::kHilbert, InsertionOrder::kBrioHilbert}) {
        RegularTriangulation t({locator, order, 17});
        t.insert_all(s);
        ASSERT_TRUE(valid(t));
        const auto cells = sorted_cells(t);
        if (reference.empty()) {
          reference = cells;
        } else {
          EXPECT_EQ(cells, reference) << "set " << set;
        }
      }
    }
  }
}

TEST(RegularTriangulation, HundredThousandRandomPoints) {
  skinmesh::test::Rng rng;
  const auto s = random_spheres(rng, 100000, 0.0);
  RegularTriangulation t;
  t.insert_all(s);
  EXPECT_TRUE(valid(t));
  EXPECT_EQ(t.redundant_count(), 0u);
  EXPECT_EQ(finite_euler(t), 1);
  const auto [v, e, f, c] = t.tds().face_counts();
  EXPECT_EQ(static_cast<long long>(v) - static_cast<long long>(e) + static_cast<long long>(f) -
                static_cast<long long>(c),
            0);  // with the infinite vertex: a triangulated 3-sphere
  std::cerr << "cells " << c << ", bytes per vertex " << t.bytes() / 100000 << "\n";
}

// Brute force in a plane: the triples of non-collinear centres whose smallest orthosphere no
// other sphere conflicts with (4-point perturbed test); on a line, the pairs of distinct
// centres whose orthosphere no other sphere conflicts with (3-point test).
std::vector<std::vector<std::uint32_t>> brute_force_flat(std::span<const WeightedPoint> s,
                                                         int dim) {
  std::vector<std::vector<std::uint32_t>> out;
  const auto n = static_cast<std::uint32_t>(s.size());
  for (std::uint32_t a = 0; a < n; ++a) {
    for (std::uint32_t b = a + 1; b < n; ++b) {
      if (dim == 1) {
        if (s[a].p == s[b].p) continue;
        bool empty = true;
        for (std::uint32_t c = 0; c < n && empty; ++c) {
          if (c != a && c != b)
            empty = kernel::power_test_sos(s[a], s[b], s[c], {a, b, c}) != Sign::kPositive;
        }
        if (empty) out.push_back({a, b});
        continue;
      }
      for (std::uint32_t c = b + 1; c < n; ++c) {
        if (kernel::orient2d(s[a].p, s[b].p, s[c].p, kernel::Axis::kX) == Sign::kZero &&
            kernel::orient2d(s[a].p, s[b].p, s[c].p, kernel::Axis::kY) == Sign::kZero &&
            kernel::orient2d(s[a].p, s[b].p, s[c].p, kernel::Axis::kZ) == Sign::kZero) {
          continue;
        }
        bool empty = true;
        for (std::uint32_t d = 0; d < n && empty; ++d) {
          if (d != a && d != b && d != c) {
            empty = kernel::power_test_sos(s[a], s[b], s[c], s[d], {a, b, c, d}) != Sign::kPositive;
          }
        }
        if (empty) out.push_back({a, b, c});
      }
    }
  }
  return out;
}

TEST(RegularTriangulation, OneTwoAndThreeBalls) {
  RegularTriangulation one;
  one.insert({{1, 2, 3}, 4});
  EXPECT_EQ(one.dimension(), 0);
  EXPECT_TRUE(valid(one));
  EXPECT_EQ(one.finite_simplices(), (std::vector<std::vector<std::uint32_t>>{{0}}));
  EXPECT_TRUE(one.finite_cells().empty());  // no tetrahedra below 3D (and no virtual vertices)
  one.insert({{1, 2, 3}, 1});               // same centre, smaller: redundant
  one.insert({{1, 2, 3}, 9});               // same centre, larger: hides the first
  EXPECT_TRUE(valid(one));
  EXPECT_EQ(one.finite_simplices(), (std::vector<std::vector<std::uint32_t>>{{2}}));
  EXPECT_EQ(one.redundant_count(), 2u);

  RegularTriangulation two;
  two.insert({{0, 0, 0}, 1});
  two.insert({{1, 0, 0}, 1});
  EXPECT_EQ(two.dimension(), 1);
  EXPECT_TRUE(valid(two));
  EXPECT_EQ(two.finite_simplices(), (std::vector<std::vector<std::uint32_t>>{{0, 1}}));

  RegularTriangulation three;
  for (const Point3 p : {Point3{0, 0, 0}, Point3{1, 0, 0}, Point3{0, 1, 0}}) three.insert({p, 0.2});
  EXPECT_EQ(three.dimension(), 2);
  EXPECT_TRUE(valid(three));
  EXPECT_EQ(three.finite_simplices(), (std::vector<std::vector<std::uint32_t>>{{0, 1, 2}}));

  // Three collinear balls, the middle one small enough to be hidden: one edge.
  RegularTriangulation line;
  line.insert({{0, 0, 0}, 4});
  line.insert({{2, 0, 0}, 4});
  line.insert({{1, 0, 0}, 0.5});
  EXPECT_EQ(line.dimension(), 1);
  EXPECT_TRUE(valid(line));
  EXPECT_EQ(line.finite_simplices(), (std::vector<std::vector<std::uint32_t>>{{0, 1}}));
  EXPECT_EQ(line.state(2), RegularTriangulation::State::kRedundant);
}

TEST(RegularTriangulation, CollinearThenOffTheLineThenOffThePlane) {
  skinmesh::test::Rng rng;
  for (int set = 0; set < 20; ++set) {
    // Exactly collinear: multiples of the direction (1, 2, -1) at integer steps.
    std::vector<WeightedPoint> s;
    for (int i = 0; i < 25; ++i) {
      const double t = rng.uniform_int(-64, 64);
      const double r = set % 2 ? rng.uniform(0, 3) : 0.0;
      s.push_back({{3 + t, 1 + 2 * t, -t}, r * r});
    }
    RegularTriangulation t({set % 3 == 0 ? Locator::kDag : Locator::kWalk, InsertionOrder::kRandom,
                            static_cast<std::uint64_t>(set)});
    t.insert_all(s);
    ASSERT_EQ(t.dimension(), 1);
    ASSERT_TRUE(valid(t));
    EXPECT_EQ(t.finite_simplices(), brute_force_flat(s, 1)) << "set " << set;
    // Off the line (into the plane through it and (1, 0, 0)), then off that plane.
    std::vector<WeightedPoint> more = s;
    more.push_back({{4, 1, 0}, 0.5});
    t.insert(more.back());
    ASSERT_EQ(t.dimension(), 2);
    ASSERT_TRUE(valid(t));
    EXPECT_EQ(t.finite_simplices(), brute_force_flat(more, 2)) << "set " << set;
    more.push_back({{0, 0, 7}, 0.5});
    t.insert(more.back());
    ASSERT_EQ(t.dimension(), 3);
    ASSERT_TRUE(valid(t));
    EXPECT_EQ(sorted_cells(t), brute_force_regular_cells(more)) << "set " << set;
  }
}

TEST(RegularTriangulation, CoplanarPoints) {
  skinmesh::test::Rng rng;
  for (const std::size_t n : {std::size_t{40}, std::size_t{500}}) {
    for (const bool weighted : {false, true}) {
      // Exactly coplanar: the plane z = x - 2y, integer coordinates.
      std::vector<WeightedPoint> s;
      for (std::size_t i = 0; i < n; ++i) {
        const double x = rng.uniform_int(-1000, 1000), y = rng.uniform_int(-1000, 1000),
                     r = weighted ? rng.uniform(0, 40) : 0.0;
        s.push_back({{x, y, x - 2 * y}, r * r});
      }
      RegularTriangulation t;
      t.insert_all(s);
      ASSERT_EQ(t.dimension(), 2);
      ASSERT_TRUE(valid(t));
      if (n <= 40) {
        EXPECT_EQ(t.finite_simplices(), brute_force_flat(s, 2));
      }
      // Grows to 3D with the rest kept: equal to brute force on the small set.
      t.insert({{0, 0, 5000}, 1});
      ASSERT_EQ(t.dimension(), 3);
      ASSERT_TRUE(valid(t));
      if (n <= 40) {
        auto all = s;
        all.push_back({{0, 0, 5000}, 1});
        EXPECT_EQ(sorted_cells(t), brute_force_regular_cells(all));
      }
    }
  }
}

// Raising a weight gives the triangulation of the raised weights (unique: compared with one
// built from scratch), and undoing restores the same cells and states, in reverse order too.
TEST(RegularTriangulation, RaisingAWeightAndUndoingIt) {
  skinmesh::test::Rng rng;
  for (int set = 0; set < 6; ++set) {
    auto s = random_spheres(rng, 300, 0.1);
    RegularTriangulation t(
        {set % 2 ? Locator::kDag : Locator::kWalk, InsertionOrder::kBrioHilbert, 1});
    t.insert_all(s);
    const auto cells0 = sorted_cells(t);
    const auto redundant0 = redundant(t);
    std::vector<RegularTriangulation::WeightChange> changes;
    int hid = 0, revived = 0;
    for (int k = 0; k < 40; ++k) {
      const auto i = static_cast<std::uint32_t>(rng.index(s.size()));
      const double w = s[i].w * rng.uniform(1.0, 3.0) + rng.uniform(0.0, 0.01);
      changes.push_back(t.raise_weight(i, w));
      s[i].w = w;
      ASSERT_TRUE(valid(t)) << "set " << set << " change " << k;
      for (const auto& [j, before] : changes.back().states) {
        (before == RegularTriangulation::State::kVertex ? hid : revived) += 1;
      }
      if (k % 8 == 0) {
        RegularTriangulation fresh;
        fresh.insert_all(s);
        EXPECT_EQ(sorted_cells(t), sorted_cells(fresh)) << "set " << set << " change " << k;
        EXPECT_EQ(redundant(t), redundant(fresh));
      }
    }
    // One change undone at once restores the state just before it.
    {
      const auto cells_before = sorted_cells(t);
      const auto i = static_cast<std::uint32_t>(rng.index(s.size()));
      const auto ch = t.raise_weight(i, s[i].w * 4 + 0.02);
      t.undo(ch);
      EXPECT_TRUE(valid(t));
      EXPECT_EQ(sorted_cells(t), cells_before);
    }
    for (auto it = changes.rbegin(); it != changes.rend(); ++it) t.undo(*it);
    EXPECT_TRUE(valid(t));
    EXPECT_EQ(sorted_cells(t), cells0) << "set " << set;
    EXPECT_EQ(redundant(t), redundant0) << "set " << set;
    std::cerr << "set " << set << ": " << hid << " vertices hidden, " << revived
              << " spheres revived\n";
  }
  RegularTriangulation flat;
  flat.insert({{0, 0, 0}, 1});
  EXPECT_THROW(flat.raise_weight(0, 2), std::logic_error);
}

// preview_weight shows what raise_weight would do, changing nothing: the cells it sees are
// exactly those the raise then replaces, the cone over conflict_boundary() (each cell the
// region cell's corners with the vertex in place of the one opposite the facet) exactly the
// vertex's new star, and a corner of the region on no boundary facet exactly a vertex the
// raise hides. The raises are kept, so later previews start from weighted triangulations.
TEST(RegularTriangulation, PreviewWeightShowsTheRaiseAndChangesNothing) {
  skinmesh::test::Rng rng;
  using Quad = std::array<std::uint32_t, 4>;  // sphere indices (~0u: the infinite vertex)
  const auto quad = [](std::array<VertexId, 4> v) {
    Quad q;
    for (std::size_t k = 0; k < 4; ++k)
      q[k] = v[k] == kInfiniteVertex ? ~0u : RegularTriangulation::index_of(v[k]);
    std::sort(q.begin(), q.end());
    return q;
  };
  int hidden_seen = 0, previews = 0;
  for (int set = 0; set < 4; ++set) {
    auto s = random_spheres(rng, 250, 0.1);
    RegularTriangulation t;
    t.insert_all(s);
    for (int k = 0; k < 60; ++k) {
      const auto i = static_cast<std::uint32_t>(rng.index(s.size()));
      if (t.state(i) != RegularTriangulation::State::kVertex) continue;
      const double w = s[i].w * rng.uniform(1.0, 3.0) + rng.uniform(0.0, 0.02);
      const auto before = sorted_cells(t);
      std::vector<Quad> region, cone;
      std::vector<std::uint32_t> hides;
      t.preview_weight(i, w, [&](std::span<const CellId> cells) {
        std::vector<std::uint32_t> kept;
        for (const Tds3::Facet& f : t.conflict_boundary()) {
          auto v = t.tds().cell(f.cell).v;
          v[static_cast<std::size_t>(f.index)] = RegularTriangulation::vertex_of(i);
          cone.push_back(quad(v));
          for (const std::uint32_t x : cone.back()) kept.push_back(x);
        }
        for (const CellId c : cells) {
          region.push_back(quad(t.tds().cell(c).v));
          for (const std::uint32_t x : region.back())
            if (x != ~0u && std::find(kept.begin(), kept.end(), x) == kept.end()) hides.push_back(x);
        }
      });
      ++previews;
      ASSERT_EQ(sorted_cells(t), before) << "the preview changed the triangulation";
      ASSERT_EQ(t.sphere(i).w, s[i].w) << "the preview left its weight";
      const auto change = t.raise_weight(i, w);
      s[i].w = w;
      ASSERT_TRUE(valid(t));
      std::vector<Quad> removed, star;
      for (const auto& v : change.removed) removed.push_back(quad(v));
      for (const CellId c : t.tds().incident_cells(RegularTriangulation::vertex_of(i)))
        star.push_back(quad(t.tds().cell(c).v));
      for (auto* v : {&region, &cone, &removed, &star}) std::sort(v->begin(), v->end());
      EXPECT_EQ(region, removed) << "set " << set << " raise " << k;
      EXPECT_EQ(cone, star) << "set " << set << " raise " << k;
      std::vector<std::uint32_t> hid;
      for (const auto& [j, state] : change.states)
        if (j != i && state == RegularTriangulation::State::kVertex) hid.push_back(j);
      std::sort(hides.begin(), hides.end());
      hides.erase(std::unique(hides.begin(), hides.end()), hides.end());
      std::sort(hid.begin(), hid.end());
      EXPECT_EQ(hides, hid) << "set " << set << " raise " << k;
      hidden_seen += !hid.empty();
    }
  }
  EXPECT_GT(previews, 100);
  std::cerr << previews << " previews, " << hidden_seen << " of them hiding a vertex\n";
  RegularTriangulation flat;
  flat.insert({{0, 0, 0}, 1});
  EXPECT_THROW(flat.preview_weight(0, 2, [](std::span<const CellId>) {}), std::logic_error);
}

// insert_unless shows the conflict region before anything changes: a vetoed sphere leaves
// the triangulation as it was (same cells, same size), an accepted one gives the
// triangulation of all spheres, and the region it saw is exactly the cells that died (those
// of the triangulation before, in conflict with the sphere: checked against the brute force
// of which cells' orthospheres the sphere is closer than orthogonal to).
TEST(RegularTriangulation, InsertUnlessShowsTheConflictRegionAndAVetoChangesNothing) {
  skinmesh::test::Rng rng;
  auto s = random_spheres(rng, 200, 0.1);
  RegularTriangulation t;
  t.insert_all(s);
  int vetoed = 0, accepted = 0;
  for (int k = 0; k < 60; ++k) {
    const WeightedPoint p{{rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1)},
                          rng.uniform(0, 0.002)};
    const auto before = sorted_cells(t);
    const std::size_t size_before = t.size();
    std::vector<CellQuad> seen;
    std::uint32_t offered = 0;
    bool asked = false;
    const bool refuse = k % 2 == 0;
    const auto index = t.insert_unless(p, std::nullopt, [&](std::span<const CellId> region,
                                                             std::uint32_t i) {
      asked = true;
      offered = i;
      for (const CellId c : region) {
        if (t.tds().is_infinite(c)) continue;
        const auto& v = t.tds().cell(c).v;
        CellQuad q{};
        for (int j = 0; j < 4; ++j)
          q[static_cast<std::size_t>(j)] =
              RegularTriangulation::index_of(v[static_cast<std::size_t>(j)]);
        std::sort(q.begin(), q.end());
        seen.push_back(q);
      }
      return refuse;
    });
    if (!asked) {
      // Redundant (inside the union of the balls, further than orthogonal from no cell):
      // not inserted, not appended, and the veto not asked.
      ASSERT_FALSE(index.has_value());
      EXPECT_EQ(t.size(), size_before);
      EXPECT_EQ(sorted_cells(t), before);
      continue;
    }
    ASSERT_EQ(offered, size_before);
    if (refuse) {
      ASSERT_FALSE(index.has_value());
      EXPECT_EQ(t.size(), size_before);
      EXPECT_EQ(sorted_cells(t), before);
      ASSERT_TRUE(valid(t));
      ++vetoed;
      continue;
    }
    ASSERT_TRUE(index.has_value());
    ++accepted;
    s.push_back(p);
    ASSERT_TRUE(valid(t));
    RegularTriangulation fresh;
    fresh.insert_all(s);
    EXPECT_EQ(sorted_cells(t), sorted_cells(fresh)) << "insertion " << k;
    // The cells the veto saw are those that are gone.
    const auto after = sorted_cells(t);
    std::vector<CellQuad> gone;
    std::set_difference(before.begin(), before.end(), after.begin(), after.end(),
                        std::back_inserter(gone));
    std::sort(seen.begin(), seen.end());
    EXPECT_EQ(seen, gone) << "insertion " << k;
  }
  EXPECT_GE(vetoed, 15);
  EXPECT_GE(accepted, 15);
}

// Scaling every centre by 2^k and every weight by 2^2k is exact in binary floating point and
// leaves the regular triangulation unchanged; at 2^-300 and 2^+300 the filters cannot decide
// (their scale windows) and the exact stages carry the whole construction.
TEST(RegularTriangulation, InvariantUnderExactScalingToHugeAndTinyCoordinates) {
  skinmesh::test::Rng rng;
  const auto s = random_spheres(rng, 300, 0.1);
  RegularTriangulation reference;
  reference.insert_all(s);
  for (const int k : {-300, -60, 60, 300}) {
    std::vector<WeightedPoint> scaled = s;
    for (auto& b : scaled) {
      b.p = {std::ldexp(b.p.x, k), std::ldexp(b.p.y, k), std::ldexp(b.p.z, k)};
      b.w = std::ldexp(b.w, 2 * k);
    }
    RegularTriangulation t;
    t.insert_all(scaled);
    EXPECT_TRUE(valid(t)) << "scale 2^" << k;
    EXPECT_EQ(sorted_cells(t), sorted_cells(reference)) << "scale 2^" << k;
    EXPECT_EQ(redundant(t), redundant(reference)) << "scale 2^" << k;
  }
}

// Insertion with a hint cell (the epsilon-sampling mesher inserts next to a known edge): the
// same triangulation, and a walk that starts next to the point is short.
TEST(RegularTriangulation, InsertionWithAHintCell) {
  skinmesh::test::Rng rng;
  const auto s = random_spheres(rng, 2000, 0.02);
  RegularTriangulation base({Locator::kWalk, InsertionOrder::kInput, 1});
  base.insert_all(std::span(s).first(1500));
  RegularTriangulation hinted = base, plain = base;
  std::uint64_t hinted_steps = 0, plain_steps = 0;
  for (std::size_t i = 1500; i < s.size(); ++i) {
    // A cell at a vertex near the new centre: the nearest earlier centre, found by brute force.
    std::uint32_t nearest = 0;
    for (std::uint32_t j = 0; j < i; ++j) {
      if (squared_distance(s[j].p, s[i].p) < squared_distance(s[nearest].p, s[i].p) &&
          hinted.state(j) == RegularTriangulation::State::kVertex) {
        nearest = j;
      }
    }
    const auto before_h = hinted.stats().walk_steps, before_p = plain.stats().walk_steps;
    hinted.insert(s[i], hinted.tds().incident_cell(RegularTriangulation::vertex_of(nearest)));
    plain.insert(s[i], plain.tds().incident_cell(RegularTriangulation::vertex_of(0)));
    hinted_steps += hinted.stats().walk_steps - before_h;
    plain_steps += plain.stats().walk_steps - before_p;
  }
  EXPECT_TRUE(valid(hinted));
  EXPECT_EQ(sorted_cells(hinted), sorted_cells(plain));
  std::cerr << "walk steps with a near hint " << hinted_steps << ", from a far cell " << plain_steps
            << "\n";
  EXPECT_LT(hinted_steps * 3, plain_steps);
}

// compact_cells renumbers the cells of a triangulation built one point at a time (weighted,
// and the degenerate grid): the complex, its validity and its later insertions are those of
// the structure before, and the dead slots are gone.
TEST(RegularTriangulation, CompactingTheCellsKeepsTheComplex) {
  skinmesh::test::Rng rng;
  std::vector<WeightedPoint> grid;
  for (int i = 0; i < 125; ++i)
    grid.push_back({{static_cast<double>(i % 5), static_cast<double>((i / 5) % 5),
                     static_cast<double>(i / 25)},
                    0.0});
  for (const std::vector<WeightedPoint>& s : {random_spheres(rng, 1500, 0.03), grid}) {
    RegularTriangulation t({Locator::kWalk, InsertionOrder::kInput, 1});
    const std::size_t half = s.size() / 2;
    for (std::size_t i = 0; i < half; ++i) t.insert(s[i]);
    const auto before = sorted_cells(t);
    ASSERT_GT(t.tds().cell_slots(), t.tds().live_cell_count());  // dead slots to drop
    t.compact_cells();
    ASSERT_TRUE(valid(t));  // (the insertions below would walk a broken structure)
    EXPECT_EQ(t.tds().cell_slots(), t.tds().live_cell_count());
    EXPECT_EQ(sorted_cells(t), before);
    for (std::size_t i = half; i < s.size(); ++i) t.insert(s[i]);
    EXPECT_TRUE(valid(t));
    RegularTriangulation all;
    all.insert_all(s);
    EXPECT_EQ(sorted_cells(t), sorted_cells(all));
  }
  // A renumbering must list every live cell once.
  RegularTriangulation t;
  t.insert_all(random_spheres(rng, 50, 0.0));
  Tds3 tds = t.tds();
  std::vector<CellId> order;
  for (std::uint32_t k = 0; k < tds.cell_slots(); ++k)
    if (tds.is_live(CellId{k})) order.push_back(CellId{k});
  std::vector<CellId> repeated = order;
  repeated.back() = repeated.front();
  EXPECT_THROW(tds.renumber_cells(repeated), std::logic_error);
  EXPECT_THROW(tds.renumber_cells(std::span(order).first(order.size() - 1)), std::logic_error);
  EXPECT_TRUE(tds.is_valid());
  std::reverse(order.begin(), order.end());
  tds.renumber_cells(order);
  EXPECT_TRUE(tds.is_valid());
}

// The power diagram queries, checked exactly: every power vertex (exact orthosphere of its
// cell) is at equal power from its four spheres and not closer than orthogonal to any other;
// a dual power edge is perpendicular to its facet (exactly, from exact orthocentres) and a
// hull ray points away from the finite apex; a bounded power cell is a closed polytope
// (V - E + F = 2), a hull vertex's is unbounded.
TEST(RegularTriangulation, PowerDiagramQueries) {
  skinmesh::test::Rng rng;
  const auto s = random_spheres(rng, 80, 0.3);
  RegularTriangulation t;
  t.insert_all(s);
  ASSERT_TRUE(valid(t));
  auto exact_power = [](const kernel::ExactOrthosphere& o, const WeightedPoint& b) {
    const mpq_class dx = o.centre.x - b.p.x, dy = o.centre.y - b.p.y, dz = o.centre.z - b.p.z;
    return mpq_class(dx * dx + dy * dy + dz * dz - b.w);
  };
  std::size_t checked_edges = 0, rays = 0, bounded = 0, unbounded = 0;
  for (std::uint32_t k = 0; k < t.tds().cell_slots(); ++k) {
    const CellId c{k};
    if (!t.tds().is_live(c) || t.tds().is_infinite(c)) continue;
    const auto& v = t.tds().cell(c).v;
    const auto o = kernel::orthosphere_exact(
        s[RegularTriangulation::index_of(v[0])], s[RegularTriangulation::index_of(v[1])],
        s[RegularTriangulation::index_of(v[2])], s[RegularTriangulation::index_of(v[3])]);
    ASSERT_TRUE(o.has_value());
    for (std::uint32_t q = 0; q < s.size(); ++q) {
      const bool in_cell =
          std::find(v.begin(), v.end(), RegularTriangulation::vertex_of(q)) != v.end();
      const mpq_class pd = exact_power(*o, s[q]);
      if (in_cell) {
        EXPECT_EQ(pd, o->weight);
      } else {
        EXPECT_GE(pd, o->weight) << "sphere " << q << " closer than orthogonal to cell " << k;
      }
    }
    const auto approx = t.orthosphere(c);
    EXPECT_NEAR(approx.centre.x, o->centre.x.get_d(), 1e-9 * (1 + std::fabs(o->centre.x.get_d())));
    for (int i = 0; i < 4; ++i) {
      const auto e = t.power_edge(c, i);
      const CellId d = t.tds().neighbour(c, i);
      const auto& f = kFacetVertex[static_cast<std::size_t>(i)];
      const Point3 &a = s[RegularTriangulation::index_of(v[static_cast<std::size_t>(f[0])])].p,
                   &b = s[RegularTriangulation::index_of(v[static_cast<std::size_t>(f[1])])].p,
                   &cc = s[RegularTriangulation::index_of(v[static_cast<std::size_t>(f[2])])].p;
      if (e.ray) {
        ++rays;
        const Point3& apex = s[RegularTriangulation::index_of(v[static_cast<std::size_t>(i)])].p;
        EXPECT_LT(dot(e.direction, apex - a), 0.0) << "a hull ray pointing inward";
        continue;
      }
      const auto& w = t.tds().cell(d).v;
      const auto o2 = kernel::orthosphere_exact(
          s[RegularTriangulation::index_of(w[0])], s[RegularTriangulation::index_of(w[1])],
          s[RegularTriangulation::index_of(w[2])], s[RegularTriangulation::index_of(w[3])]);
      const mpq_class ux = o2->centre.x - o->centre.x, uy = o2->centre.y - o->centre.y,
                      uz = o2->centre.z - o->centre.z;
      const mpq_class nx = (mpq_class(b.y) - a.y) * (mpq_class(cc.z) - a.z) -
                           (mpq_class(b.z) - a.z) * (mpq_class(cc.y) - a.y);
      const mpq_class ny = (mpq_class(b.z) - a.z) * (mpq_class(cc.x) - a.x) -
                           (mpq_class(b.x) - a.x) * (mpq_class(cc.z) - a.z);
      const mpq_class nz = (mpq_class(b.x) - a.x) * (mpq_class(cc.y) - a.y) -
                           (mpq_class(b.y) - a.y) * (mpq_class(cc.x) - a.x);
      EXPECT_EQ(uy * nz - uz * ny, 0);
      EXPECT_EQ(uz * nx - ux * nz, 0);
      EXPECT_EQ(ux * ny - uy * nx, 0);
      ++checked_edges;
    }
  }
  for (std::uint32_t q = 0; q < s.size(); ++q) {
    if (t.state(q) != RegularTriangulation::State::kVertex) continue;
    const auto pc = t.power_cell(q);
    EXPECT_EQ(pc.faces.size(), t.adjacent_spheres(q).size());
    EXPECT_EQ(t.incident_facets(q).size() * 2, t.incident_cells(q).size() * 3);
    std::size_t corners = 0;
    bool all_faces_bounded = true;
    for (const auto& face : pc.faces) {
      corners += face.corners.size();
      all_faces_bounded &= face.bounded;
      for (const std::uint32_t k : face.corners) {
        EXPECT_TRUE(
            t.tds().has_vertex(pc.cells[k], RegularTriangulation::vertex_of(face.neighbour)));
      }
    }
    EXPECT_EQ(all_faces_bounded, pc.bounded);
    if (pc.bounded) {
      ++bounded;
      const auto v = static_cast<long long>(pc.vertices.size()),
                 e = static_cast<long long>(corners / 2),
                 f = static_cast<long long>(pc.faces.size());
      EXPECT_EQ(corners % 2, 0u);
      EXPECT_EQ(v - e + f, 2) << "power cell of " << q;
    } else {
      ++unbounded;
    }
  }
  EXPECT_GT(checked_edges, 0u);
  EXPECT_GT(rays, 0u);
  EXPECT_GT(bounded, 0u);
  EXPECT_GT(unbounded, 0u);
}

// Insertion by flips gives the same triangulation as by cavities (the regular triangulation
// is unique), on random, weighted, grid and cube-corner input, and is valid after every
// insertion; every kind of flip occurs, and the fallback is rare on input in general position.
TEST(RegularTriangulation, FlipsAndCavitiesAgree) {
  skinmesh::test::Rng rng;
  TriangulationStats total;
  auto add = [&](const TriangulationStats& st) {
    total.flip14 += st.flip14;
    total.flip23 += st.flip23;
    total.flip32 += st.flip32;
    total.flip41 += st.flip41;
    total.split_facet += st.split_facet;
    total.split_edge += st.split_edge;
    total.flip_fallbacks += st.flip_fallbacks;
    total.inserted += st.inserted;
  };
  std::vector<std::vector<WeightedPoint>> inputs;
  for (int k = 0; k < 8; ++k) inputs.push_back(random_spheres(rng, 400, k % 2 ? 0.08 : 0.0));
  std::vector<WeightedPoint> grid;
  for (int i = 0; i < 216; ++i) {
    grid.push_back({{static_cast<double>(i % 6), static_cast<double>((i / 6) % 6),
                     static_cast<double>(i / 36)},
                    0.0});
  }
  inputs.push_back(grid);
  for (auto& g : grid) g.w = 0.3;  // equal weights: the same cells, through the power test
  inputs.push_back(grid);
  for (const auto& s : inputs) {
    RegularTriangulation cavity(
        {Locator::kWalk, InsertionOrder::kBrioHilbert, 2, Insertion::kCavity});
    cavity.insert_all(s);
    RegularTriangulation flips(
        {Locator::kWalk, InsertionOrder::kBrioHilbert, 2, Insertion::kFlips});
    flips.insert_all(s);
    ASSERT_TRUE(valid(flips));
    EXPECT_EQ(sorted_cells(flips), sorted_cells(cavity));
    EXPECT_EQ(redundant(flips), redundant(cavity));
    add(flips.stats());
  }
  // Valid after every single insertion, with the DAG as well.
  for (int k = 0; k < 10; ++k) {
    const auto s = random_spheres(rng, 150, k % 2 ? 0.15 : 0.0);
    RegularTriangulation t(
        {k % 3 ? Locator::kWalk : Locator::kDag, InsertionOrder::kInput, 3, Insertion::kFlips});
    for (const auto& b : s) {
      t.insert(b);
      ASSERT_TRUE(valid(t)) << "set " << k << " after " << t.size();
    }
    RegularTriangulation cavity({Locator::kWalk, InsertionOrder::kRandom, 4, Insertion::kCavity});
    cavity.insert_all(s);
    EXPECT_EQ(sorted_cells(t), sorted_cells(cavity));
    add(t.stats());
  }
  std::cerr << "1-4 " << total.flip14 << ", 2-3 " << total.flip23 << ", 3-2 " << total.flip32
            << ", 4-1 " << total.flip41 << ", 2-6 " << total.split_facet << ", n-2n "
            << total.split_edge << ", fallbacks " << total.flip_fallbacks << " of "
            << total.inserted << " insertions\n";
  EXPECT_GT(total.flip14, 0u);
  EXPECT_GT(total.flip23, 0u);
  EXPECT_GT(total.flip32, 0u);
  EXPECT_GT(total.flip41, 0u);
  EXPECT_GT(total.split_facet + total.split_edge, 0u);
}

}  // namespace
}  // namespace skinmesh::delaunay
