// SPDX-License-Identifier: MIT
// The front of the sample mesher (thesis Algorithm 4.2, its queue Q): the edges of candidate
// triangles still to look at. Every candidate triangle that is marked or removed puts its
// three edges here (candidate_triangles.hpp); the placement takes them (sample_placement.hpp)
// last in, first out (the thesis leaves the order open; see SamplePlacement::drain_front()).
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "skinmesh/mesh/sample_triangulation.hpp"

namespace skinmesh::mesh::detail {

class FrontEdges {
 public:
  using Edge = std::pair<std::uint32_t, std::uint32_t>;
  void push_edges(const SampleTriangle& t) {
    edges_.emplace_back(t[0], t[1]);
    edges_.emplace_back(t[1], t[2]);
    edges_.emplace_back(t[0], t[2]);
  }
  bool empty() const { return edges_.empty(); }
  std::size_t size() const { return edges_.size(); }
  // The newest edge, removed.
  Edge pop() {
    const Edge e = edges_.back();
    edges_.pop_back();
    return e;
  }

 private:
  std::vector<Edge> edges_;
};

}  // namespace skinmesh::mesh::detail
