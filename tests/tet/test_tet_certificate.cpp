// SPDX-License-Identifier: MIT
// The tetrahedral mesh's certificate (tet_certificate.hpp) holds on a mesh the mesher made and
// fails, naming the defect, on each defect put into a copy of it: an inverted tetrahedron, a
// face listed twice, a boundary triangle left out of the faces, a face reversed, a wrong
// marker, a tetrahedron moved to another region, a tetrahedron removed, a facet made
// irregular by a weight, a report figure changed. The copy is given as the mesh both written
// and built, so each defect reaches the check meant for it.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "skinmesh/mesh/sample_mesher.hpp"
#include "skinmesh/skin/skin.hpp"
#include "skinmesh/tet/tet_certificate.hpp"
#include "skinmesh/tet/tet_mesher.hpp"

namespace skinmesh {
namespace {

using tet::TetResult;

struct Fixture {
  mesh::SampleResult surface;
  TetResult result;
};

const Fixture& two_spheres() {
  static const Fixture f = [] {
    const std::vector<WeightedPoint> spheres{WeightedPoint::from_radius({0, 0, 0}, 1),
                                             WeightedPoint::from_radius({1.5, 0, 0}, 1)};
    const skin::Skin sk(spheres, {0.5});
    const mesh::SampleOptions so;
    Fixture x{mesh::sample_mesh(sk, so), {}};
    x.result = tet::tet_mesh(sk, x.surface, so, {});
    return x;
  }();
  return f;
}

std::vector<std::string> certify(const TetResult& r) {
  return tet::certify_tets(r.mesh, two_spheres().surface.mesh, r, tet::TetOptions{}.ratio);
}

// The failures of the fixture's result changed by `defect`, which must include one
// containing `says`.
void expect_failure(const std::function<void(TetResult&)>& defect, const std::string& says) {
  TetResult r = two_spheres().result;
  defect(r);
  const std::vector<std::string> failures = certify(r);
  const bool named = std::any_of(failures.begin(), failures.end(), [&](const std::string& f) {
    return f.find(says) != std::string::npos;
  });
  std::string all;
  for (const std::string& f : failures) all += "\n  " + f;
  EXPECT_TRUE(named) << "no failure says \"" << says << "\"; the failures:" << all;
}

// An interior vertex and a tetrahedron that has it.
std::pair<std::uint32_t, std::size_t> interior_corner(const tet::TetMesh& m) {
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    for (const std::uint32_t v : m.tets[t])
      if (m.kind[v] == tet::VertexKind::kInterior) return {v, t};
  return {0, 0};
}

TEST(TetCertificate, HoldsOnTheMeshersMesh) {
  const Fixture& f = two_spheres();
  ASSERT_GT(f.result.mesh.tet_count(), 100u);
  const std::vector<std::string> failures = certify(f.result);
  std::string all;
  for (const std::string& s : failures) all += "\n  " + s;
  EXPECT_TRUE(failures.empty()) << all;
}

TEST(TetCertificate, SeesAnInvertedTetrahedron) {
  expect_failure([](TetResult& r) { std::swap(r.mesh.tets[7][0], r.mesh.tets[7][1]); },
                 "not positively oriented");
}

TEST(TetCertificate, SeesAFaceListedTwice) {
  expect_failure(
      [](TetResult& r) {
        r.mesh.faces.push_back(r.mesh.faces[3]);
        r.mesh.face_marker.push_back(r.mesh.face_marker[3]);
      },
      "listed");
}

TEST(TetCertificate, SeesABoundaryTriangleMissingFromTheFaces) {
  expect_failure(
      [](TetResult& r) {
        r.mesh.faces.erase(r.mesh.faces.begin() + 5);
        r.mesh.face_marker.erase(r.mesh.face_marker.begin() + 5);
      },
      "not among the faces");
}

TEST(TetCertificate, SeesAReversedFace) {
  expect_failure([](TetResult& r) { std::swap(r.mesh.faces[2][0], r.mesh.faces[2][1]); },
                 "reversed");
}

TEST(TetCertificate, SeesAWrongMarker) {
  expect_failure([](TetResult& r) { r.mesh.face_marker[4] = 999; }, "neither a skin's");
}

TEST(TetCertificate, SeesATetrahedronInAnotherRegion) {
  expect_failure([](TetResult& r) { r.mesh.tet_region[11] = tet::kSolventRegion; },
                 "not among the faces");
}

TEST(TetCertificate, SeesAMissingTetrahedron) {
  expect_failure(
      [](TetResult& r) {
        const auto [v, t] = interior_corner(r.mesh);
        (void)v;
        r.mesh.tets.erase(r.mesh.tets.begin() + static_cast<std::ptrdiff_t>(t));
        r.mesh.tet_region.erase(r.mesh.tet_region.begin() + static_cast<std::ptrdiff_t>(t));
      },
      "volume");
}

TEST(TetCertificate, SeesAnIrregularFacet) {
  // A weight far above its neighbours' distances makes the vertex's sphere swallow the
  // orthospheres across its link: the facets there are no longer locally regular.
  expect_failure(
      [](TetResult& r) {
        const auto [v, t] = interior_corner(r.mesh);
        (void)t;
        if (r.mesh.weights.empty()) r.mesh.weights.assign(r.mesh.vertex_count(), 0.0);
        r.mesh.weights[v] = 100;
      },
      "not locally regular");
}

// The facet checks run in two ranges of the facets' least vertex (one per thread): a defect
// is seen at either end of the vertex order.
TEST(TetCertificate, SeesDefectsAtEitherEndOfTheVertexOrder) {
  const tet::TetMesh& m = two_spheres().result.mesh;
  std::uint32_t first = 0, last = 0;  // the interior vertices of least and greatest number
  bool any = false;
  for (std::uint32_t v = 0; v < m.vertex_count(); ++v) {
    if (m.kind[v] != tet::VertexKind::kInterior) continue;
    if (!any) first = v;
    last = v;
    any = true;
  }
  ASSERT_TRUE(any);
  ASSERT_LT(first, last);
  // The tetrahedra whose least vertex is least and greatest.
  std::size_t low = 0, high = 0;
  auto least = [&](std::size_t t) { return *std::min_element(m.tets[t].begin(), m.tets[t].end()); };
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    if (least(t) < least(low)) low = t;
    if (least(t) > least(high)) high = t;
  }
  for (const std::uint32_t v : {first, last}) {
    SCOPED_TRACE("weight on vertex " + std::to_string(v));
    expect_failure(
        [v](TetResult& r) {
          if (r.mesh.weights.empty()) r.mesh.weights.assign(r.mesh.vertex_count(), 0.0);
          r.mesh.weights[v] = 100;
        },
        "not locally regular");
  }
  for (const std::size_t t : {low, high}) {
    SCOPED_TRACE("tetrahedron " + std::to_string(t) + " moved to the solvent");
    expect_failure([t](TetResult& r) { r.mesh.tet_region[t] = tet::kSolventRegion; },
                   "not among the faces");
  }
}

TEST(TetCertificate, SeesAReportFigureThatIsNotTheMeshs) {
  expect_failure([](TetResult& r) { r.final.dihedral_histogram[4] += 1; },
                 "dihedral histogram");
  expect_failure([](TetResult& r) { r.final.min_dihedral_deg += 1; }, "smallest dihedral");
}

}  // namespace
}  // namespace skinmesh
