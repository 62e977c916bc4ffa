// SPDX-License-Identifier: MIT
// An exact reference for the birth values of the alpha complex, written from the definition of
// the power cell and nothing else (no orthosphere formula, no attachment rule, no kernel code).
//
// For spheres B and a simplex X of input indices, the power cell is
//     nu_X = { x : pi(x, b_i) equal for all i in X, pi(x, b_i) <= pi(x, b_k) for all k in B },
// pi(x, b) = |x - z|^2 - w. Every difference pi(x, b_i) - pi(x, b_k) = 2 x.(z_k - z_i) -
// (lift_k - lift_i), lift = |z|^2 - w, is affine in x, so nu_X is a polyhedron and
//     min over nu_X of pi(x, b_i)  =  min |x - z_i|^2 - w_i  over that polyhedron
// is a strictly convex quadratic program in three variables. It is solved by brute force: the
// unique minimiser x* is the orthogonal projection of z_i onto the affine hull of the face on
// which it lies (KKT: x* - z_i is a combination of the active normals), and that hull is cut out
// by the equalities and by a subset S of the active inequalities whose normals, together with a
// basis of the equality normals, are linearly independent (so |S| <= 3 - rank). Projecting z_i
// onto every such flat, keeping the projections that satisfy every constraint and taking the
// smallest objective therefore finds x* exactly: every kept candidate is feasible, and x* is one
// of them. All arithmetic is in GMP rationals; every double converts exactly.
//
// With alpha added to every weight the cells do not change (only differences of powers enter
// them) and the balls are {pi(x, b) <= alpha}, so X is in the alpha complex exactly when nu_X is
// non-empty and its minimum power is <= alpha: the minimum is X's birth. The cells are those of
// the unperturbed input: in degenerate position a simplex outside the (perturbed) triangulation
// can have a non-empty, lower-dimensional cell.
#pragma once

#include <gmpxx.h>

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "skinmesh/kernel/types.hpp"

namespace skinmesh::test::oracle {

struct PowerCellMin {
  bool empty = true;
  // When not empty: min over nu_X of pi(x, b_i), i in X, and the unique point attaining it.
  mpq_class min_power;
  std::array<mpq_class, 3> argmin;
};

// `simplex`: 1..4 distinct indices into `spheres` (any order). Throws std::invalid_argument on
// a malformed simplex or a non-finite input.
PowerCellMin power_cell_min(std::span<const WeightedPoint> spheres,
                            std::span<const std::uint32_t> simplex);

// The alpha at which the simplex enters the alpha complex (its minimum power); nullopt when
// its power cell is empty (it is then in no alpha complex).
std::optional<mpq_class> birth(std::span<const WeightedPoint> spheres,
                               std::span<const std::uint32_t> simplex);

// Whether nu_X meets the union of the closed balls (alpha = 0): the dual complex K_B.
bool meets_union(std::span<const WeightedPoint> spheres, std::span<const std::uint32_t> simplex);

// Whether X is in the alpha complex at `alpha`: nu_X meets the union of the closed balls
// {pi(x, b) <= alpha}.
bool in_alpha_complex(std::span<const WeightedPoint> spheres,
                      std::span<const std::uint32_t> simplex, const mpq_class& alpha);

}  // namespace skinmesh::test::oracle
