// SPDX-License-Identifier: MIT
// The Delaunay triangulation of the samples (thesis §4.4.3), as the meshers' parts see it: a
// regular triangulation of weight-0 spheres whose first `scaffold` spheres are scaffold
// points (the sample mesher's, sample_mesher.hpp) and the rest the samples 0, 1, 2, ... in
// order. Triangles of samples are named by their sorted sample indices.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <utility>

#include "skinmesh/delaunay/regular_triangulation.hpp"

namespace skinmesh::mesh {

// Sorted sample indices. Compared member by member: std::array's == and < go through
// memcmp, which showed in the profile (hash probes and candidate lists compare many).
struct SampleTriangle : std::array<std::uint32_t, 3> {
  friend bool operator==(const SampleTriangle& x, const SampleTriangle& y) {
    return x[0] == y[0] && x[1] == y[1] && x[2] == y[2];
  }
};

// Three compare-exchanges (cheaper than a call to std::sort).
inline SampleTriangle sorted_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  if (b < a) std::swap(a, b);
  if (c < b) std::swap(b, c);
  if (b < a) std::swap(a, b);
  return SampleTriangle{a, b, c};
}

struct SampleTriangulation {
  explicit SampleTriangulation(const delaunay::TriangulationOptions& options) : dt(options) {}

  // The scaffold: its points become spheres 0 .. scaffold - 1, before any sample.
  void insert_scaffold(std::span<const WeightedPoint> points) {
    dt.insert_all(points);
    scaffold = static_cast<std::uint32_t>(points.size());
  }
  // A vertex that is a sample (not the infinite, a virtual or a scaffold vertex).
  bool is_sample_vertex(delaunay::VertexId v) const {
    return v.value >= delaunay::RegularTriangulation::kFirstSphereVertex + scaffold;
  }
  // A scaffold point's vertex.
  bool is_scaffold_vertex(delaunay::VertexId v) const {
    return !is_sample_vertex(v) && v.value >= delaunay::RegularTriangulation::kFirstSphereVertex;
  }
  std::uint32_t sample_of(delaunay::VertexId v) const {
    return delaunay::RegularTriangulation::index_of(v) - scaffold;
  }
  delaunay::VertexId vertex_of_sample(std::uint32_t s) const {
    return delaunay::RegularTriangulation::vertex_of(s + scaffold);
  }
  // Whether sample s is a vertex (not redundant).
  bool is_vertex(std::uint32_t s) const {
    return dt.state(s + scaffold) == delaunay::RegularTriangulation::State::kVertex;
  }
  // Facet i of cell c as sorted sample indices; false when a vertex is not a sample.
  bool facet_triangle(delaunay::CellId c, int i, SampleTriangle* t) const {
    const delaunay::Tds3& tds = dt.tds();
    const auto& fv = delaunay::kFacetVertex[static_cast<std::size_t>(i)];
    const delaunay::VertexId x = tds.vertex(c, fv[0]), y = tds.vertex(c, fv[1]),
                             w = tds.vertex(c, fv[2]);
    if (!is_sample_vertex(x) || !is_sample_vertex(y) || !is_sample_vertex(w)) return false;
    *t = sorted_triangle(sample_of(x), sample_of(y), sample_of(w));
    return true;
  }

  delaunay::RegularTriangulation dt;
  std::uint32_t scaffold = 0;
};

}  // namespace skinmesh::mesh
