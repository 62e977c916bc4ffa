// SPDX-License-Identifier: MIT
// Expansion arithmetic against exact rationals: sums, differences and products of expansions
// are exact, stay nonoverlapping and sorted, and carry no zero components.
#include <gmpxx.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>

#include "detail/expansion.hpp"
#include "support/test_random.hpp"

namespace skinmesh::kernel::detail {
namespace {

mpq_class exact_value(const Expansion& e) {
  mpq_class sum = 0;
  for (int i = 0; i < e.size(); ++i) sum += mpq_class(e[i]);
  return sum;
}

// Shewchuk's invariants: increasing magnitude, no zeros, and nonoverlapping (the lowest set
// bit of each component lies above the highest set bit of the previous one).
::testing::AssertionResult well_formed(const Expansion& e) {
  for (int i = 0; i < e.size(); ++i) {
    if (e[i] == 0 || !std::isfinite(e[i]))
      return ::testing::AssertionFailure() << "component " << i;
  }
  for (int i = 1; i < e.size(); ++i) {
    int exp_hi_prev;
    std::frexp(e[i - 1], &exp_hi_prev);  // |e[i-1]| < 2^exp_hi_prev
    // The lowest set bit of e[i]: e[i] = m 2^k with m odd.
    double m = e[i];
    int k = 0;
    {
      int ex;
      const double frac = std::frexp(m, &ex);
      double mant = std::ldexp(frac, 53);
      k = ex - 53;
      while (std::fmod(mant, 2.0) == 0) {
        mant /= 2;
        ++k;
      }
    }
    if (k < exp_hi_prev) {
      return ::testing::AssertionFailure()
             << "components " << i - 1 << " and " << i << " overlap: " << e[i - 1] << ", " << e[i];
    }
  }
  return ::testing::AssertionSuccess();
}

// A random double with a random exponent in [lo, hi] and random sign.
double random_double(skinmesh::test::Rng& rng, int lo, int hi) {
  const double frac = rng.uniform(0.5, 1.0);
  const double v = std::ldexp(frac, rng.uniform_int(lo, hi));
  return (rng.bits() & 1) ? v : -v;
}

TEST(Expansion, TwoSumTwoDiffTwoProductAreExact) {
  skinmesh::test::Rng rng;
  for (int i = 0; i < 20000; ++i) {
    const double a = random_double(rng, -60, 60), b = random_double(rng, -60, 60);
    double x, y;
    two_sum(a, b, x, y);
    EXPECT_EQ(mpq_class(x) + mpq_class(y), mpq_class(a) + mpq_class(b));
    two_diff(a, b, x, y);
    EXPECT_EQ(mpq_class(x) + mpq_class(y), mpq_class(a) - mpq_class(b));
    two_product(a, b, x, y);
    EXPECT_EQ(mpq_class(x) + mpq_class(y), mpq_class(a) * mpq_class(b));
    EXPECT_EQ(x, a * b);
  }
}

TEST(Expansion, RandomExpressionsAreExactAndWellFormed) {
  skinmesh::test::Rng rng;
  for (int trial = 0; trial < 3000; ++trial) {
    // Build expansions from exact differences, as the predicates do, then combine them.
    Expansion e[4];
    mpq_class q[4];
    for (int i = 0; i < 4; ++i) {
      const double a = random_double(rng, -30, 30);
      const double b = (rng.index(3) == 0) ? std::nextafter(a, 0.0) : random_double(rng, -30, 30);
      e[i] = Expansion::difference(a, b);
      q[i] = mpq_class(a) - mpq_class(b);
      ASSERT_TRUE(well_formed(e[i]));
      ASSERT_EQ(exact_value(e[i]), q[i]);
    }
    Expansion p = e[0] * e[1] - e[2] * e[3];
    mpq_class pq = q[0] * q[1] - q[2] * q[3];
    ASSERT_TRUE(well_formed(p));
    ASSERT_EQ(exact_value(p), pq);
    Expansion r = (p * p + e[0]) * (p - e[3] * e[3] * e[3]);
    mpq_class rq = (pq * pq + q[0]) * (pq - q[3] * q[3] * q[3]);
    ASSERT_TRUE(well_formed(r));
    ASSERT_EQ(exact_value(r), rq);
    EXPECT_EQ(r.sign(), sgn(rq));
    const Expansion z = r - r;
    EXPECT_EQ(z.size(), 0);
    EXPECT_EQ(z.sign(), 0);
  }
}

// Cancellation down to the last bits, the case the predicates exist for.
TEST(Expansion, SignSurvivesCatastrophicCancellation) {
  const double a = 1.0, u = std::ldexp(1.0, -52);
  // (1 + u)^2 - 1 - 2u = u^2 > 0, invisible in double.
  Expansion x = Expansion::difference(a + u, 0.0);
  Expansion v = x * x - Expansion(1.0) - Expansion(2 * u);
  EXPECT_EQ(v.sign(), 1);
  EXPECT_EQ(exact_value(v), mpq_class(u) * mpq_class(u));
  Expansion w = Expansion(1.0) + Expansion(2 * u) - x * x;
  EXPECT_EQ(w.sign(), -1);
}

// Long expansions (components spread over the exponent range) spill from the inline buffer to
// the heap; sums, products, copies and moves keep the exact value.
TEST(Expansion, LongExpansionsStayExact) {
  skinmesh::test::Rng rng;
  Expansion acc;
  mpq_class q = 0;
  for (int i = 0; i < 30; ++i) {
    const double t = random_double(rng, -900 + 60 * i, -900 + 60 * i);
    acc = acc + Expansion(t);
    q += mpq_class(t);
  }
  ASSERT_GT(acc.size(), 24);
  ASSERT_TRUE(well_formed(acc));
  ASSERT_EQ(exact_value(acc), q);
  const double a = random_double(rng, -5, 5), b = random_double(rng, -5, 5);
  Expansion prod = acc * Expansion::difference(a, b);
  const mpq_class pq = q * (mpq_class(a) - mpq_class(b));
  EXPECT_TRUE(well_formed(prod));
  EXPECT_EQ(exact_value(prod), pq);
  Expansion copy(prod);
  EXPECT_EQ(exact_value(copy), pq);
  Expansion moved(std::move(copy));
  EXPECT_EQ(exact_value(moved), pq);
  Expansion assigned;
  assigned = moved;
  EXPECT_EQ(exact_value(assigned), pq);
  Expansion sum = assigned + prod;  // two long expansions
  EXPECT_TRUE(well_formed(sum));
  EXPECT_EQ(exact_value(sum), pq + pq);
  assigned = Expansion(1.0);  // heap storage replaced by inline storage
  EXPECT_EQ(exact_value(assigned), 1);
}

}  // namespace
}  // namespace skinmesh::kernel::detail
