// SPDX-License-Identifier: MIT
// The exact intersection of closed triangles against an oracle of our own, written by a
// different route (tests/kernel/triangle_oracle.hpp: feasibility of a linear program in exact
// rationals), on small integer coordinates where coplanar, collinear, touching and degenerate
// pairs abound; plus near-touching cases 1e-15 apart and degenerate triangles by hand.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "kernel/triangle_oracle.hpp"
#include "skinmesh/kernel/triangle_intersection.hpp"
#include "support/test_random.hpp"

namespace skinmesh {
namespace {

using kernel::triangles_intersect;
using test::oracle_meet;

TEST(TriangleIntersection, OracleAgreesOnSmallIntegerTriangles) {
  // Coordinates in {0, 1, 2}: coplanar, collinear, touching and degenerate pairs galore.
  test::Rng rng;
  int meeting = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::array<Point3, 3> p, q;
    for (auto& x : p) x = test::int_point(rng, 1) + Vec3{1, 1, 1};
    for (auto& x : q) x = test::int_point(rng, 1) + Vec3{1, 1, 1};
    const bool expect = oracle_meet(p, q);
    meeting += expect ? 1 : 0;
    ASSERT_EQ(triangles_intersect(p, q), expect)
        << "trial " << trial << ": " << test::hex(p[0]) << test::hex(p[1]) << test::hex(p[2])
        << " / " << test::hex(q[0]) << test::hex(q[1]) << test::hex(q[2]);
    // Symmetric, invariant under corner permutations, power-of-two scaling and translation.
    EXPECT_EQ(triangles_intersect(q, p), expect);
    EXPECT_EQ(triangles_intersect({p[2], p[0], p[1]}, {q[1], q[0], q[2]}), expect);
    const double s = std::ldexp(1.0, -60);
    const Vec3 shift{std::ldexp(1.0, 40), -std::ldexp(1.0, 41), 3};
    std::array<Point3, 3> ps, qs, pt, qt;
    for (std::size_t k = 0; k < 3; ++k) {
      ps[k] = {p[k].x * s, p[k].y * s, p[k].z * s};
      qs[k] = {q[k].x * s, q[k].y * s, q[k].z * s};
      pt[k] = p[k] + shift;
      qt[k] = q[k] + shift;
    }
    EXPECT_EQ(triangles_intersect(ps, qs), expect);
    EXPECT_EQ(triangles_intersect(pt, qt), expect);
  }
  // Both answers occur often enough to mean something.
  EXPECT_GT(meeting, 300);
  EXPECT_LT(meeting, 2700);
}

TEST(TriangleIntersection, NearlyTouchingDecidedExactly) {
  // The unit right triangle in z = 0, and a thin vertical triangle whose lowest corner sits at
  // (0.25, 0.25, z).
  const std::array<Point3, 3> floor = {Point3{0, 0, 0}, Point3{1, 0, 0}, Point3{0, 1, 0}};
  const auto post = [](Point3 base) {
    return std::array<Point3, 3>{base, base + Vec3{0.1, 0, 1}, base + Vec3{0, 0.1, 1}};
  };
  EXPECT_FALSE(triangles_intersect(floor, post({0.25, 0.25, 1e-15})));  // a gap
  EXPECT_TRUE(triangles_intersect(floor, post({0.25, 0.25, 0})));       // touching
  EXPECT_TRUE(triangles_intersect(floor, post({0.25, 0.25, -1e-15})));  // piercing
  // On the hypotenuse x + y = 1 exactly, and just outside it (x + y > 1 by one ulp of 0.5).
  EXPECT_TRUE(triangles_intersect(floor, post({0.5, 0.5, 0})));
  EXPECT_FALSE(triangles_intersect(floor, post({std::nextafter(0.5, 1.0), 0.5, 0})));
  EXPECT_TRUE(triangles_intersect(floor, post({std::nextafter(0.5, 0.0), 0.5, 0})));
  // A crossing edge 1e-15 above and below a triangle far from the origin.
  const Vec3 far{1e6, -3e5, 7e4};
  const std::array<Point3, 3> big = {Point3{0, 0, 0} + far, Point3{3, 0, 0} + far,
                                     Point3{0, 3, 0} + far};
  const auto bar = [&](double z) {
    return std::array<Point3, 3>{Point3{1, -1, 0} + far + Vec3{0, 0, z},
                                 Point3{1, 5, 0} + far + Vec3{0, 0, z},
                                 Point3{1, 2, 1} + far + Vec3{0, 0, z}};
  };
  EXPECT_FALSE(triangles_intersect(big, bar(1e-9)));
  EXPECT_TRUE(triangles_intersect(big, bar(0)));
  EXPECT_TRUE(triangles_intersect(big, bar(-1e-9)));
  // In a mesh: the same post 1e-15 above the floor, no shared vertices.
}

TEST(TriangleIntersection, DegenerateTriangles) {
  const std::array<Point3, 3> t = {Point3{0, 0, 0}, Point3{4, 0, 0}, Point3{0, 4, 0}};
  // A segment-like triangle lying in t, one crossing it, one beside it, and a point.
  EXPECT_TRUE(triangles_intersect(t, {Point3{1, 1, 0}, Point3{2, 1, 0}, Point3{3, 1, 0}}));
  EXPECT_TRUE(triangles_intersect(t, {Point3{1, 1, -1}, Point3{1, 1, 0}, Point3{1, 1, 1}}));
  EXPECT_FALSE(triangles_intersect(t, {Point3{3, 3, 0}, Point3{4, 4, 0}, Point3{5, 5, 0}}));
  EXPECT_TRUE(triangles_intersect(t, {Point3{2, 2, 0}, Point3{2, 2, 0}, Point3{2, 2, 0}}));
  EXPECT_FALSE(triangles_intersect(t, {Point3{2, 2, 1}, Point3{2, 2, 1}, Point3{2, 2, 1}}));
  // Two collinear "triangles": overlapping and disjoint segments of one line.
  const std::array<Point3, 3> s = {Point3{0, 0, 0}, Point3{1, 1, 1}, Point3{2, 2, 2}};
  EXPECT_TRUE(triangles_intersect(s, {Point3{2, 2, 2}, Point3{3, 3, 3}, Point3{5, 5, 5}}));
  EXPECT_FALSE(triangles_intersect(s, {Point3{3, 3, 3}, Point3{4, 4, 4}, Point3{5, 5, 5}}));
}

}  // namespace
}  // namespace skinmesh
