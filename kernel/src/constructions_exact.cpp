// SPDX-License-Identifier: MIT
// Exact smallest orthospheres over the rationals, and correctly rounded conversion to double.
#include "skinmesh/kernel/constructions_exact.hpp"

#include <mpfr.h>

namespace skinmesh::kernel {
namespace {

struct QVec {
  mpq_class x, y, z;
};

QVec diff(const Point3& a, const Point3& b) {
  return {mpq_class(a.x) - b.x, mpq_class(a.y) - b.y, mpq_class(a.z) - b.z};
}
mpq_class qdot(const QVec& a, const QVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
QVec qcross(const QVec& a, const QVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
QVec scaled(const mpq_class& s, const QVec& v) { return {s * v.x, s * v.y, s * v.z}; }
QVec plus(const QVec& a, const QVec& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }

mpq_class beta(const WeightedPoint& a, const WeightedPoint& j) {
  const QVec d = diff(j.p, a.p);
  return qdot(d, d) - j.w + a.w;
}

ExactOrthosphere from_offset(const WeightedPoint& a, const QVec& v) {
  ExactOrthosphere s;
  s.centre = {v.x + a.p.x, v.y + a.p.y, v.z + a.p.z};
  s.weight = qdot(v, v) - a.w;
  return s;
}

}  // namespace

std::optional<ExactOrthosphere> orthosphere_exact(const WeightedPoint& a, const WeightedPoint& b) {
  const QVec bb = diff(b.p, a.p);
  const mpq_class den = 2 * qdot(bb, bb);
  if (den == 0) return std::nullopt;
  return from_offset(a, scaled(beta(a, b) / den, bb));
}

std::optional<ExactOrthosphere> orthosphere_exact(const WeightedPoint& a, const WeightedPoint& b,
                                                  const WeightedPoint& c) {
  const QVec bb = diff(b.p, a.p), cc = diff(c.p, a.p);
  const QVec n = qcross(bb, cc);
  const mpq_class den = 2 * qdot(n, n);
  if (den == 0) return std::nullopt;
  const QVec v = plus(scaled(beta(a, b), qcross(cc, n)), scaled(beta(a, c), qcross(n, bb)));
  return from_offset(a, scaled(1 / den, v));
}

std::optional<ExactOrthosphere> orthosphere_exact(const WeightedPoint& a, const WeightedPoint& b,
                                                  const WeightedPoint& c, const WeightedPoint& d) {
  const QVec bb = diff(b.p, a.p), cc = diff(c.p, a.p), dd = diff(d.p, a.p);
  const QVec cd = qcross(cc, dd), db = qcross(dd, bb), bc = qcross(bb, cc);
  const mpq_class den = 2 * qdot(bb, cd);
  if (den == 0) return std::nullopt;
  const QVec v = plus(plus(scaled(beta(a, b), cd), scaled(beta(a, c), db)), scaled(beta(a, d), bc));
  return from_offset(a, scaled(1 / den, v));
}

// Round to nearest, ties to even, including the subnormal range: MPFR rounds to the number of
// bits the double format has at the value's binade (53 for normal numbers, fewer below
// 2^-1022), after which the conversion to double is exact.
double round_to_double(const mpq_class& q) {
  if (q == 0) return 0.0;
  mpfr_t t;
  mpfr_init2(t, 64);
  mpfr_set_q(t, q.get_mpq_t(), MPFR_RNDZ);                  // truncation keeps the binade of q
  const long top = static_cast<long>(mpfr_get_exp(t)) - 1;  // 2^top <= |q| < 2^(top+1)
  double result;
  if (top >= -1022) {
    mpfr_set_prec(t, 53);
    mpfr_set_q(t, q.get_mpq_t(), MPFR_RNDN);
    result = mpfr_get_d(t, MPFR_RNDN);  // exact, or infinity on overflow
  } else if (top >= -1074) {
    mpfr_set_prec(t, static_cast<mpfr_prec_t>(top + 1075));  // bits from 2^top to 2^-1074
    mpfr_set_q(t, q.get_mpq_t(), MPFR_RNDN);
    result = mpfr_get_d(t, MPFR_RNDN);
  } else if (top == -1075) {
    // Between 2^-1075 (half the least subnormal) and 2^-1074: the tie goes to even, i.e. zero.
    const mpq_class half_tiny = mpq_class(1) / (mpz_class(1) << 1075);
    const bool tie = abs(q) == half_tiny;
    result = tie ? 0.0 : 0x1p-1074;
    if (q < 0) result = -result;
  } else {
    result = q < 0 ? -0.0 : 0.0;
  }
  mpfr_clear(t);
  return result;
}

Point3 round_to_double(const ExactPoint3& p) {
  return {round_to_double(p.x), round_to_double(p.y), round_to_double(p.z)};
}

Orthosphere round_to_double(const ExactOrthosphere& s) {
  return {round_to_double(s.centre), round_to_double(s.weight)};
}

}  // namespace skinmesh::kernel
