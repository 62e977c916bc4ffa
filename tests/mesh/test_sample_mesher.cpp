// SPDX-License-Identifier: MIT
// The epsilon-sampling mesher (thesis Chapter 4) checked independently of the code that made
// each mesh: closed, edge- and vertex-manifold, consistently and outward oriented (the mesh
// topology analysis of mesh_quality), one mesh component per skin component, the Euler
// characteristic of the skin, vertices on the skin, the angle bound, every triangle restricted
// Delaunay (a skin point equidistant from its vertices with no sample nearer, found on the
// line through its circumcentre), no self-intersection (exact), and the same bytes twice.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <vector>

#include "skinmesh/mesh/mesh_io.hpp"
#include "skinmesh/mesh/mesh_quality.hpp"
#include "skinmesh/mesh/sample_mesher.hpp"
#include "skinmesh/skin/molecule_io.hpp"
#include "skinmesh/skin/skin.hpp"
#include "support/skin_inputs.hpp"
#include "support/test_random.hpp"

namespace skinmesh {
namespace {

using mesh::SurfaceMesh;
using skin::Skin;

// Samples within the ball (x, r), brute force over a uniform grid of the mesh vertices.
class VertexGrid {
 public:
  VertexGrid(const SurfaceMesh& m, double cell) : m_(m), inv_(1 / cell) {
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
  const SurfaceMesh& m_;
  double inv_;
  std::unordered_map<long long, std::vector<std::uint32_t>> cells_;
};

void check_mesh(const Skin& sk, const mesh::SampleResult& r, bool exact_intersections) {
  const SurfaceMesh& m = r.mesh;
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
        if (grid.nearest_distance(x.point, dz) >= dz * (1 - 1e-9) - 1e-12) ok = true;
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

mesh::SampleResult mesh_of(const Skin& sk, mesh::SampleOptions o = {}) {
  return mesh::sample_mesh(sk, o);
}

TEST(SampleMesher, OneSphereAndTwoOverlapping) {
  const std::vector<WeightedPoint> one{WeightedPoint::from_radius({1, 2, 3}, 1.5)};
  const Skin a(one, {0.5});
  check_mesh(a, mesh_of(a), true);
  const std::vector<WeightedPoint> two{WeightedPoint::from_radius({0, 0, 0}, 1),
                                       WeightedPoint::from_radius({1.5, 0, 0}, 1)};
  const Skin b(two, {0.5});
  check_mesh(b, mesh_of(b), true);
}

TEST(SampleMesher, TorusRingAndCubeCorners) {
  std::vector<WeightedPoint> ring;
  for (int k = 0; k < 12; ++k) {
    const double ang = 2 * M_PI * k / 12;
    ring.push_back(WeightedPoint::from_radius({3 * std::cos(ang), 3 * std::sin(ang), 0}, 1.0));
  }
  const Skin r(ring, {0.5});
  check_mesh(r, mesh_of(r), true);
  const Skin c(test::cube_corners(0.75), {0.5});
  const auto res = mesh_of(c);
  check_mesh(c, res, true);
  // --cavities: the cube corners' skin has an outer component and a cavity; each alone is a
  // sphere (the samples differ from the joint run: each component is sampled on its own).
  for (const mesh::Cavities which : {mesh::Cavities::kRemove, mesh::Cavities::kOnly}) {
    mesh::SampleOptions o;
    o.cavities = which;
    const auto part = mesh_of(c, o);
    const auto pt = mesh::analyse_topology(part.mesh);
    EXPECT_EQ(pt.components, 1u);
    EXPECT_EQ(pt.euler, 2);
    EXPECT_TRUE(pt.closed && pt.oriented && pt.edge_manifold && pt.vertex_manifold);
    const bool want_cavity = which == mesh::Cavities::kOnly;
    for (const std::uint32_t k : part.mesh.component) {
      EXPECT_EQ(c.components()[k].kind == skin::SkinComponent::Kind::kCavity, want_cavity);
    }
  }
}

TEST(SampleMesher, RandomSpheres) {
  test::Rng rng;
  for (int config = 0; config < 3; ++config) {
    std::vector<WeightedPoint> sp;
    const int n = rng.uniform_int(15, 30);
    for (int i = 0; i < n; ++i) {
      sp.push_back(
          WeightedPoint::from_radius(test::uniform_point(rng, 0, 6), rng.uniform(0.8, 1.4)));
    }
    const Skin sk(sp, {0.5});
    if (!sk.singular_points().empty()) continue;
    const auto r = mesh_of(sk);
    std::cerr << n << " spheres: " << r.mesh.triangle_count() << " triangles\n";
    check_mesh(sk, r, false);
  }
}

TEST(SampleMesher, SameInputSameBytes) {
  const Skin sk(test::cube_corners(0.6), {0.5});
  const auto a = mesh_of(sk), b = mesh_of(sk);
  EXPECT_EQ(mesh::encode_mesh(a.mesh, mesh::MeshFormat::kPly),
            mesh::encode_mesh(b.mesh, mesh::MeshFormat::kPly));
}

TEST(SampleMesher, ParametersAreChecked) {
  const std::vector<WeightedPoint> one{WeightedPoint::from_radius({0, 0, 0}, 1)};
  const Skin sk(one, {0.5});
  mesh::SampleOptions o;
  o.epsilon = 0.3;
  EXPECT_THROW(mesh::sample_mesh(sk, o), std::invalid_argument);
  o.epsilon = 0.18;
  o.gamma = 0.16;  // > 0.18 / 1.18
  EXPECT_THROW(mesh::sample_mesh(sk, o), std::invalid_argument);
  EXPECT_NEAR(mesh::angle_bound_deg(0.15, 0.18), 19.98, 0.005);
}

TEST(SampleMesher, SmallMolecule) {
  const char* path = "/usr/share/pymol/data/demo/pept.pdb";
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) GTEST_SKIP() << path << " absent (pymol-data)";
  const Skin sk(skin::read_spheres_file(path, {}), {0.5});
  check_mesh(sk, mesh_of(sk), true);
}

}  // namespace
}  // namespace skinmesh
