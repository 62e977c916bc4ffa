// SPDX-License-Identifier: MIT
#include "skinmesh/tet/tet_mesh.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace skinmesh::tet {

void TetMesh::validate() const {
  const std::size_t n = positions.size();
  auto fail = [](const std::string& what) { throw std::invalid_argument("tet mesh: " + what); };
  if (kind.size() != n) fail("one vertex kind per vertex is needed");
  if (!weights.empty() && weights.size() != n) fail("the weights must be one per vertex or none");
  if (tet_region.size() != tets.size()) fail("one region per tetrahedron is needed");
  if (face_marker.size() != faces.size()) fail("one marker per face is needed");
  for (std::size_t i = 0; i < n; ++i) {
    const Point3& p = positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      fail("vertex " + std::to_string(i) + " has a coordinate that is not finite");
    if (!weights.empty() && !std::isfinite(weights[i]))
      fail("vertex " + std::to_string(i) + " has a weight that is not finite");
  }
  for (std::size_t t = 0; t < tets.size(); ++t) {
    const auto& c = tets[t];
    for (int i = 0; i < 4; ++i) {
      if (c[static_cast<std::size_t>(i)] >= n)
        fail("tetrahedron " + std::to_string(t) + " has a vertex out of range");
      for (int j = 0; j < i; ++j)
        if (c[static_cast<std::size_t>(i)] == c[static_cast<std::size_t>(j)])
          fail("tetrahedron " + std::to_string(t) + " repeats a vertex");
    }
    if (tet_region[t] == 0) fail("tetrahedron " + std::to_string(t) + " has region 0");
  }
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& c = faces[f];
    for (int i = 0; i < 3; ++i) {
      if (c[static_cast<std::size_t>(i)] >= n)
        fail("face " + std::to_string(f) + " has a vertex out of range");
      for (int j = 0; j < i; ++j)
        if (c[static_cast<std::size_t>(i)] == c[static_cast<std::size_t>(j)])
          fail("face " + std::to_string(f) + " repeats a vertex");
    }
  }
}

}  // namespace skinmesh::tet
