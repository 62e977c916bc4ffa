// SPDX-License-Identifier: MIT
// The expansion stage of the lifted 4x4 determinants (insphere, 5-point power test), on the
// input it exists for: five points exactly or nearly co-spherical (co-orthogonal), which the
// filter cannot decide.
//
// The stage has three paths (detail/staged.hpp): the double-double evaluation with its
// semi-static bound (decides input that is degenerate only up to rounding), the stack-array
// exact routine of detail/lifted_expansion.hpp (every coordinate difference a double) and the
// generic Expansion class (any other input). Here:
//   * the array primitives (FAST-EXPANSION-SUM, SCALE-EXPANSION, COMPRESS, products) are exact
//     against rationals and keep Shewchuk's invariants; the double-double operations stay
//     within the error bounds DoubleDoubleTrack assumes;
//   * on each family of 5-point sets below, the public predicate (counting entry point), the
//     expansion stage alone, and each of its paths alone agree with the independent GMP oracle
//     (tests/support/gmp_oracle.hpp: Bareiss elimination of the full 5x5 matrix), and each path
//     is reached as often as the family is meant to reach it;
//   * the perturbed predicates agree with the oracle on the exactly degenerate families.
// Families: points of a sphere rounded to double, far from the origin (every difference exact
// by Sterbenz's lemma) or around it (coordinates straddle 0: differences not exact) or near it
// (coordinates of very different exponents); exactly co-spherical scaled lattice points (value
// zero, exact differences); exactly co-spherical signed permutations of one point with
// components of very different exponents (value zero, differences not exact); those nudged by a
// few ulps, or in one tiny component by one ulp (values at the resolution of the double-double
// bound); sets scaled towards the exponent limits of the expansion stage; and a base point at
// the origin with coordinates over the whole exponent range (the stack routine's longest
// expansions). For the power test the same points with weights that make them co-orthogonal up
// to rounding (weight differences exact or not), or exactly (integer spheres, unequal weights).
#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "detail/double_double.hpp"
#include "detail/expansion.hpp"
#include "detail/staged.hpp"
#include "skinmesh/kernel/detail/stage_access.hpp"
#include "skinmesh/kernel/predicate_stats.hpp"
#include "skinmesh/kernel/predicates.hpp"
#include "support/gmp_oracle.hpp"
#include "support/report.hpp"
#include "support/test_random.hpp"

namespace skinmesh::test {
namespace {

namespace kd = kernel::detail;
using kernel::PredicateId;
using kernel::Stage;

constexpr double kU = 1.0 / 9007199254740992.0;  // 2^-53

// ---- the array primitives ---------------------------------------------------------------------

mpq_class exact_value(const double* e, int n) {
  mpq_class s = 0;
  for (int i = 0; i < n; ++i) s += mpq_class(e[i]);
  return s;
}

// Exponents of the highest and the lowest set bit of a non-zero finite double.
int high_bit(double x) {
  int e;
  (void)std::frexp(x, &e);
  return e - 1;
}
int low_bit(double x) {
  int e;
  const double f = std::frexp(x, &e);
  auto m = static_cast<std::int64_t>(std::ldexp(std::fabs(f), 53));
  int k = e - 53;
  while ((m & 1) == 0) {
    m >>= 1;
    ++k;
  }
  return k;
}

// Shewchuk's invariants (§2.3): no zero, increasing magnitude, nonoverlapping (the lowest set
// bit of each component above the highest of the one before), and for kNonadjacent also no
// two components adjacent (the lowest set bit of one just above the highest of the other).
// kStrong: strongly nonoverlapping (adjacent pairs only of two powers of two, and no component
// adjacent to two others).
enum class Form { kNonoverlapping, kStrong, kNonadjacent };

::testing::AssertionResult well_formed(const double* e, int n, Form form) {
  for (int i = 0; i < n; ++i) {
    if (e[i] == 0 || !std::isfinite(e[i]))
      return ::testing::AssertionFailure() << "component " << i;
  }
  int last_adjacent = -2;
  for (int i = 1; i < n; ++i) {
    const int gap = low_bit(e[i]) - high_bit(e[i - 1]);
    if (gap < 1)
      return ::testing::AssertionFailure() << "components " << i - 1 << ", " << i << " overlap";
    if (gap > 1 || form == Form::kNonoverlapping) continue;
    if (form == Form::kNonadjacent)
      return ::testing::AssertionFailure() << "components " << i - 1 << ", " << i << " adjacent";
    const bool powers = low_bit(e[i]) == high_bit(e[i]) && low_bit(e[i - 1]) == high_bit(e[i - 1]);
    if (!powers || last_adjacent == i - 1)
      return ::testing::AssertionFailure()
             << "components " << i - 1 << ", " << i << " adjacent and not strongly nonoverlapping";
    last_adjacent = i;
  }
  return ::testing::AssertionSuccess();
}

// A random double of random sign with exponent in [lo, hi] and 53 random bits.
double random_double(Rng& rng, int lo, int hi) {
  const double v = std::ldexp(rng.uniform(0.5, 1.0), rng.uniform_int(lo, hi));
  return rng.coin() ? v : -v;
}

// A random nonadjacent expansion of at most 16 components, made as the lifted determinant
// makes its own: TwoProduct and TwoDiff pairs, compressed sums of those, scalings of those, with
// exponents spread over [-40, 40] or clustered (much cancellation), or empty.
void random_expansion(Rng& rng, kd::FixedExpansion<16>& r) {
  const int spread = rng.coin() ? 40 : 2;
  const auto pair = [&](bool product, kd::FixedExpansion<2>& e) {
    double hi, lo;
    const double a = random_double(rng, -spread, spread), b = random_double(rng, -spread, spread);
    if (product) {
      kd::two_product(a, b, hi, lo);
    } else {
      kd::two_diff(a, b, hi, lo);
    }
    kd::assign_pair(hi, lo, e);
  };
  kd::FixedExpansion<2> a, b, c;
  pair(true, a);
  pair(false, b);
  pair(true, c);
  kd::FixedExpansion<4> ab, bc;
  kd::sum(a, b, ab);
  ab.compress();
  kd::sum(b, c, bc);
  bc.compress();
  kd::FixedExpansion<8> s, t;
  kd::scale(ab, random_double(rng, -spread, spread), s);
  kd::scale(bc, random_double(rng, -spread, spread), t);
  switch (rng.uniform_int(0, 4)) {
    case 0:
      kd::sum(ab, s, r);
      r.compress();
      break;
    case 1:
      kd::sum(s, t, r);
      r.compress();
      break;
    case 2:
      kd::scale(ab, random_double(rng, -spread, spread), r);
      break;
    case 3:
      kd::assign_pair(a.n == 2 ? a.c[1] : 0.0, a.n > 0 ? a.c[0] : 0.0, r);
      break;
    default:
      r.n = 0;  // the empty expansion (zero)
      break;
  }
}

// The properties expansion.hpp states: sums nonoverlapping, scalings and products of
// nonadjacent expansions nonadjacent, COMPRESS nonadjacent with its largest component within an
// ulp of the whole; every value exact, every sign right. Sums that are not strongly
// nonoverlapping (why the lifted determinant compresses sums before summing them again) are
// counted and printed.
TEST(ExpansionArrays, SumScaleCompressProductAreExactAndWellFormed) {
  Rng rng;
  int not_strong = 0;
  for (int trial = 0; trial < 50000; ++trial) {
    kd::FixedExpansion<16> e, f;
    random_expansion(rng, e);
    random_expansion(rng, f);
    ASSERT_TRUE(well_formed(e.c, e.n, Form::kNonadjacent));
    ASSERT_TRUE(well_formed(f.c, f.n, Form::kNonadjacent));
    const mpq_class qe = exact_value(e.c, e.n), qf = exact_value(f.c, f.n);

    kd::FixedExpansion<32> s;
    kd::sum(e, f, s);
    ASSERT_TRUE(well_formed(s.c, s.n, Form::kNonoverlapping));
    not_strong += well_formed(s.c, s.n, Form::kStrong) ? 0 : 1;
    ASSERT_EQ(exact_value(s.c, s.n), qe + qf);
    ASSERT_EQ(s.sign(), sgn(qe + qf));

    const double b = trial % 17 == 0 ? 0.0 : random_double(rng, -40, 40);
    kd::FixedExpansion<32> sc;
    kd::scale(e, b, sc);
    ASSERT_TRUE(well_formed(sc.c, sc.n, Form::kNonadjacent));
    ASSERT_EQ(exact_value(sc.c, sc.n), qe * mpq_class(b));

    kd::FixedExpansion<512> p;
    kd::product(e, f, p);
    ASSERT_TRUE(well_formed(p.c, p.n, Form::kNonadjacent));
    ASSERT_EQ(exact_value(p.c, p.n), qe * qf);
    ASSERT_EQ(p.sign(), sgn(qe * qf));

    // COMPRESS of the (nonoverlapping) sum: same value, no longer, nonadjacent, and the largest
    // component within one ulp of the whole (Thm. 23).
    const int before = s.n;
    s.compress();
    ASSERT_LE(s.n, before);
    ASSERT_TRUE(well_formed(s.c, s.n, Form::kNonadjacent));
    ASSERT_EQ(exact_value(s.c, s.n), qe + qf);
    if (s.n > 0) {
      const mpq_class rest = qe + qf - mpq_class(s.c[s.n - 1]);
      const double ulp = std::ldexp(1.0, high_bit(s.c[s.n - 1]) - 52);
      ASSERT_LT(abs(rest), mpq_class(ulp));
    }

    // Cancellation to zero: e + (-e) is the empty expansion.
    kd::FixedExpansion<16> neg = e;
    neg.negate();
    kd::FixedExpansion<32> zero;
    kd::sum(e, neg, zero);
    ASSERT_EQ(zero.n, 0);
    ASSERT_EQ(zero.sign(), 0);
  }
  std::fprintf(stderr, "  sums not strongly nonoverlapping (all nonoverlapping): %d of 50000\n",
               not_strong);
}

// Why a sum that is summed again is compressed first: FAST-EXPANSION-SUM of two nonadjacent
// expansions whose sum is nonoverlapping but not strongly nonoverlapping (2^-143 is adjacent to
// a component whose lowest set bit is 2^-142 and which is not a power of two). Found by the
// random product test; COMPRESS restores a nonadjacent expansion of the same value.
TEST(ExpansionArrays, FastExpansionSumNeedNotBeStronglyNonoverlapping) {
  const double e[] = {0x1p-324,
                      0x1p-321,
                      0x1p-315,
                      -0x1.edf3aeccc3p-270,
                      -0x1.47p-259,
                      -0x1.555016beffcp-211,
                      0x1.fp-205,
                      -0x1p-202,
                      0x1p-200,
                      -0x1.955e408bc1a5p-146,
                      -0x1.236eee070e017p-90,
                      0x1.a7a5cd5c60d11p-36};
  const double f[] = {0x1.88p-218,           -0x1.cp-214,          0x1.fp-200,  0x1.75102ae21p-161,
                      -0x1.f274p-144,        -0x1.ce9cca4d9p-106,  0x1.ff8p-92, 0x1p-90,
                      -0x1.b2d3eb93e003p-37, 0x1.3273f3bc1a499p+19};
  ASSERT_TRUE(well_formed(e, 12, Form::kNonadjacent));
  ASSERT_TRUE(well_formed(f, 10, Form::kNonadjacent));
  double h[22];
  int n = kd::expansion_sum(e, 12, f, 10, h);
  EXPECT_TRUE(well_formed(h, n, Form::kNonoverlapping));
  EXPECT_FALSE(well_formed(h, n, Form::kStrong));
  const mpq_class q = exact_value(e, 12) + exact_value(f, 10);
  EXPECT_EQ(exact_value(h, n), q);
  n = kd::expansion_compress(h, n);
  EXPECT_TRUE(well_formed(h, n, Form::kNonadjacent));
  EXPECT_EQ(exact_value(h, n), q);
}

// ---- double-double operations ---------------------------------------------------------------

mpq_class value(const kd::DoubleDouble& x) { return mpq_class(x.hi) + mpq_class(x.lo); }

// A random double-double: an exact difference or an exact product, of spread or close
// exponents, or a rounded result of the operations themselves.
kd::DoubleDouble random_dd(Rng& rng) {
  kd::DoubleDouble r;
  const int spread = rng.coin() ? 30 : 1;
  switch (rng.uniform_int(0, 2)) {
    case 0:
      return kd::DoubleDouble::difference(random_double(rng, -spread, spread),
                                          random_double(rng, -spread, spread));
    case 1:
      kd::two_product(random_double(rng, -spread, spread), random_double(rng, -spread, spread),
                      r.hi, r.lo);
      return r;
    default: {
      const kd::DoubleDouble a = kd::DoubleDouble::difference(random_double(rng, -spread, spread),
                                                              random_double(rng, -spread, spread));
      const kd::DoubleDouble b = kd::DoubleDouble::difference(random_double(rng, -spread, spread),
                                                              random_double(rng, -spread, spread));
      return rng.coin() ? a * b : a + b;
    }
  }
}

// |computed - exact| within 4u^2 (|x| + |y|) for +, 9u^2 |x||y| for *, and |lo| <= u |hi|: the
// per-operation bounds of DoubleDoubleTrack (error_bound.hpp). Near-cancelling sums included.
TEST(DoubleDouble, OperationsStayWithinTheirTrackedBounds) {
  Rng rng;
  const mpq_class u(kU);
  for (int trial = 0; trial < 100000; ++trial) {
    const kd::DoubleDouble x = random_dd(rng);
    kd::DoubleDouble y = random_dd(rng);
    if (trial % 5 == 0) y = -x + kd::DoubleDouble::difference(random_double(rng, -80, -60), 0.0);
    const mpq_class qx = value(x), qy = value(y);
    const kd::DoubleDouble s = x + y, d = x - y, p = x * y;
    for (const kd::DoubleDouble& r : {s, d, p}) {
      ASSERT_LE(abs(mpq_class(r.lo)), u * abs(mpq_class(r.hi)));
    }
    ASSERT_LE(abs(value(s) - (qx + qy)), 4 * u * u * (abs(qx) + abs(qy)));
    ASSERT_LE(abs(value(d) - (qx - qy)), 4 * u * u * (abs(qx) + abs(qy)));
    ASSERT_LE(abs(value(p) - qx * qy), 9 * u * u * abs(qx) * abs(qy));
  }
}

// The double-double bound is about u^2 times the filter's analysis constant (u of it): far below
// the value of input that is co-spherical up to rounding (about 2^-50 of the scale), far above
// nothing.
TEST(DoubleDouble, ConstantsOfTheLiftedDeterminants) {
  for (const double c : {kd::Staged<kd::InsphereSpec>::kDoubleDoubleConstant,
                         kd::Staged<kd::PowerTest5Spec>::kDoubleDoubleConstant}) {
    EXPECT_GT(c, std::ldexp(1.0, -100));
    EXPECT_LT(c, std::ldexp(1.0, -90));
  }
  EXPECT_LT(kd::Staged<kd::InsphereSpec>::kDoubleDoubleConstant,
            kd::Staged<kd::InsphereSpec>::kFilterConstant * std::ldexp(1.0, -48));
}

// ---- 5-point families -------------------------------------------------------------------------

enum class Family {
  kRoundedFar,         // sphere points rounded to double, centre far from the origin
  kRoundedOrigin,      // ... centred near the origin: coordinates straddle 0
  kRoundedNearOrigin,  // ... a cap touching the origin: coordinates of very different exponents
  kLatticeExact,       // scaled, translated lattice points of one sphere: value exactly zero
  kPermutationExact,   // signed permutations of one point (a, b, c), |a| >> |b| >> |c|: zero
  kNudged,             // the two exact families with coordinates moved by a few ulps
  kNudgedTiny,         // kPermutationExact with one small coordinate moved by one ulp
  kExponentLimits,     // kRoundedFar times 2^k near the exponent limits of the expansions
  kWideExact,          // base point 0 (every difference exact), exponents over the full range
};

constexpr std::array<Family, 9> kFamilies = {
    Family::kRoundedFar,   Family::kRoundedOrigin,    Family::kRoundedNearOrigin,
    Family::kLatticeExact, Family::kPermutationExact, Family::kNudged,
    Family::kNudgedTiny,   Family::kExponentLimits,   Family::kWideExact};

const char* family_name(Family f) {
  switch (f) {
    case Family::kRoundedFar:
      return "rounded_far";
    case Family::kRoundedOrigin:
      return "rounded_origin";
    case Family::kRoundedNearOrigin:
      return "rounded_near_origin";
    case Family::kLatticeExact:
      return "lattice_exact";
    case Family::kPermutationExact:
      return "permutation_exact";
    case Family::kNudged:
      return "nudged";
    case Family::kNudgedTiny:
      return "nudged_tiny";
    case Family::kExponentLimits:
      return "exponent_limits";
    case Family::kWideExact:
      return "wide_exact";
  }
  return "?";
}

using Five = std::array<WeightedPoint, 5>;  // public argument order (a, b, c, d, e)

// A random double with a `bits`-bit odd-or-even integer mantissa times 2^k: products of it with
// integers below 2^(53 - bits) are exact.
double short_double(Rng& rng, int bits, int k) {
  const auto m = static_cast<double>(
      rng.uniform_int(std::int64_t{1} << (bits - 1), (std::int64_t{1} << bits) - 1));
  return std::ldexp(m, k);
}

const std::vector<Point3>& lattice(int which) {
  // Sums of three squares with many representations.
  static const std::array<std::vector<Point3>, 3> spheres = {
      lattice_sphere_points(325), lattice_sphere_points(1105), lattice_sphere_points(2 * 1105)};
  return spheres[static_cast<std::size_t>(which)];
}

// Five distinct points of `pool`.
Five pick_distinct(Rng& rng, const std::vector<Point3>& pool) {
  Five x{};
  for (std::size_t i = 0; i < 5; ++i) {
    bool fresh = false;
    while (!fresh) {
      x[i].p = pool[rng.index(pool.size())];
      fresh = true;
      for (std::size_t j = 0; j < i; ++j) fresh = fresh && !(x[j].p == x[i].p);
    }
  }
  return x;
}

// A point of the sphere of radius r about (0, 0, r) near the origin: r times the inverse
// stereographic projection of (a/c, b/c), |a|, |b| much smaller than c, shifted up by r, with
// the shifted z computed as 2 (a^2 + b^2) / (a^2 + b^2 + c^2) (no cancellation), so that each
// coordinate is its exact value rounded a couple of times.
Point3 near_origin_cap(Rng& rng, double r) {
  const std::int64_t a = rng.uniform_int(-30, 30), b = rng.uniform_int(-30, 30);
  const std::int64_t c = rng.uniform_int(1000, 100000);
  const auto d = static_cast<double>(a * a + b * b + c * c);
  return {r * (static_cast<double>(2 * a * c) / d), r * (static_cast<double>(2 * b * c) / d),
          r * (static_cast<double>(2 * (a * a + b * b)) / d)};
}

// Each non-zero coordinate moved by up to `ulps` ulps (zeros stay: nudged, they would be
// subnormal, which the expansion stage leaves to GMP).
Point3 nudge_nonzero(Rng& rng, const Point3& p, int ulps) {
  const auto nudge = [&](double v) {
    return v == 0 ? v : nudge_ulps(v, rng.uniform_int(-ulps, ulps));
  };
  return {nudge(p.x), nudge(p.y), nudge(p.z)};
}

Five make_points(Family f, Rng& rng) {
  Five x{};
  switch (f) {
    case Family::kRoundedFar: {
      // |centre_k| >= 8 r: every coordinate of a point lies in [c - r, c + r] (in [c - 2r, c + 2r]
      // after add_weights moves it), within a factor of 2 of every other, so every difference is
      // exact (Sterbenz). And r >= 2^-10 |c|: the rounding of the coordinates (about 2^-53 |c|)
      // stays below the filter's resolution relative to the sphere, as on the mesher's patches.
      const double big = std::ldexp(1.0, rng.uniform_int(2, 30));
      const auto coordinate = [&] { return (rng.coin() ? 1 : -1) * big * rng.uniform(1, 2); };
      const Point3 c{coordinate(), coordinate(), coordinate()};
      const double r = big * std::ldexp(rng.uniform(1, 2), rng.uniform_int(-8, -4));
      for (WeightedPoint& q : x) q.p = near_sphere_point(rng, c, r);
      break;
    }
    case Family::kRoundedOrigin: {
      const double r = std::ldexp(rng.uniform(1, 2), rng.uniform_int(-20, 20));
      const Point3 c{r * rng.uniform(-0.5, 0.5), r * rng.uniform(-0.5, 0.5),
                     r * rng.uniform(-0.5, 0.5)};
      for (WeightedPoint& q : x) q.p = near_sphere_point(rng, c, r);
      break;
    }
    case Family::kRoundedNearOrigin: {
      const double r = std::ldexp(rng.uniform(1, 2), rng.uniform_int(-20, 20));
      for (WeightedPoint& q : x) q.p = near_origin_cap(rng, r);
      break;
    }
    case Family::kLatticeExact: {
      // s (q + t): s a 20-bit mantissa times 2^k, q + t integers below 2^30, so every
      // coordinate and difference is exact, and the set is a scaled translate of lattice points
      // of one sphere.
      x = pick_distinct(rng, lattice(rng.uniform_int(0, 2)));
      const double s = short_double(rng, 20, rng.uniform_int(-60, 40));
      double t[3];
      for (double& v : t) v = static_cast<double>(rng.uniform_int(-(1 << 28), 1 << 28));
      if (rng.coin(0.3)) t[0] = t[1] = t[2] = 0;  // centred: coordinates straddle 0
      for (WeightedPoint& q : x) q.p = {s * (q.p.x + t[0]), s * (q.p.y + t[1]), s * (q.p.z + t[2])};
      break;
    }
    case Family::kPermutationExact: {
      // Every signed permutation of (a, b, c) has the same norm: co-spherical about 0. With
      // |a| ~ 1, |b| ~ 2^-20, |c| ~ 2^-45 and 53-bit mantissas, a - b and b - c are not doubles.
      const double v[3] = {random_double(rng, 0, 0), random_double(rng, -20, -18),
                           rng.coin(0.2) ? 0.0 : random_double(rng, -46, -44)};
      std::vector<Point3> pool;
      std::array<int, 3> perm = {0, 1, 2};
      do {
        for (int signs = 0; signs < 8; ++signs) {
          const auto sgn = [&](int k) { return (signs >> k) & 1 ? -1.0 : 1.0; };
          pool.push_back({sgn(0) * v[perm[0]], sgn(1) * v[perm[1]], sgn(2) * v[perm[2]]});
        }
      } while (std::next_permutation(perm.begin(), perm.end()));
      std::sort(pool.begin(), pool.end(), [](const Point3& p, const Point3& q) {
        return std::array{p.x, p.y, p.z} < std::array{q.x, q.y, q.z};
      });
      pool.erase(std::unique(pool.begin(), pool.end()), pool.end());
      x = pick_distinct(rng, pool);
      const double s = std::ldexp(1.0, rng.uniform_int(-30, 30));  // exact
      for (WeightedPoint& q : x) q.p = {s * q.p.x, s * q.p.y, s * q.p.z};
      break;
    }
    case Family::kNudged: {
      x = make_points(rng.coin() ? Family::kLatticeExact : Family::kPermutationExact, rng);
      for (WeightedPoint& q : x) {
        if (rng.coin(0.4)) q.p = nudge_nonzero(rng, q.p, 3);
      }
      break;
    }
    case Family::kNudgedTiny: {
      // Moving the component of size 2^-45 (or 2^-20) of one point by one ulp changes the
      // determinant by about 2^-98 (2^-73) of its scale: around the resolution of the
      // double-double bound (about 2^-94), which must then decline or be right.
      x = make_points(Family::kPermutationExact, rng);
      Point3& q = x[rng.index(5)].p;
      double* c[3] = {&q.x, &q.y, &q.z};
      std::sort(c, c + 3,
                [](const double* a, const double* b) { return std::fabs(*a) < std::fabs(*b); });
      double* target = rng.coin() && *c[0] != 0 ? c[0] : c[1];
      *target = nudge_ulps(*target, rng.coin() ? 1 : -1);
      break;
    }
    case Family::kExponentLimits: {
      // The expansions are exact for coordinate exponents in [-162, 178] (degree 5); kRoundedFar
      // reaches 2^30 times its scale, so k in [-200, 150] straddles both limits.
      x = make_points(Family::kRoundedFar, rng);
      const int k = rng.coin() ? rng.uniform_int(-200, -150) : rng.uniform_int(120, 150);
      const double s = std::ldexp(1.0, k);
      for (WeightedPoint& q : x) q.p = {s * q.p.x, s * q.p.y, s * q.p.z};
      break;
    }
    case Family::kWideExact: {
      // Not degenerate (the filter decides most of these through the public predicate); here
      // for the stack routine's longest expansions, called directly.
      for (std::size_t i = 0; i < 4; ++i) {
        double c[3];
        for (double& v : c) v = rng.coin(0.1) ? 0.0 : random_double(rng, -150, 170);
        x[i].p = {c[0], c[1], c[2]};
      }
      x[4].p = {0, 0, 0};
      break;
    }
  }
  return x;
}

// The weights for the power test: co-orthogonal to a sphere (z, W) exactly or up to rounding,
// or (kWideExact) of independent exponents.
void add_weights(Family f, Rng& rng, Five& x) {
  switch (f) {
    case Family::kLatticeExact: {
      // New points, exactly co-orthogonal with unequal weights: integer points q_i, an integer
      // sphere (z, W) and n_i = |q_i - z|^2 - W, scaled by s (a 16-bit mantissa times 2^k) and
      // translated by s t: p_i = s (q_i + t), w_i = s^2 n_i, all exact (below 2^46 times a
      // power of two), and pi(s (z + t), p_i) - w_i = s^2 W for every i.
      const double s = short_double(rng, 16, rng.uniform_int(-40, 30));
      std::int64_t z[3], t[3];
      for (std::int64_t& v : z) v = rng.uniform_int(std::int64_t{-20}, std::int64_t{20});
      for (std::int64_t& v : t) v = rng.coin(0.3) ? 0 : rng.uniform_int(-(1 << 26), 1 << 26);
      const std::int64_t big_w = rng.uniform_int(std::int64_t{-2000}, std::int64_t{2000});
      std::vector<Point3> pool;
      while (pool.size() < 5) {
        const Point3 q{static_cast<double>(rng.uniform_int(-32, 32)),
                       static_cast<double>(rng.uniform_int(-32, 32)),
                       static_cast<double>(rng.uniform_int(-32, 32))};
        if (std::find(pool.begin(), pool.end(), q) == pool.end()) pool.push_back(q);
      }
      x = pick_distinct(rng, pool);
      for (WeightedPoint& q : x) {
        std::int64_t n = -big_w;
        const std::int64_t qi[3] = {static_cast<std::int64_t>(q.p.x),
                                    static_cast<std::int64_t>(q.p.y),
                                    static_cast<std::int64_t>(q.p.z)};
        for (int k = 0; k < 3; ++k) n += (qi[k] - z[k]) * (qi[k] - z[k]);
        q.p = {s * static_cast<double>(qi[0] + t[0]), s * static_cast<double>(qi[1] + t[1]),
               s * static_cast<double>(qi[2] + t[2])};
        q.w = s * s * static_cast<double>(n);
      }
      break;
    }
    case Family::kPermutationExact:
    case Family::kNudgedTiny: {
      // Co-spherical about 0 (up to the one ulp), so co-orthogonal with equal weights.
      const double w = short_double(rng, 20, rng.uniform_int(-60, 20));
      for (WeightedPoint& q : x) q.w = w;
      break;
    }
    case Family::kNudged: {
      const double w = short_double(rng, 20, rng.uniform_int(-60, 20));
      for (WeightedPoint& q : x) q.w = rng.coin(0.3) ? nudge_ulps(w, rng.uniform_int(-3, 3)) : w;
      break;
    }
    case Family::kWideExact: {
      for (WeightedPoint& q : x) q.w = rng.coin(0.2) ? 0.0 : random_double(rng, -300, 330);
      break;
    }
    default: {
      // Move each point radially off its sphere, then give it the weight that makes it
      // orthogonal to the sphere (z, W) up to rounding: w = |p - z|^2 - W in double. W from
      // -r^2 (weights of one sign and similar size: weight differences exact) to r^2 (weights
      // straddle 0: differences not exact).
      Point3 z{};
      for (int k = 0; k < 3; ++k) {
        double s = 0;
        for (const WeightedPoint& q : x) s += q.p[k];
        (k == 0 ? z.x : (k == 1 ? z.y : z.z)) = s / 5;
      }
      double r2 = 0;
      for (const WeightedPoint& q : x) r2 = std::max(r2, squared_distance(q.p, z));
      const double big_w = r2 * rng.uniform(-1.0, 1.0);
      for (WeightedPoint& q : x) {
        if (rng.coin(0.5)) {
          const double t = rng.uniform(0.5, 1.5);
          q.p = {z.x + t * (q.p.x - z.x), z.y + t * (q.p.y - z.y), z.z + t * (q.p.z - z.z)};
        }
        q.w = squared_distance(q.p, z) - big_w;
      }
      break;
    }
  }
}

bool differences_exact(const Five& x) {
  for (std::size_t i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k) {
      const double a = x[i].p[k], b = x[4].p[k];
      if (mpq_class(a - b) != mpq_class(a) - mpq_class(b)) return false;
    }
  }
  return true;
}

// Which path of the expansion stage decided, per family.
struct Tally {
  int cases = 0;
  int zero = 0;              // the exact value is zero
  int declined = 0;          // expansion stage declined (exponents): GMP
  int double_double = 0;     // decided by the double-double evaluation
  int stack = 0;             // the stack-array routine answered (called directly)
  int stack_zero = 0;        // ... with zero
  int inexact = 0;           // some coordinate difference is not a double
  int generic_after_dd = 0;  // the stage needed the generic expansions
};

template <class Spec>
kd::RawInput<5> raw(const Five& x) {
  // Spec order (e, a, b, c, d).
  return {{&x[4].p, &x[0].p, &x[1].p, &x[2].p, &x[3].p}, {x[4].w, x[0].w, x[1].w, x[2].w, x[3].w}};
}

template <class Spec>
void check_case(const Five& x, Sign expected, Tally& t, Mismatches& bad) {
  constexpr bool kPower = Spec::kId == PredicateId::kPowerTest5;
  const std::string where = describe(Input{x, kernel::Axis::kZ}, 5, kPower) + ": ";
  const kd::RawInput<5> in = raw<Spec>(x);
  ++t.cases;
  t.zero += expected == Sign::kZero ? 1 : 0;

  // The public predicate through its counting entry point.
  const Sign got = kPower ? kernel::power_test<true>(x[0], x[1], x[2], x[3], x[4])
                          : kernel::insphere<true>(x[0].p, x[1].p, x[2].p, x[3].p, x[4].p);
  if (got != expected) bad.add(where + "predicate says " + sign_name(got));

  // The expansion stage alone: answers exactly when its exponent check passes.
  const std::optional<Sign> stage =
      kd::evaluate_stage(Spec::kId, Stage::kExpansion, std::span<const WeightedPoint>(x));
  const bool exact_range = kd::Staged<Spec>::expansion_is_exact(in);
  if (stage.has_value() != exact_range) bad.add(where + "expansion stage answered wrongly");
  if (stage && *stage != expected) bad.add(where + "expansion stage says " + sign_name(*stage));
  if (!exact_range) {
    ++t.declined;
    return;
  }
  // Each path alone.
  const std::optional<Sign> dd = kd::Staged<Spec>::double_double(in);
  if (dd) {
    ++t.double_double;
    if (*dd != expected) bad.add(where + "double-double says " + sign_name(*dd));
  }
  const bool exact_differences = differences_exact(x);
  t.inexact += exact_differences ? 0 : 1;
  const std::optional<Sign> stack = kd::Staged<Spec>::lifted_expansion(in);
  if (stack.has_value() != exact_differences)
    bad.add(where + "stack routine answered iff the differences are exact: not so");
  if (stack) {
    ++t.stack;
    t.stack_zero += *stack == Sign::kZero ? 1 : 0;
    if (*stack != expected) bad.add(where + "stack routine says " + sign_name(*stack));
  }
  if (!dd && !stack) ++t.generic_after_dd;
}

template <class Spec>
void run_family(Family f, int count, Tally& t) {
  constexpr bool kPower = Spec::kId == PredicateId::kPowerTest5;
  Rng rng;
  Mismatches bad(std::string(kPower ? "power_test5 " : "insphere ") + family_name(f));
  kernel::reset_predicate_counters();
  for (int i = 0; i < count; ++i) {
    Five x = make_points(f, rng);
    if (kPower) add_weights(f, rng, x);
    const Sign expected = kPower ? oracle::power_test(x[0], x[1], x[2], x[3], x[4])
                                 : oracle::insphere(x[0].p, x[1].p, x[2].p, x[3].p, x[4].p);
    check_case<Spec>(x, expected, t, bad);
  }
  const kernel::PredicateCounters& c = kernel::predicate_counters();
  EXPECT_EQ(c.total(Spec::kId), static_cast<std::uint64_t>(count));
  std::fprintf(stderr,
               "  %-11s %-20s %5d cases: zero %5d | counted filter %5llu expansion %5llu exact "
               "%5llu | double-double %5d, stack %5d (zero %5d), differences inexact %5d, "
               "generic %5d\n",
               kPower ? "power_test5" : "insphere", family_name(f), t.cases, t.zero,
               static_cast<unsigned long long>(c(Spec::kId, Stage::kFilter)),
               static_cast<unsigned long long>(c(Spec::kId, Stage::kExpansion)),
               static_cast<unsigned long long>(c(Spec::kId, Stage::kExact)), t.double_double,
               t.stack, t.stack_zero, t.inexact, t.generic_after_dd);
  // Each family reaches the paths it is made for (counted through the public entry point).
  const std::uint64_t expansion = c(Spec::kId, Stage::kExpansion);
  switch (f) {
    case Family::kRoundedFar:
      EXPECT_GE(expansion, static_cast<std::uint64_t>(count) * 9 / 10);
      EXPECT_EQ(t.inexact, 0) << "Sterbenz: every difference is exact";
      EXPECT_GE(t.double_double, count * 9 / 10);
      break;
    case Family::kRoundedOrigin:
    case Family::kRoundedNearOrigin:
      EXPECT_GE(expansion, static_cast<std::uint64_t>(count) * 8 / 10);
      EXPECT_GE(t.inexact, count / 2);
      EXPECT_GE(t.double_double, count * 8 / 10);
      break;
    case Family::kLatticeExact:
      EXPECT_EQ(t.zero, count) << "exactly co-spherical (co-orthogonal) by construction";
      EXPECT_EQ(expansion, static_cast<std::uint64_t>(count));
      EXPECT_EQ(t.double_double, 0);
      EXPECT_EQ(t.stack_zero, count) << "exact differences by construction";
      break;
    case Family::kPermutationExact:
      EXPECT_EQ(t.zero, count) << "exactly co-spherical (co-orthogonal) by construction";
      EXPECT_EQ(expansion, static_cast<std::uint64_t>(count));
      EXPECT_GE(t.inexact, count / 2);
      EXPECT_GE(t.generic_after_dd, count / 2);
      break;
    case Family::kNudged:
      EXPECT_GE(expansion, static_cast<std::uint64_t>(count) * 3 / 10);
      EXPECT_GT(t.double_double, 0);
      EXPECT_GT(t.stack_zero, 0);
      break;
    case Family::kNudgedTiny:
      EXPECT_EQ(expansion, static_cast<std::uint64_t>(count));
      EXPECT_GT(t.double_double, count / 10) << "the double-double step decides some";
      EXPECT_GT(count - t.zero - t.double_double, count / 10) << "and declines some non-zero";
      break;
    case Family::kExponentLimits:
      EXPECT_GT(t.declined, count / 10);
      EXPECT_GT(t.stack, count / 10);
      EXPECT_GT(c(Spec::kId, Stage::kExact), 0U);
      break;
    case Family::kWideExact:
      EXPECT_EQ(t.stack, count) << "base point 0: every difference is exact";
      break;
  }
}

template <class Spec>
void run_all_families() {
  Tally total;
  for (const Family f : kFamilies) {
    Tally t;
    run_family<Spec>(f, f == Family::kWideExact ? 3000 : 4000, t);
    total.cases += t.cases;
    total.double_double += t.double_double;
    total.stack += t.stack;
    total.generic_after_dd += t.generic_after_dd;
  }
  std::fprintf(stderr, "  total %d cases: double-double %d, stack %d, generic %d\n", total.cases,
               total.double_double, total.stack, total.generic_after_dd);
}

TEST(LiftedExpansion, InsphereAgreesWithTheOracleOnEveryPath) {
  run_all_families<kd::InsphereSpec>();
}

TEST(LiftedExpansion, PowerTest5AgreesWithTheOracleOnEveryPath) {
  run_all_families<kd::PowerTest5Spec>();
}

// On the exactly degenerate families the expansion stage says zero and the perturbation
// decides; the perturbed predicates agree with the oracle's brute force.
TEST(LiftedExpansion, PerturbedPredicatesOnExactlyDegenerateSets) {
  Rng rng;
  Mismatches bad("perturbed on exactly degenerate sets");
  kernel::reset_predicate_counters();
  int n = 0;
  for (const Family f : {Family::kLatticeExact, Family::kPermutationExact}) {
    for (int i = 0; i < 1500; ++i, ++n) {
      const Five x = make_points(f, rng);  // co-spherical
      Five y = x;
      add_weights(f, rng, y);  // co-orthogonal
      const auto keys = distinct_keys<5>(rng);
      const Sign a = kernel::insphere_sos<true>(x[0].p, x[1].p, x[2].p, x[3].p, x[4].p, keys);
      const Sign b = oracle::insphere_sos(x[0].p, x[1].p, x[2].p, x[3].p, x[4].p, keys);
      if (a != b) bad.add("insphere_sos " + describe(Input{x, kernel::Axis::kZ}, 5, false));
      const Sign c = kernel::power_test_sos<true>(y[0], y[1], y[2], y[3], y[4], keys);
      const Sign d = oracle::power_test_sos(y[0], y[1], y[2], y[3], y[4], keys);
      if (c != d) bad.add("power_test_sos " + describe(Input{y, kernel::Axis::kZ}, 5, true));
    }
  }
  const kernel::PredicateCounters& c = kernel::predicate_counters();
  EXPECT_EQ(c(PredicateId::kInsphere, Stage::kPerturbed), static_cast<std::uint64_t>(n));
  EXPECT_EQ(c(PredicateId::kPowerTest5, Stage::kPerturbed), static_cast<std::uint64_t>(n));
}

}  // namespace
}  // namespace skinmesh::test
