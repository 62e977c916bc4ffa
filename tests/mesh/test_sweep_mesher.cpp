// SPDX-License-Identifier: MIT
// The sweeping mesher (thesis §3.4, in part: mesh/sweep_mesher.hpp). Oracles independent of the
// sweep: the certificate (closed, manifold, oriented, the skin's Euler characteristic and
// components, no self-intersection by exact predicates), every vertex on the skin by the
// definitional value (support/skin_oracle) for the small inputs, the counts of the critical
// points of shapes with known structure, and determinism; the quality pass on a spoiled mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "../../mesh/src/surface_improve.hpp"
#include "../../mesh/src/surface_refine.hpp"
#include "skinmesh/mesh/mesh_certificate.hpp"
#include "skinmesh/mesh/sample_mesher.hpp"
#include "skinmesh/mesh/sweep_mesher.hpp"
#include "skinmesh/morse/morse_smale.hpp"
#include "skinmesh/morse/simplify.hpp"
#include "skinmesh/skin/molecule_io.hpp"
#include "skinmesh/skin/skin.hpp"
#include "support/skin_inputs.hpp"
#include "support/skin_oracle.hpp"

namespace skinmesh {
namespace {

using skin::Skin;

// Conditions [L] and [U] (thesis §3.4.3, C = 0.08, Q = 1.65), recomputed here from the
// positions and rho: the edges [L] refuses and the triangles [U] refuses.
std::pair<std::size_t, std::size_t> condition_failures(const mesh::SurfaceMesh& m) {
  const double C = 0.08, Q = 1.65;
  std::size_t short_edges = 0, large = 0;
  for (const auto& t : m.triangles) {
    const Point3 &a = m.positions[t[0]], &b = m.positions[t[1]], &c = m.positions[t[2]];
    const double la = norm(b - c), lb = norm(c - a), lc = norm(a - b);
    const double R = la * lb * lc / (2 * norm(cross(b - a, c - a)));
    if (!(R < C * Q * std::min({m.rho[t[0]], m.rho[t[1]], m.rho[t[2]]}))) ++large;
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t u = t[static_cast<std::size_t>(j)], w = t[static_cast<std::size_t>((j + 1) % 3)];
      if (u < w && !(norm(m.positions[u] - m.positions[w]) / 2 > C / Q * std::max(m.rho[u], m.rho[w])))
        ++short_edges;
    }
  }
  return {short_edges, large};
}

mesh::SweepResult expect_certified_with(const Skin& sk, const mesh::SweepOptions& o) {
  const auto r = mesh::sweep_mesh(sk, o);
  EXPECT_TRUE(r.ok) << r.status;
  if (!r.ok) return r;
  mesh::MeshClaims claims;
  claims.components = sk.components().size();
  claims.euler = sk.euler();
  const auto cert = mesh::certify(r.mesh, claims);
  EXPECT_TRUE(cert.holds()) << cert.reason();
  EXPECT_FALSE(cert.self_intersections);
  // The floor wherever the sweep succeeds; where the refinement left Conditions [L]
  // and [U] holding (checked again here), the bound they prove.
  EXPECT_GE(cert.min_angle_deg, 21.0);
  const auto [short_edges, large] = condition_failures(r.mesh);
  EXPECT_EQ(short_edges, r.short_edges);
  EXPECT_EQ(large, r.large_triangles);
  if (r.conditions_hold()) {
    EXPECT_GE(cert.min_angle_deg, std::asin(1 / (1.65 * 1.65)) * 180 / M_PI);
  }
  // No triangle turned over against the skin's normal at its corners (a fold).
  for (const auto& t : r.mesh.triangles) {
    const Vec3 n = cross(r.mesh.positions[t[1]] - r.mesh.positions[t[0]],
                         r.mesh.positions[t[2]] - r.mesh.positions[t[0]]);
    for (const std::uint32_t v : t) EXPECT_GT(dot(n, sk.normal(r.mesh.positions[v])), 0);
  }
  std::printf("[ figures  ] %zu vertices, %zu triangles, min angle %.2f, %zu bowls %zu creeps "
              "%zu wings %zu joins %zu seals, %zu flips %zu moves\n",
              r.mesh.vertex_count(), r.mesh.triangle_count(), cert.min_angle_deg, r.creations,
              r.creeps, r.wings, r.joins, r.seals, r.flips, r.moves);
  // Every vertex on the skin: the library's value everywhere, the oracle's on small inputs.
  const bool small = sk.spheres().size() <= 12;
  for (std::size_t v = 0; v < r.mesh.vertex_count(); ++v) {
    const Point3 p = r.mesh.positions[v];
    const double rho = sk.local_length_scale(p);
    EXPECT_LE(std::abs(sk.value(p)), 1e-9 * rho * rho) << "vertex " << v;
    if (small && v % 7 == 0) {
      EXPECT_LE(std::abs(test::skin_oracle_value(sk.spheres(), sk.shrink(), p)), 1e-9 * rho * rho)
          << "vertex " << v;
    }
  }
  return r;
}

mesh::SweepResult expect_certified(const Skin& sk, Vec3 d = {0, 1, 0}) {
  mesh::SweepOptions o;
  o.direction = d;
  return expect_certified_with(sk, o);
}

TEST(SweepMesher, OneSphere) {
  const std::vector<WeightedPoint> one{WeightedPoint::from_radius({1, 2, 3}, 1.5)};
  const Skin sk(one, {0.5});
  const auto r = expect_certified(sk);
  EXPECT_TRUE(r.conditions_hold());
  EXPECT_EQ(r.creations, 1u);
  EXPECT_EQ(r.after.min + r.after.saddle + r.after.max, 2u);
}

TEST(SweepMesher, TwoSpheresAcrossAndAlongTheAxis) {
  const std::vector<WeightedPoint> two{WeightedPoint::from_radius({0, 0, 0}, 1),
                                       WeightedPoint::from_radius({1.5, 0, 0}, 1)};
  const Skin sk(two, {0.5});
  const auto across = expect_certified(sk, {0, 1, 0});
  EXPECT_EQ(across.before.saddle, 2u);
  EXPECT_EQ(across.creations, 2u);  // a bowl at each sphere's minimum, joined at the neck
  EXPECT_GT(across.joins, 0u);
  const auto along = expect_certified(sk, {1, 0, 0});
  EXPECT_EQ(along.before.saddle, 0u);
  EXPECT_EQ(along.creations, 1u);
}

// The fallback's hook: no bowl where skip_seed says so. Two spheres apart are two components;
// without the bowl on the second, the sweep meshes the first alone (its fronts never reach the
// other) and finishes.
TEST(SweepMesher, SkippedSeedsLeaveTheirComponentUnmeshed) {
  const std::vector<WeightedPoint> apart{WeightedPoint::from_radius({0, 0, 0}, 1),
                                         WeightedPoint::from_radius({6, 0, 0}, 1)};
  const Skin sk(apart, {0.5});
  ASSERT_EQ(sk.components().size(), 2u);
  mesh::SweepOptions o;
  o.skip_seed = [](const Point3& p) { return p.x > 3; };
  const auto r = mesh::sweep_mesh(sk, o);
  ASSERT_TRUE(r.ok) << r.status;
  EXPECT_EQ(r.creations, 1u);
  ASSERT_GT(r.mesh.vertex_count(), 0u);
  for (const Point3& p : r.mesh.positions) EXPECT_LT(p.x, 3);
  mesh::MeshClaims claims;
  claims.components = 1;
  claims.euler = 2;
  EXPECT_TRUE(mesh::certify(r.mesh, claims).holds());
}

// The safety net of the refinement (its operations are checked against the skin's normals
// only): undo_refinement puts the mesh before it back, with the Conditions recounted on that
// mesh, once.
TEST(SweepMesher, UndoRefinementRestoresTheUnrefinedMesh) {
  const Skin sk(test::cube_corners(0.9), {0.5});
  auto r = mesh::sweep_mesh(sk);
  ASSERT_TRUE(r.ok) << r.status;
  ASSERT_TRUE(r.unrefined.has_value());
  ASSERT_GT(r.insertions + r.contractions + r.refine_flips, 0u);  // (the refinement did work)
  const mesh::SurfaceMesh before = *r.unrefined;
  EXPECT_NE(before.triangles, r.mesh.triangles);
  ASSERT_TRUE(mesh::undo_refinement(r));
  EXPECT_TRUE(r.refine_undone);
  EXPECT_FALSE(r.unrefined.has_value());
  EXPECT_EQ(r.mesh.positions, before.positions);
  EXPECT_EQ(r.mesh.triangles, before.triangles);
  const auto [short_edges, large] = condition_failures(r.mesh);
  EXPECT_EQ(short_edges, r.short_edges);
  EXPECT_EQ(large, r.large_triangles);
  EXPECT_FALSE(mesh::undo_refinement(r));  // nothing left to go back to
  mesh::MeshClaims claims;
  claims.components = sk.components().size();
  claims.euler = sk.euler();
  EXPECT_TRUE(mesh::certify(r.mesh, claims).holds());
}

TEST(SweepMesher, TorusRing) {
  const Skin sk(test::torus_ring(), {0.5});
  ASSERT_EQ(sk.euler(), 0);
  expect_certified(sk);
}

TEST(SweepMesher, CubeCornersWithACavity) {
  const Skin sk(test::cube_corners(0.75), {0.5});
  ASSERT_EQ(sk.components().size(), 2u);
  expect_certified(sk);
}

// Where the fronts change topology (note_bridge in the sweep): on these inputs every bridge,
// a join that merges two loops of the front or splits one beyond a notch, lies within two
// protecting radii of a saddle left after the contraction, as the thesis's bridges lie in
// the saddles' protecting spheres (§3.4.2), and each such saddle has a bridge (Morse theory:
// the level set changes topology there, and so must the front that sweeps it).
TEST(SweepMesher, BridgesNearSaddles) {
  const std::vector<WeightedPoint> two{WeightedPoint::from_radius({0, 0, 0}, 1),
                                       WeightedPoint::from_radius({1.5, 0, 0}, 1)};
  const std::pair<const char*, std::vector<WeightedPoint>> cases[] = {
      {"two spheres", two}, {"torus ring", test::torus_ring()},
      {"cube corners 0.75", test::cube_corners(0.75)}, {"cube corners 0.9", test::cube_corners(0.9)}};
  for (const auto& [name, spheres] : cases) {
    SCOPED_TRACE(name);
    const Skin sk(spheres, {0.5});
    const auto r = mesh::sweep_mesh(sk);
    ASSERT_TRUE(r.ok) << r.status;
    std::printf("[ figures  ] %s: %zu saddles left, %zu bridges, %zu within 1, %zu within 2, farthest %.2f; %zu across a saddle's sphere\n", name,
                r.after.saddle, r.bridges, r.bridges_within_1, r.bridges_within_2, r.bridge_farthest, r.bridges_in_sphere);
    EXPECT_EQ(r.bridges_within_2, r.bridges);
    EXPECT_GE(r.bridges, r.after.saddle);
  }
}

TEST(SweepMesher, Deterministic) {
  const Skin sk(test::cube_corners(0.9), {0.5});
  const auto a = mesh::sweep_mesh(sk), b = mesh::sweep_mesh(sk);
  ASSERT_TRUE(a.ok) << a.status;
  EXPECT_EQ(a.mesh.positions, b.mesh.positions);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
}

TEST(SweepMesher, Molecules) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  // 2cfa: a join there turned a triangle over (a fold the certificate cannot see) before the
  // sweep's triangles had to face out.
  const auto shared = std::filesystem::path(SKINMESH_SOURCE_DIR) / ".." / "shared" / "data" / "pdb";
  for (const auto& p : {std::filesystem::path("/usr/share/pymol/data/demo/pept.pdb"),
                        shared / "1crn.pdb", shared / "2cfa.pdb"})
    if (std::filesystem::exists(p, ec)) files.push_back(p);
  if (files.empty()) GTEST_SKIP() << "no pept.pdb (pymol-data) nor ../shared/data/pdb/1crn.pdb";
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const Skin sk(skin::read_spheres_file(f.string(), {}), {0.5});
    expect_certified(sk);
  }
}

// Two of tools/morse-table's random sets with --seed 2 (sets 54 and 124, 85 and 77 spheres,
// tests/data): a join's triangle reached past the open angle at its third corner (by 0.1
// degrees in set 54), the place left there read as a full turn, and a later fan covered the
// mesh until the fronts collided. The sweep stopped on both.
TEST(SweepMesher, JoinsKeepWithinTheOpenAngles) {
  for (const char* name : {"random_seed2_054.xyzr", "random_seed2_124.xyzr"}) {
    SCOPED_TRACE(name);
    const auto path = std::filesystem::path(SKINMESH_SOURCE_DIR) / "tests" / "data" / name;
    const Skin sk(skin::read_spheres_file(path.string(), {}), {0.5});
    expect_certified(sk);
  }
}

// Three random sets made as tools/morse-table makes them (tests/data): set 43 of seed 3 (79
// spheres, swept along y) and sets 45 and 152 of seed 2 (22 and 32 spheres, along z). In each,
// a wing, fan or join leaves a place of about zero angle whose two front edges leave it nearly
// in the same direction (a slit), which the tangent plane reads as open by a full turn.
// Without close_slit() the sweep of 43 stops with a collision, its slit left until the front
// from below reached it, and those of 45 and 152 stop where a fan would cover the front. (Set
// 109 of seed 3 and set 192 of seed 2 were here until wings were checked as fans are: the
// wings that covered a front made their slits, and the sweeps without the closing finished
// with intersecting triangles.)
TEST(SweepMesher, ClosesSlits) {
  const std::pair<const char*, Vec3> cases[] = {{"random_seed3_043.xyzr", {0, 1, 0}},
                                                {"random_seed2_045.xyzr", {0, 0, 1}},
                                                {"random_seed2_152.xyzr", {0, 0, 1}}};
  for (const auto& [name, d] : cases) {
    SCOPED_TRACE(name);
    const auto path = std::filesystem::path(SKINMESH_SOURCE_DIR) / "tests" / "data" / name;
    const Skin sk(skin::read_spheres_file(path.string(), {}), {0.5});
    const auto r = expect_certified(sk, d);
    EXPECT_GT(r.slits, 0u);  // the inputs exercise the closing
  }
}

// Set 194 of tools/morse-table's seed 3 (46 spheres, tests/data), swept along y with the
// front held at saddles: a wing's triangle covered a front vertex (a wing was not checked as a
// fan is), and a later fan put a vertex inside that triangle and collided there.
TEST(SweepMesher, WingsLeaveTheFrontUncovered) {
  const auto path = std::filesystem::path(SKINMESH_SOURCE_DIR) / "tests" / "data" / "random_seed3_194.xyzr";
  const Skin sk(skin::read_spheres_file(path.string(), {}), {0.5});
  mesh::SweepOptions o;
  o.hold_at_saddles = true;
  const auto r = expect_certified_with(sk, o);
  EXPECT_GT(r.wings, 0u);
}

// The thesis's refinement during the sweep (§3.4.4, refine_in_sweep): on the shapes and two
// random sets (tests/data) the mesh is certified as without it (expect_certified_with: the
// Conditions recomputed, the bound, the vertices on the skin), the refinement works during
// the sweep (its stacks always ran empty; some insertions split a front edge, others waited
// for the front to pass), and it leaves
// the refinement after the sweep fewer insertions than that refinement makes without it.
TEST(SweepMesher, RefinesDuringTheSweep) {
  const std::vector<WeightedPoint> two{WeightedPoint::from_radius({0, 0, 0}, 1),
                                       WeightedPoint::from_radius({1.5, 0, 0}, 1)};
  const auto data = [](const char* name) {
    const auto path = std::filesystem::path(SKINMESH_SOURCE_DIR) / "tests" / "data" / name;
    return skin::read_spheres_file(path.string(), {});
  };
  const std::pair<const char*, std::vector<WeightedPoint>> cases[] = {
      {"two spheres", two},
      {"torus ring", test::torus_ring()},
      {"cube corners 0.75", test::cube_corners(0.75)},
      {"random_seed2_124", data("random_seed2_124.xyzr")},
      {"random_seed3_109", data("random_seed3_109.xyzr")}};
  std::size_t splits = 0, waits = 0;
  for (const auto& [name, spheres] : cases) {
    SCOPED_TRACE(name);
    const Skin sk(spheres, {0.5});
    mesh::SweepOptions o;
    o.refine_in_sweep = true;
    const auto r = expect_certified_with(sk, o);
    const auto plain = mesh::sweep_mesh(sk);
    ASSERT_TRUE(r.ok && plain.ok);
    EXPECT_TRUE(r.refine_in_sweep);
    EXPECT_FALSE(plain.refine_in_sweep);
    EXPECT_EQ(plain.sweep_insertions + plain.front_splits + plain.sweep_refine_flips, 0u);
    EXPECT_TRUE(r.sweep_refine_finished);
    EXPECT_GT(r.sweep_insertions, 0u);
    EXPECT_LE(r.front_splits, r.sweep_insertions);
    splits += r.front_splits;
    waits += r.sweep_waits;
    EXPECT_LT(r.insertions, plain.insertions);
    std::printf("[ figures  ] %s: in the sweep %zu flips, %zu contractions, %zu insertions (%zu "
                "front splits); after it %zu insertions (without: %zu); conditions %d (without: %d)\n",
                name, r.sweep_refine_flips, r.sweep_contractions, r.sweep_insertions, r.front_splits,
                r.insertions, plain.insertions, r.conditions_hold(), plain.conditions_hold());
  }
  EXPECT_GT(splits, 0u);  // front edges were split, and insertions waited for the front
  EXPECT_GT(waits, 0u);
}

// Where the bridges are (§3.4.2: the thesis bridges inside a saddle's protecting sphere). The
// saddles and their spheres are recomputed here from the Morse module (the complex, the
// contraction by the arcs' ends, the tangent-disk radius 0.208 rho at the saddle), and each
// bridge's new edge is tested against them; the report's count must agree. On the shapes
// every bridge crosses a sphere and every sphere is crossed. On two random sets (tests/data)
// one bridge of 68 and one of 19 miss, and with the thesis's rule (hold_at_saddles: a front
// vertex inside a saddle's sphere waits until the front reaches it from another side) none
// does, and the front waits on both.
TEST(SweepMesher, BridgesThroughSaddleSpheres) {
  const std::vector<WeightedPoint> two{WeightedPoint::from_radius({0, 0, 0}, 1),
                                       WeightedPoint::from_radius({1.5, 0, 0}, 1)};
  const auto data = [](const char* name) {
    return skin::read_spheres_file(
        (std::filesystem::path(SKINMESH_SOURCE_DIR) / "tests" / "data" / name).string(), {});
  };
  struct Case {
    const char* name;
    std::vector<WeightedPoint> spheres;
    bool all_through;  // without the rule
  };
  const Case cases[] = {{"two spheres", two, true},
                        {"torus ring", test::torus_ring(), true},
                        {"cube corners 0.75", test::cube_corners(0.75), true},
                        {"cube corners 0.9", test::cube_corners(0.9), true},
                        {"random_seed2_124", data("random_seed2_124.xyzr"), false},
                        {"random_seed3_109", data("random_seed3_109.xyzr"), false}};
  std::size_t held = 0;
  for (const Case& k : cases) {
    const Skin sk(k.spheres, {0.5});
    mesh::SweepOptions o;
    const morse::MorseSmaleComplex msc = morse::morse_smale_complex(sk, o.direction);
    const std::vector<char> alive = morse::contract_by_arc_ends(sk, msc);
    std::vector<std::pair<Point3, double>> balls;
    for (std::size_t v = 0; v < msc.vertices.size(); ++v) {
      const morse::CriticalPoint& c = msc.vertices[v];
      if (alive[v] && c.kind == morse::CriticalKind::kSaddle)
        balls.push_back({c.point, o.disk_factor * sk.local_length_scale_in(c.cell, c.point)});
    }
    for (const bool hold : {false, true}) {
      SCOPED_TRACE(std::string(k.name) + (hold ? ", held at saddles" : ""));
      o.hold_at_saddles = hold;
      const auto r = expect_certified_with(sk, o);
      if (!r.ok) continue;
      ASSERT_EQ(balls.size(), r.after.saddle);
      ASSERT_EQ(r.bridge_segments.size(), r.bridges);
      std::vector<int> crossed(balls.size(), 0);
      std::size_t through = 0;
      for (const auto& [a, b] : r.bridge_segments) {
        bool any = false;
        for (std::size_t i = 0; i < balls.size(); ++i) {
          const Vec3 ab = b - a;
          const double t = std::clamp(dot(balls[i].first - a, ab) / dot(ab, ab), 0.0, 1.0);
          if (norm(a + t * ab - balls[i].first) <= balls[i].second) crossed[i] = 1, any = true;
        }
        through += any;
      }
      std::printf("[ figures  ] %s%s: %zu saddles, %zu bridges, %zu across a sphere, %zu made "
                  "from inside one, %zu holds\n", k.name, hold ? " (held)" : "", balls.size(),
                  r.bridges, through, r.bridges_held, r.holds);
      EXPECT_EQ(through, r.bridges_in_sphere);
      const long spheres_crossed = std::count(crossed.begin(), crossed.end(), 1);
      if (hold || k.all_through) {
        EXPECT_EQ(through, r.bridges) << "a bridge away from every saddle's sphere";
        EXPECT_EQ(spheres_crossed, static_cast<long>(balls.size())) << "a sphere no bridge crosses";
      } else {
        EXPECT_EQ(through + 1, r.bridges);  // what the rule mends here
      }
      if (hold) {
        EXPECT_EQ(r.saddles_released, 0u);
        EXPECT_LE(r.bridges_held, r.bridges);
        held += r.holds;
      } else {
        EXPECT_EQ(r.holds + r.bridges_held + r.saddles_released, 0u);
      }
    }
  }
  EXPECT_GT(held, 0u) << "no input made the front wait at a saddle";
}

}  // namespace
}  // namespace skinmesh

namespace skinmesh {
namespace {

// The local refinement alone (surface_refine.hpp), on the sample mesher's mesh of the peanut,
// where [U] fails on many triangles (the sample mesher's edges are not sized to it): after it
// both Conditions hold (recomputed here), the least angle is above arcsin(1 / Q^2), the
// topology is kept and every vertex lies on the skin.
TEST(SurfaceRefine, EnforcesConditionsLAndU) {
  const std::vector<WeightedPoint> two{WeightedPoint::from_radius({0, 0, 0}, 1),
                                       WeightedPoint::from_radius({1.5, 0, 0}, 1)};
  const Skin sk(two, {0.5});
  mesh::SurfaceMesh m = mesh::sample_mesh(sk).mesh;
  ASSERT_TRUE(m.has_rho());
  const auto before = condition_failures(m);
  EXPECT_GT(before.second, 0u);  // the test would not show anything otherwise
  const auto counts = mesh::detail::refine_to_conditions(sk, m);
  EXPECT_TRUE(counts.finished);
  EXPECT_GT(counts.insertions, 0u);
  const auto after = condition_failures(m);
  EXPECT_EQ(after.first, 0u);
  EXPECT_EQ(after.second, 0u);
  const auto check = mesh::detail::check_conditions(m);
  EXPECT_TRUE(check.holds());
  mesh::MeshClaims claims;
  claims.components = 1;
  claims.euler = 2;
  claims.angle_bound_deg = std::asin(1 / (1.65 * 1.65)) * 180 / M_PI;
  const auto cert = mesh::certify(m, claims);
  EXPECT_TRUE(cert.holds()) << cert.reason();
  for (std::size_t v = 0; v < m.vertex_count(); v += 5) {
    const double rho = sk.local_length_scale(m.positions[v]);
    EXPECT_LE(std::abs(test::skin_oracle_value(sk.spheres(), sk.shrink(), m.positions[v])), 1e-9 * rho * rho);
  }
  std::printf("[ figures  ] [U] failing on %zu triangles, [L] on %zu edges; after %zu flips, %zu "
              "contractions, %zu insertions: %zu triangles, least angle %.2f\n",
              before.second, before.first, counts.flips, counts.contractions, counts.insertions,
              m.triangle_count(), cert.min_angle_deg);
}

// The refinement of a partial mesh, as the sweep runs it during the sweep (§3.4.4): a cap of
// the unit sphere's skin built here, a pole, a ring of 6 vertices at polar angle 0.25 and one
// of 6 at 0.42 turned by 30 degrees, whose boundary (the outer ring, and a dent in it) is the
// front. The outer
// triangles are obtuse at their inner corner, so [U] refuses them and their circumcentres lie
// beyond the front. The hooks allow every other split asked for (the insertion then waits).
// The test keeps the front itself from the hooks' reports and checks, against the triangles:
// the boundary of the refined mesh is exactly that front (no front edge flipped, each
// insertion beyond it reported as a split), every front vertex is kept, each old front edge is
// now a chain of front edges through new vertices between its ends, the patch is still a disk
// (V - E + F = 1, every side in at most one triangle each way), and the new vertices lie on
// the skin.
TEST(SurfaceRefine, KeepsTheFrontOfAPartialMesh) {
  const std::vector<WeightedPoint> one{WeightedPoint::from_radius({0, 0, 0}, 1)};
  const Skin sk(one, {0.5});
  mesh::SurfaceMesh m;
  const auto at = [&](double polar, double azimuth) {
    const Vec3 d{std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth), std::cos(polar)};
    const auto c = sk.project(Point3{0, 0, 0} + 0.9 * d, d);
    EXPECT_TRUE(c.has_value());
    m.positions.push_back(c->point);
    m.normals.push_back(sk.normal(c->point));
    m.rho.push_back(sk.local_length_scale(c->point));
    return static_cast<std::uint32_t>(m.positions.size() - 1);
  };
  const auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    // Counter-clockwise seen from outside.
    const Vec3 n = cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
    if (dot(n, m.positions[a] - Point3{0, 0, 0}) > 0) {
      m.triangles.push_back({a, b, c});
    } else {
      m.triangles.push_back({a, c, b});
    }
  };
  const std::uint32_t pole = at(0, 0);
  std::uint32_t inner[6], outer[6];
  for (int k = 0; k < 6; ++k) inner[k] = at(0.25, k * M_PI / 3);
  for (int k = 0; k < 6; ++k) outer[k] = at(0.42, (k + 0.5) * M_PI / 3);
  // A front vertex in a dent of the front, 0.05 from inner[1]: their edge, inside the patch, is
  // short ([L] refuses it), and its contraction must keep the front vertex.
  const std::uint32_t dent = at(0.30, M_PI / 3);
  for (int k = 0; k < 6; ++k) {
    const int l = (k + 1) % 6;
    tri(pole, inner[k], inner[l]);
    tri(inner[k], outer[k], inner[l]);
    if (k == 0) {
      tri(inner[l], outer[k], dent);
      tri(inner[l], dent, outer[l]);
    } else {
      tri(inner[l], outer[k], outer[l]);
    }
  }
  using Side = std::pair<std::uint32_t, std::uint32_t>;
  const auto boundary = [](const mesh::SurfaceMesh& mm, const std::vector<char>* live) {
    std::map<Side, int> sides;
    for (std::uint32_t t = 0; t < mm.triangles.size(); ++t) {
      if (live && !(*live)[t]) continue;
      for (int k = 0; k < 3; ++k)
        ++sides[{mm.triangles[t][static_cast<std::size_t>(k)], mm.triangles[t][static_cast<std::size_t>((k + 1) % 3)]}];
    }
    std::map<Side, int> out;
    for (const auto& [s, n] : sides) {
      EXPECT_EQ(n, 1) << "side " << s.first << "-" << s.second << " in " << n << " triangles";
      if (!sides.count({s.second, s.first})) out[s] = 1;
    }
    return std::pair{out, sides.size()};
  };
  const auto [front0, sides0] = boundary(m, nullptr);
  ASSERT_EQ(front0.size(), 7u);
  struct Hooks final : mesh::detail::FrontHooks {
    std::map<Side, int> front;
    std::vector<char> front_vertex;
    std::size_t added = 0, splits = 0;
    std::size_t waits = 0;
    bool on_front(std::uint32_t v) const override { return v < front_vertex.size() && front_vertex[v]; }
    // Every other request to split is refused (the insertion then waits).
    mutable std::size_t asked = 0;
    bool may_split(std::uint32_t a, std::uint32_t b) const override {
      EXPECT_TRUE(front.count({a, b})) << a << "-" << b << " is no front edge";
      return ++asked % 2 == 1;
    }
    void wait_for(std::uint32_t a, std::uint32_t b, std::uint32_t) override {
      EXPECT_TRUE(front.count({a, b})) << a << "-" << b << " is no front edge";
      ++waits;
    }
    void vertex_added(std::uint32_t, const skin::Crossing&) override { ++added; }
    void front_split(std::uint32_t a, std::uint32_t b, std::uint32_t x) override {
      EXPECT_EQ(front.erase({a, b}), 1u) << "split of " << a << "-" << b << ", no front edge";
      front[{a, x}] = 1;
      front[{x, b}] = 1;
      if (front_vertex.size() <= x) front_vertex.resize(x + 1, 0);
      front_vertex[x] = 1;
      ++splits;
    }
    void triangle_changed(const std::array<std::uint32_t, 3>&, double) override {}
  } hooks;
  hooks.front = front0;
  hooks.front_vertex.assign(m.vertex_count(), 0);
  for (const auto& [s, n] : front0) hooks.front_vertex[s.first] = 1;
  const std::size_t old_vertices = m.vertex_count(), triangles0 = m.triangles.size();
  std::size_t unused0 = old_vertices;  // the whole's vertices in no triangle of the half
  {
    std::vector<char> in(old_vertices, 0);
    for (const auto& t : m.triangles)
      for (const std::uint32_t v : t)
        if (!in[v]) in[v] = 1, --unused0;
  }
  mesh::detail::LocalRefiner refiner(sk, m, &hooks);
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t) refiner.push_triangle(t);
  EXPECT_TRUE(refiner.run(100 * m.triangles.size()));
  const auto& c = refiner.counts();
  EXPECT_GT(c.insertions, 0u);
  EXPECT_GT(c.front_splits, 0u);
  EXPECT_EQ(hooks.splits, c.front_splits);
  EXPECT_EQ(hooks.waits, c.waits);
  EXPECT_GT(c.waits, 0u) << hooks.asked << " asked";
  EXPECT_GT(c.front_splits, 0u) << hooks.asked << " asked";
  EXPECT_GT(c.contractions, 0u);
  EXPECT_EQ(hooks.added, m.vertex_count() - old_vertices);
  std::vector<char> live(m.triangles.size());
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t) live[t] = refiner.alive(t);
  const auto [front1, sides1] = boundary(m, &live);
  EXPECT_EQ(front1, hooks.front);
  // Each old front edge a -> b: from a along the front, through new vertices only, to b.
  std::map<std::uint32_t, std::uint32_t> next;
  for (const auto& [s, n] : front1) next[s.first] = s.second;
  for (const auto& [s, n] : front0) {
    std::uint32_t x = s.first;
    for (int k = 0; k < 64 && x != s.second; ++k) {
      ASSERT_TRUE(next.count(x)) << "front vertex " << x << " left the front";
      x = next[x];
      if (x != s.second) {
        EXPECT_GE(x, old_vertices);
      }
    }
    EXPECT_EQ(x, s.second);
  }
  // Still a disk: V - E + F = 1 (E from the sides: interior ones twice, the front's once).
  std::size_t faces = 0, used = 0;
  std::vector<char> has(m.vertex_count(), 0);
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t)
    if (live[t]) {
      ++faces;
      for (const std::uint32_t v : m.triangles[t]) has[v] = 1;
    }
  for (const char h : has) used += h ? 1 : 0;
  const std::size_t edges = (sides1 + front1.size()) / 2;
  EXPECT_EQ(static_cast<long>(used) - static_cast<long>(edges) + static_cast<long>(faces), 1);
  EXPECT_EQ(static_cast<long>(old_vertices - unused0) - static_cast<long>((sides0 + front0.size()) / 2) +
                static_cast<long>(triangles0),
            1);
  for (std::size_t v = old_vertices; v < m.vertex_count(); ++v) {
    const double rho = sk.local_length_scale(m.positions[v]);
    EXPECT_LE(std::abs(test::skin_oracle_value(sk.spheres(), sk.shrink(), m.positions[v])), 1e-9 * rho * rho);
  }
  std::printf("[ figures  ] %zu front edges, %zu triangles; %zu flips, %zu contractions, %zu "
              "insertions (%zu front splits): %zu triangles, %zu front edges\n",
              front0.size(), triangles0,
              c.flips, c.contractions, c.insertions, c.front_splits, faces, front1.size());
}

// The quality pass alone (surface_improve.hpp), on the sample mesher's mesh of two spheres
// spoiled by flipping every third interior edge whatever its angles: it keeps the vertices on
// the skin and the topology (the certificate, the vertex count), and raises the least angle.
TEST(SurfaceImprove, MendsASpoiledMeshWithoutChangingItsTopology) {
  const std::vector<WeightedPoint> two{WeightedPoint::from_radius({0, 0, 0}, 1),
                                       WeightedPoint::from_radius({1.5, 0, 0}, 1)};
  const Skin sk(two, {0.5});
  mesh::SurfaceMesh m = mesh::sample_mesh(sk).mesh;
  mesh::MeshClaims claims;
  claims.components = 1;
  claims.euler = 2;
  ASSERT_TRUE(mesh::certify(m, claims).holds());
  // Spoil: flip the edge ab of triangle t1 (a, b, c) and t2 (b, a, d) to cd, for every third
  // triangle whose edge is not flipped already, when cd is no edge yet.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> edge;
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      edge[{m.triangles[t][static_cast<std::size_t>(k)], m.triangles[t][static_cast<std::size_t>((k + 1) % 3)]}] = t;
  std::vector<char> touched(m.triangles.size(), 0);
  for (std::uint32_t t1 = 0; t1 < m.triangles.size(); t1 += 3) {
    if (touched[t1]) continue;
    const auto T1 = m.triangles[t1];
    const std::uint32_t a = T1[0], b = T1[1], c = T1[2];
    const auto it = edge.find({b, a});
    if (it == edge.end() || touched[it->second]) continue;
    const std::uint32_t t2 = it->second;
    std::uint32_t d = 0;
    for (const std::uint32_t x : m.triangles[t2])
      if (x != a && x != b) d = x;
    if (edge.count({c, d}) || edge.count({d, c})) continue;
    m.triangles[t1] = {a, d, c};
    m.triangles[t2] = {d, b, c};
    touched[t1] = touched[t2] = 1;
    edge[{c, d}] = edge[{d, c}] = t1;  // (only to refuse a second cd)
  }
  const auto spoiled = mesh::certify(m, claims);
  ASSERT_TRUE(spoiled.topology.closed_oriented_manifold());
  const std::size_t vertices = m.vertex_count();
  const auto counts = mesh::detail::improve_surface(sk, m);
  const auto mended = mesh::certify(m, claims);
  EXPECT_TRUE(mended.holds()) << mended.reason();
  EXPECT_EQ(m.vertex_count(), vertices);
  EXPECT_GT(counts.flips, 0u);
  EXPECT_GT(mended.min_angle_deg, spoiled.min_angle_deg + 5);
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const Point3 p = m.positions[v];
    const double rho = sk.local_length_scale(p);
    EXPECT_LE(std::abs(test::skin_oracle_value(sk.spheres(), sk.shrink(), p)), 1e-9 * rho * rho);
  }
  std::printf("[ figures  ] least angle spoiled %.2f, mended %.2f (%zu flips, %zu moves)\n",
              spoiled.min_angle_deg, mended.min_angle_deg, counts.flips, counts.moves);
}

}  // namespace
}  // namespace skinmesh
