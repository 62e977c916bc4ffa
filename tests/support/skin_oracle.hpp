// SPDX-License-Identifier: MIT
// A definitional reference for the skin surface, written from the definition of the skin body
// and nothing else (no Delaunay triangulation, no mixed complex, no kernel predicates).
//
// Spheres b_i = (z_i, w_i), w_i the squared radius, and a shrink factor s in (0, 1). A convex
// combination lambda (lambda_i >= 0, sum lambda_i = 1) of the spheres is the sphere with centre
// p = sum lambda_i z_i and weight w_lambda = sum lambda_i w_i + ||p||^2 - sum lambda_i ||z_i||^2;
// shrinking it by sqrt(s) keeps the centre and multiplies the weight by s. The skin body is the
// union of all the shrunk combinations, so with
//     F(x) = min over the simplex of  ||x - sum lambda_i z_i||^2
//            - s * ( sum lambda_i w_i + ||sum lambda_i z_i||^2 - sum lambda_i ||z_i||^2 )
// (the smallest power distance of x from a shrunk combination) the body is {F <= 0} and the
// skin is {F = 0}. Since sum lambda_i ||z_i||^2 - ||p||^2 = sum lambda_i ||z_i - p||^2, the
// objective is translation invariant; for s < 1 it is a convex quadratic in lambda, strictly
// convex in p (its quadratic part is (1 - s) ||Z lambda||^2).
//
// Why enumeration is exact. Let lambda* be a minimiser and p* = Z lambda*. With p fixed at p*
// the objective is affine in lambda, so lambda* may be replaced by an optimal vertex of the
// polytope {lambda >= 0, sum lambda = 1, Z lambda = p*}; at a vertex the columns (z_i, 1) of the
// support are linearly independent, i.e. the support S is affinely independent (|S| <= 4), and
// the value is unchanged. That lambda lies in the relative interior of the face of the simplex
// spanned by S, so it is a stationary point of the objective restricted to the affine hull
// {sum_S lambda_i = 1}, where the objective is strictly convex (the Gram matrix of the edge
// vectors of S is positive definite) and the stationary point is unique. Hence: for every
// affinely independent S, solve for that stationary point, keep it when all its lambdas are
// >= -1e-13 (then clamped to >= 0 and renormalised, so every kept candidate is a feasible
// combination), and take the smallest value. Every kept candidate is >= F, and the minimiser's
// own S yields exactly it, so the minimum is F. The |S| = 1 candidates are always kept.
// Subsets whose centres are (numerically) affinely dependent are skipped: their Gram
// determinant is <= 1e-20 times the product of the squared edge lengths. The small systems
// are solved, and every candidate evaluated, in long double. Cost: O(n^4) subsets, each O(1);
// meant for n <= ~12 spheres.
//
// The mixed complex (DESIGN note): the support of the minimiser names the mixed cell mu_X
// holding x (for x inside the cell; on a cell boundary several supports tie), and on mu_X the
// function is F(x) = -s * Q_X(x), the cell's quadratic; e.g. for a vertex cell X = {i},
// F(x) = ||x - z_i||^2 - s w_i, Q_i(x) = w_i - ||x - z_i||^2 / s. The oracle never builds the
// complex, so it can check one.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "skinmesh/kernel/types.hpp"

namespace skinmesh::test {

struct SkinOracle {
  double value = 0;                    // F(x)
  std::vector<std::uint32_t> support;  // indices of spheres with lambda > 0 at the minimiser,
                                       // ascending
  std::vector<double> lambda;          // their lambdas, same order (they sum to 1)
};

// F(x) and its minimiser. Throws std::invalid_argument when `spheres` is empty, s is not in
// (0, 1), or an input is not finite.
SkinOracle skin_oracle(std::span<const WeightedPoint> spheres, double s, const Point3& x);

// skin_oracle(spheres, s, x).value.
double skin_oracle_value(std::span<const WeightedPoint> spheres, double s, const Point3& x);

}  // namespace skinmesh::test
