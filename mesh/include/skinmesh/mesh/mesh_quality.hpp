// SPDX-License-Identifier: MIT
// Quality and validity of surface meshes: triangle angles and the thesis's minimum-angle
// histogram (DESIGN.md §5), combinatorial topology (Euler characteristic, components, closed,
// manifold, oriented), an exact self-intersection test and the enclosed signed volume. These
// are the independent output checks of DESIGN.md §6: they know nothing of how a mesh was made.
//
// Every function takes the mesh as it is and throws std::invalid_argument when a triangle has a
// vertex id out of range or repeats a vertex (as SurfaceMesh::validate() would);
// find_self_intersections and orientation_volume also when a coordinate is not finite (the
// angles of a triangle with such a corner are NaN). Attribute arrays are ignored.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "skinmesh/kernel/types.hpp"
#include "skinmesh/mesh/surface_mesh.hpp"

namespace skinmesh::mesh {

// ---- angles ---------------------------------------------------------------------------------

// The three corner angles of a triangle in degrees, at a, b, c. Each is atan2(|u x v|, u . v) of
// the two edge vectors leaving the corner: accurate for needle and cap triangles alike, where
// acos of a normalized dot product loses half the digits. A corner with a zero-length edge has
// angle 0 (atan2(0, 0)); a triangle with collinear corners has angles 0, 0 and 180.
std::array<double, 3> triangle_angles_deg(const Point3& a, const Point3& b, const Point3& c);
// The smallest of the three (at most 60 up to rounding).
double triangle_min_angle_deg(const Point3& a, const Point3& b, const Point3& c);

// The smallest corner angle over all triangles, in degrees; NaN for a mesh without triangles.
double min_angle_deg(const SurfaceMesh& mesh);

// The thesis's histogram of the triangles' minimum angles (Table 6.1): [0,20) [20,30) [30,50)
// [50,60] degrees. A minimum angle is at most 60 degrees; one that rounding puts a hair above
// 60 is counted in the last bin, and a NaN one (impossible for finite coordinates) in the first.
struct AngleHistogram {
  static constexpr std::array<double, 5> kEdgesDeg = {0, 20, 30, 50, 60};
  std::array<std::size_t, 4> bins{};

  static std::size_t bin_of(double min_angle_deg);
  std::size_t total() const { return bins[0] + bins[1] + bins[2] + bins[3]; }
};
AngleHistogram angle_histogram(const SurfaceMesh& mesh);

// ---- topology -------------------------------------------------------------------------------

// Combinatorial facts, from the triangles alone (positions are not looked at).
//   vertices        vertices used by at least one triangle (isolated ones are not counted)
//   edges           distinct unordered vertex pairs {a, b} that are a side of some triangle
//   euler           vertices - edges + triangles
//   components      connected components of the triangles, two triangles being adjacent when
//                   they share an edge (so a "bow-tie" of two closed surfaces touching at a
//                   vertex has two components); numbered 0, 1, ... in the order of their
//                   smallest triangle index, triangle_component[t] gives the number of t
//   component_euler per component V_c - E_c + F_c, V_c counting the vertices used by that
//                   component. A vertex shared by several components counts once in `euler`
//                   and once in each of them, so the sum may exceed `euler`
//   closed          every edge is a side of exactly 2 triangles
//   edge_manifold   no edge is a side of more than 2 triangles
//   vertex_manifold around every used vertex v the triangles form a single fan: the link of v
//                   (the edges ab opposite v in its triangles vab) is one connected path or one
//                   cycle. This implies edge_manifold at v, so vertex_manifold implies
//                   edge_manifold
//   oriented        no edge is traversed twice in the same direction by the triangles'
//                   boundaries (a -> b -> c -> a). On an edge of 2 triangles it means "once in
//                   each direction"; an edge of 3 or more triangles is never oriented
//   problem         the first problem found, in this order of severity: an edge of more than 2
//                   triangles, a vertex whose triangles form several fans, an edge traversed
//                   twice in one direction, a boundary edge (1 triangle), an isolated vertex.
//                   Within a kind, the smallest edge (a < b, lexicographic) or vertex id. Empty
//                   when there is none.
struct MeshTopology {
  std::size_t vertices = 0, edges = 0, triangles = 0;
  long long euler = 0;
  std::size_t components = 0;
  bool closed = true, edge_manifold = true, vertex_manifold = true, oriented = true;
  std::vector<long long> component_euler;
  std::vector<std::uint32_t> triangle_component;
  std::size_t isolated_vertices = 0;  // vertices used by no triangle
  std::size_t boundary_edges = 0;     // edges of exactly one triangle
  std::string problem;

  // A closed, oriented 2-manifold: what a skin mesh must be.
  bool closed_oriented_manifold() const {
    return closed && edge_manifold && vertex_manifold && oriented;
  }
};
MeshTopology analyse_topology(const SurfaceMesh& mesh);

// ---- self-intersections ---------------------------------------------------------------------

// Whether two closed triangles (as point sets: the convex hulls of their corners) have a common
// point, decided exactly with the kernel's orient3d / orient2d (no tolerance: touching counts).
// A triangle with collinear corners is the segment they span (a point if they coincide).
bool triangles_intersect(const std::array<Point3, 3>& t1, const std::array<Point3, 3>& t2);

struct SelfIntersection {
  std::size_t t1 = 0, t2 = 0;  // triangle indices, t1 < t2
  friend bool operator==(const SelfIntersection&, const SelfIntersection&) = default;
};

// The pairs of triangles of the mesh that intersect improperly, decided exactly. Triangles are
// closed point sets (see triangles_intersect); which vertices two triangles "share" is decided
// by vertex id, not by position. A pair is reported when
//   * it shares no vertex, and the triangles have a common point (touching counts; so do two
//     distinct vertices at the same position);
//   * it shares exactly one vertex v, and the triangles have a common point other than the
//     position of v (e.g. an edge of one passing through the other, or two coplanar triangles
//     whose angles at v overlap);
//   * it shares two vertices u, v (an edge), and the triangles have a common point off the
//     segment [u, v]; for triangles with non-collinear corners this happens exactly when they
//     are coplanar and lie on the same side of the edge (a fold of 180 degrees);
//   * it shares all three vertices (a duplicated triangle, in either orientation).
// Triangles meeting only along shared edges and at shared vertices are never reported. Only
// pairs whose bounding boxes overlap are tested (a uniform grid of cells sized from the
// triangles finds them in about linear time). The result lists at most `max_report` pairs, the
// first ones in (t1, t2) order; it is empty when the mesh is free of self-intersections.
std::vector<SelfIntersection> find_self_intersections(const SurfaceMesh& mesh,
                                                      std::size_t max_report = 16);

// ---- volume ---------------------------------------------------------------------------------

// The signed volume enclosed by the triangles, by the divergence theorem: the sum over the
// triangles of det(a - o, b - o, c - o) / 6. Positive for a closed mesh oriented outward
// (counter-clockwise seen from outside), independent of o for a closed mesh; o is the centre of
// the bounding box of the vertices, which keeps the products small. For an open mesh the value
// depends on o and is only the volume of the cone over o.
double orientation_volume(const SurfaceMesh& mesh);

}  // namespace skinmesh::mesh
