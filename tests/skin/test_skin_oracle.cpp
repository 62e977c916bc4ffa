// SPDX-License-Identifier: MIT
// The definitional skin oracle (support/skin_oracle.hpp) checked against computations that share
// nothing with its enumeration: the closed form for one sphere, a one-dimensional quadratic
// (interpolated vertex and a dense grid) for two, an accelerated projected-gradient solver on
// the simplex plus a Frank-Wolfe duality-gap certificate for 3..8, a Lipschitz bound along
// segments, the shrunk centres inside the body, and the hand-derived skin point on the axis of
// two equal spheres.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/report.hpp"
#include "support/skin_oracle.hpp"
#include "support/test_random.hpp"

namespace skinmesh::test {
namespace {

constexpr std::array<double, 3> kShrinks = {0.3, 0.5, 0.7};

Vec3 as_vec(const Point3& p) { return p - Point3{}; }

std::vector<WeightedPoint> random_spheres(Rng& rng, std::size_t n) {
  std::vector<WeightedPoint> spheres;
  for (std::size_t i = 0; i < n; ++i) spheres.push_back(uniform_weighted(rng, -1.5, 1.5, 0.2, 1.2));
  return spheres;
}

// The objective of F at a full lambda (one entry per sphere), straight from the definition:
// ||x - sum l_i z_i||^2 - s (sum l_i w_i + ||sum l_i z_i||^2 - sum l_i ||z_i||^2).
double objective(const std::vector<WeightedPoint>& spheres, double s, const Point3& x,
                 const std::vector<double>& lambda) {
  Vec3 p{};
  double sum_w = 0;
  double sum_zz = 0;
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const Vec3 z = as_vec(spheres[i].p);
    p = p + lambda[i] * z;
    sum_w += lambda[i] * spheres[i].w;
    sum_zz += lambda[i] * squared_norm(z);
  }
  return squared_norm(as_vec(x) - p) - s * (sum_w + squared_norm(p) - sum_zz);
}

// Its gradient in lambda: -2 (x - p).z_i - s (w_i + 2 p.z_i - ||z_i||^2).
std::vector<double> gradient(const std::vector<WeightedPoint>& spheres, double s, const Point3& x,
                             const std::vector<double>& lambda) {
  Vec3 p{};
  for (std::size_t i = 0; i < spheres.size(); ++i) p = p + lambda[i] * as_vec(spheres[i].p);
  const Vec3 r = as_vec(x) - p;
  std::vector<double> g(spheres.size());
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const Vec3 z = as_vec(spheres[i].p);
    g[i] = -2 * dot(r, z) - s * (spheres[i].w + 2 * dot(p, z) - squared_norm(z));
  }
  return g;
}

// Euclidean projection onto the standard simplex (sort, find the threshold, clip).
std::vector<double> project_to_simplex(const std::vector<double>& u) {
  std::vector<double> sorted = u;
  std::sort(sorted.begin(), sorted.end(), [](double a, double b) { return a > b; });
  double prefix = 0;
  double theta = 0;
  for (std::size_t j = 0; j < sorted.size(); ++j) {
    prefix += sorted[j];
    const double t = (prefix - 1) / static_cast<double>(j + 1);
    if (sorted[j] - t > 0) theta = t;
  }
  std::vector<double> out(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) out[i] = std::max(u[i] - theta, 0.0);
  return out;
}

// One projected-gradient step from lambda with step length `step`.
std::vector<double> gradient_step(const std::vector<WeightedPoint>& spheres, double s,
                                  const Point3& x, const std::vector<double>& lambda, double step) {
  const std::vector<double> g = gradient(spheres, s, x, lambda);
  std::vector<double> u(lambda.size());
  for (std::size_t i = 0; i < lambda.size(); ++i) u[i] = lambda[i] - step * g[i];
  return project_to_simplex(u);
}

// The Frank-Wolfe gap g.lambda - min_i g_i (g the gradient at lambda): for a convex objective
// on the simplex it bounds f(lambda) - min f from above, and it is 0 exactly at a minimiser.
double frank_wolfe_gap(const std::vector<WeightedPoint>& spheres, double s, const Point3& x,
                       const std::vector<double>& lambda) {
  const std::vector<double> g = gradient(spheres, s, x, lambda);
  double g_dot = 0;
  for (std::size_t i = 0; i < g.size(); ++i) g_dot += g[i] * lambda[i];
  return g_dot - *std::min_element(g.begin(), g.end());
}

struct Iterated {
  std::vector<double> lambda;
  bool converged = false;
};

// Accelerated projected gradient (FISTA with function-value restart) from the barycentre, step
// 1/L with L = 2 (1 - s) sum ||z_i - c||^2 (c the centroid) >= the curvature of the objective
// along the simplex. Stops when the Frank-Wolfe gap certifies the value to 1e-12 relative
// (converged), or after 100000 iterations.
Iterated projected_gradient(const std::vector<WeightedPoint>& spheres, double s, const Point3& x) {
  const std::size_t n = spheres.size();
  Vec3 c{};
  for (const WeightedPoint& b : spheres) c = c + as_vec(b.p);
  c = c / static_cast<double>(n);
  double trace = 0;
  for (const WeightedPoint& b : spheres) trace += squared_norm(as_vec(b.p) - c);
  const double step = 1 / (2 * (1 - s) * trace);

  Iterated out;
  out.lambda.assign(n, 1.0 / static_cast<double>(n));
  std::vector<double>& lambda = out.lambda;
  std::vector<double> y = lambda;
  double t = 1;
  double f = objective(spheres, s, x, lambda);
  for (int it = 0; it < 100000; ++it) {
    if (frank_wolfe_gap(spheres, s, x, lambda) <= 1e-12 * std::max(1.0, std::fabs(f))) {
      out.converged = true;
      break;
    }
    const std::vector<double> plain = gradient_step(spheres, s, x, lambda, step);
    std::vector<double> next = gradient_step(spheres, s, x, y, step);
    double f_next = objective(spheres, s, x, next);
    if (f_next > f) {  // momentum overshot: restart it, take the plain (monotone) step
      t = 1;
      next = plain;
      f_next = objective(spheres, s, x, next);
    }
    const double t_next = (1 + std::sqrt(1 + 4 * t * t)) / 2;
    for (std::size_t i = 0; i < n; ++i) {
      y[i] = next[i] + (t - 1) / t_next * (next[i] - lambda[i]);
    }
    lambda = next;
    f = f_next;
    t = t_next;
  }
  return out;
}

std::vector<double> full_lambda(const SkinOracle& o, std::size_t n) {
  std::vector<double> lambda(n, 0.0);
  for (std::size_t i = 0; i < o.support.size(); ++i) lambda[o.support[i]] = o.lambda[i];
  return lambda;
}

std::string describe(const std::vector<WeightedPoint>& spheres, double s, const Point3& x) {
  std::ostringstream out;
  out << "s=" << hex(s) << " x=" << hex(x) << " spheres:";
  for (const WeightedPoint& b : spheres) out << ' ' << hex(b);
  return out.str();
}

// The returned minimiser is well formed: ascending support, positive lambdas summing to 1.
void expect_well_formed(const SkinOracle& o, std::size_t n) {
  ASSERT_EQ(o.support.size(), o.lambda.size());
  ASSERT_FALSE(o.support.empty());
  EXPECT_LE(o.support.size(), 4u);
  EXPECT_TRUE(std::is_sorted(o.support.begin(), o.support.end()));
  EXPECT_TRUE(std::adjacent_find(o.support.begin(), o.support.end()) == o.support.end());
  for (std::size_t i = 0; i < o.support.size(); ++i) {
    EXPECT_LT(o.support[i], n);
    EXPECT_GT(o.lambda[i], 0.0);
  }
  EXPECT_NEAR(std::accumulate(o.lambda.begin(), o.lambda.end(), 0.0), 1.0, 1e-14);
}

TEST(SkinOracle, OneSphereIsTheShrunkPowerDistance) {
  Rng rng;
  Mismatches bad("one sphere");
  for (const double s : kShrinks) {
    for (int trial = 0; trial < 200; ++trial) {
      const std::vector<WeightedPoint> spheres = {uniform_weighted(rng, -3, 3, 0.01, 4)};
      const Point3 x = uniform_point(rng, -5, 5);
      const double d2 = squared_distance(x, spheres[0].p);
      const double expected = d2 - s * spheres[0].w;
      const SkinOracle o = skin_oracle(spheres, s, x);
      expect_well_formed(o, 1);
      if (std::fabs(o.value - expected) > 1e-12 * (d2 + s * spheres[0].w)) {
        bad.add(describe(spheres, s, x) + " F=" + hex(o.value) + " expected " + hex(expected));
      }
      EXPECT_EQ(skin_oracle_value(spheres, s, x), o.value);
    }
  }
}

TEST(SkinOracle, TwoSpheresMatchTheOneDimensionalMinimum) {
  Rng rng;
  Mismatches bad("two spheres");
  int interior = 0;
  int clamped = 0;
  constexpr int kGrid = 100000;
  for (const double s : kShrinks) {
    for (int trial = 0; trial < 30; ++trial) {
      const std::vector<WeightedPoint> spheres = random_spheres(rng, 2);
      // Half the queries near the segment of centres, where the minimum is often interior.
      const double t0 = rng.uniform(-0.3, 1.3);
      const Point3 x = rng.coin() ? affine_combination(spheres[0].p, spheres[1].p, t0) +
                                        Vec3{rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3),
                                             rng.uniform(-0.3, 0.3)}
                                  : uniform_point(rng, -2.5, 2.5);
      const auto f = [&](double t) { return objective(spheres, s, x, {1 - t, t}); };
      // f is a quadratic a t^2 + b t + c: interpolate it at 0, 1/2, 1.
      const double f0 = f(0), fh = f(0.5), f1 = f(1);
      const double a = 2 * f0 - 4 * fh + 2 * f1;
      const double b = f1 - f0 - a;
      ASSERT_GT(a, 0.0) << describe(spheres, s, x);
      const double vertex = -b / (2 * a);
      const double t_star = std::clamp(vertex, 0.0, 1.0);
      const double expected = f(t_star);

      const SkinOracle o = skin_oracle(spheres, s, x);
      expect_well_formed(o, 2);
      const double scale = std::max(1.0, std::fabs(expected));
      if (std::fabs(o.value - expected) > 1e-10 * scale) {
        bad.add(describe(spheres, s, x) + " F=" + hex(o.value) + " vertex value " + hex(expected));
      }
      // The minimiser: both spheres when the vertex is well inside [0, 1], else the end.
      if (vertex > 1e-6 && vertex < 1 - 1e-6) {
        ++interior;
        ASSERT_EQ(o.support, (std::vector<std::uint32_t>{0, 1})) << describe(spheres, s, x);
        EXPECT_NEAR(o.lambda[1], t_star, 1e-9) << describe(spheres, s, x);
      } else if (vertex < -1e-6 || vertex > 1 + 1e-6) {
        ++clamped;
        EXPECT_EQ(o.support, (std::vector<std::uint32_t>{vertex > 1 ? 1u : 0u}))
            << describe(spheres, s, x);
      }

      double grid_min = f(0);
      for (int k = 1; k < kGrid; ++k) {
        grid_min = std::min(grid_min, f(static_cast<double>(k) / (kGrid - 1)));
      }
      if (grid_min < o.value - 1e-12 * scale || grid_min - o.value > 1e-8 * scale) {
        bad.add(describe(spheres, s, x) + " F=" + hex(o.value) + " grid min " + hex(grid_min));
      }
    }
  }
  EXPECT_GT(interior, 10);
  EXPECT_GT(clamped, 10);
}

TEST(SkinOracle, ManySpheresMatchProjectedGradient) {
  Rng rng;
  Mismatches bad("3..8 spheres");
  std::vector<int> support_sizes(5, 0);
  int unconverged = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = static_cast<std::size_t>(rng.uniform_int(3, 8));
    std::vector<WeightedPoint> spheres = random_spheres(rng, n);
    // Families: general position; all centres coplanar (every 4-subset affinely dependent);
    // a repeated centre with another weight and a collinear triple.
    if (trial % 4 == 2) {
      for (WeightedPoint& b : spheres) b.p.z = 0;
    } else if (trial % 4 == 3) {
      spheres[1].p = spheres[0].p;
      spheres[2].p = affine_combination(spheres[0].p, spheres.back().p, 0.5);
    }
    const double s =
        trial < 150 ? kShrinks[static_cast<std::size_t>(trial % 3)] : rng.uniform(0.05, 0.95);
    for (int q = 0; q < 4; ++q) {
      // Half the queries uniform, half near the centroid of the centres (inside their hull).
      Vec3 centroid{};
      for (const WeightedPoint& b : spheres) centroid = centroid + as_vec(b.p);
      const Point3 x = q % 2 == 0 ? uniform_point(rng, -2.5, 2.5)
                                  : Point3{} + centroid / static_cast<double>(n) +
                                        (uniform_point(rng, -0.5, 0.5) - Point3{});
      const std::string what = describe(spheres, s, x);
      const SkinOracle o = skin_oracle(spheres, s, x);
      expect_well_formed(o, n);
      ++support_sizes[o.support.size()];
      const double scale = std::max(1.0, std::fabs(o.value));

      // The oracle's minimiser, evaluated by the definition, has the oracle's value.
      const std::vector<double> lo = full_lambda(o, n);
      const double f_oracle = objective(spheres, s, x, lo);
      if (std::fabs(f_oracle - o.value) > 1e-12 * scale) {
        bad.add(what + " F=" + hex(o.value) + " but the objective at its lambda is " +
                hex(f_oracle));
      }
      // Certificate: the Frank-Wolfe gap g.lambda - min_i g_i bounds f(lambda) - F from above.
      const double gap = frank_wolfe_gap(spheres, s, x, lo);
      if (gap > 1e-12 * scale) bad.add(what + " duality gap " + hex(gap));

      // An independent iterative solver converges to the same value (never below it).
      const Iterated pgd = projected_gradient(spheres, s, x);
      if (!pgd.converged) ++unconverged;  // the value is still an upper bound, checked below
      const double f_pgd = objective(spheres, s, x, pgd.lambda);
      if (f_pgd < o.value - 1e-12 * scale || f_pgd - o.value > 1e-8 * scale) {
        bad.add(what + " F=" + hex(o.value) + " projected gradient " + hex(f_pgd));
      }
      // Each sphere alone is a feasible combination.
      for (const WeightedPoint& b : spheres) {
        const double single = squared_distance(x, b.p) - s * b.w;
        if (o.value > single + 1e-12 * std::max(1.0, std::fabs(single))) {
          bad.add(what + " F=" + hex(o.value) + " above a single sphere's " + hex(single));
        }
      }
    }
  }
  // The iterative solver reached its certificate (nearly) always: 1200 queries.
  EXPECT_LE(unconverged, 6);
  // The inputs reach every kind of cell.
  for (std::size_t k = 1; k <= 4; ++k) {
    EXPECT_GT(support_sizes[k], 5) << "support size " << k;
  }
}

TEST(SkinOracle, IsLipschitzAlongSegments) {
  // Every objective term is |x - p|^2 - s w_lambda with p in the hull of the centres, whose
  // gradient 2 (x - p) has norm <= 2 (|x| + max |z_i|); a minimum of L-Lipschitz functions is
  // L-Lipschitz. The segments run from a little before one centre to a little past another
  // (so they cross cell boundaries), in 4000 steps of at most ~1.5e-3.
  Rng rng;
  Mismatches bad("continuity");
  constexpr int kSteps = 4000;
  int support_changes = 0;
  for (int segment = 0; segment < 8; ++segment) {
    const std::size_t n = static_cast<std::size_t>(rng.uniform_int(3, 6));
    const std::vector<WeightedPoint> spheres = random_spheres(rng, n);
    const double s = kShrinks[static_cast<std::size_t>(segment % 3)];
    double max_z = 0;
    for (const WeightedPoint& b : spheres) max_z = std::max(max_z, norm(as_vec(b.p)));
    const Vec3 along = spheres[1].p - spheres[0].p;
    const Point3 a = spheres[0].p - 0.1 * along;
    const Vec3 step = (1.2 / kSteps) * along;
    SkinOracle prev = skin_oracle(spheres, s, a);
    Point3 prev_x = a;
    for (int k = 1; k <= kSteps; ++k) {
      const Point3 x = a + static_cast<double>(k) * step;
      const SkinOracle cur = skin_oracle(spheres, s, x);
      const double gap = norm(x - prev_x);
      const double lipschitz = 2 * (std::max(norm(as_vec(x)), norm(as_vec(prev_x))) + max_z) * 1.01;
      if (std::fabs(cur.value - prev.value) > lipschitz * gap + 1e-12) {
        bad.add(describe(spheres, s, x) + " jump " + hex(cur.value - prev.value));
      }
      if (cur.support != prev.support) ++support_changes;
      prev = cur;
      prev_x = x;
    }
  }
  EXPECT_GT(support_changes, 0);  // the segments cross cell boundaries
}

TEST(SkinOracle, BodyContainsTheShrunkCentres) {
  Rng rng;
  Mismatches bad("centres");
  for (int trial = 0; trial < 60; ++trial) {
    const std::size_t n = static_cast<std::size_t>(rng.uniform_int(1, 8));
    const std::vector<WeightedPoint> spheres = random_spheres(rng, n);
    const double s = rng.uniform(0.05, 0.95);
    for (const WeightedPoint& b : spheres) {
      const double f = skin_oracle_value(spheres, s, b.p);
      if (f > -s * b.w + 1e-12) {
        bad.add(describe(spheres, s, b.p) + " F(z)=" + hex(f) + " > -s w=" + hex(-s * b.w));
      }
    }
  }
}

TEST(SkinOracle, SkinPointOnTheAxisBeyondTheSecondSphere) {
  // Spheres (0, w) and ((d, 0, 0), w), overlapping (d < 2 sqrt(w)). On the axis at x > d the
  // two-sphere stationary point has lambda_1 = (x - s d / 2) / ((1 - s) d) > 1, so only sphere
  // 1 is used and F(x) = (x - d)^2 - s w, zero at x = d + sqrt(s w).
  for (const double s : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    for (const double w : {0.25, 1.0, 4.0}) {
      for (const double frac : {0.2, 0.8, 1.5, 1.9}) {
        const double d = frac * std::sqrt(w);
        const std::vector<WeightedPoint> spheres = {{{0, 0, 0}, w}, {{d, 0, 0}, w}};
        const double x_skin = d + std::sqrt(s * w);
        const SkinOracle o = skin_oracle(spheres, s, {x_skin, 0, 0});
        EXPECT_NEAR(o.value, 0.0, 1e-14 * (1 + w)) << "s=" << s << " w=" << w << " d=" << d;
        EXPECT_EQ(o.support, (std::vector<std::uint32_t>{1})) << "s=" << s << " d=" << d;
        // Just outside and just inside.
        const double eps = 1e-6 * std::sqrt(w);
        EXPECT_GT(skin_oracle_value(spheres, s, {x_skin + eps, 0, 0}), 0.0);
        EXPECT_LT(skin_oracle_value(spheres, s, {x_skin - eps, 0, 0}), 0.0);
      }
    }
  }
}

TEST(SkinOracle, RejectsBadArguments) {
  const std::vector<WeightedPoint> one = {{{0, 0, 0}, 1}};
  EXPECT_THROW(skin_oracle({}, 0.5, {0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(skin_oracle(one, 0.0, {0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(skin_oracle(one, 1.0, {0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(skin_oracle(one, 0.5, {std::nan(""), 0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace skinmesh::test
