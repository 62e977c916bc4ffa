// SPDX-License-Identifier: MIT
// The two exact oracles of the alpha complex tests -- the power-cell minimum (birth values) and
// GF(2) homology (Betti numbers) -- are checked here before anything is compared with them.
//
// Power cells. Hand-derived values (one sphere, two spheres, an edge attached by a third
// sphere, an empty edge, a redundant sphere, coincident and coplanar centres), a loose
// cross-check against dense double sampling of the cell, and exact properties on random input
// that together pin the minimum down by induction on the codimension:
//   * on the flat of X the power is w_X + |x - z_X|^2, so the minimum is >= w_X, with equality
//     exactly when the orthocentre z_X (from the independent gmp_oracle) lies in nu_X;
//   * otherwise the minimum is on the relative boundary of nu_X, i.e. it is the smallest birth
//     of the cofaces one dimension up;
//   * the returned argmin is a point of nu_X with the returned power;
//   * non-empty cells are exactly the simplices of the brute-force regular triangulation.
// A tetrahedron's cell is at most a point, its orthocentre, so the recursion bottoms out there.
//
// Homology. Complexes whose Betti numbers are known (sphere, ball, circle, two tori, the
// projective plane, where GF(2) differs from the rationals), malformed input, and random
// subcomplexes of a triangulated cube against union-find for b0 and the bounded components of
// the complement for b2 (Alexander duality), b1 following from the Euler characteristic.
#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/brute_force_regular.hpp"
#include "support/gmp_oracle.hpp"
#include "support/power_cell_oracle.hpp"
#include "support/test_random.hpp"
#include "support/z2_homology.hpp"

namespace skinmesh::test {
namespace {

using oracle::power_cell_min;
using oracle::PowerCellMin;
using Ids = std::vector<std::uint32_t>;
using QVec = std::array<mpq_class, 3>;

// ---- power-cell helpers -----------------------------------------------------------------------

WeightedPoint wp(double x, double y, double z, double w) { return {{x, y, z}, w}; }

mpq_class frac(long num, long den) { return mpq_class(num) / mpq_class(den); }

QVec exact(const Point3& p) { return {mpq_class(p.x), mpq_class(p.y), mpq_class(p.z)}; }

QVec qpoint(double x, double y, double z) { return exact(Point3{x, y, z}); }

mpq_class power(const QVec& x, const WeightedPoint& b) {
  const QVec z = exact(b.p);
  mpq_class s = -mpq_class(b.w);
  for (std::size_t d = 0; d < 3; ++d) s += (x[d] - z[d]) * (x[d] - z[d]);
  return s;
}

std::string text(const Ids& x) {
  std::string s = "{";
  for (std::size_t i = 0; i < x.size(); ++i) s += (i ? ", " : "") + std::to_string(x[i]);
  return s + "}";
}

// All subsets of {0..n-1} with k elements, increasing.
std::vector<Ids> subsets(std::uint32_t n, std::size_t k) {
  std::vector<Ids> out;
  Ids cur;
  const auto rec = [&](const auto& self, std::uint32_t next) -> void {
    if (cur.size() == k) {
      out.push_back(cur);
      return;
    }
    for (std::uint32_t v = next; v < n; ++v) {
      cur.push_back(v);
      self(self, v + 1);
      cur.pop_back();
    }
  };
  rec(rec, 0);
  return out;
}

std::vector<WeightedPoint> pick(std::span<const WeightedPoint> s, const Ids& x) {
  std::vector<WeightedPoint> out;
  for (const std::uint32_t i : x) out.push_back(s[i]);
  return out;
}

// The smallest orthosphere by a direct double solve: x = z_0 + sum t_j e_j, e_j = z_j - z_0,
// with 2 (x - z_0).e_j = |e_j|^2 - w_j + w_0 (equal powers), by Gaussian elimination with
// partial pivoting.
struct DoubleOrtho {
  Point3 centre;
  double weight = 0;
};
DoubleOrtho double_orthosphere(std::span<const WeightedPoint> s) {
  const std::size_t m = s.size() - 1;
  std::array<Vec3, 3> e{};
  for (std::size_t j = 0; j < m; ++j) e[j] = s[j + 1].p - s[0].p;
  std::array<std::array<double, 4>, 3> g{};
  for (std::size_t j = 0; j < m; ++j) {
    for (std::size_t k = 0; k < m; ++k) g[j][k] = 2 * dot(e[j], e[k]);
    g[j][m] = dot(e[j], e[j]) - s[j + 1].w + s[0].w;
  }
  for (std::size_t c = 0; c < m; ++c) {
    std::size_t piv = c;
    for (std::size_t r = c + 1; r < m; ++r) {
      if (std::abs(g[r][c]) > std::abs(g[piv][c])) piv = r;
    }
    std::swap(g[piv], g[c]);
    for (std::size_t r = 0; r < m; ++r) {
      if (r == c) continue;
      const double f = g[r][c] / g[c][c];
      for (std::size_t k = c; k <= m; ++k) g[r][k] -= f * g[c][k];
    }
  }
  Point3 x = s[0].p;
  for (std::size_t j = 0; j < m; ++j) x = x + (g[j][m] / g[j][j]) * e[j];
  return {x, squared_distance(x, s[0].p) - s[0].w};
}

Vec3 unit(Vec3 v) { return v / norm(v); }

// An orthonormal basis of the directions of X's flat (orthogonal to every z_j - z_0).
std::vector<Vec3> flat_directions(std::span<const WeightedPoint> s) {
  const Vec3 ex{1, 0, 0}, ey{0, 1, 0}, ez{0, 0, 1};
  switch (s.size()) {
    case 1:
      return {ex, ey, ez};
    case 2: {
      const Vec3 e = unit(s[1].p - s[0].p);
      const Vec3 axis = std::abs(e.x) <= std::abs(e.y) && std::abs(e.x) <= std::abs(e.z) ? ex
                        : std::abs(e.y) <= std::abs(e.z)                                 ? ey
                                                                                         : ez;
      const Vec3 u = unit(cross(e, axis));
      return {u, cross(e, u)};
    }
    case 3:
      return {unit(cross(s[1].p - s[0].p, s[2].p - s[0].p))};
    default:
      return {};
  }
}

// The smallest pi(x, b_X) over points of X's flat (origin + span of dirs) that are inside the
// cell in double with a margin, found on a grid that is refined around its best point. Each
// constraint is evaluated in its affine form 2 (x - z_0).(z_k - z_0) - c_k (differences of
// large powers would cancel), and must hold with a margin above its rounding error, so that no
// point outside the exact cell is admitted: a sample can never legitimately beat the exact
// minimum, and the refinement makes it approach it from above.
struct Sampled {
  bool found = false;
  double min = 0;
  long first_round_hits = 0;
};
Sampled sampled_min(std::span<const WeightedPoint> s, const Ids& x, Point3 origin,
                    const std::vector<Vec3>& dirs, double radius) {
  std::vector<bool> in_x(s.size(), false);
  for (const std::uint32_t i : x) in_x[i] = true;
  const std::size_t dim = dirs.size();
  const int per_axis = dim == 3 ? 41 : (dim == 2 ? 201 : (dim == 1 ? 2001 : 1));
  std::vector<double> centre(dim, 0.0), best_param(dim, 0.0), param(dim, 0.0);
  Sampled out;
  double r = radius;
  for (int round = 0; round < 80; ++round) {
    const double h = per_axis > 1 ? 2 * r / static_cast<double>(per_axis - 1) : 0;
    std::vector<int> idx(dim, 0);
    while (true) {
      Point3 p = origin;
      for (std::size_t d = 0; d < dim; ++d) {
        param[d] = centre[d] - r + h * static_cast<double>(idx[d]);
        p = p + param[d] * dirs[d];
      }
      const WeightedPoint& b0 = s[x[0]];
      const double value = power_distance(p, b0);
      bool inside = true;
      for (std::size_t k = 0; k < s.size() && inside; ++k) {
        if (in_x[k]) continue;
        const Vec3 e = s[k].p - b0.p;
        const double lin = 2 * dot(p - b0.p, e);
        const double c = dot(e, e) - s[k].w + b0.w;
        const double margin = 1e-13 * (1 + std::abs(lin) + std::abs(c));
        inside = lin - c <= -margin;
      }
      if (inside) {
        if (round == 0) ++out.first_round_hits;
        if (!out.found || value < out.min) {
          out.found = true;
          out.min = value;
          best_param = param;
        }
      }
      std::size_t d = 0;
      while (d < dim && ++idx[d] == per_axis) idx[d++] = 0;
      if (d == dim) break;
    }
    if (!out.found || dim == 0 || h < 1e-9) break;
    centre = best_param;
    // The next window must still hold the true minimiser. Near an acute corner of the cell the
    // best grid point can be many steps from the corner, so the window is kept wide where the
    // grid is fine enough to afford it (one and two dimensions; a vertex cell is met at its
    // centre or on a face far more often than at a corner, and a 3D grid is costly).
    r = (dim == 3 ? 6 : 40) * h;
  }
  return out;
}

// Random spheres in general position: centres in [0, 4]^3, weights in [w_lo, w_hi].
std::vector<WeightedPoint> random_spheres(Rng& rng, std::size_t n, double w_lo, double w_hi) {
  std::vector<WeightedPoint> s;
  for (std::size_t i = 0; i < n; ++i) s.push_back(uniform_weighted(rng, 0, 4, w_lo, w_hi));
  return s;
}

// The same, redrawn until every orthocentre of 2..4 of them is within `reach` of the box:
// nearly collinear or coplanar centres put it far away, where double sampling of a flat cannot
// be trusted (the exact tests take such input; the sampling cross-check does not).
std::vector<WeightedPoint> well_conditioned_spheres(Rng& rng, std::size_t n, double w_lo,
                                                    double w_hi, double reach) {
  while (true) {
    const std::vector<WeightedPoint> s = random_spheres(rng, n, w_lo, w_hi);
    bool ok = true;
    for (std::size_t k = 2; k <= 4 && ok; ++k) {
      for (const Ids& x : subsets(static_cast<std::uint32_t>(n), k)) {
        const Point3 c = double_orthosphere(pick(s, x)).centre;
        ok = ok && std::abs(c.x - 2) <= reach && std::abs(c.y - 2) <= reach &&
             std::abs(c.z - 2) <= reach;
      }
    }
    if (ok) return s;
  }
}

// ---- power cells: hand-derived facts ----------------------------------------------------------

TEST(PowerCellOracle, OneSphereCellIsSpaceAndMinimumIsMinusWeight) {
  for (const double w : {2.5, 0.0, -0.75}) {
    const std::vector<WeightedPoint> s = {wp(1, 2, 3, w)};
    const PowerCellMin m = power_cell_min(s, Ids{0});
    ASSERT_FALSE(m.empty);
    EXPECT_EQ(m.min_power, -mpq_class(w));
    EXPECT_EQ(m.argmin, qpoint(1, 2, 3));
    ASSERT_TRUE(oracle::birth(s, Ids{0}).has_value());
    EXPECT_EQ(*oracle::birth(s, Ids{0}), -mpq_class(w));
    // An imaginary sphere (w < 0) is not in the union of the balls until alpha reaches -w.
    EXPECT_EQ(oracle::meets_union(s, Ids{0}), w >= 0);
    EXPECT_TRUE(oracle::in_alpha_complex(s, Ids{0}, -mpq_class(w)));
    EXPECT_FALSE(oracle::in_alpha_complex(s, Ids{0}, -mpq_class(w) - frac(1, 1000)));
  }
}

// Two spheres of radius r at distance d: the bisector plane is the edge's cell, its closest
// point to either centre is the midpoint, at power (d/2)^2 - r^2.
TEST(PowerCellOracle, TwoEqualSpheresEdgeIsBornAtQuarterSquaredDistanceMinusWeight) {
  // Offsets with integer lengths (3, 7, 9, 1), so d^2 is known exactly in any direction.
  const std::array<std::array<double, 4>, 4> dirs = {
      {{1, 2, 2, 3}, {2, 3, 6, 7}, {1, 4, 8, 9}, {0, 0, -1, 1}}};
  for (const auto& dir : dirs) {
    for (const double scale : {1.0, 0.125, 3.0}) {
      for (const double r : {0.5, 2.0, 3.0}) {
        const Point3 a{0.5, -1.25, 4};
        const Point3 b{a.x + scale * dir[0], a.y + scale * dir[1], a.z + scale * dir[2]};
        const std::vector<WeightedPoint> s = {{a, r * r}, {b, r * r}};
        const mpq_class d = mpq_class(scale) * mpq_class(dir[3]);
        const PowerCellMin m = power_cell_min(s, Ids{0, 1});
        ASSERT_FALSE(m.empty);
        EXPECT_EQ(m.min_power, d * d / 4 - mpq_class(r) * mpq_class(r));
        const QVec qa = exact(a), qb = exact(b);
        for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(m.argmin[k], (qa[k] + qb[k]) / 2);
        // The balls meet iff d <= 2r; tangent balls (d == 2r) meet, the balls being closed.
        EXPECT_EQ(oracle::meets_union(s, Ids{0, 1}), d <= 2 * mpq_class(r));
        // Each vertex cell is a half-space containing its own centre.
        EXPECT_EQ(*oracle::birth(s, Ids{0}), -mpq_class(r * r));
        EXPECT_EQ(*oracle::birth(s, Ids{1}), -mpq_class(r * r));
      }
    }
  }
  // Tangent exactly: d = 2, r = 1, minimum 0.
  const std::vector<WeightedPoint> t = {wp(0, 0, 0, 1), wp(2, 0, 0, 1)};
  EXPECT_EQ(*oracle::birth(t, Ids{1, 0}), 0);
  EXPECT_TRUE(oracle::meets_union(t, Ids{1, 0}));
}

// (0,0,0; 0) and (1,0,0; 4): equal powers x^2 = (x - 1)^2 - 4 on the plane x = -3/2, outside
// the segment; with no other sphere the whole plane is the cell, and its closest point to the
// origin is (-3/2, 0, 0), power 9/4.
TEST(PowerCellOracle, UnequalWeightsEdgeWithOrthocentreOutsideTheSegment) {
  const std::vector<WeightedPoint> s = {wp(0, 0, 0, 0), wp(1, 0, 0, 4)};
  const PowerCellMin m = power_cell_min(s, Ids{0, 1});
  ASSERT_FALSE(m.empty);
  EXPECT_EQ(m.min_power, frac(9, 4));
  EXPECT_EQ(m.argmin, qpoint(-1.5, 0, 0));
  EXPECT_EQ(*oracle::birth(s, Ids{1, 0}), frac(9, 4));
}

// A third sphere c = (-3/2, 1, 0; 0) takes the orthocentre of the edge above: on the plane
// x = -3/2, pi_a = 9/4 + y^2 + z^2 <= pi_c = (y - 1)^2 + z^2 iff y <= -5/8. The edge is
// attached; its minimum is at (-3/2, -5/8, 0), power 9/4 + 25/64 = 169/64, which is also the
// orthocentre of the triangle (the cell of the triangle is the line x = -3/2, y = -5/8).
TEST(PowerCellOracle, ThirdSphereAttachesTheEdgeAndSamplingAgrees) {
  const std::vector<WeightedPoint> s = {wp(0, 0, 0, 0), wp(1, 0, 0, 4), wp(-1.5, 1, 0, 0)};
  const PowerCellMin edge = power_cell_min(s, Ids{0, 1});
  ASSERT_FALSE(edge.empty);
  EXPECT_EQ(edge.min_power, frac(169, 64));
  EXPECT_EQ(edge.argmin, qpoint(-1.5, -0.625, 0));
  const PowerCellMin tri = power_cell_min(s, Ids{0, 1, 2});
  ASSERT_FALSE(tri.empty);
  EXPECT_EQ(tri.min_power, frac(169, 64));
  EXPECT_EQ(tri.argmin, qpoint(-1.5, -0.625, 0));
  const Sampled sm = sampled_min(s, Ids{0, 1}, {-1.5, 0, 0}, {{0, 1, 0}, {0, 0, 1}}, 10);
  ASSERT_TRUE(sm.found);
  EXPECT_NEAR(sm.min, 169.0 / 64.0, 1e-6);
  EXPECT_GE(sm.min, 169.0 / 64.0 - 1e-9);
}

// a = (0,0,0), b = (2,0,0), c = (1, 1/2, 0), all of weight 0. Edge ab: on x = 1 the midpoint
// is closer to c (1/4 < 1), and pi_a = 1 + y^2 + z^2 <= pi_c = (y - 1/2)^2 + z^2 iff
// y <= -3/4: minimum 1 + 9/16 = 25/16 at (1, -3/4, 0). Edge ac is unattached: its midpoint
// (1/2, 1/4, 0) has power 5/16 from a and c and 37/16 from b.
TEST(PowerCellOracle, EqualWeightsAttachedEdgeAndUnattachedEdge) {
  const std::vector<WeightedPoint> s = {wp(0, 0, 0, 0), wp(2, 0, 0, 0), wp(1, 0.5, 0, 0)};
  const PowerCellMin ab = power_cell_min(s, Ids{0, 1});
  ASSERT_FALSE(ab.empty);
  EXPECT_EQ(ab.min_power, frac(25, 16));
  EXPECT_EQ(ab.argmin, qpoint(1, -0.75, 0));
  EXPECT_EQ(*oracle::birth(s, Ids{0, 2}), frac(5, 16));
  EXPECT_EQ(*oracle::birth(s, Ids{2, 0, 1}), frac(25, 16));
  EXPECT_EQ(*oracle::birth(s, Ids{0}), 0);
  const Sampled sm = sampled_min(s, Ids{0, 1}, {1, 0, 0}, {{0, 1, 0}, {0, 0, 1}}, 10);
  ASSERT_TRUE(sm.found);
  EXPECT_NEAR(sm.min, 25.0 / 16.0, 1e-6);
  // The vertex cells, sampled in 3D: each contains its centre, so the minimum is -w = 0.
  for (std::uint32_t v = 0; v < 3; ++v) {
    const Sampled sv = sampled_min(s, Ids{v}, s[v].p, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, 10);
    ASSERT_TRUE(sv.found);
    EXPECT_NEAR(sv.min, 0, 1e-6);
  }
}

// a = (-10,0,0; 1), b = (10,0,0; 1), c = (0,0,0; 200). On the bisector x = 0 of ab,
// pi_a = 99 + y^2 + z^2 > pi_c = y^2 + z^2 - 200 everywhere: ab has an empty cell. Without c it
// is born at 99.
TEST(PowerCellOracle, EdgeCoveredByABigSphereBetweenIsEmpty) {
  const std::vector<WeightedPoint> s = {wp(-10, 0, 0, 1), wp(10, 0, 0, 1), wp(0, 0, 0, 200)};
  EXPECT_TRUE(power_cell_min(s, Ids{0, 1}).empty);
  EXPECT_FALSE(oracle::birth(s, Ids{0, 1}).has_value());
  EXPECT_FALSE(oracle::meets_union(s, Ids{0, 1}));
  EXPECT_FALSE(oracle::in_alpha_complex(s, Ids{0, 1}, mpq_class(1e300)));
  EXPECT_TRUE(power_cell_min(s, Ids{0, 1, 2}).empty);  // a face-less triangle is empty too
  const std::vector<WeightedPoint> two = {s[0], s[1]};
  EXPECT_EQ(*oracle::birth(two, Ids{0, 1}), 99);
  // The big sphere's edges to a and b exist: its bisector with a is the plane x = -299/20,
  // where a is closer than b.
  EXPECT_FALSE(power_cell_min(s, Ids{0, 2}).empty);
  EXPECT_FALSE(power_cell_min(s, Ids{1, 2}).empty);
}

// A sphere of weight w_0 at the origin, surrounded by spheres of weight 4 at +-e_i:
// pi_0 <= pi_k iff |x|^2 - w_0 <= |x|^2 -+ 2 x_i + 1 - 4, i.e. +-x_i <= (w_0 - 3) / 2 for all
// six. For w_0 < 3 that is impossible: the sphere is redundant.
TEST(PowerCellOracle, RedundantSphereHasEmptyVertexCell) {
  std::vector<WeightedPoint> s = {wp(0, 0, 0, 0)};
  for (const double sign : {1.0, -1.0}) {
    s.push_back(wp(sign, 0, 0, 4));
    s.push_back(wp(0, sign, 0, 4));
    s.push_back(wp(0, 0, sign, 4));
  }
  EXPECT_TRUE(power_cell_min(s, Ids{0}).empty);
  for (std::uint32_t k = 1; k < 7; ++k) EXPECT_TRUE(power_cell_min(s, Ids{0, k}).empty);
  // Weight 2 is still redundant (+-x_i <= -1/2); weight 4 is not (+-x_i <= 1/2, a cube around
  // the origin, which is the closest point).
  s[0].w = 2;
  EXPECT_TRUE(power_cell_min(s, Ids{0}).empty);
  s[0].w = 4;
  const PowerCellMin m = power_cell_min(s, Ids{0});
  ASSERT_FALSE(m.empty);
  EXPECT_EQ(m.min_power, -4);
}

// Coincident centres give zero normals: a constant constraint, true or false everywhere.
TEST(PowerCellOracle, CoincidentCentres) {
  const std::vector<WeightedPoint> s = {wp(1, 1, 1, 1), wp(1, 1, 1, 2), wp(4, 1, 1, 1)};
  EXPECT_TRUE(power_cell_min(s, Ids{0}).empty);      // |x-z|^2 - 1 <= |x-z|^2 - 2: never
  EXPECT_TRUE(power_cell_min(s, Ids{0, 1}).empty);   // -1 == -2: never
  const PowerCellMin b = power_cell_min(s, Ids{1});  // the bigger one: its ordinary cell
  ASSERT_FALSE(b.empty);
  EXPECT_EQ(b.min_power, -2);
  // Equal weights: the two spheres are one; their edge's cell is their common vertex cell.
  const std::vector<WeightedPoint> e = {wp(1, 1, 1, 1), wp(1, 1, 1, 1), wp(4, 1, 1, 1)};
  const PowerCellMin ee = power_cell_min(e, Ids{0, 1});
  ASSERT_FALSE(ee.empty);
  EXPECT_EQ(ee.min_power, -1);
  EXPECT_EQ(*oracle::birth(e, Ids{0}), -1);
  // The edge from the doubled sphere to the third: midpoint (5/2, 1, 1), power 9/4 - 1.
  EXPECT_EQ(*oracle::birth(e, Ids{0, 2}), frac(5, 4));
  EXPECT_EQ(*oracle::birth(e, Ids{0, 1, 2}), frac(5, 4));
}

// A sphere identical to a vertex of X gives an inequality that is tight on the whole flat.
TEST(PowerCellOracle, ConstraintIdenticalToAnEqualityChangesNothing) {
  const std::vector<WeightedPoint> s = {wp(0, 0, 0, 0.5), wp(3, 1, 0, 1), wp(1, 2, 2, 0.25)};
  std::vector<WeightedPoint> with_copy = s;
  with_copy.push_back(s[1]);
  for (const Ids& x : {Ids{0, 1}, Ids{0, 1, 2}, Ids{1}}) {
    const PowerCellMin a = power_cell_min(s, x);
    const PowerCellMin b = power_cell_min(with_copy, x);
    ASSERT_EQ(a.empty, b.empty) << text(x);
    ASSERT_FALSE(a.empty) << text(x);
    EXPECT_EQ(a.min_power, b.min_power) << text(x);
    EXPECT_EQ(a.argmin, b.argmin) << text(x);
  }
}

// Four co-circular centres (+-1, 0, 0), (0, +-1, 0) of equal weight 1/2 have a line of
// orthocentres, the z axis: dependent equalities, consistent. Power at (0, 0, t): 1 + t^2 - 1/2,
// minimum 1/2 at the origin. Changing one weight makes them inconsistent: empty.
TEST(PowerCellOracle, CoplanarTetrahedronWithDependentEqualities) {
  std::vector<WeightedPoint> s = {wp(1, 0, 0, 0.5), wp(-1, 0, 0, 0.5), wp(0, 1, 0, 0.5),
                                  wp(0, -1, 0, 0.5)};
  const PowerCellMin m = power_cell_min(s, Ids{0, 1, 2, 3});
  ASSERT_FALSE(m.empty);
  EXPECT_EQ(m.min_power, frac(1, 2));
  EXPECT_EQ(m.argmin, qpoint(0, 0, 0));
  // A fifth sphere (0, 0, 2; 1) cuts the line: 1/2 + t^2 <= (t - 2)^2 - 1 iff t <= 5/8. The
  // origin stays in the cell.
  s.push_back(wp(0, 0, 2, 1));
  EXPECT_EQ(*oracle::birth(s, Ids{3, 2, 1, 0}), frac(1, 2));
  // (1/2, 0, 1; 3/2) instead: 1/2 + t^2 <= 1/4 + (t - 1)^2 - 3/2 iff t <= -3/8. The origin is cut
  // off; the minimum moves to (0, 0, -3/8), power 1/2 + 9/64.
  s.back() = wp(0.5, 0, 1, 1.5);
  const PowerCellMin cut = power_cell_min(s, Ids{0, 1, 2, 3});
  ASSERT_FALSE(cut.empty);
  EXPECT_EQ(cut.argmin, qpoint(0, 0, -0.375));
  EXPECT_EQ(cut.min_power, frac(41, 64));
  s.pop_back();
  s[3].w = 0.75;
  EXPECT_TRUE(power_cell_min(s, Ids{0, 1, 2, 3}).empty);
}

TEST(PowerCellOracle, RejectsMalformedSimplices) {
  const std::vector<WeightedPoint> s = {wp(0, 0, 0, 1), wp(1, 0, 0, 1), wp(0, 1, 0, 1),
                                        wp(0, 0, 1, 1), wp(1, 1, 1, 1)};
  EXPECT_THROW(power_cell_min(s, Ids{}), std::invalid_argument);
  EXPECT_THROW(power_cell_min(s, Ids{0, 1, 2, 3, 4}), std::invalid_argument);
  EXPECT_THROW(power_cell_min(s, Ids{0, 0}), std::invalid_argument);
  EXPECT_THROW(power_cell_min(s, Ids{0, 5}), std::invalid_argument);
  std::vector<WeightedPoint> bad = s;
  bad[2].w = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(power_cell_min(bad, Ids{0}), std::invalid_argument);
}

// With only the spheres of X, its cell is its whole flat and the minimum is the orthosphere
// weight: exactly equal to gmp_oracle's (a different solve) on every draw, and close to a direct
// double solve where that is well conditioned (the orthocentre near the box; nearly collinear
// or coplanar centres make the double solve lose digits, not the exact one).
TEST(PowerCellOracle, TriangleAndTetrahedronOrthosphereAgainstDirectSolve) {
  Rng rng;
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t size = trial % 2 == 0 ? 3 : 4;
    const std::vector<WeightedPoint> s = random_spheres(rng, size, -1, 2);
    Ids x(size);
    std::iota(x.begin(), x.end(), std::uint32_t{0});
    const PowerCellMin m = power_cell_min(s, x);
    ASSERT_FALSE(m.empty);
    const std::optional<oracle::RationalSphere> o = oracle::orthosphere(s);
    ASSERT_TRUE(o.has_value());
    EXPECT_EQ(m.min_power, o->weight) << trial;
    EXPECT_EQ(m.argmin, o->centre) << trial;
    const DoubleOrtho d = double_orthosphere(s);
    if (squared_distance(d.centre, {2, 2, 2}) > 100) continue;
    ++compared;
    EXPECT_NEAR(m.min_power.get_d(), d.weight, 1e-9 * (1 + std::abs(d.weight))) << trial;
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_NEAR(m.argmin[k].get_d(), d.centre[static_cast<int>(k)],
                  1e-9 * (1 + std::abs(d.centre[static_cast<int>(k)])));
    }
  }
  EXPECT_GT(compared, 150);
}

// ---- power cells: random input --------------------------------------------------------------

// Exact: argmin is in the cell with the stated power; min >= w_X with equality iff z_X is in the
// cell; an attached simplex is born with its first coface; a face is never born after a coface.
TEST(PowerCellOracle, RandomCellsSatisfyTheDefiningIdentitiesExactly) {
  Rng rng;
  long attached = 0, unattached = 0, empty = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const std::vector<WeightedPoint> s = random_spheres(rng, 7, 0, 1.5);
    const auto n = static_cast<std::uint32_t>(s.size());
    std::map<Ids, PowerCellMin> all;
    for (std::size_t k = 1; k <= 4; ++k) {
      for (const Ids& x : subsets(n, k)) all.emplace(x, power_cell_min(s, x));
    }
    for (const auto& [x, m] : all) {
      SCOPED_TRACE("trial " + std::to_string(trial) + " simplex " + text(x));
      if (m.empty) {
        ++empty;
        continue;
      }
      for (const std::uint32_t i : x) EXPECT_EQ(power(m.argmin, s[i]), m.min_power);
      for (std::uint32_t k = 0; k < n; ++k) EXPECT_GE(power(m.argmin, s[k]), m.min_power);
      const std::optional<oracle::RationalSphere> o = oracle::orthosphere(pick(s, x));
      ASSERT_TRUE(o.has_value());
      bool centre_in_cell = true;
      for (std::uint32_t k = 0; k < n; ++k) {
        centre_in_cell = centre_in_cell && power(o->centre, s[k]) >= o->weight;
      }
      EXPECT_GE(m.min_power, o->weight);
      EXPECT_EQ(m.min_power == o->weight, centre_in_cell);
      // Faces (dropping one vertex) have non-empty cells born no later.
      if (x.size() > 1) {
        for (std::size_t drop = 0; drop < x.size(); ++drop) {
          Ids f = x;
          f.erase(f.begin() + static_cast<std::ptrdiff_t>(drop));
          const PowerCellMin& fm = all.at(f);
          ASSERT_FALSE(fm.empty) << text(f);
          EXPECT_LE(fm.min_power, m.min_power) << text(f);
        }
      }
      if (x.size() == 4) continue;
      std::optional<mpq_class> first_coface;
      for (std::uint32_t k = 0; k < n; ++k) {
        if (std::find(x.begin(), x.end(), k) != x.end()) continue;
        Ids c = x;
        c.push_back(k);
        std::sort(c.begin(), c.end());
        const PowerCellMin& cm = all.at(c);
        if (!cm.empty && (!first_coface || cm.min_power < *first_coface)) {
          first_coface = cm.min_power;
        }
      }
      if (centre_in_cell) {
        ++unattached;
      } else {
        ++attached;
        ASSERT_TRUE(first_coface.has_value());
        EXPECT_EQ(m.min_power, *first_coface);
      }
    }
  }
  std::cerr << "attached " << attached << ", unattached " << unattached << ", empty " << empty
            << "\n";
  EXPECT_GT(attached, 20);  // the identities above were exercised on both kinds
  EXPECT_GT(unattached, 100);
  EXPECT_GT(empty, 100);
}

// Non-empty cells are exactly the simplices of the regular triangulation (random input is in
// general position), up to the 12 spheres the oracle is meant for; redundant spheres have
// empty vertex cells.
TEST(PowerCellOracle, NonEmptyCellsAreTheRegularTriangulation) {
  Rng rng;
  const auto start = std::chrono::steady_clock::now();
  long simplices = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const std::size_t n = trial < 3 ? 8 : 12;
    const std::vector<WeightedPoint> s = random_spheres(rng, n, 0, 2);
    const std::vector<CellQuad> cells = brute_force_regular_cells(s);
    ASSERT_FALSE(cells.empty());
    std::set<Ids> faces;
    for (const CellQuad& c : cells) {
      for (std::uint32_t mask = 1; mask < 16; ++mask) {
        Ids f;
        for (std::uint32_t i = 0; i < 4; ++i) {
          if (mask & (1u << i)) f.push_back(c[i]);
        }
        faces.insert(f);
      }
    }
    for (std::size_t k = 1; k <= 4; ++k) {
      for (const Ids& x : subsets(static_cast<std::uint32_t>(n), k)) {
        ++simplices;
        EXPECT_EQ(!power_cell_min(s, x).empty, faces.contains(x))
            << "trial " << trial << " simplex " << text(x);
      }
    }
    for (const std::uint32_t v : vertices_of_no_cell(s, cells)) {
      EXPECT_TRUE(power_cell_min(s, Ids{v}).empty) << v;
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << simplices << " simplices in " << seconds << " s\n";
}

// Adding alpha to every weight lowers every birth by alpha; translating by a dyadic offset
// (exact in double) changes nothing.
TEST(PowerCellOracle, BirthsShiftWithWeightsAndIgnoreTranslation) {
  Rng rng;
  for (int trial = 0; trial < 4; ++trial) {
    std::vector<WeightedPoint> s;
    for (int i = 0; i < 7; ++i) {
      // Multiples of 1/256 in [0, 4]: the translation below stays exact. (Drawn one by one:
      // the order of evaluation of function arguments is unspecified.)
      std::array<double, 4> c{};
      for (double& v : c) v = static_cast<double>(rng.uniform_int(0, 1024)) / 256.0;
      s.push_back(wp(c[0], c[1], c[2], c[3] / 2));
    }
    const double alpha = static_cast<double>(rng.uniform_int(-64, 64)) / 16.0;
    std::vector<WeightedPoint> grown = s, moved = s;
    for (WeightedPoint& b : grown) b.w += alpha;
    for (WeightedPoint& b : moved) b.p = b.p + Vec3{1024, -2048, 512};
    for (std::size_t k = 1; k <= 4; ++k) {
      for (const Ids& x : subsets(7, k)) {
        const std::optional<mpq_class> b0 = oracle::birth(s, x);
        const std::optional<mpq_class> b1 = oracle::birth(grown, x);
        const std::optional<mpq_class> b2 = oracle::birth(moved, x);
        ASSERT_EQ(b0.has_value(), b1.has_value()) << text(x);
        ASSERT_EQ(b0.has_value(), b2.has_value()) << text(x);
        if (!b0) continue;
        EXPECT_EQ(*b1, *b0 - mpq_class(alpha)) << text(x);
        EXPECT_EQ(*b2, *b0) << text(x);
        EXPECT_EQ(oracle::in_alpha_complex(s, x, mpq_class(alpha)), oracle::meets_union(grown, x));
      }
    }
  }
}

// A cross-check of the exact minimum against sampling of the cell in double:
//   * no point sampled inside the cell (with a margin) beats it, and none is found in an empty
//     cell;
//   * the exact argmin is, up to rounding, a point of the cell with that power;
//   * dense sampling around the argmin finds nothing better: a local minimum of a convex
//     function over a convex set is the global one, so this is the optimality check;
//   * loosely, the coarse-to-fine search over the whole flat comes close to it. That search can
//     lose an acute corner of a large cell (it did, by 1e-5 .. 1e-4, on 2 of ~200 cells), so it
//     is held to 1e-3 and the count within 1e-6 is only reported; the hand-built cells above
//     are held to 1e-6.
TEST(PowerCellOracle, RandomCellsAgreeWithDenseSampling) {
  Rng rng;
  long compared = 0, close = 0, skipped_thin = 0, local = 0;
  double worst = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const std::vector<WeightedPoint> s = well_conditioned_spheres(rng, 6, 0.2, 0.8, 10);
    for (std::size_t k = 1; k <= 4; ++k) {
      for (const Ids& x : subsets(6, k)) {
        SCOPED_TRACE("trial " + std::to_string(trial) + " simplex " + text(x));
        const PowerCellMin m = power_cell_min(s, x);
        const std::vector<WeightedPoint> xs = pick(s, x);
        const std::vector<Vec3> dirs = flat_directions(xs);
        const DoubleOrtho o = double_orthosphere(xs);
        const Sampled sm = sampled_min(s, x, o.centre, dirs, 12);
        if (sm.found) {
          ASSERT_FALSE(m.empty) << "a sampled point is inside an empty cell";
        }
        if (m.empty) continue;
        const double exact_min = m.min_power.get_d();
        const double tol = 1e-9 * (1 + std::abs(exact_min));
        if (sm.found) {
          EXPECT_GE(sm.min, exact_min - tol);
        }

        const Point3 p{m.argmin[0].get_d(), m.argmin[1].get_d(), m.argmin[2].get_d()};
        const double at = power_distance(p, s[x[0]]);
        EXPECT_NEAR(at, exact_min, tol);
        for (const WeightedPoint& b : s) EXPECT_GE(power_distance(p, b), at - tol);

        if (!dirs.empty()) {
          const Sampled near = sampled_min(s, x, p, dirs, 1e-3);
          if (near.found) {
            ++local;
            EXPECT_GE(near.min, exact_min - tol);
          }
        }

        if (!sm.found || (!dirs.empty() && sm.first_round_hits < 200)) {
          ++skipped_thin;
          continue;
        }
        ++compared;
        const double error = std::abs(sm.min - exact_min) / (1 + std::abs(exact_min));
        worst = std::max(worst, error);
        EXPECT_LE(error, 1e-3);
        if (error <= 1e-6) ++close;
      }
    }
  }
  std::cerr << "searched " << compared << " (within 1e-6: " << close << ", worst " << worst
            << "), thin or tiny " << skipped_thin << ", local checks " << local << "\n";
  EXPECT_GT(compared, 80);
  EXPECT_GT(local, 80);
}

// ---- homology helpers -------------------------------------------------------------------------

using oracle::SimplicialComplex;
using oracle::z2_betti;
using Betti = std::array<long long, 4>;

// The complex of all faces of the given top simplices (any dimensions up to 3).
SimplicialComplex closure(const std::vector<Ids>& tops) {
  std::set<Ids> all;
  for (Ids t : tops) {
    std::sort(t.begin(), t.end());
    const std::uint32_t n = static_cast<std::uint32_t>(t.size());
    for (std::uint32_t mask = 1; mask < (1u << n); ++mask) {
      Ids f;
      for (std::uint32_t i = 0; i < n; ++i) {
        if (mask & (1u << i)) f.push_back(t[i]);
      }
      all.insert(f);
    }
  }
  SimplicialComplex k;
  for (const Ids& f : all) {
    switch (f.size()) {
      case 1:
        k.vertices.push_back(f[0]);
        break;
      case 2:
        k.edges.push_back({f[0], f[1]});
        break;
      case 3:
        k.triangles.push_back({f[0], f[1], f[2]});
        break;
      default:
        k.tetrahedra.push_back({f[0], f[1], f[2], f[3]});
        break;
    }
  }
  return k;
}

// The n x n torus: vertices (i, j) mod n, each square (i, j) split along its diagonal.
std::vector<Ids> grid_torus(std::uint32_t n) {
  const auto id = [n](std::uint32_t i, std::uint32_t j) { return (i % n) * n + (j % n); };
  std::vector<Ids> t;
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t j = 0; j < n; ++j) {
      t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
    }
  }
  return t;
}

// The cube [0, n]^3 cut into unit cubes, each cut into six tetrahedra around its diagonal
// (Freudenthal / Kuhn): a triangulated ball. Cube (i, j, k) owns tetrahedra 6 c .. 6 c + 5.
struct CubeGrid {
  std::uint32_t n;
  std::uint32_t vertex(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
    return x + (n + 1) * (y + (n + 1) * z);
  }
  std::uint32_t cube(std::uint32_t i, std::uint32_t j, std::uint32_t k) const {
    return i + n * (j + n * k);
  }
  std::vector<Ids> tetrahedra() const {
    std::vector<Ids> out;
    std::array<std::uint32_t, 3> perm = {0, 1, 2};
    for (std::uint32_t k = 0; k < n; ++k) {
      for (std::uint32_t j = 0; j < n; ++j) {
        for (std::uint32_t i = 0; i < n; ++i) {
          std::sort(perm.begin(), perm.end());
          do {
            std::array<std::uint32_t, 3> c = {i, j, k};
            Ids t = {vertex(c[0], c[1], c[2])};
            for (const std::uint32_t axis : perm) {
              ++c[axis];
              t.push_back(vertex(c[0], c[1], c[2]));
            }
            out.push_back(t);
          } while (std::next_permutation(perm.begin(), perm.end()));
        }
      }
    }
    return out;
  }
};

std::vector<Ids> without_cubes(const CubeGrid& g, const std::set<std::uint32_t>& cubes) {
  const std::vector<Ids> all = g.tetrahedra();
  std::vector<Ids> kept;
  for (std::size_t t = 0; t < all.size(); ++t) {
    if (!cubes.contains(static_cast<std::uint32_t>(t / 6))) kept.push_back(all[t]);
  }
  return kept;
}

struct UnionFind {
  std::vector<std::size_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) {
    std::iota(parent.begin(), parent.end(), std::size_t{0});
  }
  std::size_t find(std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
};

// ---- homology: known complexes ----------------------------------------------------------------

TEST(Z2Homology, PointsAndCircle) {
  EXPECT_EQ(z2_betti(closure({{7}})), (Betti{1, 0, 0, 0}));
  EXPECT_EQ(z2_betti(closure({{3}, {11}})), (Betti{2, 0, 0, 0}));
  EXPECT_EQ(z2_betti(SimplicialComplex{}), (Betti{0, 0, 0, 0}));
  EXPECT_EQ(z2_betti(closure({{0, 1}, {1, 2}, {2, 3}, {3, 0}})), (Betti{1, 1, 0, 0}));
  EXPECT_EQ(z2_betti(closure({{0, 1}, {1, 2}, {2, 3}})), (Betti{1, 0, 0, 0}));
  // Two circles sharing a vertex, plus an isolated point.
  EXPECT_EQ(z2_betti(closure({{0, 1}, {1, 2}, {2, 0}, {0, 3}, {3, 4}, {4, 0}, {9}})),
            (Betti{2, 2, 0, 0}));
}

TEST(Z2Homology, TetrahedronBoundaryAndSolidTetrahedron) {
  const SimplicialComplex hollow = closure({{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}});
  EXPECT_EQ(hollow.edges.size(), 6u);
  EXPECT_EQ(z2_betti(hollow), (Betti{1, 0, 1, 0}));
  EXPECT_EQ(z2_betti(closure({{0, 1, 2, 3}})), (Betti{1, 0, 0, 0}));
  // One triangle missing: a disc.
  EXPECT_EQ(z2_betti(closure({{0, 1, 2}, {0, 1, 3}, {0, 2, 3}})), (Betti{1, 0, 0, 0}));
}

TEST(Z2Homology, Tori) {
  const SimplicialComplex grid = closure(grid_torus(3));
  EXPECT_EQ(grid.vertices.size(), 9u);
  EXPECT_EQ(grid.edges.size(), 27u);
  EXPECT_EQ(grid.triangles.size(), 18u);
  EXPECT_EQ(z2_betti(grid), (Betti{1, 2, 1, 0}));
  EXPECT_EQ(z2_betti(closure(grid_torus(5))), (Betti{1, 2, 1, 0}));
  // The 7-vertex (Moebius / Csaszar) torus: {i, i+1, i+3} and {i, i+2, i+3} mod 7, every pair
  // of vertices an edge.
  std::vector<Ids> seven;
  for (std::uint32_t i = 0; i < 7; ++i) {
    seven.push_back({i, (i + 1) % 7, (i + 3) % 7});
    seven.push_back({i, (i + 2) % 7, (i + 3) % 7});
  }
  const SimplicialComplex m = closure(seven);
  EXPECT_EQ(m.edges.size(), 21u);
  EXPECT_EQ(m.triangles.size(), 14u);
  EXPECT_EQ(z2_betti(m), (Betti{1, 2, 1, 0}));
  // A torus minus one triangle is a punctured torus: b2 drops, nothing else changes.
  SimplicialComplex punctured = m;
  punctured.triangles.pop_back();
  EXPECT_EQ(z2_betti(punctured), (Betti{1, 2, 0, 0}));
}

// The 6-vertex projective plane: over GF(2), b = (1, 1, 1); over the rationals it would be
// (1, 0, 0). This is what separates GF(2) ranks from rational ones.
TEST(Z2Homology, ProjectivePlaneHasTorsionVisibleOverGf2) {
  const SimplicialComplex rp2 = closure({{1, 2, 3},
                                         {1, 3, 4},
                                         {1, 4, 5},
                                         {1, 5, 6},
                                         {1, 6, 2},
                                         {2, 3, 5},
                                         {3, 4, 6},
                                         {4, 5, 2},
                                         {5, 6, 3},
                                         {6, 2, 4}});
  EXPECT_EQ(rp2.edges.size(), 15u);
  EXPECT_EQ(z2_betti(rp2), (Betti{1, 1, 1, 0}));
}

TEST(Z2Homology, IdsAndVertexOrderAreArbitrary) {
  // The 3x3 torus with scattered ids, each simplex listed in a shuffled order.
  Rng rng;
  const std::vector<std::uint32_t> ids = {1000000, 5, 77, 4000000000u, 12, 13, 999, 42, 0};
  SimplicialComplex k = closure(grid_torus(3));
  const auto relabel = [&](auto& list) {
    for (auto& s : list) {
      for (auto& v : s) v = ids[v];
      rng.shuffle(std::span<std::uint32_t>(s));
    }
  };
  for (auto& v : k.vertices) v = ids[v];
  relabel(k.edges);
  relabel(k.triangles);
  rng.shuffle(std::span<std::array<std::uint32_t, 3>>(k.triangles));
  EXPECT_EQ(z2_betti(k), (Betti{1, 2, 1, 0}));
}

TEST(Z2Homology, MissingFacesAndMalformedInputThrow) {
  SimplicialComplex k = closure({{1, 2, 3}});
  EXPECT_EQ(oracle::first_missing_face(k), "");
  k.edges.erase(std::find(k.edges.begin(), k.edges.end(), std::array<std::uint32_t, 2>{2, 3}));
  EXPECT_EQ(oracle::first_missing_face(k), "edge {2, 3} of triangle {1, 2, 3}");
  EXPECT_THROW(z2_betti(k), std::invalid_argument);

  SimplicialComplex v = closure({{4, 5}});
  v.vertices = {4};
  EXPECT_EQ(oracle::first_missing_face(v), "vertex {5} of edge {4, 5}");
  EXPECT_THROW(z2_betti(v), std::invalid_argument);

  SimplicialComplex t = closure({{0, 1, 2, 3}});
  t.triangles.pop_back();
  EXPECT_EQ(oracle::first_missing_face(t), "triangle {1, 2, 3} of tetrahedron {0, 1, 2, 3}");
  EXPECT_THROW(z2_betti(t), std::invalid_argument);
  // A tetrahedron without any triangles, listed unsorted.
  const SimplicialComplex bare = {{0, 1, 2, 3}, {}, {}, {{3, 2, 1, 0}}};
  EXPECT_EQ(oracle::first_missing_face(bare), "triangle {1, 2, 3} of tetrahedron {0, 1, 2, 3}");

  // Duplicates are refused by the Betti numbers (they would add a spurious cycle), not by the
  // closure check; a simplex repeating a vertex is refused by both.
  SimplicialComplex dup = closure({{0, 1}});
  dup.edges.push_back({1, 0});
  EXPECT_EQ(oracle::first_missing_face(dup), "");
  EXPECT_THROW(z2_betti(dup), std::invalid_argument);
  SimplicialComplex degenerate = closure({{0, 1}});
  degenerate.edges.push_back({1, 1});
  EXPECT_THROW(oracle::first_missing_face(degenerate), std::invalid_argument);
  EXPECT_THROW(z2_betti(degenerate), std::invalid_argument);
}

TEST(Z2Homology, Gf2RankOfSmallMatrices) {
  using oracle::gf2_rank;
  EXPECT_EQ(gf2_rank({}), 0u);
  EXPECT_EQ(gf2_rank({{0}, {0, 0}}), 0u);
  EXPECT_EQ(gf2_rank({{0b001}, {0b010}, {0b100}}), 3u);
  // The three edges of a triangle: rank 3 over the rationals with signs, 2 over GF(2) here
  // because the rows sum to zero.
  EXPECT_EQ(gf2_rank({{0b011}, {0b110}, {0b101}}), 2u);
  EXPECT_EQ(gf2_rank({{0b011}, {0b011}}), 1u);
  // Columns beyond the first word, rows of different lengths.
  EXPECT_EQ(gf2_rank({{0, 1}, {1}, {1, 1}}), 2u);
  EXPECT_EQ(gf2_rank({{0, 0, std::uint64_t{1} << 36}, {1, 0, std::uint64_t{1} << 36}, {1}}), 2u);
}

// ---- homology: a triangulated cube ------------------------------------------------------------

TEST(Z2Homology, TriangulatedCubeWithCavityAndTunnels) {
  const CubeGrid g{10};
  const auto start = std::chrono::steady_clock::now();
  const SimplicialComplex solid = closure(g.tetrahedra());
  const Betti b = z2_betti(solid);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << solid.vertices.size() << " vertices, " << solid.edges.size() << " edges, "
            << solid.triangles.size() << " triangles, " << solid.tetrahedra.size()
            << " tetrahedra: " << seconds << " s\n";
  EXPECT_EQ(b, (Betti{1, 0, 0, 0}));
  // One interior cube's tetrahedra removed: the cube's boundary stays (faces of the neighbours),
  // its inner triangles go with the closure. A cavity.
  EXPECT_EQ(z2_betti(closure(without_cubes(g, {g.cube(4, 4, 4)}))), (Betti{1, 0, 1, 0}));
  EXPECT_EQ(z2_betti(closure(without_cubes(g, {g.cube(2, 2, 2), g.cube(7, 6, 5)}))),
            (Betti{1, 0, 2, 0}));
  // A tunnel through the cube along x, and a second one along y that does not cross it.
  std::set<std::uint32_t> tunnel, tunnels;
  for (std::uint32_t i = 0; i < g.n; ++i) {
    tunnel.insert(g.cube(i, 4, 4));
    tunnels.insert(g.cube(i, 4, 4));
    tunnels.insert(g.cube(2, i, 7));
  }
  EXPECT_EQ(z2_betti(closure(without_cubes(g, tunnel))), (Betti{1, 1, 0, 0}));
  EXPECT_EQ(z2_betti(closure(without_cubes(g, tunnels))), (Betti{1, 2, 0, 0}));
}

// Random subcomplexes of a triangulated cube: b0 by union-find over vertices and edges, b2 as
// the bounded components of the complement (tetrahedra outside the complex joined across
// triangles outside it, the outside joined to the boundary triangles outside it), b1 from
// chi = b0 - b1 + b2, b3 = 0 for a complex in R^3.
TEST(Z2Homology, RandomSubcomplexesOfACubeAgreeWithUnionFindAndDuality) {
  Rng rng;
  const CubeGrid g{4};
  const std::vector<Ids> grid_tets = g.tetrahedra();
  const SimplicialComplex full = closure(grid_tets);
  std::map<std::array<std::uint32_t, 3>, std::vector<std::size_t>> tets_of_triangle;
  for (std::size_t t = 0; t < grid_tets.size(); ++t) {
    for (std::size_t drop = 0; drop < 4; ++drop) {
      Ids f = grid_tets[t];
      f.erase(f.begin() + static_cast<std::ptrdiff_t>(drop));
      std::sort(f.begin(), f.end());
      tets_of_triangle[{f[0], f[1], f[2]}].push_back(t);
    }
  }
  std::set<long long> seen_b1, seen_b2;
  for (int trial = 0; trial < 40; ++trial) {
    const double keep_tet = 0.3 + 0.6 * rng.unit();
    std::vector<Ids> tops;
    std::vector<bool> kept(grid_tets.size(), false);
    for (std::size_t t = 0; t < grid_tets.size(); ++t) {
      if (rng.coin(keep_tet)) {
        kept[t] = true;
        tops.push_back(grid_tets[t]);
      }
    }
    // Loose triangles and edges of the grid make membranes and extra cycles.
    for (const auto& tri : full.triangles) {
      if (rng.coin(0.05)) tops.push_back({tri[0], tri[1], tri[2]});
    }
    for (const auto& e : full.edges) {
      if (rng.coin(0.02)) tops.push_back({e[0], e[1]});
    }
    const SimplicialComplex k = closure(tops);
    const Betti b = z2_betti(k);

    std::map<std::uint32_t, std::size_t> vindex;
    for (const std::uint32_t v : k.vertices) vindex.emplace(v, vindex.size());
    UnionFind uf0(k.vertices.size());
    for (const auto& e : k.edges) uf0.unite(vindex.at(e[0]), vindex.at(e[1]));
    std::set<std::size_t> roots0;
    for (std::size_t v = 0; v < k.vertices.size(); ++v) roots0.insert(uf0.find(v));

    const std::set<std::array<std::uint32_t, 3>> in_k(k.triangles.begin(), k.triangles.end());
    const std::size_t outside = grid_tets.size();
    UnionFind ufc(grid_tets.size() + 1);
    for (const auto& [tri, tets] : tets_of_triangle) {
      if (in_k.contains(tri)) continue;
      ufc.unite(tets[0], tets.size() == 2 ? tets[1] : outside);
    }
    std::set<std::size_t> roots_c;
    for (std::size_t t = 0; t < grid_tets.size(); ++t) {
      if (!kept[t] && ufc.find(t) != ufc.find(outside)) roots_c.insert(ufc.find(t));
    }
    const auto b0 = static_cast<long long>(roots0.size());
    const auto b2 = static_cast<long long>(roots_c.size());
    const long long chi =
        static_cast<long long>(k.vertices.size()) - static_cast<long long>(k.edges.size()) +
        static_cast<long long>(k.triangles.size()) - static_cast<long long>(k.tetrahedra.size());
    EXPECT_EQ(b, (Betti{b0, b0 + b2 - chi, b2, 0})) << "trial " << trial;
    seen_b1.insert(b[1]);
    seen_b2.insert(b[2]);
  }
  // The trials were not all trivial.
  EXPECT_GT(seen_b1.size(), 3u);
  EXPECT_GT(seen_b2.size(), 3u);
}

}  // namespace
}  // namespace skinmesh::test
