// SPDX-License-Identifier: MIT
// Exact intersection of closed triangles in space: whether two triangles, as point sets (the
// convex hulls of their corners), have a common point. Decided by the signs of orient3d and
// orient2d, which the kernel evaluates exactly for every finite double input, and by
// comparisons of coordinates: no tolerance (touching counts), no constructed point. A triangle
// with collinear corners is the segment between its two extreme corners, a point if they
// coincide. Used by the surface mesh's self-intersection search (mesh/self_intersections.hpp).
#pragma once

#include <array>

#include "skinmesh/kernel/predicates.hpp"
#include "skinmesh/kernel/types.hpp"

namespace skinmesh::kernel {

bool triangles_intersect(const std::array<Point3, 3>& t1, const std::array<Point3, 3>& t2);

// The same in pieces, for a caller that classifies a triangle once and tests it many times, or
// tests parts of triangles (the mesh's pairs that share a vertex).

// A closed triangle as a point set: proper (non-collinear corners p[0..2], and an axis along
// which the projection of its plane is a bijection), or the segment [p[0], p[1]] (p[0] == p[1]
// allowed: a point).
struct ClosedTriangle {
  bool proper = false;
  Axis axis = Axis::kZ;
  std::array<Point3, 3> p{};
};
ClosedTriangle make_closed_triangle(const Point3& a, const Point3& b, const Point3& c);
// The segment [p, q] (a point when p == q).
ClosedTriangle make_closed_segment(const Point3& p, const Point3& q);
// Whether the two point sets have a common point.
bool closed_triangles_meet(const ClosedTriangle& a, const ClosedTriangle& b);

// Exact: a, b, c lie on one line (or coincide).
bool collinear(const Point3& a, const Point3& b, const Point3& c);

// Lexicographic order of points (x, then y, then z); monotone along any line, so the extreme
// points of collinear ones are its minimum and maximum.
inline bool lex_less(const Point3& a, const Point3& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}
inline const Point3& lex_min(const Point3& a, const Point3& b) { return lex_less(b, a) ? b : a; }
inline const Point3& lex_max(const Point3& a, const Point3& b) { return lex_less(a, b) ? b : a; }

}  // namespace skinmesh::kernel
