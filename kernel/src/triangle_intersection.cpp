// SPDX-License-Identifier: MIT
// Exact intersection of closed triangles (triangle_intersection.hpp).
//
// Everything below is decided by the signs of orient3d and orient2d, which the kernel evaluates
// exactly for every finite double input, and by comparisons of coordinates. No tolerance, no
// constructed point.
//
// Point sets. A triangle with non-collinear corners is "proper"; one with collinear corners is
// the segment between its two extreme corners (lexicographic order is monotone along a line),
// and a point if they coincide. A segment [p, q] may have p == q.
//
// Facts used:
//   * Two proper triangles meet iff an edge of one meets the other. (Not coplanar: their
//     intersection is a segment of the line common to the two planes, and each end of it is an
//     end of one triangle's chord of that line, so on an edge of that triangle. Coplanar: two
//     convex polygons meet iff their boundaries cross or one holds a corner of the other.)
//   * A segment pq not in the plane of a proper triangle abc meets it iff p and q are not
//     strictly on one side of the plane and the line pq passes through abc: the three signs
//     orient3d(p,q,a,b), orient3d(p,q,b,c), orient3d(p,q,c,a) are not of mixed sign.
//   * Coplanar pieces are projected along an axis the plane is not parallel to (an axis whose
//     orient2d of a proper triangle is not zero): an affine bijection of the plane, so every
//     orientation sign is preserved, and the 2D tests are exact too.
#include "skinmesh/kernel/triangle_intersection.hpp"

namespace skinmesh::kernel {
namespace {

int o3(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  return to_int(orient3d(a, b, c, d));
}
int o2(const Point3& a, const Point3& b, const Point3& c, Axis ax) {
  return to_int(orient2d(a, b, c, ax));
}

constexpr std::array<Axis, 3> kAxes = {Axis::kX, Axis::kY, Axis::kZ};

// An axis along which the projection of the plane of a, b, c is a bijection, if the three are
// not collinear.
bool proper_axis(const Point3& a, const Point3& b, const Point3& c, Axis& axis) {
  for (const Axis ax : kAxes) {
    if (o2(a, b, c, ax) != 0) {
      axis = ax;
      return true;
    }
  }
  return false;
}

}  // namespace

bool collinear(const Point3& a, const Point3& b, const Point3& c) {
  Axis unused = Axis::kZ;
  return !proper_axis(a, b, c, unused);
}

ClosedTriangle make_closed_triangle(const Point3& a, const Point3& b, const Point3& c) {
  ClosedTriangle s;
  if (proper_axis(a, b, c, s.axis)) {
    s.proper = true;
    s.p = {a, b, c};
  } else {
    s.p = {lex_min(lex_min(a, b), c), lex_max(lex_max(a, b), c), Point3{}};
  }
  return s;
}

ClosedTriangle make_closed_segment(const Point3& p, const Point3& q) {
  return {false, Axis::kZ, {p, q, Point3{}}};
}

namespace {

// [p, q] and [r, s], all four on one line.
bool collinear_overlap(const Point3& p, const Point3& q, const Point3& r, const Point3& s) {
  const Point3& lo1 = lex_min(p, q);
  const Point3& hi1 = lex_max(p, q);
  const Point3& lo2 = lex_min(r, s);
  const Point3& hi2 = lex_max(r, s);
  return !lex_less(hi1, lo2) && !lex_less(hi2, lo1);
}

// Closed segments of one plane, projected along `ax` (faithful for that plane).
bool segments_meet_2d(const Point3& p, const Point3& q, const Point3& r, const Point3& s, Axis ax) {
  const int a = o2(p, q, r, ax), b = o2(p, q, s, ax);
  const int c = o2(r, s, p, ax), d = o2(r, s, q, ax);
  if (a == 0 && b == 0 && c == 0 && d == 0) return collinear_overlap(p, q, r, s);
  // When only one pair vanishes, that segment is a point off the other's line, and the other
  // pair has equal non-zero signs: the products below reject it.
  return a * b <= 0 && c * d <= 0;
}

// p in the closed proper triangle t (coplanar with it).
bool point_in_triangle_2d(const Point3& p, const ClosedTriangle& t) {
  const int a = o2(t.p[0], t.p[1], p, t.axis);
  const int b = o2(t.p[1], t.p[2], p, t.axis);
  const int c = o2(t.p[2], t.p[0], p, t.axis);
  const bool neg = a < 0 || b < 0 || c < 0;
  const bool pos = a > 0 || b > 0 || c > 0;
  return !(neg && pos);
}

// Closed segment [p, q] and closed proper triangle t, all in one plane.
bool segment_meets_triangle_2d(const Point3& p, const Point3& q, const ClosedTriangle& t) {
  if (point_in_triangle_2d(p, t) || point_in_triangle_2d(q, t)) return true;
  for (std::size_t k = 0; k < 3; ++k) {
    if (segments_meet_2d(p, q, t.p[k], t.p[(k + 1) % 3], t.axis)) return true;
  }
  return false;
}

// Closed segment [p, q] (p == q allowed) and closed proper triangle t, in space.
bool segment_meets_triangle(const Point3& p, const Point3& q, const ClosedTriangle& t) {
  const int sp = o3(t.p[0], t.p[1], t.p[2], p);
  const int sq = o3(t.p[0], t.p[1], t.p[2], q);
  if (sp * sq > 0) return false;
  if (sp == 0 && sq == 0) return segment_meets_triangle_2d(p, q, t);
  // The segment crosses (or ends on) the plane at a single point; it is in t iff the line pq
  // passes through t.
  const int a = o3(p, q, t.p[0], t.p[1]);
  const int b = o3(p, q, t.p[1], t.p[2]);
  const int c = o3(p, q, t.p[2], t.p[0]);
  const bool neg = a < 0 || b < 0 || c < 0;
  const bool pos = a > 0 || b > 0 || c > 0;
  return !(neg && pos);
}

// Closed segments [p, q] and [r, s] (either may be a point), in space.
bool segments_meet(const Point3& p, const Point3& q, const Point3& r, const Point3& s) {
  if (o3(p, q, r, s) != 0) return false;
  // Coplanar: project along an axis that is faithful for their plane, found from a triple that
  // is not collinear; if every triple is collinear, so are all four points.
  for (const Axis ax : kAxes) {
    if (o2(p, q, r, ax) != 0 || o2(p, q, s, ax) != 0 || o2(p, r, s, ax) != 0 ||
        o2(q, r, s, ax) != 0) {
      return segments_meet_2d(p, q, r, s, ax);
    }
  }
  return collinear_overlap(p, q, r, s);
}

bool proper_triangles_meet(const ClosedTriangle& t1, const ClosedTriangle& t2) {
  // Quick rejection: one triangle strictly on one side of the other's plane.
  int d[3], e[3];
  for (std::size_t k = 0; k < 3; ++k) {
    d[k] = o3(t1.p[0], t1.p[1], t1.p[2], t2.p[k]);
    e[k] = o3(t2.p[0], t2.p[1], t2.p[2], t1.p[k]);
  }
  if ((d[0] > 0 && d[1] > 0 && d[2] > 0) || (d[0] < 0 && d[1] < 0 && d[2] < 0)) return false;
  if ((e[0] > 0 && e[1] > 0 && e[2] > 0) || (e[0] < 0 && e[1] < 0 && e[2] < 0)) return false;
  if (d[0] == 0 && d[1] == 0 && d[2] == 0) {
    if (point_in_triangle_2d(t2.p[0], t1) || point_in_triangle_2d(t1.p[0], t2)) return true;
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        if (segments_meet_2d(t1.p[i], t1.p[(i + 1) % 3], t2.p[j], t2.p[(j + 1) % 3], t1.axis)) {
          return true;
        }
      }
    }
    return false;
  }
  for (std::size_t k = 0; k < 3; ++k) {
    if (segment_meets_triangle(t1.p[k], t1.p[(k + 1) % 3], t2)) return true;
    if (segment_meets_triangle(t2.p[k], t2.p[(k + 1) % 3], t1)) return true;
  }
  return false;
}

}  // namespace

bool closed_triangles_meet(const ClosedTriangle& a, const ClosedTriangle& b) {
  if (a.proper && b.proper) return proper_triangles_meet(a, b);
  if (a.proper) return segment_meets_triangle(b.p[0], b.p[1], a);
  if (b.proper) return segment_meets_triangle(a.p[0], a.p[1], b);
  return segments_meet(a.p[0], a.p[1], b.p[0], b.p[1]);
}

bool triangles_intersect(const std::array<Point3, 3>& t1, const std::array<Point3, 3>& t2) {
  return closed_triangles_meet(make_closed_triangle(t1[0], t1[1], t1[2]),
                               make_closed_triangle(t2[0], t2[1], t2[2]));
}

}  // namespace skinmesh::kernel
