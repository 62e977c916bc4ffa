// SPDX-License-Identifier: MIT
// The independent checks of an epsilon-sampling mesh (thesis Chapter 4), shared by the mesher's
// suites: closed, edge- and vertex-manifold, consistently and outward oriented (the mesh
// topology analysis of mesh_quality), one mesh component per skin component, the Euler
// characteristic of the skin, vertices on the skin, the angle bound, every triangle restricted
// Delaunay (a skin point equidistant from its vertices with no sample nearer, found on the
// line through its circumcentre), and no self-intersection (exact, when asked and the mesh has
// at most 20000 triangles).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "skinmesh/kernel/types.hpp"
#include "skinmesh/mesh/mesh_quality.hpp"
#include "skinmesh/mesh/sample_mesher.hpp"
#include "skinmesh/mesh/surface_mesh.hpp"
#include "skinmesh/skin/skin.hpp"

namespace skinmesh::test {

// Samples within the ball (x, r), brute force over a uniform grid of the mesh vertices.
class VertexGrid {
 public:
  VertexGrid(const mesh::SurfaceMesh& m, double cell) : m_(m), inv_(1 / cell) {
    for (std::uint32_t i = 0; i < m.positions.size(); ++i) cells_[key(m.positions[i])].push_back(i);
  }
  double nearest_distance(const Point3& x, double r) const {
    double best = std::numeric_limits<double>::infinity();
    const auto c = coords(x);
    const auto k = static_cast<long>(std::ceil(r * inv_));
    for (long i = -k; i <= k; ++i)
      for (long j = -k; j <= k; ++j)
        for (long l = -k; l <= k; ++l) {
          const auto it = cells_.find(pack({c[0] + i, c[1] + j, c[2] + l}));
          if (it == cells_.end()) continue;
          for (const std::uint32_t v : it->second) best = std::min(best, norm(m_.positions[v] - x));
        }
    return best;
  }
  // Exactly nearest_distance(x, r) >= d (the same cells, the same distances, false when d is
  // NaN), but the cells are visited in rings of growing Chebyshev radius around the cell of x
  // and the search stops at the first vertex nearer than d: a crossing far across a cavity
  // has a sample right beside it, and the full search of the ball of radius r would look at
  // (2r / cell)^3 cells for nothing.
  bool none_nearer(const Point3& x, double r, double d) const {
    if (std::isnan(d)) return false;
    const auto c = coords(x);
    const auto k = static_cast<long>(std::ceil(r * inv_));
    for (long s = 0; s <= k; ++s) {
      for (long i = -s; i <= s; ++i)
        for (long j = -s; j <= s; ++j) {
          const bool side = std::abs(i) == s || std::abs(j) == s;
          for (long l = -s; l <= s; l += side || s == 0 ? 1 : 2 * s) {
            const auto it = cells_.find(pack({c[0] + i, c[1] + j, c[2] + l}));
            if (it == cells_.end()) continue;
            for (const std::uint32_t v : it->second) {
              if (norm(m_.positions[v] - x) < d) return false;
            }
          }
        }
    }
    return true;
  }

 private:
  std::array<long, 3> coords(const Point3& p) const {
    return {std::lround(std::floor(p.x * inv_)), std::lround(std::floor(p.y * inv_)),
            std::lround(std::floor(p.z * inv_))};
  }
  static long long pack(const std::array<long, 3>& c) {
    return (c[0] + (1 << 20)) | (static_cast<long long>(c[1] + (1 << 20)) << 21) |
           (static_cast<long long>(c[2] + (1 << 20)) << 42);
  }
  long long key(const Point3& p) const { return pack(coords(p)); }
  const mesh::SurfaceMesh& m_;
  double inv_;
  std::unordered_map<long long, std::vector<std::uint32_t>> cells_;
};

inline void check_mesh(const skin::Skin& sk, const mesh::SampleResult& r,
                       bool exact_intersections) {
  const mesh::SurfaceMesh& m = r.mesh;
  ASSERT_GT(m.triangle_count(), 0u);
  m.validate();
  const mesh::MeshTopology topo = mesh::analyse_topology(m);
  EXPECT_TRUE(topo.closed) << topo.problem;
  EXPECT_TRUE(topo.edge_manifold) << topo.problem;
  EXPECT_TRUE(topo.vertex_manifold) << topo.problem;
  EXPECT_TRUE(topo.oriented) << topo.problem;
  EXPECT_EQ(topo.isolated_vertices, 0u);
  const auto& t = sk.dual_topology();
  EXPECT_EQ(topo.components, static_cast<std::size_t>(t.betti[0] + t.betti[2]));
  EXPECT_EQ(topo.euler, 2 * sk.dual_complex().euler());
  EXPECT_GT(mesh::orientation_volume(m), 0);  // outward overall
  // Vertices on the skin.
  for (std::size_t i = 0; i < m.vertex_count(); ++i) {
    const double rho = m.rho[i];
    EXPECT_LE(std::abs(sk.value(m.positions[i])), 1e-9 * rho * rho);
  }
  // The angle bound.
  EXPECT_GE(mesh::min_angle_deg(m), r.angle_bound_deg);
  // Restricted Delaunay: on the line through the circumcentre o along the triangle's normal
  // there is a skin point z with |z - a| = |z - b| = |z - c| and no vertex nearer to z. (The
  // whole Voronoi edge lies on that line; a crossing outside the edge would have a nearer
  // sample, so finding one with none nearer certifies the triangle.)
  double rho_max = 0;
  for (const double rho : m.rho) rho_max = std::max(rho_max, rho);
  const VertexGrid grid(m, 0.3 * rho_max);
  std::size_t certified = 0;
  for (const auto& f : m.triangles) {
    const Point3 &a = m.positions[f[0]], &b = m.positions[f[1]], &c = m.positions[f[2]];
    const Vec3 ab = b - a, ac = c - a, n = cross(ab, ac);
    const Point3 o = a + (squared_norm(ab) * cross(ac, n) + squared_norm(ac) * cross(n, ab)) /
                             (2 * squared_norm(n));
    const double R = norm(o - a);
    bool ok = false;
    for (const Vec3 dir : {n, -1.0 * n}) {
      for (const auto& x : sk.intersect_ray(o, dir, 2)) {
        const double dz = norm(x.point - a);
        if (grid.none_nearer(x.point, dz, dz * (1 - 1e-9) - 1e-12)) ok = true;
      }
    }
    EXPECT_TRUE(ok) << "triangle " << f[0] << " " << f[1] << " " << f[2] << " R " << R;
    certified += ok ? 1 : 0;
  }
  EXPECT_EQ(certified, m.triangle_count());
  if (exact_intersections && m.triangle_count() <= 20000) {
    EXPECT_TRUE(mesh::find_self_intersections(m).empty());
  }
}

inline mesh::SampleResult mesh_of(const skin::Skin& sk, mesh::SampleOptions o = {}) {
  return mesh::sample_mesh(sk, o);
}

}  // namespace skinmesh::test
