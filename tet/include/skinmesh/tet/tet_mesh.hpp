// SPDX-License-Identifier: MIT
// Indexed tetrahedral meshes (docs/design.md §3): the volume meshes of tet/ (thesis Chapter 5)
// as plain arrays, what the writers (tet_io.hpp) and the checks (tet_quality.hpp) read.
//
// Conventions
//   * Every tetrahedron (a, b, c, d) is positively oriented: orient3d(a, b, c, d) > 0, i.e.
//     d lies on the side of abc into which (b - a) x (c - a) points (a positive volume).
//   * Every tetrahedron has a region: 1 the body of the skin, 2 the solvent between the skin
//     and the box (with a box), 3 + k the k-th cavity's void (the voids in skin-alpha's order,
//     alpha_complex.hpp), with a box only.
//   * `faces` are the boundary and interface triangles, each once, each with a marker:
//     1 + k for the skin's component k (skin.hpp's component order), kBoxMarker + f for the
//     box face f (0..5: -x, +x, -y, +y, -z, +z). A skin triangle is counter-clockwise seen
//     from outside the body (its normal points away from region 1), like the surface mesh;
//     a box triangle is counter-clockwise seen from outside the box.
//   * The skin's vertices come first, in the surface mesh's order (vertex i of the surface
//     mesh is vertex i here), then the box's samples, then the vertices the mesher added (in
//     the box's faces and inside), in the order it added them; `kind` says which is which.
//   * `weights` are the vertices' weights in the weighted Delaunay triangulation the mesh is a
//     part of (sliver exudation, thesis §5.3.3): squared radii; empty when all are zero.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "skinmesh/kernel/types.hpp"

namespace skinmesh::tet {

enum class VertexKind : std::uint8_t { kInterior = 0, kSkin = 1, kBox = 2 };

inline constexpr std::uint32_t kBodyRegion = 1;
inline constexpr std::uint32_t kSolventRegion = 2;
inline constexpr std::uint32_t kFirstCavityRegion = 3;
inline constexpr std::uint32_t kBoxMarker = 101;  // + face 0..5: -x, +x, -y, +y, -z, +z

inline std::uint32_t skin_marker(std::uint32_t component) { return 1 + component; }

struct TetMesh {
  std::vector<Point3> positions;
  std::vector<VertexKind> kind;                      // one per vertex
  std::vector<double> weights;                       // one per vertex, or empty (all zero)
  std::vector<std::array<std::uint32_t, 4>> tets;    // positively oriented
  std::vector<std::uint32_t> tet_region;             // one per tetrahedron
  std::vector<std::array<std::uint32_t, 3>> faces;   // boundary and interface triangles
  std::vector<std::uint32_t> face_marker;            // one per face

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t tet_count() const { return tets.size(); }

  // Throws std::invalid_argument naming the first problem: an array of the wrong size, a
  // non-finite coordinate or weight, an index out of range, a repeated vertex in a cell or a
  // face, a region of 0.
  void validate() const;
};

}  // namespace skinmesh::tet
