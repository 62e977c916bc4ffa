// SPDX-License-Identifier: MIT
// The triangulation data structure: the combinatorics of a triangulated 3-sphere, with no
// coordinates (docs/design.md §7: combinatorics apart from geometry). The regular triangulation,
// the mixed complex and the tetrahedral refinement all sit on it; it can be tested with no
// floating point at all.
//
// Storage (docs/design.md §3): index arrays. A cell stores four vertex ids and four neighbour
// references; neighbour i is the cell across the facet opposite vertex i, packed with the index
// of that facet in the neighbour (its "mirror"), so that crossing a facet never searches
// (as in HXT). One infinite vertex (id 0) closes the hull, so every facet has two cells. Dead
// cells go to a free list and are recycled, unless history is kept (the flip-history DAG needs
// the dead cells; see keep_history()).
//
//              v3              cell (v0, v1, v2, v3), positively oriented:
//             /|\ .            orient3d(v0, v1, v2, v3) > 0.
//            / | \ .
//           /  |  \ .          facet i = the three vertices other than v_i, listed in
//         v0---|---v2          kFacetVertex[i] order; (kFacetVertex[i], i) is an even
//           \  |  / .          permutation of (0, 1, 2, 3), so v_i lies on the positive side
//            \ | / .           of its facet: orient3d(facet, v_i) > 0.
//             \|/ .
//              v1              neighbour i shares facet i; its own copy of that facet has
//                              the opposite orientation (the two apexes lie on opposite sides).
//
// Validity (is_valid): every live cell has four distinct vertices; neighbour references are
// symmetric and their mirrors right; two neighbours share exactly the facet's three vertices,
// with opposite orientations; every vertex in use names a live incident cell. A triangulated
// 3-sphere also satisfies V - E + F - C = 0 (checked by the tests).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "skinmesh/base/pod_vector.hpp"
#include "skinmesh/delaunay/cell_observer.hpp"

namespace skinmesh::delaunay {

// Distinct index types (docs/design.md §7): a vertex id is not a cell id.
struct VertexId {
  std::uint32_t value = 0;
  friend constexpr bool operator==(VertexId, VertexId) = default;
  friend constexpr auto operator<=>(VertexId, VertexId) = default;
};
struct CellId {
  std::uint32_t value = 0;
  friend constexpr bool operator==(CellId, CellId) = default;
  friend constexpr auto operator<=>(CellId, CellId) = default;
};

inline constexpr VertexId kInfiniteVertex{0};
inline constexpr CellId kNoCell{0xffffffffu};

// The facets of a cell: kFacetVertex[i] lists the local indices of facet i in the order that
// makes (kFacetVertex[i][0], [1], [2], i) an even permutation.
inline constexpr std::array<std::array<int, 3>, 4> kFacetVertex = {
    {{1, 3, 2}, {0, 2, 3}, {0, 3, 1}, {0, 1, 2}}};

// kOtherTwo[a][b]: the two indices of 0..3 other than a and b (a != b), ascending: the
// corners of facet b of a cell other than vertex a.
inline constexpr std::array<std::array<std::array<int, 2>, 4>, 4> kOtherTwo = [] {
  std::array<std::array<std::array<int, 2>, 4>, 4> t{};
  for (std::size_t a = 0; a < 4; ++a) {
    for (std::size_t b = 0; b < 4; ++b) {
      for (int m = 0, n = 0; m < 4; ++m) {
        if (m != static_cast<int>(a) && m != static_cast<int>(b) && n < 2)
          t[a][b][static_cast<std::size_t>(n++)] = m;
      }
    }
  }
  return t;
}();

// Parity of a permutation of 0..3 (true = even).
constexpr bool is_even_permutation(std::array<int, 4> p) {
  int inversions = 0;
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j)
      inversions += p[static_cast<std::size_t>(i)] > p[static_cast<std::size_t>(j)];
  }
  return inversions % 2 == 0;
}

class Tds3 {
 public:
  struct Cell {
    std::array<VertexId, 4> v;
    std::array<std::uint32_t, 4> n;  // neighbour cell << 2 | mirror facet index
  };

  // A facet seen from one side: the cell and the index of the vertex opposite the facet.
  struct Facet {
    CellId cell;
    int index;
  };

  Tds3();

  // ---- vertices -----------------------------------------------------------------------------
  // A new vertex with no incident cell yet; the infinite vertex exists from the start.
  VertexId add_vertex();
  // Removes the last vertex added, which must be in no cell (an insertion given up).
  void remove_last_vertex();
  std::size_t vertex_count() const { return vertex_cell_.size(); }  // including the infinite one
  // A live cell incident to v, or kNoCell if v is in no cell (not yet inserted, redundant).
  CellId incident_cell(VertexId v) const { return vertex_cell_[v.value]; }

  // ---- cells --------------------------------------------------------------------------------
  std::size_t cell_slots() const { return cells_.size(); }  // live and dead
  std::size_t cell_capacity() const { return cells_.capacity(); }  // slots before a reallocation
  std::size_t live_cell_count() const { return live_cells_; }
  bool is_live(CellId c) const { return c.value < cells_.size() && live_[c.value]; }
  const Cell& cell(CellId c) const { return cells_[c.value]; }
  // A hint to the cache: cell c's record and mark will be read soon.
  void prefetch(CellId c) const {
    __builtin_prefetch(&cells_[c.value]);
    __builtin_prefetch(&live_[c.value]);
  }
  VertexId vertex(CellId c, int i) const { return cells_[c.value].v[static_cast<std::size_t>(i)]; }
  CellId neighbour(CellId c, int i) const {
    return CellId{cells_[c.value].n[static_cast<std::size_t>(i)] >> 2};
  }
  int mirror_index(CellId c, int i) const {
    return static_cast<int>(cells_[c.value].n[static_cast<std::size_t>(i)] & 3u);
  }
  // The local index of v in c, or -1.
  int index_of(CellId c, VertexId v) const {
    const Cell& cl = cells_[c.value];
    for (int i = 0; i < 4; ++i) {
      if (cl.v[static_cast<std::size_t>(i)] == v) return i;
    }
    return -1;
  }
  bool has_vertex(CellId c, VertexId v) const { return index_of(c, v) >= 0; }
  bool is_infinite(CellId c) const { return has_vertex(c, kInfiniteVertex); }

  // Builds a cell and links nothing (for the first cells of a triangulation; the local
  // operations below keep everything linked). Not reported to the observer: the caller
  // reports the cells it built (cells_born) once they are linked.
  CellId create_cell(std::array<VertexId, 4> v);
  // Makes c's facet i and d's facet j neighbours of each other.
  void link(CellId c, int i, CellId d, int j);

  // ---- local operations ---------------------------------------------------------------------
  // Each replaces a set of cells by new ones covering the same region, with the same
  // boundary, and returns the new cells. The old cells die (recycled, or kept as history).
  // Preconditions are combinatorial and checked (a violated one throws std::logic_error,
  // leaving the structure unchanged).

  // 1-4: p (a vertex in no cell) splits c into four cells; new cell k has p at position k.
  std::array<CellId, 4> flip14(CellId c, VertexId p);
  // 2-3: c and its neighbour across facet i become three cells around the edge joining their
  // apexes. Precondition: that edge does not exist yet.
  std::array<CellId, 3> flip23(CellId c, int i);
  // 3-2: the three cells around the edge (v_i, v_j) of c become two. Precondition: the edge has
  // exactly three cells and the triangle of its link is not a facet already.
  std::array<CellId, 2> flip32(CellId c, int i, int j);
  // 4-1: the degree-4 vertex v_i of c disappears with its four cells; one cell remains.
  // Precondition: v_i has exactly four incident cells.
  CellId flip41(CellId c, int i);
  // 2-6: p splits facet i of c (and so c and its neighbour) into six cells.
  std::vector<CellId> split_facet(CellId c, int i, VertexId p);
  // n-2n: p splits the edge (v_i, v_j) of c; every cell around the edge becomes two.
  std::vector<CellId> split_edge(CellId c, int i, int j, VertexId p);

  // The generic operation the ones above are made of: `old_cells` (connected, distinct) are
  // replaced by `new_cells` (vertex quadruples, positively ordered); every facet of a new cell
  // must be either a facet of another new cell or a boundary facet of the old region. Returns
  // the new cells in the given order.
  std::vector<CellId> replace(std::span<const CellId> old_cells,
                              std::span<const std::array<VertexId, 4>> new_cells);

  // The cavity operation of Bowyer-Watson insertion: the cells of `region` (connected, its
  // boundary a triangulated 2-sphere, as the conflict region of a regular triangulation is)
  // are replaced by the cone from p over the region's boundary facets. Each new cell is a
  // region cell with its apex across a boundary facet replaced by p, so orientations carry
  // over. Unchecked (the fast path of insertion; the tests check its results exhaustively);
  // `created` receives the new cells.
  // `boundary` lists the region's boundary facets (region cell, index of the facet), as the
  // caller found them while growing the region.
  void cone(std::span<const CellId> region, std::span<const Facet> boundary, VertexId p,
            std::vector<CellId>& created);

  // Raising the dimension of a suspended lower-dimensional triangulation (see
  // regular_triangulation.hpp): `top` is renamed `p` everywhere; then every cell that holds
  // both `bottom` and the infinite vertex is removed, the two cells across its facets opposite
  // `bottom` and opposite the infinite vertex are glued together, and `bottom` is renamed the
  // infinite vertex in the cells that remain. p must be in no cell. Removed cells get no
  // history.
  void raise_dimension(VertexId top, VertexId bottom, VertexId p);

  // ---- queries ------------------------------------------------------------------------------
  // All live cells that have v as a vertex (empty if none).
  std::vector<CellId> incident_cells(VertexId v) const;
  // The same into `out` (cleared first), reusing its storage: for callers that visit stars in
  // a loop (the surface mesher walks one per inserted sample).
  void incident_cells(VertexId v, std::vector<CellId>& out) const;
  // The cells around the edge (v_i, v_j) of c, in rotation order, starting with c.
  std::vector<CellId> edge_star(CellId c, int i, int j) const;
  // The vertices adjacent to v (the link's vertices), sorted.
  std::vector<VertexId> adjacent_vertices(VertexId v) const;

  // ---- history ------------------------------------------------------------------------------
  // With history kept, dead cells are never recycled and each records the cells that replaced
  // it (children), which the flip-history DAG locator descends. Switch before the first local
  // operation; switching off again drops the history and recycles from then on.
  void keep_history(bool on);
  bool keeps_history() const { return keep_history_; }
  // The cells that replaced dead cell c (empty for a live cell).
  std::span<const CellId> children(CellId c) const;

  // ---- observer -----------------------------------------------------------------------------
  // The client told of every cell that dies and is born (cell_observer.hpp), or none. Copies
  // and moves of the structure have none, and a move detaches it from the source too.
  void set_observer(CellObserver* o) { observer_.p = o; }
  CellObserver* observer() const { return observer_.p; }

  // ---- traversal marks ----------------------------------------------------------------------
  // Two bits per cell for the geometric layer's own traversals (the regular triangulation's
  // conflict search marks the cells it took and the ones it tested and left, and cone() reads
  // the first), kept in the live byte: no array indexed by cell id, and the byte is read
  // anyway. Clients keep their per-cell data through the observer instead. The caller clears
  // what it set; cone() accepts region cells marked kTraversalIn (its own mark) and kills
  // them, which clears them. is_valid() requires every mark clear.
  static constexpr unsigned char kTraversalIn = 2, kTraversalOut = 4;
  unsigned char traversal_mark(CellId c) const {
    return static_cast<unsigned char>(live_[c.value] & (kTraversalIn | kTraversalOut));
  }
  void set_traversal_mark(CellId c, unsigned char m) {
    live_[c.value] = static_cast<unsigned char>(
        (live_[c.value] & ~(kTraversalIn | kTraversalOut)) | m);
  }

  // ---- checking -----------------------------------------------------------------------------
  // The combinatorial validity above; on failure `why` (if given) says what and where.
  bool is_valid(std::string* why = nullptr) const;
  // Numbers of live vertices (with a cell), edges, triangles and cells (including infinite).
  std::array<std::size_t, 4> face_counts() const;

  // Reserves room for n cells (no reallocation while the count stays below).
  void reserve_cells(std::size_t n) {
    cells_.reserve(n);
    live_.reserve(n);
  }
  // Returns unused capacity to the allocator.
  void shrink_to_fit();
  // Renumbers the cells: order[k] becomes cell k (every live cell listed once), the dead
  // slots go (the capacity stays). For the memory order of a structure built in an order that
  // scattered its cells; not while history is kept (its references would dangle).
  void renumber_cells(std::span<const CellId> order);

  // Bytes held by the structure (capacity, not size), and of that the history.
  std::size_t bytes() const;
  std::size_t history_bytes() const;

 private:
  // A recycled slot when there is one (inline: cone() takes one per new cell), else a new one.
  CellId allocate_cell() {
    if (free_.empty()) return allocate_new_cell();
    const CellId c = free_.back();
    free_.pop_back();
    live_[c.value] = 1;
    ++live_cells_;
    return c;
  }
  CellId allocate_new_cell();
  void kill_cell(CellId c);
  // live_[c]: bit 0 live, bits 1-2 the traversal marks (bit 1 is also cone()'s region mark).
  static constexpr unsigned char kInRegion = kTraversalIn;
  void set_neighbour(CellId c, int i, CellId d, int j) {
    cells_[c.value].n[static_cast<std::size_t>(i)] = (d.value << 2) | static_cast<std::uint32_t>(j);
  }

  base::PodVector<Cell> cells_;          // grows by realloc: no copy peak (pod_vector.hpp)
  base::PodVector<unsigned char> live_;  // bit 0: live; bits 1-2: traversal marks
  std::vector<CellId> free_;
  std::vector<CellId> vertex_cell_;
  std::size_t live_cells_ = 0;

  bool keep_history_ = false;
  // children of dead cell c: history_count_[c] entries of history_children_ from
  // history_first_[c]; the two per-slot arrays exist only while history is kept.
  std::vector<std::uint32_t> history_first_;  // per cell slot: first child index, or ~0u
  std::vector<std::uint32_t> history_count_;  // per cell slot: number of children
  std::vector<CellId> history_children_;

  // The observer pointer, carried by neither copies nor moves: the observer follows the cells
  // of the structure it was attached to, and a moved-from structure no longer has them.
  struct ObserverSlot {
    CellObserver* p = nullptr;
    ObserverSlot() = default;
    ObserverSlot(const ObserverSlot&) noexcept {}
    ObserverSlot(ObserverSlot&& o) noexcept { o.p = nullptr; }
    ObserverSlot& operator=(const ObserverSlot&) noexcept {
      p = nullptr;
      return *this;
    }
    ObserverSlot& operator=(ObserverSlot&& o) noexcept {
      p = o.p = nullptr;
      return *this;
    }
    ~ObserverSlot() = default;
  };
  ObserverSlot observer_;
};

}  // namespace skinmesh::delaunay
