// SPDX-License-Identifier: MIT
// The exact predicates agree with the independent GMP oracle (tests/support/gmp_oracle.hpp).
//
// For every predicate of predicates.hpp: >= 100,000 uniform random inputs, >= 10,000
// near-degenerate inputs from the families of tests/support/test_random.hpp (grids nudged by
// ulps, nearly collinear / coplanar / co-spherical / co-orthogonal sets at unit scale, scaled by
// 2^k over 1e-30 .. 1e+30, translated far from the origin, and coordinates with independent
// exponents over 1e-30 .. 1e+30), and exactly degenerate integer inputs whose exact sign must be
// ZERO. Also the algebraic symmetries (antisymmetry under transpositions, symmetry of the 4- and
// 3-point tests in their sphere arguments), agreement of the counting instantiation with the
// default one, and a few configurations whose signs are derived by hand, which pin the oracle's
// conventions to the header's prose independently of both implementations.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <utility>

#include "skinmesh/kernel/predicate_stats.hpp"
#include "skinmesh/kernel/predicates.hpp"
#include "support/gmp_oracle.hpp"
#include "support/kernel_dispatch.hpp"
#include "support/report.hpp"
#include "support/test_random.hpp"

namespace skinmesh::test {
namespace {

using kernel::Axis;
using kernel::PredicateId;

std::string mismatch(const PredInfo& info, const Input& in, Sign expected, Sign got) {
  return std::string(info.name) + " expected " + sign_name(expected) + " got " + sign_name(got) +
         " on " + describe(in, info.arity, info.weighted);
}

class PredicateAgreement : public ::testing::TestWithParam<PredInfo> {};

// Uniform random input in boxes of random size and offset: the default entry point agrees with
// the oracle. orient2d: 100,000 for each dropped axis.
TEST_P(PredicateAgreement, UniformRandom) {
  const PredInfo& info = GetParam();
  Rng rng;
  Mismatches bad(std::string(info.name) + " uniform");
  const int axes = info.pred == Pred::kOrient2d ? 3 : 1;
  for (int axis = 0; axis < axes; ++axis) {
    for (int i = 0; i < 100000; ++i) {
      auto [in, expected] = draw(info, Family::kUniform, rng);
      if (info.pred == Pred::kOrient2d) {
        in.axis = static_cast<Axis>(axis);
        expected = *oracle_sign(info, in);
      }
      const Sign got = kernel_default(info.pred, in);
      if (got != expected) bad.add(mismatch(info, in, expected, got));
    }
  }
}

// Near-degenerate input of every family; the counting instantiation gives the same answer, and
// a fair share of these inputs really leaves the filter (otherwise the families would not test
// what they claim to).
TEST_P(PredicateAgreement, NearDegenerate) {
  const PredInfo& info = GetParam();
  Rng rng;
  Mismatches bad(std::string(info.name) + " near-degenerate");
  Mismatches counting(std::string(info.name) + " counting vs default");
  struct Quota {
    Family family;
    int count;
  };
  const std::array<Quota, 5> quotas = {{{Family::kNearDegenerate, 4000},
                                        {Family::kNearDegenerateScaled, 2000},
                                        {Family::kNearDegenerateTranslated, 1000},
                                        {Family::kGridNudged, 3000},
                                        {Family::kWideExponents, 2000}}};
  std::uint64_t total = 0;
  std::uint64_t past_filter = 0;
  int zeros = 0;
  for (const Quota& q : quotas) {
    kernel::reset_predicate_counters();
    for (int i = 0; i < q.count; ++i) {
      const auto [in, expected] = draw(info, q.family, rng);
      const Sign got = kernel_default(info.pred, in);
      if (got != expected)
        bad.add(std::string(name(q.family)) + ": " + mismatch(info, in, expected, got));
      const Sign counted = kernel_explicit<true>(info.pred, in);
      if (counted != got) counting.add(mismatch(info, in, got, counted));
      zeros += expected == Sign::kZero ? 1 : 0;
    }
    const kernel::PredicateCounters& c = kernel::predicate_counters();
    const std::uint64_t n = c.total(info.id);
    const std::uint64_t left = n - c(info.id, kernel::Stage::kFilter);
    std::fprintf(stderr, "  %-26s %-28s %5d inputs, %5.1f%% left the filter\n", info.name,
                 std::string(name(q.family)).c_str(), q.count,
                 n == 0 ? 0.0 : 100.0 * static_cast<double>(left) / static_cast<double>(n));
    // One counted call per <true> call (and per default call when the default counts too).
    const std::uint64_t calls_per_input = kernel::kPredicateCountersDefault ? 2 : 1;
    EXPECT_EQ(n, calls_per_input * static_cast<std::uint64_t>(q.count));
    total += n;
    past_filter += left;
  }
  std::fprintf(stderr, "  %s: %d of the near-degenerate inputs are exactly degenerate\n", info.name,
               zeros);
  EXPECT_GE(static_cast<double>(past_filter), 0.1 * static_cast<double>(total))
      << "the near-degenerate families hardly reach beyond the filter";
}

// Exactly degenerate integer configurations (as they are, and times 2^k, k in [-250, 250]): the
// exact sign is zero. The oracle must agree first (a check of the generator).
TEST_P(PredicateAgreement, ExactlyDegenerateIsZero) {
  const PredInfo& info = GetParam();
  Rng rng;
  Mismatches bad(std::string(info.name) + " exactly degenerate");
  for (int i = 0; i < 3000; ++i) {
    const Family f = i % 2 == 0 ? Family::kExactlyDegenerate : Family::kExactlyDegenerateScaled;
    const auto [in, expected] = draw(info, f, rng);
    ASSERT_EQ(expected, Sign::kZero) << "generator: " << describe(in, info.arity, info.weighted);
    const Sign got = kernel_default(info.pred, in);
    if (got != Sign::kZero) bad.add(mismatch(info, in, Sign::kZero, got));
    const Sign counted = kernel_explicit<true>(info.pred, in);
    if (counted != Sign::kZero) bad.add("counting: " + mismatch(info, in, Sign::kZero, counted));
  }
}

// 5,000 inputs of all families through both explicit instantiations and the default one.
TEST_P(PredicateAgreement, CountingInstantiationAgrees) {
  const PredInfo& info = GetParam();
  Rng rng;
  Mismatches bad(std::string(info.name) + " instantiations");
  const std::array<Family, 9> families = {Family::kUniform,
                                          Family::kGridNudged,
                                          Family::kNearDegenerate,
                                          Family::kNearDegenerateScaled,
                                          Family::kNearDegenerateTranslated,
                                          Family::kWideExponents,
                                          Family::kExactlyDegenerate,
                                          Family::kExactlyDegenerateScaled,
                                          Family::kExtremeExponents};
  for (int i = 0; i < 5000; ++i) {
    const Family f = families[static_cast<std::size_t>(i) % families.size()];
    const auto [in, expected] = draw(info, f, rng);
    const Sign with = kernel_explicit<true>(info.pred, in);
    const Sign without = kernel_explicit<false>(info.pred, in);
    const Sign by_default = kernel_default(info.pred, in);
    if (with != expected) bad.add("<true> " + mismatch(info, in, expected, with));
    if (without != expected) bad.add("<false> " + mismatch(info, in, expected, without));
    if (by_default != expected) bad.add("default " + mismatch(info, in, expected, by_default));
  }
}

// The exact stage's territory: 1e+-200, 1e-200 mixed with 1, subnormals, and exactly degenerate
// data scaled by 2^+-650 (2^+-400 for the weighted ones).
TEST_P(PredicateAgreement, ExtremeExponents) {
  const PredInfo& info = GetParam();
  Rng rng;
  Mismatches bad(std::string(info.name) + " extreme exponents");
  for (int i = 0; i < 1500; ++i) {
    const auto [in, expected] = draw(info, Family::kExtremeExponents, rng);
    const Sign got = kernel_default(info.pred, in);
    if (got != expected) bad.add(mismatch(info, in, expected, got));
  }
}

INSTANTIATE_TEST_SUITE_P(Predicates, PredicateAgreement, ::testing::ValuesIn(kPreds), param_name);

// ---- symmetries -------------------------------------------------------------------------------

Input swapped(const Input& in, std::size_t i, std::size_t j) {
  Input out = in;
  std::swap(out.x[i], out.x[j]);
  return out;
}

// Inputs for the symmetry tests: random, near-degenerate, grids, exactly degenerate.
template <class Check>
void for_symmetry_inputs(const PredInfo& info, Rng& rng, Check check) {
  const std::array<Family, 5> families = {Family::kUniform, Family::kNearDegenerate,
                                          Family::kGridNudged, Family::kExactlyDegenerate,
                                          Family::kExtremeExponents};
  for (const Family f : families) {
    for (int i = 0; i < 1500; ++i) check(make_input(info.id, f, rng));
  }
}

class Antisymmetry : public ::testing::TestWithParam<PredInfo> {};

// Swapping two arguments negates orient2d, orient3d, insphere and the 5-point power test (they
// are determinants: a transposition swaps two rows).
TEST_P(Antisymmetry, TranspositionNegates) {
  const PredInfo& info = GetParam();
  Rng rng;
  Mismatches bad(std::string(info.name) + " antisymmetry");
  for_symmetry_inputs(info, rng, [&](const Input& in) {
    const Sign s = kernel_default(info.pred, in);
    for (std::size_t i = 0; i < info.arity; ++i) {
      for (std::size_t j = i + 1; j < info.arity; ++j) {
        const Sign t = kernel_default(info.pred, swapped(in, i, j));
        if (t != -s) {
          bad.add("swap " + std::to_string(i) + "," + std::to_string(j) + ": " +
                  mismatch(info, in, -s, t));
        }
      }
    }
  });
}

INSTANTIATE_TEST_SUITE_P(Predicates, Antisymmetry,
                         ::testing::Values(kPreds[0], kPreds[1], kPreds[2], kPreds[3]), param_name);

class SphereSymmetry : public ::testing::TestWithParam<PredInfo> {};

// power_test(a,b,c,d) and orthosphere_power_sign(a,b,c,q) depend on the set {a,b,c} (the
// smallest orthosphere of a set); power_test(a,b,c) and orthosphere_power_sign(a,b,q) on {a,b}.
TEST_P(SphereSymmetry, PermutingTheSpheresKeepsTheSign) {
  const PredInfo& info = GetParam();
  Rng rng;
  Mismatches bad(std::string(info.name) + " symmetry");
  const std::size_t spheres = info.arity - 1;
  for_symmetry_inputs(info, rng, [&](const Input& in) {
    const Sign s = kernel_default(info.pred, in);
    for (std::size_t i = 0; i < spheres; ++i) {
      for (std::size_t j = i + 1; j < spheres; ++j) {
        const Sign t = kernel_default(info.pred, swapped(in, i, j));
        if (t != s) {
          bad.add("swap " + std::to_string(i) + "," + std::to_string(j) + ": " +
                  mismatch(info, in, s, t));
        }
      }
    }
    if (spheres == 3) {  // the two 3-cycles as well
      Input c1 = in;
      std::rotate(c1.x.begin(), c1.x.begin() + 1, c1.x.begin() + 3);
      Input c2 = in;
      std::rotate(c2.x.begin(), c2.x.begin() + 2, c2.x.begin() + 3);
      for (const Input& c : {c1, c2}) {
        const Sign t = kernel_default(info.pred, c);
        if (t != s) bad.add("3-cycle: " + mismatch(info, in, s, t));
      }
    }
  });
}

INSTANTIATE_TEST_SUITE_P(Predicates, SphereSymmetry,
                         ::testing::Values(kPreds[4], kPreds[5], kPreds[10], kPreds[11]),
                         param_name);

// orthosphere_power_sign is minus the matching power test, on every input.
TEST(PredicateRelations, OrthospherePowerSignIsMinusPowerTest) {
  Rng rng;
  Mismatches bad("orthosphere_power_sign vs power_test");
  const std::array<Family, 4> families = {Family::kUniform, Family::kNearDegenerate,
                                          Family::kExactlyDegenerate, Family::kGridNudged};
  for (const Family f : families) {
    for (int i = 0; i < 2000; ++i) {
      const Input in3 = make_input(PredicateId::kPowerTest3, f, rng);
      const Input in4 = make_input(PredicateId::kPowerTest4, f, rng);
      const auto& x = in3.x;
      const auto& y = in4.x;
      if (kernel::orthosphere_power_sign(x[0], x[1], x[2]) !=
          -kernel::power_test(x[0], x[1], x[2])) {
        bad.add("3: " + describe(in3, 3));
      }
      if (kernel::orthosphere_power_sign(y[0], y[1], y[2], y[3]) !=
          -kernel::power_test(y[0], y[1], y[2], y[3])) {
        bad.add("4: " + describe(in4, 4));
      }
    }
  }
}

// ---- documented zeros -----------------------------------------------------------------------

// power_test(a,b,c,d) is ZERO when a, b, c are collinear, power_test(a,b,c) when z_a == z_b,
// whatever the weights and the last sphere.
TEST(PredicateZeros, MissingOrthosphereGivesZero) {
  Rng rng;
  for (int i = 0; i < 2000; ++i) {
    const Point3 a = uniform_point(rng, -8, 8);
    const Vec3 u = int_vec(rng, 8);
    const Point3 a_int{std::round(a.x), std::round(a.y), std::round(a.z)};
    const WeightedPoint p{a_int, rng.uniform(-4, 4)};
    const WeightedPoint q{a_int + 2.0 * u, rng.uniform(-4, 4)};
    const WeightedPoint r{a_int - 3.0 * u, rng.uniform(-4, 4)};
    const WeightedPoint d = uniform_weighted(rng, -8, 8, -4, 4);
    const WeightedPoint same{a_int, rng.uniform(-4, 4)};
    EXPECT_EQ(kernel::power_test(p, q, r, d), Sign::kZero) << hex(p) << hex(q) << hex(r) << hex(d);
    EXPECT_EQ(oracle::power_test(p, q, r, d), Sign::kZero);
    EXPECT_EQ(kernel::power_test(p, same, d), Sign::kZero) << hex(p) << hex(same) << hex(d);
    EXPECT_EQ(oracle::power_test(p, same, d), Sign::kZero);
  }
}

// ---- hand-derived configurations ------------------------------------------------------------

// Signs worked out by hand from the prose of predicates.hpp, for the oracle and the kernel:
// if the oracle disagreed with the header's conventions these would say so.
TEST(PredicateConventions, HandDerivedSigns) {
  const Point3 o{0, 0, 0}, ex{1, 0, 0}, ey{0, 1, 0}, ez{0, 0, 1};
  const auto both = [](Sign kernel_value, Sign oracle_value, Sign expected, const char* what) {
    EXPECT_EQ(oracle_value, expected) << "oracle: " << what;
    EXPECT_EQ(kernel_value, expected) << "kernel: " << what;
  };
  // (b-a) x (c-a) = ez and d - a = ez: d on the positive side.
  both(kernel::orient3d(o, ex, ey, ez), oracle::orient3d(o, ex, ey, ez), Sign::kPositive,
       "orient3d(o, ex, ey, ez)");
  both(kernel::orient3d(ex, o, ey, ez), oracle::orient3d(ex, o, ey, ez), Sign::kNegative,
       "orient3d(ex, o, ey, ez)");
  // Counter-clockwise triangles in each projection plane (axes in cyclic order).
  both(kernel::orient2d(o, ex, ey, Axis::kZ), oracle::orient2d(o, ex, ey, Axis::kZ),
       Sign::kPositive, "orient2d drop z: (x,y) = (0,0),(1,0),(0,1)");
  both(kernel::orient2d(o, ey, ez, Axis::kX), oracle::orient2d(o, ey, ez, Axis::kX),
       Sign::kPositive, "orient2d drop x: (y,z) = (0,0),(1,0),(0,1)");
  both(kernel::orient2d(o, ez, ex, Axis::kY), oracle::orient2d(o, ez, ex, Axis::kY),
       Sign::kPositive, "orient2d drop y: (z,x) = (0,0),(1,0),(0,1)");
  both(kernel::orient2d(o, ex, ey, Axis::kY), oracle::orient2d(o, ex, ey, Axis::kY), Sign::kZero,
       "orient2d drop y of points with z = 0: collinear projections");
  // Circumsphere of (o, ex, ey, ez): centre (1/2,1/2,1/2), squared radius 3/4.
  const Point3 inside{0.25, 0.25, 0.25}, outside{2, 2, 2}, on{1, 1, 0};
  both(kernel::insphere(o, ex, ey, ez, inside), oracle::insphere(o, ex, ey, ez, inside),
       Sign::kPositive, "insphere inside, positive orientation");
  both(kernel::insphere(ex, o, ey, ez, inside), oracle::insphere(ex, o, ey, ez, inside),
       Sign::kNegative, "insphere inside, negative orientation");
  both(kernel::insphere(o, ex, ey, ez, outside), oracle::insphere(o, ex, ey, ez, outside),
       Sign::kNegative, "insphere outside");
  both(kernel::insphere(o, ex, ey, ez, on), oracle::insphere(o, ex, ey, ez, on), Sign::kZero,
       "insphere on the sphere (a cube corner)");
  // Weighted: e at the orthosphere's centre, pi(z, e) = -w_e; closer than orthogonal iff
  // -w_e < 3/4.
  const WeightedPoint a{o, 0}, b{ex, 0}, c{ey, 0}, d{ez, 0};
  const WeightedPoint e_in{{0.5, 0.5, 0.5}, -0.5}, e_out{{0.5, 0.5, 0.5}, -1.0};
  both(kernel::power_test(a, b, c, d, e_in), oracle::power_test(a, b, c, d, e_in), Sign::kPositive,
       "power_test5 closer than orthogonal");
  both(kernel::power_test(a, b, c, d, e_out), oracle::power_test(a, b, c, d, e_out),
       Sign::kNegative, "power_test5 further than orthogonal");
  both(kernel::power_test(b, a, c, d, e_in), oracle::power_test(b, a, c, d, e_in), Sign::kNegative,
       "power_test5 closer than orthogonal, negative orientation");
  // Smallest orthosphere of (0,0,0), (2,0,0), (0,2,0), zero weights: centre (1,1,0), w = 2.
  const WeightedPoint p0{o, 0}, p1{{2, 0, 0}, 0}, p2{{0, 2, 0}, 0};
  const WeightedPoint near4{{1, 1, 1}, 0}, far4{{1, 1, 2}, 0};  // pi = 1 < 2 ; pi = 4 > 2
  both(kernel::power_test(p0, p1, p2, near4), oracle::power_test(p0, p1, p2, near4),
       Sign::kPositive, "power_test4 closer than orthogonal (off the plane)");
  both(kernel::power_test(p0, p1, p2, far4), oracle::power_test(p0, p1, p2, far4), Sign::kNegative,
       "power_test4 further than orthogonal");
  both(kernel::orthosphere_power_sign(p0, p1, p2, near4),
       oracle::orthosphere_power_sign(p0, p1, p2, near4), Sign::kNegative,
       "orthosphere_power_sign3 closer than orthogonal");
  // Smallest orthosphere of (0,0,0), (2,0,0), zero weights: centre (1,0,0), w = 1.
  const WeightedPoint near3{{1, 0.5, 0}, 0}, far3{{1, 2, 0}, 0}, on3{{1, 0, 1}, 0};
  both(kernel::power_test(p0, p1, near3), oracle::power_test(p0, p1, near3), Sign::kPositive,
       "power_test3 closer");
  both(kernel::power_test(p0, p1, far3), oracle::power_test(p0, p1, far3), Sign::kNegative,
       "power_test3 further");
  both(kernel::power_test(p0, p1, on3), oracle::power_test(p0, p1, on3), Sign::kZero,
       "power_test3 orthogonal (Thales)");
  both(kernel::orthosphere_power_sign(p0, p1, far3), oracle::orthosphere_power_sign(p0, p1, far3),
       Sign::kPositive, "orthosphere_power_sign2 further");
  // Two spheres: |z_a - z_b|^2 + w_a - w_b = 1 + 1 - 3 < 0.
  const WeightedPoint s1{o, 1}, s3{ex, 3}, s1b{ex, 1};
  both(kernel::power_test(s1, s3), oracle::power_test(s1, s3), Sign::kPositive,
       "power_test2 b closer");
  both(kernel::power_test(s1, s1b), oracle::power_test(s1, s1b), Sign::kNegative,
       "power_test2 b further");
  both(kernel::power_test(s1, WeightedPoint{o, 2}), oracle::power_test(s1, WeightedPoint{o, 2}),
       Sign::kPositive, "power_test2 same centre, w_b > w_a");
  // Orthosphere weights: two unit balls 4 apart: w = 4 - 1 = 3 > 0; radius sqrt 5: 4 - 5 < 0.
  const WeightedPoint u1{o, 1}, u2{{4, 0, 0}, 1}, v1{o, 5}, v2{{4, 0, 0}, 5};
  both(kernel::orthosphere_weight_sign(u1, u2), *oracle::orthosphere_weight_sign(u1, u2),
       Sign::kPositive, "orthosphere_weight_sign2 disjoint");
  both(kernel::orthosphere_weight_sign(v1, v2), *oracle::orthosphere_weight_sign(v1, v2),
       Sign::kNegative, "orthosphere_weight_sign2 overlapping");
  const WeightedPoint t0{o, 2}, t1{{2, 0, 0}, 2}, t2{{0, 2, 0}, 2};  // w = 2 - 2
  both(kernel::orthosphere_weight_sign(p0, p1, p2), *oracle::orthosphere_weight_sign(p0, p1, p2),
       Sign::kPositive, "orthosphere_weight_sign3 points");
  both(kernel::orthosphere_weight_sign(t0, t1, t2), *oracle::orthosphere_weight_sign(t0, t1, t2),
       Sign::kZero, "orthosphere_weight_sign3 common point");
  const WeightedPoint q0{o, 1}, q1{ex, 1}, q2{ey, 1}, q3{ez, 1};  // w = 3/4 - 1
  both(kernel::orthosphere_weight_sign(a, b, c, d), *oracle::orthosphere_weight_sign(a, b, c, d),
       Sign::kPositive, "orthosphere_weight_sign4 points");
  both(kernel::orthosphere_weight_sign(q0, q1, q2, q3),
       *oracle::orthosphere_weight_sign(q0, q1, q2, q3), Sign::kNegative,
       "orthosphere_weight_sign4 overlapping");
}

// Two routes inside the oracle agree: the 5x5 determinant of the power test equals
// orient3d(a,b,c,d) times the side of e relative to the orthosphere of a, b, c, d computed
// from the linear system, and orient3d equals the triple product of differences over mpq.
TEST(OracleSelfConsistency, DeterminantsMatchOrthosphereRoute) {
  Rng rng;
  for (const Family f :
       {Family::kUniform, Family::kNearDegenerate, Family::kGridNudged, Family::kWideExponents}) {
    for (int i = 0; i < 1000; ++i) {
      const Input in = make_input(PredicateId::kPowerTest5, f, rng);
      const auto& x = in.x;
      const std::array<WeightedPoint, 4> first{x[0], x[1], x[2], x[3]};
      const std::optional<oracle::RationalSphere> s = oracle::orthosphere(first);
      const Sign o3 = oracle::orient3d(x[0].p, x[1].p, x[2].p, x[3].p);
      std::array<mpq_class, 3> v[3];
      for (std::size_t j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k) {
          v[j][static_cast<std::size_t>(k)] =
              oracle::to_rational(x[j + 1].p[k]) - oracle::to_rational(x[0].p[k]);
        }
      }
      const mpq_class triple = v[0][0] * (v[1][1] * v[2][2] - v[1][2] * v[2][1]) -
                               v[0][1] * (v[1][0] * v[2][2] - v[1][2] * v[2][0]) +
                               v[0][2] * (v[1][0] * v[2][1] - v[1][1] * v[2][0]);
      ASSERT_EQ(o3, sign_of(triple)) << describe(in, 4);
      if (!s) {
        ASSERT_EQ(o3, Sign::kZero);
        continue;
      }
      mpq_class pi = -oracle::to_rational(x[4].w) - s->weight;
      for (int k = 0; k < 3; ++k) {
        const mpq_class d = oracle::to_rational(x[4].p[k]) - s->centre[static_cast<std::size_t>(k)];
        pi += d * d;
      }
      ASSERT_EQ(oracle::power_test(x[0], x[1], x[2], x[3], x[4]), o3 * -sign_of(pi))
          << describe(in, 5);
    }
  }
}

}  // namespace
}  // namespace skinmesh::test
