// SPDX-License-Identifier: MIT
// Combinatorial topology of surface meshes: Euler characteristic, components, closed,
// manifold, oriented, from the triangles alone. Part of the independent output checks
// (mesh_quality.hpp).
//
// Each function of a mesh calls SurfaceMesh::validate() first and throws its
// std::invalid_argument (a vertex id out of range, a triangle repeating a vertex, a non-finite
// coordinate, normal or rho, an attribute array of the wrong size); the attributes are not
// looked at otherwise.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "skinmesh/mesh/surface_mesh.hpp"

namespace skinmesh::mesh {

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

}  // namespace skinmesh::mesh
