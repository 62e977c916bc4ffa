// SPDX-License-Identifier: MIT
// An independent check of a tetrahedral mesh (tet_mesh.hpp's conventions), written from those
// conventions and the definitions of predicates.hpp only: no tet/ or delaunay/ code, no kernel
// predicate. Every sign is exact: a floating-point filter in long double whose error bound is
// a generous multiple of the worst case (the permanent of the entries' magnitudes), and below
// it gmp_oracle.hpp's signs (fraction-free determinants over mpz). Volumes are exact sums over
// integers (every coordinate scaled by one power of two), converted once at the end (toward
// zero, mpq_get_d).
//
// Each check returns an empty string when it holds, else a sentence naming the first offender.
// The mesh must pass TetMesh::validate() first (indices in range, no repeated vertex).
//
// Why tets_positively_oriented() and tets_conform() together certify that no two tetrahedra
// overlap (the degree argument). Let every tetrahedron be positively oriented, every triangle
// be shared by at most two of them, and two sharing one lie on opposite sides of it. Take the
// oriented boundary B of the sum of the tetrahedra (each face oriented away from its own
// tetrahedron): a triangle shared by two appears twice with opposite orientations and cancels,
// so B is the triangles used once, a closed 2-cycle. For a point x on no triangle, the number
// of tetrahedra holding x does not change when x crosses a shared triangle (it leaves one and
// enters the other), so it is locally constant off B and equals the winding number of B about
// x (both are 0 far away and jump alike across B). When B is an embedded closed surface
// oriented outward -- the certified skin mesh (boundary_is_surface()), or the box, whose
// faces tets_conform() checks to lie in the box's planes and to cover each exactly once (their
// projected areas sum to the rectangle's) -- its winding number is 0 or 1, so every point is
// in at most one tetrahedron.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>

#include "skinmesh/kernel/types.hpp"
#include "skinmesh/mesh/surface_mesh.hpp"
#include "skinmesh/tet/tet_mesh.hpp"

namespace skinmesh::test {

// orient3d(a, b, c, d) > 0 for every tetrahedron, exactly.
std::string tets_positively_oriented(const tet::TetMesh& mesh);

// Every triangle of a tetrahedron belongs to at most two, two on opposite sides of it (exact);
// the triangles used once or by two tetrahedra of different regions are exactly mesh.faces
// (unordered triangles, none twice); a skin face (marker 1..kBoxMarker-1) has a region 1
// tetrahedron and its normal points away from it, a box face (kBoxMarker + 0..5) has one
// tetrahedron, its normal points away from it, its vertices lie in that face's plane of the
// vertices' bounding box, and the faces of each box plane cover its rectangle once (exact
// areas); no other marker; the triangles used once form a closed oriented cycle (every
// directed edge matched by its reverse); the faces of each skin marker, and the box faces
// together, are closed (every edge on an even number of them).
std::string tets_conform(const tet::TetMesh& mesh);

// The skin-marked faces are exactly the surface's triangles, with the same orientation (the
// same cyclic order) and marker 1 + the component of their first vertex (when the surface has
// the attribute); the first surface.vertex_count() vertices are the surface's, bit for bit,
// of kind kSkin, and no other vertex is.
std::string boundary_is_surface(const tet::TetMesh& mesh, const mesh::SurfaceMesh& surface);

// For every triangle shared by two tetrahedra (whatever their regions), the apex of one is not
// closer than orthogonal to the other's orthosphere: the exact power test with the mesh's
// weights (zero when `weights` is empty) is <= 0. Ties hold. With zero weights: Delaunay.
std::string locally_regular(const tet::TetMesh& mesh);

// region -> the sum of its tetrahedra's volumes (exact, converted once).
std::map<std::uint32_t, double> region_volumes(const tet::TetMesh& mesh);
// The signed volume the faces with a marker in `markers` enclose: the sum of det(a, b, c) / 6
// over them (divergence theorem; exact, converted once). Positive for a closed surface oriented
// outward; a cavity's skin (its normal out of the body, into the void) gives minus the void's.
double enclosed_volume_by_faces(const tet::TetMesh& mesh, const std::set<std::uint32_t>& markers);

// Recomputed apart from tet_quality.cpp, in long double: circumradius (from the circumcentre's
// closed form with a at the origin) over the shortest edge, infinity for a flat tetrahedron;
// the smallest dihedral angle in degrees, each the angle between the two other vertices
// projected onto the plane orthogonal to the edge.
long double radius_edge(const Point3& a, const Point3& b, const Point3& c, const Point3& d);
long double min_dihedral_deg(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

// The exact signs the checks use, exposed so that the suite can compare the filter with
// gmp_oracle.hpp directly: orient3d, and the 5-point power test (positive when e is closer
// than orthogonal to the orthosphere of a, b, c, d and orient3d(a, b, c, d) > 0).
Sign exact_orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d);
Sign exact_power_test(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                      const WeightedPoint& d, const WeightedPoint& e);

}  // namespace skinmesh::test
