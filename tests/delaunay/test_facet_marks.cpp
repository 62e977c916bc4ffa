// SPDX-License-Identifier: MIT
// The observer door (cell_observer.hpp) and FacetMarks on it, against snapshots: before each
// operation every triangle of the triangulation is listed (sorted vertex triples); after it,
// the destroyed ones are exactly those listed before and gone after, each reported once, a
// mark survives exactly on the marked triangles that remain, and the cells reported born are
// the new vertex's star. A counting observer checks that every cell that dies is reported
// dying while intact and every live cell was reported born, through cavities, flips, weight
// changes and their undo.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "skinmesh/delaunay/facet_marks.hpp"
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

// Every triangle (with the infinite vertex too), and the marked ones.
void snapshot(const Tds3& tds, const FacetMarks& marks, std::set<Triple>* all,
              std::set<Triple>* marked) {
  all->clear();
  marked->clear();
  for (std::uint32_t k = 0; k < tds.cell_slots(); ++k) {
    const CellId c{k};
    if (!tds.is_live(c)) continue;
    for (int i = 0; i < 4; ++i) {
      const Triple tr = facet_triple(tds, c, i);
      all->insert(tr);
      if (marks.marked(c, i)) marked->insert(tr);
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
      s.push_back({{double(rng.uniform_int(0, 5)), double(rng.uniform_int(0, 5)),
                    double(rng.uniform_int(0, 5))},
                   0});
    } else {
      // Points on a sphere, as the surface mesher's samples are on a surface.
      const double z = 2 * rng.unit() - 1, a = 6.283185307179586 * rng.unit();
      const double r = std::sqrt(1 - z * z);
      s.push_back({{r * std::cos(a), r * std::sin(a), z}, 0});
    }
  }
  return s;
}

// Marks about a sixth of the facets of a 3D triangulation at random, set or cleared.
void mark_some(const Tds3& tds, FacetMarks& marks, test::Rng& rng, bool clear_too) {
  for (std::uint32_t c = 0; c < tds.cell_slots(); ++c) {
    if (!tds.is_live(CellId{c})) continue;
    for (int i = 0; i < 4; ++i) {
      if (rng.index(6) == 0) marks.mark(tds, CellId{c}, i, clear_too ? rng.coin() : true);
    }
  }
}

void run(FacetMarks::Report report, int family, test::Rng& rng) {
  RegularTriangulation t;
  FacetMarks marks(report);
  t.set_observer(&marks);
  const auto pts = test_points(rng, family, 250);
  std::set<Triple> before, marked_before, after, marked_after;
  std::size_t reported = 0, reported_marked = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (t.dimension() == 3) mark_some(t.tds(), marks, rng, true);
    ASSERT_TRUE(marks.is_consistent(t.tds()));
    snapshot(t.tds(), marks, &before, &marked_before);
    const bool was_3d = t.dimension() == 3;
    marks.forget_last();
    const std::uint32_t q = t.insert(pts[k]);
    std::string why;
    ASSERT_TRUE(t.is_valid(&why)) << why << " (point " << k << ")";
    ASSERT_TRUE(marks.is_consistent(t.tds())) << "point " << k;
    snapshot(t.tds(), marks, &after, &marked_after);
    // Marks stay exactly on the marked triangles that survive (a raise clears them all).
    std::set<Triple> expect_marked;
    if (was_3d) {
      for (const Triple& tr : marked_before) {
        if (after.count(tr)) expect_marked.insert(tr);
      }
    }
    EXPECT_EQ(marked_after, expect_marked) << "point " << k;
    if (!was_3d) continue;  // a raise of the dimension renames cells; no report is promised
    // The report: the triangles gone, each once, with their marks.
    std::vector<Triple> gone, gone_marked, got, got_marked;
    for (const Triple& tr : before) {
      if (after.count(tr)) continue;
      gone.push_back(tr);
      if (marked_before.count(tr)) gone_marked.push_back(tr);
    }
    for (const auto& f : marks.destroyed()) {
      Triple tr{f.v[0].value, f.v[1].value, f.v[2].value};
      std::sort(tr.begin(), tr.end());
      got.push_back(tr);
      EXPECT_EQ(f.marked, marked_before.count(tr) == 1) << "point " << k;
      if (f.marked) got_marked.push_back(tr);
    }
    std::sort(got.begin(), got.end());
    std::sort(got_marked.begin(), got_marked.end());
    EXPECT_TRUE(std::adjacent_find(got.begin(), got.end()) == got.end()) << "reported twice";
    EXPECT_EQ(got, report == FacetMarks::Report::kAll ? gone : gone_marked) << "point " << k;
    reported += got.size();
    reported_marked += got_marked.size();
    // The cells born are the new vertex's star (nothing for a repeated grid point).
    std::vector<CellId> born(marks.born().begin(), marks.born().end());
    std::sort(born.begin(), born.end());
    if (t.state(q) != RegularTriangulation::State::kVertex) {
      EXPECT_TRUE(born.empty());
      continue;
    }
    std::vector<CellId> star = t.tds().incident_cells(RegularTriangulation::vertex_of(q));
    std::sort(star.begin(), star.end());
    EXPECT_EQ(born, star) << "point " << k;
  }
  EXPECT_GT(reported_marked, 100u);  // marked triangles were destroyed and reported
  if (report == FacetMarks::Report::kAll) {
    EXPECT_GT(reported, reported_marked);
  }
}

TEST(FacetMarks, DestroyedTrianglesMarksAndBornCellsMatchSnapshots) {
  test::Rng rng;
  for (const auto r : {FacetMarks::Report::kAll, FacetMarks::Report::kMarked}) {
    for (int family = 0; family < 3; ++family) {
      SCOPED_TRACE("family " + std::to_string(family));
      run(r, family, rng);
    }
  }
}

// Flip-based insertion goes through Tds3::replace: the marks of the triangles it does not
// destroy survive there too.
TEST(FacetMarks, FlipInsertionKeepsTheMarksOfSurvivingTriangles) {
  test::Rng rng;
  TriangulationOptions o;
  o.insertion = Insertion::kFlips;
  RegularTriangulation t(o);
  FacetMarks marks;
  t.set_observer(&marks);
  const auto pts = test_points(rng, 0, 200);
  std::set<Triple> before, marked_before, after, marked_after;
  std::size_t kept = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (t.dimension() == 3) mark_some(t.tds(), marks, rng, false);
    snapshot(t.tds(), marks, &before, &marked_before);
    const bool was_3d = t.dimension() == 3;
    t.insert(pts[k]);
    std::string why;
    ASSERT_TRUE(t.is_valid(&why)) << why;
    ASSERT_TRUE(marks.is_consistent(t.tds()));
    snapshot(t.tds(), marks, &after, &marked_after);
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

// An observer that keeps its own per-cell record: every cell it is told is dying must be one
// it was told was born (or that existed before it was attached) and intact at that moment;
// after every operation the cells it believes alive are exactly the live cells.
class Ledger final : public CellObserver {
 public:
  void adopt(const Tds3& tds) {
    alive_.assign(tds.cell_slots(), 0);
    for (std::uint32_t k = 0; k < tds.cell_slots(); ++k) alive_[k] = tds.is_live(CellId{k});
  }
  void cells_dying(const Tds3& tds, std::span<const CellId> dying) override {
    for (const CellId c : dying) {
      if (c.value >= alive_.size() || !alive_[c.value] || !tds.is_live(c)) ++errors;
      for (int i = 0; i < 4; ++i) {
        if (!tds.is_live(tds.neighbour(c, i))) ++errors;  // intact: its neighbours are live
      }
      alive_[c.value] = 0;
      ++died;
    }
  }
  void cells_born(const Tds3& tds, std::span<const CellId> born) override {
    if (alive_.size() < tds.cell_slots()) alive_.resize(tds.cell_slots(), 0);
    for (const CellId c : born) {
      if (alive_[c.value] || !tds.is_live(c)) ++errors;
      alive_[c.value] = 1;
      ++made;
    }
  }
  void cells_renamed(const Tds3& tds) override {
    adopt(tds);
    ++renamed;
    adopted = tds.live_cell_count();
    made = died = 0;
  }
  bool matches(const Tds3& tds) const {
    for (std::uint32_t k = 0; k < tds.cell_slots(); ++k) {
      if ((k < alive_.size() && alive_[k]) != tds.is_live(CellId{k})) return false;
    }
    return true;
  }
  // Counts since the last renaming, when `adopted` cells were live.
  std::size_t errors = 0, died = 0, made = 0, renamed = 0, adopted = 0;

 private:
  std::vector<char> alive_;
};

TEST(CellObserver, EveryOperationReportsItsCells) {
  test::Rng rng;
  for (const Insertion ins : {Insertion::kCavity, Insertion::kFlips}) {
    TriangulationOptions o;
    o.insertion = ins;
    RegularTriangulation t(o);
    Ledger ledger;
    t.set_observer(&ledger);
    for (const WeightedPoint& p : test_points(rng, 1, 150)) {
      t.insert({p.p, rng.uniform(0, 0.3)});
      ASSERT_TRUE(ledger.matches(t.tds()));
    }
    EXPECT_EQ(ledger.renamed, 3u);  // the raises to dimensions 1, 2 and 3
    // Weight changes and their undo, in reverse order.
    std::vector<RegularTriangulation::WeightChange> changes;
    for (int k = 0; k < 20; ++k) {
      const auto i = static_cast<std::uint32_t>(rng.index(t.size()));
      if (t.state(i) != RegularTriangulation::State::kVertex) continue;
      changes.push_back(t.raise_weight(i, t.sphere(i).w + rng.uniform(0, 0.5)));
      ASSERT_TRUE(ledger.matches(t.tds()));
    }
    for (auto it = changes.rbegin(); it != changes.rend(); ++it) {
      t.undo(*it);
      ASSERT_TRUE(ledger.matches(t.tds()));
    }
    std::string why;
    EXPECT_TRUE(t.is_valid(&why)) << why;
    EXPECT_EQ(ledger.errors, 0u);
    EXPECT_GT(ledger.died, 100u);
    EXPECT_EQ(ledger.adopted + ledger.made - ledger.died, t.tds().live_cell_count());
  }
}

// A copy of a triangulation is another triangulation: it does not tell the original's
// observer anything.
TEST(CellObserver, CopiesHaveNoObserver) {
  test::Rng rng;
  RegularTriangulation t;
  Ledger ledger;
  t.set_observer(&ledger);
  for (const WeightedPoint& p : test_points(rng, 0, 30)) t.insert(p);
  const std::size_t made = ledger.made;
  RegularTriangulation copy = t;
  EXPECT_EQ(copy.tds().observer(), nullptr);
  copy.insert({{0.5, 0.5, 0.5}, 0});
  EXPECT_EQ(ledger.made, made);
}

}  // namespace
}  // namespace skinmesh::delaunay
