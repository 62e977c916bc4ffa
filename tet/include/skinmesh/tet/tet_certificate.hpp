// SPDX-License-Identifier: MIT
// The certificate of a tetrahedral mesh (docs/design.md §5, as mesh_certificate.hpp is for the
// surface): every property skin-tet's report states, checked on the mesh as the file stores it
// with the kernel's exact predicates, independently of the mesher's own bookkeeping. skin-tet
// exits 0 only when it holds.
//
// Checked on the mesh as written (the mesher's, its vertices perhaps moved back to the input's
// coordinates, one rounding per coordinate):
//   * it is well formed (TetMesh::validate), the mesher's mesh with only its vertices and
//     weights changed, and every tetrahedron is positively oriented (exact orient3d);
//   * every triangle of a tetrahedron lies in one tetrahedron (the boundary) or in two that
//     induce opposite orientations on it (so their fourth vertices lie on opposite sides);
//     the boundary triangles and those between two regions are exactly `faces`, each once;
//   * the skin faces (markers below kBoxMarker) are exactly the surface mesh's triangles, with
//     its orientation (counter-clockwise seen from outside region 1) and its marker
//     skin_marker(component); vertex i is the surface's vertex i, kind kSkin, for every i of
//     the surface and no other vertex is; a box face is a boundary triangle of box vertices on
//     its side of the box, counter-clockwise seen from outside;
//   * the volume of region 1 equals the surface's enclosed volume (orientation_volume) to 1e-9
//     relative, and with a box the tetrahedra fill the box's volume.
// Checked on the mesh as written and on the mesh as built (TetResult::mesh, the local frame
// the predicates decided in):
//   * every triangle between two tetrahedra is locally regular for the weights: the exact power
//     test of one's fourth vertex against the other's orthosphere is not positive (thesis
//     §5.3.3: the exuded mesh is weighted Delaunay; with zero weights the refined mesh is
//     Delaunay). As built it is the mesher's claim; as written, the file's: rounding the
//     vertices once may tip a facet of nearly co-spherical vertices, which is then a failure of
//     its own (--local-frame writes the mesh as built). Local regularity of every facet
//     between two tetrahedra is what a part of a weighted Delaunay triangulation has.
// Checked on the mesh as built:
//   * the report's numbers for the output (TetResult::final: counts, histograms, radius-edge
//     maximum, dihedral range, volume; the regions' counts and volumes; the slivers left) are
//     those measured again, counts exactly, measures to 1e-9 relative, and no more
//     tetrahedra are skinny than the refinement reports left (protected).
#pragma once

#include <string>
#include <vector>

#include "skinmesh/mesh/surface_mesh.hpp"
#include "skinmesh/tet/tet_mesh.hpp"
#include "skinmesh/tet/tet_mesher.hpp"

namespace skinmesh::tet {

// The failures, one sentence each (no full stop, as mesh::MeshCertificate's); empty when the
// certificate holds. `mesh` is the mesh as written, `surface` the surface mesh in the same
// coordinates, `result` the mesher's report and mesh (as built; `mesh` may be it), `ratio` and
// `sliver_angle_deg` the bounds the report's skinny and sliver counts use.
std::vector<std::string> certify_tets(const TetMesh& mesh, const mesh::SurfaceMesh& surface,
                                      const TetResult& result, double ratio,
                                      double sliver_angle_deg = 5);

}  // namespace skinmesh::tet
