// SPDX-License-Identifier: MIT
// Exact self-intersections of surface meshes: the pairs of triangles that meet other than
// along the edges and vertices they share, decided with the kernel's exact triangle
// intersection (kernel/triangle_intersection.hpp). Part of the independent output checks
// (mesh_quality.hpp).
//
// Each function of a mesh calls SurfaceMesh::validate() first and throws its
// std::invalid_argument (a vertex id out of range, a triangle repeating a vertex, a non-finite
// coordinate, normal or rho, an attribute array of the wrong size); the attributes are not
// looked at otherwise.
#pragma once

#include <cstddef>
#include <vector>

#include "skinmesh/mesh/surface_mesh.hpp"

namespace skinmesh::mesh {

struct SelfIntersection {
  std::size_t t1 = 0, t2 = 0;  // triangle indices, t1 < t2
  friend bool operator==(const SelfIntersection&, const SelfIntersection&) = default;
};

// The pairs of triangles of the mesh that intersect improperly, decided exactly. Triangles are
// closed point sets (see kernel::triangles_intersect); which vertices two triangles "share" is
// decided by vertex id, not by position. A pair is reported when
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

}  // namespace skinmesh::mesh
