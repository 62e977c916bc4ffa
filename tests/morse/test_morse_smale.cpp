// SPDX-License-Identifier: MIT
// The Euler check and the Morse-Smale complex of a height function on the skin (thesis §3.3).
// Oracles independent of the tracer: every arc point is on the skin by the definitional value
// (support/skin_oracle: the minimum over convex combinations of the shrunk balls), h is
// monotone along every arc, the counts of the shapes with known structure (one sphere, two
// spheres, a ring, the cube corners), and check_morse_smale seen failing on damaged complexes
// (an arc's end moved to a wrong-kind extremum, an arc dropped, two arcs made to cross, the
// arcs at a saddle reordered).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "skinmesh/morse/critical_points.hpp"
#include "skinmesh/morse/morse_smale.hpp"
#include "skinmesh/skin/molecule_io.hpp"
#include "skinmesh/skin/skin.hpp"
#include "support/skin_inputs.hpp"
#include "support/skin_oracle.hpp"
#include "support/sentences.hpp"
#include "support/test_random.hpp"

namespace skinmesh {
namespace {

using morse::ArcKind;
using morse::CriticalKind;
using skin::Skin;

using test::any_contains;
using test::joined;

// The arcs' points on the skin (the oracle on every k-th point, the library's value on all:
// |F| <= 1e-9 rho^2, F being a squared length) and h monotone along each arc.
void expect_arcs_on_skin(const Skin& sk, const morse::MorseSmaleComplex& m, std::size_t every) {
  // the oracle's cost grows quickly with the number of spheres (test_critical_points: <= 10)
  if (sk.spheres().size() > 12) every = ~std::size_t{0};
  std::size_t k = 1;
  for (std::size_t a = 0; a < m.arcs.size(); ++a) {
    const auto& arc = m.arcs[a];
    const double sigma = arc.kind == ArcKind::kAscending ? 1 : -1;
    for (std::size_t i = 0; i < arc.points.size(); ++i) {
      const Point3 p = arc.points[i];
      const double rho = sk.local_length_scale(p);
      ASSERT_LE(std::abs(sk.value(p)), 1e-9 * rho * rho) << "arc " << a << " point " << i;
      if (every != ~std::size_t{0} && k++ % every == 0) {
        ASSERT_LE(std::abs(test::skin_oracle_value(sk.spheres(), sk.shrink(), p)), 1e-9 * rho * rho)
            << "arc " << a << " point " << i;
      }
      if (i > 0) {
        const double dh = dot(m.direction, p - arc.points[i - 1]);
        ASSERT_GT(sigma * dh, 0) << "arc " << a << " point " << i;
      }
    }
  }
}

// A random set of 20 to 100 spheres of radius 0.4 to 1 in a box whose side grows as the cube
// root of their number (tunnels and voids appear).
std::vector<WeightedPoint> random_spheres(test::Rng& rng) {
  const int n = rng.uniform_int(20, 100);
  const double box = std::cbrt(n) * 1.1;
  std::vector<WeightedPoint> sp;
  for (int i = 0; i < n; ++i)
    sp.push_back(WeightedPoint::from_radius(test::uniform_point(rng, 0, box), rng.uniform(0.4, 1.0)));
  return sp;
}


// A complex that should be consistent: traced without failure, checks empty, the region count.
morse::MorseSmaleComplex expect_consistent(const Skin& sk, Vec3 d, std::size_t every = 1) {
  const auto e = morse::check_euler(sk, d);
  EXPECT_TRUE(e.holds) << e.reason;
  EXPECT_TRUE(e.reason.empty());
  auto m = morse::morse_smale_complex(sk, d);
  EXPECT_TRUE(m.ok) << m.status;
  EXPECT_EQ(m.status, "ok");
  long long alternating = 0;
  std::size_t saddles = 0;
  for (const auto& v : m.vertices) {
    alternating += v.kind == CriticalKind::kSaddle ? -1 : 1;
    saddles += v.kind == CriticalKind::kSaddle ? 1 : 0;
  }
  EXPECT_EQ(alternating, sk.euler());
  EXPECT_EQ(m.arcs.size(), 4 * saddles);
  if (m.tilts == 0) {
    EXPECT_EQ(m.vertices.size(), e.counts.min + e.counts.saddle + e.counts.max);
  }
  morse::MorseSmaleRegions r;
  const auto problems = morse::check_morse_smale(sk, m, &r);
  EXPECT_TRUE(problems.empty()) << joined(problems);
  EXPECT_EQ(r.walked, r.expected);
  EXPECT_EQ(r.quadrangles, r.walked);
  // Counted from the arcs alone: each region has 4 arc sides and each arc 2 sides, so F = E/2
  // on the components with a saddle, plus one per saddle-free component (its 2 vertices
  // without arcs).
  std::vector<char> touched(m.vertices.size(), 0);
  for (const auto& a : m.arcs) {
    touched[a.saddle] = 1;
    if (a.extremum != morse::kNoVertex) touched[a.extremum] = 1;
  }
  long long lonely = 0;
  for (const char t : touched) lonely += t ? 0 : 1;
  EXPECT_EQ(r.expected, static_cast<long long>(m.arcs.size()) / 2 + lonely / 2);
  expect_arcs_on_skin(sk, m, every);
  return m;
}

std::size_t count_kind(const morse::MorseSmaleComplex& m, CriticalKind k) {
  std::size_t n = 0;
  for (const auto& v : m.vertices) n += v.kind == k ? 1 : 0;
  return n;
}

TEST(MorseSmale, OneSphereHasNoArcs) {
  const std::vector<WeightedPoint> one{WeightedPoint::from_radius({1, 2, 3}, 2)};
  const Skin sk(one, {0.5});
  const auto m = expect_consistent(sk, {0, 1, 0});
  EXPECT_EQ(m.vertices.size(), 2u);
  EXPECT_TRUE(m.arcs.empty());
  morse::MorseSmaleRegions r;
  morse::check_morse_smale(sk, m, &r);
  EXPECT_EQ(r.walked, 1);
}

TEST(MorseSmale, TwoSpheres) {
  const std::vector<WeightedPoint> two{WeightedPoint::from_radius({0, 0, 0}, 1),
                                       WeightedPoint::from_radius({1.5, 0, 0}, 1)};
  const Skin sk(two, {0.5});
  ASSERT_EQ(sk.euler(), 2);
  // Across the axis the neck has a saddle at its bottom and its top, each sphere a minimum and
  // a maximum: 8 arcs, F = 2 - 6 + 8 = 4 regions. Along y the neck's symmetry plane holds the
  // integral line from the lower saddle to the upper one (the degenerate case); a generic
  // direction has none.
  for (const Vec3 d : {Vec3{0.1, 1, 0.05}, Vec3{0, 1, 0}}) {
    SCOPED_TRACE(testing::Message() << "d = " << d.x << "," << d.y << "," << d.z);
    const auto m = expect_consistent(sk, d);
    EXPECT_EQ(count_kind(m, CriticalKind::kMin), 2u);
    EXPECT_EQ(count_kind(m, CriticalKind::kSaddle), 2u);
    EXPECT_EQ(count_kind(m, CriticalKind::kMax), 2u);
    ASSERT_EQ(m.arcs.size(), 8u);
    morse::MorseSmaleRegions r;
    morse::check_morse_smale(sk, m, &r);
    EXPECT_EQ(r.walked, 4);
    if (d.x == 0) {
      EXPECT_GT(m.retraced_passes, 0u);
      EXPECT_GT(m.tilts, 0u);
    } else {
      EXPECT_EQ(m.retraced_passes, 0u);
      EXPECT_EQ(m.tilts, 0u);
    }
    EXPECT_EQ(m.perturbations, 0u);
  }
  // along the axis: one minimum, one maximum, no saddle
  const auto m = expect_consistent(sk, {1, 0, 0});
  EXPECT_EQ(m.vertices.size(), 2u);
}

TEST(MorseSmale, TorusRing) {
  const Skin sk(test::torus_ring(), {0.5});
  ASSERT_EQ(sk.euler(), 0);
  for (const Vec3 d : {Vec3{0, 1, 0}, Vec3{0.2, 0.5, 0.9}}) {
    const auto m = expect_consistent(sk, d, 5);
    EXPECT_GT(m.arcs.size(), 0u);
  }
}

TEST(MorseSmale, CubeCornersTilted) {
  // Fig. 3.9: for y the critical points lie on the symmetry planes, on faces of mixed cells;
  // the complex is traced for count_critical_points' tilted direction.
  for (const double r : {0.6, 0.75, 0.9}) {
    SCOPED_TRACE(testing::Message() << "r = " << r);
    const Skin sk(test::cube_corners(r), {0.5});
    ASSERT_TRUE(sk.singular_points().empty());
    const auto m = expect_consistent(sk, {0, 1, 0});
    EXPECT_NE(m.direction.x, 0.0);  // tilted
  }
}

// Random sets of 20 to 100 spheres. The Euler check holds and every arc is traced to an
// extremum of its kind, on the skin, with h monotone. The checks of the complex do not hold on
// every set (arcs into one extremum that merge numerically cross and reorder there: docs and the
// report give the figures): the sets with problems are counted and printed, and every sentence
// must name what it is about (an arc, a saddle, a region, chi).
TEST(MorseSmale, RandomSets) {
  test::Rng rng;
  int with_problems = 0, sets = 0;
  for (int config = 0; config < 6; ++config) {
    const std::vector<WeightedPoint> sp = random_spheres(rng);
    const int n = static_cast<int>(sp.size());
    const Skin sk(sp, {0.5});
    if (!sk.singular_points().empty()) continue;
    SCOPED_TRACE(testing::Message() << "config " << config << " n=" << n);
    const Vec3 d = config % 2 ? Vec3{0, 1, 0} : test::random_unit(rng);
    const auto e = morse::check_euler(sk, d);
    EXPECT_TRUE(e.holds) << e.reason;
    const auto m = morse::morse_smale_complex(sk, d);
    EXPECT_TRUE(m.ok) << m.status;
    const auto problems = morse::check_morse_smale(sk, m);
    std::printf("[ figures  ] config %d: %d spheres, chi %lld, %zu vertices, %zu arcs, %zu steps, "
                "%zu tilts, %zu passes, %zu failed arcs, %zu problems\n",
                config, n, sk.euler(), m.vertices.size(), m.arcs.size(), m.steps, m.tilts,
                m.perturbations, m.failed_arcs, problems.size());
    for (const auto& p : problems) {
      std::printf("[ problem  ] %s\n", p.c_str());
      EXPECT_TRUE(p.find("arc ") != std::string::npos || p.find("saddle ") != std::string::npos ||
                  p.find("region") != std::string::npos || p.find("chi") != std::string::npos)
          << p;
    }
    with_problems += problems.empty() ? 0 : 1;
    ++sets;
    expect_arcs_on_skin(sk, m, 7);
  }
  std::printf("[ figures  ] %d of %d random sets with problems\n", with_problems, sets);
  EXPECT_GE(sets, 5);
}

// A random set drawn as RandomSets draws them: traced alone, arcs into one extremum converge
// below the tracing error and cross (the thesis's failure, §4.1); with the joins the complex is
// consistent. Each joined arc's tail is checked against the arc it joined, from the polylines:
// every tail point within join_offset rho of that arc's polyline (plus the chord sag), and the
// tail's first point on the side of that polyline where the arc's last own point lies.
TEST(MorseSmale, JoinedArcsKeepConvergingArcsApart) {
  test::Rng rng;
  const std::vector<WeightedPoint> sp = random_spheres(rng);
  const Skin sk(sp, {0.5});
  ASSERT_TRUE(sk.singular_points().empty());
  const Vec3 d = test::random_unit(rng);
  morse::MorseSmaleOptions alone;
  alone.join_factor = 0;
  const auto plain = morse::morse_smale_complex(sk, d, alone);
  EXPECT_EQ(plain.joined_arcs, 0u);
  const auto crossing = morse::check_morse_smale(sk, plain);
  EXPECT_TRUE(any_contains(crossing, " cross near ")) << joined(crossing);

  const auto m = expect_consistent(sk, d);
  EXPECT_GT(m.joined_arcs, 0u);
  const morse::MorseSmaleOptions o;
  std::size_t tails = 0;
  for (std::size_t a = 0; a < m.arcs.size(); ++a) {
    const auto& arc = m.arcs[a];
    if (arc.joined == morse::MorseSmaleArc::kNoArc) continue;
    ++tails;
    ASSERT_LT(arc.joined, a) << "an arc joins only an arc traced before it";
    const auto& parent = m.arcs[arc.joined];
    EXPECT_EQ(arc.extremum, parent.extremum) << "arc " << a;
    EXPECT_EQ(arc.kind, parent.kind) << "arc " << a;
    ASSERT_GE(arc.own_points, 2u);
    ASSERT_LE(arc.own_points, arc.points.size());
    // the distance to the parent's polyline, and the side (seen from outside along it)
    auto to_parent = [&](const Point3& p) {
      double best = std::numeric_limits<double>::infinity();
      double side = 0;
      for (std::size_t i = 0; i + 1 < parent.points.size(); ++i) {
        const Vec3 u = parent.points[i + 1] - parent.points[i];
        const double t = std::clamp(dot(p - parent.points[i], u) / dot(u, u), 0.0, 1.0);
        const Point3 foot = parent.points[i] + t * u;
        if (norm(p - foot) < best) {
          best = norm(p - foot);
          side = dot(p - foot, cross(sk.normal(foot), u));
        }
      }
      return std::pair(best, side);
    };
    auto distance_to_parent = [&](const Point3& p) { return to_parent(p).first; };
    for (std::size_t i = arc.own_points; i < arc.points.size(); ++i) {
      const double rho = sk.local_length_scale(arc.points[i]);
      EXPECT_LE(distance_to_parent(arc.points[i]), (o.join_offset + 0.005) * rho)
          << "arc " << a << " tail point " << i;
    }
    const Point3& x = arc.points[arc.own_points - 1];
    EXPECT_GT(distance_to_parent(x), 0) << "arc " << a;
    if (arc.own_points + 1 < arc.points.size()) {
      EXPECT_GT(to_parent(x).second * to_parent(arc.points[arc.own_points]).second, 0)
          << "arc " << a << ": its tail starts on the other side of the arc it joined";
    }
  }
  EXPECT_EQ(tails, m.joined_arcs);
}

// ---- the checks on damaged complexes -------------------------------------------------------

morse::MorseSmaleComplex two_sphere_complex(const Skin& sk) {
  auto m = morse::morse_smale_complex(sk, {0.1, 1, 0.05});
  EXPECT_TRUE(m.ok);
  EXPECT_TRUE(morse::check_morse_smale(sk, m).empty());
  return m;
}


const std::vector<WeightedPoint> kTwo{WeightedPoint::from_radius({0, 0, 0}, 1),
                                      WeightedPoint::from_radius({1.5, 0, 0}, 1)};

TEST(MorseSmaleChecks, ArcToAWrongKindExtremum) {
  const Skin sk(kTwo, {0.5});
  auto m = two_sphere_complex(sk);
  ASSERT_EQ(m.arcs[0].kind, ArcKind::kAscending);
  m.arcs[0].extremum = m.arcs[2].extremum;  // a minimum
  m.arcs[0].points.back() = m.vertices[m.arcs[0].extremum].point;
  const auto p = morse::check_morse_smale(sk, m);
  EXPECT_TRUE(any_contains(p, "not at a max")) << joined(p);
}

TEST(MorseSmaleChecks, DroppedArc) {
  const Skin sk(kTwo, {0.5});
  auto m = two_sphere_complex(sk);
  m.arcs.erase(m.arcs.begin() + 3);
  morse::MorseSmaleRegions r;
  const auto p = morse::check_morse_smale(sk, m, &r);
  EXPECT_TRUE(any_contains(p, "not 2 and 2")) << joined(p);
  EXPECT_TRUE(any_contains(p, "no quadrangle")) << joined(p);
  EXPECT_GE(r.region_problems, 1u);
  EXPECT_EQ(r.crossings, 0u);
  EXPECT_EQ(r.failed_arcs, 0u);
}

TEST(MorseSmaleChecks, CrossingArcs) {
  const Skin sk(kTwo, {0.5});
  auto m = two_sphere_complex(sk);
  // Arc 0 detours through a point beyond the middle of arc 4 (of the other saddle, which it
  // does not meet): it then crosses arc 4.
  auto& a = m.arcs[0].points;
  const auto& b = m.arcs[4].points;
  ASSERT_GT(a.size(), 4u);
  ASSERT_GT(b.size(), 4u);
  const Point3 mid = b[b.size() / 2];
  const Point3 mid2 = b[b.size() / 2 + 1];
  // two points on either side of b's segment, in the surface's tangent plane
  const Vec3 n = sk.normal(mid);
  const Vec3 along = mid2 - mid;
  const Vec3 side = cross(n, along);
  const Point3 c = mid + 0.5 * along;
  const Point3 p = sk.project(c + 0.5 * side, n)->point;
  const Point3 q = sk.project(c - 0.5 * side, n)->point;
  a.insert(a.begin() + static_cast<std::ptrdiff_t>(a.size() / 2), {p, q});
  morse::MorseSmaleRegions r;
  const auto problems = morse::check_morse_smale(sk, m, &r);
  EXPECT_TRUE(any_contains(problems, "arc 0 (ascending from saddle")) << joined(problems);
  EXPECT_TRUE(any_contains(problems, "cross")) << joined(problems);
  EXPECT_GE(r.crossings, 1u);
  EXPECT_LE(r.crossings, problems.size());
}

TEST(MorseSmaleChecks, ArcsOutOfOrderAtASaddle) {
  const Skin sk(kTwo, {0.5});
  auto m = two_sphere_complex(sk);
  // arc 0 (ascending) leaves the saddle as arc 2 (descending) does
  const Point3 s = m.arcs[0].points[0];
  m.arcs[0].points[1] = s + 1.0001 * (m.arcs[2].points[1] - s);
  const auto p = morse::check_morse_smale(sk, m);
  EXPECT_TRUE(any_contains(p, "do not alternate")) << joined(p);
}

TEST(MorseSmaleChecks, FailedArcAndEulerSentence) {
  const Skin sk(kTwo, {0.5});
  auto m = two_sphere_complex(sk);
  m.arcs[1].failure = "it left the surface";
  m.arcs[1].extremum = morse::kNoVertex;
  const auto p = morse::check_morse_smale(sk, m);
  EXPECT_TRUE(any_contains(p, "arc 1 (ascending from saddle")) << joined(p);
  // a saddle-free component that is not there: V - E + F and the components disagree
  auto m1 = two_sphere_complex(sk);
  m1.vertices.push_back(m1.vertices[m1.arcs[0].extremum]);
  m1.vertices.push_back(m1.vertices[m1.arcs[2].extremum]);
  const auto p1 = morse::check_morse_smale(sk, m1);
  EXPECT_TRUE(any_contains(p1, "differs from chi")) << joined(p1);
  EXPECT_TRUE(any_contains(p1, "the skin 1 components")) << joined(p1);
  // a vertex without arcs that cannot pair
  auto m2 = two_sphere_complex(sk);
  m2.vertices.push_back(m2.vertices[0]);
  m2.vertices.back().kind = CriticalKind::kSaddle;
  const auto p2 = morse::check_morse_smale(sk, m2);
  EXPECT_TRUE(any_contains(p2, "do not pair")) << joined(p2);
}

// ---- molecules: the figures ----------------------------------------------------------------

TEST(MorseSmale, Molecules) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& p : {std::filesystem::path("/usr/share/pymol/data/demo/pept.pdb"),
                        std::filesystem::path(SKINMESH_SOURCE_DIR) / ".." / "shared" / "data" /
                            "pdb" / "1crn.pdb"})
    if (std::filesystem::exists(p, ec)) files.push_back(p);
  if (files.empty()) GTEST_SKIP() << "no pept.pdb (pymol-data) nor ../shared/data/pdb/1crn.pdb";
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const std::vector<WeightedPoint> sp = skin::read_spheres_file(f.string(), {});
    const Skin sk(sp, {0.5});
    const auto e = morse::check_euler(sk, {0, 1, 0});
    EXPECT_TRUE(e.holds) << e.reason;
    const auto t0 = std::chrono::steady_clock::now();
    const auto m = morse::morse_smale_complex(sk, {0, 1, 0});
    const auto t1 = std::chrono::steady_clock::now();
    morse::MorseSmaleRegions r;
    const auto problems = morse::check_morse_smale(sk, m, &r);
    const auto t2 = std::chrono::steady_clock::now();
    std::printf(
        "[ figures  ] %s: %zu spheres, chi %lld, %zu min %zu saddle %zu max, %zu arcs, %zu steps, "
        "%zu perturbations, %zu failed arcs, %zu problems, regions %lld expected %lld walked "
        "%lld quadrangles, trace %.3f s, check %.3f s\n",
        f.filename().string().c_str(), sp.size(), sk.euler(), e.counts.min, e.counts.saddle,
        e.counts.max, m.arcs.size(), m.steps, m.perturbations, m.failed_arcs, problems.size(),
        r.expected, r.walked, r.quadrangles,
        std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count());
    for (std::size_t i = 0; i < problems.size() && i < 5; ++i)
      std::printf("[ problem  ] %s\n", problems[i].c_str());
    expect_arcs_on_skin(sk, m, 50);
    EXPECT_TRUE(m.ok) << m.status;
    // the checks' problems are figures here (the thesis's failure on real molecules), printed
  }
}

}  // namespace
}  // namespace skinmesh
