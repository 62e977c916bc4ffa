// SPDX-License-Identifier: MIT
// Forward error analysis as a number type, evaluated at compile time to derive the constants of
// the semi-static filters from the very expressions the filters evaluate (style habit 6: each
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

// The constant C of a filter |P~ - P| <= C S^deg, from the tracked error of the polynomial.
// The bound itself is evaluated in double at compile time and at run time (C times a product
// of scales); the factor 1 + 2^-20 absorbs the rounding of those few operations, of the scale
// (a square root for weights) and the absolute underflow errors (each below 2^-1074, while the
// scale window of the filter keeps every term above 2^-953).
constexpr double filter_constant(ErrorTrack tracked) {
  return tracked.err * (1.0 + 1.0 / 1048576.0);
}

}  // namespace skinmesh::kernel::detail
