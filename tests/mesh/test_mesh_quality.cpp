// SPDX-License-Identifier: MIT
// Quality, topology, self-intersections and volume of surface meshes, each checked against a
// property that does not depend on the implementation:
//   * angles: triangles whose angles are known by construction; the three angles sum to 180;
//   * topology: Euler characteristics of solids, tori and disks, the flags of hand-made
//     non-manifold and mis-oriented meshes;
//   * intersections: an exact oracle of our own, written by a different route
//     (tests/kernel/triangle_oracle.hpp: whether a linear program "x >= 0, A x = b" is
//     feasible, in exact rational arithmetic) -- convex-hull membership for pairs sharing no
//     vertex, cone intersections at a shared vertex, half-plane overlap at a shared edge -- on
//     small integer coordinates where degeneracies abound, plus near-touching cases 1e-15 apart
//     (the bare triangle predicate is tested in tests/kernel/test_triangle_intersection.cpp);
//   * volume: the cube's exact volume, the sphere's and the torus's analytic ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include "kernel/triangle_oracle.hpp"
#include "mesh/mesh_shapes.hpp"
#include "skinmesh/kernel/triangle_intersection.hpp"
#include "skinmesh/mesh/mesh_quality.hpp"
#include "support/test_random.hpp"

namespace skinmesh {
namespace {

using mesh::AngleHistogram;
using mesh::MeshTopology;
using mesh::SelfIntersection;
using mesh::SurfaceMesh;
using test::oracle_cones_meet;
using test::oracle_half_planes_meet;
using test::oracle_meet;
using test::Tri;

SurfaceMesh single(const Point3& a, const Point3& b, const Point3& c) {
  SurfaceMesh m;
  m.positions = {a, b, c};
  m.triangles = {Tri{0, 1, 2}};
  return m;
}

// =============================================================================================
// Angles
// =============================================================================================

TEST(MeshQuality, EquilateralTriangleHasSixtyDegrees) {
  const double h = std::sqrt(3.0) / 2;
  const SurfaceMesh m = single({0, 0, 0}, {1, 0, 0}, {0.5, h, 0});
  EXPECT_NEAR(mesh::min_angle_deg(m), 60, 1e-12);
  const AngleHistogram hist = mesh::angle_histogram(m);
  EXPECT_EQ(hist.bins, (std::array<std::size_t, 4>{0, 0, 0, 1}));
  for (const double a : mesh::triangle_angles_deg({0, 0, 0}, {1, 0, 0}, {0.5, h, 0})) {
    EXPECT_NEAR(a, 60, 1e-12);
  }
}

TEST(MeshQuality, RightTriangleWithTenDegrees) {
  // Right angle at the origin, 10 degrees at (1, 0, 0), 80 at the third corner.
  const double t = std::tan(10 * std::numbers::pi / 180);
  const auto angles = mesh::triangle_angles_deg({0, 0, 0}, {1, 0, 0}, {0, t, 0});
  EXPECT_NEAR(angles[0], 90, 1e-12);
  EXPECT_NEAR(angles[1], 10, 1e-12);
  EXPECT_NEAR(angles[2], 80, 1e-12);
  const SurfaceMesh m = single({0, 0, 0}, {1, 0, 0}, {0, t, 0});
  EXPECT_NEAR(mesh::min_angle_deg(m), 10, 1e-12);
  EXPECT_EQ(mesh::angle_histogram(m).bins[0], 1u);
}

TEST(MeshQuality, NeedlesCapsAndDegenerateTriangles) {
  // A needle: angles ~ 1e-10 degrees, computed without cancellation.
  const double eps = 1e-12;
  const auto needle = mesh::triangle_angles_deg({0, 0, 0}, {1, 0, 0}, {0.5, eps, 0});
  EXPECT_NEAR(needle[0], std::atan(2 * eps) * 180 / std::numbers::pi, 1e-22);
  EXPECT_NEAR(needle[0] + needle[1] + needle[2], 180, 1e-10);
  // A cap: one angle near 180.
  const auto cap = mesh::triangle_angles_deg({0, 0, 0}, {2, 0, 0}, {1, eps, 0});
  EXPECT_NEAR(cap[2], 180 - 2 * std::atan(eps) * 180 / std::numbers::pi, 1e-10);
  // Collinear and coincident corners.
  const auto line = mesh::triangle_angles_deg({0, 0, 0}, {1, 1, 1}, {3, 3, 3});
  EXPECT_EQ(line[0], 0);
  EXPECT_EQ(line[2], 0);
  EXPECT_NEAR(line[1], 180, 1e-12);
  EXPECT_EQ(mesh::triangle_min_angle_deg({1, 2, 3}, {1, 2, 3}, {4, 5, 6}), 0);
}

TEST(MeshQuality, AnglesSumTo180AndHistogramCountsEveryTriangle) {
  test::Rng rng;
  SurfaceMesh m;
  for (std::uint32_t t = 0; t < 500; ++t) {
    for (int k = 0; k < 3; ++k) m.positions.push_back(test::uniform_point(rng, -1, 1));
    m.triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
  }
  for (const auto& t : m.triangles) {
    const auto a =
        mesh::triangle_angles_deg(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]);
    EXPECT_NEAR(a[0] + a[1] + a[2], 180, 1e-9);
    EXPECT_LE(std::min({a[0], a[1], a[2]}), 60 + 1e-9);
  }
  const AngleHistogram h = mesh::angle_histogram(m);
  EXPECT_EQ(h.total(), m.triangle_count());
  // Each bin holds exactly the triangles whose minimum angle lies in it.
  std::array<std::size_t, 4> expect{};
  for (const auto& t : m.triangles) {
    const double a =
        mesh::triangle_min_angle_deg(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]);
    ++expect[a < 20 ? 0 : a < 30 ? 1 : a < 50 ? 2 : 3];
  }
  EXPECT_EQ(h.bins, expect);
  const SurfaceMesh sphere = test::icosphere(3);
  EXPECT_EQ(mesh::angle_histogram(sphere).total(), sphere.triangle_count());
  EXPECT_GT(mesh::min_angle_deg(sphere), 50);  // subdivided icospheres are nearly equilateral
}

TEST(MeshQuality, HistogramBinEdges) {
  EXPECT_EQ(AngleHistogram::bin_of(0), 0u);
  EXPECT_EQ(AngleHistogram::bin_of(std::nextafter(20.0, 0.0)), 0u);
  EXPECT_EQ(AngleHistogram::bin_of(20), 1u);
  EXPECT_EQ(AngleHistogram::bin_of(30), 2u);
  EXPECT_EQ(AngleHistogram::bin_of(49.999), 2u);
  EXPECT_EQ(AngleHistogram::bin_of(50), 3u);
  EXPECT_EQ(AngleHistogram::bin_of(60), 3u);
  EXPECT_EQ(AngleHistogram::bin_of(60.0000001), 3u);  // rounding above 60
  EXPECT_EQ(AngleHistogram::bin_of(std::numeric_limits<double>::quiet_NaN()), 0u);
}

TEST(MeshQuality, EmptyMeshAndBadIndices) {
  const SurfaceMesh empty;
  EXPECT_TRUE(std::isnan(mesh::min_angle_deg(empty)));
  EXPECT_EQ(mesh::angle_histogram(empty).total(), 0u);
  SurfaceMesh bad = test::tetrahedron();
  bad.triangles[1][2] = 9;
  EXPECT_THROW(mesh::min_angle_deg(bad), std::invalid_argument);
  EXPECT_THROW(mesh::analyse_topology(bad), std::invalid_argument);
  EXPECT_THROW(mesh::find_self_intersections(bad), std::invalid_argument);
  EXPECT_THROW(mesh::orientation_volume(bad), std::invalid_argument);
  SurfaceMesh nan = test::tetrahedron();
  nan.positions[0].x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(mesh::find_self_intersections(nan), std::invalid_argument);
}

// =============================================================================================
// Topology
// =============================================================================================

void expect_closed_surface(const SurfaceMesh& m, long long euler, std::size_t components) {
  const MeshTopology t = mesh::analyse_topology(m);
  EXPECT_EQ(t.vertices, m.vertex_count());
  EXPECT_EQ(t.triangles, m.triangle_count());
  EXPECT_EQ(2 * t.edges, 3 * t.triangles);  // closed: every edge in two triangles
  EXPECT_EQ(t.euler, euler);
  EXPECT_EQ(t.components, components);
  EXPECT_TRUE(t.closed);
  EXPECT_TRUE(t.edge_manifold);
  EXPECT_TRUE(t.vertex_manifold);
  EXPECT_TRUE(t.oriented);
  EXPECT_TRUE(t.closed_oriented_manifold());
  EXPECT_EQ(t.problem, "");
  EXPECT_EQ(t.boundary_edges, 0u);
  EXPECT_EQ(std::accumulate(t.component_euler.begin(), t.component_euler.end(), 0LL), euler);
}

TEST(MeshTopology, PlatonicSolidsAndIcospheresAreSpheres) {
  expect_closed_surface(test::tetrahedron(), 2, 1);
  expect_closed_surface(test::octahedron(), 2, 1);
  expect_closed_surface(test::cube(), 2, 1);
  for (int level = 0; level <= 3; ++level) {
    const SurfaceMesh s = test::icosphere(level);
    EXPECT_EQ(s.triangle_count(), 20u << (2 * level));
    expect_closed_surface(s, 2, 1);
  }
}

TEST(MeshTopology, TorusHasEulerZero) {
  expect_closed_surface(test::torus(24, 12, 2, 0.5), 0, 1);
  expect_closed_surface(test::torus(3, 3, 2, 0.5), 0, 1);  // the smallest grid torus
}

TEST(MeshTopology, TwoSpheresAndASphereWithATorus) {
  const SurfaceMesh two = test::merged(test::icosphere(1), test::icosphere(2, 1, {5, 0, 0}));
  expect_closed_surface(two, 4, 2);
  const MeshTopology t = mesh::analyse_topology(two);
  EXPECT_EQ(t.component_euler, (std::vector<long long>{2, 2}));
  for (std::size_t i = 0; i < two.triangle_count(); ++i) {
    EXPECT_EQ(t.triangle_component[i], i < 80 ? 0u : 1u);
  }
  const SurfaceMesh mixed = test::merged(test::torus(8, 6, 2, 0.5), test::cube());
  expect_closed_surface(mixed, 2, 2);
  EXPECT_EQ(mesh::analyse_topology(mixed).component_euler, (std::vector<long long>{0, 2}));
}

TEST(MeshTopology, FlippedTriangleIsNotOriented) {
  SurfaceMesh s = test::icosphere(2);
  std::swap(s.triangles[17][0], s.triangles[17][1]);
  const MeshTopology t = mesh::analyse_topology(s);
  EXPECT_TRUE(t.closed);
  EXPECT_TRUE(t.edge_manifold);
  EXPECT_TRUE(t.vertex_manifold);
  EXPECT_FALSE(t.oriented);
  EXPECT_EQ(t.euler, 2);
  EXPECT_NE(t.problem.find("17"), std::string::npos) << t.problem;
  EXPECT_NE(t.problem.find("orientation"), std::string::npos) << t.problem;
  // Reversing every triangle is again oriented (inward).
  for (auto& tri : s.triangles) std::swap(tri[0], tri[1]);
  EXPECT_FALSE(mesh::analyse_topology(s).oriented);
  std::swap(s.triangles[17][0], s.triangles[17][1]);
  EXPECT_TRUE(mesh::analyse_topology(s).oriented);
}

TEST(MeshTopology, BowTieIsNotVertexManifold) {
  const SurfaceMesh m = test::bow_tie();
  const MeshTopology t = mesh::analyse_topology(m);
  EXPECT_TRUE(t.closed);
  EXPECT_TRUE(t.edge_manifold);
  EXPECT_FALSE(t.vertex_manifold);
  EXPECT_TRUE(t.oriented);
  EXPECT_EQ(t.components, 2u);  // edge-connected components
  EXPECT_EQ(t.vertices, 7u);
  EXPECT_EQ(t.edges, 12u);
  EXPECT_EQ(t.euler, 3);
  EXPECT_EQ(t.component_euler, (std::vector<long long>{2, 2}));  // vertex 0 counted in both
  EXPECT_NE(t.problem.find("vertex 0"), std::string::npos) << t.problem;
  EXPECT_NE(t.problem.find("2 fans"), std::string::npos) << t.problem;
  EXPECT_FALSE(t.closed_oriented_manifold());
}

TEST(MeshTopology, ThreeTrianglesOnOneEdge) {
  const MeshTopology t = mesh::analyse_topology(test::book_of_three());
  EXPECT_FALSE(t.edge_manifold);
  EXPECT_FALSE(t.vertex_manifold);  // implied
  EXPECT_FALSE(t.closed);
  EXPECT_FALSE(t.oriented);  // two of the three run the same way along the edge
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.edges, 7u);
  EXPECT_EQ(t.euler, 5 - 7 + 3);
  EXPECT_EQ(t.problem, "edge (0,1) is in 3 triangles");
}

TEST(MeshTopology, OpenDiskIsNotClosed) {
  const SurfaceMesh d = test::disk(7);
  const MeshTopology t = mesh::analyse_topology(d);
  EXPECT_FALSE(t.closed);
  EXPECT_TRUE(t.edge_manifold);
  EXPECT_TRUE(t.vertex_manifold);  // boundary vertices: one fan each (a path)
  EXPECT_TRUE(t.oriented);
  EXPECT_EQ(t.euler, 1);
  EXPECT_EQ(t.boundary_edges, 7u);
  EXPECT_EQ(t.components, 1u);
  EXPECT_NE(t.problem.find("boundary"), std::string::npos) << t.problem;
  // A sphere with one triangle removed is a disk too.
  SurfaceMesh s = test::icosphere(1);
  s.triangles.erase(s.triangles.begin() + 5);
  const MeshTopology u = mesh::analyse_topology(s);
  EXPECT_EQ(u.euler, 1);
  EXPECT_EQ(u.boundary_edges, 3u);
  EXPECT_TRUE(u.vertex_manifold && u.oriented && !u.closed);
}

TEST(MeshTopology, TwoDisksAtOneVertexAreTwoFans) {
  // Two fans around the centre: the centre's link is two cycles... here two paths.
  SurfaceMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  m.triangles = {Tri{0, 1, 2}, Tri{0, 3, 4}};
  const MeshTopology t = mesh::analyse_topology(m);
  EXPECT_FALSE(t.vertex_manifold);
  EXPECT_TRUE(t.edge_manifold);
  EXPECT_EQ(t.components, 2u);
  EXPECT_EQ(t.euler, 5 - 6 + 2);
}

// Vertices of many triangles take the sorting path of the fan check (more than 16), few the
// scanning path: the same verdicts either side of the threshold.
TEST(MeshTopology, FanCheckOnVerticesOfFewAndManyTriangles) {
  for (const std::uint32_t k : {3u, 15u, 16u, 17u, 40u}) {
    const SurfaceMesh d = test::disk(k);
    const MeshTopology one = mesh::analyse_topology(d);
    EXPECT_TRUE(one.vertex_manifold) << k;  // the centre: one fan
    EXPECT_EQ(one.euler, 1) << k;
    // Two disks sharing their centre (the second's rim shifted): two fans at the centre.
    SurfaceMesh two = test::merged(d, d);
    const auto shift = static_cast<std::uint32_t>(d.positions.size());
    for (std::size_t t = d.triangles.size(); t < two.triangles.size(); ++t) {
      for (auto& v : two.triangles[t]) v = v == shift ? 0 : v;
    }
    const MeshTopology t2 = mesh::analyse_topology(two);
    EXPECT_FALSE(t2.vertex_manifold) << k;
    EXPECT_TRUE(t2.edge_manifold) << k;
    EXPECT_NE(t2.problem.find("vertex 0: its " + std::to_string(2 * k) + " triangles form 2 fans"),
              std::string::npos)
        << k << ": " << t2.problem;
    // Three triangles on one spoke of the disk: the centre's link branches.
    SurfaceMesh book = d;
    book.positions.push_back({0.5, 0.5, 1});
    book.triangles.push_back({0, 1, static_cast<std::uint32_t>(book.positions.size() - 1)});
    const MeshTopology t3 = mesh::analyse_topology(book);
    EXPECT_FALSE(t3.vertex_manifold) << k;
    EXPECT_FALSE(t3.edge_manifold) << k;
  }
  // A closed surface whose two poles have 24 triangles each.
  SurfaceMesh bi;
  bi.positions = {{0, 0, 1}, {0, 0, -1}};
  const std::uint32_t n = 24;
  for (std::uint32_t i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    bi.positions.push_back({std::cos(a), std::sin(a), 0});
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t p = 2 + i, q = 2 + (i + 1) % n;
    bi.triangles.push_back({0, p, q});
    bi.triangles.push_back({1, q, p});
  }
  const MeshTopology tb = mesh::analyse_topology(bi);
  EXPECT_TRUE(tb.closed_oriented_manifold()) << tb.problem;
  EXPECT_EQ(tb.euler, 2);
}

TEST(MeshTopology, IsolatedVerticesAreReportedNotCounted) {
  SurfaceMesh m = test::octahedron();
  m.positions.push_back({7, 7, 7});
  m.positions.push_back({8, 8, 8});
  const MeshTopology t = mesh::analyse_topology(m);
  EXPECT_EQ(t.euler, 2);
  EXPECT_EQ(t.vertices, 6u);
  EXPECT_EQ(t.isolated_vertices, 2u);
  EXPECT_TRUE(t.closed_oriented_manifold());
  EXPECT_NE(t.problem.find("vertex 6 is used by no triangle"), std::string::npos) << t.problem;
}

TEST(MeshTopology, DuplicatedTriangles) {
  // The same triangle twice, opposite orientations: a closed two-triangle "pillow".
  SurfaceMesh m = single({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  m.triangles.push_back({0, 2, 1});
  const MeshTopology t = mesh::analyse_topology(m);
  EXPECT_TRUE(t.closed && t.oriented && t.vertex_manifold);
  EXPECT_EQ(t.euler, 2);
  // Same orientation twice: not oriented.
  m.triangles[1] = {1, 2, 0};
  EXPECT_FALSE(mesh::analyse_topology(m).oriented);
}

TEST(MeshTopology, EmptyMesh) {
  const MeshTopology t = mesh::analyse_topology(SurfaceMesh{});
  EXPECT_EQ(t.euler, 0);
  EXPECT_EQ(t.components, 0u);
  EXPECT_TRUE(t.closed && t.edge_manifold && t.vertex_manifold && t.oriented);
  EXPECT_EQ(t.problem, "");
}

// =============================================================================================
// The oracle for pairs of mesh triangles
// =============================================================================================

bool proper(const Point3& a, const Point3& b, const Point3& c) {
  const Vec3 n = cross(b - a, c - a);  // exact for small integers
  return n.x != 0 || n.y != 0 || n.z != 0;
}

// The reference answer for a pair of a mesh of proper triangles on integer coordinates.
bool oracle_improper(const SurfaceMesh& m, std::size_t i, std::size_t j) {
  const Tri& s = m.triangles[i];
  const Tri& t = m.triangles[j];
  const auto P = [&](std::uint32_t v) { return m.positions[v]; };
  std::vector<std::uint32_t> shared;
  for (const auto a : s) {
    if (std::find(t.begin(), t.end(), a) != t.end()) shared.push_back(a);
  }
  const auto others = [&](const Tri& tri) {
    std::vector<std::uint32_t> o;
    for (const auto a : tri) {
      if (std::find(shared.begin(), shared.end(), a) == shared.end()) o.push_back(a);
    }
    return o;
  };
  switch (shared.size()) {
    case 0:
      return oracle_meet({P(s[0]), P(s[1]), P(s[2])}, {P(t[0]), P(t[1]), P(t[2])});
    case 1: {
      const auto a = others(s), c = others(t);
      return oracle_cones_meet(P(shared[0]), P(a[0]), P(a[1]), P(c[0]), P(c[1]));
    }
    case 2:
      return oracle_half_planes_meet(P(shared[0]), P(shared[1]), P(others(s)[0]), P(others(t)[0]));
    default:
      return true;
  }
}

// =============================================================================================
// Self-intersections
// =============================================================================================

std::vector<SelfIntersection> all_intersections(const SurfaceMesh& m) {
  return mesh::find_self_intersections(m, std::numeric_limits<std::size_t>::max());
}

TEST(SelfIntersection, OracleAgreesOnRandomIntegerMeshes) {
  // Small meshes of proper triangles on a 4x4x4 grid, sharing vertices, edges and positions.
  test::Rng rng;
  std::size_t reported = 0;
  for (int trial = 0; trial < 150; ++trial) {
    SurfaceMesh m;
    for (int v = 0; v < 9; ++v) m.positions.push_back(test::int_point(rng, 1) + Vec3{1, 1, 1});
    while (m.triangles.size() < 12) {
      const Tri t = {static_cast<std::uint32_t>(rng.index(9)),
                     static_cast<std::uint32_t>(rng.index(9)),
                     static_cast<std::uint32_t>(rng.index(9))};
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
      if (!proper(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]])) continue;
      m.triangles.push_back(t);
    }
    std::vector<SelfIntersection> expect;
    for (std::size_t i = 0; i < m.triangle_count(); ++i) {
      for (std::size_t j = i + 1; j < m.triangle_count(); ++j) {
        if (oracle_improper(m, i, j)) expect.push_back({i, j});
      }
    }
    const auto got = all_intersections(m);
    reported += got.size();
    ASSERT_EQ(got, expect) << "trial " << trial;
    // The report is the first max_report pairs.
    const auto first3 = mesh::find_self_intersections(m, 3);
    ASSERT_EQ(first3.size(), std::min<std::size_t>(3, expect.size()));
    for (std::size_t k = 0; k < first3.size(); ++k) EXPECT_EQ(first3[k], expect[k]);
  }
  EXPECT_GT(reported, 0u);
}

TEST(SelfIntersection, GridFindsEveryPairOfATriangleSoup) {
  // Separate triangles (no shared ids) of very different sizes: the grid and the big-triangle
  // path against all pairs.
  test::Rng rng;
  SurfaceMesh m;
  for (std::uint32_t t = 0; t < 600; ++t) {
    const Point3 c = test::uniform_point(rng, 0, 5);
    const double size = t % 50 == 0 ? 8 : (t % 7 == 0 ? 0 : rng.uniform(0.05, 0.6));
    for (int k = 0; k < 3; ++k) {
      m.positions.push_back(c + size * (test::uniform_point(rng, -1, 1) - Point3{}));
    }
    m.triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});  // size 0: a point
  }
  std::vector<SelfIntersection> expect;
  const auto tri = [&](std::size_t t) {
    const Tri& v = m.triangles[t];
    return std::array<Point3, 3>{m.positions[v[0]], m.positions[v[1]], m.positions[v[2]]};
  };
  for (std::size_t i = 0; i < m.triangle_count(); ++i) {
    for (std::size_t j = i + 1; j < m.triangle_count(); ++j) {
      if (kernel::triangles_intersect(tri(i), tri(j))) expect.push_back({i, j});
    }
  }
  EXPECT_GT(expect.size(), 40u);
  EXPECT_EQ(all_intersections(m), expect);
}

TEST(SelfIntersection, CleanSurfacesHaveNone) {
  EXPECT_TRUE(all_intersections(test::tetrahedron()).empty());
  EXPECT_TRUE(all_intersections(test::octahedron()).empty());
  EXPECT_TRUE(all_intersections(test::cube()).empty());
  EXPECT_TRUE(all_intersections(test::icosphere(3)).empty());
  EXPECT_TRUE(all_intersections(test::torus(32, 16, 2, 0.7)).empty());
  EXPECT_TRUE(all_intersections(test::disk(9)).empty());
  // Touching only at shared vertices and edges (by id): not reported.
  EXPECT_TRUE(all_intersections(test::bow_tie()).empty());
  EXPECT_TRUE(all_intersections(test::book_of_three()).empty());
}

TEST(SelfIntersection, OverlappingSpheresAreReported) {
  const SurfaceMesh a = test::icosphere(2);
  const SurfaceMesh two = test::merged(a, test::icosphere(2, 1, {1.2, 0.1, 0.05}));
  const auto first = mesh::find_self_intersections(two);
  ASSERT_EQ(first.size(), 16u);  // the default report size
  const auto all = all_intersections(two);
  EXPECT_GT(all.size(), 16u);
  EXPECT_TRUE(std::equal(first.begin(), first.end(), all.begin()));
  for (const auto& s : all) {
    EXPECT_LT(s.t1, s.t2);
    EXPECT_LT(s.t1, a.triangle_count());  // one triangle of each sphere
    EXPECT_GE(s.t2, a.triangle_count());
    const auto tri = [&](std::size_t t) {
      const Tri& v = two.triangles[t];
      return std::array<Point3, 3>{two.positions[v[0]], two.positions[v[1]], two.positions[v[2]]};
    };
    EXPECT_TRUE(kernel::triangles_intersect(tri(s.t1), tri(s.t2)));
  }
  // Far apart: nothing.
  EXPECT_TRUE(all_intersections(test::merged(a, test::icosphere(2, 1, {2.5, 0, 0}))).empty());
}

TEST(SelfIntersection, VertexPushedThroughTheSphereIsReported) {
  SurfaceMesh s = test::icosphere(2);
  const Point3 p = s.positions[0];
  s.positions[0] = Point3{} + (-1.3) * (p - Point3{});
  const auto all = all_intersections(s);
  ASSERT_FALSE(all.empty());
  bool incident = false;  // some reported pair involves a triangle at the moved vertex
  for (const auto& x : all) {
    for (const std::size_t t : {x.t1, x.t2}) {
      const Tri& v = s.triangles[t];
      incident = incident || v[0] == 0 || v[1] == 0 || v[2] == 0;
    }
  }
  EXPECT_TRUE(incident);
}

TEST(SelfIntersection, FoldsAcrossASharedEdge) {
  SurfaceMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.3, 0.4, 0}};
  m.triangles = {Tri{0, 1, 2}, Tri{1, 0, 3}};  // coplanar, same side of the edge: folded flat
  EXPECT_EQ(all_intersections(m), (std::vector<SelfIntersection>{{0, 1}}));
  m.positions[3] = {0.3, -0.4, 0};  // opposite side: a flat, clean hinge
  EXPECT_TRUE(all_intersections(m).empty());
  m.positions[3] = {0.3, 0.4, 1e-300};  // folded to a tiny but non-zero dihedral angle
  EXPECT_TRUE(all_intersections(m).empty());
  m.positions[3] = {2, 0, 0};  // a degenerate triangle along the edge's line, beyond it
  EXPECT_TRUE(all_intersections(m).empty());
}

TEST(SelfIntersection, SharedVertexOnly) {
  SurfaceMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {-1, 2, 0}};
  m.triangles = {Tri{0, 1, 2}, Tri{0, 3, 4}};  // coplanar, the angles at 0 overlap
  EXPECT_EQ(all_intersections(m).size(), 1u);
  m.positions[3] = {-1, 0, 0};
  m.positions[4] = {-1, -1, 0};  // coplanar, angles apart
  EXPECT_TRUE(all_intersections(m).empty());
  m.positions[3] = {0, 0.5, 0};  // an edge of the second lies along an edge of the first
  m.positions[4] = {-1, 1, 0};
  EXPECT_EQ(all_intersections(m).size(), 1u);
  m.positions[3] = {0.2, 0.2, -1};  // the second pierces the first away from vertex 0
  m.positions[4] = {0.3, 0.2, 1};
  EXPECT_EQ(all_intersections(m).size(), 1u);
  m.positions[3] = {0.2, 0.2, 1};  // touches it only at vertex 0
  m.positions[4] = {0.3, 0.2, 1};
  EXPECT_TRUE(all_intersections(m).empty());
}

TEST(SelfIntersection, DistinctVerticesAtOnePositionTouch) {
  // Two tetrahedra meeting at a point held by two different vertex ids: a touching pair.
  SurfaceMesh t = test::bow_tie();
  t.positions.push_back(t.positions[0]);
  for (std::size_t i = 4; i < t.triangles.size(); ++i) {
    for (auto& v : t.triangles[i]) {
      if (v == 0) v = 7;
    }
  }
  EXPECT_FALSE(all_intersections(t).empty());
}

TEST(SelfIntersection, DuplicatedTriangleIsReported) {
  SurfaceMesh m = single({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  m.triangles.push_back({0, 2, 1});
  EXPECT_EQ(all_intersections(m), (std::vector<SelfIntersection>{{0, 1}}));
}

TEST(SelfIntersection, NearlyTouchingDecidedExactly) {
  // The unit right triangle in z = 0, and a thin vertical triangle whose lowest corner sits at
  // (0.25, 0.25, z) (the bare triangles: tests/kernel/test_triangle_intersection.cpp).
  const std::array<Point3, 3> floor = {Point3{0, 0, 0}, Point3{1, 0, 0}, Point3{0, 1, 0}};
  const auto post = [](Point3 base) {
    return std::array<Point3, 3>{base, base + Vec3{0.1, 0, 1}, base + Vec3{0, 0.1, 1}};
  };
  // The post 1e-15 above the floor, and 1e-15 into it; no shared vertices.
  SurfaceMesh m;
  const auto p = post({0.25, 0.25, 1e-15});
  m.positions = {floor[0], floor[1], floor[2], p[0], p[1], p[2]};
  m.triangles = {Tri{0, 1, 2}, Tri{3, 4, 5}};
  EXPECT_TRUE(all_intersections(m).empty());
  m.positions[3].z = -1e-15;
  EXPECT_EQ(all_intersections(m).size(), 1u);
}

TEST(SelfIntersection, TwentyThousandTrianglesQuickly) {
  const SurfaceMesh s = test::icosphere(5);  // 20,480 triangles
  ASSERT_EQ(s.triangle_count(), 20480u);
  const auto t0 = std::chrono::steady_clock::now();
  const auto found = mesh::find_self_intersections(s);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(found.empty());
  std::cerr << "find_self_intersections: " << s.triangle_count() << " triangles in " << seconds
            << " s\n";
  ::testing::Test::RecordProperty("seconds", std::to_string(seconds));
  // A mesh with a few huge triangles over many small ones (the big-triangle path).
  SurfaceMesh mixed = test::icosphere(3);
  const auto n = static_cast<std::uint32_t>(mixed.positions.size());
  mixed.positions.push_back({-5, -5, 0.001});
  mixed.positions.push_back({5, -5, 0.001});
  mixed.positions.push_back({0, 5, 0.001});
  mixed.triangles.push_back({n, n + 1, n + 2});
  EXPECT_FALSE(all_intersections(mixed).empty());  // the big one cuts the sphere
  mixed.positions[n].z = mixed.positions[n + 1].z = mixed.positions[n + 2].z = 1.5;
  EXPECT_TRUE(all_intersections(mixed).empty());
}

// =============================================================================================
// Volume
// =============================================================================================

TEST(MeshVolume, AnalyticVolumes) {
  EXPECT_EQ(mesh::orientation_volume(test::cube(2)), 8);  // exact: small integers
  const double third = 1.0 / 3;
  EXPECT_NEAR(mesh::orientation_volume(test::cube(third)), third * third * third, 1e-16);
  // The regular tetrahedron inscribed in the cube [-1, 1]^3: 8 - 4 * (4/3) = 8/3.
  EXPECT_NEAR(mesh::orientation_volume(test::tetrahedron()), 8.0 / 3, 1e-14);
  EXPECT_NEAR(mesh::orientation_volume(test::octahedron()), 4.0 / 3, 1e-14);
  // Inscribed polyhedra approach the smooth volume from below.
  const double ball = 4 * std::numbers::pi / 3;
  const double v3 = mesh::orientation_volume(test::icosphere(3));
  EXPECT_GT(v3, 0.98 * ball);
  EXPECT_LT(v3, ball);
  const double torus = 2 * std::numbers::pi * std::numbers::pi * 2 * 0.5 * 0.5;
  const double vt = mesh::orientation_volume(test::torus(96, 48, 2, 0.5));
  EXPECT_GT(vt, 0.99 * torus);
  EXPECT_LT(vt, torus);
}

TEST(MeshVolume, SignFollowsOrientationAndTranslationDoesNotMatter) {
  SurfaceMesh s = test::icosphere(2, 2.0, {1e3, -2e3, 5e2});
  const double v = mesh::orientation_volume(s);
  EXPECT_GT(v, 0);
  EXPECT_NEAR(v, mesh::orientation_volume(test::icosphere(2, 2.0)), 1e-9 * v);
  for (auto& t : s.triangles) std::swap(t[1], t[2]);
  EXPECT_NEAR(mesh::orientation_volume(s), -v, 1e-12 * v);
  EXPECT_EQ(mesh::orientation_volume(SurfaceMesh{}), 0);
}

}  // namespace
}  // namespace skinmesh
