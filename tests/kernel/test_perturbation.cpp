// SPDX-License-Identifier: MIT
// Symbolic perturbation (the "_sos" predicates of predicates.hpp, Devillers-Teillaud weights
// w_i + eps^(N - key_i)).
//
// On exactly degenerate input the perturbed sign
//   (a) equals the oracle's brute-force perturbed sign (gmp_oracle.hpp: the coefficient of each
//       weight as value(w_i + 1) - value(w_i), largest key first; no cofactor formula),
//   (b) depends only on the points and their keys: not on where the points live in memory, not
//       on the key values beyond their order, not on the calls made before,
//   (c) changes with the parity of a permutation of (point, key) pairs for insphere_sos and the
//       5-point power_test_sos, and is invariant under permutations of the sphere arguments of
//       the 4- and 3-point tests,
// and is never zero except in the documented cases (all five centres coplanar; a, b, c
// collinear; z_a == z_b). On non-degenerate input it is the exact sign.
//
// Families: the 8 corners of a box with equal weights (every 5-subset whose first four corners
// span space, in every order), integer points on a sphere, exactly co-orthogonal integer
// weighted points, cocircular points, collinear and Thales configurations, repeated centres.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "skinmesh/kernel/predicates.hpp"
#include "support/gmp_oracle.hpp"
#include "support/kernel_dispatch.hpp"
#include "support/report.hpp"
#include "support/test_random.hpp"

namespace skinmesh::test {
namespace {

using kernel::Axis;
using kernel::PerturbationKey;
using kernel::PredicateId;
using Keys = std::array<PerturbationKey, 5>;

enum class Sos { kInsphere, kPower5, kPower4, kPower3, kPower2 };

// The perturbed predicates, each with the exact predicate it perturbs (whose entry in kPreds
// gives the input shape, the number of points and whether the weights count).
struct SosInfo {
  Sos kind;
  const char* name;
  Pred exact;
};

constexpr std::array<SosInfo, 5> kSos = {{
    {Sos::kInsphere, "insphere_sos", Pred::kInsphere},
    {Sos::kPower5, "power_test_sos(5)", Pred::kPowerTest5},
    {Sos::kPower4, "power_test_sos(4)", Pred::kPowerTest4},
    {Sos::kPower3, "power_test_sos(3)", Pred::kPowerTest3},
    {Sos::kPower2, "power_test_sos(2)", Pred::kPowerTest2},
}};

// sos_info() indexes kSos by kind, so the table must list the kinds in the enum's order.
static_assert([] {
  for (std::size_t i = 0; i < kSos.size(); ++i) {
    if (kSos[i].kind != static_cast<Sos>(i)) return false;
  }
  return true;
}());

const SosInfo& sos_info(Sos s) { return kSos[static_cast<std::size_t>(s)]; }
const PredInfo& exact_info(Sos s) { return pred_info(sos_info(s).exact); }
const char* sos_name(Sos s) { return sos_info(s).name; }
std::size_t arity(Sos s) { return exact_info(s).arity; }

// One call of a perturbed predicate: its points (argument order) and their keys.
struct SosCase {
  Sos kind = Sos::kPower5;
  std::array<WeightedPoint, 5> x{};
  Keys keys{};
};

template <class T, std::size_t N>
std::array<T, N> first(const std::array<T, 5>& a) {
  std::array<T, N> out{};
  std::copy_n(a.begin(), N, out.begin());
  return out;
}

// The kernel's and the oracle's perturbed predicates take the same arguments, so one switch
// (sos_sign) serves both; Impl says whose overloads it calls.
struct KernelSos {
  static Sign insphere_sos(const auto&... args) { return kernel::insphere_sos(args...); }
  static Sign power_test_sos(const auto&... args) { return kernel::power_test_sos(args...); }
};
struct OracleSos {
  static Sign insphere_sos(const auto&... args) { return oracle::insphere_sos(args...); }
  static Sign power_test_sos(const auto&... args) { return oracle::power_test_sos(args...); }
};

template <class Impl>
Sign sos_sign(const SosCase& c) {
  const auto& x = c.x;
  switch (c.kind) {
    case Sos::kInsphere:
      return Impl::insphere_sos(x[0].p, x[1].p, x[2].p, x[3].p, x[4].p, c.keys);
    case Sos::kPower5:
      return Impl::power_test_sos(x[0], x[1], x[2], x[3], x[4], c.keys);
    case Sos::kPower4:
      return Impl::power_test_sos(x[0], x[1], x[2], x[3], first<PerturbationKey, 4>(c.keys));
    case Sos::kPower3:
      return Impl::power_test_sos(x[0], x[1], x[2], first<PerturbationKey, 3>(c.keys));
    case Sos::kPower2:
      return Impl::power_test_sos(x[0], x[1], first<PerturbationKey, 2>(c.keys));
  }
  return Sign::kZero;
}

Sign kernel_sos(const SosCase& c) { return sos_sign<KernelSos>(c); }

// The same call from other memory (a heap copy), so an address-dependent tie-break would show.
Sign kernel_sos_copied(const SosCase& c) {
  const std::vector<SosCase> heap(3, c);
  return kernel_sos(heap[1]);
}

Sign oracle_sos(const SosCase& c) { return sos_sign<OracleSos>(c); }

// A case's points as a predicate Input, for the exact predicates and describe().
Input input_of(const SosCase& c) {
  Input in;
  in.x = c.x;
  return in;
}

// value(): the oracle is defined on every input of these five predicates.
Sign oracle_exact(const SosCase& c) { return oracle_sign(exact_info(c.kind), input_of(c)).value(); }

Sign kernel_exact(const SosCase& c) { return kernel_default(sos_info(c.kind).exact, input_of(c)); }

bool all_five_coplanar(const std::array<WeightedPoint, 5>& x) {
  for (std::size_t skip = 0; skip < 5; ++skip) {
    std::array<Point3, 4> q{};
    std::size_t k = 0;
    for (std::size_t i = 0; i < 5; ++i) {
      if (i != skip) q[k++] = x[i].p;
    }
    if (oracle::orient3d(q[0], q[1], q[2], q[3]) != Sign::kZero) return false;
  }
  return true;
}

bool collinear(const Point3& a, const Point3& b, const Point3& c) {
  // Collinear in 3D iff collinear in all three coordinate projections.
  for (const Axis ax : {Axis::kX, Axis::kY, Axis::kZ}) {
    if (oracle::orient2d(a, b, c, ax) != Sign::kZero) return false;
  }
  return true;
}

// The documented cases in which the perturbed sign is ZERO.
bool documented_zero(const SosCase& c) {
  switch (c.kind) {
    case Sos::kInsphere:
    case Sos::kPower5:
      return all_five_coplanar(c.x);
    case Sos::kPower4:
      return collinear(c.x[0].p, c.x[1].p, c.x[2].p);
    case Sos::kPower3:
      return c.x[0].p == c.x[1].p;
    case Sos::kPower2:
      return false;
  }
  return false;
}

std::string describe(const SosCase& c) {
  std::string s = std::string(sos_name(c.kind)) + " " +
                  test::describe(input_of(c), arity(c.kind), exact_info(c.kind).weighted) +
                  " keys=";
  for (std::size_t i = 0; i < arity(c.kind); ++i) s += std::to_string(c.keys[i]) + " ";
  return s;
}

// Property (a) and the zero cases on one degenerate call; returns the kernel's answer.
Sign check_degenerate(const SosCase& c, Mismatches& bad) {
  const Sign exact = oracle_exact(c);
  if (exact != Sign::kZero) {
    bad.add("generator: not degenerate: " + describe(c));
    return exact;
  }
  const Sign got = kernel_sos(c);
  const Sign expected = oracle_sos(c);
  if (got != expected) {
    bad.add(std::string("expected ") + sign_name(expected) + " got " + sign_name(got) + " on " +
            describe(c));
  }
  const bool zero_expected = documented_zero(c);
  if ((got == Sign::kZero) != zero_expected) {
    bad.add(std::string(zero_expected ? "documented zero case gave "
                                      : "zero outside the documented cases: ") +
            sign_name(got) + " on " + describe(c));
  }
  if (kernel_exact(c) != Sign::kZero) bad.add("exact predicate not ZERO on " + describe(c));
  return got;
}

// The 8 corners of the box origin + [0, sx] x [0, sy] x [0, sz] (co-spherical for any box).
std::array<Point3, 8> box_corners(const Point3& origin, double sx, double sy, double sz) {
  std::array<Point3, 8> c{};
  for (std::size_t i = 0; i < 8; ++i) {
    c[i] = {origin.x + ((i & 1U) != 0 ? sx : 0.0), origin.y + ((i & 2U) != 0 ? sy : 0.0),
            origin.z + ((i & 4U) != 0 ? sz : 0.0)};
  }
  return c;
}

// Visits every ordered 5-tuple of distinct corner indices whose first four are not coplanar.
template <class Visit>
void for_each_corner_tuple(const std::array<Point3, 8>& corners, Visit visit) {
  std::array<std::size_t, 5> t{};
  for (t[0] = 0; t[0] < 8; ++t[0]) {
    for (t[1] = 0; t[1] < 8; ++t[1]) {
      if (t[1] == t[0]) continue;
      for (t[2] = 0; t[2] < 8; ++t[2]) {
        if (t[2] == t[0] || t[2] == t[1]) continue;
        for (t[3] = 0; t[3] < 8; ++t[3]) {
          if (t[3] == t[0] || t[3] == t[1] || t[3] == t[2]) continue;
          if (oracle::orient3d(corners[t[0]], corners[t[1]], corners[t[2]], corners[t[3]]) ==
              Sign::kZero) {
            continue;
          }
          for (t[4] = 0; t[4] < 8; ++t[4]) {
            if (t[4] == t[0] || t[4] == t[1] || t[4] == t[2] || t[4] == t[3]) continue;
            visit(t);
          }
        }
      }
    }
  }
}

struct Box {
  Point3 origin;
  double sx, sy, sz;
};

std::vector<Box> test_boxes(Rng& rng) {
  return {{{0, 0, 0}, 1, 1, 1},                        // the unit cube
          {{-3, 5, 7}, 2, 2, 2},                       // a cube off the origin
          {uniform_point(rng, -1, 1), 0.1, 0.3, 0.7},  // a box, rounded corners
          {{std::ldexp(3.0, -40), 0, std::ldexp(-1.0, -41)},
           std::ldexp(1.0, -38),
           std::ldexp(1.0, -38),
           std::ldexp(1.0, -38)},
          {{1e10, -1e10, 3e9}, 1e6, 1e6, 1e6}};
}

// Random distinct keys for the 8 corners.
std::array<PerturbationKey, 8> corner_keys(Rng& rng) {
  std::array<PerturbationKey, 8> k{};
  const auto five = distinct_keys<5>(rng, 1 << 20);
  const auto three = distinct_keys<3>(rng, 1 << 20);
  for (std::size_t i = 0; i < 5; ++i) k[i] = five[i];
  for (std::size_t i = 0; i < 3; ++i) k[5 + i] = three[i] + (1U << 21);  // distinct from five
  rng.shuffle(std::span<PerturbationKey>(k));
  return k;
}

SosCase corner_case(Sos kind, const std::array<Point3, 8>& corners, double w,
                    const std::array<PerturbationKey, 8>& keys,
                    const std::array<std::size_t, 5>& t) {
  SosCase c;
  c.kind = kind;
  for (std::size_t i = 0; i < 5; ++i) {
    c.x[i] = {corners[t[i]], kind == Sos::kInsphere ? 0.0 : w};
    c.keys[i] = keys[t[i]];
  }
  return c;
}

// ---- (a): agreement with the brute-force oracle on degenerate families ------------------------

// Every ordered 5-tuple of box corners (6720 per box, minus those with four coplanar first
// points) for insphere_sos; keys are a random labelling of the corners.
TEST(PerturbedAgreement, BoxCornersInsphere) {
  Rng rng;
  Mismatches bad("insphere_sos on box corners", "failures");
  for (const Box& b : test_boxes(rng)) {
    const auto corners = box_corners(b.origin, b.sx, b.sy, b.sz);
    const auto keys = corner_keys(rng);
    int n = 0;
    for_each_corner_tuple(corners, [&](const std::array<std::size_t, 5>& t) {
      check_degenerate(corner_case(Sos::kInsphere, corners, 0.0, keys, t), bad);
      ++n;
    });
    EXPECT_GT(n, 3000);
  }
}

// The same with equal weights (the corners stay co-orthogonal): power_test_sos with 5 points.
TEST(PerturbedAgreement, BoxCornersPowerTest) {
  Rng rng;
  Mismatches bad("power_test_sos(5) on box corners", "failures");
  for (const Box& b : test_boxes(rng)) {
    const auto corners = box_corners(b.origin, b.sx, b.sy, b.sz);
    const auto keys = corner_keys(rng);
    const double w = rng.uniform(-1, 1) * b.sx * b.sx;
    for_each_corner_tuple(corners, [&](const std::array<std::size_t, 5>& t) {
      check_degenerate(corner_case(Sos::kPower5, corners, w, keys, t), bad);
    });
  }
}

// Five distinct integer points of one sphere, random order and keys, translated and scaled.
TEST(PerturbedAgreement, CosphericalLatticePoints) {
  Rng rng;
  Mismatches bad("co-spherical lattice points", "failures");
  const std::array<std::vector<Point3>, 3> spheres = {
      lattice_sphere_points(9), lattice_sphere_points(50), lattice_sphere_points(325)};
  for (int i = 0; i < 4000; ++i) {
    const std::vector<Point3>& s = spheres[rng.index(spheres.size())];
    std::vector<std::size_t> idx(s.size());
    std::iota(idx.begin(), idx.end(), std::size_t{0});
    rng.shuffle(std::span<std::size_t>(idx));
    const Vec3 t{static_cast<double>(rng.uniform_int(-100, 100)),
                 static_cast<double>(rng.uniform_int(-100, 100)),
                 static_cast<double>(rng.uniform_int(-100, 100))};
    const double scale = random_power_of_two(rng, -60, 60);
    const double w = scale * scale * rng.uniform_int(-4, 4);
    SosCase c;
    c.kind = rng.coin() ? Sos::kInsphere : Sos::kPower5;
    for (std::size_t j = 0; j < 5; ++j) {
      const Point3 q = s[idx[j]] + t;
      c.x[j] = {{q.x * scale, q.y * scale, q.z * scale}, c.kind == Sos::kInsphere ? 0.0 : w};
    }
    c.keys = distinct_keys<5>(rng);
    check_degenerate(c, bad);
  }
}

// Exactly co-orthogonal integer weighted points (w = |p - z|^2 - W), 5, 4, 3 and 2 at a time;
// the 4-point inputs have a, b, c in a plane through z and d anywhere, the 3-point ones a, b on a
// line through z (test_random's exactly degenerate family).
TEST(PerturbedAgreement, CoorthogonalWeightedPoints) {
  Rng rng;
  Mismatches bad("co-orthogonal weighted points", "failures");
  for (const Sos kind : {Sos::kPower5, Sos::kPower4, Sos::kPower3, Sos::kPower2}) {
    for (int i = 0; i < 3000; ++i) {
      SosCase c;
      c.kind = kind;
      c.x = make_input(exact_info(kind).id,
                       rng.coin() ? Family::kExactlyDegenerate : Family::kExactlyDegenerateScaled,
                       rng)
                .x;
      c.keys = distinct_keys<5>(rng);
      check_degenerate(c, bad);
    }
  }
}

// Four cocircular points (a circle of integer points, embedded in a tilted plane by an
// orthogonal pair of integer vectors of equal length) with equal weights: the 4-point test with
// d in the plane.
TEST(PerturbedAgreement, CocircularFourPoints) {
  Rng rng;
  Mismatches bad("power_test_sos(4) on cocircular points", "failures");
  const std::vector<Point3> circle = lattice_circle_points(625);  // x^2 + y^2 = 25^2
  ASSERT_GE(circle.size(), 12U);
  const std::array<std::pair<Vec3, Vec3>, 3> frames = {
      {{{1, 0, 0}, {0, 1, 0}},
       {{1, 2, 2}, {2, 1, -2}},
       {{2, 3, 6}, {6, 2, -3}}}};  // |u|=|v|, u.v=0
  for (int i = 0; i < 4000; ++i) {
    const auto& [u, v] = frames[rng.index(frames.size())];
    std::vector<std::size_t> idx(circle.size());
    std::iota(idx.begin(), idx.end(), std::size_t{0});
    rng.shuffle(std::span<std::size_t>(idx));
    const Point3 o{static_cast<double>(rng.uniform_int(-50, 50)),
                   static_cast<double>(rng.uniform_int(-50, 50)),
                   static_cast<double>(rng.uniform_int(-50, 50))};
    const double w = rng.uniform_int(-20, 20);
    SosCase c;
    c.kind = Sos::kPower4;
    for (std::size_t j = 0; j < 4; ++j) {
      const Point3& q = circle[idx[j]];
      c.x[j] = {o + (q.x * u + q.y * v), w};
    }
    c.keys = distinct_keys<5>(rng);
    check_degenerate(c, bad);
  }
}

// Three collinear centres with weights that make the 3-point test exactly zero, and the Thales
// configuration (c on the sphere with diameter ab, zero weights).
TEST(PerturbedAgreement, CollinearAndThalesThreePoints) {
  Rng rng;
  Mismatches bad("power_test_sos(3)", "failures");
  for (int i = 0; i < 3000; ++i) {
    const Point3 z = int_point(rng, 99);
    const Vec3 u{static_cast<double>(rng.uniform_int(-9, 9)),
                 static_cast<double>(rng.uniform_int(-9, 9)),
                 static_cast<double>(rng.uniform_int(1, 9))};
    const double big_w = rng.uniform_int(-500, 500);
    SosCase c;
    c.kind = Sos::kPower3;
    for (std::size_t j = 0; j < 3; ++j) {
      const Point3 p = z + static_cast<double>(rng.uniform_int(-9, 9)) * u;
      c.x[j] = {p, squared_distance(p, z) - big_w};
    }
    c.keys = distinct_keys<5>(rng);
    check_degenerate(c, bad);
    // Thales: a = m - r, b = m + r, c = m + s with |s| = |r| (3-4-5 and 0-5 rotations).
    const Point3 m = z;
    const std::array<Vec3, 6> radii = {
        {{5, 0, 0}, {0, 5, 0}, {3, 4, 0}, {0, 3, 4}, {4, 0, 3}, {0, 0, -5}}};
    const Vec3 r = radii[rng.index(6)];
    const Vec3 s = radii[rng.index(6)];
    SosCase t;
    t.kind = Sos::kPower3;
    t.x[0] = {m - r, 0.0};
    t.x[1] = {m + r, 0.0};
    t.x[2] = {m + (rng.coin() ? s : -s), 0.0};
    t.keys = distinct_keys<5>(rng);
    check_degenerate(t, bad);
  }
}

// Two spheres with power_test(a, b) exactly zero: repeated centres with equal weights, and
// w_b = w_a + |z_a - z_b|^2. The larger key decides: b's weight grows when its key is larger,
// which makes b closer than orthogonal (POSITIVE).
TEST(PerturbedAgreement, TwoPoints) {
  Rng rng;
  Mismatches bad("power_test_sos(2)", "failures");
  for (int i = 0; i < 3000; ++i) {
    const Point3 a = int_point(rng, 99);
    const double wa = rng.uniform_int(-99, 99);
    const Vec3 d = rng.coin() ? Vec3{} : int_vec(rng, 9);
    SosCase c;
    c.kind = Sos::kPower2;
    c.x[0] = {a, wa};
    c.x[1] = {a + d, wa + squared_norm(d)};
    c.keys = distinct_keys<5>(rng);
    const Sign got = check_degenerate(c, bad);
    const Sign by_key = c.keys[1] > c.keys[0] ? Sign::kPositive : Sign::kNegative;
    if (got != by_key)
      bad.add(std::string("larger key rule: got ") + sign_name(got) + " on " + describe(c));
  }
}

// A repeated point in the 5-point tests: one of the points equal to another (same centre and
// weight) under a different key; the first four span space.
TEST(PerturbedAgreement, RepeatedPointInFivePointTests) {
  Rng rng;
  Mismatches bad("repeated point", "failures");
  for (int i = 0; i < 4000; ++i) {
    SosCase c;
    c.kind = rng.coin() ? Sos::kInsphere : Sos::kPower5;
    do {
      for (std::size_t j = 0; j < 4; ++j) c.x[j] = uniform_weighted(rng, -1, 1, 0, 1);
    } while (oracle::orient3d(c.x[0].p, c.x[1].p, c.x[2].p, c.x[3].p) == Sign::kZero);
    if (c.kind == Sos::kInsphere) {
      for (WeightedPoint& q : c.x) q.w = 0;
    }
    c.x[4] = c.x[rng.index(4)];
    // Put the repeated pair in random positions.
    rng.shuffle(std::span<WeightedPoint>(c.x));
    c.keys = distinct_keys<5>(rng);
    check_degenerate(c, bad);
  }
}

// Hand-derived perturbed signs (from w_i(eps) = w_i + eps^(N - key_i) and the predicates'
// prose), so the oracle's reading of the scheme is pinned as well:
//  * 5 points, e with the largest key: e's weight grows, e becomes closer than orthogonal, so
//    the sign is orient3d(a, b, c, d);
//  * 4 points, d with the largest key: d's weight grows, d becomes closer than orthogonal to
//    the circle of a, b, c: POSITIVE;
//  * 3 points, c with the largest key: POSITIVE likewise;
//  * 2 points: POSITIVE iff b has the larger key.
TEST(PerturbedAgreement, HandDerivedSigns) {
  const Point3 o{0, 0, 0}, ex{1, 0, 0}, ey{0, 1, 0}, ez{0, 0, 1}, exy{1, 1, 0};
  const WeightedPoint a{o, 0}, b{ex, 0}, c{ey, 0}, d{ez, 0}, e{exy, 0};
  // Unit-cube corners: (1,1,0) lies on the circumsphere of o, ex, ey, ez.
  EXPECT_EQ(oracle::insphere_sos(o, ex, ey, ez, exy, {1, 2, 3, 4, 9}), Sign::kPositive);
  EXPECT_EQ(kernel::insphere_sos(o, ex, ey, ez, exy, {1, 2, 3, 4, 9}), Sign::kPositive);
  EXPECT_EQ(oracle::insphere_sos(ex, o, ey, ez, exy, {1, 2, 3, 4, 9}), Sign::kNegative);
  EXPECT_EQ(kernel::insphere_sos(ex, o, ey, ez, exy, {1, 2, 3, 4, 9}), Sign::kNegative);
  EXPECT_EQ(oracle::power_test_sos(a, b, c, d, e, {1, 2, 3, 4, 9}), Sign::kPositive);
  EXPECT_EQ(kernel::power_test_sos(a, b, c, d, e, {1, 2, 3, 4, 9}), Sign::kPositive);
  // Square (0,0),(1,0),(0,1),(1,1) in z = 0: cocircular; d = (1,1,0) with the largest key.
  EXPECT_EQ(oracle::power_test_sos(a, b, c, e, {1, 2, 3, 9}), Sign::kPositive);
  EXPECT_EQ(kernel::power_test_sos(a, b, c, e, {1, 2, 3, 9}), Sign::kPositive);
  // (0,0,0), (2,0,0) and c = (1,1,0) on the Thales circle, c with the largest key.
  const WeightedPoint t0{o, 0}, t1{{2, 0, 0}, 0}, t2{{1, 1, 0}, 0};
  EXPECT_EQ(oracle::power_test_sos(t0, t1, t2, {1, 2, 9}), Sign::kPositive);
  EXPECT_EQ(kernel::power_test_sos(t0, t1, t2, {1, 2, 9}), Sign::kPositive);
  const WeightedPoint s{{3, 3, 3}, 2};
  EXPECT_EQ(oracle::power_test_sos(s, s, {1, 2}), Sign::kPositive);
  EXPECT_EQ(kernel::power_test_sos(s, s, {1, 2}), Sign::kPositive);
  EXPECT_EQ(oracle::power_test_sos(s, s, {2, 1}), Sign::kNegative);
  EXPECT_EQ(kernel::power_test_sos(s, s, {2, 1}), Sign::kNegative);
}

// Non-degenerate input: the perturbed sign is the exact sign.
TEST(PerturbedAgreement, NonDegenerateEqualsExact) {
  Rng rng;
  Mismatches bad("non-degenerate", "failures");
  for (const SosInfo& sos : kSos) {
    for (const Family f : {Family::kUniform, Family::kNearDegenerate, Family::kWideExponents,
                           Family::kExtremeExponents}) {
      for (int i = 0; i < 1500; ++i) {
        SosCase c;
        c.kind = sos.kind;
        c.x = make_input(pred_info(sos.exact).id, f, rng).x;
        c.keys = distinct_keys<5>(rng);
        const Sign exact = oracle_exact(c);
        if (exact == Sign::kZero) continue;
        const Sign got = kernel_sos(c);
        if (got != exact) {
          bad.add(std::string("expected the exact sign ") + sign_name(exact) + " got " +
                  sign_name(got) + " on " + describe(c));
        }
      }
    }
  }
}

// ---- documented zeros ------------------------------------------------------------------------

TEST(PerturbedZeros, DocumentedCases) {
  Rng rng;
  Mismatches bad("documented zeros", "failures");
  for (int i = 0; i < 2000; ++i) {
    // Five coplanar centres (integer lattice of a plane), any weights and keys.
    const Point3 a = int_point(rng, 99);
    const Vec3 u{static_cast<double>(rng.uniform_int(-9, 9)),
                 static_cast<double>(rng.uniform_int(-9, 9)),
                 static_cast<double>(rng.uniform_int(1, 9))};
    const Vec3 v{static_cast<double>(rng.uniform_int(1, 9)),
                 static_cast<double>(rng.uniform_int(-9, 9)),
                 static_cast<double>(rng.uniform_int(-9, 9))};
    std::array<WeightedPoint, 5> x{};
    for (WeightedPoint& q : x) {
      q = {a + (static_cast<double>(rng.uniform_int(-5, 5)) * u +
                static_cast<double>(rng.uniform_int(-5, 5)) * v),
           rng.uniform(-50, 50)};
    }
    const Keys k = distinct_keys<5>(rng);
    if (kernel::power_test_sos(x[0], x[1], x[2], x[3], x[4], k) != Sign::kZero) {
      bad.add("5 coplanar: power_test_sos not ZERO: " + describe(SosCase{Sos::kPower5, x, k}));
    }
    if (kernel::insphere_sos(x[0].p, x[1].p, x[2].p, x[3].p, x[4].p, k) != Sign::kZero) {
      bad.add("5 coplanar: insphere_sos not ZERO: " + describe(SosCase{Sos::kInsphere, x, k}));
    }
    // a, b, c collinear (the centres of x[0] along u), any d.
    const WeightedPoint p0{a, rng.uniform(-50, 50)};
    const WeightedPoint p1{a + 2.0 * u, rng.uniform(-50, 50)};
    const WeightedPoint p2{a - 3.0 * u, rng.uniform(-50, 50)};
    const WeightedPoint d = uniform_weighted(rng, -99, 99, -50, 50);
    if (kernel::power_test_sos(p0, p1, p2, d, {k[0], k[1], k[2], k[3]}) != Sign::kZero) {
      bad.add("collinear a, b, c: power_test_sos(4) not ZERO: " +
              describe(SosCase{Sos::kPower4, {p0, p1, p2, d, d}, k}));
    }
    // z_a == z_b, any weights.
    const WeightedPoint q1{a, rng.uniform(-50, 50)};
    if (kernel::power_test_sos(p0, q1, d, {k[0], k[1], k[2]}) != Sign::kZero) {
      bad.add("z_a == z_b: power_test_sos(3) not ZERO: " +
              describe(SosCase{Sos::kPower3, {p0, q1, d, d, d}, k}));
    }
    // 2 points: never zero, even for identical spheres.
    if (kernel::power_test_sos(p0, p0, {k[0], k[1]}) == Sign::kZero ||
        kernel::power_test_sos(p0, q1, {k[0], k[1]}) == Sign::kZero) {
      bad.add("power_test_sos(2) ZERO: " + describe(SosCase{Sos::kPower2, {p0, q1, d, d, d}, k}));
    }
  }
}

// ---- the degenerate sample used by (b) and (c) -----------------------------------------------

std::vector<SosCase> degenerate_sample(Rng& rng, Sos kind, int n) {
  std::vector<SosCase> out;
  const PredicateId id = exact_info(kind).id;
  const auto corners = box_corners({0, 0, 0}, 1, 1, 1);
  while (static_cast<int>(out.size()) < n) {
    SosCase c;
    c.kind = kind;
    c.keys = distinct_keys<5>(rng, 1U << 30);
    if ((kind == Sos::kInsphere || kind == Sos::kPower5) && rng.coin()) {
      // Random box corners, equal weights.
      std::array<std::size_t, 8> t{};
      std::iota(t.begin(), t.end(), std::size_t{0});
      rng.shuffle(std::span<std::size_t>(t));
      for (std::size_t j = 0; j < 5; ++j)
        c.x[j] = {corners[t[j]], kind == Sos::kInsphere ? 0.0 : 0.5};
    } else {
      c.x = make_input(
                id, rng.coin() ? Family::kExactlyDegenerate : Family::kExactlyDegenerateScaled, rng)
                .x;
    }
    if (documented_zero(c)) continue;
    out.push_back(c);
  }
  return out;
}

// ---- (b): only the points and the keys matter ------------------------------------------------

// Keys mapped by k -> rank-preserving random increasing map.
Keys remap_keys(const Keys& keys, std::size_t n, Rng& rng) {
  // Argument positions by increasing key (insertion sort: n <= 5, and GCC 12 at -O3 raises a
  // false -Warray-bounds on std::sort over a prefix of a std::array).
  std::array<std::size_t, 5> order{};
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t j = i;
    while (j > 0 && keys[order[j - 1]] > keys[i]) {
      order[j] = order[j - 1];
      --j;
    }
    order[j] = i;
  }
  Keys out = keys;
  PerturbationKey next = static_cast<PerturbationKey>(rng.uniform_int(0, 1000));
  for (std::size_t r = 0; r < n; ++r) {
    out[order[r]] = next;
    next += static_cast<PerturbationKey>(rng.uniform_int(1, 1 << 20));
  }
  return out;
}

// Calls with nothing to do with the case at hand.
void unrelated_calls(Rng& rng) {
  for (int i = 0; i < 5; ++i) {
    const Input in = make_input(PredicateId::kPowerTest5,
                                rng.coin() ? Family::kUniform : Family::kExactlyDegenerate, rng);
    const auto& x = in.x;
    const Keys k = distinct_keys<5>(rng);
    (void)kernel::power_test_sos(x[0], x[1], x[2], x[3], x[4], k);
    (void)kernel::insphere_sos(x[0].p, x[1].p, x[2].p, x[3].p, x[4].p, k);
    (void)kernel::power_test_sos(x[0], x[1], x[2], x[3], {k[0], k[1], k[2], k[3]});
    (void)kernel::power_test_sos(x[0], x[1], x[2], {k[0], k[1], k[2]});
    (void)kernel::power_test_sos(x[0], x[1], {k[0], k[1]});
    (void)kernel::orient3d(x[0].p, x[1].p, x[2].p, x[3].p);
  }
}

TEST(PerturbedDeterminism, DependsOnlyOnPointsAndKeys) {
  Rng rng;
  Mismatches bad("determinism", "failures");
  for (const Sos kind : {Sos::kInsphere, Sos::kPower5, Sos::kPower4, Sos::kPower3, Sos::kPower2}) {
    for (const SosCase& c : degenerate_sample(rng, kind, 1500)) {
      const Sign r = kernel_sos(c);
      if (kernel_sos_copied(c) != r) bad.add("copied to the heap: " + describe(c));
      SosCase shifted = c;
      shifted.keys = remap_keys(c.keys, arity(kind), rng);
      if (kernel_sos(shifted) != r)
        bad.add("keys remapped monotonically: " + describe(c) + " vs " + describe(shifted));
      SosCase affine = c;
      for (std::size_t i = 0; i < 5; ++i) affine.keys[i] = 3 * (c.keys[i] % (1U << 30)) + 7;
      if (kernel_sos(affine) != r) bad.add("keys k -> 3k + 7: " + describe(c));
      unrelated_calls(rng);
      if (kernel_sos(c) != r) bad.add("after unrelated calls: " + describe(c));
    }
  }
}

// ---- (c): permutations ------------------------------------------------------------------------

int parity(const std::array<std::size_t, 5>& perm, std::size_t n) {
  int inversions = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) inversions += perm[i] > perm[j] ? 1 : 0;
  }
  return inversions % 2 == 0 ? 1 : -1;
}

SosCase permuted(const SosCase& c, const std::array<std::size_t, 5>& perm, std::size_t n) {
  SosCase out = c;
  for (std::size_t i = 0; i < n; ++i) {
    out.x[i] = c.x[perm[i]];
    out.keys[i] = c.keys[perm[i]];
  }
  return out;
}

// insphere_sos and power_test_sos(5): every permutation of the (point, key) pairs multiplies
// the sign by the permutation's parity.
TEST(PerturbedPermutations, FivePointTestsFollowTheParity) {
  Rng rng;
  Mismatches bad("parity", "failures");
  for (const Sos kind : {Sos::kInsphere, Sos::kPower5}) {
    for (const SosCase& c : degenerate_sample(rng, kind, 300)) {
      const Sign r = kernel_sos(c);
      std::array<std::size_t, 5> perm = {0, 1, 2, 3, 4};
      do {
        const Sign s = kernel_sos(permuted(c, perm, 5));
        const Sign expected = parity(perm, 5) > 0 ? r : -r;
        if (s != expected) {
          bad.add("permutation " + std::to_string(perm[0]) + std::to_string(perm[1]) +
                  std::to_string(perm[2]) + std::to_string(perm[3]) + std::to_string(perm[4]) +
                  " of " + describe(c) + ": got " + sign_name(s) + " expected " +
                  sign_name(expected));
        }
      } while (std::next_permutation(perm.begin(), perm.end()));
    }
  }
}

// power_test_sos(4) is invariant under the 6 permutations of (a, b, c) with their keys, and
// power_test_sos(3) under swapping (a, b) with their keys.
TEST(PerturbedPermutations, SphereArgumentsAreSymmetric) {
  Rng rng;
  Mismatches bad("sphere symmetry", "failures");
  for (const Sos kind : {Sos::kPower4, Sos::kPower3}) {
    const std::size_t spheres = kind == Sos::kPower4 ? 3 : 2;
    for (const SosCase& c : degenerate_sample(rng, kind, 2000)) {
      const Sign r = kernel_sos(c);
      std::array<std::size_t, 5> perm = {0, 1, 2, 3, 4};
      do {
        const Sign s = kernel_sos(permuted(c, perm, spheres));
        if (s != r) bad.add("permuted spheres of " + describe(c));
      } while (
          std::next_permutation(perm.begin(), perm.begin() + static_cast<std::ptrdiff_t>(spheres)));
    }
  }
}

}  // namespace
}  // namespace skinmesh::test
