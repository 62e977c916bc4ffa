// SPDX-License-Identifier: MIT
#include "skinmesh/mesh/half_edges.hpp"

#include <algorithm>

namespace skinmesh::mesh {

std::vector<HalfEdge> sorted_half_edges(std::span<const std::array<std::uint32_t, 3>> triangles,
                                        std::size_t vertex_count) {
  std::vector<std::size_t> start(vertex_count + 1, 0);
  for (const auto& tri : triangles) {
    for (std::size_t k = 0; k < 3; ++k) ++start[std::min(tri[k], tri[(k + 1) % 3]) + 1];
  }
  for (std::size_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  std::vector<HalfEdge> he(3 * triangles.size());
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const auto& tri = triangles[t];
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
      he[fill[std::min(a, b)]++] = {std::min(a, b), std::max(a, b), static_cast<std::uint32_t>(t),
                                    a < b};
    }
  }
  for (std::size_t v = 0; v < vertex_count; ++v) {
    std::sort(he.begin() + static_cast<std::ptrdiff_t>(start[v]),
              he.begin() + static_cast<std::ptrdiff_t>(start[v + 1]),
              [](const HalfEdge& x, const HalfEdge& y) {
                return x.hi != y.hi ? x.hi < y.hi : x.triangle < y.triangle;
              });
  }
  return he;
}

}  // namespace skinmesh::mesh
