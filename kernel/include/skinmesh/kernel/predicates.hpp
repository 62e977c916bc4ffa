// SPDX-License-Identifier: MIT
// Exact geometric predicates for (weighted) Delaunay triangulations in 3D.
//
// Every predicate returns the exact sign of a polynomial in its double inputs. Each is
// evaluated in stages and stops at the first stage that can certify the sign:
//
//   1. filter     the polynomial in double, with a semi-static error bound C * S^deg (S the
//                 largest coordinate difference; the constant C is derived at compile time
//                 from the very expression that is evaluated, see detail/error_bound.hpp);
//   2. expansion  the same polynomial in Shewchuk's floating-point expansion arithmetic
//                 (Shewchuk, "Adaptive precision floating-point arithmetic and fast robust
//                 geometric predicates", DCG 18, 1997), from exact coordinate differences
//                 (two_diff). Expansions grow only as far as the input needs: for differences
//                 that happen to be exact they stay one component long. Exact whenever no
//                 intermediate can underflow or overflow, which is checked on the input's
//                 exponents before this stage is entered. For insphere and the 5-point power
//                 test the stage is adaptive (Shewchuk's sense): the determinant in
//                 double-double arithmetic from the exact differences, with a semi-static
//                 error bound derived like the filter's, decides input that is co-spherical
//                 (co-orthogonal) only up to rounding; exactly degenerate input goes on to
//                 the exact expansions, on fixed-size stack arrays when every coordinate
//                 difference is a double;
//   3. exact      the same polynomial over GMP integers (inputs scaled by a common power of
//                 two, so the conversion from double is exact). Reached only by inputs whose
//                 magnitudes would underflow or overflow the expansions (e.g. 1e-200, 1e+200);
//   4. perturbed  when the exact value is zero and the predicate is one the triangulation
//                 perturbs (below), the sign of the symbolically perturbed polynomial.
//
// Weighted predicates lift inside the exact evaluation (docs/design.md §7): the lifted
// coordinate ||z||^2 - w is formed from the raw x, y, z, w in each stage's own arithmetic, so
// the answers are exact for the doubles given, not for a rounded lift.
//
// ---------------------------------------------------------------------------------------------
// Conventions (all signs below are exact unless a "_sos" suffix says perturbed)
//
//   orient3d(a,b,c,d)   = sign det[b-a; c-a; d-a]  (rows).  Positive when d lies on the side of
//                         the plane abc into which (b-a) x (c-a) points. Equals the sign of the
//                         4x4 determinant with rows (1, x, y, z).
//   orient2d(a,b,c,ax)  = orientation of the projections of a, b, c onto the coordinate plane
//                         that drops axis `ax`, with the remaining axes in cyclic order:
//                         drop z -> (x, y), drop x -> (y, z), drop y -> (z, x). So for points
//                         in a plane z = const, orient2d(a,b,c,kZ) is the usual 2D orientation.
//   insphere(a,b,c,d,e) = positive when e is strictly inside the circumsphere of a, b, c, d
//                         and orient3d(a,b,c,d) > 0; the sign flips with the orientation of
//                         abcd. Equals -sign det of the 5x5 matrix with rows (1, x, y, z, |p|^2).
//   power_test(a,b,c,d,e) the weighted insphere: positive when e is closer than orthogonal to
//                         the orthosphere of a, b, c, d (pi(z, e) < w for the orthosphere
//                         (z, w)) and orient3d(a,b,c,d) > 0. Equals -sign det of the 5x5 matrix
//                         with rows (1, x, y, z, |p|^2 - w)  (thesis §2.1.3).
//   power_test(a,b,c,d) the 4-point test the infinite vertex and coplanar inputs reduce to:
//                         positive when d is closer than orthogonal to the smallest orthosphere
//                         of a, b, c (the orthosphere whose centre lies in the plane of abc).
//                         For d in that plane this is the 2D power test of the plane. Symmetric
//                         in a, b, c. ZERO when a, b, c are collinear (no such sphere).
//   power_test(a,b,c)   the same for the smallest orthosphere of a, b (centre on line ab);
//                         the collinear 3-point test. ZERO when a and b have the same centre.
//   power_test(a,b)     positive when b is closer than orthogonal to the sphere (z_a, -w_a),
//                         the orthosphere of a alone: ||z_a - z_b||^2 + w_a - w_b < 0. For
//                         coincident centres: w_b > w_a, i.e. b makes a redundant.
//   orthosphere_power_sign(a,b[,c], q)
//                       = sign of pi(z_X, q) - w_X for the smallest orthosphere (z_X, w_X) of
//                         the 2 or 3 spheres X: negative = closer than orthogonal. This is the
//                         alpha complex's attachment test (thesis §2.1.4); it is minus the
//                         matching power_test.
//   orthosphere_weight_sign(a,b[,c[,d]])
//                       = sign of w_X, the weight (squared radius) of the smallest orthosphere
//                         of X; negative when the balls of X have a common point (thesis
//                         §2.1.4: the simplex belongs to the dual complex at alpha = 0 only if
//                         this is not positive). Precondition: the centres are affinely
//                         independent; otherwise the result is the sign of a meaningless
//                         polynomial (the call is still safe).
//
// ---------------------------------------------------------------------------------------------
// Symbolic perturbation (the "_sos" functions)
//
// The scheme is Devillers and Teillaud's for weighted Delaunay triangulations ("Perturbations
// for Delaunay and weighted Delaunay 3D triangulations", Computational Geometry 44, 2011), in
// the Simulation-of-Simplicity style of Edelsbrunner and Muecke (ACM TOG 9, 1990): only the
// weights are perturbed,
//
//     w_i(eps) = w_i + eps^(N - key_i),    0 < eps infinitesimal,  N > every key,
//
// so the point with the largest key receives the dominant perturbation. Because positions do
// not move, orientation predicates are unaffected by the perturbation: their exact sign, zero
// included, *is* the perturbed sign, and the triangulation handles coplanar and collinear
// input combinatorially (lower-dimensional triangulations). The power tests are affine in the
// weights, so when the exact value is zero the perturbed sign is decided by the highest-key
// point whose coefficient is not zero:
//
//   power_test_sos(a..e)   coefficient of point j (j = 1..5 in argument order) is
//                          (-1)^(j+1) * orient3d(the other four, in argument order); non-zero
//                          unless all five centres are coplanar. The result changes sign with
//                          the parity of a permutation of (point, key) pairs.
//   power_test_sos(a,b,c,d) pi(z_X, d) - w_X is affine in the weights: the coefficient of
//                          w_d is -1 (d's weight grows: d enters the circle, the test turns
//                          positive), that of a vertex j of abc is lambda_j, the barycentric
//                          coordinate of the projection of d onto the plane abc (the test
//                          takes the opposite sign); non-zero unless a, b, c are collinear.
//                          Symmetric in a, b, c.
//   power_test_sos(a,b,c)  the same along the line ab; non-zero unless z_a = z_b.
//   power_test_sos(a,b)    decided by the larger key; never zero.
//   insphere_sos           power_test_sos with all weights zero.
//
// Keys must be distinct within a call; the answer depends only on the points and their keys
// (never on addresses or call order), so the regular triangulation of any input is unique.
//
// ---------------------------------------------------------------------------------------------
// Counters. Each predicate is a function template over kCount; the default argument follows the
// CMake option SKINMESH_PREDICATE_COUNTERS, so with it OFF the default entry points count
// nothing (zero cost), while `orient3d<true>(...)` always counts. Counts are per thread; see
// predicate_stats.hpp.
#pragma once

#include <array>
#include <cstdint>

#include "skinmesh/kernel/types.hpp"

#ifndef SKINMESH_PREDICATE_COUNTERS
#define SKINMESH_PREDICATE_COUNTERS 0
#endif

namespace skinmesh::kernel {

inline constexpr bool kPredicateCountersDefault = SKINMESH_PREDICATE_COUNTERS != 0;

enum class Axis : unsigned char { kX = 0, kY = 1, kZ = 2 };

// The key of a point in the symbolic perturbation: its stable input index.
using PerturbationKey = std::uint32_t;

// ---- orientation (exact; zero is a true answer, see the perturbation note) -----------------
template <bool kCount = kPredicateCountersDefault>
Sign orient2d(const Point3& a, const Point3& b, const Point3& c, Axis dropped);
template <bool kCount = kPredicateCountersDefault>
Sign orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

// ---- in-sphere and power tests, exact (may return zero) ------------------------------------
template <bool kCount = kPredicateCountersDefault>
Sign insphere(const Point3& a, const Point3& b, const Point3& c, const Point3& d, const Point3& e);
template <bool kCount = kPredicateCountersDefault>
Sign power_test(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                const WeightedPoint& d, const WeightedPoint& e);
template <bool kCount = kPredicateCountersDefault>
Sign power_test(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                const WeightedPoint& d);
template <bool kCount = kPredicateCountersDefault>
Sign power_test(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c);
template <bool kCount = kPredicateCountersDefault>
Sign power_test(const WeightedPoint& a, const WeightedPoint& b);

// ---- perturbed (never zero except for the dimensional degeneracies listed above) -----------
template <bool kCount = kPredicateCountersDefault>
Sign insphere_sos(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                  const Point3& e, const std::array<PerturbationKey, 5>& keys);
template <bool kCount = kPredicateCountersDefault>
Sign power_test_sos(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                    const WeightedPoint& d, const WeightedPoint& e,
                    const std::array<PerturbationKey, 5>& keys);
template <bool kCount = kPredicateCountersDefault>
Sign power_test_sos(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                    const WeightedPoint& d, const std::array<PerturbationKey, 4>& keys);
template <bool kCount = kPredicateCountersDefault>
Sign power_test_sos(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                    const std::array<PerturbationKey, 3>& keys);
template <bool kCount = kPredicateCountersDefault>
Sign power_test_sos(const WeightedPoint& a, const WeightedPoint& b,
                    const std::array<PerturbationKey, 2>& keys);

// ---- alpha-complex predicates (exact, may return zero) -------------------------------------
template <bool kCount = kPredicateCountersDefault>
Sign orthosphere_weight_sign(const WeightedPoint& a, const WeightedPoint& b);
template <bool kCount = kPredicateCountersDefault>
Sign orthosphere_weight_sign(const WeightedPoint& a, const WeightedPoint& b,
                             const WeightedPoint& c);
template <bool kCount = kPredicateCountersDefault>
Sign orthosphere_weight_sign(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                             const WeightedPoint& d);

template <bool kCount = kPredicateCountersDefault>
Sign orthosphere_power_sign(const WeightedPoint& a, const WeightedPoint& b,
                            const WeightedPoint& q) {
  return -power_test<kCount>(a, b, q);
}
template <bool kCount = kPredicateCountersDefault>
Sign orthosphere_power_sign(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                            const WeightedPoint& q) {
  return -power_test<kCount>(a, b, c, q);
}

}  // namespace skinmesh::kernel
