// SPDX-License-Identifier: MIT
// Critical points of height functions on the skin (thesis §3.2): the alternating sum equals
// the Euler characteristic of the skin, 2 chi(dual complex) (Lemma 3.2.1), on random inputs,
// the cube corners (degenerate for the y direction), a torus ring and real molecules; each
// point is on the skin with its normal along the direction, and its kind agrees with the
// heights of nearby skin points found by projection. The Euler characteristic is also taken
// from sources independent of the library's (which computes it from the dual complex's
// simplex counts, its b1 from b0 + b2 - chi): the Betti numbers of the dual complex over GF(2)
// (support/z2_homology), and the V - E + F and genera of a mesh of the skin counted from its
// triangles (support/surface_count).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "skinmesh/mesh/sample_mesher.hpp"
#include "skinmesh/morse/critical_points.hpp"
#include "skinmesh/skin/molecule_io.hpp"
#include "skinmesh/skin/skin.hpp"
#include "support/alpha_members.hpp"
#include "support/skin_inputs.hpp"
#include "support/skin_oracle.hpp"
#include "support/surface_count.hpp"
#include "support/test_random.hpp"
#include "support/z2_homology.hpp"

namespace skinmesh {
namespace {

using morse::CriticalKind;
using skin::Skin;
using test::cube_corners;
using test::random_unit;

TEST(CriticalPoints, OneSphereHasItsPoles) {
  const std::vector<WeightedPoint> one{WeightedPoint::from_radius({1, 2, 3}, 2)};
  const Skin sk(one, {0.5});
  const auto pts = morse::critical_points(sk, {0, 1, 0});
  ASSERT_EQ(pts.size(), 2u);
  const double R = 2 * std::sqrt(0.5);
  for (const auto& p : pts) {
    EXPECT_FALSE(p.degenerate);
    if (p.kind == CriticalKind::kMin) {
      EXPECT_NEAR(p.point.y, 2 - R, 1e-14);
    }
    if (p.kind == CriticalKind::kMax) {
      EXPECT_NEAR(p.point.y, 2 + R, 1e-14);
    }
  }
  const auto box = morse::skin_bounding_box(sk);
  EXPECT_NEAR(box.lo.x, 1 - R, 1e-14);
  EXPECT_NEAR(box.hi.z, 3 + R, 1e-14);
}

// Each critical point: on the skin (oracle), normal parallel to d, and its kind seen in the
// heights of skin points projected along d from x + e t, t tangent.
void check_points(const Skin& sk, Vec3 d, bool use_oracle) {
  d = d / norm(d);
  for (const auto& p : morse::critical_points(sk, d)) {
    const double rho = sk.local_length_scale_in(p.cell, p.point);
    const double f = use_oracle ? test::skin_oracle_value(sk.spheres(), sk.shrink(), p.point)
                                : sk.value_in(p.cell, p.point);
    EXPECT_LE(std::abs(f), 1e-10 * rho * rho);
    const Vec3 g = sk.gradient_in(p.cell, p.point);
    EXPECT_LE(norm(cross(g / norm(g), d)), 1e-9);
    if (p.degenerate || p.margin < 1e-3 * rho) continue;  // neighbours may leave the patch
    const Vec3 helper = std::abs(d.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    Vec3 t1 = cross(d, helper);
    t1 = t1 / norm(t1);
    const Vec3 t2 = cross(d, t1);
    const double h0 = dot(d, p.point - Point3{});
    const double e = 1e-3 * std::min(rho, p.margin);
    // A saddle's descending cone can be narrow (one small Hessian eigenvalue): sample every
    // 2 degrees there, every 45 degrees around extrema.
    const int directions = p.kind == CriticalKind::kSaddle ? 180 : 8;
    int above = 0, below = 0;
    for (int k = 0; k < directions; ++k) {
      const double a = 2 * M_PI * k / directions;
      const Point3 q = p.point + e * (std::cos(a) * t1 + std::sin(a) * t2);
      const auto c = sk.project(q, d);
      ASSERT_TRUE(c.has_value());
      const double h = dot(d, c->point - Point3{});
      (h > h0 ? above : below) += 1;
    }
    if (p.kind == CriticalKind::kMin) {
      EXPECT_EQ(above, 8);
    }
    if (p.kind == CriticalKind::kMax) {
      EXPECT_EQ(below, 8);
    }
    if (p.kind == CriticalKind::kSaddle) {
      EXPECT_GE(above, 1);
      EXPECT_GE(below, 1) << "saddle at (" << p.point.x << "," << p.point.y << "," << p.point.z
                          << ") cell " << int(p.cell.dim) << ":" << p.cell.index << " margin "
                          << p.margin << " rho " << rho << " w " << sk.weight(p.cell);
    }
  }
}

// The random inputs: 120 sets of 2 to 30 spheres in boxes of 1.5 to 6, shrink 0.3, 0.5, 0.7
// in turn, height along y or a random direction in turn.
struct RandomInput {
  std::vector<WeightedPoint> spheres;
  double shrink;
  Vec3 direction;
};
std::vector<RandomInput> random_inputs() {
  test::Rng rng;
  std::vector<RandomInput> out;
  for (int config = 0; config < 120; ++config) {
    const int n = rng.uniform_int(2, 30);
    const double box = rng.uniform(1.5, 6);
    RandomInput in;
    for (int i = 0; i < n; ++i)
      in.spheres.push_back(
          WeightedPoint::from_radius(test::uniform_point(rng, 0, box), rng.uniform(0.3, 1.3)));
    in.shrink = config % 3 == 0 ? 0.3 : (config % 3 == 1 ? 0.5 : 0.7);
    in.direction = config % 2 ? Vec3{0, 1, 0} : random_unit(rng);
    out.push_back(std::move(in));
  }
  return out;
}

TEST(CriticalPoints, AlternatingSumIsTwiceTheDualComplexEuler) {
  int inputs = 0;
  for (const RandomInput& in : random_inputs()) {
    const Skin sk(in.spheres, {in.shrink});
    ASSERT_TRUE(sk.singular_points().empty());
    const auto counts = morse::count_critical_points(sk, in.direction);
    EXPECT_EQ(counts.euler(), sk.euler())
        << "config " << inputs << " n=" << in.spheres.size() << " s=" << in.shrink;
    if (inputs < 40) check_points(sk, in.direction, in.spheres.size() <= 10);
    ++inputs;
  }
  EXPECT_GE(inputs, 100);
}

// b0, b1, b2 of the skin's dual complex over GF(2), from its simplices alone.
std::array<long long, 3> z2_betti_of(const Skin& sk) {
  const auto b = test::oracle::z2_betti(test::members(sk.alpha_complex(), sk.dual_complex()));
  EXPECT_EQ(b[3], 0);  // a complex in R^3
  return {b[0], b[1], b[2]};
}
long long twice_euler(const std::array<long long, 3>& b) { return 2 * (b[0] - b[1] + b[2]); }

// The critical points' sum against 2 (b0 - b1 + b2) with the b's from GF(2) ranks, and the
// library's Betti numbers (union-find, voids, then b1 from chi) against the same ranks.
TEST(CriticalPoints, EulerAgreesWithTheHomologyOracle) {
  int inputs = 0;
  for (const RandomInput& in : random_inputs()) {
    SCOPED_TRACE(testing::Message() << "config " << inputs << " n=" << in.spheres.size()
                                    << " s=" << in.shrink);
    const Skin sk(in.spheres, {in.shrink});
    ASSERT_TRUE(sk.singular_points().empty());
    const auto z = z2_betti_of(sk);
    EXPECT_EQ(sk.dual_topology().betti, z);
    EXPECT_EQ(morse::count_critical_points(sk, in.direction).euler(), twice_euler(z));
    EXPECT_EQ(sk.euler(), twice_euler(z));
    ++inputs;
  }
  EXPECT_GE(inputs, 100);
  for (const double r : {0.45, 0.6, 0.75, 0.8, 0.9}) {
    const Skin sk(cube_corners(r), {0.5});
    const auto z = z2_betti_of(sk);
    EXPECT_EQ(sk.dual_topology().betti, z) << "r=" << r;
    EXPECT_EQ(morse::count_critical_points(sk, {0.3, 0.8, 0.52}).euler(), twice_euler(z))
        << "r=" << r;
  }
}

// The skin's Euler characteristic from its mesh (Algorithm 4.2, shrink 1/2): V - E + F of the
// triangles equal to the critical points' sum, one mesh component per skin component
// (b0 + b2 by GF(2) ranks), the genera summing to b1.
void expect_mesh_agrees(const Skin& sk, Vec3 d) {
  const mesh::SampleResult r = mesh::sample_mesh(sk);
  const test::oracle::SurfaceCount c = test::oracle::count_surface(r.mesh.triangles);
  const auto z = z2_betti_of(sk);
  ASSERT_GT(c.triangles, 0u);
  EXPECT_TRUE(c.closed);
  EXPECT_EQ(c.euler, morse::count_critical_points(sk, d).euler());
  EXPECT_EQ(c.euler, sk.euler());
  EXPECT_EQ(static_cast<long long>(c.component_euler.size()), z[0] + z[2]);
  EXPECT_EQ(c.genus_sum(), z[1]);
}

TEST(CriticalPoints, EulerAgreesWithTheMeshOfTheSkin) {
  int meshed = 0;
  for (const RandomInput& in : random_inputs()) {
    if (in.shrink != 0.5) continue;
    SCOPED_TRACE(testing::Message() << "config " << meshed << " of shrink 1/2, n="
                                    << in.spheres.size());
    const Skin sk(in.spheres, {0.5});
    ASSERT_TRUE(sk.singular_points().empty());
    expect_mesh_agrees(sk, in.direction);
    ++meshed;
  }
  EXPECT_EQ(meshed, 40);
  for (const double r : {0.45, 0.6, 0.75, 0.8, 0.9}) {
    SCOPED_TRACE(testing::Message() << "cube corners, r=" << r);
    expect_mesh_agrees(Skin(cube_corners(r), {0.5}), {0.3, 0.8, 0.52});
  }
}

TEST(CriticalPoints, CubeCornersDegenerateAndTilted) {
  // Not r = sqrt(1/2) or sqrt(3/4): there diagonal balls are tangent at a face or the cube's
  // centre, w_X = 0 at the centre of that mixed cell and the skin has a conical point there, so
  // it is no smooth surface and Morse theory does not apply.
  for (const double r : {0.45, 0.6, 0.75, 0.8, 0.9}) {
    for (const double s : {0.3, 0.5, 0.7}) {
      const Skin sk(cube_corners(r), {s});
      EXPECT_TRUE(sk.singular_points().empty());
      const auto y = morse::count_critical_points(sk, {0, 1, 0});
      EXPECT_EQ(y.euler(), sk.euler()) << "r=" << r << " s=" << s;
      const auto g = morse::count_critical_points(sk, {0.3, 0.8, 0.52});
      EXPECT_EQ(g.euler(), sk.euler()) << "r=" << r << " s=" << s;
      check_points(sk, {0.3, 0.8, 0.52}, true);
    }
  }
  for (const double r : {std::sqrt(0.5), std::sqrt(0.75)}) {
    const Skin sk(cube_corners(r), {0.5});
    EXPECT_FALSE(sk.singular_points().empty()) << "r=" << r;
  }
  // the axis direction meets critical points on cell faces (the symmetry planes)
  const Skin sk(cube_corners(0.75), {0.5});
  EXPECT_GT(morse::count_critical_points(sk, {0, 1, 0}).degenerate, 0u);
}

TEST(CriticalPoints, TorusRing) {
  const Skin sk(test::torus_ring(), {0.5});
  EXPECT_EQ(sk.euler(), 0);
  for (const Vec3 d : {Vec3{0, 1, 0}, Vec3{0, 0, 1}, Vec3{0.2, 0.5, 0.9}}) {
    const auto c = morse::count_critical_points(sk, d);
    EXPECT_EQ(c.euler(), 0);
    check_points(sk, d, false);
  }
  // lifted off the plane a little, so that the triangulation is 3D
  std::vector<WeightedPoint> bumpy = test::torus_ring();
  test::Rng rng;
  for (auto& b : bumpy) b.p.z += rng.uniform(-0.05, 0.05);
  const Skin sk3(bumpy, {0.5});
  EXPECT_EQ(morse::count_critical_points(sk3, {0, 1, 0}).euler(), sk3.euler());
  EXPECT_EQ(sk3.euler(), 0);
}

TEST(CriticalPoints, BoundingBoxHoldsTheSkin) {
  test::Rng rng;
  for (int config = 0; config < 10; ++config) {
    std::vector<WeightedPoint> sp;
    for (int i = 0; i < 8; ++i)
      sp.push_back(
          WeightedPoint::from_radius(test::uniform_point(rng, 0, 3), rng.uniform(0.3, 1.2)));
    const Skin sk(sp, {0.5});
    const auto box = morse::skin_bounding_box(sk);
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (int k = 0; k < 3000; ++k) {
      const Point3 c = sp[rng.index(sp.size())].p;
      for (const auto& x : sk.intersect_ray(c, random_unit(rng))) {
        for (int a = 0; a < 3; ++a) {
          lo[a] = std::min(lo[a], x.point[a]);
          hi[a] = std::max(hi[a], x.point[a]);
        }
      }
    }
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(box.lo[a], lo[a] + 1e-12);
      EXPECT_GE(box.hi[a], hi[a] - 1e-12);
      EXPECT_GT(box.lo[a], lo[a] - 0.05);  // and tight: sampled skin points come close
      EXPECT_LT(box.hi[a], hi[a] + 0.05);
    }
  }
}

TEST(CriticalPoints, Molecules) {
  const auto files = test::molecule_files(std::filesystem::path(SKINMESH_SOURCE_DIR) / ".." /
                                          "shared" / "data" / "pdb");
  if (files.empty()) GTEST_SKIP() << "no molecule files (pymol-data, ../shared/data/pdb)";
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const std::vector<WeightedPoint> sp = skin::read_spheres_file(f.string(), {});
    if (sp.size() > 8000) continue;  // the large assemblies are benchmarks, not tests
    const Skin sk(sp, {0.5});
    const auto c = morse::count_critical_points(sk, {0, 1, 0});
    EXPECT_EQ(c.euler(), sk.euler()) << f << ": min " << c.min << " saddle " << c.saddle << " max "
                                     << c.max << " degenerate " << c.degenerate;
    if (sp.size() > 5000) continue;  // the ranks of the largest take 0.6 GB
    const auto z = z2_betti_of(sk);
    EXPECT_EQ(sk.dual_topology().betti, z);
    EXPECT_EQ(c.euler(), twice_euler(z));
  }
}

}  // namespace
}  // namespace skinmesh
