// SPDX-License-Identifier: MIT
// Quality moves on a closed oriented mesh whose vertices lie on the skin (the sweeping
// mesher's, before its local refinement, surface_refine.hpp): edge flips that raise the least
// angle of the two triangles, and moves of a vertex towards the centroid of its neighbours in
// its tangent plane, back onto the skin along its normal, kept when the least angle of its
// star rises. A move is refused when a triangle it makes turns more than 45 degrees from the
// skin's normals at its vertices, or when a flip's new edge exists already; the topology is
// never changed.
#pragma once

#include <cstddef>

#include "skinmesh/mesh/surface_mesh.hpp"
#include "skinmesh/skin/skin.hpp"

namespace skinmesh::mesh::detail {

struct ImproveCounts {
  std::size_t flips = 0;
  std::size_t moves = 0;
};

// `mesh` needs positions and normals (unit, outward); rho is updated for moved vertices when
// present.
ImproveCounts improve_surface(const skin::Skin& skin, SurfaceMesh& mesh, int rounds = 8);

}  // namespace skinmesh::mesh::detail
