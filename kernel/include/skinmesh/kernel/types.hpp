// SPDX-License-Identifier: MIT
// Value types of the geometry kernel: points, vectors, weighted points (spheres) and signs.
//
// A weighted point b = (z, w) stands for the sphere with centre z and squared radius w
// (thesis §2.1.3); w may be negative (an imaginary sphere). The power distance of a point x
// from b is pi(x, b) = ||x - z||^2 - w. Everything here is plain double arithmetic; exact
// decisions are made by the predicates in predicates.hpp, never by these operators.
#pragma once

#include <cmath>

namespace skinmesh {

// Three-way result of a geometric predicate.
enum class Sign : signed char { kNegative = -1, kZero = 0, kPositive = 1 };

constexpr Sign operator-(Sign s) { return static_cast<Sign>(-static_cast<int>(s)); }
constexpr Sign operator*(Sign a, Sign b) {
  return static_cast<Sign>(static_cast<int>(a) * static_cast<int>(b));
}
constexpr int to_int(Sign s) { return static_cast<int>(s); }
template <class T>
constexpr Sign sign_of(const T& value) {
  return value > 0 ? Sign::kPositive : (value < 0 ? Sign::kNegative : Sign::kZero);
}

struct Vec3 {
  double x = 0, y = 0, z = 0;

  constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  friend constexpr Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend constexpr Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend constexpr Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
  friend constexpr Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
  friend constexpr Vec3 operator*(Vec3 a, double s) { return s * a; }
  friend constexpr Vec3 operator/(Vec3 a, double s) { return {a.x / s, a.y / s, a.z / s}; }
  friend constexpr bool operator==(Vec3, Vec3) = default;
};

constexpr double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
constexpr double squared_norm(Vec3 a) { return dot(a, a); }
inline double norm(Vec3 a) { return std::sqrt(squared_norm(a)); }

struct Point3 {
  double x = 0, y = 0, z = 0;

  constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  friend constexpr Vec3 operator-(Point3 a, Point3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend constexpr Point3 operator+(Point3 a, Vec3 v) { return {a.x + v.x, a.y + v.y, a.z + v.z}; }
  friend constexpr Point3 operator-(Point3 a, Vec3 v) { return {a.x - v.x, a.y - v.y, a.z - v.z}; }
  friend constexpr bool operator==(Point3, Point3) = default;
};

constexpr double squared_distance(Point3 a, Point3 b) { return squared_norm(a - b); }

// A sphere (z, w): centre z, weight w = r^2.
struct WeightedPoint {
  Point3 p;
  double w = 0;

  // The weight of a sphere of radius r is the double nearest to r*r; predicates then treat
  // that double as exact (they never round the weight again).
  static constexpr WeightedPoint from_radius(Point3 centre, double radius) {
    return {centre, radius * radius};
  }
  friend constexpr bool operator==(const WeightedPoint&, const WeightedPoint&) = default;
};

// Power distance pi(x, b) = ||x - z||^2 - w in double (a construction, not a predicate).
constexpr double power_distance(Point3 x, const WeightedPoint& b) {
  return squared_distance(x, b.p) - b.w;
}

}  // namespace skinmesh
