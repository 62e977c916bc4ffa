// SPDX-License-Identifier: MIT
// Protecting spheres and the contraction of noisy saddle-extremum pairs (thesis §3.3, Fig. 3.8).
// Oracles independent of the contraction: near a birth (two spheres, one lowered until its top
// and bottom are about to merge into the neck's saddles) the simplified counts are those the
// critical points have just past the birth; Morse's identities on every result (the counts'
// alternating sum is chi, each contraction removes one saddle and one extremum of its kind, a
// closed component with S saddles has 2S quadrangles); no two protecting spheres meet, by all
// pairs; the radii are at most 0.208 rho; check_simplified seen failing on damaged results.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "skinmesh/morse/critical_points.hpp"
#include "skinmesh/morse/morse_smale.hpp"
#include "skinmesh/morse/simplify.hpp"
#include "skinmesh/skin/molecule_io.hpp"
#include "skinmesh/skin/skin.hpp"
#include "support/sentences.hpp"
#include "support/test_random.hpp"

namespace skinmesh {
namespace {

using morse::CriticalKind;
using skin::Skin;

using test::any_contains;
using test::joined;


// Two unit spheres `apart` along x, the second lowered by `drop` along y (the height). For
// apart = 1 the critical points go from 2 min, 2 saddle, 2 max to 1 min and 1 max between
// drops 0.40 and 0.45 (B's top and A's bottom merge into the neck's saddles).
std::vector<WeightedPoint> lowered_pair(double drop, double apart = 1.0) {
  return {WeightedPoint::from_radius({0, 0, 0}, 1), WeightedPoint::from_radius({apart, -drop, 0}, 1)};
}

std::size_t critical_total(double drop) {
  const Skin sk(lowered_pair(drop), {0.5});
  const auto c = morse::count_critical_points(sk, {0, 1, 0});
  return c.min + c.saddle + c.max;
}

// The identities every simplified complex of a consistent traced one satisfies, checked from
// the counts, the radii and the points alone.
void expect_simplified(const Skin& sk, const morse::MorseSmaleComplex& m,
                       const morse::SimplifiedComplex& s) {
  ASSERT_TRUE(s.ok) << s.status;
  EXPECT_EQ(s.status, "ok");
  EXPECT_TRUE(morse::check_simplified(sk, m, s).empty());
  auto live = [&](CriticalKind k) {
    std::size_t n = 0;
    for (std::size_t v = 0; v < m.vertices.size(); ++v) n += s.alive[v] && m.vertices[v].kind == k;
    return n;
  };
  EXPECT_EQ(s.after.min, live(CriticalKind::kMin));
  EXPECT_EQ(s.after.saddle, live(CriticalKind::kSaddle));
  EXPECT_EQ(s.after.max, live(CriticalKind::kMax));
  EXPECT_EQ(static_cast<long long>(s.after.min) - static_cast<long long>(s.after.saddle) +
                static_cast<long long>(s.after.max),
            sk.euler());
  EXPECT_EQ(s.before.min - s.after.min, s.contracted_min);
  EXPECT_EQ(s.before.max - s.after.max, s.contracted_max);
  EXPECT_EQ(s.before.saddle - s.after.saddle, s.contracted_min + s.contracted_max);
  // Four arcs per live saddle, none for the others; 2S quadrangles on the components with
  // saddles (each has two saddle corners, each saddle four), one region per saddle-free one.
  std::size_t present = 0;
  for (const auto& a : s.arcs) present += a.saddle != morse::kNoVertex;
  EXPECT_EQ(present, 4 * s.after.saddle);
  morse::MorseSmaleRegions r;
  morse::check_simplified(sk, m, s, &r);
  const long long saddle_free = static_cast<long long>(s.after.min + s.after.max) -
                                [&] {
                                  std::vector<char> touched(m.vertices.size(), 0);
                                  for (const auto& a : s.arcs)
                                    if (a.saddle != morse::kNoVertex) touched[a.extremum] = 1;
                                  long long n = 0;
                                  for (std::size_t v = 0; v < m.vertices.size(); ++v)
                                    n += touched[v] && m.vertices[v].kind != CriticalKind::kSaddle;
                                  return n;
                                }();
  EXPECT_EQ(r.walked, 2 * static_cast<long long>(s.after.saddle) + saddle_free / 2);
  EXPECT_EQ(r.quadrangles, r.walked);
  // No two live spheres meet (all pairs); each radius at most 0.208 rho at its centre.
  for (std::size_t u = 0; u < m.vertices.size(); ++u) {
    EXPECT_LE(s.radius[u], morse::kProtectingFactor * sk.local_length_scale(m.vertices[u].point) * (1 + 1e-12));
    EXPECT_GT(s.radius[u], 0);
    if (!s.alive[u]) continue;
    for (std::size_t v = u + 1; v < m.vertices.size(); ++v) {
      if (!s.alive[v]) continue;
      EXPECT_GE(norm(m.vertices[u].point - m.vertices[v].point), s.radius[u] + s.radius[v])
          << u << " " << v;
    }
  }
}

// The pair just before the birth: B's top and the upper saddle, A's bottom and the lower one
// (the shape is symmetric through the midpoint) lie close together; the simplification
// removes both pairs, and the counts are those just past the birth.
TEST(Simplify, NoisyPairsNearABirthAreContracted) {
  double lo = 0.1, hi = 1.0;  // 6 critical points at lo, 2 at hi
  ASSERT_EQ(critical_total(lo), 6u);
  ASSERT_EQ(critical_total(hi), 2u);
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (critical_total(mid) == 6 ? lo : hi) = mid;
  }
  const Skin past(lowered_pair(hi + 1e-6), {0.5});
  const auto after = morse::count_critical_points(past, {0, 1, 0});
  ASSERT_EQ(after.min + after.saddle + after.max, 2u);

  const Skin sk(lowered_pair(lo - 1e-4), {0.5});
  const auto m = morse::morse_smale_complex(sk, {0, 1, 0});
  ASSERT_TRUE(m.ok) << m.status;
  ASSERT_TRUE(morse::check_morse_smale(sk, m).empty()) << joined(morse::check_morse_smale(sk, m));
  ASSERT_EQ(m.vertices.size(), 6u);
  const auto s = morse::simplify_morse_smale(sk, m);
  std::printf("[ figures  ] birth at drop %.9f: %zu pairs meeting, %zu + %zu contracted\n", lo,
              s.meeting_before, s.contracted_min, s.contracted_max);
  expect_simplified(sk, m, s);
  EXPECT_EQ(s.meeting_before, 2u);
  EXPECT_EQ(s.contracted_min, 1u);
  EXPECT_EQ(s.contracted_max, 1u);
  EXPECT_EQ(s.after.min, after.min);
  EXPECT_EQ(s.after.saddle, after.saddle);
  EXPECT_EQ(s.after.max, after.max);
  EXPECT_EQ(s.shrunk, 0u);
}

// Far from the birth nothing meets: the simplified complex is the traced one.
TEST(Simplify, NothingMeetsNothingChanges) {
  const Skin sk(lowered_pair(0.3, 1.5), {0.5});
  const auto m = morse::morse_smale_complex(sk, {0, 1, 0});
  ASSERT_TRUE(morse::check_morse_smale(sk, m).empty());
  const auto s = morse::simplify_morse_smale(sk, m);
  expect_simplified(sk, m, s);
  EXPECT_EQ(s.meeting_before, 0u);
  EXPECT_EQ(s.contracted_min + s.contracted_max, 0u);
  EXPECT_EQ(s.rotation, morse::rotation_system(sk, m));
  for (std::size_t a = 0; a < m.arcs.size(); ++a) {
    EXPECT_EQ(s.arcs[a].extremum, m.arcs[a].extremum);
    EXPECT_EQ(s.arcs[a].points, m.arcs[a].points);
  }
}

// An inconsistent traced complex is refused, with the check's first sentence.
TEST(Simplify, RefusesAnInconsistentComplex) {
  const Skin sk(lowered_pair(0.3, 1.5), {0.5});
  auto m = morse::morse_smale_complex(sk, {0, 1, 0});
  m.arcs.pop_back();
  const auto s = morse::simplify_morse_smale(sk, m);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.status.find("not consistent"), std::string::npos) << s.status;
}

// check_simplified sees damage: a saddle's darts reordered, a dart dropped, an arc sent to a
// removed vertex.
TEST(Simplify, CheckSeesDamage) {
  const Skin sk(lowered_pair(0.3, 1.5), {0.5});
  const auto m = morse::morse_smale_complex(sk, {0, 1, 0});
  const auto good = morse::simplify_morse_smale(sk, m);
  ASSERT_TRUE(good.ok) << good.status;
  std::uint32_t saddle = 0;
  while (m.vertices[saddle].kind != CriticalKind::kSaddle) ++saddle;
  {
    auto s = good;
    std::swap(s.rotation[saddle][1], s.rotation[saddle][2]);
    EXPECT_TRUE(any_contains(morse::check_simplified(sk, m, s), "do not alternate"));
  }
  {
    auto s = good;
    s.rotation[saddle].pop_back();
    EXPECT_TRUE(any_contains(morse::check_simplified(sk, m, s), "missing from the rotation"));
  }
  {
    auto s = good;
    const std::uint32_t e = s.arcs[0].extremum;
    s.alive[e] = 0;
    s.rotation[e].clear();
    EXPECT_TRUE(any_contains(morse::check_simplified(sk, m, s), "does not end at a live"));
  }
  {
    auto s = good;
    for (double& r : s.radius) r *= 100;
    EXPECT_TRUE(any_contains(morse::check_simplified(sk, m, s), "still meet"));
  }
}

// Random sets (as the morse tests draw them) and molecules: wherever the traced complex is
// consistent, the simplification holds the identities.
TEST(Simplify, RandomSetsAndMolecules) {
  std::vector<std::vector<WeightedPoint>> inputs;
  test::Rng rng;
  for (int k = 0; k < 8; ++k) {
    const int n = rng.uniform_int(20, 100);
    const double box = std::cbrt(n) * 1.1;
    std::vector<WeightedPoint> sp;
    for (int i = 0; i < n; ++i)
      sp.push_back(WeightedPoint::from_radius(test::uniform_point(rng, 0, box), rng.uniform(0.4, 1.0)));
    inputs.push_back(sp);
  }
  std::error_code ec;
  for (const auto& p : {std::filesystem::path("/usr/share/pymol/data/demo/pept.pdb"),
                        std::filesystem::path(SKINMESH_SOURCE_DIR) / ".." / "shared" / "data" /
                            "pdb" / "1grm.pdb"})
    if (std::filesystem::exists(p, ec)) inputs.push_back(skin::read_spheres_file(p.string(), {}));
  int simplified = 0;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    SCOPED_TRACE(testing::Message() << "input " << k);
    const Skin sk(inputs[k], {0.5});
    if (!sk.singular_points().empty()) continue;
    const auto m = morse::morse_smale_complex(sk, {0, 1, 0});
    if (!m.ok || !morse::check_morse_smale(sk, m).empty()) continue;
    const auto s = morse::simplify_morse_smale(sk, m);
    std::printf("[ figures  ] input %zu: %zu/%zu/%zu -> %zu/%zu/%zu, %zu pairs meeting, %zu after, "
                "%zu shrunk, %zu refused\n",
                k, s.before.min, s.before.saddle, s.before.max, s.after.min, s.after.saddle,
                s.after.max, s.meeting_before, s.meeting_after, s.shrunk, s.refused);
    expect_simplified(sk, m, s);
    // The contraction from the arcs' ends alone (the sweep's, on complexes that do not check)
    // leaves the same vertices as the one that keeps the rotations.
    EXPECT_EQ(morse::contract_by_arc_ends(sk, m), s.alive);
    ++simplified;
  }
  EXPECT_GE(simplified, 3);
}

}  // namespace
}  // namespace skinmesh
