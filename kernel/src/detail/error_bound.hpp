// SPDX-License-Identifier: MIT
// Forward error analysis as a number type, evaluated at compile time to derive the constants of
// the semi-static filters from the very expressions the filters evaluate (docs/design.md §7: each
// polynomial is written once, in polynomials.hpp, and the filter's bound comes from it).
//
// An ErrorTrack value stands for a double computed by some sequence of operations from inputs
// whose magnitudes are at most 1 (in units of the input scale S, or of S^2 for weights). It
// carries two bounds:  mag >= |computed value|  and  err >= |computed value - exact value|.
// With u = 2^-53 (unit roundoff of round-to-nearest) and fl(x op y) = (x op y)(1 + d), |d| <= u:
//
//   x + y:  mag' = (mag_x + mag_y)(1 + u)
//           err' = err_x + err_y + u (mag_x + mag_y)
//   x * y:  mag' = mag_x mag_y (1 + u)
//           err' = mag_x err_y + mag_y err_x + err_x err_y + u mag_x mag_y
//
// (for the product, |x~y~ - xy| <= |x~||y~ - y| + |y||x~ - x| and |y| <= mag_y + err_y).
// Because every polynomial here is homogeneous, a bound derived for unit scales holds for
// scale S as  |computed - exact| <= err * S^degree.
#pragma once

namespace skinmesh::kernel::detail {

inline constexpr double kUnitRoundoff = 1.0 / 9007199254740992.0;  // 2^-53

struct ErrorTrack {
  double mag = 0;
  double err = 0;

  // A coordinate or weight difference computed with one rounding: |d~ - d| <= u |d| and
  // |d| <= |d~| / (1 - u), so err <= u (1 + 2u) in units of the scale.
  static constexpr ErrorTrack rounded_input() {
    return {1.0, kUnitRoundoff * (1.0 + 2.0 * kUnitRoundoff)};
  }
  // An input used as it is (no rounding).
  static constexpr ErrorTrack exact_input() { return {1.0, 0.0}; }

  friend constexpr ErrorTrack operator+(ErrorTrack x, ErrorTrack y) {
    const double m = x.mag + y.mag;
    return {m * (1 + kUnitRoundoff), x.err + y.err + kUnitRoundoff * m};
  }
  friend constexpr ErrorTrack operator-(ErrorTrack x, ErrorTrack y) { return x + y; }
  friend constexpr ErrorTrack operator-(ErrorTrack x) { return x; }
  friend constexpr ErrorTrack operator*(ErrorTrack x, ErrorTrack y) {
    const double m = x.mag * y.mag;
    return {m * (1 + kUnitRoundoff),
            x.mag * y.err + y.mag * x.err + x.err * y.err + kUnitRoundoff * m};
  }
};

// The same analysis for double-double arithmetic (double_double.hpp) on exact inputs, with
// the error of each operation bounded relative to the magnitudes of its operands (derivations
// at the operators):
//
//   x + y:  mag' = (mag_x + mag_y)(1 + 4u^2)
//           err' = err_x + err_y + 4u^2 (mag_x + mag_y)
//   x * y:  mag' = mag_x mag_y (1 + 9u^2)
//           err' = mag_x err_y + mag_y err_x + err_x err_y + 9u^2 mag_x mag_y
//
// (the factors 1 + c u^2 are below the resolution of the double arithmetic that evaluates these
// rules; like the rounding of the rules themselves, they are absorbed by filter_constant's
// margin). Homogeneous like ErrorTrack: a bound derived for unit scales holds for any scales.
struct DoubleDoubleTrack {
  double mag = 0;
  double err = 0;

  // An exact input (a TwoDiff pair) of magnitude at most its scale. The scales are computed in
  // double from the pairs' heads, so an input can exceed its scale by a few roundings; the
  // factor 1 + 2^-40 covers that for every input of the lifted determinants.
  static constexpr DoubleDoubleTrack exact_input() { return {1.0 + 1.0 / 1099511627776.0, 0.0}; }

  friend constexpr DoubleDoubleTrack operator+(DoubleDoubleTrack x, DoubleDoubleTrack y) {
    constexpr double kC = 4 * kUnitRoundoff * kUnitRoundoff;
    const double m = x.mag + y.mag;
    return {m * (1 + kC), x.err + y.err + kC * m};
  }
  friend constexpr DoubleDoubleTrack operator-(DoubleDoubleTrack x, DoubleDoubleTrack y) {
    return x + y;
  }
  friend constexpr DoubleDoubleTrack operator-(DoubleDoubleTrack x) { return x; }
  friend constexpr DoubleDoubleTrack operator*(DoubleDoubleTrack x, DoubleDoubleTrack y) {
    constexpr double kC = 9 * kUnitRoundoff * kUnitRoundoff;
    const double m = x.mag * y.mag;
    return {m * (1 + kC), x.mag * y.err + y.mag * x.err + x.err * y.err + kC * m};
  }
};

// The constant C of a filter |P~ - P| <= C S^deg, from the tracked error of the polynomial.
// The bound itself is evaluated in double at compile time and at run time (C times a product
// of scales); the factor 1 + 2^-20 absorbs the rounding of those few operations, of the scale
// (a square root for weights) and the absolute underflow errors (each below 2^-1074, while the
// scale window of the filter keeps every term above 2^-953).
constexpr double filter_constant(ErrorTrack tracked) {
  return tracked.err * (1.0 + 1.0 / 1048576.0);
}
// The same for a double-double evaluation (its absolute underflow errors, each below 2^-1074,
// are as negligible: the bound is about 2^-94 times a product of scales above 2^-900).
constexpr double filter_constant(DoubleDoubleTrack tracked) {
  return tracked.err * (1.0 + 1.0 / 1048576.0);
}

}  // namespace skinmesh::kernel::detail
