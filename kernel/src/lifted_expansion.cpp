// SPDX-License-Identifier: MIT
// The lifted 4x4 determinant in expansion arithmetic on stack arrays (see lifted_expansion.hpp).
//
// Worst-case lengths, from the component counts (a TwoProduct gives 2 components; SCALE-
// EXPANSION of n components by a double gives at most 2n; FAST-EXPANSION-SUM of n and m at
// most n + m; the product of n and m components at most 2nm; COMPRESS never lengthens):
//   2x2 minor   x_i y_j - x_j y_i                    2 + 2             =    4
//   3x3 minor   z_i m_jk - z_j m_ik + z_k m_ij       3 * (2 * 4)       =   24
//   lift        x^2 + y^2 + z^2 - dw                 3 * 2 + 2         =    8
//   term        l_i * D_i                            2 * 8 * 24        =  384
//   det         (l1 D023 - l0 D123) + (l3 D012 - l2 D013)   4 * 384    = 1536
// FixedExpansion's operations check each of these bounds at compile time.
//
// Every input of a FAST-EXPANSION-SUM here is nonadjacent, as Thm. 13 needs (expansion.hpp):
// a TwoProduct pair, a SCALE-EXPANSION of a nonadjacent expansion, or a compressed sum. The
// 3x3 minors and the lifts are compressed anyway: each component of a minor costs a TwoProduct
// per component of a lift in the products, and co-spherical input makes them short (about 3 and
// 2 components) once compressed.
#include "detail/lifted_expansion.hpp"

#include "detail/expansion.hpp"

namespace skinmesh::kernel::detail {
namespace {

constexpr int kMinor2 = 4;
constexpr int kMinor3 = 3 * 2 * kMinor2;
constexpr int kLift = 3 * 2 + 2;
constexpr int kTerm = 2 * kLift * kMinor3;
constexpr int kDet = 4 * kTerm;

using Minor2 = FixedExpansion<kMinor2>;
using Minor3 = FixedExpansion<kMinor3>;
using Lift = FixedExpansion<kLift>;
using Term = FixedExpansion<kTerm>;

// x_a y_b - x_b y_a: two exact products, the second of -x_b (negation is exact), and their
// sum, compressed (its scalings are summed in minor3).
void minor2(const double (&a)[3], const double (&b)[3], Minor2& m) {
  FixedExpansion<2> u, v;
  double hi, lo;
  two_product(a[0], b[1], hi, lo);
  assign_pair(hi, lo, u);
  two_product(-b[0], a[1], hi, lo);
  assign_pair(hi, lo, v);
  sum(u, v, m);
  m.compress();
}

// z_a m_bc - z_b m_ac + z_c m_ab, the cofactor expansion of a 3x3 minor along the z column,
// compressed (it is scaled by the components of a lift).
void minor3(double za, const Minor2& mbc, double zb, const Minor2& mac, double zc,
            const Minor2& mab, Minor3& d) {
  FixedExpansion<2 * kMinor2> s, t, u;
  scale(mbc, za, s);
  scale(mac, -zb, t);
  scale(mab, zc, u);
  FixedExpansion<4 * kMinor2> st;
  sum(s, t, st);
  st.compress();
  sum(st, u, d);
  d.compress();
}

// |p|^2 - dw, compressed: its components are the multipliers of a 3x3 minor.
void lift(const double (&p)[3], const double (&dw)[2], Lift& l) {
  FixedExpansion<2> x, y, z, w;
  double hi, lo;
  two_product(p[0], p[0], hi, lo);
  assign_pair(hi, lo, x);
  two_product(p[1], p[1], hi, lo);
  assign_pair(hi, lo, y);
  two_product(p[2], p[2], hi, lo);
  assign_pair(hi, lo, z);
  // -dw: TwoDiff's head and tail are nonadjacent, so {-tail, -head} is an expansion.
  assign_pair(-dw[1], -dw[0], w);
  FixedExpansion<4> xy;
  sum(x, y, xy);
  xy.compress();
  FixedExpansion<6> xyz;
  sum(xy, z, xyz);
  xyz.compress();
  sum(xyz, w, l);
  l.compress();
}

}  // namespace

int lifted_det4_sign(const double (&p)[4][3], const double (&dw)[4][2]) {
  // The 2x2 minors of the (x, y) columns, m_ij for rows i < j, shared by the 3x3 minors.
  Minor2 m01, m02, m03, m12, m13, m23;
  minor2(p[0], p[1], m01);
  minor2(p[0], p[2], m02);
  minor2(p[0], p[3], m03);
  minor2(p[1], p[2], m12);
  minor2(p[1], p[3], m13);
  minor2(p[2], p[3], m23);
  // D_ijk, the 3x3 minor of rows i, j, k over (x, y, z), as in lifted_det4.
  Minor3 d123, d023, d013, d012;
  minor3(p[1][2], m23, p[2][2], m13, p[3][2], m12, d123);
  minor3(p[0][2], m23, p[2][2], m03, p[3][2], m02, d023);
  minor3(p[0][2], m13, p[1][2], m03, p[3][2], m01, d013);
  minor3(p[0][2], m12, p[1][2], m02, p[2][2], m01, d012);
  // The lift column; l0 and l2 enter with a minus sign (cofactor signs of the lift column).
  Lift l0, l1, l2, l3;
  lift(p[0], dw[0], l0);
  lift(p[1], dw[1], l1);
  lift(p[2], dw[2], l2);
  lift(p[3], dw[3], l3);
  l0.negate();
  l2.negate();
  // (l1 D023 - l0 D123) + (l3 D012 - l2 D013), summed in lifted_det4's order; product()
  // returns compressed products, and the two halves are compressed before the last sum.
  FixedExpansion<2 * kTerm> left, right;
  {
    Term a, b;
    product(d023, l1, a);
    product(d123, l0, b);
    sum(a, b, left);
    left.compress();
    product(d012, l3, a);
    product(d013, l2, b);
    sum(a, b, right);
    right.compress();
  }
  FixedExpansion<kDet> det;
  sum(left, right, det);
  return det.sign();
}

}  // namespace skinmesh::kernel::detail
