// SPDX-License-Identifier: MIT
// Insertion orders (spatial_sort.hpp): every order is a permutation; input, random and BRIO
// behave as documented; the Hilbert order is a Hilbert curve.
//
// The curve is checked by its defining properties, not against a second implementation: on a
// regular 2^m grid spanning the bounding box, (a) consecutive points are face neighbours (grid
// distance exactly 1), and (b) for every level j the points of each aligned 2^j block are
// visited consecutively. A boustrophedon order has (a) without (b), Morton order (b) without
// (a); together they are the Hilbert curve's recursive construction. On random points the
// curve must shorten the insertion path a lot compared with a random order. Degenerate input
// (equal, coplanar, collinear, duplicated points; 1e-300 .. 1e300 scales; non-finite
// coordinates) must give a valid permutation, and the planar and linear curves where the
// header promises them.
//
// Seeds: point sets come from test::Rng (seed printed per test, SKINMESH_TEST_SEED overrides);
// the order seeds are fixed constants, because the properties hold for every seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "skinmesh/delaunay/spatial_sort.hpp"
#include "support/test_random.hpp"

namespace skinmesh::delaunay {
namespace {

using test::Rng;
using Order = std::vector<std::uint32_t>;

constexpr std::array<InsertionOrder, 4> kAllOrders = {
    InsertionOrder::kInput, InsertionOrder::kRandom, InsertionOrder::kHilbert,
    InsertionOrder::kBrioHilbert};

std::string_view name(InsertionOrder o) {
  switch (o) {
    case InsertionOrder::kInput:
      return "kInput";
    case InsertionOrder::kRandom:
      return "kRandom";
    case InsertionOrder::kHilbert:
      return "kHilbert";
    case InsertionOrder::kBrioHilbert:
      return "kBrioHilbert";
  }
  return "?";
}

::testing::AssertionResult is_permutation_of(const Order& order, std::size_t n) {
  if (order.size() != n) {
    return ::testing::AssertionFailure() << "size " << order.size() << ", expected " << n;
  }
  std::vector<char> seen(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (order[i] >= n) return ::testing::AssertionFailure() << "order[" << i << "] = " << order[i];
    if (seen[order[i]] != 0) {
      return ::testing::AssertionFailure() << "index " << order[i] << " twice (at " << i << ")";
    }
    seen[order[i]] = 1;
  }
  return ::testing::AssertionSuccess();
}

// The length of the polygonal path through the points in the given order (std::hypot: no
// overflow for coordinates up to 1e300).
double path_length(const std::vector<Point3>& pts, const Order& order) {
  double len = 0;
  for (std::size_t i = 1; i < order.size(); ++i) {
    const Vec3 d = pts[order[i]] - pts[order[i - 1]];
    len += std::hypot(d.x, d.y, d.z);
  }
  return len;
}

std::vector<Point3> uniform_points(Rng& rng, std::size_t n, const Point3& lo, const Point3& hi) {
  std::vector<Point3> pts(n);
  for (Point3& p : pts) {
    p = {rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z)};
  }
  return pts;
}

std::vector<Point3> unit_cube_points(Rng& rng, std::size_t n) {
  return uniform_points(rng, n, {0, 0, 0}, {1, 1, 1});
}

// ---- regular grids ---------------------------------------------------------------------------

// The dims[0] x dims[1] x dims[2] integer grid (each a power of two, or 1), mapped to space as
// origin + spacing * (i, j, l) with the grid axes sent to the space axes `axes`, listed in a
// random order (so that the input index cannot help the sort). cells[p] is point p's grid cell.
struct Grid {
  std::vector<Point3> points;
  std::vector<std::array<int, 3>> cells;
  std::array<int, 3> dims{};
};

Grid make_grid(Rng& rng, std::array<int, 3> dims, double spacing, const Point3& origin,
               std::array<int, 3> axes = {0, 1, 2}) {
  Grid g;
  g.dims = dims;
  for (int i = 0; i < dims[0]; ++i) {
    for (int j = 0; j < dims[1]; ++j) {
      for (int l = 0; l < dims[2]; ++l) g.cells.push_back({i, j, l});
    }
  }
  rng.shuffle(std::span<std::array<int, 3>>(g.cells));
  for (const auto& c : g.cells) {
    std::array<double, 3> x = {origin.x, origin.y, origin.z};
    for (std::size_t a = 0; a < 3; ++a) {
      x[static_cast<std::size_t>(axes[a])] += spacing * c[a];
    }
    g.points.push_back({x[0], x[1], x[2]});
  }
  return g;
}

int grid_distance(const std::array<int, 3>& a, const std::array<int, 3>& b) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

// The two defining properties of the Hilbert curve on a grid (see the file comment).
::testing::AssertionResult follows_hilbert_curve(const Grid& g, const Order& order) {
  if (!is_permutation_of(order, g.points.size())) return is_permutation_of(order, g.points.size());
  for (std::size_t i = 1; i < order.size(); ++i) {
    const auto& a = g.cells[order[i - 1]];
    const auto& b = g.cells[order[i]];
    if (grid_distance(a, b) != 1) {
      return ::testing::AssertionFailure()
             << "step " << i << ": (" << a[0] << "," << a[1] << "," << a[2] << ") -> (" << b[0]
             << "," << b[1] << "," << b[2] << ") is not a face neighbour";
    }
  }
  const int k = *std::max_element(g.dims.begin(), g.dims.end());
  for (int side = 2; side < k; side *= 2) {
    std::size_t blocks = 1;
    for (int d : g.dims) blocks *= static_cast<std::size_t>(std::max(1, d / side));
    auto block = [&](std::uint32_t p) {
      const auto& c = g.cells[p];
      return std::array<int, 3>{c[0] / side, c[1] / side, c[2] / side};
    };
    std::size_t changes = 0;
    for (std::size_t i = 1; i < order.size(); ++i) {
      changes += block(order[i]) != block(order[i - 1]) ? 1u : 0u;
    }
    if (changes != blocks - 1) {
      return ::testing::AssertionFailure() << "blocks of side " << side << " are entered "
                                           << changes + 1 << " times, expected " << blocks;
    }
  }
  return ::testing::AssertionSuccess();
}

// ---- BRIO rounds, as documented in spatial_sort.hpp -------------------------------------------

constexpr std::size_t kFirstRoundMax = 64;

// [begin, end) of each round, first round first.
std::vector<std::pair<std::size_t, std::size_t>> brio_rounds(std::size_t n) {
  std::vector<std::pair<std::size_t, std::size_t>> rounds;
  std::size_t end = n;
  while (end > kFirstRoundMax) {
    rounds.emplace_back(end / 2, end);
    end /= 2;
  }
  if (end > 0) rounds.emplace_back(0, end);
  std::reverse(rounds.begin(), rounds.end());
  return rounds;
}

// The elements of `order` that are members of `subset`, in `order`'s order.
Order restricted(const Order& order, const std::vector<char>& member) {
  Order out;
  for (std::uint32_t i : order) {
    if (member[i] != 0) out.push_back(i);
  }
  return out;
}

// ==== all orders ===============================================================================

TEST(SpatialSortOrder, EveryOrderIsAPermutation) {
  Rng rng;
  for (std::size_t n : {0u, 1u, 2u, 17u, 1000u, 100000u}) {
    const std::vector<Point3> pts = unit_cube_points(rng, n);
    for (InsertionOrder o : kAllOrders) {
      for (std::uint64_t seed : {0u, 1u, 12345u}) {
        EXPECT_TRUE(is_permutation_of(insertion_order(pts, o, seed), n))
            << name(o) << " n=" << n << " seed=" << seed;
      }
    }
  }
}

TEST(SpatialSortOrder, DeterministicForASeed) {
  Rng rng;
  const std::vector<Point3> pts = unit_cube_points(rng, 5000);
  for (InsertionOrder o : kAllOrders) {
    for (std::uint64_t seed : {0u, 7u, 0xfffffffu}) {
      EXPECT_EQ(insertion_order(pts, o, seed), insertion_order(pts, o, seed)) << name(o);
    }
  }
}

TEST(SpatialSortOrder, OnlyRandomAndBrioDependOnTheSeed) {
  Rng rng;
  const std::vector<Point3> pts = unit_cube_points(rng, 1000);
  for (InsertionOrder o : kAllOrders) {
    const Order a = insertion_order(pts, o, 1);
    const Order b = insertion_order(pts, o, 2);
    const Order c = insertion_order(pts, o, 0x9e3779b97f4a7c15ULL);
    if (o == InsertionOrder::kRandom || o == InsertionOrder::kBrioHilbert) {
      EXPECT_NE(a, b) << name(o);
      EXPECT_NE(a, c) << name(o);
      EXPECT_NE(b, c) << name(o);
    } else {
      EXPECT_EQ(a, b) << name(o);
      EXPECT_EQ(a, c) << name(o);
    }
  }
}

TEST(SpatialSortOrder, InputOrderIsTheIdentity) {
  Rng rng;
  for (std::size_t n : {0u, 1u, 17u, 1000u}) {
    Order expected(n);
    std::iota(expected.begin(), expected.end(), 0u);
    EXPECT_EQ(insertion_order(unit_cube_points(rng, n), InsertionOrder::kInput, 99), expected);
  }
}

// Every one of the 4! permutations of 4 points is about equally likely over 48,000 seeds
// (chi-square with 23 degrees of freedom: mean 23, 99.99th percentile about 57). An
// off-by-one Fisher-Yates (Sattolo's cycles only, or the naive swap with any position) fails
// this by far.
TEST(SpatialSortOrder, RandomOrderIsUniform) {
  const std::vector<Point3> pts(4);
  std::vector<int> count(256, 0);
  constexpr int kSeeds = 48000;
  for (int s = 0; s < kSeeds; ++s) {
    const Order o = insertion_order(pts, InsertionOrder::kRandom, static_cast<std::uint64_t>(s));
    ++count[o[0] * 64 + o[1] * 16 + o[2] * 4 + o[3]];
  }
  Order p = {0, 1, 2, 3};
  double chi2 = 0;
  int perms = 0;
  do {
    const double expected = kSeeds / 24.0;
    const double c = count[p[0] * 64 + p[1] * 16 + p[2] * 4 + p[3]];
    chi2 += (c - expected) * (c - expected) / expected;
    ++perms;
  } while (std::next_permutation(p.begin(), p.end()));
  EXPECT_EQ(perms, 24);
  std::printf("[ chi2     ] 4! permutations over %d seeds: chi2 = %.1f (23 dof)\n", kSeeds, chi2);
  EXPECT_LT(chi2, 57.0);
}

// The random order is a function of the seed alone: std::mt19937_64's output sequence is fixed
// by the standard and the index draw is written out (no std::uniform_int_distribution), so
// these values are the same with every compiler and standard library. A change here changes
// every stored or published run that used a seed. (The values were cross-checked against an
// independent Python transcription of mt19937_64, verified on the standard's 10000th output
// 9981545732273789042, and of the draw and the shuffle as documented.)
TEST(SpatialSortOrder, RandomOrderIsTheSameOnEveryPlatform) {
  const std::vector<Point3> pts(10);
  EXPECT_EQ(insertion_order(pts, InsertionOrder::kRandom, 0),
            (Order{6, 5, 9, 2, 7, 3, 4, 0, 8, 1}));
  EXPECT_EQ(insertion_order(pts, InsertionOrder::kRandom, 2024),
            (Order{9, 4, 1, 3, 5, 0, 8, 2, 7, 6}));
}

// ==== the Hilbert curve ========================================================================

// k x k x k grids, k = 2 .. 32, at unit, decimal, tiny and huge spacings, and one spanning
// almost the whole double range (its extent overflows, so the halved path is used); then one
// 64^3 grid.
TEST(HilbertOrder, GridNeighboursAreFaceAdjacent3d) {
  Rng rng;
  struct Placement {
    double spacing;
    Point3 origin;
  };
  const std::array<Placement, 6> placements = {{{1.0, {0, 0, 0}},
                                                {0.1, {-3.7, 12.25, 1e6}},
                                                {1e-300, {0, 0, 0}},
                                                {3e-301, {-1e-300, 1e-300, 0}},
                                                {1e300, {0, 0, 0}},
                                                {2e299, {-3e300, -3e300, -3e300}}}};
  for (int k = 2; k <= 32; k *= 2) {
    for (const Placement& pl : placements) {
      const Grid g = make_grid(rng, {k, k, k}, pl.spacing, pl.origin);
      const Order order = insertion_order(g.points, InsertionOrder::kHilbert);
      EXPECT_TRUE(follows_hilbert_curve(g, order)) << "k=" << k << " spacing=" << pl.spacing;
    }
    // The grid spanning [-1.5e308, 1.5e308]^3: max - min overflows.
    Grid g = make_grid(rng, {k, k, k}, 1.0, {});
    const double step = 2.0 / (k - 1);
    for (Point3& p : g.points) {
      p = {(p.x * step - 1) * 1.5e308, (p.y * step - 1) * 1.5e308, (p.z * step - 1) * 1.5e308};
    }
    EXPECT_TRUE(follows_hilbert_curve(g, insertion_order(g.points, InsertionOrder::kHilbert)))
        << "k=" << k << " spanning +-1.5e308";
  }
  // 64^3 = 262,144 points: deep enough for several levels of the radix sort.
  const Grid g = make_grid(rng, {64, 64, 64}, 1.0, {-7, 5, 0.5});
  EXPECT_TRUE(follows_hilbert_curve(g, insertion_order(g.points, InsertionOrder::kHilbert)));
}

// The curve depends on the points, not on the order they are given in: two listings of the
// same grid visit the cells in the same sequence.
TEST(HilbertOrder, GridCurveDoesNotDependOnTheInputOrder) {
  Rng rng;
  const Grid g1 = make_grid(rng, {16, 16, 16}, 1.0, {});
  const Grid g2 = make_grid(rng, {16, 16, 16}, 1.0, {});
  const Order o1 = insertion_order(g1.points, InsertionOrder::kHilbert);
  const Order o2 = insertion_order(g2.points, InsertionOrder::kHilbert);
  ASSERT_EQ(o1.size(), o2.size());
  for (std::size_t i = 0; i < o1.size(); ++i) {
    ASSERT_EQ(g1.cells[o1[i]], g2.cells[o2[i]]) << "at step " << i;
  }
  // The curve begins in a corner of the box (Skilling's curve starts at cell 0).
  EXPECT_EQ(g1.cells[o1.front()], (std::array<int, 3>{0, 0, 0}));
}

// Coplanar points in an axis-aligned plane (k x k grids, k = 2 .. 256): the box has zero extent
// on one axis, so the curve is the 2D Hilbert curve of the plane, and the grid properties hold
// within the plane. The same when the third coordinate varies by less than one 3D cell (2^-21
// of the extent).
TEST(HilbertOrder, AxisAlignedCoplanarGridFollowsThePlanarCurve) {
  Rng rng;
  const std::array<std::array<int, 3>, 3> axis_maps = {{{0, 1, 2}, {1, 2, 0}, {2, 0, 1}}};
  for (int k = 2; k <= 256; k *= 2) {
    for (const auto& axes : axis_maps) {
      Grid g = make_grid(rng, {k, k, 1}, 0.5, {3, -2, 7}, axes);
      EXPECT_TRUE(follows_hilbert_curve(g, insertion_order(g.points, InsertionOrder::kHilbert)))
          << "k=" << k << " normal axis " << axes[2];
      // Now the normal coordinate varies by up to 1e-7 of the extent (below 2^-21 = 4.8e-7).
      const double extent = 0.5 * (k - 1);
      for (Point3& p : g.points) {
        std::array<double, 3> x = {p.x, p.y, p.z};
        x[static_cast<std::size_t>(axes[2])] += rng.uniform(0, 1e-7 * extent);
        p = {x[0], x[1], x[2]};
      }
      EXPECT_TRUE(follows_hilbert_curve(g, insertion_order(g.points, InsertionOrder::kHilbert)))
          << "k=" << k << " nearly coplanar, normal axis " << axes[2];
    }
  }
}

// Collinear points on an axis-aligned line: the curve is the order along the line, for evenly
// spaced points (consecutive at distance 1) and for random distinct positions (sorted).
TEST(HilbertOrder, AxisAlignedCollinearPointsAreSortedAlongTheLine) {
  Rng rng;
  for (int axis = 0; axis < 3; ++axis) {
    std::array<int, 3> axes = {axis, (axis + 1) % 3, (axis + 2) % 3};
    const Grid g = make_grid(rng, {1024, 1, 1}, 0.25, {1, 2, 3}, axes);
    EXPECT_TRUE(follows_hilbert_curve(g, insertion_order(g.points, InsertionOrder::kHilbert)))
        << "axis " << axis;

    std::vector<Point3> pts(2000);
    for (Point3& p : pts) {
      std::array<double, 3> x = {-5, 6, 0.125};
      x[static_cast<std::size_t>(axis)] = rng.uniform(-1e3, 1e3);
      p = {x[0], x[1], x[2]};
    }
    const Order order = insertion_order(pts, InsertionOrder::kHilbert);
    ASSERT_TRUE(is_permutation_of(order, pts.size()));
    for (std::size_t i = 1; i < order.size(); ++i) {
      ASSERT_LT(pts[order[i - 1]][axis], pts[order[i]][axis]) << "axis " << axis << " step " << i;
    }
  }
}

// For random points the curve order is far shorter than a random order: about n^(2/3) against
// n (the mean step of a random order in the unit cube is 0.66). Also on an elongated box and a
// thin slab (which keeps all three axes: its thickness is above one cell).
TEST(HilbertOrder, PathIsMuchShorterThanRandomOrder) {
  Rng rng;
  struct Box {
    const char* what;
    Point3 hi;
  };
  for (const Box& box : {Box{"unit cube", {1, 1, 1}}, Box{"100 x 1 x 1", {100, 1, 1}},
                         Box{"slab 1 x 1 x 1e-4", {1, 1, 1e-4}}}) {
    const std::vector<Point3> pts = uniform_points(rng, 100000, {0, 0, 0}, box.hi);
    const double hilbert = path_length(pts, insertion_order(pts, InsertionOrder::kHilbert));
    const double random = path_length(pts, insertion_order(pts, InsertionOrder::kRandom, 3));
    const double ratio = hilbert / random;
    std::printf("[ path     ] %s, 1e5 points: Hilbert / random path length = %.4f\n", box.what,
                ratio);
    EXPECT_LT(ratio, 0.25) << box.what;
  }
}

// Skew planes and lines (not axis-aligned, so the box is full-dimensional): the 3D curve is
// used; the order must still be valid and coherent.
TEST(HilbertOrder, SkewCoplanarAndCollinearPointsGiveCoherentOrders) {
  Rng rng;
  std::vector<Point3> plane(20000), line(20000);
  for (Point3& p : plane) {
    const double s = rng.unit(), t = rng.unit();
    p = {s, t, 1 - s - t};
  }
  for (Point3& p : line) {
    const double s = rng.uniform(-1, 1);
    p = {1 + s, 2 - 3 * s, 0.5 * s};
  }
  for (const auto* pts : {&plane, &line}) {
    const Order h = insertion_order(*pts, InsertionOrder::kHilbert);
    ASSERT_TRUE(is_permutation_of(h, pts->size()));
    const double ratio =
        path_length(*pts, h) / path_length(*pts, insertion_order(*pts, InsertionOrder::kRandom));
    std::printf("[ path     ] skew %s: Hilbert / random = %.4f\n", pts == &plane ? "plane" : "line",
                ratio);
    EXPECT_LT(ratio, 0.25);
  }
}

// Scaling by a power of two is exact in floating point, and the order depends only on the
// positions relative to the box, so it does not change at all, down to 2^-996 (1.5e-300) and up
// to 2^996 (6.7e299). Decimal scales 1e-300 and 1e300 round, but keep the order coherent.
TEST(HilbertOrder, ScaleInvariantFromTinyToHuge) {
  Rng rng;
  const std::vector<Point3> pts = uniform_points(rng, 20000, {-1, -1, -1}, {1, 1, 1});
  const Order base = insertion_order(pts, InsertionOrder::kHilbert);
  const Order brio_base = insertion_order(pts, InsertionOrder::kBrioHilbert, 5);
  for (int e : {-1000, -996, -500, -3, 5, 500, 996, 1000}) {
    const double s = std::ldexp(1.0, e);
    std::vector<Point3> scaled = pts;
    for (Point3& p : scaled) p = {p.x * s, p.y * s, p.z * s};
    EXPECT_EQ(insertion_order(scaled, InsertionOrder::kHilbert), base) << "2^" << e;
    EXPECT_EQ(insertion_order(scaled, InsertionOrder::kBrioHilbert, 5), brio_base) << "2^" << e;
  }
  const double random = path_length(pts, insertion_order(pts, InsertionOrder::kRandom));
  for (double s : {1e-300, 1e300}) {
    std::vector<Point3> scaled = pts;
    for (Point3& p : scaled) p = {p.x * s, p.y * s, p.z * s};
    const Order h = insertion_order(scaled, InsertionOrder::kHilbert);
    ASSERT_TRUE(is_permutation_of(h, pts.size()));
    // Measured on the unscaled points, so the path length is comparable.
    EXPECT_LT(path_length(pts, h) / random, 0.25) << "scale " << s;
  }
}

// ==== degenerate input =========================================================================

TEST(SpatialSortDegenerate, EmptyOneAndTwoPoints) {
  for (InsertionOrder o : kAllOrders) {
    EXPECT_TRUE(insertion_order({}, o, 3).empty()) << name(o);
    const std::vector<Point3> one = {{1, 2, 3}};
    EXPECT_EQ(insertion_order(one, o, 3), Order{0}) << name(o);
    const std::vector<Point3> two = {{1, 2, 3}, {-1, 0, 0}};
    EXPECT_TRUE(is_permutation_of(insertion_order(two, o, 3), 2)) << name(o);
  }
}

// All points equal: the box is a point, every key the same, so kHilbert is the input order and
// each BRIO round holds its shuffled members in increasing index order.
TEST(SpatialSortDegenerate, AllPointsEqual) {
  for (const Point3 p : {Point3{0, 0, 0}, Point3{1e300, -1e-300, 5}}) {
    const std::vector<Point3> pts(1000, p);
    Order id(pts.size());
    std::iota(id.begin(), id.end(), 0u);
    EXPECT_EQ(insertion_order(pts, InsertionOrder::kHilbert), id);
    const Order brio = insertion_order(pts, InsertionOrder::kBrioHilbert, 11);
    Order expected = insertion_order(pts, InsertionOrder::kRandom, 11);
    for (const auto& [b, e] : brio_rounds(pts.size())) {
      std::sort(expected.begin() + static_cast<std::ptrdiff_t>(b),
                expected.begin() + static_cast<std::ptrdiff_t>(e));
    }
    EXPECT_EQ(brio, expected);
  }
}

// Every grid point twice (the copies far apart in the input): copies are consecutive, lower
// index first, and the distinct points still follow the curve.
TEST(SpatialSortDegenerate, DuplicatesAreConsecutiveInIndexOrder) {
  Rng rng;
  Grid g = make_grid(rng, {8, 8, 8}, 1.0, {});
  const std::size_t m = g.points.size();
  for (std::size_t i = 0; i < m; ++i) {
    g.points.push_back(g.points[i]);
    g.cells.push_back(g.cells[i]);
  }
  const Order order = insertion_order(g.points, InsertionOrder::kHilbert);
  ASSERT_TRUE(is_permutation_of(order, 2 * m));
  Order firsts;
  for (std::size_t i = 0; i < order.size(); i += 2) {
    EXPECT_LT(order[i], m) << "step " << i;
    EXPECT_EQ(order[i + 1], order[i] + m) << "step " << i;
    firsts.push_back(order[i]);
  }
  Grid distinct = g;
  distinct.points.resize(m);
  distinct.cells.resize(m);
  EXPECT_TRUE(follows_hilbert_curve(distinct, firsts));
  for (InsertionOrder o : kAllOrders) {
    EXPECT_TRUE(is_permutation_of(insertion_order(g.points, o, 4), 2 * m)) << name(o);
  }
}

// Three distinct points, 30,000 copies each, interleaved in the input: long runs of equal keys
// (the radix sort's last resort, ties by index). Each point's copies form one run in increasing
// index order.
TEST(SpatialSortDegenerate, ManyCopiesOfFewPoints) {
  const std::array<Point3, 3> distinct = {{{0, 0, 0}, {1, 1, 1}, {0.25, 0.75, 0.5}}};
  std::vector<Point3> pts;
  for (int i = 0; i < 90000; ++i) pts.push_back(distinct[static_cast<std::size_t>(i % 3)]);
  const Order order = insertion_order(pts, InsertionOrder::kHilbert);
  ASSERT_TRUE(is_permutation_of(order, pts.size()));
  for (std::size_t run = 0; run < 3; ++run) {
    const std::uint32_t first = order[run * 30000];
    for (std::size_t i = 0; i < 30000; ++i) {
      ASSERT_EQ(order[run * 30000 + i], first + 3 * i) << "run " << run << " element " << i;
    }
  }
  for (InsertionOrder o : kAllOrders) {
    EXPECT_TRUE(is_permutation_of(insertion_order(pts, o, 6), pts.size())) << name(o);
  }
}

// Coplanar and collinear sets, on and off the axes, duplicated: every order valid.
TEST(SpatialSortDegenerate, CoplanarAndCollinearSetsGiveValidOrders) {
  Rng rng;
  std::vector<std::vector<Point3>> sets;
  sets.push_back(uniform_points(rng, 3000, {0, 0, 5}, {1, 1, 5}));     // plane z = 5
  sets.push_back(uniform_points(rng, 3000, {2, -1, 0}, {2, 1, 7}));    // plane x = 2
  sets.push_back(uniform_points(rng, 3000, {0, 3, 3}, {1e-3, 3, 3}));  // line along x
  std::vector<Point3> skew;
  for (int i = 0; i < 3000; ++i) {
    const double s = rng.uniform(0, 1);
    skew.push_back({s, s, s});  // the box's diagonal
  }
  sets.push_back(skew);
  std::vector<Point3> dup = sets[0];
  dup.insert(dup.end(), sets[0].begin(), sets[0].begin() + 1000);
  sets.push_back(dup);
  for (std::size_t s = 0; s < sets.size(); ++s) {
    for (InsertionOrder o : kAllOrders) {
      EXPECT_TRUE(is_permutation_of(insertion_order(sets[s], o, 8), sets[s].size()))
          << name(o) << " set " << s;
    }
  }
}

// Magnitudes from subnormal to DBL_MAX in one set, and two clusters 1e-300 and 1e300 apart:
// valid orders; the tiny cluster falls into one cell of the huge box, so it is one run.
TEST(SpatialSortDegenerate, ExtremeMagnitudes) {
  Rng rng;
  constexpr double kMax = std::numeric_limits<double>::max();
  constexpr double kSub = std::numeric_limits<double>::denorm_min();
  std::vector<Point3> wild = {{kMax, -kMax, 0}, {-kMax, kMax, kSub}, {kSub, -kSub, 1e-310}};
  for (int i = 0; i < 2000; ++i) wild.push_back(test::wide_point(rng, -300, 300));
  for (InsertionOrder o : kAllOrders) {
    EXPECT_TRUE(is_permutation_of(insertion_order(wild, o, 1), wild.size())) << name(o);
  }
  // Subnormal extents: 1 / extent would overflow.
  std::vector<Point3> subnormal;
  for (int i = 0; i < 500; ++i) {
    subnormal.push_back({kSub * rng.uniform_int(0, 1000), kSub * rng.uniform_int(0, 1000),
                         kSub * rng.uniform_int(0, 1000)});
  }
  for (InsertionOrder o : kAllOrders) {
    EXPECT_TRUE(is_permutation_of(insertion_order(subnormal, o, 1), subnormal.size())) << name(o);
  }

  std::vector<Point3> clusters = uniform_points(rng, 1000, {0, 0, 0}, {1e-300, 1e-300, 1e-300});
  const std::vector<Point3> big =
      uniform_points(rng, 1000, {-1e300, -1e300, -1e300}, {1e300, 1e300, 1e300});
  clusters.insert(clusters.end(), big.begin(), big.end());
  const Order order = insertion_order(clusters, InsertionOrder::kHilbert);
  ASSERT_TRUE(is_permutation_of(order, clusters.size()));
  int runs = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (order[i] < 1000 && (i == 0 || order[i - 1] >= 1000)) ++runs;
  }
  EXPECT_EQ(runs, 1);
}

// Non-finite coordinates are a precondition violation: no crash, a valid permutation, and the
// documented placement (NaN and -inf at the low end of their axis, +inf at the high end; the box
// is that of the finite coordinates). On a 4^3 grid on [0, 3]^3, (NaN, NaN, NaN) shares the
// cell of (0, 0, 0) and (+inf, +inf, +inf) the cell of (3, 3, 3), so each sits next to it.
TEST(SpatialSortDegenerate, NonFiniteCoordinatesDoNotCrash) {
  Rng rng;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Grid g = make_grid(rng, {4, 4, 4}, 1.0, {});
  const auto n = static_cast<std::uint32_t>(g.points.size());
  g.points.push_back({kNaN, kNaN, kNaN});
  g.points.push_back({kInf, kInf, kInf});
  g.points.push_back({-kInf, kNaN, 1.5});
  g.points.push_back({kNaN, 2, kInf});
  const Order order = insertion_order(g.points, InsertionOrder::kHilbert);
  ASSERT_TRUE(is_permutation_of(order, g.points.size()));
  auto position = [&](std::uint32_t idx) {
    return std::find(order.begin(), order.end(), idx) - order.begin();
  };
  auto grid_index = [&](std::array<int, 3> c) {
    return static_cast<std::uint32_t>(std::find(g.cells.begin(), g.cells.end(), c) -
                                      g.cells.begin());
  };
  EXPECT_EQ(std::abs(position(n) - position(grid_index({0, 0, 0}))), 1);
  EXPECT_EQ(std::abs(position(n + 1) - position(grid_index({3, 3, 3}))), 1);

  std::vector<Point3> all_bad = {{kNaN, kNaN, kNaN}, {kInf, -kInf, kNaN}, {kNaN, 0, 0}};
  for (InsertionOrder o : kAllOrders) {
    EXPECT_TRUE(is_permutation_of(insertion_order(g.points, o, 2), g.points.size())) << name(o);
    EXPECT_TRUE(is_permutation_of(insertion_order(all_bad, o, 2), all_bad.size())) << name(o);
  }
}

// ==== BRIO =====================================================================================

// The documented round sizes: the last round ceil(n/2), each earlier one ceil of half of what
// is left, a first round of at most 64 (and at least 33 when n > 64).
TEST(BrioOrder, RoundSizesFollowTheHalvingScheme) {
  auto sizes = [](std::size_t n) {
    std::vector<std::size_t> s;
    for (const auto& [b, e] : brio_rounds(n)) s.push_back(e - b);
    return s;
  };
  EXPECT_EQ(sizes(0), std::vector<std::size_t>{});
  EXPECT_EQ(sizes(64), std::vector<std::size_t>{64});
  EXPECT_EQ(sizes(65), (std::vector<std::size_t>{32, 33}));
  EXPECT_EQ(sizes(1000), (std::vector<std::size_t>{62, 63, 125, 250, 500}));
  for (std::size_t n : {100u, 129u, 1000u, 4097u, 100000u, 1000001u}) {
    const auto r = brio_rounds(n);
    EXPECT_EQ(r.front().first, 0u);
    EXPECT_EQ(r.back().second, n);
    EXPECT_EQ(r.back().second - r.back().first, (n + 1) / 2);
    EXPECT_LE(r.front().second, kFirstRoundMax);
    EXPECT_GT(r.front().second, kFirstRoundMax / 2);
    for (std::size_t i = 1; i < r.size(); ++i) {
      EXPECT_EQ(r[i].first, r[i - 1].second);
      const std::size_t left = r[i].second;  // what remains when round i is taken
      EXPECT_EQ(r[i].second - r[i].first, (left + 1) / 2);
    }
  }
}

// Each round is the same set of points as the same positions of the random order with the same
// seed (the rounds are the shuffle cut at the documented sizes), and within it the points follow
// the Hilbert curve of the box of all points: the round is the kHilbert order of all points
// restricted to the round's members (both sort by the same key, ties by index).
TEST(BrioOrder, EachRoundIsTheShuffleSortedAlongTheCurve) {
  Rng rng;
  for (std::size_t n : {1u, 17u, 64u, 65u, 100u, 1000u, 100000u}) {
    const std::vector<Point3> pts = unit_cube_points(rng, n);
    const Order hilbert = insertion_order(pts, InsertionOrder::kHilbert);
    for (std::uint64_t seed : {0u, 42u}) {
      const Order brio = insertion_order(pts, InsertionOrder::kBrioHilbert, seed);
      const Order random = insertion_order(pts, InsertionOrder::kRandom, seed);
      ASSERT_TRUE(is_permutation_of(brio, n));
      for (const auto& [b, e] : brio_rounds(n)) {
        const auto first = static_cast<std::ptrdiff_t>(b), last = static_cast<std::ptrdiff_t>(e);
        const Order round(brio.begin() + first, brio.begin() + last);
        std::vector<char> member(n, 0);
        for (auto it = random.begin() + first; it != random.begin() + last; ++it) member[*it] = 1;
        Order sorted_round = round, sorted_random(random.begin() + first, random.begin() + last);
        std::sort(sorted_round.begin(), sorted_round.end());
        std::sort(sorted_random.begin(), sorted_random.end());
        EXPECT_EQ(sorted_round, sorted_random) << "n=" << n << " round [" << b << ", " << e << ")";
        EXPECT_EQ(round, restricted(hilbert, member))
            << "n=" << n << " round [" << b << ", " << e << ") is not in curve order";
      }
    }
  }
}

// Locality within the last round (half of 1e5 random points): far shorter than the same points
// in random order; and the whole BRIO order far shorter than a random order.
TEST(BrioOrder, RoundsAreSpatiallyCoherent) {
  Rng rng;
  const std::vector<Point3> pts = unit_cube_points(rng, 100000);
  const Order brio = insertion_order(pts, InsertionOrder::kBrioHilbert, 17);
  const Order random = insertion_order(pts, InsertionOrder::kRandom, 17);
  const auto [b, e] = brio_rounds(pts.size()).back();
  const Order last_brio(brio.begin() + static_cast<std::ptrdiff_t>(b), brio.end());
  const Order last_random(random.begin() + static_cast<std::ptrdiff_t>(b), random.end());
  const double last_ratio = path_length(pts, last_brio) / path_length(pts, last_random);
  const double whole_ratio = path_length(pts, brio) / path_length(pts, random);
  std::printf("[ path     ] BRIO last round (%zu points) / same points shuffled = %.4f\n", e - b,
              last_ratio);
  std::printf("[ path     ] BRIO whole order / random order = %.4f\n", whole_ratio);
  EXPECT_LT(last_ratio, 0.25);
  EXPECT_LT(whole_ratio, 0.25);
}

// On a grid the last round is a random half of the cells: not a grid, but every step of it
// stays short (within a few cells), which a random order never does.
TEST(BrioOrder, LastRoundOnAGridTakesShortSteps) {
  Rng rng;
  const Grid g = make_grid(rng, {32, 32, 32}, 1.0, {});
  const Order brio = insertion_order(g.points, InsertionOrder::kBrioHilbert, 3);
  const auto [b, e] = brio_rounds(g.points.size()).back();
  double mean = 0;
  for (std::size_t i = b + 1; i < e; ++i) {
    mean += grid_distance(g.cells[brio[i - 1]], g.cells[brio[i]]);
  }
  mean /= static_cast<double>(e - b - 1);
  std::printf("[ steps    ] BRIO last round on a 32^3 grid: mean grid step %.3f\n", mean);
  EXPECT_LT(mean, 3.0);  // a random order's mean step is 3 * 32 / 3 = 32
}

}  // namespace
}  // namespace skinmesh::delaunay
