// SPDX-License-Identifier: MIT
// The staged evaluation shared by every predicate: semi-static filter -> expansions -> GMP.
// A spec (polynomials.hpp) supplies the polynomial and its metadata; this file turns raw double
// input into differences in each stage's arithmetic and decides when a stage may answer.
#pragma once

#include <gmpxx.h>

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdint>
#include <optional>

#include "detail/double_double.hpp"
#include "detail/error_bound.hpp"
#include "detail/expansion.hpp"
#include "detail/lifted_expansion.hpp"
#include "detail/polynomials.hpp"
#include "skinmesh/kernel/predicate_stats.hpp"
#include "skinmesh/kernel/types.hpp"

namespace skinmesh::kernel::detail {

// Points in the spec's order (index 0 is the base) and their weights (read only by weighted
// specs).
template <int N>
struct RawInput {
  const Point3* p[static_cast<unsigned>(N)];
  double w[static_cast<unsigned>(N)];
};

inline thread_local PredicateCounters t_counters;

template <bool kCount>
inline void count(PredicateId p, Stage s) {
  if constexpr (kCount)
    ++t_counters.calls[static_cast<std::size_t>(p)][static_cast<std::size_t>(s)];
}

constexpr double pow2(int k) {
  double r = 1;
  for (int i = 0; i < k; ++i) r *= 2;
  for (int i = 0; i > k; --i) r /= 2;
  return r;
}

template <int D>
constexpr double ipow(double x) {
  if constexpr (D == 0) {
    return 1;
  } else {
    return x * ipow<D - 1>(x);
  }
}

// Unbiased binary exponent of a normal double; INT_MIN for zero and subnormals, INT_MAX for
// infinities and NaN (both fail every range check below).
inline int exponent_of(double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  if (biased == 0) return INT_MIN;
  if (biased == 0x7ff) return INT_MAX;
  return biased - 1023;
}

template <class Spec>
concept LiftedDeterminant = requires {
  requires Spec::kLiftedDet;
};

template <class Spec>
struct Staged {
  static constexpr int N = Spec::kPoints;
  static constexpr int K = N - 1;
  static constexpr int D = Spec::kDegree;
  static constexpr bool kWeighted = Spec::kWeights != WeightUse::kNone;
  static constexpr bool kBaseWeight = Spec::kWeights == WeightUse::kDifferencesAndBase;

  static constexpr bool uses_axis(int k) {
    if constexpr (Spec::kPerAxis) {
      return Spec::kAxisDegree[static_cast<std::size_t>(k)] != 0;
    } else {
      return true;
    }
  }

  static constexpr Sign oriented(Sign s) { return Spec::kNegate ? -s : s; }

  static constexpr bool per_axis_degrees_ok() {
    if constexpr (Spec::kPerAxis) {
      for (const int deg : Spec::kAxisDegree) {
        if (deg > 1) return false;
      }
    }
    return true;
  }
  static_assert(per_axis_degrees_ok(), "per-axis filters assume degree at most 1 in each axis");

  template <class T>
  static constexpr Differences<T, K> unit_differences() {
    Differences<T, K> in{};
    for (int i = 0; i < K; ++i) {
      for (int k = 0; k < 3; ++k) in.d[i][k] = ErrorTrack::rounded_input();
      in.dw[i] = ErrorTrack::rounded_input();
    }
    in.w0 = ErrorTrack::exact_input();
    return in;
  }

  // The filter's constant: |P~ - P| <= kFilterConstant * (product of scales)^degree. For a
  // lifted determinant the scales are mx, my, mz and the lift scale L >= |d_k|^2 + |dw| of
  // every point: the lift is tracked in units of L (where |d_k| <= sqrt(L), |dw| <= L), then
  // enters the determinant as an input of that magnitude and error.
  static constexpr ErrorTrack tracked_polynomial() {
    const Differences<ErrorTrack, K> unit = unit_differences<ErrorTrack>();
    if constexpr (LiftedDeterminant<Spec>) {
      ErrorTrack l[4];
      for (int i = 0; i < 4; ++i) l[i] = Spec::lift(unit.d[i], unit.dw[i]);
      return lifted_det4(unit.d, l);
    } else {
      return Spec::template eval<ErrorTrack>(unit);
    }
  }
  static constexpr double kFilterConstant = filter_constant(tracked_polynomial());
  // The same bound for the double-double evaluation of a lifted determinant from exact
  // differences (double_double below): C * mx * my * mz * L with a C of about 2^-94.
  static constexpr double tracked_double_double() {
    if constexpr (LiftedDeterminant<Spec>) {
      Differences<DoubleDoubleTrack, K> unit{};
      for (int i = 0; i < K; ++i) {
        for (int k = 0; k < 3; ++k) unit.d[i][k] = DoubleDoubleTrack::exact_input();
        unit.dw[i] = DoubleDoubleTrack::exact_input();
      }
      DoubleDoubleTrack l[4];
      for (int i = 0; i < 4; ++i) l[i] = Spec::lift(unit.d[i], unit.dw[i]);
      return filter_constant(lifted_det4(unit.d, l));
    } else {
      return 0;
    }
  }
  static constexpr double kDoubleDoubleConstant = tracked_double_double();
  // Every scale must lie in [2^-k, 2^k] with k = 900 / D, so that each product of degree <= D
  // stays within [2^-900, 2^900]: no overflow, and underflow errors negligible against the
  // bound (error_bound.hpp).
  static constexpr double kScaleLow = pow2(-(900 / D));
  static constexpr double kScaleHigh = pow2(900 / D);

  static Differences<double, K> double_differences(const RawInput<N>& in) {
    Differences<double, K> r{};
    for (int i = 0; i < K; ++i) {
      for (int k = 0; k < 3; ++k) {
        if (uses_axis(k)) r.d[i][k] = (*in.p[i + 1])[k] - (*in.p[0])[k];
      }
      if constexpr (kWeighted) r.dw[i] = in.w[i + 1] - in.w[0];
    }
    if constexpr (kBaseWeight) r.w0 = in.w[0];
    return r;
  }

  // Stage 1: the polynomial in double with its semi-static error bound. The scale window is
  // tested together with the bound (one branch on the common path).
  static std::optional<Sign> filter(const RawInput<N>& in) {
    const Differences<double, K> d = double_differences(in);
    double value, bound, low, high;
    bool in_window = true;
    if constexpr (LiftedDeterminant<Spec>) {
      double l[4], scale_l = 0;
      for (int i = 0; i < 4; ++i) {
        l[i] = Spec::lift(d.d[i], d.dw[i]);
        // |d|^2 + |dw|: the same squares the lift just summed, so the compiler shares them.
        scale_l = std::max(scale_l, dot3(d.d[i], d.d[i]) + std::fabs(d.dw[i]));
      }
      value = lifted_det4(d.d, l);
      bound = kFilterConstant * scale_l;
      low = kScaleHigh;
      high = 0;
      for (int k = 0; k < 3; ++k) {
        double m = std::fabs(d.d[0][k]);
        for (int i = 1; i < K; ++i) m = std::max(m, std::fabs(d.d[i][k]));
        bound *= m;
        low = std::min(low, m);
        high = std::max(high, m);
      }
      // The lift scale is a squared length: it must lie in the squared window.
      in_window = (scale_l >= kScaleLow * kScaleLow) & (scale_l <= kScaleHigh * kScaleHigh);
    } else if constexpr (Spec::kPerAxis) {
      value = Spec::eval(d);
      bound = kFilterConstant;
      low = kScaleHigh;
      high = 0;
      for (int k = 0; k < 3; ++k) {
        if (!uses_axis(k)) continue;
        double m = std::fabs(d.d[0][k]);
        for (int i = 1; i < K; ++i) m = std::max(m, std::fabs(d.d[i][k]));
        bound *= m;
        low = std::min(low, m);
        high = std::max(high, m);
      }
    } else {
      value = Spec::eval(d);
      double m = 0;
      for (int i = 0; i < K; ++i) {
        for (int k = 0; k < 3; ++k) m = std::max(m, std::fabs(d.d[i][k]));
      }
      if constexpr (kWeighted) {
        double mw = 0;
        for (int i = 0; i < K; ++i) mw = std::max(mw, std::fabs(d.dw[i]));
        if constexpr (kBaseWeight) mw = std::max(mw, std::fabs(d.w0));
        m = std::max(m, std::sqrt(mw));
      }
      bound = kFilterConstant * ipow<D>(m);
      low = high = m;
    }
    // NaN anywhere fails these comparisons, so it never passes the filter.
    if ((std::fabs(value) > bound) & (low >= kScaleLow) & (high <= kScaleHigh) & in_window) {
      return oriented(value > 0 ? Sign::kPositive : Sign::kNegative);
    }
    return std::nullopt;
  }

  // Whether expansion arithmetic is exact for this input. Every component of every expansion
  // is an integer multiple of U^j for the input unit U (the least ulp among the inputs, with a
  // weight's ulp counted as a squared length) and a partial degree j <= D, so all product
  // errors are representable when U^D >= 2^-1074; and no value exceeds 2^900 * (number of
  // terms) when (2 * largest input)^D <= 2^900.
  static bool expansion_is_exact(const RawInput<N>& in) {
    int lo = INT_MAX, hi = INT_MIN;
    bool any = false;
    for (int i = 0; i < N; ++i) {
      for (int k = 0; k < 3; ++k) {
        if (!uses_axis(k)) continue;
        const double x = (*in.p[i])[k];
        if (x == 0) continue;
        const int e = exponent_of(x);
        lo = std::min(lo, e);
        hi = std::max(hi, e);
        any = true;
      }
    }
    if (any && (lo == INT_MIN || hi == INT_MAX || D * (lo - 52) < -1074 || D * (hi + 2) > 900))
      return false;
    if constexpr (kWeighted) {
      int wlo = INT_MAX, whi = INT_MIN;
      bool wany = false;
      for (int i = 0; i < N; ++i) {
        if (in.w[i] == 0) continue;
        const int e = exponent_of(in.w[i]);
        wlo = std::min(wlo, e);
        whi = std::max(whi, e);
        wany = true;
      }
      if (wany && (wlo == INT_MIN || whi == INT_MAX || D * (wlo - 52) < -2 * 1074 ||
                   D * (whi + 2) > 2 * 900))
        return false;
    }
    return true;
  }

  // Stage 2: exact expansions from exact differences. A lifted determinant first tries the
  // certified double-double evaluation (double_double), which decides input that is degenerate
  // only up to rounding; then, when every coordinate difference is a double, the stack-array
  // routine of lifted_expansion.hpp. Every other input takes the generic Expansion class.
  static std::optional<Sign> expansion(const RawInput<N>& in) {
    if (!expansion_is_exact(in)) return std::nullopt;
    if constexpr (LiftedDeterminant<Spec>) {
      if (const std::optional<Sign> s = double_double(in)) return s;
      if (const std::optional<Sign> s = lifted_expansion(in)) return s;
    }
    Differences<Expansion, K> d;
    for (int i = 0; i < K; ++i) {
      for (int k = 0; k < 3; ++k) {
        if (uses_axis(k)) d.d[i][k] = Expansion::difference((*in.p[i + 1])[k], (*in.p[0])[k]);
      }
      if constexpr (kWeighted) d.dw[i] = Expansion::difference(in.w[i + 1], in.w[0]);
    }
    if constexpr (kBaseWeight) d.w0 = Expansion(in.w[0]);
    const int s = Spec::eval(d).sign();
    return oriented(s > 0 ? Sign::kPositive : (s < 0 ? Sign::kNegative : Sign::kZero));
  }

  // lifted_det4_sign forms the lift |d|^2 - dw itself (dw = 0 for unweighted specs): the
  // spec's own lift must be that polynomial.
  static constexpr bool lift_is_norm_minus_weight() {
    if constexpr (LiftedDeterminant<Spec>) {
      const double d[3] = {1, 2, 3};
      return Spec::lift(d, 5.0) == (kWeighted ? 9.0 : 14.0);
    } else {
      return true;
    }
  }
  static_assert(lift_is_norm_minus_weight(), "lifted_det4_sign assumes the lift |d|^2 - dw");

  // The adaptive first step of the expansion stage for a lifted determinant: lifted_det4 in
  // double-double arithmetic from the exact differences (TwoDiff pairs), certified when its
  // value exceeds kDoubleDoubleConstant * mx * my * mz * L (the filter's scales, from the pairs'
  // heads; the same window keeps every term far from underflow and overflow). Input that is
  // co-spherical (co-orthogonal) only up to the rounding of its coordinates has a determinant
  // of about 2^-50 of that scale product against a bound of about 2^-94, so this decides it;
  // exactly degenerate input (value zero) goes on to the exact expansions. nullopt when the
  // bound does not separate the value from zero or the scales are outside the window.
  static std::optional<Sign> double_double(const RawInput<N>& in) {
    static_assert(LiftedDeterminant<Spec>);
    Differences<DoubleDouble, K> d;
    for (int i = 0; i < K; ++i) {
      for (int k = 0; k < 3; ++k)
        d.d[i][k] = DoubleDouble::difference((*in.p[i + 1])[k], (*in.p[0])[k]);
      if constexpr (kWeighted) d.dw[i] = DoubleDouble::difference(in.w[i + 1], in.w[0]);
    }
    double scale_l = 0;
    for (int i = 0; i < K; ++i) {
      const double h[3] = {d.d[i][0].hi, d.d[i][1].hi, d.d[i][2].hi};
      scale_l = std::max(scale_l, dot3(h, h) + std::fabs(d.dw[i].hi));
    }
    double bound = kDoubleDoubleConstant * scale_l;
    double low = kScaleHigh, high = 0;
    for (int k = 0; k < 3; ++k) {
      double m = std::fabs(d.d[0][k].hi);
      for (int i = 1; i < K; ++i) m = std::max(m, std::fabs(d.d[i][k].hi));
      bound *= m;
      low = std::min(low, m);
      high = std::max(high, m);
    }
    const bool in_window = (low >= kScaleLow) & (high <= kScaleHigh) &
                           (scale_l >= kScaleLow * kScaleLow) &
                           (scale_l <= kScaleHigh * kScaleHigh);
    if (!in_window) return std::nullopt;
    DoubleDouble l[4];
    for (int i = 0; i < 4; ++i) l[i] = Spec::lift(d.d[i], d.dw[i]);
    // |lo| <= u |hi|: hi carries the sign, and the margin of kDoubleDoubleConstant covers lo.
    const double value = lifted_det4(d.d, l).hi;
    if (std::fabs(value) > bound) return oriented(value > 0 ? Sign::kPositive : Sign::kNegative);
    return std::nullopt;
  }

  // The lifted determinant on stack arrays when every coordinate difference is exact in double
  // (the TwoDiff tails are zero: Sterbenz's lemma for nearby points); nullopt otherwise. Weight
  // differences may have two components. The caller has checked expansion_is_exact.
  static std::optional<Sign> lifted_expansion(const RawInput<N>& in) {
    static_assert(LiftedDeterminant<Spec> && K == 4, "a lifted 4x4 determinant");
    double p[4][3];
    double dw[4][2] = {};
    bool inexact = false;
    for (int i = 0; i < 4; ++i) {
      for (int k = 0; k < 3; ++k) {
        double tail;
        two_diff((*in.p[i + 1])[k], (*in.p[0])[k], p[i][k], tail);
        inexact |= tail != 0;
      }
    }
    if (inexact) return std::nullopt;
    if constexpr (kWeighted) {
      for (int i = 0; i < 4; ++i) two_diff(in.w[i + 1], in.w[0], dw[i][1], dw[i][0]);
    }
    const int s = lifted_det4_sign(p, dw);
    return oriented(s > 0 ? Sign::kPositive : (s < 0 ? Sign::kNegative : Sign::kZero));
  }

  // Stage 3: GMP integers. x = m 2^e with m 2^53 an integer, so x 2^k is an integer for
  // every k >= 53 - e; coordinates are scaled by 2^k and weights by 2^(2k) (a weight is a
  // squared length), which multiplies the homogeneous polynomial by 2^(kD) > 0.
  static Sign exact(const RawInput<N>& in) {
    if (!all_finite(in)) return Sign::kZero;  // documented: no sign for NaN or infinity
    int need = INT_MIN;                       // the least k making every scaled input an integer
    for (int i = 0; i < N; ++i) {
      for (int k = 0; k < 3; ++k) {
        const double x = (*in.p[i])[k];
        if (uses_axis(k) && x != 0) need = std::max(need, 53 - frexp_exponent(x));
      }
      if constexpr (kWeighted) {
        if (in.w[i] != 0) need = std::max(need, (53 - frexp_exponent(in.w[i]) + 1) / 2);
      }
    }
    const int shift = need == INT_MIN ? 0 : need;
    Differences<mpz_class, K> d;
    for (int i = 0; i < K; ++i) {
      for (int k = 0; k < 3; ++k) {
        if (uses_axis(k)) {
          d.d[i][k] = scaled((*in.p[i + 1])[k], shift) - scaled((*in.p[0])[k], shift);
        }
      }
      if constexpr (kWeighted)
        d.dw[i] = scaled(in.w[i + 1], 2 * shift) - scaled(in.w[0], 2 * shift);
    }
    if constexpr (kBaseWeight) d.w0 = scaled(in.w[0], 2 * shift);
    const int s = sgn(Spec::eval(d));
    return oriented(s > 0 ? Sign::kPositive : (s < 0 ? Sign::kNegative : Sign::kZero));
  }

  template <bool kCount>
  static Sign sign(const RawInput<N>& in, Stage* decided = nullptr) {
    Stage stage = Stage::kFilter;
    std::optional<Sign> s = filter(in);
    if (!s) {
      stage = Stage::kExpansion;
      s = expansion(in);
    }
    if (!s) {
      stage = Stage::kExact;
      s = exact(in);
    }
    if (decided) {
      *decided = stage;
    } else {
      count<kCount>(Spec::kId, stage);
    }
    return *s;
  }

  // The plain double evaluation (benchmark baseline).
  static Sign plain(const RawInput<N>& in) {
    return oriented(sign_of(Spec::eval(double_differences(in))));
  }

 private:
  static bool all_finite(const RawInput<N>& in) {
    for (int i = 0; i < N; ++i) {
      for (int k = 0; k < 3; ++k) {
        if (uses_axis(k) && !std::isfinite((*in.p[i])[k])) return false;
      }
      if (kWeighted && !std::isfinite(in.w[i])) return false;
    }
    return true;
  }
  // frexp's exponent: x = m 2^e with 0.5 <= |m| < 1 (also for subnormals).
  static int frexp_exponent(double x) {
    int e;
    (void)std::frexp(x, &e);
    return e;
  }
  // x * 2^shift as an integer (exact; the caller guarantees integrality).
  static mpz_class scaled(double x, int shift) {
    int e;
    const double m = std::frexp(x, &e);
    mpz_class r(std::ldexp(m, 53));  // |m 2^53| < 2^53: an exact integer in double
    // shift >= 53 - e by the choice in exact(), so the scaled value is m 2^53 times 2^s, s >= 0.
    const int s = e - 53 + shift;
    mpz_mul_2exp(r.get_mpz_t(), r.get_mpz_t(), static_cast<mp_bitcnt_t>(s));
    return r;
  }
};

}  // namespace skinmesh::kernel::detail
