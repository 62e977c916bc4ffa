// SPDX-License-Identifier: MIT
// Private representation of the mixed complex (skin.hpp): per simplex its orthosphere, its
// facets and its cofaces with their link spheres, a grid of start cells for the walk, and the
// per-thread caches of the queries (the contract in skin.hpp's opening comment).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <span>
#include <vector>

#include "skinmesh/base/large_array.hpp"
#include "skinmesh/skin/skin.hpp"

namespace skinmesh::skin {

struct Skin::Impl {
  // The affine frame of a Delaunay simplex: its first centre v0, edge vectors e_k = v_k - v0
  // and their dual basis (the gradients of the barycentric coordinates 1..d within the flat),
  // so that P_delta v = sum_k (e_k . v) dual_k.
  struct Frame {
    int dim = 0;
    Point3 v0, z;
    double w = 0;
    Vec3 edge[3], dual[3];
    Vec3 delta_part(Vec3 v) const;
  };
  struct LineWalk;  // a segment or ray through the mixed cells (skin_lines.cpp)

  struct Link {
    std::uint32_t cell;  // coface index (dimension + 1)
    std::uint32_t link;  // the sphere it adds
  };
  // Arrays with an entry per simplex are in huge pages (large_array.hpp: the first touch of
  // fresh 4 kB pages is costly at this size).
  template <class T>
  using Array = base::LargeVector<T>;
  struct Cofaces {
    Array<std::uint32_t> offset;
    Array<Link> entry;
  };

  std::array<Array<Point3>, 4> centre;  // z_X
  std::array<Array<double>, 4> weight;  // w_X
  // faces[d][(d+1) i + k]: the facet of simplex i opposite its k-th vertex (d >= 1).
  std::array<Array<std::uint32_t>, 4> faces;
  std::array<Cofaces, 3> cofaces;  // by dimension 0..2
  std::vector<std::uint32_t> vertex_of_sphere;
  double tol = 0;

  // Start cells: a vertex cell per bucket of a uniform grid over the centres.
  std::vector<std::uint32_t> grid;
  int grid_n = 0;
  Point3 grid_lo;
  double grid_inv_h = 0;
  std::size_t bucket(const Point3& p) const;

  mutable std::atomic<std::size_t> n_locate{0}, n_steps{0}, n_stochastic{0}, n_brute{0};

  // A number no other Skin of the process has: the key of the per-thread frame cache.
  const std::uint64_t id = next_id();
  static std::uint64_t next_id() {
    static std::atomic<std::uint64_t> counter{0};
    return ++counter;
  }

  // The frame of cell c. The last one built on this thread is kept, and the reference is
  // into that cache: valid until this thread asks for another cell's frame. A line walk asks
  // for the same cell's frame for its faces, its quadric and the polishing of each root (3 to
  // 5 times), and building one reads the simplex's spheres (cache misses).
  const Frame& frame(const Skin& skin, MixedCell c) const;
  Frame build_frame(const Skin& skin, MixedCell c) const;

  // The half-spaces of mu_X, facets first: computed, and from the per-thread cache of the
  // last cells asked for. The span is into that cache: valid until this thread's next call
  // of planes() (of any Skin), so nothing that asks for planes may run while it is read.
  void compute_planes(const Skin& skin, MixedCell c, std::vector<CellPlane>& out) const;
  std::span<const CellPlane> planes(const Skin& skin, MixedCell c) const;
  // Calls fn(plane) for each half-space of mu_X, facets first, until fn returns false
  // (defined in skin.cpp, its only user).
  template <class F>
  void for_each_plane(const Skin& skin, MixedCell c, F&& fn) const;
};

}  // namespace skinmesh::skin
