// SPDX-License-Identifier: MIT
// Double-double numbers: the unevaluated sum hi + lo of two doubles with |lo| <= u |hi|
// (u = 2^-53), about 106 bits of precision. Used by the expansion stage of the lifted
// determinants as an adaptive first step (Shewchuk's "adaptive precision": compute a more
// precise approximation and its error bound, and form the exact value only when the bound does
// not separate the approximation from zero). The inputs are exact (a coordinate difference is
// the TwoDiff pair, which is its exact value), so the only errors are the roundings of the
// operations below, each bounded relative to its operands' magnitudes; DoubleDoubleTrack
// (error_bound.hpp) carries those bounds through the polynomial at compile time.
//
// Each operation ends with a TwoSum, so results satisfy |lo| <= ulp(hi)/2 <= u |hi|. The error
// bounds assume no underflow and no overflow; the stage checks a scale window that makes the
// absolute underflow errors negligible against the bound (see Staged::double_double).
#pragma once

#include "detail/expansion.hpp"

namespace skinmesh::kernel::detail {

struct DoubleDouble {
  double hi = 0;
  double lo = 0;

  // a - b exactly (TwoDiff).
  static DoubleDouble difference(double a, double b) {
    DoubleDouble r;
    two_diff(a, b, r.hi, r.lo);
    return r;
  }

  // x + y. With s + e = xh + yh exactly (TwoSum), the result is s + fl(e + fl(xl + yl)): two
  // roundings, of at most u |xl + yl| and u |e + fl(xl + yl)|, where |xl|, |yl| <= u |x|, |y| and
  // |e| <= u |s|. Their sum is below 4 u^2 (|x| + |y|) (DoubleDoubleTrack's rule for +). This
  // bound is absolute: under cancellation the relative error can be large, which the tracked
  // bound allows for.
  friend DoubleDouble operator+(DoubleDouble x, DoubleDouble y) {
    double s, e;
    two_sum(x.hi, y.hi, s, e);
    const double t = x.lo + y.lo;
    const double v = e + t;
    DoubleDouble r;
    two_sum(s, v, r.hi, r.lo);
    return r;
  }
  friend DoubleDouble operator-(DoubleDouble x) { return {-x.hi, -x.lo}; }  // exact
  friend DoubleDouble operator-(DoubleDouble x, DoubleDouble y) { return x + (-y); }

  // x * y. With p + e = xh yh exactly (TwoProduct), the result is
  // p + fl(e + fl(fl(xh yl) + fl(xl yh))): the dropped xl yl (at most u^2 |x| |y|) and four
  // roundings, of at most u^2 |x||y|, u^2 |x||y|, 2 u^2 |x||y| and 3 u^2 |x||y| (each u times a
  // sum bounded by the magnitudes above); in all below 9 u^2 |x| |y| (DoubleDoubleTrack's rule
  // for *). With -ffp-contract=off no product is fused with the following sum, which the
  // analysis counts as two roundings.
  friend DoubleDouble operator*(DoubleDouble x, DoubleDouble y) {
    double p, e;
    two_product(x.hi, y.hi, p, e);
    const double t1 = x.hi * y.lo;
    const double t2 = x.lo * y.hi;
    const double t = t1 + t2;
    const double v = e + t;
    DoubleDouble r;
    two_sum(p, v, r.hi, r.lo);
    return r;
  }
};

}  // namespace skinmesh::kernel::detail
