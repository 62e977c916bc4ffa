// SPDX-License-Identifier: MIT
// The polynomials of the predicates, each written once as a template over its number type and
// instantiated four times: double (the filter and the plain baseline), ErrorTrack (the
// filter's error constant, at compile time), Expansion (exact floating-point expansions) and
// mpz_class (GMP); lifted_det4 also with DoubleDouble and DoubleDoubleTrack (the adaptive
// first step of its expansion stage and that step's error constant, see staged.hpp). Only +, - and * are used, and every intermediate is declared with type T so
// that GMP's expression templates are evaluated in the same order as the double code.
//
// Inputs are differences from a base point (argument 0 of the spec's point order):
//   d[i][k] = coordinate k of point i+1 minus that of the base point,
//   dw[i]   = weight of point i+1 minus the base weight,   w0 = the base weight.
// Each spec states its point order, its degree in length units (a weight counts 2), whether
// it reads weights, and whether the predicate's sign is minus the polynomial's sign.
#pragma once

#include <array>

#include "skinmesh/kernel/predicate_stats.hpp"

namespace skinmesh::kernel::detail {

template <class T, int K>
struct Differences {
  T d[static_cast<unsigned>(K)][3];
  T dw[static_cast<unsigned>(K)];
  T w0;
};

enum class WeightUse { kNone, kDifferences, kDifferencesAndBase };

template <class T>
constexpr T dot3(const T (&u)[3], const T (&v)[3]) {
  T r = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  return r;
}

template <class T>
struct Vec {
  T v[3];
};

template <class T>
constexpr Vec<T> cross3(const T (&u)[3], const T (&v)[3]) {
  Vec<T> r{
      {T(u[1] * v[2] - u[2] * v[1]), T(u[2] * v[0] - u[0] * v[2]), T(u[0] * v[1] - u[1] * v[0])}};
  return r;
}

// orient2d: points (a, b, c); P = det[b'-; c'-] on the axes (U, V).
template <int U, int V>
struct Orient2dSpec {
  static constexpr PredicateId kId = PredicateId::kOrient2d;
  static constexpr int kPoints = 3;
  static constexpr int kDegree = 2;
  static constexpr WeightUse kWeights = WeightUse::kNone;
  static constexpr bool kNegate = false;
  static constexpr bool kPerAxis = true;
  static constexpr std::array<int, 3> kAxisDegree = {U == 0 || V == 0, U == 1 || V == 1,
                                                     U == 2 || V == 2};
  template <class T>
  static constexpr T eval(const Differences<T, 2>& in) {
    T r = in.d[0][U] * in.d[1][V] - in.d[0][V] * in.d[1][U];
    return r;
  }
};

// orient3d: points (a, b, c, d); P = det[b'; c'; d'].
struct Orient3dSpec {
  static constexpr PredicateId kId = PredicateId::kOrient3d;
  static constexpr int kPoints = 4;
  static constexpr int kDegree = 3;
  static constexpr WeightUse kWeights = WeightUse::kNone;
  static constexpr bool kNegate = false;
  // One scale for all axes: cheaper than per-axis maxima, which matter only for very
  // anisotropic input (measured in bench_predicates).
  static constexpr bool kPerAxis = false;
  template <class T>
  static constexpr T eval(const Differences<T, 3>& in) {
    const auto& b = in.d[0];
    const auto& c = in.d[1];
    const auto& d = in.d[2];
    T m0 = c[1] * d[2] - c[2] * d[1];
    T m1 = c[2] * d[0] - c[0] * d[2];
    T m2 = c[0] * d[1] - c[1] * d[0];
    T r = b[0] * m0 + b[1] * m1 + b[2] * m2;
    return r;
  }
};

// det of the 4x4 matrix with rows (x_i, y_i, z_i, l_i), by cofactors of the lift column and
// 2x2 minors of the (x, y) columns shared between the four 3x3 minors.
template <class T>
constexpr T lifted_det4(const T (&p)[4][3], const T (&l)[4]) {
  T m01 = p[0][0] * p[1][1] - p[1][0] * p[0][1];
  T m02 = p[0][0] * p[2][1] - p[2][0] * p[0][1];
  T m03 = p[0][0] * p[3][1] - p[3][0] * p[0][1];
  T m12 = p[1][0] * p[2][1] - p[2][0] * p[1][1];
  T m13 = p[1][0] * p[3][1] - p[3][0] * p[1][1];
  T m23 = p[2][0] * p[3][1] - p[3][0] * p[2][1];
  // D(i,j,k) = det of rows i, j, k over (x, y, z) = z_i m_jk - z_j m_ik + z_k m_ij
  T d123 = p[1][2] * m23 - p[2][2] * m13 + p[3][2] * m12;
  T d023 = p[0][2] * m23 - p[2][2] * m03 + p[3][2] * m02;
  T d013 = p[0][2] * m13 - p[1][2] * m03 + p[3][2] * m01;
  T d012 = p[0][2] * m12 - p[1][2] * m02 + p[2][2] * m01;
  T r = (l[1] * d023 - l[0] * d123) + (l[3] * d012 - l[2] * d013);
  return r;
}

// insphere: points (e, a, b, c, d); P = det[(p - e, |p - e|^2)], predicate = -sign P.
// Lifted determinants expose their lift and their determinant separately so that the filter
// can bound the error by C * mx * my * mz * L, with L the largest lift (every term of the
// determinant is one lift times one coordinate of each axis), instead of by C * S^5.
struct InsphereSpec {
  static constexpr PredicateId kId = PredicateId::kInsphere;
  static constexpr int kPoints = 5;
  static constexpr int kDegree = 5;
  static constexpr WeightUse kWeights = WeightUse::kNone;
  static constexpr bool kNegate = true;
  static constexpr bool kPerAxis = false;
  static constexpr bool kLiftedDet = true;
  template <class T>
  static constexpr T lift(const T (&d)[3], const T&) {
    return dot3(d, d);
  }
  template <class T>
  static constexpr T eval(const Differences<T, 4>& in) {
    T l[4] = {lift(in.d[0], in.dw[0]), lift(in.d[1], in.dw[1]), lift(in.d[2], in.dw[2]),
              lift(in.d[3], in.dw[3])};
    return lifted_det4(in.d, l);
  }
};

// power_test, 5 points: (e, a, b, c, d); P = det[(p - e, |p - e|^2 - (w - w_e))], the lifted
// orient4d after translating e to the origin (the lift's linear part cancels against the
// coordinate columns); predicate = -sign P.
struct PowerTest5Spec {
  static constexpr PredicateId kId = PredicateId::kPowerTest5;
  static constexpr int kPoints = 5;
  static constexpr int kDegree = 5;
  static constexpr WeightUse kWeights = WeightUse::kDifferences;
  static constexpr bool kNegate = true;
  static constexpr bool kPerAxis = false;
  static constexpr bool kLiftedDet = true;
  template <class T>
  static constexpr T lift(const T (&d)[3], const T& dw) {
    T r = dot3(d, d) - dw;
    return r;
  }
  template <class T>
  static constexpr T eval(const Differences<T, 4>& in) {
    T l[4] = {lift(in.d[0], in.dw[0]), lift(in.d[1], in.dw[1]), lift(in.d[2], in.dw[2]),
              lift(in.d[3], in.dw[3])};
    return lifted_det4(in.d, l);
  }
};

// Smallest orthosphere of (a, b, c) against d: points (a, b, c, d). With beta_j = |j'|^2 - dw_j
// and n = b' x c' the centre is z = a + (beta_b (c' x n) + beta_c (n x b')) / (2|n|^2) and
// (pi(z, d) - w_z) |n|^2 = beta_d |n|^2 - beta_b (c' x n).d' - beta_c (n x b').d' = P.
// predicate = -sign P (positive: d closer than orthogonal).
struct PowerTest4Spec {
  static constexpr PredicateId kId = PredicateId::kPowerTest4;
  static constexpr int kPoints = 4;
  static constexpr int kDegree = 6;
  static constexpr WeightUse kWeights = WeightUse::kDifferences;
  static constexpr bool kNegate = true;
  static constexpr bool kPerAxis = false;
  template <class T>
  static constexpr T eval(const Differences<T, 3>& in) {
    const auto& b = in.d[0];
    const auto& c = in.d[1];
    const auto& d = in.d[2];
    T beta_b = dot3(b, b) - in.dw[0];
    T beta_c = dot3(c, c) - in.dw[1];
    T beta_d = dot3(d, d) - in.dw[2];
    Vec<T> n = cross3(b, c);
    Vec<T> cn = cross3(c, n.v);
    Vec<T> nb = cross3(n.v, b);
    T r = beta_d * dot3(n.v, n.v) - (beta_b * dot3(cn.v, d) + beta_c * dot3(nb.v, d));
    return r;
  }
};

// Smallest orthosphere of (a, b) against c: points (a, b, c).
// (pi(z, c) - w_z) |b'|^2 = beta_c |b'|^2 - beta_b (b'.c') = P; predicate = -sign P.
struct PowerTest3Spec {
  static constexpr PredicateId kId = PredicateId::kPowerTest3;
  static constexpr int kPoints = 3;
  static constexpr int kDegree = 4;
  static constexpr WeightUse kWeights = WeightUse::kDifferences;
  static constexpr bool kNegate = true;
  static constexpr bool kPerAxis = false;
  template <class T>
  static constexpr T eval(const Differences<T, 2>& in) {
    const auto& b = in.d[0];
    const auto& c = in.d[1];
    T beta_b = dot3(b, b) - in.dw[0];
    T beta_c = dot3(c, c) - in.dw[1];
    T r = beta_c * dot3(b, b) - beta_b * dot3(b, c);
    return r;
  }
};

// The orthosphere (z_a, -w_a) of a alone against b: points (a, b).
// pi(z_a, b) + w_a = |b'|^2 - (w_b - w_a) = P; predicate = -sign P.
struct PowerTest2Spec {
  static constexpr PredicateId kId = PredicateId::kPowerTest2;
  static constexpr int kPoints = 2;
  static constexpr int kDegree = 2;
  static constexpr WeightUse kWeights = WeightUse::kDifferences;
  static constexpr bool kNegate = true;
  static constexpr bool kPerAxis = false;
  template <class T>
  static constexpr T eval(const Differences<T, 1>& in) {
    T r = dot3(in.d[0], in.d[0]) - in.dw[0];
    return r;
  }
};

// Weight of the smallest orthosphere of (a, b): z - z_a = beta_b / (2|b'|^2) b', so
// 4 |b'|^2 w_z = beta_b^2 - 4 w_a |b'|^2 = P.
struct OrthoWeight2Spec {
  static constexpr PredicateId kId = PredicateId::kOrthoWeight2;
  static constexpr int kPoints = 2;
  static constexpr int kDegree = 4;
  static constexpr WeightUse kWeights = WeightUse::kDifferencesAndBase;
  static constexpr bool kNegate = false;
  static constexpr bool kPerAxis = false;
  template <class T>
  static constexpr T eval(const Differences<T, 1>& in) {
    const auto& b = in.d[0];
    T b2 = dot3(b, b);
    T beta_b = b2 - in.dw[0];
    T two_b2 = b2 + b2;
    T r = beta_b * beta_b - two_b2 * (in.w0 + in.w0);
    return r;
  }
};

// Weight of the smallest orthosphere of (a, b, c): with v = beta_b (c' x n) + beta_c (n x b'),
// z - z_a = v / (2|n|^2) and 4 |n|^4 w_z = |v|^2 - 4 w_a |n|^4 = P.
struct OrthoWeight3Spec {
  static constexpr PredicateId kId = PredicateId::kOrthoWeight3;
  static constexpr int kPoints = 3;
  static constexpr int kDegree = 10;
  static constexpr WeightUse kWeights = WeightUse::kDifferencesAndBase;
  static constexpr bool kNegate = false;
  static constexpr bool kPerAxis = false;
  template <class T>
  static constexpr T eval(const Differences<T, 2>& in) {
    const auto& b = in.d[0];
    const auto& c = in.d[1];
    T beta_b = dot3(b, b) - in.dw[0];
    T beta_c = dot3(c, c) - in.dw[1];
    Vec<T> n = cross3(b, c);
    Vec<T> cn = cross3(c, n.v);
    Vec<T> nb = cross3(n.v, b);
    T v[3] = {beta_b * cn.v[0] + beta_c * nb.v[0], beta_b * cn.v[1] + beta_c * nb.v[1],
              beta_b * cn.v[2] + beta_c * nb.v[2]};
    T n2 = dot3(n.v, n.v);
    T two_n2 = n2 + n2;
    T r = dot3(v, v) - two_n2 * two_n2 * in.w0;
    return r;
  }
};

// Weight of the orthosphere of (a, b, c, d): with D = det[b'; c'; d'] and
// v = beta_b (c' x d') + beta_c (d' x b') + beta_d (b' x c') (Cramer's rule),
// z - z_a = v / (2D) and 4 D^2 w_z = |v|^2 - 4 w_a D^2 = P.
struct OrthoWeight4Spec {
  static constexpr PredicateId kId = PredicateId::kOrthoWeight4;
  static constexpr int kPoints = 4;
  static constexpr int kDegree = 8;
  static constexpr WeightUse kWeights = WeightUse::kDifferencesAndBase;
  static constexpr bool kNegate = false;
  static constexpr bool kPerAxis = false;
  template <class T>
  static constexpr T eval(const Differences<T, 3>& in) {
    const auto& b = in.d[0];
    const auto& c = in.d[1];
    const auto& d = in.d[2];
    T beta_b = dot3(b, b) - in.dw[0];
    T beta_c = dot3(c, c) - in.dw[1];
    T beta_d = dot3(d, d) - in.dw[2];
    Vec<T> cd = cross3(c, d);
    Vec<T> db = cross3(d, b);
    Vec<T> bc = cross3(b, c);
    T det = dot3(b, cd.v);
    T v[3] = {beta_b * cd.v[0] + beta_c * db.v[0] + beta_d * bc.v[0],
              beta_b * cd.v[1] + beta_c * db.v[1] + beta_d * bc.v[1],
              beta_b * cd.v[2] + beta_c * db.v[2] + beta_d * bc.v[2]};
    T two_det = det + det;
    T r = dot3(v, v) - two_det * two_det * in.w0;
    return r;
  }
};

// The sign of the barycentric coordinate lambda_j, in the plane of j, k, l, of the projection
// of q onto that plane: points (q, j, k, l), differences J = j - q, K = k - q, L = l - q, and
// lambda_j |n|^2 = ((k - q) x (l - q)) . ((k - j) x (l - j)) = (K x L) . ((K - J) x (L - J)).
struct Lambda4Spec {
  static constexpr PredicateId kId = PredicateId::kLambda4;
  static constexpr int kPoints = 4;
  static constexpr int kDegree = 4;
  static constexpr WeightUse kWeights = WeightUse::kNone;
  static constexpr bool kNegate = false;
  static constexpr bool kPerAxis = false;
  template <class T>
  static constexpr T eval(const Differences<T, 3>& in) {
    const auto& j = in.d[0];
    const auto& k = in.d[1];
    const auto& l = in.d[2];
    T kj[3] = {k[0] - j[0], k[1] - j[1], k[2] - j[2]};
    T lj[3] = {l[0] - j[0], l[1] - j[1], l[2] - j[2]};
    Vec<T> kl = cross3(k, l);
    Vec<T> n = cross3(kj, lj);
    return dot3(kl.v, n.v);
  }
};

// sign((q - p) . (r - p)): points (p, q, r).
struct Dot3Spec {
  static constexpr PredicateId kId = PredicateId::kDot3;
  static constexpr int kPoints = 3;
  static constexpr int kDegree = 2;
  static constexpr WeightUse kWeights = WeightUse::kNone;
  static constexpr bool kNegate = false;
  static constexpr bool kPerAxis = false;
  template <class T>
  static constexpr T eval(const Differences<T, 2>& in) {
    return dot3(in.d[0], in.d[1]);
  }
};

}  // namespace skinmesh::kernel::detail
