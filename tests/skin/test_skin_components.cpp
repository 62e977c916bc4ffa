// SPDX-License-Identifier: MIT
// Components of the skin (thesis §4.3): one per component and per bounded void of the dual
// complex, each with a seed on the skin and the outward normal there. Checked with the QP
// oracle (small inputs), by the sign of F on both sides of the seed, and on shapes whose
// components are known by construction (a hollow shell, a ball inside a hollow shell, nested
// shells, molecules).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "skinmesh/skin/molecule_io.hpp"
#include "skinmesh/skin/skin.hpp"
#include "support/skin_inputs.hpp"
#include "support/skin_oracle.hpp"
#include "support/test_random.hpp"

namespace skinmesh {
namespace {

using skin::Skin;
using skin::SkinComponent;

// Every component: the counts by kind, seed on the skin, F changes sign across it along the
// normal (outside along +n), and the body side is the named body component.
void check_components(const Skin& sk, bool use_oracle) {
  const auto& topo = sk.dual_topology();
  const auto& comps = sk.components();
  ASSERT_EQ(comps.size(), static_cast<std::size_t>(topo.betti[0] + topo.betti[2]));
  std::size_t outer = 0, cavity = 0;
  for (const SkinComponent& c : comps) {
    (c.kind == SkinComponent::Kind::kOuter ? outer : cavity) += 1;
    const double rho = sk.local_length_scale_in(c.cell, c.seed);
    const double f =
        use_oracle ? test::skin_oracle_value(sk.spheres(), sk.shrink(), c.seed) : sk.value(c.seed);
    EXPECT_LE(std::abs(f), 1e-10 * rho * rho);
    EXPECT_NEAR(norm(c.normal), 1.0, 1e-12);
    const double h = 1e-4 * rho;
    EXPECT_GT(sk.value(c.seed + h * c.normal), 0);
    EXPECT_LT(sk.value(c.seed - h * c.normal), 0);
    EXPECT_EQ(sk.body_component(c.seed - h * c.normal), c.body);
    if (c.kind == SkinComponent::Kind::kCavity) {
      EXPECT_LT(c.region, static_cast<std::uint32_t>(topo.betti[2]));
    }
  }
  EXPECT_EQ(outer, static_cast<std::size_t>(topo.betti[0]));
  EXPECT_EQ(cavity, static_cast<std::size_t>(topo.betti[2]));
}

TEST(SkinComponents, RandomInputsHaveOnePerComponentAndVoid) {
  test::Rng rng;
  std::size_t multi = 0;
  for (int config = 0; config < 100; ++config) {
    const int n = rng.uniform_int(2, 40);
    const double box = rng.uniform(2, 10);
    std::vector<WeightedPoint> sp;
    for (int i = 0; i < n; ++i)
      sp.push_back(
          WeightedPoint::from_radius(test::uniform_point(rng, 0, box), rng.uniform(0.3, 1.5)));
    const double s = config % 3 == 0 ? 0.3 : (config % 3 == 1 ? 0.5 : 0.7);
    const Skin sk(sp, {s});
    ASSERT_TRUE(sk.singular_points().empty());
    check_components(sk, n <= 10);
    multi += sk.components().size() > 1 ? 1u : 0u;
  }
  EXPECT_GT(multi, 20u);
}

TEST(SkinComponents, HollowShellHasAnOuterSkinAndACavity) {
  const Skin sk(test::ball_shell(5, 1.2, 200), {0.5});
  ASSERT_EQ(sk.dual_topology().betti[2], 1);
  check_components(sk, false);
  ASSERT_EQ(sk.components().size(), 2u);
  const SkinComponent& out = sk.components()[0];
  const SkinComponent& cav = sk.components()[1];
  EXPECT_EQ(out.kind, SkinComponent::Kind::kOuter);
  EXPECT_EQ(out.region, skin::kNone);
  EXPECT_EQ(cav.kind, SkinComponent::Kind::kCavity);
  EXPECT_EQ(cav.region, 0u);
  EXPECT_GT(norm(out.seed - Point3{}), 5.0);
  EXPECT_LT(norm(cav.seed - Point3{}), 5.0);
  // outward from the body: away from the centre outside, towards it in the cavity
  EXPECT_GT(dot(out.normal, out.seed - Point3{}), 0);
  EXPECT_LT(dot(cav.normal, cav.seed - Point3{}), 0);
}

TEST(SkinComponents, BallInsideAHollowShellIsItsOwnComponent) {
  std::vector<WeightedPoint> sp = test::ball_shell(5, 1.2, 200);
  sp.push_back(WeightedPoint::from_radius({0.3, -0.2, 0.1}, 1.0));
  const Skin sk(sp, {0.5});
  ASSERT_EQ(sk.dual_topology().betti[0], 2);
  ASSERT_EQ(sk.dual_topology().betti[2], 1);
  check_components(sk, false);
  ASSERT_EQ(sk.components().size(), 3u);
  int inner = 0;
  for (const SkinComponent& c : sk.components()) {
    if (c.body == sk.dual_topology().component[200]) {
      ++inner;
      // the small ball's skin is its shrunk sphere; it faces the shell's cavity, not the outside
      EXPECT_EQ(c.kind, SkinComponent::Kind::kOuter);
      EXPECT_EQ(c.region, 0u);
      EXPECT_NEAR(norm(c.seed - Point3{0.3, -0.2, 0.1}), std::sqrt(0.5), 1e-12);
    }
  }
  EXPECT_EQ(inner, 1);
}

TEST(SkinComponents, NestedShellsHaveFourComponents) {
  std::vector<WeightedPoint> sp = test::ball_shell(10, 1.6, 500);
  for (const WeightedPoint& b : test::ball_shell(4, 1.1, 150)) sp.push_back(b);
  const Skin sk(sp, {0.5});
  ASSERT_EQ(sk.dual_topology().betti[0], 2);
  ASSERT_EQ(sk.dual_topology().betti[2], 2);
  check_components(sk, false);
  std::size_t radii_below_4 = 0, radii_above_10 = 0;
  for (const SkinComponent& c : sk.components()) {
    const double r = norm(c.seed - Point3{});
    radii_below_4 += r < 4 ? 1 : 0;
    radii_above_10 += r > 10 ? 1 : 0;
  }
  EXPECT_EQ(radii_below_4, 1u);   // the inner shell's cavity
  EXPECT_EQ(radii_above_10, 1u);  // the outer shell's outside
}

TEST(SkinComponents, LowerDimensionalInputs) {
  const std::vector<std::vector<WeightedPoint>> cases = {
      {WeightedPoint::from_radius({0, 0, 0}, 1)},
      {WeightedPoint::from_radius({0, 0, 0}, 1), WeightedPoint::from_radius({1.5, 0, 0}, 1)},
      {WeightedPoint::from_radius({0, 0, 0}, 1), WeightedPoint::from_radius({3, 0, 0}, 1)},
      {WeightedPoint::from_radius({0, 0, 0}, 1), WeightedPoint::from_radius({1.5, 0, 0}, 1),
       WeightedPoint::from_radius({0.7, 1.2, 0}, 1)},
      {WeightedPoint::from_radius({0, 0, 0}, 1), WeightedPoint::from_radius({1.5, 0, 0}, 1),
       WeightedPoint::from_radius({3, 0, 0}, 1), WeightedPoint::from_radius({6, 0, 0}, 1)}};
  for (const auto& sp : cases) {
    const Skin sk(sp, {0.5});
    check_components(sk, true);
  }
}

// Tangent balls and zero radii: the skin pinches to a double cone or shrinks to a point there.
TEST(SkinComponents, SingularSkinsAreFlagged) {
  const std::vector<WeightedPoint> tangent{WeightedPoint::from_radius({0, 0, 0}, 1),
                                           WeightedPoint::from_radius({2, 0, 0}, 1)};
  const Skin a(tangent, {0.5});
  ASSERT_EQ(a.singular_points().size(), 1u);
  EXPECT_EQ(a.singular_points()[0].dim, 1);
  EXPECT_NEAR(norm(a.centre(a.singular_points()[0]) - Point3{1, 0, 0}), 0, 1e-15);
  const std::vector<WeightedPoint> point{WeightedPoint::from_radius({0, 0, 0}, 0),
                                         WeightedPoint::from_radius({5, 0, 0}, 1)};
  const Skin b(point, {0.5});
  ASSERT_EQ(b.singular_points().size(), 1u);
  EXPECT_EQ(b.singular_points()[0].dim, 0);
  const std::vector<WeightedPoint> apart{WeightedPoint::from_radius({0, 0, 0}, 1),
                                         WeightedPoint::from_radius({2.001, 0, 0}, 1)};
  EXPECT_TRUE(Skin(apart, {0.5}).singular_points().empty());
}

TEST(SkinComponents, Molecules) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const char* p :
       {"/usr/share/pymol/data/demo/pept.pdb", "/usr/share/pymol/data/tut/1hpv.pdb"}) {
    if (std::filesystem::exists(p, ec)) files.emplace_back(p);
  }
  const auto shared = std::filesystem::path(SKINMESH_SOURCE_DIR) / ".." / "shared" / "data" / "pdb";
  for (const char* name : {"1crn.pqr", "1t7i.pdb", "1a8o.pqr"}) {
    if (std::filesystem::exists(shared / name, ec)) files.push_back(shared / name);
  }
  if (files.empty()) GTEST_SKIP() << "no molecule files (pymol-data, ../shared/data/pdb)";
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const std::vector<WeightedPoint> sp = skin::read_spheres_file(f.string(), {});
    const Skin sk(sp, {0.5});
    check_components(sk, false);
  }
}

}  // namespace
}  // namespace skinmesh
