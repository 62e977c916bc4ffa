// SPDX-License-Identifier: MIT
// The tetrahedral mesher (tet_mesher.hpp, thesis Chapter 5) against the independent oracle of
// tet_oracle.hpp, on the inputs: one sphere, two spheres, the torus ring, the cube
// corners (an outer skin and a cavity), a hollow shell of balls, crambin (beside the checkout
// when present) and pymol-data's peptide. Each mesh: valid, every tetrahedron positively
// oriented (exact), conforming with no two overlapping (the degree argument of
// tet_oracle.hpp), its skin faces the surface mesh exactly, locally (weighted) Delaunay by the
// exact power test, the body's volume the surface's enclosed volume to 1e-9, every
// tetrahedron's radius-edge ratio at most c and none skinny left (the issue: 0 on these
// inputs), the reported quality and counts equal to a recount, the weights within the pumping
// bound, and the same mesh twice. With a box: the regions 1, 2 (and 3 + k for the cavities),
// the six box faces, and each region's volume from the faces around it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "skinmesh/mesh/mesh_geometry.hpp"
#include "skinmesh/mesh/sample_mesher.hpp"
#include "skinmesh/skin/molecule_io.hpp"
#include "skinmesh/skin/skin.hpp"
#include "skinmesh/tet/tet_mesher.hpp"
#include "support/skin_inputs.hpp"
#include "support/tet_oracle.hpp"

namespace skinmesh {
namespace {

using skin::Skin;
using skin::SkinComponent;
using tet::TetMesh;
using tet::TetOptions;
using tet::TetResult;
using tet::TetStats;

// ---- inputs (those of the mesh suites) ----------------------------------------------------

std::vector<WeightedPoint> one_sphere() { return {WeightedPoint::from_radius({1, 2, 3}, 1.5)}; }
std::vector<WeightedPoint> two_spheres() {
  return {WeightedPoint::from_radius({0, 0, 0}, 1), WeightedPoint::from_radius({1.5, 0, 0}, 1)};
}
// test_sample_mesher_inputs.cpp's hollow shell: an outer skin and a cavity (Betti 1, 0, 1).
std::vector<WeightedPoint> hollow_shell() {
  return test::ball_shell(5, 1.6, 300, {0.5, -0.25, 0.125});
}

// A molecule of ../shared/data/pdb beside the checkout, or "" when it is not there.
std::string shared_pdb_path(const std::string& name) {
  const std::string path = SKINMESH_SOURCE_DIR "/../shared/data/pdb/" + name;
  std::error_code ec;
  return std::filesystem::exists(path, ec) ? path : std::string{};
}
std::string crambin_path() { return shared_pdb_path("1crn.pdb"); }
std::string pymol_path(const std::string& name) {
  const std::string path = "/usr/share/pymol/data/" + name;
  std::error_code ec;
  return std::filesystem::exists(path, ec) ? path : std::string{};
}
std::string peptide_path() { return pymol_path("demo/pept.pdb"); }

// ---- checks -------------------------------------------------------------------------------

bool near_rel(double a, double b, double rel) {
  return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b));
}

std::set<std::uint32_t> skin_markers(const TetMesh& m) {
  std::set<std::uint32_t> s;
  for (const std::uint32_t k : m.face_marker)
    if (k < tet::kBoxMarker) s.insert(k);
  return s;
}
std::set<std::uint32_t> box_markers() {
  std::set<std::uint32_t> s;
  for (std::uint32_t f = 0; f < 6; ++f) s.insert(tet::kBoxMarker + f);
  return s;
}

void expect_same_mesh(const TetMesh& a, const TetMesh& b) {
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (std::size_t i = 0; i < a.positions.size(); ++i) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a.positions[i].x),
              std::bit_cast<std::uint64_t>(b.positions[i].x))
        << i;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a.positions[i].y),
              std::bit_cast<std::uint64_t>(b.positions[i].y))
        << i;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a.positions[i].z),
              std::bit_cast<std::uint64_t>(b.positions[i].z))
        << i;
  }
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.weights, b.weights);
  EXPECT_EQ(a.tets, b.tets);
  EXPECT_EQ(a.tet_region, b.tet_region);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.face_marker, b.face_marker);
}

// Everything that holds with or without a box.
void check_result(const Skin& sk, const mesh::SampleResult& surface, const mesh::SampleOptions& so,
                  const TetOptions& o, const TetResult& r) {
  const TetMesh& m = r.mesh;
  ASSERT_NO_THROW(m.validate());
  ASSERT_GT(m.tet_count(), 0u);
  EXPECT_EQ(test::tets_positively_oriented(m), "");
  EXPECT_EQ(test::tets_conform(m), "");
  EXPECT_EQ(test::boundary_is_surface(m, surface.mesh), "");
  EXPECT_EQ(test::locally_regular(m), "");

  // The skin's markers: one per meshed component.
  std::set<std::uint32_t> want_skin;
  for (const std::uint32_t c : surface.mesh.component) want_skin.insert(tet::skin_marker(c));
  EXPECT_EQ(skin_markers(m), want_skin);

  // Every vertex in a tetrahedron; the kinds counted; weights only on interior vertices,
  // within the pumping bound (omega N(x))^2, N(x) at most the shortest edge at x; negative
  // ones only on the clean-up's points that asked for one (at most as many as it counts:
  // a later pumping may raise one).
  std::vector<double> shortest(m.vertex_count(), std::numeric_limits<double>::infinity());
  std::vector<std::uint32_t> nearest(m.vertex_count(), 0);
  for (const auto& c : m.tets) {
    for (std::size_t i = 0; i < 4; ++i) {
      for (std::size_t j = i + 1; j < 4; ++j) {
        const double l = norm(m.positions[c[i]] - m.positions[c[j]]);
        if (l < shortest[c[i]]) shortest[c[i]] = l, nearest[c[i]] = c[j];
        if (l < shortest[c[j]]) shortest[c[j]] = l, nearest[c[j]] = c[i];
      }
    }
  }
  std::size_t interior = 0, box = 0, unused = 0, pumped = 0, negative = 0;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    interior += m.kind[v] == tet::VertexKind::kInterior;
    box += m.kind[v] == tet::VertexKind::kBox;
    unused += std::isinf(shortest[v]);
    if (m.weights.empty()) continue;
    const double w = m.weights[v];
    if (w < 0) {
      ++negative;
      EXPECT_EQ(m.kind[v], tet::VertexKind::kInterior) << "vertex " << v << " of weight " << w;
    }
    if (w > 0) {
      ++pumped;
      EXPECT_EQ(m.kind[v], tet::VertexKind::kInterior) << "vertex " << v << " pumped";
      // Step 4 inserts points after the pumping, none within 2 sqrt(w_x) of a pumped vertex
      // x: without it the bound is omega's, with it Cheng et al.'s limit 1/2 on the final
      // points (PumpedWeightsWithinTheBound checks omega's at the pumping).
      const double bound = (o.cleanup ? 0.5 : o.pump_omega) * shortest[v];
      EXPECT_LE(w, bound * bound * (1 + 1e-12))
          << "vertex " << v << " pumped beyond (omega N)^2: its nearest vertex " << nearest[v]
          << " of " << m.vertex_count() << " (" << r.stats.cleanup_points
          << " inserted by step 4) is at " << shortest[v] << ", sqrt(w) = " << std::sqrt(w);
    }
  }
  EXPECT_EQ(unused, 0u);
  EXPECT_LE(negative, r.stats.cleanup_weighted);
  // The spheres (radius sqrt(w)) of the two ends of every edge are disjoint (omega < 1/2);
  // a negative weight's sphere is imaginary (radius 0 here).
  if (!m.weights.empty()) {
    std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
    for (const auto& c : m.tets) {
      for (std::size_t i = 0; i < 4; ++i) {
        for (std::size_t j = i + 1; j < 4; ++j) {
          const std::uint32_t u = std::min(c[i], c[j]), v = std::max(c[i], c[j]);
          if (!(m.weights[u] > 0) && !(m.weights[v] > 0)) continue;
          if (!seen.insert({u, v}).second) continue;
          EXPECT_LT(std::sqrt(std::max(m.weights[u], 0.0)) + std::sqrt(std::max(m.weights[v], 0.0)),
                    norm(m.positions[u] - m.positions[v]))
              << "the spheres of vertices " << u << " and " << v << " meet";
        }
      }
    }
  }
  const TetStats& st = r.stats;
  EXPECT_EQ(st.surface_vertices, surface.mesh.vertex_count());
  EXPECT_EQ(st.surface_triangles, surface.mesh.triangle_count());
  EXPECT_EQ(st.box_vertices, box);
  EXPECT_EQ(interior, st.steiner_points + st.cleanup_points);
  EXPECT_EQ(st.pumped_vertices, pumped);
  std::size_t box_faces = 0;
  for (const std::uint32_t k : m.face_marker) box_faces += k >= tet::kBoxMarker;
  EXPECT_EQ(st.box_triangles, box_faces);
  EXPECT_LE(st.sculpture_flat_surface_mismatches, st.sculpture_mismatches);
  EXPECT_LE(st.sculpture_notes.size(), st.sculpture_mismatches);
  EXPECT_LE(st.slivers_surface, st.slivers_refined);
  EXPECT_LE(st.slivers_left_surface, st.slivers_left);
  if (o.cleanup) {
    EXPECT_LE(st.slivers_left, st.slivers_after_pumping);  // step 4 only removes slivers
  }
  EXPECT_NEAR(st.theorem_bound, 2 * so.epsilon / (so.gamma * (1 - so.epsilon)), 1e-12);

  // Quality, recomputed.
  long double re_max = 0, dih_min = 180;
  std::size_t skinny = 0, slivers = 0, slivers_surface = 0;
  std::array<std::size_t, 5> re_hist{}, dih_hist{};
  const auto bin = [](long double x, const std::array<double, 5>& lower) {
    std::size_t b = 0;
    while (b + 1 < lower.size() && x >= lower[b + 1]) ++b;
    return b;
  };
  for (const auto& c : m.tets) {
    const Point3 &a = m.positions[c[0]], &b = m.positions[c[1]], &cc = m.positions[c[2]],
                 &d = m.positions[c[3]];
    const long double re = test::radius_edge(a, b, cc, d);
    const long double dh = test::min_dihedral_deg(a, b, cc, d);
    re_max = std::max(re_max, re);
    dih_min = std::min(dih_min, dh);
    ++re_hist[bin(re, tet::kRadiusEdgeBins)];
    ++dih_hist[bin(dh, tet::kDihedralBins)];
    if (re > o.ratio) {
      ++skinny;
    } else if (dh < o.sliver_angle_deg) {
      ++slivers;
      std::cerr << "  sliver left: r/l " << static_cast<double>(re) << ", dihedral "
                << static_cast<double>(dh) << ", vertex kinds";
      for (const std::uint32_t v : c) std::cerr << " " << static_cast<int>(m.kind[v]);
      std::cerr << "\n";
      slivers_surface += std::none_of(c.begin(), c.end(), [&](std::uint32_t v) {
        return m.kind[v] == tet::VertexKind::kInterior;
      });
    }
  }
  EXPECT_LE(static_cast<double>(re_max), o.ratio * (1 + 1e-12)) << "a skinny tetrahedron";
  EXPECT_EQ(skinny, 0u);
  EXPECT_EQ(st.skinny_left, 0u);
  // The skinny cells T_n keeps have a protected circumcentre; step 4 tries them too.
  EXPECT_EQ(st.skinny_left, r.final.skinny);
  if (!o.cleanup) {
    EXPECT_EQ(r.refined.skinny, st.skinny_left);
  }
  EXPECT_EQ(r.final.tets, m.tet_count());
  EXPECT_TRUE(near_rel(r.final.radius_edge_max, static_cast<double>(re_max), 1e-9))
      << r.final.radius_edge_max << " reported, " << static_cast<double>(re_max) << " recomputed";
  EXPECT_TRUE(near_rel(r.final.min_dihedral_deg, static_cast<double>(dih_min), 1e-9))
      << r.final.min_dihedral_deg << " reported, " << static_cast<double>(dih_min) << " recomputed";
  EXPECT_EQ(r.final.radius_edge_histogram, re_hist);
  EXPECT_EQ(r.final.dihedral_histogram, dih_hist);
  EXPECT_EQ(r.final.skinny, skinny);
  EXPECT_EQ(r.final.slivers, slivers);
  EXPECT_EQ(st.slivers_left, slivers);
  EXPECT_EQ(st.slivers_left_surface, slivers_surface);
  if (o.cleanup) {
    // Step 4 removes every sliver with an interior vertex.
    EXPECT_EQ(slivers, slivers_surface);
  }

  // Volumes: per region, from the tetrahedra, against the report; the body against the faces
  // around it and against the surface mesh's own enclosed volume.
  const auto vol = test::region_volumes(m);
  std::map<std::uint32_t, std::size_t> count;
  for (const std::uint32_t g : m.tet_region) ++count[g];
  ASSERT_EQ(r.regions.size(), vol.size());
  double total = 0;
  for (const tet::RegionSummary& s : r.regions) {
    ASSERT_TRUE(vol.contains(s.region)) << "region " << s.region;
    EXPECT_EQ(s.tets, count[s.region]) << "region " << s.region;
    EXPECT_TRUE(near_rel(s.volume, vol.at(s.region), 1e-9)) << "region " << s.region;
    if (s.region >= tet::kFirstCavityRegion) {
      EXPECT_EQ(s.void_index, s.region - tet::kFirstCavityRegion);
    }
    total += vol.at(s.region);
  }
  EXPECT_TRUE(near_rel(r.final.volume, total, 1e-9));
  ASSERT_TRUE(vol.contains(tet::kBodyRegion));
  const double body = vol.at(tet::kBodyRegion);
  const double by_faces = test::enclosed_volume_by_faces(m, skin_markers(m));
  EXPECT_TRUE(near_rel(body, by_faces, 1e-9))
      << body << " in the tetrahedra, " << by_faces << " enclosed by the skin faces";
  const double by_surface = mesh::orientation_volume(surface.mesh);
  EXPECT_TRUE(near_rel(body, by_surface, 1e-9))
      << body << " in the tetrahedra, " << by_surface << " enclosed by the surface mesh";
  (void)sk;
}

// The regions across the skin faces: region 1 on the side the normal points away from, and on
// the other (with a box) 2 across an outer skin, 3 + its void across a cavity's.
void check_box(const Skin& sk, const TetOptions& o, const TetResult& r,
               std::set<std::uint32_t> regions) {
  const TetMesh& m = r.mesh;
  std::set<std::uint32_t> got(m.tet_region.begin(), m.tet_region.end());
  EXPECT_EQ(got, regions);
  std::set<std::uint32_t> markers(m.face_marker.begin(), m.face_marker.end());
  for (const std::uint32_t b : box_markers()) EXPECT_TRUE(markers.contains(b)) << "box face " << b;

  // The box: the vertices' bounding box, at least the margin beyond the skin's vertices.
  Point3 lo = m.positions[0], hi = lo, slo = lo, shi = lo;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const Point3& p = m.positions[v];
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    if (m.kind[v] != tet::VertexKind::kSkin) continue;
    slo = {std::min(slo.x, p.x), std::min(slo.y, p.y), std::min(slo.z, p.z)};
    shi = {std::max(shi.x, p.x), std::max(shi.y, p.y), std::max(shi.z, p.z)};
  }
  const double tol = 1e-9 * o.box_margin;
  EXPECT_LE(lo.x, slo.x - o.box_margin + tol);
  EXPECT_LE(lo.y, slo.y - o.box_margin + tol);
  EXPECT_LE(lo.z, slo.z - o.box_margin + tol);
  EXPECT_GE(hi.x, shi.x + o.box_margin - tol);
  EXPECT_GE(hi.y, shi.y + o.box_margin - tol);
  EXPECT_GE(hi.z, shi.z + o.box_margin - tol);
  const double box_volume = (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
  EXPECT_TRUE(near_rel(test::enclosed_volume_by_faces(m, box_markers()), box_volume, 1e-12));

  // The region beyond each skin face.
  std::map<std::array<std::uint32_t, 3>, std::vector<std::uint32_t>> tets_of;
  for (std::size_t t = 0; t < m.tet_count(); ++t) {
    for (std::size_t k = 0; k < 4; ++k) {
      std::array<std::uint32_t, 3> f{};
      std::size_t j = 0;
      for (std::size_t i = 0; i < 4; ++i)
        if (i != k) f[j++] = m.tets[t][i];
      std::sort(f.begin(), f.end());
      tets_of[f].push_back(m.tet_region[t]);
    }
  }
  std::set<std::uint32_t> outer;
  const double body = test::region_volumes(m).at(tet::kBodyRegion);
  const auto vol = test::region_volumes(m);
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const std::uint32_t marker = m.face_marker[f];
    if (marker >= tet::kBoxMarker) continue;
    ASSERT_LT(marker - 1, sk.components().size());
    const SkinComponent& c = sk.components()[marker - 1];
    auto key = m.faces[f];
    std::sort(key.begin(), key.end());
    const auto& rs = tets_of[key];
    ASSERT_EQ(rs.size(), 2u) << "skin face " << f << ": with a box, a tetrahedron on each side";
    const std::uint32_t other = rs[0] == tet::kBodyRegion ? rs[1] : rs[0];
    const std::uint32_t want = c.kind == SkinComponent::Kind::kOuter
                                   ? tet::kSolventRegion
                                   : tet::kFirstCavityRegion + c.region;
    ASSERT_EQ(other, want) << "skin face " << f << " (component " << marker - 1 << ")";
    if (c.kind == SkinComponent::Kind::kOuter) outer.insert(marker);
  }
  // The volumes: each cavity's void is minus what its skin encloses; the solvent is the box
  // less what the outer skins enclose (the body and the cavities).
  for (const std::uint32_t marker : skin_markers(m)) {
    const SkinComponent& c = sk.components()[marker - 1];
    if (c.kind != SkinComponent::Kind::kCavity) continue;
    const std::uint32_t region = tet::kFirstCavityRegion + c.region;
    ASSERT_TRUE(vol.contains(region));
    EXPECT_TRUE(near_rel(vol.at(region), -test::enclosed_volume_by_faces(m, {marker}), 1e-9))
        << "cavity region " << region;
  }
  const double outside = test::enclosed_volume_by_faces(m, outer);
  EXPECT_TRUE(near_rel(vol.at(tet::kSolventRegion), box_volume - outside, 1e-9))
      << vol.at(tet::kSolventRegion) << " solvent, " << box_volume << " box, " << outside
      << " inside the outer skin";
  EXPECT_LT(body, outside * (1 + 1e-12));
}

struct Meshed {
  mesh::SampleResult surface;
  TetResult result;
};

// As skin-tet runs: the samples' triangulation streamed beside the surface mesher
// (sample_stream.hpp), and adopted (every sample of these inputs is a surface vertex).
Meshed run(const Skin& sk, const TetOptions& o, const mesh::SampleOptions& so = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  tet::SampleStream stream;
  Meshed r{mesh::sample_mesh(sk, so, &stream), {}};
  const auto t1 = std::chrono::steady_clock::now();
  r.result = tet::tet_mesh(sk, r.surface, so, o, &stream);
  EXPECT_TRUE(r.result.stats.streamed_triangulation);
  const auto t2 = std::chrono::steady_clock::now();
  std::cerr << "  seconds: surface " << std::chrono::duration<double>(t1 - t0).count()
            << ", volume " << std::chrono::duration<double>(t2 - t1).count() << "\n";
  const auto& q = r.result.final;
  std::cerr << "  " << r.surface.mesh.vertex_count() << " surface vertices, "
            << r.result.mesh.vertex_count() << " vertices, " << q.tets << " tetrahedra ("
            << r.result.stats.steiner_points << " Steiner, " << r.result.stats.cleanup_points
            << " cleanup); r/l max " << q.radius_edge_max << ", dihedral min " << q.min_dihedral_deg
            << ", slivers " << q.slivers << " (" << r.result.t0.slivers << " in T0, "
            << r.result.refined.slivers << " refined)\n";
  return r;
}

// The whole check of one input; the mesh twice (deterministic) when asked. Returns the
// output's quality as the report has it (check_result has checked it against the mesh).
tet::TetQuality check_input(const std::vector<WeightedPoint>& spheres, bool twice,
                            TetOptions o = {}) {
  const Skin sk(spheres, {0.5});
  if (!sk.singular_points().empty()) {
    ADD_FAILURE() << "the skin has singular points";
    return {};
  }
  const mesh::SampleOptions so;
  const Meshed a = run(sk, o, so);
  check_result(sk, a.surface, so, o, a.result);
  const std::set<std::uint32_t> regions(a.result.mesh.tet_region.begin(),
                                        a.result.mesh.tet_region.end());
  if (o.box_margin == 0) {
    EXPECT_EQ(regions, std::set<std::uint32_t>{tet::kBodyRegion});
  }
  if (twice) {
    const Meshed b = run(sk, o, so);
    expect_same_mesh(a.result.mesh, b.result.mesh);
    // Without a stream: the triangulation built after the surface (another numbering of the
    // same cells, so another mesh), checked the same way and deterministic too.
    const TetResult c = tet::tet_mesh(sk, a.surface, so, o);
    EXPECT_FALSE(c.stats.streamed_triangulation);
    check_result(sk, a.surface, so, o, c);
    expect_same_mesh(c.mesh, tet::tet_mesh(sk, a.surface, so, o).mesh);
  }
  return a.result.final;
}

// The target for the least dihedral angle on real molecules (the clean-up aims at
// improve_angle_deg, 15 by default).
constexpr double kLeastDihedralTarget = 10;

TEST(TetMesher, OneSphere) { check_input(one_sphere(), true); }
TEST(TetMesher, TwoSpheres) { check_input(two_spheres(), true); }
TEST(TetMesher, TorusRing) { check_input(test::torus_ring(), false); }
TEST(TetMesher, CubeCorners) { check_input(test::cube_corners(0.75), true); }
TEST(TetMesher, HollowShell) { check_input(hollow_shell(), false); }

TEST(TetMesher, Peptide) {
  const std::string path = peptide_path();
  if (path.empty()) GTEST_SKIP() << "pymol-data is not installed";
  EXPECT_GE(check_input(skin::read_spheres_file(path, {}), false).min_dihedral_deg,
            kLeastDihedralTarget);
}

TEST(TetMesher, Crambin) {
  const std::string path = crambin_path();
  if (path.empty()) GTEST_SKIP() << "no ../shared/data/pdb/1crn.pdb beside the checkout";
  EXPECT_GE(check_input(skin::read_spheres_file(path, {}), false).min_dihedral_deg,
            kLeastDihedralTarget);
}

// Gramicidin's last poor cells (5.2 degrees before the clean-up refined around its points)
// sit among cells twice their size: a point near the circumcentre alone leaves skinny cells.
TEST(TetMesher, GramicidinReachesTheAngleTarget) {
  const std::string path = shared_pdb_path("1grm.pdb");
  if (path.empty()) GTEST_SKIP() << "no ../shared/data/pdb/1grm.pdb beside the checkout";
  EXPECT_GE(check_input(skin::read_spheres_file(path, {}), false).min_dihedral_deg,
            kLeastDihedralTarget);
}

// HIV-1 protease's last poor tetrahedron (11.94 degrees) lay among interior points where no
// trial point made a star of cells all above the improve angle: after a round without
// progress, a star better than the cell it removes is kept and its poor cells tried again.
TEST(TetMesher, HivProteaseReachesTheImproveAngle) {
  const std::string path = pymol_path("tut/1hpv.pdb");
  if (path.empty()) GTEST_SKIP() << "pymol-data is not installed";
  const TetOptions o;
  EXPECT_GE(check_input(skin::read_spheres_file(path, {}), false, o).min_dihedral_deg,
            o.improve_angle_deg);
}

// The solvent box around crambin: its last poor tetrahedron (7.18 degrees) was flat, of four
// surface vertices, and every trial point of weight 0 reached across the skin; a negative
// weight keeps the point's conflict region in the body.
TEST(TetMesher, CrambinBoxReachesTheAngleTarget) {
  const std::string path = crambin_path();
  if (path.empty()) GTEST_SKIP() << "no ../shared/data/pdb/1crn.pdb beside the checkout";
  TetOptions o;
  o.box_margin = 10;
  EXPECT_GE(check_input(skin::read_spheres_file(path, {}), false, o).min_dihedral_deg,
            kLeastDihedralTarget);
}

// Without exudation and clean-up the output is T_n: no weights, and Delaunay (the exact
// insphere test is the power test with zero weights).
TEST(TetMesher, RefinedMeshIsDelaunay) {
  TetOptions o;
  o.exude = false;
  o.cleanup = false;
  for (const auto& spheres : {two_spheres(), test::cube_corners(0.75)}) {
    const Skin sk(spheres, {0.5});
    const mesh::SampleOptions so;
    const Meshed a = run(sk, o, so);
    EXPECT_TRUE(a.result.mesh.weights.empty() ||
                std::all_of(a.result.mesh.weights.begin(), a.result.mesh.weights.end(),
                            [](double w) { return w == 0; }));
    EXPECT_EQ(a.result.stats.pumped_vertices, 0u);
    EXPECT_EQ(a.result.stats.cleanup_points, 0u);
    check_result(sk, a.surface, so, o, a.result);
    // The output is T_n: its report and the refined mesh's agree.
    const auto &f = a.result.final, &n = a.result.refined;
    EXPECT_EQ(f.tets, n.tets);
    EXPECT_EQ(f.radius_edge_max, n.radius_edge_max);
    EXPECT_EQ(f.min_dihedral_deg, n.min_dihedral_deg);
    EXPECT_EQ(f.slivers, n.slivers);
    EXPECT_EQ(f.radius_edge_histogram, n.radius_edge_histogram);
    EXPECT_EQ(f.dihedral_histogram, n.dihedral_histogram);
    EXPECT_EQ(a.result.stats.slivers_refined, n.slivers);
  }
}

// Without step 4 the output's weights are those of the pumping: each within (omega N(x))^2
// (checked in check_result), N(x) the nearest other vertex.
TEST(TetMesher, PumpedWeightsWithinTheBound) {
  TetOptions o;
  o.cleanup = false;
  for (const auto& spheres : {one_sphere(), two_spheres(), test::torus_ring()}) {
    const Skin sk(spheres, {0.5});
    const mesh::SampleOptions so;
    const Meshed a = run(sk, o, so);
    EXPECT_GT(a.result.stats.pumped_vertices, 0u);
    check_result(sk, a.surface, so, o, a.result);
  }
}

TEST(TetMesher, BoxAroundTwoSpheres) {
  TetOptions o;
  o.box_margin = 3;
  const Skin sk(two_spheres(), {0.5});
  const mesh::SampleOptions so;
  const Meshed a = run(sk, o, so);
  check_result(sk, a.surface, so, o, a.result);
  check_box(sk, o, a.result, {tet::kBodyRegion, tet::kSolventRegion});
  expect_same_mesh(a.result.mesh, run(sk, o, so).result.mesh);
  const TetResult c = tet::tet_mesh(sk, a.surface, so, o);
  check_result(sk, a.surface, so, o, c);
  check_box(sk, o, c, {tet::kBodyRegion, tet::kSolventRegion});
}

// The streamed triangulation (sample_stream.hpp) against one built from the surface's
// vertices afterwards: the same cells (the perturbed Delaunay triangulation does not depend on
// the insertion order), valid by the exact check, its points the surface's vertices in order.
// A restart discards what came before; a sample out of order is refused.
std::vector<std::array<std::uint32_t, 4>> sorted_cells(const delaunay::RegularTriangulation& t) {
  std::vector<std::array<std::uint32_t, 4>> out = t.finite_cells();
  for (auto& c : out) std::sort(c.begin(), c.end());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(TetMesher, StreamedTriangulationIsTheSamplesDelaunayTriangulation) {
  for (const auto& spheres : {test::cube_corners(0.75), test::torus_ring()}) {
    const Skin sk(spheres, {0.5});
    tet::SampleStream stream;
    const mesh::SampleResult r = mesh::sample_mesh(sk, {}, &stream);
    tet::SampleStream::Built built = stream.finish();
    EXPECT_EQ(built.points, r.mesh.positions);
    std::string why;
    EXPECT_TRUE(built.dt.is_valid(&why)) << why;
    std::vector<WeightedPoint> points;
    for (const Point3& p : r.mesh.positions) points.push_back({p, 0});
    delaunay::RegularTriangulation after;
    after.insert_all(points);
    const auto cells = sorted_cells(after);
    EXPECT_EQ(sorted_cells(built.dt), cells);

    tet::SampleStream restarted;
    restarted.restart();
    for (std::uint32_t i = 0; i < 100; ++i)
      restarted.sample(i, {0.01 * i, 0.02 * (i % 7), 0.03 * (i % 5)});
    restarted.restart();
    for (std::uint32_t i = 0; i < points.size(); ++i) restarted.sample(i, points[i].p);
    EXPECT_EQ(sorted_cells(restarted.finish().dt), cells);
  }
  tet::SampleStream stream;
  stream.sample(0, {0, 0, 0});
  EXPECT_THROW(stream.sample(2, {1, 0, 0}), std::logic_error);
  // Destroyed before finish() (a surface mesher that threw): the thread stops with samples
  // left and is joined (under the sanitizers: no leak, no use after the stream is gone).
  {
    tet::SampleStream left;
    for (std::uint32_t i = 0; i < 20000; ++i)
      left.sample(i, {std::sin(0.1 * i), std::cos(0.37 * i), 0.001 * i});
  }
}

// A box close to the skin: the clean-up's trial points near the box then fall beyond the
// hull, where a hidden sphere conflicts with the hull's cells whatever its weight; it used to
// enter as a vertex and abort the run ("a hidden sphere became a vertex", at margins 0.2 and
// 0.3 on two spheres). The closest box allowed is one longest surface edge away.
double longest_edge(const mesh::SurfaceMesh& m) {
  double l = 0;
  for (const auto& t : m.triangles)
    for (std::size_t i = 0; i < 3; ++i)
      l = std::max(l, norm(m.positions[t[i]] - m.positions[t[(i + 1) % 3]]));
  return l;
}

TEST(TetMesher, BoxCloseToTheSkin) {
  for (const auto& spheres : {one_sphere(), two_spheres()}) {
    const Skin sk(spheres, {0.5});
    const mesh::SampleOptions so;
    const mesh::SampleResult surface = mesh::sample_mesh(sk, so);
    for (const double factor : {1.0, 1.5}) {
      TetOptions o;
      o.box_margin = factor * longest_edge(surface.mesh);
      const Meshed a = run(sk, o, so);
      check_result(sk, a.surface, so, o, a.result);
      check_box(sk, o, a.result, {tet::kBodyRegion, tet::kSolventRegion});
    }
  }
}

// Closer than that, or so far that the box's size squared leaves the range the predicates
// square again, the option is refused before any work (invalid_argument: skin-tet's exit 2).
TEST(TetMesher, BoxMarginsOutOfRangeAreRefused) {
  const Skin sk(two_spheres(), {0.5});
  const mesh::SampleOptions so;
  const mesh::SampleResult surface = mesh::sample_mesh(sk, so);
  for (const double margin : {1e-300, 0.5 * longest_edge(surface.mesh), 1e100, 1e300}) {
    TetOptions o;
    o.box_margin = margin;
    EXPECT_THROW(tet::tet_mesh(sk, surface, so, o), std::invalid_argument) << margin;
  }
}

void check_box_with_cavity(const std::vector<WeightedPoint>& spheres) {
  TetOptions o;
  o.box_margin = 3;
  const Skin sk(spheres, {0.5});
  ASSERT_EQ(sk.components().size(), 2u);
  const mesh::SampleOptions so;
  const Meshed a = run(sk, o, so);
  check_result(sk, a.surface, so, o, a.result);
  check_box(sk, o, a.result, {tet::kBodyRegion, tet::kSolventRegion, tet::kFirstCavityRegion});
}

TEST(TetMesher, BoxAroundCubeCorners) { check_box_with_cavity(test::cube_corners(0.75)); }
TEST(TetMesher, BoxAroundHollowShell) { check_box_with_cavity(hollow_shell()); }

// The oracle on a real mesh it must reject: each check sees its own defect (the checks above
// could not fail otherwise).
TEST(TetMesher, TheOracleSeesDefectsOfARealMesh) {
  const Skin sk(two_spheres(), {0.5});
  const Meshed a = run(sk, {});
  const TetMesh& m = a.result.mesh;
  const auto& s = a.surface.mesh;
  ASSERT_EQ(test::tets_conform(m), "");
  {
    TetMesh k = m;  // a tetrahedron turned over
    std::swap(k.tets[7][1], k.tets[7][2]);
    EXPECT_NE(test::tets_positively_oriented(k).find("tetrahedron 7 "), std::string::npos);
  }
  {
    TetMesh k = m;  // a tetrahedron missing: a hole
    k.tets.erase(k.tets.begin() + 11);
    k.tet_region.erase(k.tet_region.begin() + 11);
    EXPECT_NE(test::tets_conform(k), "");
  }
  {
    TetMesh k = m;  // a skin face turned over
    std::swap(k.faces[5][0], k.faces[5][1]);
    EXPECT_NE(test::tets_conform(k).find("face 5 "), std::string::npos);
    EXPECT_NE(test::boundary_is_surface(k, s), "");
  }
  {
    TetMesh k = m;  // a skin face missing
    k.faces.pop_back();
    k.face_marker.pop_back();
    EXPECT_NE(test::tets_conform(k).find("not among the faces"), std::string::npos);
    EXPECT_NE(test::boundary_is_surface(k, s), "");
  }
  {
    TetMesh k = m;  // an interior vertex blown up: its link is no longer regular
    if (k.weights.empty()) k.weights.assign(k.vertex_count(), 0);
    const auto x = static_cast<std::uint32_t>(k.vertex_count() - 1);
    ASSERT_EQ(k.kind[x], tet::VertexKind::kInterior);
    double l = std::numeric_limits<double>::infinity();
    for (const auto& c : k.tets)
      if (std::find(c.begin(), c.end(), x) != c.end())
        for (const std::uint32_t v : c)
          if (v != x) l = std::min(l, norm(k.positions[v] - k.positions[x]));
    k.weights[x] = 4 * l * l;
    EXPECT_NE(test::locally_regular(k).find("closer than orthogonal"), std::string::npos);
  }
  {
    TetMesh k = m;  // a vertex of the surface moved by an ulp
    k.positions[3].x = std::nextafter(k.positions[3].x, 1e9);
    EXPECT_NE(test::boundary_is_surface(k, s).find("vertex 3 "), std::string::npos);
  }
  const double body = test::region_volumes(m).at(tet::kBodyRegion);
  TetMesh k = m;  // one tetrahedron less: the volume sees it
  k.tets.pop_back();
  k.tet_region.pop_back();
  EXPECT_FALSE(near_rel(test::region_volumes(k).at(tet::kBodyRegion), body, 1e-9));
}

TEST(TetMesher, ChecksItsOptions) {
  EXPECT_EQ(tet::check_options({}), "");
  const Skin sk(one_sphere(), {0.5});
  const mesh::SampleOptions so;
  const auto surface = mesh::sample_mesh(sk, so);
  std::vector<TetOptions> bad(7);
  bad[0].ratio = 1;
  bad[1].sliver_angle_deg = 0;
  bad[2].sliver_angle_deg = 90;
  bad[3].pump_omega = 0.5;
  bad[4].pump_omega = 0;
  bad[5].box_margin = -1;
  bad[6].box_margin = std::numeric_limits<double>::infinity();
  for (const TetOptions& o : bad) {
    EXPECT_NE(tet::check_options(o), "");
    EXPECT_THROW(tet::tet_mesh(sk, surface, so, o), std::invalid_argument);
  }
}

}  // namespace
}  // namespace skinmesh
