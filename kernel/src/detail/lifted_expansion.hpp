// SPDX-License-Identifier: MIT
// The expansion stage of the lifted 4x4 determinant (insphere, 5-point power test) on fixed-size
// stack arrays, for the case where every coordinate difference is a double.
//
// Why a routine of its own: co-spherical input (points sampled exactly on sphere patches) is
// the one case in which a lifted determinant regularly leaves the filter. The double-double
// step of the expansion stage (Staged::double_double) decides it when it is co-spherical only
// up to rounding; what remains is exactly (or all but exactly) degenerate, and must be
// evaluated exactly. The generic Expansion class is slow for that (a 200-byte object per
// intermediate, copies, heap allocation for long products). Here every intermediate lives in
// an array whose size is bounded at compile time from the component counts, following the
// structure of lifted_det4 (polynomials.hpp): the six 2x2 minors of the (x, y) columns are
// shared by the four 3x3 minors, which are compressed and multiplied by the compressed lifts.
//
// Why single-double differences: for nearby points every coordinate difference is exact in
// double (Sterbenz's lemma: y/2 <= x <= 2y implies x - y is a double), the common case of the
// co-spherical calls; with one-component differences the worst-case lengths stay small (a 3x3
// minor has at most 24 components instead of 192). Other input takes the generic path.
#pragma once

namespace skinmesh::kernel::detail {

// The sign (-1, 0, 1) of lifted_det4(p, l), l_i = |p_i|^2 - (dw[i][0] + dw[i][1]), exactly.
// p[i][k] are coordinate differences (each exactly the difference of two input doubles), and
// dw[i] = {tail, head} the exact weight difference of point i (TwoDiff's result; zeros allowed;
// all zero for insphere). Exact when no intermediate can underflow or overflow, which the caller
// checks on the input exponents (Staged::expansion_is_exact; every product formed here is one of
// lifted_det4's, of degree at most 5 in the coordinates with a weight counting 2).
int lifted_det4_sign(const double (&p)[4][3], const double (&dw)[4][2]);

}  // namespace skinmesh::kernel::detail
