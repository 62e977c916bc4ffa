// SPDX-License-Identifier: MIT
// The output of a mesher on skin samples: the samples and the oriented triangles over them
// become a compact SurfaceMesh (the vertices used, numbered in the samples' order, with
// normal, rho, skin component, nearest sphere and skin patch), and per skin component a summary
// (vertices, triangles, Euler characteristic).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "skinmesh/mesh/samples.hpp"
#include "skinmesh/mesh/surface_mesh.hpp"
#include "skinmesh/skin/skin.hpp"

namespace skinmesh::mesh {

struct ComponentSummary {
  std::uint32_t component = 0;  // index into Skin::components()
  bool cavity = false;
  std::size_t vertices = 0, triangles = 0;
  long long euler = 0;
};

struct AssembledMesh {
  SurfaceMesh mesh;
  std::vector<ComponentSummary> components;  // those with a vertex or a triangle, in order
};

// `triangles`: sample indices, counter-clockwise seen from outside. Takes both arrays (they
// are freed as the mesh is built, for the peak of memory). A triangle's component is its
// first vertex's.
AssembledMesh assemble_mesh(const skin::Skin& skin, SampleSet samples,
                            std::vector<std::array<std::uint32_t, 3>> triangles);

}  // namespace skinmesh::mesh
