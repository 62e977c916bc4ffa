// SPDX-License-Identifier: MIT
// The half-edges of a triangle list, grouped by edge: what every edge-based count of a mesh
// (its edges, Euler characteristic, boundary, orientation, per-component Euler numbers)
// starts from. Triangles are vertex-id triples; ids must be below `vertex_count` (callers
// validate first).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace skinmesh::mesh {

struct HalfEdge {
  std::uint32_t lo = 0, hi = 0;  // the edge's vertices, lo <= hi
  std::uint32_t triangle = 0;    // the triangle it is a side of
  bool forward = false;          // the triangle runs along it from lo to hi
};

// The 3F half-edges (sides a -> b of each triangle abc), sorted by (lo, hi, triangle), so that
// the half-edges of one edge are adjacent. Linear apart from sorting each vertex's few edges: a
// counting sort on lo (vertex ids are dense), written in triangle order so that each bucket is
// already by triangle, then each bucket by (hi, triangle), instead of a comparison sort of all
// of them (docs/performance.md, "Surface mesher").
std::vector<HalfEdge> sorted_half_edges(std::span<const std::array<std::uint32_t, 3>> triangles,
                                        std::size_t vertex_count);

}  // namespace skinmesh::mesh
