// SPDX-License-Identifier: MIT
// The oracle of tet_oracle.hpp on hand-made meshes: the unit cube in 5 and in 6 tetrahedra
// (one region with skin faces; two regions inside box faces), which pass every check, and each
// defect the checks exist for, which is caught: a flipped tetrahedron, an overlapping pair, a
// missing or a surplus face, a face turned over, a non-Delaunay pair (a flat bipyramid split
// by the wrong diagonal), weights that make it regular. Its exact signs against gmp_oracle.hpp
// on random, near-degenerate and exactly degenerate input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "mesh/mesh_shapes.hpp"
#include "skinmesh/tet/tet_mesh.hpp"
#include "support/gmp_oracle.hpp"
#include "support/test_random.hpp"
#include "support/tet_oracle.hpp"

namespace skinmesh {
namespace {

using tet::TetMesh;
using Tri = std::array<std::uint32_t, 3>;
using Cell = std::array<std::uint32_t, 4>;

double orient(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  return dot(cross(b - a, c - a), d - a);  // exact on the small integers and halves used here
}

// The mesh of `cells` over `points`: each cell turned positive, and the triangles on one cell
// or between two regions as faces, marked by `marker` (given the triangle and the region of the
// cell it is oriented away from: region 1 for an interface, the only cell on the boundary).
template <class Marker>
TetMesh make_mesh(const std::vector<Point3>& points, std::vector<Cell> cells,
                  const std::vector<std::uint32_t>& regions, Marker marker) {
  TetMesh m;
  m.positions = points;
  m.kind.assign(points.size(), tet::VertexKind::kInterior);
  for (Cell& c : cells) {
    if (orient(points[c[0]], points[c[1]], points[c[2]], points[c[3]]) < 0) std::swap(c[0], c[1]);
  }
  m.tets = cells;
  m.tet_region = regions;
  std::map<Tri, std::vector<std::pair<std::size_t, std::uint32_t>>> uses;  // cell, apex
  for (std::size_t t = 0; t < cells.size(); ++t) {
    for (std::size_t k = 0; k < 4; ++k) {
      Tri f{};
      std::size_t j = 0;
      for (std::size_t i = 0; i < 4; ++i)
        if (i != k) f[j++] = cells[t][i];
      std::sort(f.begin(), f.end());
      uses[f].push_back({t, cells[t][k]});
    }
  }
  for (const auto& [f, u] : uses) {
    std::size_t inner = 0;
    if (u.size() == 2) {
      if (regions[u[0].first] == regions[u[1].first]) continue;
      inner = regions[u[0].first] == tet::kBodyRegion ? 0 : 1;
    }
    Tri t = f;
    if (orient(points[t[0]], points[t[1]], points[t[2]], points[u[inner].second]) > 0)
      std::swap(t[1], t[2]);
    m.faces.push_back(t);
    m.face_marker.push_back(marker(t, u.size() == 1));
  }
  m.validate();
  return m;
}

// Corner i of the unit cube is (i & 1, i & 2, i & 4), as in mesh_shapes.hpp's cube().
std::vector<Point3> cube_points() {
  std::vector<Point3> p;
  for (std::uint32_t i = 0; i < 8; ++i) p.push_back({1.0 * (i & 1), 0.5 * (i & 2), 0.25 * (i & 4)});
  return p;
}

// The corner tetrahedra at 0, 3, 5, 6 and the middle one (1, 2, 4, 7).
std::vector<Cell> cube5() {
  return {{0, 1, 2, 4}, {3, 1, 2, 7}, {5, 1, 4, 7}, {6, 2, 4, 7}, {1, 2, 4, 7}};
}
// Kuhn's: the six paths 0 -> 7 along the edges; its face diagonals are those of cube().
std::vector<Cell> cube6() {
  std::vector<Cell> c;
  std::array<std::uint32_t, 3> axes = {1, 2, 4};
  do {
    c.push_back({0, axes[0], axes[0] + axes[1], 7});
  } while (std::next_permutation(axes.begin(), axes.end()));
  return c;
}

std::uint32_t skin_only(const Tri&, bool) { return tet::skin_marker(0); }

// Box faces on the cube's six sides, skin markers on the interfaces.
std::uint32_t box_and_skin(const std::vector<Point3>& p, const Tri& t, bool boundary) {
  if (!boundary) return tet::skin_marker(0);
  for (std::uint32_t axis = 0; axis < 3; ++axis) {
    const auto c = [&](std::uint32_t v) {
      return axis == 0 ? p[v].x : (axis == 1 ? p[v].y : p[v].z);
    };
    if (c(t[0]) == c(t[1]) && c(t[1]) == c(t[2]))
      return tet::kBoxMarker + 2 * axis + (c(t[0]) > 0 ? 1u : 0u);
  }
  return 0;
}

void expect_all_pass(const TetMesh& m) {
  EXPECT_EQ(test::tets_positively_oriented(m), "");
  EXPECT_EQ(test::tets_conform(m), "");
  EXPECT_EQ(test::locally_regular(m), "");
}

TEST(TetOracle, CubeInFiveAndSixTetrahedraPasses) {
  for (const auto& cells : {cube5(), cube6()}) {
    SCOPED_TRACE(cells.size());
    const TetMesh m =
        make_mesh(cube_points(), cells, std::vector<std::uint32_t>(cells.size(), 1), skin_only);
    expect_all_pass(m);
    EXPECT_EQ(m.faces.size(), 12u);
    const auto v = test::region_volumes(m);
    ASSERT_EQ(v.size(), 1u);
    EXPECT_EQ(v.at(1), 1);
    EXPECT_EQ(test::enclosed_volume_by_faces(m, {tet::skin_marker(0)}), 1);
    EXPECT_EQ(test::enclosed_volume_by_faces(m, {tet::skin_marker(1)}), 0);
  }
}

// Kuhn's cube against the surface mesh cube() (the same vertices, triangles and orientation).
TEST(TetOracle, BoundaryIsTheSurface) {
  mesh::SurfaceMesh s = test::cube(1);
  TetMesh m = make_mesh(s.positions, cube6(), std::vector<std::uint32_t>(6, 1), skin_only);
  m.kind.assign(8, tet::VertexKind::kSkin);
  EXPECT_EQ(test::boundary_is_surface(m, s), "");
  expect_all_pass(m);
  {
    mesh::SurfaceMesh t = s;  // one triangle turned over
    std::swap(t.triangles[3][1], t.triangles[3][2]);
    EXPECT_NE(test::boundary_is_surface(m, t), "");
  }
  {
    mesh::SurfaceMesh t = s;  // one triangle less
    t.triangles.pop_back();
    EXPECT_NE(test::boundary_is_surface(m, t), "");
  }
  {
    mesh::SurfaceMesh t = s;  // a vertex one ulp off
    t.positions[5].y = std::nextafter(t.positions[5].y, 1.0);
    EXPECT_NE(test::boundary_is_surface(m, t).find("vertex 5"), std::string::npos);
  }
  {
    mesh::SurfaceMesh t = s;  // a component that is not the marker's
    t.component.assign(8, 0);
    EXPECT_EQ(test::boundary_is_surface(m, t), "");
    t.component.assign(8, 1);
    EXPECT_NE(test::boundary_is_surface(m, t).find("marker"), std::string::npos);
  }
  {
    TetMesh k = m;  // a Steiner vertex claimed as skin
    k.positions.push_back({0.5, 0.5, 0.5});
    k.kind.push_back(tet::VertexKind::kSkin);
    EXPECT_NE(test::boundary_is_surface(k, s).find("vertex 8"), std::string::npos);
    k.kind.back() = tet::VertexKind::kInterior;
    EXPECT_EQ(test::boundary_is_surface(k, s), "");
    k.kind[2] = tet::VertexKind::kInterior;
    EXPECT_NE(test::boundary_is_surface(k, s).find("vertex 2"), std::string::npos);
  }
}

// The middle tetrahedron of cube5() region 1, the corners region 2 in the box: skin faces
// around the middle one, box faces on the sides.
TEST(TetOracle, TwoRegionsInABoxPass) {
  const auto p = cube_points();
  const TetMesh m = make_mesh(p, cube5(), {2, 2, 2, 2, 1},
                              [&](const Tri& t, bool b) { return box_and_skin(p, t, b); });
  expect_all_pass(m);
  std::set<std::uint32_t> markers(m.face_marker.begin(), m.face_marker.end());
  EXPECT_EQ(markers, (std::set<std::uint32_t>{1, 101, 102, 103, 104, 105, 106}));
  const auto v = test::region_volumes(m);
  EXPECT_DOUBLE_EQ(v.at(1), 1.0 / 3);
  EXPECT_DOUBLE_EQ(v.at(2), 2.0 / 3);
  EXPECT_DOUBLE_EQ(test::enclosed_volume_by_faces(m, {1}), 1.0 / 3);
  std::set<std::uint32_t> box;
  for (std::uint32_t f = 0; f < 6; ++f) box.insert(tet::kBoxMarker + f);
  EXPECT_EQ(test::enclosed_volume_by_faces(m, box), 1);

  // A box face turned over.
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    if (m.face_marker[f] < tet::kBoxMarker) continue;
    TetMesh k = m;
    std::swap(k.faces[f][1], k.faces[f][2]);
    EXPECT_NE(test::tets_conform(k).find("not oriented away"), std::string::npos);
    break;
  }
  // An interface face turned over (its normal into region 1).
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    if (m.face_marker[f] != 1) continue;
    TetMesh k = m;
    std::swap(k.faces[f][1], k.faces[f][2]);
    EXPECT_NE(test::tets_conform(k).find("not oriented away"), std::string::npos);
    break;
  }
  // A box face on the wrong side's marker.
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    if (m.face_marker[f] != tet::kBoxMarker) continue;
    TetMesh k = m;
    k.face_marker[f] = tet::kBoxMarker + 1;
    EXPECT_NE(test::tets_conform(k).find("off its box plane"), std::string::npos);
    break;
  }
  // A marker that is neither.
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    if (m.face_marker[f] != 1) continue;
    TetMesh k = m;
    k.face_marker[f] = tet::kBoxMarker + 6;
    EXPECT_NE(test::tets_conform(k).find("neither"), std::string::npos);
    break;
  }
  // One interface face of another component: neither component is closed.
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    if (m.face_marker[f] != 1) continue;
    TetMesh k = m;
    k.face_marker[f] = 2;
    EXPECT_NE(test::tets_conform(k).find("not closed"), std::string::npos);
    break;
  }
  // An interface marked as a box face.
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    if (m.face_marker[f] != 1) continue;
    TetMesh k = m;
    k.face_marker[f] = tet::kBoxMarker;
    EXPECT_NE(test::tets_conform(k).find("both sides"), std::string::npos);
    break;
  }
  // A box face marked as skin: it has no body tetrahedron, or, if it has, the skin would be a
  // hull face: with a box every hull triangle is the box's.
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    if (m.face_marker[f] < tet::kBoxMarker) continue;
    TetMesh k = m;
    k.face_marker[f] = 1;
    EXPECT_NE(test::tets_conform(k), "");
  }
}

TEST(TetOracle, FlippedTetrahedron) {
  TetMesh m = make_mesh(cube_points(), cube5(), std::vector<std::uint32_t>(5, 1), skin_only);
  std::swap(m.tets[3][0], m.tets[3][1]);
  EXPECT_NE(test::tets_positively_oriented(m).find("tetrahedron 3 "), std::string::npos);
  TetMesh f =
      make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {{0, 1, 2, 3}}, {1}, skin_only);
  EXPECT_NE(test::tets_positively_oriented(f).find("flat"), std::string::npos);
}

TEST(TetOracle, OverlappingTetrahedra) {
  const TetMesh m = make_mesh(cube_points(), cube5(), std::vector<std::uint32_t>(5, 1), skin_only);
  // A sixth tetrahedron on triangle (0, 1, 2) of the corner tetrahedron at 0, on its side.
  {
    TetMesh k = m;
    k.positions.push_back({0.2, 0.1, 0.05});
    k.kind.push_back(tet::VertexKind::kInterior);
    Cell c{0, 1, 2, 8};
    if (orient(k.positions[0], k.positions[1], k.positions[2], k.positions[8]) < 0)
      std::swap(c[0], c[1]);
    k.tets.push_back(c);
    k.tet_region.push_back(1);
    EXPECT_EQ(test::tets_positively_oriented(k), "");
    EXPECT_NE(test::tets_conform(k).find("same side"), std::string::npos);
  }
  // A small tetrahedron floating inside another, its faces listed as skin: the triangles and
  // faces agree, so tets_conform() alone cannot see it (its boundary is a second surface:
  // tets_conform's degree argument needs the boundary to be the certified skin); the
  // comparison with the surface does.
  {
    TetMesh k = m;
    const std::uint32_t n = 8;
    for (const Point3& q : {Point3{0.4, 0.4, 0.2}, Point3{0.5, 0.4, 0.2}, Point3{0.4, 0.5, 0.2},
                            Point3{0.4, 0.4, 0.3}}) {
      k.positions.push_back(q);
      k.kind.push_back(tet::VertexKind::kInterior);
    }
    k.tets.push_back({n, n + 1, n + 2, n + 3});
    k.tet_region.push_back(1);
    for (const Tri& t : {Tri{n + 1, n + 2, n + 3}, Tri{n, n + 3, n + 2}, Tri{n, n + 1, n + 3},
                         Tri{n, n + 2, n + 1}}) {
      k.faces.push_back(t);
      k.face_marker.push_back(1);
    }
    k.validate();
    EXPECT_EQ(test::tets_positively_oriented(k), "");
    EXPECT_EQ(test::tets_conform(k), "");
    mesh::SurfaceMesh s;
    s.positions.assign(k.positions.begin(), k.positions.begin() + 8);
    for (std::size_t f = 0; f < 12; ++f) s.triangles.push_back(m.faces[f]);
    for (std::size_t i = 0; i < 8; ++i) k.kind[i] = tet::VertexKind::kSkin;
    EXPECT_NE(test::boundary_is_surface(k, s).find("no surface triangle"), std::string::npos);
    // The same, in the box of the two-region mesh: a hull triangle that is not the box's.
    const auto p = cube_points();
    TetMesh b = make_mesh(p, cube5(), {2, 2, 2, 2, 1},
                          [&](const Tri& t, bool bd) { return box_and_skin(p, t, bd); });
    for (std::size_t i = 8; i < 12; ++i) {
      b.positions.push_back(k.positions[i]);
      b.kind.push_back(tet::VertexKind::kInterior);
    }
    b.tets.push_back(k.tets.back());
    b.tet_region.push_back(1);
    for (std::size_t f = k.faces.size() - 4; f < k.faces.size(); ++f) {
      b.faces.push_back(k.faces[f]);
      b.face_marker.push_back(1);
    }
    EXPECT_NE(test::tets_conform(b).find("not a box face"), std::string::npos);
    for (std::size_t f = b.faces.size() - 4; f < b.faces.size(); ++f) b.face_marker[f] = 101;
    EXPECT_NE(test::tets_conform(b), "");
  }
}

TEST(TetOracle, MissingSurplusAndTurnedFaces) {
  const TetMesh m = make_mesh(cube_points(), cube5(), std::vector<std::uint32_t>(5, 1), skin_only);
  {
    TetMesh k = m;  // a face missing
    k.faces.erase(k.faces.begin() + 4);
    k.face_marker.pop_back();
    EXPECT_NE(test::tets_conform(k).find("not among the faces"), std::string::npos);
  }
  {
    TetMesh k = m;  // an inner triangle listed as a face
    k.faces.push_back({1, 2, 4});
    k.face_marker.push_back(1);
    EXPECT_NE(test::tets_conform(k).find("inside region 1"), std::string::npos);
  }
  {
    TetMesh k = m;  // a face twice
    k.faces.push_back(k.faces[0]);
    k.face_marker.push_back(1);
    EXPECT_NE(test::tets_conform(k).find("same triangle"), std::string::npos);
  }
  {
    TetMesh k = m;  // a triangle of no tetrahedron
    k.faces.push_back({0, 3, 5});
    k.face_marker.push_back(1);
    EXPECT_NE(test::tets_conform(k).find("no triangle of a tetrahedron"), std::string::npos);
  }
  {
    TetMesh k = m;  // a skin face turned over
    std::swap(k.faces[7][0], k.faces[7][1]);
    EXPECT_NE(test::tets_conform(k).find("face 7 "), std::string::npos);
  }
  {
    TetMesh k = m;  // the cube's tetrahedra in two regions: the interface must be a face
    k.tet_region[4] = 2;
    EXPECT_NE(test::tets_conform(k).find("between regions"), std::string::npos);
  }
  {
    TetMesh k = m;  // an open mesh: a corner tetrahedron removed, its faces kept
    k.tets.erase(k.tets.begin());
    k.tet_region.pop_back();
    EXPECT_NE(test::tets_conform(k), "");
  }
}

// Five points: the triangle a, b, c in z = 0 and d, e just above and below its middle. The
// two tetrahedra on abc are not Delaunay (e lies in the circumsphere of abcd); the three
// around the edge de are (the circumsphere of abcd: centre (2, 2, -11.875), squared radius
// 149.015625; e at squared distance 137.140625). Equal weights W on a, b, c, d (e's 0) keep the
// centre and take W from the orthosphere's weight: from W = 11.875 on the pair is regular and
// the triple not.
TEST(TetOracle, NonDelaunayFlatPair) {
  const std::vector<Point3> p = {{0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {1, 1, 0.25}, {1, 1, -0.25}};
  const TetMesh pair = make_mesh(p, {{0, 1, 2, 3}, {0, 1, 2, 4}}, {1, 1}, skin_only);
  const TetMesh triple =
      make_mesh(p, {{3, 4, 0, 1}, {3, 4, 1, 2}, {3, 4, 2, 0}}, {1, 1, 1}, skin_only);
  for (const TetMesh* m : {&pair, &triple}) {
    EXPECT_EQ(test::tets_positively_oriented(*m), "");
    EXPECT_EQ(test::tets_conform(*m), "");
  }
  EXPECT_NE(test::locally_regular(pair).find("closer than orthogonal"), std::string::npos);
  EXPECT_EQ(test::locally_regular(triple), "");
  EXPECT_EQ(test::region_volumes(pair).at(1), test::region_volumes(triple).at(1));
  EXPECT_DOUBLE_EQ(test::region_volumes(pair).at(1), 4.0 / 3);
  TetMesh wp = pair, wt = triple;
  wp.weights = wt.weights = {12, 12, 12, 12, 0};
  EXPECT_EQ(test::locally_regular(wp), "");
  EXPECT_NE(test::locally_regular(wt).find("weighted"), std::string::npos);
  wp.weights = {11, 11, 11, 11, 0};
  EXPECT_NE(test::locally_regular(wp), "");
  wp.weights = {11.875, 11.875, 11.875, 11.875, 0};  // orthogonal: a tie holds
  EXPECT_EQ(test::locally_regular(wp), "");
  // Co-spherical: the square's two diagonals tie; both hold.
  const std::vector<Point3> q = {{0, 0, 0}, {1, 0, 0},     {1, 1, 0},
                                 {0, 1, 0}, {0.5, 0.5, 1}, {0.5, 0.5, -1}};
  const TetMesh d1 = make_mesh(q, {{0, 1, 2, 4}, {0, 2, 3, 4}, {0, 1, 2, 5}, {0, 2, 3, 5}},
                               {1, 1, 1, 1}, skin_only);
  const TetMesh d2 = make_mesh(q, {{1, 2, 3, 4}, {1, 3, 0, 4}, {1, 2, 3, 5}, {1, 3, 0, 5}},
                               {1, 1, 1, 1}, skin_only);
  EXPECT_EQ(test::locally_regular(d1), "");
  EXPECT_EQ(test::locally_regular(d2), "");
}

TEST(TetOracle, QualityMeasures) {
  // The regular tetrahedron: r / l = sqrt(6) / 4, dihedral acos(1/3).
  const Point3 a{1, 1, 1}, b{1, -1, -1}, c{-1, 1, -1}, d{-1, -1, 1};
  EXPECT_NEAR(static_cast<double>(test::radius_edge(a, b, c, d)), std::sqrt(6.0) / 4, 1e-15);
  EXPECT_NEAR(static_cast<double>(test::min_dihedral_deg(a, b, c, d)),
              std::acos(1.0 / 3) * 180 / M_PI, 1e-12);
  // The corner tetrahedron: right angles at the corner, acos(1/sqrt 3) elsewhere... its least
  // dihedral is at the three edges opposite the corner's: 54.7356 degrees.
  const Point3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  EXPECT_NEAR(static_cast<double>(test::min_dihedral_deg(o, x, y, z)),
              std::acos(1 / std::sqrt(3.0)) * 180 / M_PI, 1e-12);
  EXPECT_NEAR(static_cast<double>(test::radius_edge(o, x, y, z)), std::sqrt(3.0) / 2, 1e-15);
  // A sliver: four points near a square's corners, lifted alternately.
  const Point3 s0{0, 0, 0}, s1{1, 0, 0.01}, s2{1, 1, 0}, s3{0, 1, 0.01};
  EXPECT_LT(test::min_dihedral_deg(s0, s1, s2, s3), 2);
  EXPECT_LT(test::radius_edge(s0, s1, s2, s3), 0.71);
  EXPECT_TRUE(std::isinf(test::radius_edge(o, x, y, Point3{1, 1, 0})));
}

// The filtered signs equal gmp_oracle's: random points, grids (many exact zeros), points
// nudged off a sphere by ulps, weights near orthogonality.
TEST(TetOracle, ExactSignsMatchTheGmpOracle) {
  test::Rng rng;
  std::size_t zeros = 0;
  for (int i = 0; i < 20000; ++i) {
    const int family = i % 4;
    std::array<WeightedPoint, 5> w{};
    for (auto& q : w) {
      switch (family) {
        case 0:
          q = test::uniform_weighted(rng, -10, 10, 0, 4);
          break;
        case 1:
          q = {test::grid_point(rng, 3, 0.5), 0.25 * rng.uniform_int(0, 3)};
          break;
        case 2:
          q = {test::near_sphere_point(rng, {0.5, -0.25, 2}, 3), 0};
          break;
        default:
          q = {test::nudged_grid_point(rng, 4, 0.1), 0};
          break;
      }
    }
    const Sign o = test::exact_orient3d(w[0].p, w[1].p, w[2].p, w[3].p);
    ASSERT_EQ(o, test::oracle::orient3d(w[0].p, w[1].p, w[2].p, w[3].p)) << i;
    const Sign s = test::exact_power_test(w[0], w[1], w[2], w[3], w[4]);
    ASSERT_EQ(s, test::oracle::power_test(w[0], w[1], w[2], w[3], w[4])) << i;
    zeros += (o == Sign::kZero ? 1u : 0u) + (s == Sign::kZero ? 1u : 0u);
  }
  EXPECT_GT(zeros, 100u);  // the degenerate families really reach the exact stage
}

}  // namespace
}  // namespace skinmesh
