// SPDX-License-Identifier: MIT
// The skin surface (skin/skin.hpp) against independent oracles: the definitional QP F of
// docs/design.md §4 (tests/support/skin_oracle), mixed-cell membership decided from the definition
// (p in delta_X by barycentric coordinates, q in nu_X by the power distance to every sphere),
// finite-difference curvature of F, dense sampling of F along segments.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "skinmesh/skin/skin.hpp"
#include "support/skin_inputs.hpp"
#include "support/skin_oracle.hpp"
#include "support/test_random.hpp"

namespace skinmesh {
namespace {

using skin::Crossing;
using skin::MixedCell;
using skin::Skin;
using test::cube_corners;
using test::random_unit;

std::vector<WeightedPoint> random_spheres(test::Rng& rng, int n, double box = 3.0) {
  std::vector<WeightedPoint> s;
  for (int i = 0; i < n; ++i) {
    const double r = rng.uniform(0.3, 1.2);
    s.push_back(WeightedPoint::from_radius(test::uniform_point(rng, 0, box), r));
  }
  return s;
}

// A point of the skin found by bisection of the oracle on a segment from a sphere centre
// (inside) to a far point (outside): independent of the mixed complex.
Point3 oracle_skin_point(std::span<const WeightedPoint> s, double shrink, const Point3& in,
                         const Point3& out) {
  Point3 a = in, b = out;
  for (int it = 0; it < 64; ++it) {
    const Point3 m = a + 0.5 * (b - a);
    (test::skin_oracle_value(s, shrink, m) <= 0 ? a : b) = m;
  }
  return a + 0.5 * (b - a);
}

// Membership of x in mu_X from the definition, independently of the skin's half-spaces:
// x - z = y_d + y_n, p = z + y_d/(1-s) must lie in conv(X) and q = z + y_n/s must be no
// farther in power from X than from any sphere. Returns the smallest slack (>= -tol: inside).
double definitional_margin(const Skin& sk, MixedCell c, const Point3& x) {
  const auto ids = sk.cell_spheres(c);
  const auto sp = sk.spheres();
  const double s = sk.shrink();
  const Point3 z = sk.centre(c);
  const Vec3 y = x - z;
  const Vec3 yd = sk.delta_part(c, y);
  const Point3 p = z + yd / (1 - s);
  const Point3 q = z + (y - yd) / s;
  double slack = std::numeric_limits<double>::infinity();
  // Barycentric coordinates of p by least squares on the edge vectors (k <= 4).
  const std::size_t k = ids.size();
  if (k >= 2) {
    // Solve G mu = E^T (p - v0) by Gaussian elimination.
    const Point3 v0 = sp[ids[0]].p;
    double g[3][4] = {};
    for (std::size_t a = 1; a < k; ++a) {
      const Vec3 ea = sp[ids[a]].p - v0;
      for (std::size_t b = 1; b < k; ++b) g[a - 1][b - 1] = dot(ea, sp[ids[b]].p - v0);
      g[a - 1][k - 1] = dot(ea, p - v0);
    }
    const std::size_t m = k - 1;
    for (std::size_t col = 0; col < m; ++col) {
      std::size_t piv = col;
      for (std::size_t r = col + 1; r < m; ++r)
        if (std::abs(g[r][col]) > std::abs(g[piv][col])) piv = r;
      for (std::size_t cc = 0; cc <= m; ++cc) std::swap(g[col][cc], g[piv][cc]);
      for (std::size_t r = 0; r < m; ++r) {
        if (r == col) continue;
        const double f = g[r][col] / g[col][col];
        for (std::size_t cc = 0; cc <= m; ++cc) g[r][cc] -= f * g[col][cc];
      }
    }
    double sum = 0;
    for (std::size_t a = 0; a < m; ++a) {
      const double mu = g[a][m] / g[a][a];
      sum += mu;
      slack = std::min(slack, mu);
    }
    slack = std::min(slack, 1 - sum);
  }
  // Power distances: in length units, relative to the configuration.
  const double pi_x = power_distance(q, sp[ids[0]]);
  for (const WeightedPoint& b : sp) slack = std::min(slack, (power_distance(q, b) - pi_x) / 10.0);
  return slack;
}

TEST(SkinSurface, OneSphereIsTheShrunkSphere) {
  for (const double s : {0.3, 0.5, 0.7}) {
    const std::vector<WeightedPoint> one{WeightedPoint::from_radius({1, -2, 0.5}, 1.5)};
    const Skin sk(one, {s});
    EXPECT_EQ(sk.mixed_cells()[0], 1u);
    EXPECT_EQ(sk.euler(), 2);
    ASSERT_EQ(sk.components().size(), 1u);
    const double R = 1.5 * std::sqrt(s);
    test::Rng rng;
    for (int i = 0; i < 200; ++i) {
      const Vec3 d = random_unit(rng);
      const auto xs = sk.intersect_ray(one[0].p, d);
      ASSERT_EQ(xs.size(), 1u);
      EXPECT_NEAR(norm(xs[0].point - one[0].p), R, 1e-14 * R);
      EXPECT_NEAR(sk.local_length_scale(xs[0].point), R, 1e-13 * R);
      const Vec3 n = sk.normal(xs[0].point);
      EXPECT_NEAR(dot(n, d), 1.0, 1e-13);
    }
    EXPECT_NEAR(norm(sk.components()[0].seed - one[0].p), R, 1e-13);
  }
}

// The piecewise value against the QP oracle: random configurations of 2..8 spheres for three
// shrink factors, points inside, outside and near the skin; the cube corners (degenerate).
TEST(SkinSurface, ValueEqualsTheQuadraticProgram) {
  test::Rng rng;
  std::size_t points = 0, support_checked = 0;
  double worst = 0;
  // The support is unique for points in general position only: not for the co-spherical cube.
  auto check = [&](const std::vector<WeightedPoint>& sp, double s, int n_points,
                   bool unique_support) {
    const Skin sk(sp, {s});
    for (int i = 0; i < n_points; ++i) {
      Point3 x;
      const int kind = i % 3;
      if (kind == 0) {
        x = test::uniform_point(rng, -1.5, 4.5);
      } else {
        // near the skin: a crossing of a segment from a centre outwards (only to pick the
        // point; the check is against the oracle), moved off it a little
        const Point3 c = sp[rng.index(sp.size())].p;
        const auto xs = sk.intersect_segment(c, c + 8.0 * random_unit(rng));
        x = xs.empty() ? c : xs[rng.index(xs.size())].point;
        x = x + (kind == 1 ? 1e-6 : 1e-2) * rng.uniform(-1, 1) * random_unit(rng);
      }
      const test::SkinOracle o = test::skin_oracle(sp, s, x);
      const double f = sk.value(x);
      worst = std::max(worst, std::abs(f - o.value) / std::max(1.0, std::abs(o.value)));
      ASSERT_NEAR(f, o.value, 1e-9 * std::max(1.0, std::abs(o.value)))
          << "s=" << s << " x=(" << x.x << "," << x.y << "," << x.z << ")";
      // The walk from any start cell ends in a cell where the value is the same.
      const auto cells = sk.mixed_cells();
      std::uint8_t hd = static_cast<std::uint8_t>(rng.index(4));
      while (cells[hd] == 0) hd = static_cast<std::uint8_t>(hd - 1);
      const MixedCell hinted = sk.locate(x, {hd, static_cast<std::uint32_t>(rng.index(cells[hd]))});
      ASSERT_NEAR(sk.value_in(hinted, x), o.value, 1e-9 * std::max(1.0, std::abs(o.value)));
      ++points;
      // Away from cell faces, the minimiser's support names the located cell.
      const MixedCell c = sk.locate(x);
      if (unique_support && sk.margin(c, x) > 1e-6) {
        const auto ids = sk.cell_spheres(c);
        std::vector<std::uint32_t> mine(ids.begin(), ids.end());
        std::sort(mine.begin(), mine.end());
        if (o.support.size() == mine.size()) {
          EXPECT_EQ(o.support, mine);
          ++support_checked;
        }
      }
    }
  };
  for (const double s : {0.3, 0.5, 0.7}) {
    for (int config = 0; config < 24; ++config) {
      check(random_spheres(rng, rng.uniform_int(2, 8)), s, 420, true);
    }
    for (const double r : {0.45, 0.6, 0.75, std::sqrt(0.5), std::sqrt(0.75)}) {
      check(cube_corners(r), s, 300, false);
    }
  }
  EXPECT_GE(points, 30000u);
  EXPECT_GT(support_checked, points / 4);
  std::cerr << "value vs QP oracle: " << points
            << " points, largest |F - F_QP| / max(1, |F_QP|) = " << worst
            << ", support compared at " << support_checked << "\n";
  RecordProperty("largest_relative_difference", std::to_string(worst));
}

// Degenerate and hostile inputs against the oracle: a ball inside a ball, duplicate centres,
// collinear and coplanar centres, tiny and huge coordinates.
TEST(SkinSurface, DegenerateInputsAgreeWithTheOracle) {
  test::Rng rng;
  std::vector<std::vector<WeightedPoint>> cases;
  cases.push_back(
      {WeightedPoint::from_radius({0, 0, 0}, 2), WeightedPoint::from_radius({0.3, 0, 0}, 0.5)});
  cases.push_back({WeightedPoint::from_radius({0, 0, 0}, 1),
                   WeightedPoint::from_radius({0, 0, 0}, 1),
                   WeightedPoint::from_radius({1, 0, 0}, 1)});
  cases.push_back({WeightedPoint::from_radius({0, 0, 0}, 1),
                   WeightedPoint::from_radius({1.2, 0, 0}, 0.8),
                   WeightedPoint::from_radius({2.5, 0, 0}, 1)});
  cases.push_back(
      {WeightedPoint::from_radius({0, 0, 0}, 1), WeightedPoint::from_radius({1.5, 0, 0}, 1),
       WeightedPoint::from_radius({0, 1.5, 0}, 1), WeightedPoint::from_radius({1.5, 1.5, 0}, 1)});
  cases.push_back({WeightedPoint::from_radius({0, 0, 0}, 1),
                   WeightedPoint::from_radius({2, 0, 0}, 1)});  // tangent
  for (const double scale : {1e-6, 1e6}) {
    std::vector<WeightedPoint> sp;
    for (const WeightedPoint& b : random_spheres(rng, 6))
      sp.push_back(WeightedPoint::from_radius({b.p.x * scale, b.p.y * scale, b.p.z * scale},
                                              std::sqrt(b.w) * scale));
    cases.push_back(sp);
  }
  for (const auto& sp : cases) {
    double box = 0;
    for (const WeightedPoint& b : sp)
      box = std::max({box, std::abs(b.p.x), std::abs(b.p.y), std::abs(b.p.z), std::sqrt(b.w)});
    const Skin sk(sp, {0.5});
    for (int i = 0; i < 2000; ++i) {
      const Point3 x = test::uniform_point(rng, -3 * box, 3 * box);
      const double o = test::skin_oracle_value(sp, 0.5, x);
      ASSERT_NEAR(sk.value(x), o, 1e-9 * std::max(box * box, std::abs(o)));
    }
  }
}

// C^1: on the common face (1-s) delta_X + s nu_Y of mu_X and mu_Y (X a facet of Y), the two
// quadrics agree in value and gradient. Points of the face are built from the definition: p a
// random point of delta_X, q a random convex combination of the power vertices of nu_Y.
TEST(SkinSurface, ValueAndGradientAreContinuousAcrossCellFaces) {
  test::Rng rng;
  std::size_t faces = 0;
  for (int config = 0; config < 30; ++config) {
    const auto sp = random_spheres(rng, rng.uniform_int(4, 10));
    for (const double s : {0.3, 0.5, 0.7}) {
      const Skin sk(sp, {s});
      const auto cells = sk.mixed_cells();
      for (std::uint8_t dy = 1; dy < 4; ++dy) {
        for (std::uint32_t iy = 0; iy < cells[dy]; ++iy) {
          const MixedCell Y{dy, iy};
          // The tetrahedra around Y: walk up through cofaces.
          std::set<std::uint32_t> tets;
          std::vector<MixedCell> stack{Y};
          bool unbounded = false;
          while (!stack.empty()) {
            const MixedCell c = stack.back();
            stack.pop_back();
            if (c.dim == 3) {
              tets.insert(c.index);
              continue;
            }
            std::size_t up = 0;
            for (const MixedCell n : sk.neighbours(c))
              if (n.dim == c.dim + 1) {
                stack.push_back(n);
                ++up;
              }
            // A simplex with fewer cofaces than a closed star is on the hull.
            if (c.dim == 2 && up < 2) unbounded = true;
          }
          if (unbounded || tets.empty()) continue;
          for (const MixedCell X : sk.neighbours(Y)) {
            if (X.dim != dy - 1) continue;
            for (int k = 0; k < 3; ++k) {
              // p in delta_X
              const auto xi = sk.cell_spheres(X);
              std::vector<double> lam(xi.size());
              double sum = 0;
              for (double& l : lam) sum += (l = rng.unit() + 1e-3);
              Vec3 p{};
              for (std::size_t j = 0; j < xi.size(); ++j)
                p = p + (lam[j] / sum) * (sk.spheres()[xi[j]].p - Point3{});
              Vec3 q{};
              double qs = 0;
              for (const std::uint32_t t : tets) {
                const double l = rng.unit() + 1e-3;
                q = q + l * (sk.centre({3, t}) - Point3{});
                qs += l;
              }
              const Point3 x = Point3{} + ((1 - s) * p + (s / qs) * q);
              const double fx = sk.value_in(X, x), fy = sk.value_in(Y, x);
              const double size = std::max(1.0, squared_distance(x, sk.centre(X)));
              EXPECT_NEAR(fx, fy, 1e-9 * size);
              const Vec3 gx = sk.gradient_in(X, x), gy = sk.gradient_in(Y, x);
              EXPECT_LE(norm(gx - gy), 1e-9 * std::max(1.0, norm(gx)));
              // and the point is in both cells by the definition
              EXPECT_GE(definitional_margin(sk, X, x), -1e-9);
              EXPECT_GE(definitional_margin(sk, Y, x), -1e-9);
              ++faces;
            }
          }
        }
      }
    }
  }
  EXPECT_GT(faces, 1000u);
}

// Crossings: on the skin to 1e-10 rho^2, in the cell of their patch, odd for opposite ends,
// and the same as the sign changes of F sampled densely.
TEST(SkinSurface, SegmentCrossingsAreOnTheSkinInTheirCellAndComplete) {
  test::Rng rng;
  std::size_t crossings = 0, odd = 0;
  for (int config = 0; config < 21; ++config) {
    const auto sp = random_spheres(rng, rng.uniform_int(2, 8));
    const double s = config % 3 == 0 ? 0.3 : (config % 3 == 1 ? 0.5 : 0.7);
    const Skin sk(sp, {s});
    for (int seg = 0; seg < 15; ++seg) {
      // half of them from a sphere centre (inside), the others between random points
      const Point3 a = seg % 2 ? sp[rng.index(sp.size())].p : test::uniform_point(rng, -1.5, 4.5);
      const Point3 b = test::uniform_point(rng, -1.5, 4.5);
      const std::vector<Crossing> xs = sk.intersect_segment(a, b);
      for (std::size_t i = 0; i < xs.size(); ++i) {
        const Crossing& c = xs[i];
        const double rho = sk.local_length_scale_in(c.cell, c.point);
        EXPECT_LE(std::abs(test::skin_oracle_value(sp, s, c.point)), 1e-10 * rho * rho);
        EXPECT_GE(definitional_margin(sk, c.cell, c.point), -1e-9);
        if (i > 0) {
          EXPECT_GE(c.t, xs[i - 1].t);
          EXPECT_NE(c.entering, xs[i - 1].entering);
        }
        ++crossings;
      }
      const double fa = test::skin_oracle_value(sp, s, a), fb = test::skin_oracle_value(sp, s, b);
      if ((fa > 0) != (fb > 0)) {
        EXPECT_EQ(xs.size() % 2, 1u);
        ++odd;
      }
      // Dense sampling of the oracle: every sign change brackets one crossing.
      constexpr int kSamples = 1000;
      std::vector<double> changes;
      double prev = fa;
      for (int k = 1; k <= kSamples; ++k) {
        const double t = static_cast<double>(k) / kSamples;
        const double f = test::skin_oracle_value(sp, s, a + t * (b - a));
        if ((f > 0) != (prev > 0)) changes.push_back(t);
        prev = f;
      }
      ASSERT_EQ(changes.size(), xs.size());
      for (std::size_t i = 0; i < xs.size(); ++i) {
        EXPECT_LE(xs[i].t, changes[i] + 1e-12);
        EXPECT_GE(xs[i].t, changes[i] - 1.0 / kSamples - 1e-12);
      }
    }
  }
  EXPECT_GT(crossings, 200u);
  EXPECT_GT(odd, 100u);
}

TEST(SkinSurface, HostileQueriesReturnNothing) {
  const std::vector<WeightedPoint> sp{WeightedPoint::from_radius({0, 0, 0}, 1),
                                      WeightedPoint::from_radius({1, 0, 0}, 1)};
  const Skin sk(sp, {0.5});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(sk.locate({nan, 0, 0}).valid());
  EXPECT_TRUE(std::isnan(sk.value({0, nan, 0})));
  EXPECT_TRUE(sk.intersect_segment({0, 0, 0}, {inf, 0, 0}).empty());
  EXPECT_TRUE(sk.intersect_ray({0, 0, 0}, {nan, 1, 0}).empty());
  EXPECT_TRUE(sk.intersect_ray({0, 0, 0}, {0, 0, 0}).empty());
  EXPECT_FALSE(sk.project({0, 0, nan}, {1, 0, 0}).has_value());
  EXPECT_FALSE(sk.closest_point({inf, 0, 0}).has_value());
  // far away points still locate and evaluate
  EXPECT_GT(sk.value({1e12, -3e11, 5e10}), 0);
  const auto far = sk.project({1e9, 0, 0}, {-1, 0, 0});
  ASSERT_TRUE(far.has_value());
  // the line's parameter spans 1e9: the point is exact to rounding of that (1e-16 relative)
  EXPECT_NEAR(far->point.x, 1 + std::sqrt(0.5), 1e-6);
  const std::vector<WeightedPoint> none;
  const Skin empty(none, {0.5});
  EXPECT_EQ(empty.value({0, 0, 0}), inf);
  EXPECT_TRUE(empty.components().empty());
  EXPECT_TRUE(empty.intersect_segment({0, 0, 0}, {1, 1, 1}).empty());
  EXPECT_THROW(Skin(sp, {1.0}), std::invalid_argument);
  EXPECT_THROW(Skin(sp, {0.0}), std::invalid_argument);
}

TEST(SkinSurface, RaysAndProjectionsLandOnTheSkin) {
  test::Rng rng;
  for (int config = 0; config < 20; ++config) {
    const auto sp = random_spheres(rng, rng.uniform_int(2, 8));
    const Skin sk(sp, {0.5});
    for (int k = 0; k < 30; ++k) {
      const Point3 x = test::uniform_point(rng, -1, 4);
      const Vec3 d = random_unit(rng);
      const auto ray = sk.intersect_ray(x, d);
      // A ray ends outside: it enters as often as it leaves, plus one if it starts inside.
      const bool inside = test::skin_oracle_value(sp, 0.5, x) <= 0;
      EXPECT_EQ(ray.size() % 2, inside ? 1u : 0u);
      const auto pr = sk.project(x, d);
      if (!pr) continue;
      const double rho = sk.local_length_scale_in(pr->cell, pr->point);
      EXPECT_LE(std::abs(test::skin_oracle_value(sp, 0.5, pr->point)), 1e-10 * rho * rho);
      // the nearest crossing of the whole line
      const auto back = sk.intersect_ray(x, -d);
      double nearest = std::numeric_limits<double>::infinity();
      if (!ray.empty()) nearest = ray[0].t;
      if (!back.empty()) nearest = std::min(nearest, back[0].t);
      EXPECT_NEAR(std::abs(pr->t), nearest, 1e-12);
    }
  }
}

TEST(SkinSurface, ClosestPointIsANormalFootPoint) {
  test::Rng rng;
  std::size_t checked = 0;
  for (int config = 0; config < 10; ++config) {
    const auto sp = random_spheres(rng, rng.uniform_int(2, 8));
    const Skin sk(sp, {0.5});
    for (int k = 0; k < 40; ++k) {
      const Point3 c = sp[rng.index(sp.size())].p;
      const Point3 on = oracle_skin_point(sp, 0.5, c, c + 8.0 * random_unit(rng));
      const MixedCell cell = sk.locate(on);
      const double rho = sk.local_length_scale_in(cell, on);
      const Point3 x =
          on + 0.2 * rho * rng.uniform(-1, 1) * sk.normal(on) + 0.05 * rho * random_unit(rng);
      const auto foot = sk.closest_point(x);
      ASSERT_TRUE(foot.has_value());
      const double r2 = sk.local_length_scale_in(foot->cell, foot->point);
      EXPECT_LE(std::abs(test::skin_oracle_value(sp, 0.5, foot->point)), 1e-10 * r2 * r2);
      // x - foot is normal to the skin at foot
      const Vec3 v = x - foot->point;
      const Vec3 n = sk.normal(foot->point);
      if (norm(v) > 1e-9) {
        EXPECT_GE(std::abs(dot(v / norm(v), n)), 1 - 1e-9);
      }
      // and no skin point found along random lines through x is closer
      for (int j = 0; j < 20; ++j) {
        const auto p = sk.project(x, random_unit(rng));
        if (p) {
          EXPECT_GE(norm(p->point - x), norm(v) - 1e-12);
        }
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 400u);
}

// rho on random skin points: Lipschitz (s = 1/2, thesis §2.2.3), and the reciprocal of the
// larger principal curvature of F = 0 (finite differences of the oracle, any s).
TEST(SkinSurface, LocalLengthScaleIsLipschitzAndTheCurvatureRadius) {
  test::Rng rng;
  for (int config = 0; config < 12; ++config) {
    const auto sp = random_spheres(rng, rng.uniform_int(2, 8));
    const Skin sk(sp, {0.5});
    std::vector<std::pair<Point3, double>> pts;
    for (int k = 0; k < 150; ++k) {
      const Point3 c = sp[rng.index(sp.size())].p;
      const auto xs = sk.intersect_segment(c, c + 6.0 * random_unit(rng));
      for (const Crossing& x : xs)
        pts.emplace_back(x.point, sk.local_length_scale_in(x.cell, x.point));
    }
    ASSERT_GT(pts.size(), 100u);
    for (std::size_t i = 0; i < pts.size(); ++i)
      for (std::size_t j = i + 1; j < pts.size(); ++j)
        EXPECT_LE(std::abs(pts[i].second - pts[j].second),
                  norm(pts[i].first - pts[j].first) * (1 + 1e-9) + 1e-12);
  }
  std::size_t checked = 0;
  for (const double s : {0.3, 0.5, 0.7}) {
    for (int config = 0; config < 8; ++config) {
      const auto sp = random_spheres(rng, rng.uniform_int(2, 6));
      const Skin sk(sp, {s});
      for (int k = 0; k < 40; ++k) {
        const Point3 c = sp[rng.index(sp.size())].p;
        const auto xs = sk.intersect_segment(c, c + 6.0 * random_unit(rng));
        if (xs.empty()) continue;
        const Point3 x = xs[0].point;
        const double rho = sk.local_length_scale_in(xs[0].cell, x);
        const double h = 1e-3 * rho;
        // The stencil must stay in one patch: same oracle support everywhere on it.
        const auto base = test::skin_oracle(sp, s, x).support;
        bool same = true;
        double f[3][3][3];
        for (int a = 0; a < 3 && same; ++a)
          for (int b = 0; b < 3 && same; ++b)
            for (int e = 0; e < 3 && same; ++e) {
              const Point3 y{x.x + (a - 1) * h, x.y + (b - 1) * h, x.z + (e - 1) * h};
              const auto o = test::skin_oracle(sp, s, y);
              same = o.support == base;
              f[a][b][e] = o.value;
            }
        if (!same) continue;
        // gradient and Hessian by central differences (exact for a quadratic)
        const Vec3 g{(f[2][1][1] - f[0][1][1]) / (2 * h), (f[1][2][1] - f[1][0][1]) / (2 * h),
                     (f[1][1][2] - f[1][1][0]) / (2 * h)};
        double H[3][3];
        auto at = [&](int i, int j, int k2) { return f[i][j][k2]; };
        H[0][0] = (at(2, 1, 1) - 2 * at(1, 1, 1) + at(0, 1, 1)) / (h * h);
        H[1][1] = (at(1, 2, 1) - 2 * at(1, 1, 1) + at(1, 0, 1)) / (h * h);
        H[2][2] = (at(1, 1, 2) - 2 * at(1, 1, 1) + at(1, 1, 0)) / (h * h);
        H[0][1] = H[1][0] = (at(2, 2, 1) - at(2, 0, 1) - at(0, 2, 1) + at(0, 0, 1)) / (4 * h * h);
        H[0][2] = H[2][0] = (at(2, 1, 2) - at(2, 1, 0) - at(0, 1, 2) + at(0, 1, 0)) / (4 * h * h);
        H[1][2] = H[2][1] = (at(1, 2, 2) - at(1, 2, 0) - at(1, 0, 2) + at(1, 0, 0)) / (4 * h * h);
        const double gl = norm(g);
        const Vec3 n = g / gl;
        const Vec3 helper = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
        Vec3 t1 = cross(n, helper);
        t1 = t1 / norm(t1);
        const Vec3 t2 = cross(n, t1);
        auto form = [&](Vec3 u, Vec3 v) {
          double r = 0;
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) r += u[i] * H[i][j] * v[j];
          return r / gl;
        };
        const double m11 = form(t1, t1), m12 = form(t1, t2), m22 = form(t2, t2);
        const double mean = (m11 + m22) / 2;
        const double disc = std::sqrt((m11 - m22) * (m11 - m22) / 4 + m12 * m12);
        const double kmax = std::max(std::abs(mean + disc), std::abs(mean - disc));
        EXPECT_NEAR(1 / kmax, rho, 1e-4 * rho) << "s=" << s;
        if (s == 0.5) {
          EXPECT_NEAR(rho, norm(x - sk.centre(xs[0].cell)), 1e-12 * rho);
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 300u);
}

}  // namespace
}  // namespace skinmesh
