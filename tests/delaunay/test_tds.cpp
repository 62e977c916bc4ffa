// SPDX-License-Identifier: MIT
// The triangulation data structure alone, with no geometry: every local operation keeps a
// valid triangulated 3-sphere (checked by is_valid, by Euler's relation V - E + F - C = 0, and
// by brute-force queries), history records what replaced what, and a violated precondition
// changes nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <set>
#include <span>
#include <stdexcept>

#include "skinmesh/delaunay/tds.hpp"
#include "support/test_random.hpp"

namespace skinmesh::delaunay {
namespace {

// The boundary of the 4-simplex on the infinite vertex and four new ones: the smallest
// triangulated 3-sphere. Facet "omit k" gets the induced orientation (-1)^k; `invert_last`
// gets it wrong on purpose, `linked` false leaves the neighbours unset (for the validity tests).
Tds3 simplex_boundary(bool invert_last = false, bool linked = true) {
  Tds3 t;
  std::array<VertexId, 5> v = {kInfiniteVertex, t.add_vertex(), t.add_vertex(), t.add_vertex(),
                               t.add_vertex()};
  std::array<CellId, 5> c;
  for (int k = 0; k < 5; ++k) {
    std::array<VertexId, 4> q;
    for (int m = 0, n = 0; m < 5; ++m) {
      if (m != k) q[static_cast<std::size_t>(n++)] = v[static_cast<std::size_t>(m)];
    }
    if (k % 2 == 1 || (invert_last && k == 4)) std::swap(q[0], q[1]);
    c[static_cast<std::size_t>(k)] = t.create_cell(q);
  }
  if (!linked) return t;
  for (std::size_t k = 0; k < 5; ++k) {
    for (std::size_t m = k + 1; m < 5; ++m) {
      t.link(c[k], t.index_of(c[k], v[m]), c[m], t.index_of(c[m], v[k]));
    }
  }
  return t;
}

std::set<std::array<std::uint32_t, 4>> cell_sets(const Tds3& t) {
  std::set<std::array<std::uint32_t, 4>> out;
  for (std::uint32_t c = 0; c < t.cell_slots(); ++c) {
    if (!t.is_live(CellId{c})) continue;
    std::array<std::uint32_t, 4> q;
    for (int i = 0; i < 4; ++i) q[static_cast<std::size_t>(i)] = t.vertex(CellId{c}, i).value;
    std::sort(q.begin(), q.end());
    out.insert(q);
  }
  return out;
}

std::vector<CellId> live_cells(const Tds3& t) {
  std::vector<CellId> out;
  for (std::uint32_t c = 0; c < t.cell_slots(); ++c) {
    if (t.is_live(CellId{c})) out.push_back(CellId{c});
  }
  return out;
}

::testing::AssertionResult valid_sphere(const Tds3& t) {
  std::string why;
  if (!t.is_valid(&why)) return ::testing::AssertionFailure() << why;
  const auto [v, e, f, c] = t.face_counts();
  const auto chi = static_cast<long long>(v) - static_cast<long long>(e) +
                   static_cast<long long>(f) - static_cast<long long>(c);
  if (chi != 0) {
    return ::testing::AssertionFailure() << "Euler characteristic " << chi << " (V=" << v
                                         << " E=" << e << " F=" << f << " C=" << c << ")";
  }
  return ::testing::AssertionSuccess();
}

bool has_edge(const Tds3& t, VertexId a, VertexId b) {
  const auto adj = t.adjacent_vertices(a);
  return std::binary_search(adj.begin(), adj.end(), b);
}

bool has_triangle(const Tds3& t, VertexId a, VertexId b, VertexId c) {
  for (const CellId x : t.incident_cells(a)) {
    if (t.has_vertex(x, b) && t.has_vertex(x, c)) return true;
  }
  return false;
}

TEST(Tds3, SimplexBoundaryIsAValidSphere) {
  const Tds3 t = simplex_boundary();
  EXPECT_TRUE(valid_sphere(t));
  EXPECT_EQ(t.live_cell_count(), 5u);
  for (std::uint32_t v = 0; v < 5; ++v) EXPECT_EQ(t.incident_cells(VertexId{v}).size(), 4u);
}

TEST(Tds3, ValidityCheckCatchesBrokenStructures) {
  std::string why;
  EXPECT_FALSE(simplex_boundary(false, false).is_valid(&why));  // unlinked neighbours
  EXPECT_NE(why.find("neighbour"), std::string::npos) << why;
  // One cell inverted: orientations no longer match across its facets.
  EXPECT_FALSE(simplex_boundary(true).is_valid(&why));
  EXPECT_NE(why.find("orientation"), std::string::npos) << why;
}

TEST(Tds3, RandomLocalOperationsKeepASphere) {
  skinmesh::test::Rng rng;
  int counts[6] = {};  // over all runs: every operation must be exercised somewhere
  for (int run = 0; run < 10; ++run) {
    Tds3 t = simplex_boundary();
    for (int step = 0; step < 600; ++step) {
      const auto cells = live_cells(t);
      const CellId c = cells[rng.index(cells.size())];
      const int i = static_cast<int>(rng.index(4));
      int j = static_cast<int>(rng.index(3));
      if (j >= i) ++j;
      const int op = static_cast<int>(rng.index(6));
      bool done = false;
      switch (op) {
        case 0: {
          const VertexId p = t.add_vertex();
          const auto out = t.flip14(c, p);
          for (int k = 0; k < 4; ++k) EXPECT_EQ(t.vertex(out[static_cast<std::size_t>(k)], k), p);
          done = true;
          break;
        }
        case 1: {
          const CellId d = t.neighbour(c, i);
          const VertexId p = t.vertex(c, i), q = t.vertex(d, t.mirror_index(c, i));
          if (!has_edge(t, p, q)) {
            const auto out = t.flip23(c, i);
            for (const CellId x : out) EXPECT_TRUE(t.has_vertex(x, p) && t.has_vertex(x, q));
            done = true;
          }
          break;
        }
        case 2: {
          const auto star = t.edge_star(c, i, j);
          if (star.size() == 3) {
            std::vector<VertexId> link;
            for (const CellId x : star) {
              for (int m = 0; m < 4; ++m) {
                const VertexId w = t.vertex(x, m);
                if (w != t.vertex(c, i) && w != t.vertex(c, j) &&
                    std::find(link.begin(), link.end(), w) == link.end()) {
                  link.push_back(w);
                }
              }
            }
            ASSERT_EQ(link.size(), 3u);
            if (!has_triangle(t, link[0], link[1], link[2])) {
              t.flip32(c, i, j);
              done = true;
            }
          }
          break;
        }
        case 3: {
          const VertexId p = t.vertex(c, i);
          if (t.vertex_count() > 5 && t.incident_cells(p).size() == 4) {
            // The four link vertices must not already span a cell (else two cells coincide).
            const auto adj = t.adjacent_vertices(p);
            bool spanned = false;
            for (const CellId x : t.incident_cells(adj[0])) {
              int shared = 0;
              for (const VertexId w : adj) shared += t.has_vertex(x, w);
              spanned |= shared == 4;
            }
            if (!spanned) {
              t.flip41(c, i);
              EXPECT_EQ(t.incident_cell(p), kNoCell);
              done = true;
            }
          }
          break;
        }
        case 4:
          t.split_facet(c, i, t.add_vertex());
          done = true;
          break;
        case 5: {
          const auto degree = t.edge_star(c, i, j).size();
          const auto before = t.live_cell_count();
          const VertexId s = t.vertex(c, i), e = t.vertex(c, j);
          const VertexId p = t.add_vertex();
          t.split_edge(c, i, j, p);
          EXPECT_EQ(t.live_cell_count(), before + degree);
          EXPECT_FALSE(has_edge(t, s, e));
          EXPECT_TRUE(has_edge(t, s, p) && has_edge(t, p, e));
          done = true;
          break;
        }
      }
      if (done) ++counts[op];
      ASSERT_TRUE(valid_sphere(t)) << "after op " << op << " at step " << step;
    }
  }
  for (int op = 0; op < 6; ++op) EXPECT_GT(counts[op], 0) << "op " << op << " never ran";
}

TEST(Tds3, Flip23ThenFlip32RestoresTheCells) {
  skinmesh::test::Rng rng;
  Tds3 t = simplex_boundary();
  for (int k = 0; k < 50; ++k) {
    const auto cells = live_cells(t);
    t.flip14(cells[rng.index(cells.size())], t.add_vertex());
  }
  int tried = 0;
  for (int k = 0; k < 200; ++k) {
    const auto cells = live_cells(t);
    const CellId c = cells[rng.index(cells.size())];
    const int i = static_cast<int>(rng.index(4));
    const VertexId p = t.vertex(c, i), q = t.vertex(t.neighbour(c, i), t.mirror_index(c, i));
    if (has_edge(t, p, q)) continue;
    const auto before = cell_sets(t);
    const auto out = t.flip23(c, i);
    ASSERT_TRUE(valid_sphere(t));
    t.flip32(out[0], t.index_of(out[0], p), t.index_of(out[0], q));
    ASSERT_TRUE(valid_sphere(t));
    EXPECT_EQ(cell_sets(t), before);
    ++tried;
  }
  EXPECT_GT(tried, 20);
}

TEST(Tds3, SplitAndRemoveADegreeFourVertexRestoresTheCells) {
  Tds3 t = simplex_boundary();
  const auto before = cell_sets(t);
  const CellId c = live_cells(t)[2];
  const VertexId p = t.add_vertex();
  const auto out = t.flip14(c, p);
  EXPECT_TRUE(valid_sphere(t));
  const CellId back = t.flip41(out[1], 1);
  EXPECT_TRUE(valid_sphere(t));
  EXPECT_EQ(cell_sets(t), before);
  EXPECT_TRUE(t.is_live(back));
}

TEST(Tds3, QueriesMatchBruteForce) {
  skinmesh::test::Rng rng;
  Tds3 t = simplex_boundary();
  for (int k = 0; k < 80; ++k) {
    const auto cells = live_cells(t);
    t.flip14(cells[rng.index(cells.size())], t.add_vertex());
  }
  for (int k = 0; k < 60; ++k) {
    const auto cells = live_cells(t);
    const CellId c = cells[rng.index(cells.size())];
    const int i = static_cast<int>(rng.index(4));
    const VertexId p = t.vertex(c, i), q = t.vertex(t.neighbour(c, i), t.mirror_index(c, i));
    if (!has_edge(t, p, q)) t.flip23(c, i);
  }
  ASSERT_TRUE(valid_sphere(t));
  const auto cells = live_cells(t);
  for (std::uint32_t v = 0; v < t.vertex_count(); ++v) {
    std::set<std::uint32_t> brute, got;
    for (const CellId c : cells) {
      if (t.has_vertex(c, VertexId{v})) brute.insert(c.value);
    }
    for (const CellId c : t.incident_cells(VertexId{v})) got.insert(c.value);
    EXPECT_EQ(got, brute) << "vertex " << v;
  }
  for (const CellId c : cells) {
    for (int i = 0; i < 4; ++i) {
      for (int j = i + 1; j < 4; ++j) {
        const auto star = t.edge_star(c, i, j);
        std::set<std::uint32_t> brute, got;
        for (const CellId d : cells) {
          if (t.has_vertex(d, t.vertex(c, i)) && t.has_vertex(d, t.vertex(c, j)))
            brute.insert(d.value);
        }
        for (const CellId d : star) got.insert(d.value);
        ASSERT_EQ(got, brute);
        ASSERT_EQ(star.size(), got.size()) << "a cell visited twice";
        // consecutive cells of the rotation are neighbours
        for (std::size_t k = 0; k < star.size(); ++k) {
          const CellId a = star[k], b = star[(k + 1) % star.size()];
          bool adjacent = false;
          for (int m = 0; m < 4; ++m) adjacent |= t.neighbour(a, m) == b;
          EXPECT_TRUE(adjacent);
        }
      }
    }
  }
}

TEST(Tds3, FailedPreconditionsChangeNothing) {
  Tds3 t = simplex_boundary();
  const auto before = cell_sets(t);
  const CellId c = live_cells(t)[0];
  // 3-2 on an edge of degree 3 whose link triangle is already a cell facet? On the simplex
  // boundary every edge has degree 3; ask replace() directly for an inverted cell instead.
  const CellId old[1] = {c};
  auto inverted = t.cell(c).v;
  std::swap(inverted[0], inverted[1]);
  const std::array<std::array<VertexId, 4>, 1> bad = {inverted};
  EXPECT_THROW(t.replace(old, bad), std::logic_error);
  EXPECT_EQ(cell_sets(t), before);
  EXPECT_TRUE(valid_sphere(t));
  // A new cell whose facets do not close up the hole.
  const VertexId p = t.add_vertex();
  auto half = t.cell(c).v;
  half[0] = p;
  const std::array<std::array<VertexId, 4>, 1> open = {half};
  EXPECT_THROW(t.replace(old, open), std::logic_error);
  EXPECT_EQ(cell_sets(t), before);
  // A cell listed twice; then the same replacement listed once goes through (no mark left on
  // the cell by the refused call), and replacing a cell by itself changes no cell set.
  const CellId twice[2] = {c, c};
  const std::array<std::array<VertexId, 4>, 2> two = {t.cell(c).v, t.cell(c).v};
  EXPECT_THROW(t.replace(twice, two), std::logic_error);
  EXPECT_EQ(cell_sets(t), before);
  EXPECT_EQ(t.traversal_mark(c), 0);
  const std::array<std::array<VertexId, 4>, 1> same = {t.cell(c).v};
  const CellId again = t.replace(old, same).at(0);
  EXPECT_EQ(cell_sets(t), before);
  EXPECT_EQ(t.traversal_mark(again), 0);
  EXPECT_TRUE(valid_sphere(t));
  // flip41 on a vertex of degree other than four, flip14 with a vertex already placed.
  t.flip14(c, p);
  const CellId some = t.incident_cell(VertexId{1});
  EXPECT_THROW(t.flip41(some, t.index_of(some, VertexId{1})), std::logic_error);
  EXPECT_THROW(t.flip14(some, p), std::logic_error);
  EXPECT_TRUE(valid_sphere(t));
}

// replace() pairs the new cells' facets with each other and with the old region's boundary;
// every way the pairing can fail is refused with nothing changed (and no mark left), and the
// valid version of each goes through.
TEST(Tds3, EveryBrokenPairingIsRefusedAndChangesNothing) {
  Tds3 t = simplex_boundary();
  const auto before = cell_sets(t);
  const CellId c = live_cells(t)[1];
  const CellId d = t.neighbour(c, 0);
  const VertexId p = t.add_vertex();
  // c split at p: corner i of c replaced by p (the orientation kept).
  std::vector<std::array<VertexId, 4>> split;
  for (std::size_t i = 0; i < 4; ++i) {
    auto q = t.cell(c).v;
    q[i] = p;
    split.push_back(q);
  }
  auto refused = [&](std::span<const CellId> old, std::vector<std::array<VertexId, 4>> cells) {
    EXPECT_THROW(t.replace(old, cells), std::logic_error);
    EXPECT_EQ(cell_sets(t), before);
    for (const CellId x : live_cells(t)) EXPECT_EQ(t.traversal_mark(x), 0);
    EXPECT_TRUE(valid_sphere(t));
  };
  const CellId one[1] = {c};
  const CellId both[2] = {c, d};
  // One cell short: a boundary facet uncovered, three facets without a partner.
  refused(one, {split[0], split[1], split[2]});
  // One cell twice: its facets met three times, or twice the same way.
  refused(one, {split[0], split[1], split[2], split[3], split[0]});
  // One cell inverted.
  {
    auto cells = split;
    std::swap(cells[2][0], cells[2][1]);
    refused(one, cells);
  }
  // Two old cells, and the new ones fill only the first: the second's boundary uncovered.
  refused(both, split);
  // The same with the second cell given back: valid.
  {
    auto cells = split;
    cells.push_back(t.cell(d).v);
    const auto made = t.replace(both, cells);
    EXPECT_EQ(made.size(), 5u);
    EXPECT_TRUE(valid_sphere(t));
    EXPECT_EQ(t.incident_cells(p).size(), 4u);
  }
}

TEST(Tds3, HistoryRecordsTheReplacingCellsAndIsNotRecycled) {
  Tds3 t = simplex_boundary();
  t.keep_history(true);
  const CellId c = live_cells(t)[0];
  const auto out = t.flip14(c, t.add_vertex());
  EXPECT_FALSE(t.is_live(c));
  const auto kids = t.children(c);
  ASSERT_EQ(kids.size(), 4u);
  for (int k = 0; k < 4; ++k)
    EXPECT_EQ(kids[static_cast<std::size_t>(k)], out[static_cast<std::size_t>(k)]);
  for (const CellId x : out) EXPECT_NE(x, c);  // the dead cell's slot is not reused
  const auto slots = t.cell_slots();
  const VertexId p = t.vertex(out[0], 0);
  const CellId back = t.flip41(out[0], 0);
  EXPECT_EQ(t.cell_slots(), slots + 1);
  for (const CellId x : out) {
    ASSERT_EQ(t.children(x).size(), 1u);
    EXPECT_EQ(t.children(x)[0], back);
  }
  EXPECT_EQ(t.incident_cell(p), kNoCell);
  EXPECT_GT(t.history_bytes(), 0u);
  // Without history, dead slots are recycled.
  t.keep_history(false);
  const auto slots2 = t.cell_slots();
  t.flip14(back, t.add_vertex());
  EXPECT_EQ(t.cell_slots(), slots2);
  EXPECT_TRUE(valid_sphere(t));
}

}  // namespace
}  // namespace skinmesh::delaunay
