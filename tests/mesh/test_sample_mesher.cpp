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

#include "mesh/mesh_checks.hpp"
#include "skinmesh/mesh/mesh_io.hpp"
#include "skinmesh/mesh/mesh_quality.hpp"
#include "skinmesh/mesh/sample_mesher.hpp"
#include "skinmesh/skin/molecule_io.hpp"
#include "skinmesh/skin/skin.hpp"
#include "support/skin_inputs.hpp"
#include "support/test_random.hpp"

namespace skinmesh {
namespace {

using skin::Skin;

using test::check_mesh;
using test::mesh_of;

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

// The scaffold (SampleOptions::scaffold, on by default) and the plain run both give
// certified meshes; the scaffold is really used on these inputs (and not repeated away).
TEST(SampleMesher, WithAndWithoutScaffold) {
  test::Rng rng;
  std::vector<std::vector<WeightedPoint>> inputs{test::cube_corners(0.75)};
  for (int config = 0; config < 2; ++config) {
    std::vector<WeightedPoint> sp;
    for (int i = 0; i < 25; ++i) {
      sp.push_back(
          WeightedPoint::from_radius(test::uniform_point(rng, 0, 6), rng.uniform(0.8, 1.4)));
    }
    inputs.push_back(sp);
  }
  for (const auto& in : inputs) {
    const Skin sk(in, {0.5});
    if (!sk.singular_points().empty()) continue;
    for (const bool scaffold : {true, false}) {
      mesh::SampleOptions o;
      o.scaffold = scaffold;
      const auto r = mesh_of(sk, o);
      EXPECT_EQ(r.stats.scaffold > 0, scaffold);
      EXPECT_EQ(r.stats.scaffold_outer > 0, scaffold);  // points outside the body too
      EXPECT_FALSE(r.stats.scaffold_rerun);
      EXPECT_EQ(r.stats.scaffold_cuts, 0u);
      check_mesh(sk, r, true);
    }
  }
}

// A scaffold that reaches the samples' tests is noticed (scaffold_cuts), and the run repeated
// without it; the result is certified like any other.
void expect_repeated_without_scaffold(const Skin& sk, const mesh::SampleOptions& o) {
  const auto r = mesh_of(sk, o);
  EXPECT_GT(r.stats.scaffold_cuts, 0u);
  EXPECT_TRUE(r.stats.scaffold_rerun);
  EXPECT_EQ(r.stats.scaffold, 0u);  // the result is the plain run's
  check_mesh(sk, r, true);
}

// Small spheres on a big one's surface, all taken into the scaffold (scaffold_min_radius 0):
// their centres lie about 0.2 inside the body where the big sphere's patch has rho 1.41, so
// their Voronoi cells reach the samples' tests. The run notices (scaffold_cuts) and is
// repeated without the scaffold; the result is certified like any other.
TEST(SampleMesher, ScaffoldNearTheSkinIsNoticedAndTheRunRepeated) {
  std::vector<WeightedPoint> in{WeightedPoint::from_radius({0, 0, 0}, 2)};
  for (const Vec3 d : {Vec3{1, 0, 0}, Vec3{-1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, -1, 0}, Vec3{0, 0, 1},
                       Vec3{0, 0, -1}}) {
    in.push_back(WeightedPoint::from_radius(Point3{0, 0, 0} + 1.45 * d, 0.3));
  }
  const Skin sk(in, {0.5});
  ASSERT_TRUE(sk.singular_points().empty());
  mesh::SampleOptions o;
  o.scaffold_min_radius = 0;
  expect_repeated_without_scaffold(sk, o);
  // With the default threshold only the big sphere qualifies: too few for a scaffold.
  const auto d = mesh_of(sk);
  EXPECT_EQ(d.stats.scaffold, 0u);
  EXPECT_FALSE(d.stats.scaffold_rerun);
  check_mesh(sk, d, true);
}

// Outer scaffold points put right outside the spheres (outer_scaffold_distance 1/100 of the
// largest radius, where the default is 1/2) come within reach of the samples' tests: the run
// notices and is repeated without the scaffold, and the result is certified like any other.
TEST(SampleMesher, OuterScaffoldNearTheSkinIsNoticedAndTheRunRepeated) {
  test::Rng rng;
  std::vector<WeightedPoint> in;
  for (int i = 0; i < 25; ++i)
    in.push_back(WeightedPoint::from_radius(test::uniform_point(rng, 0, 6), rng.uniform(0.8, 1.4)));
  const Skin sk(in, {0.5});
  ASSERT_TRUE(sk.singular_points().empty());
  mesh::SampleOptions o;
  o.outer_scaffold_distance = 0.01;
  expect_repeated_without_scaffold(sk, o);
  // Without outer points the same input keeps its scaffold of centres.
  o.outer_scaffold_distance = 0;
  const auto c = mesh_of(sk, o);
  EXPECT_GT(c.stats.scaffold, 0u);
  EXPECT_EQ(c.stats.scaffold_outer, 0u);
  EXPECT_FALSE(c.stats.scaffold_rerun);
  check_mesh(sk, c, true);
}

// The scaffold rule is local: one sphere four times larger than the rest, far from them,
// leaves the small spheres' centres in the scaffold (a rule of 3/4 of the largest radius
// would take none, and the grid of the gamma-balls sized by that sphere made the run ten
// times slower per triangle). The mesh is certified as always.
TEST(SampleMesher, ScaffoldRuleIsLocalToEachSphere) {
  test::Rng rng;
  std::vector<WeightedPoint> in{WeightedPoint::from_radius({-30, 0, 0}, 5)};
  for (int i = 0; i < 25; ++i)
    in.push_back(WeightedPoint::from_radius(test::uniform_point(rng, 0, 6), rng.uniform(0.8, 1.2)));
  const Skin sk(in, {0.5});
  ASSERT_TRUE(sk.singular_points().empty());
  const auto r = mesh_of(sk);
  EXPECT_GE(r.stats.scaffold - r.stats.scaffold_outer, 10u);  // radius >= 0.9: about 19
  EXPECT_FALSE(r.stats.scaffold_rerun);
  EXPECT_EQ(r.stats.scaffold_cuts, 0u);
  check_mesh(sk, r, true);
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
