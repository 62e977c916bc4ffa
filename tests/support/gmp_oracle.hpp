// SPDX-License-Identifier: MIT
// An independent exact reference for the kernel's predicates and orthospheres.
//
// Written from the definitions at the top of skinmesh/kernel/predicates.hpp, not from the
// kernel's code (no kernel/src header is used), and deliberately by a different route:
//
//   * every double converts exactly to an integer by one common power-of-two scaling of the
//     call's inputs: coordinates x -> x 2^-E, weights w -> w 2^-2E (the lift |p|^2 - w mixes
//     coordinates and weights, so the weights take the square of the coordinate scale). E is
//     the smallest exponent such that all scaled values are integers, so nothing rounds. The
//     scale is a positive factor of every polynomial below, so signs are unchanged;
//   * orient2d / orient3d / insphere / power_test(5 points) are signs of determinants of the
//     FULL, untranslated matrices with rows (1, x, y[, z][, lift]), evaluated by fraction-free
//     Bareiss elimination over mpz (predicates.hpp works from coordinate differences);
//   * the orthosphere-based tests (power_test with 4, 3, 2 points, orthosphere_power_sign,
//     orthosphere_weight_sign) solve the linear system of the smallest orthosphere,
//         z = z_a + sum_j t_j (z_j - z_a),   2 (z - z_a).(z_j - z_a) = |z_j - z_a|^2 - w_j + w_a,
//     by fraction-free Gauss-Jordan elimination over mpz (constructions.hpp documents closed
//     forms with cross products). With D the system's final pivot and u = D (z - z_a),
//     everything is then a polynomial in integers: D^2 w_X = |u|^2 - D^2 w_a and
//         D^2 (pi(z, q) - w_X) = |u - D (z_q - z_a)|^2 - D^2 w_q - D^2 w_X;
//   * the perturbed ("_sos") signs by brute force from the definition w_i(eps) = w_i +
//     eps^(N - key_i): every tested polynomial is affine in the weights, so its coefficient
//     for point i is exactly value(w_i + 1) - value(w_i); the perturbed sign is the sign of the
//     value, or if that is zero, of the coefficient of the largest key that is non-zero. No
//     cofactor or barycentric formula is used.
#pragma once

#include <gmpxx.h>

#include <array>
#include <optional>
#include <span>

#include "skinmesh/kernel/predicate_stats.hpp"
#include "skinmesh/kernel/predicates.hpp"
#include "skinmesh/kernel/types.hpp"

namespace skinmesh::test::oracle {

using kernel::Axis;
using kernel::PerturbationKey;

// ---- exact signs --------------------------------------------------------------------------
Sign orient2d(const Point3& a, const Point3& b, const Point3& c, Axis dropped);
Sign orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d);
Sign insphere(const Point3& a, const Point3& b, const Point3& c, const Point3& d, const Point3& e);
Sign power_test(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                const WeightedPoint& d, const WeightedPoint& e);
// The 4-, 3- and 2-point tests: -sign(pi(z_X, q) - w_X) for the smallest orthosphere of the
// first 3, 2, 1 spheres and the last one q; ZERO when that orthosphere does not exist.
Sign power_test(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                const WeightedPoint& d);
Sign power_test(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c);
Sign power_test(const WeightedPoint& a, const WeightedPoint& b);
// sign(pi(z_X, q) - w_X); ZERO when the orthosphere does not exist.
Sign orthosphere_power_sign(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& q);
Sign orthosphere_power_sign(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                            const WeightedPoint& q);
// sign(w_X); nullopt when the centres are affinely dependent (the kernel's precondition).
std::optional<Sign> orthosphere_weight_sign(const WeightedPoint& a, const WeightedPoint& b);
std::optional<Sign> orthosphere_weight_sign(const WeightedPoint& a, const WeightedPoint& b,
                                            const WeightedPoint& c);
std::optional<Sign> orthosphere_weight_sign(const WeightedPoint& a, const WeightedPoint& b,
                                            const WeightedPoint& c, const WeightedPoint& d);

// ---- perturbed signs (keys must be distinct) ------------------------------------------------
Sign insphere_sos(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                  const Point3& e, const std::array<PerturbationKey, 5>& keys);
Sign power_test_sos(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                    const WeightedPoint& d, const WeightedPoint& e,
                    const std::array<PerturbationKey, 5>& keys);
Sign power_test_sos(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                    const WeightedPoint& d, const std::array<PerturbationKey, 4>& keys);
Sign power_test_sos(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                    const std::array<PerturbationKey, 3>& keys);
Sign power_test_sos(const WeightedPoint& a, const WeightedPoint& b,
                    const std::array<PerturbationKey, 2>& keys);

// ---- by predicate id ------------------------------------------------------------------------
// The exact sign of predicate p on `points` (argument order of the public function; weights
// ignored by the unweighted predicates). nullopt for kLambda4 / kDot3 (internal helpers whose
// polynomial is not part of the contract), for a wrong number of points, and for
// orthosphere_weight_sign on affinely dependent centres.
std::optional<Sign> predicate_sign(kernel::PredicateId p, std::span<const WeightedPoint> points,
                                   Axis dropped = Axis::kZ);

// ---- exact smallest orthosphere, in the input's units --------------------------------------
struct RationalSphere {
  std::array<mpq_class, 3> centre;
  mpq_class weight;
};
// The smallest orthosphere of 1..4 spheres; nullopt when the centres are affinely dependent.
std::optional<RationalSphere> orthosphere(std::span<const WeightedPoint> spheres);

// The exact value of a double.
mpq_class to_rational(double x);

// Do the closed balls a and b (weights = squared radii, not negative) have a common point?
// Exact: ||p - q||^2 <= (r + s)^2 iff D = ||p - q||^2 - r^2 - s^2 <= 0 or D^2 <= 4 r^2 s^2,
// in rationals; a double comparison with a margin of 1e-6 (far above its rounding) settles
// the clear cases first.
bool closed_balls_meet(const WeightedPoint& a, const WeightedPoint& b);

}  // namespace skinmesh::test::oracle
