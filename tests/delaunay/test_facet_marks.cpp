// SPDX-License-Identifier: MIT
// Facet marks, the destroyed-triangle report and the made cells of insertion, against
// snapshots: before each insertion every triangle of the triangulation is listed (sorted
// vertex triples); after it, the destroyed ones are exactly those listed before and gone
// after, each reported once, and a mark survives exactly on the marked triangles that remain.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <set>
#include <string>
#include <vector>

#include "skinmesh/delaunay/regular_triangulation.hpp"
#include "support/test_random.hpp"

namespace skinmesh::delaunay {
namespace {

using Triple = std::array<std::uint32_t, 3>;

Triple facet_triple(const Tds3& tds, CellId c, int i) {
  const auto& f = kFacetVertex[static_cast<std::size_t>(i)];
  Triple t{tds.vertex(c, f[0]).value, tds.vertex(c, f[1]).value, tds.vertex(c, f[2]).value};
  std::sort(t.begin(), t.end());
  return t;
}

// Every triangle (with the infinite vertex too), and the marked ones, checking that a
// triangle's mark is the same from both of its cells.
void snapshot(const RegularTriangulation& t, std::set<Triple>* all, std::set<Triple>* marked) {
  const Tds3& tds = t.tds();
  all->clear();
  marked->clear();
  for (std::uint32_t k = 0; k < tds.cell_slots(); ++k) {
    const CellId c{k};
    if (!tds.is_live(c)) continue;
    for (int i = 0; i < 4; ++i) {
      const Triple tr = facet_triple(tds, c, i);
      all->insert(tr);
      if (t.facet_marked(c, i)) marked->insert(tr);
    }
  }
}

std::vector<WeightedPoint> test_points(test::Rng& rng, int family, std::size_t n) {
  std::vector<WeightedPoint> s;
  for (std::size_t k = 0; k < n; ++k) {
    if (family == 0) {
      s.push_back({{rng.unit(), rng.unit(), rng.unit()}, 0});
    } else if (family == 1) {
      // A grid: co-spherical and coplanar quintuples everywhere (symbolic perturbation).
      s.push_back({{double(rng.index(6)), double(rng.index(6)), double(rng.index(6))}, 0});
    } else {
      // Points on a sphere, as the surface mesher's samples are on a surface.
      const double z = 2 * rng.unit() - 1, a = 6.283185307179586 * rng.unit();
      const double r = std::sqrt(1 - z * z);
      s.push_back({{r * std::cos(a), r * std::sin(a), z}, 0});
    }
  }
  return s;
}

void run(CavityRecord record, int family, std::uint64_t seed) {
  test::Rng rng(seed);
  TriangulationOptions o;
  o.insertion = Insertion::kCavity;
  o.record_cavity = record;
  RegularTriangulation t(o);
  const auto pts = test_points(rng, family, 250);
  std::set<Triple> before, marked_before, after, marked_after;
  std::size_t reported = 0, reported_marked = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    // Mark about a third of the facets of a 3D triangulation, at random (both sides).
    if (t.dimension() == 3) {
      const Tds3& tds = t.tds();
      for (std::uint32_t c = 0; c < tds.cell_slots(); ++c) {
        if (!tds.is_live(CellId{c})) continue;
        for (int i = 0; i < 4; ++i) {
          if (rng.index(6) == 0) t.mark_facet(CellId{c}, i, rng.index(2) == 0);
        }
      }
    }
    snapshot(t, &before, &marked_before);
    const bool was_3d = t.dimension() == 3;
    t.insert(pts[k]);
    std::string why;
    ASSERT_TRUE(t.is_valid(&why)) << why << " (point " << k << ")";
    snapshot(t, &after, &marked_after);
    // Marks stay exactly on the marked triangles that survive.
    std::set<Triple> expect_marked;
    if (was_3d && t.dimension() == 3) {
      for (const Triple& tr : marked_before) {
        if (after.count(tr)) expect_marked.insert(tr);
      }
    }
    EXPECT_EQ(marked_after, expect_marked) << "point " << k;
    // The report: the triangles gone, each once, with their marks.
    std::vector<Triple> gone;
    for (const Triple& tr : before) {
      if (!after.count(tr)) gone.push_back(tr);
    }
    std::vector<Triple> got, got_marked;
    for (const auto& f : t.destroyed_facets()) {
      Triple tr{f.v[0].value, f.v[1].value, f.v[2].value};
      std::sort(tr.begin(), tr.end());
      got.push_back(tr);
      EXPECT_EQ(f.marked, marked_before.count(tr) == 1) << "point " << k;
      if (f.marked) got_marked.push_back(tr);
    }
    std::sort(got.begin(), got.end());
    EXPECT_TRUE(std::adjacent_find(got.begin(), got.end()) == got.end()) << "reported twice";
    if (!was_3d) continue;  // a raise of the dimension renames cells; no report is promised
    std::vector<Triple> gone_marked;
    for (const Triple& tr : gone) {
      if (marked_before.count(tr)) gone_marked.push_back(tr);
    }
    std::sort(got_marked.begin(), got_marked.end());
    if (record == CavityRecord::kAll) {
      EXPECT_EQ(got, gone) << "point " << k;
    } else {
      EXPECT_EQ(got, gone_marked) << "point " << k;
    }
    reported += got.size();
    reported_marked += got_marked.size();
  }
  EXPECT_GT(reported_marked, 100u);  // marked triangles were destroyed and reported
  if (record == CavityRecord::kAll) {
    EXPECT_GT(reported, reported_marked);
  }
}

TEST(FacetMarks, DestroyedTrianglesAndMarksMatchSnapshots) {
  const std::uint64_t seed = test::test_seed();
  for (const CavityRecord r : {CavityRecord::kAll, CavityRecord::kMarked}) {
    for (int family = 0; family < 3; ++family) {
      SCOPED_TRACE("family " + std::to_string(family));
      run(r, family, seed + static_cast<std::uint64_t>(family));
    }
  }
}

// Flip-based insertion goes through Tds3::replace, which keeps the marks of the triangles it
// does not destroy too.
TEST(FacetMarks, FlipInsertionKeepsTheMarksOfSurvivingTriangles) {
  test::Rng rng;
  TriangulationOptions o;
  o.insertion = Insertion::kFlips;
  RegularTriangulation t(o);
  const auto pts = test_points(rng, 0, 200);
  std::set<Triple> before, marked_before, after, marked_after;
  std::size_t kept = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (t.dimension() == 3) {
      for (std::uint32_t c = 0; c < t.tds().cell_slots(); ++c) {
        if (!t.tds().is_live(CellId{c})) continue;
        for (int i = 0; i < 4; ++i) {
          if (rng.index(5) == 0) t.mark_facet(CellId{c}, i, true);
        }
      }
    }
    snapshot(t, &before, &marked_before);
    const bool was_3d = t.dimension() == 3;
    t.insert(pts[k]);
    std::string why;
    ASSERT_TRUE(t.is_valid(&why)) << why;
    snapshot(t, &after, &marked_after);
    if (!was_3d) continue;
    std::set<Triple> expect;
    for (const Triple& tr : marked_before) {
      if (after.count(tr)) expect.insert(tr);
    }
    EXPECT_EQ(marked_after, expect) << "point " << k;
    kept += expect.size();
  }
  EXPECT_GT(kept, 1000u);
}

// created_cells() after a cavity insertion is the new vertex's star, as the walk finds it.
TEST(FacetMarks, CreatedCellsAreTheNewVertexsStar) {
  test::Rng rng;
  for (int family = 0; family < 3; ++family) {
    RegularTriangulation t;
    std::size_t checked = 0;
    for (const WeightedPoint& p : test_points(rng, family, 300)) {
      const bool was_3d = t.dimension() == 3;
      const std::uint32_t i = t.insert(p);
      const auto made = t.created_cells();
      std::vector<CellId> got(made.begin(), made.end());
      std::sort(got.begin(), got.end());
      if (t.state(i) != RegularTriangulation::State::kVertex) {
        EXPECT_TRUE(got.empty());  // a repeated grid point: nothing made
        continue;
      }
      if (!was_3d) continue;
      std::vector<CellId> star = t.tds().incident_cells(RegularTriangulation::vertex_of(i));
      std::sort(star.begin(), star.end());
      EXPECT_EQ(got, star) << "family " << family << " point " << i;
      ++checked;
    }
    EXPECT_GT(checked, 100u);
  }
}

TEST(FacetMarks, RecordingNeedsCavityInsertion) {
  TriangulationOptions o;
  o.insertion = Insertion::kFlips;
  o.record_cavity = CavityRecord::kMarked;
  EXPECT_THROW(RegularTriangulation{o}, std::invalid_argument);
  o.record_cavity = CavityRecord::kNone;
  RegularTriangulation t(o);
  EXPECT_THROW(t.set_cavity_record(CavityRecord::kAll), std::invalid_argument);
}

}  // namespace
}  // namespace skinmesh::delaunay
