// SPDX-License-Identifier: MIT
// The brute-force regular triangulation (tests/support) is itself checked before anything is
// compared with it: its cells must form a triangulation of the convex hull, verified exactly
// and independently of how the cells were chosen -- every interior facet has two cells on
// opposite sides, every other facet is a hull facet with all points behind it, the cell volumes
// add up to the hull's volume (exact rationals: overlapping cells would add up to more), and
// V - E + F - C = 1 for a triangulated ball.
#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <map>
#include <set>

#include "skinmesh/kernel/predicates.hpp"
#include "support/brute_force_regular.hpp"
#include "support/test_random.hpp"

namespace skinmesh::test {
namespace {

// det[b - a; c - a; d - a] exactly.
mpq_class det3(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const mpq_class bx = mpq_class(b.x) - a.x, by = mpq_class(b.y) - a.y, bz = mpq_class(b.z) - a.z;
  const mpq_class cx = mpq_class(c.x) - a.x, cy = mpq_class(c.y) - a.y, cz = mpq_class(c.z) - a.z;
  const mpq_class dx = mpq_class(d.x) - a.x, dy = mpq_class(d.y) - a.y, dz = mpq_class(d.z) - a.z;
  return bx * (cy * dz - cz * dy) - by * (cx * dz - cz * dx) + bz * (cx * dy - cy * dx);
}

::testing::AssertionResult triangulates_the_hull(std::span<const WeightedPoint> s,
                                                 std::span<const CellQuad> cells) {
  if (cells.empty()) return ::testing::AssertionFailure() << "no cells";
  // Each cell in positive order, its facets oriented outward (apex on the negative side).
  std::map<std::array<std::uint32_t, 3>,
           std::vector<std::pair<std::array<std::uint32_t, 3>, std::uint32_t>>>
      facets;
  mpq_class cell_volume = 0;
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  std::set<std::uint32_t> vertices;
  for (const CellQuad& c : cells) {
    std::array<std::uint32_t, 4> q = c;
    mpq_class v = det3(s[q[0]].p, s[q[1]].p, s[q[2]].p, s[q[3]].p);
    if (v == 0) return ::testing::AssertionFailure() << "flat cell";
    if (v < 0) {
      std::swap(q[0], q[1]);
      v = -v;
    }
    cell_volume += v;
    for (int i = 0; i < 4; ++i) {
      vertices.insert(q[static_cast<std::size_t>(i)]);
      for (int j = i + 1; j < 4; ++j) {
        edges.insert({std::min(q[static_cast<std::size_t>(i)], q[static_cast<std::size_t>(j)]),
                      std::max(q[static_cast<std::size_t>(i)], q[static_cast<std::size_t>(j)])});
      }
    }
    // Outward faces of a positive cell (a, b, c, d): (b, c, d) is seen from a... use explicit
    // orientation: face f with apex x is outward when det(f, x) < 0.
    const std::array<std::array<int, 4>, 4> faces = {
        {{1, 2, 3, 0}, {0, 3, 2, 1}, {0, 1, 3, 2}, {0, 2, 1, 3}}};
    for (const auto& f : faces) {
      std::array<std::uint32_t, 3> t = {q[static_cast<std::size_t>(f[0])],
                                        q[static_cast<std::size_t>(f[1])],
                                        q[static_cast<std::size_t>(f[2])]};
      const std::uint32_t apex = q[static_cast<std::size_t>(f[3])];
      if (det3(s[t[0]].p, s[t[1]].p, s[t[2]].p, s[apex].p) >= 0) {
        return ::testing::AssertionFailure() << "face table wrong";
      }
      std::array<std::uint32_t, 3> key = t;
      std::sort(key.begin(), key.end());
      facets[key].push_back({t, apex});
    }
  }
  mpq_class hull_volume = 0;
  const Point3& o = s[0].p;
  std::size_t hull_facets = 0;
  for (const auto& [key, sides] : facets) {
    if (sides.size() > 2) return ::testing::AssertionFailure() << "a facet in three cells";
    if (sides.size() == 2) {
      const auto& [t, apex] = sides[0];
      const mpq_class other = det3(s[t[0]].p, s[t[1]].p, s[t[2]].p, s[sides[1].second].p);
      if (other <= 0) return ::testing::AssertionFailure() << "two cells on one side of a facet";
      continue;
    }
    ++hull_facets;
    const auto& t = sides[0].first;
    for (std::size_t qi = 0; qi < s.size(); ++qi) {
      if (det3(s[t[0]].p, s[t[1]].p, s[t[2]].p, s[qi].p) > 0) {
        return ::testing::AssertionFailure() << "point " << qi << " beyond a hull facet";
      }
    }
    hull_volume -= det3(s[t[0]].p, s[t[1]].p, s[t[2]].p, o);  // outward face: o is behind it
  }
  if (hull_volume != cell_volume) {
    return ::testing::AssertionFailure()
           << "cell volumes " << cell_volume.get_d() << " vs hull " << hull_volume.get_d();
  }
  const auto chi = static_cast<long long>(vertices.size()) - static_cast<long long>(edges.size()) +
                   static_cast<long long>(facets.size()) - static_cast<long long>(cells.size());
  if (chi != 1) return ::testing::AssertionFailure() << "Euler characteristic " << chi;
  return ::testing::AssertionSuccess() << hull_facets << " hull facets";
}

TEST(BruteForceRegular, RandomWeightedAndUnweightedSetsTriangulateTheirHull) {
  skinmesh::test::Rng rng;
  int redundant_seen = 0;
  for (int set = 0; set < 24; ++set) {
    const bool weighted = set % 2 == 0;
    std::vector<WeightedPoint> s(8 + rng.index(15));
    for (auto& b : s) {
      b.p = {rng.unit(), rng.unit(), rng.unit()};
      b.w = weighted ? rng.uniform(0.0, 0.6) * rng.uniform(0.0, 0.6) : 0.0;
    }
    const auto cells = brute_force_regular_cells(s);
    EXPECT_TRUE(triangulates_the_hull(s, cells)) << "set " << set;
    const auto hidden = vertices_of_no_cell(s, cells);
    if (!weighted) {
      EXPECT_TRUE(hidden.empty()) << "an unweighted point is never redundant";
    }
    redundant_seen += static_cast<int>(hidden.size());
  }
  std::cerr << "redundant spheres seen: " << redundant_seen << "\n";
  EXPECT_GT(redundant_seen, 0) << "the weighted sets should exercise redundancy";
}

TEST(BruteForceRegular, CubeCornersWithEqualWeightsGiveOneTriangulation) {
  std::vector<WeightedPoint> s;
  for (int i = 0; i < 8; ++i)
    s.push_back({{static_cast<double>(i & 1), static_cast<double>((i >> 1) & 1),
                  static_cast<double>((i >> 2) & 1)},
                 0.5});
  const auto cells = brute_force_regular_cells(s);
  EXPECT_TRUE(triangulates_the_hull(s, cells));
  EXPECT_TRUE(cells.size() == 5 || cells.size() == 6) << cells.size();
  EXPECT_TRUE(vertices_of_no_cell(s, cells).empty());
}

TEST(BruteForceRegular, CentreOfACubeUnderBigCornerBallsIsRedundant) {
  // With unit cube corners of weight 1 and the centre of weight 0, the centre's power cell is
  // empty (the half-spaces of opposite corners are disjoint: their constants add up to 1/2).
  std::vector<WeightedPoint> s;
  for (int i = 0; i < 8; ++i)
    s.push_back({{static_cast<double>(i & 1), static_cast<double>((i >> 1) & 1),
                  static_cast<double>((i >> 2) & 1)},
                 1.0});
  s.push_back({{0.5, 0.5, 0.5}, 0.0});
  const auto cells = brute_force_regular_cells(s);
  EXPECT_TRUE(triangulates_the_hull(s, cells));
  EXPECT_EQ(vertices_of_no_cell(s, cells), std::vector<std::uint32_t>{8});
  // With a weight of 0 at the corners instead, the centre is a vertex of every cell.
  for (int i = 0; i < 8; ++i) s[static_cast<std::size_t>(i)].w = 0;
  const auto cells2 = brute_force_regular_cells(s);
  EXPECT_TRUE(triangulates_the_hull(s, cells2));
  EXPECT_EQ(cells2.size(), 12u);  // the centre coned to two triangles on each of six faces
}

TEST(BruteForceRegular, DegenerateGridIsStillATriangulation) {
  std::vector<WeightedPoint> s;
  for (int i = 0; i < 27; ++i)
    s.push_back(
        {{static_cast<double>(i % 3), static_cast<double>((i / 3) % 3), static_cast<double>(i / 9)},
         0.0});
  const auto cells = brute_force_regular_cells(s);
  EXPECT_TRUE(triangulates_the_hull(s, cells));
  EXPECT_TRUE(vertices_of_no_cell(s, cells).empty());
}

TEST(BruteForceRegular, CoplanarInputHasNoCells) {
  std::vector<WeightedPoint> s;
  for (int i = 0; i < 9; ++i)
    s.push_back({{static_cast<double>(i % 3), static_cast<double>(i / 3), 1.0}, 0.1 * i});
  EXPECT_TRUE(brute_force_regular_cells(s).empty());
}

}  // namespace
}  // namespace skinmesh::test
