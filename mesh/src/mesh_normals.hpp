// SPDX-License-Identifier: MIT
// Whether a triangle of a mesh on the skin faces the way the skin's normals at its corners do,
// within an angle: the guard of the quality pass and of the refinement (surface_improve.hpp,
// surface_refine.hpp) against turning a triangle over or far from the surface.
#pragma once

#include <array>
#include <cstdint>

#include "skinmesh/mesh/surface_mesh.hpp"

namespace skinmesh::mesh::detail {

// The cosine of 45 degrees: the largest turn either pass allows.
inline constexpr double kFacingCos = 0.7071;

// True when the triangle's normal is within the angle of cosine `cos` of every corner's normal.
inline bool faces_normals(const SurfaceMesh& m, const std::array<std::uint32_t, 3>& t,
                          double cos = kFacingCos) {
  const Point3 &a = m.positions[t[0]], &b = m.positions[t[1]], &c = m.positions[t[2]];
  const Vec3 n = cross(b - a, c - a);
  const double l = norm(n);
  if (!(l > 0)) return false;
  for (const std::uint32_t v : t)
    if (!(dot(n, m.normals[v]) > cos * l)) return false;
  return true;
}

}  // namespace skinmesh::mesh::detail
