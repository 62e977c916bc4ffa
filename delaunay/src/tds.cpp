// SPDX-License-Identifier: MIT
// The triangulation data structure; conventions and validity in tds.hpp.
#include "skinmesh/delaunay/tds.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace skinmesh::delaunay {
namespace {

static_assert(is_even_permutation({kFacetVertex[0][0], kFacetVertex[0][1], kFacetVertex[0][2], 0}));
static_assert(is_even_permutation({kFacetVertex[1][0], kFacetVertex[1][1], kFacetVertex[1][2], 1}));
static_assert(is_even_permutation({kFacetVertex[2][0], kFacetVertex[2][1], kFacetVertex[2][2], 2}));
static_assert(is_even_permutation({kFacetVertex[3][0], kFacetVertex[3][1], kFacetVertex[3][2], 3}));

constexpr std::size_t at(int i) { return static_cast<std::size_t>(i); }

// An oriented triangle reduced to a key: the vertex set in increasing order and one bit for
// which of its two cyclic orders the triangle had. Two cells sharing a facet must see it with
// opposite bits.
struct FacetKey {
  std::array<std::uint32_t, 3> v;
  bool odd;
};

FacetKey facet_key(const Tds3::Cell& c, int i) {
  const auto& f = kFacetVertex[at(i)];
  std::array<std::uint32_t, 3> t = {c.v[at(f[0])].value, c.v[at(f[1])].value, c.v[at(f[2])].value};
  // Rotate the smallest to the front (a rotation keeps the orientation)...
  while (t[0] > t[1] || t[0] > t[2]) std::rotate(t.begin(), t.begin() + 1, t.end());
  // ...then the order of the other two is the orientation.
  const bool odd = t[1] > t[2];
  if (odd) std::swap(t[1], t[2]);
  return {t, odd};
}

struct FacetSlot {
  FacetKey key;
  std::uint32_t owner;  // new cell index, or the index into the boundary list
  int index;
};

[[noreturn]] void fail(const std::string& what) { throw std::logic_error("Tds3: " + what); }

}  // namespace

Tds3::Tds3() { vertex_cell_.push_back(kNoCell); }  // the infinite vertex

VertexId Tds3::add_vertex() {
  vertex_cell_.push_back(kNoCell);
  return VertexId{static_cast<std::uint32_t>(vertex_cell_.size() - 1)};
}

void Tds3::remove_last_vertex() {
  if (vertex_cell_.size() <= 1 || vertex_cell_.back() != kNoCell)
    fail("remove_last_vertex: the last vertex is in a cell");
  vertex_cell_.pop_back();
}

CellId Tds3::allocate_new_cell() {
  const CellId c{static_cast<std::uint32_t>(cells_.size())};
  if (c.value >= (1u << 30)) fail("more than 2^30 cells");
  cells_.emplace_back();
  live_.push_back(0);
  if (keep_history_) {
    history_first_.push_back(0);
    history_count_.push_back(0);
  }
  live_[c.value] = 1;
  ++live_cells_;
  return c;
}

void Tds3::kill_cell(CellId c) {
  live_[c.value] = 0;
  --live_cells_;
  if (!keep_history_) free_.push_back(c);
}

CellId Tds3::create_cell(std::array<VertexId, 4> v) {
  for (int i = 0; i < 4; ++i) {
    if (v[at(i)].value >= vertex_cell_.size()) fail("create_cell: unknown vertex");
    for (int j = 0; j < i; ++j) {
      if (v[at(i)] == v[at(j)]) fail("create_cell: repeated vertex");
    }
  }
  const CellId c = allocate_cell();
  cells_[c.value].v = v;
  cells_[c.value].n = {~0u, ~0u, ~0u, ~0u};
  for (const VertexId x : v) vertex_cell_[x.value] = c;
  return c;
}

void Tds3::link(CellId c, int i, CellId d, int j) {
  set_neighbour(c, i, d, j);
  set_neighbour(d, j, c, i);
}

std::vector<CellId> Tds3::replace(std::span<const CellId> old_cells,
                                  std::span<const std::array<VertexId, 4>> new_cells) {
  // Everything is checked before anything changes, so a failed precondition leaves the
  // structure as it was.
  // The old cells carry the region mark while this runs (cleared on every exit): membership in
  // O(1), where a search of the list made an undo of a large star quadratic.
  for (const CellId c : old_cells)
    if (!is_live(c)) fail("replace: a dead or unknown cell");
  struct Unmark {
    Tds3& t;
    std::span<const CellId> cells;
    ~Unmark() {
      for (const CellId c : cells) t.live_[c.value] &= static_cast<unsigned char>(~kInRegion);
    }
  };
  for (std::size_t marked = 0; marked < old_cells.size(); ++marked) {
    const CellId c = old_cells[marked];
    if (live_[c.value] & kInRegion) {
      const Unmark undo_marks{*this, old_cells.first(marked)};
      fail("replace: a cell listed twice");
    }
    live_[c.value] |= kInRegion;
  }
  const Unmark unmark_all{*this, old_cells};
  auto is_old = [&](CellId c) { return (live_[c.value] & kInRegion) != 0; };
  // The boundary of the old region: facets whose other side is outside it.
  // Scratch vectors kept per thread: replace() runs once per flip, and allocation dominated it.
  thread_local std::vector<FacetSlot> boundary;
  thread_local std::vector<std::pair<CellId, int>> outside;  // the cell, facet across each
  boundary.clear();
  outside.clear();
  for (const CellId c : old_cells) {
    for (int i = 0; i < 4; ++i) {
      const CellId d = neighbour(c, i);
      if (is_old(d)) continue;
      boundary.push_back(
          {facet_key(cells_[c.value], i), static_cast<std::uint32_t>(outside.size()), i});
      outside.emplace_back(d, mirror_index(c, i));
    }
  }
  thread_local std::vector<FacetSlot> slots;
  slots.clear();
  slots.reserve(4 * new_cells.size());
  for (std::size_t a = 0; a < new_cells.size(); ++a) {
    const Cell probe{new_cells[a], {}};
    for (int i = 0; i < 4; ++i) {
      if (probe.v[at(i)].value >= vertex_cell_.size()) fail("replace: unknown vertex");
      for (int j = 0; j < i; ++j) {
        if (probe.v[at(i)] == probe.v[at(j)]) fail("replace: repeated vertex in a new cell");
      }
      slots.push_back({facet_key(probe, i), static_cast<std::uint32_t>(a), i});
    }
  }

  // Pair the new facets: twice among the new cells (opposite orientations), or once with a
  // boundary facet (same orientation as the old cell had there, so opposite to the outside).
  // The facets meet in a small hash table by vertex set: two sorts of the facet lists were a
  // third of each call, and each undo of the volume mesher's pumping and clean-up (a star of
  // 20 to 60 cells) is one call.
  constexpr std::uint32_t kNone = ~std::uint32_t{0};
  struct Meeting {
    std::array<std::uint32_t, 3> v;
    std::uint32_t stamp;     // the call that wrote it (an entry of an older call is empty)
    std::uint32_t boundary;  // index into `boundary`, or kNone
    std::uint32_t first;     // indices into `slots`, or kNone
    std::uint32_t second;
  };
  thread_local std::vector<Meeting> table;
  thread_local std::uint32_t stamp = 0;
  const std::size_t wanted = 2 * (boundary.size() + slots.size()) + 2;
  std::size_t size = 16;
  while (size < wanted) size *= 2;
  if (table.size() < size) table.assign(size, Meeting{{}, 0, kNone, kNone, kNone});
  if (++stamp == 0) {  // wrapped: every entry written before is empty again
    for (Meeting& m : table) m.stamp = 0;
    stamp = 1;
  }
  const std::size_t mask = size - 1;
  auto meet = [&](const std::array<std::uint32_t, 3>& v) -> Meeting& {
    std::uint64_t h = v[0] * 0x9E3779B97F4A7C15ull;
    h ^= v[1] * 0xC2B2AE3D27D4EB4Full;
    h ^= v[2] * 0x165667B19E3779F9ull;
    std::size_t k = static_cast<std::size_t>(h >> 32) & mask;
    while (table[k].stamp == stamp && table[k].v != v) k = (k + 1) & mask;
    Meeting& m = table[k];
    if (m.stamp != stamp) m = {v, stamp, kNone, kNone, kNone};
    return m;
  };
  bool boundary_repeated = false;
  for (std::size_t k = 0; k < boundary.size(); ++k) {
    Meeting& m = meet(boundary[k].key.v);
    if (m.boundary != kNone) boundary_repeated = true;
    m.boundary = static_cast<std::uint32_t>(k);
  }
  thread_local std::vector<const Meeting*> met;  // each slot's entry
  met.clear();
  for (std::size_t t = 0; t < slots.size(); ++t) {
    Meeting& m = meet(slots[t].key.v);
    if (m.first == kNone) {
      m.first = static_cast<std::uint32_t>(t);
    } else if (m.second == kNone) {
      m.second = static_cast<std::uint32_t>(t);
    } else {
      fail("replace: a facet shared by more than two new cells");
    }
    met.push_back(&m);
  }
  struct Link {
    std::uint32_t a;
    int i;
    bool internal;
    std::uint32_t b;  // new cell, or boundary entry
    int j;
  };
  thread_local std::vector<Link> links;
  links.clear();
  std::size_t boundary_used = 0;
  for (std::size_t t = 0; t < slots.size(); ++t) {
    const Meeting& m = *met[t];
    if (m.first != t) continue;  // each facet once, at its first slot
    const FacetSlot& x = slots[t];
    if (m.second != kNone) {
      const FacetSlot& y = slots[m.second];
      if (x.key.odd == y.key.odd) fail("replace: new cells inconsistently oriented");
      links.push_back({x.owner, x.index, true, y.owner, y.index});
    } else {
      if (m.boundary == kNone) fail("replace: a new facet is neither shared nor on the boundary");
      if (boundary[m.boundary].key.odd != x.key.odd)
        fail("replace: a new cell is inverted against the boundary");
      ++boundary_used;
      links.push_back({x.owner, x.index, false, boundary[m.boundary].owner, 0});
    }
  }
  // A boundary facet met by no new cell, or by two (paired with each other), is left over.
  if (boundary_repeated || boundary_used != boundary.size()) {
    fail("replace: the new cells do not cover the boundary of the old ones");
  }

  // Commit.
  if (observer_.p) observer_.p->cells_dying(*this, old_cells);
  thread_local std::vector<VertexId> old_vertices;
  old_vertices.clear();
  for (const CellId c : old_cells) {
    for (const VertexId v : cells_[c.value].v) old_vertices.push_back(v);
    kill_cell(c);
  }
  std::vector<CellId> ids(new_cells.size());
  for (std::size_t a = 0; a < new_cells.size(); ++a) {
    ids[a] = allocate_cell();
    cells_[ids[a].value].v = new_cells[a];
  }
  for (const Link& l : links) {
    if (l.internal) {
      link(ids[l.a], l.i, ids[l.b], l.j);
    } else {
      const auto [d, j] = outside[l.b];
      link(ids[l.a], l.i, d, j);
    }
  }
  for (const VertexId v : old_vertices) vertex_cell_[v.value] = kNoCell;
  for (std::size_t a = 0; a < new_cells.size(); ++a) {
    for (const VertexId v : new_cells[a]) vertex_cell_[v.value] = ids[a];
  }
  if (keep_history_) {
    const auto first = static_cast<std::uint32_t>(history_children_.size());
    history_children_.insert(history_children_.end(), ids.begin(), ids.end());
    for (const CellId c : old_cells) {
      history_first_[c.value] = first;
      history_count_[c.value] = static_cast<std::uint32_t>(ids.size());
    }
  }
  if (observer_.p) observer_.p->cells_born(*this, ids);
  return ids;
}

void Tds3::cone(std::span<const CellId> region, std::span<const Facet> facets, VertexId p,
                std::vector<CellId>& created) {
  created.clear();
  if (observer_.p) observer_.p->cells_dying(*this, region);
  for (const CellId c : region) live_[c.value] |= kInRegion;
  // A new cell per boundary facet, linked to the cell outside. The region cell's reference
  // across that facet then names the new cell instead: the rotations below find it there. The
  // new cells take free slots before the region dies, so the region stays readable.
  for (const Facet& f : facets) {
    const CellId c = allocate_cell();
    Cell& nc = cells_[c.value];
    Cell& rc = cells_[f.cell.value];
    const auto i = at(f.index);
    nc.v = rc.v;
    nc.v[i] = p;
    nc.n = {~0u, ~0u, ~0u, ~0u};
    const std::uint32_t outside = rc.n[i];
    nc.n[i] = outside;
    cells_[outside >> 2].n[outside & 3u] = (c.value << 2) | static_cast<std::uint32_t>(f.index);
    rc.n[i] = c.value << 2;
    created.push_back(c);
  }
  // The new cells' facets through p. Facet j of the cell made on facet i of region cell r
  // holds p and the edge ab of r's two other vertices; across it is the cell made on the next
  // boundary facet around ab, found by turning around ab through the region, starting in r
  // with y = v_j. In a cell with vertices a, b, x and y, leave through the facet opposite y
  // (it holds a, b and x). The cell across is either a region cell (go on there, with x as the
  // new y) or the new cell made on that facet, whose facet through p, a and b is opposite x.
  // Most turns take one or two steps: no hash table over the boundary edges (docs/performance.md,
  // "Triangulation").
  for (std::size_t k = 0; k < facets.size(); ++k) {
    const CellId c = created[k];
    const int i = facets[k].index;
    for (int j = 0; j < 4; ++j) {
      if (j == i || cells_[c.value].n[at(j)] != ~0u) continue;
      // In r the facet opposite y = v_j is left first, and x = v_i.
      CellId cur = facets[k].cell;
      int iy = j, ix = i;
      for (;;) {
        const std::uint32_t across = cells_[cur.value].n[at(iy)];
        const CellId next{across >> 2};
        if ((live_[next.value] & kInRegion) == 0) {
          link(c, j, next, ix);
          break;
        }
        // In the region cell across, entered through its facet m (holding a, b and x), the
        // vertex at m is the new x and the old x the new y (an interior facet's mirror is
        // intact; only boundary references were redirected to the new cells).
        const int m = static_cast<int>(across & 3u);
        const VertexId x = cells_[cur.value].v[at(ix)];
        // x is at exactly one index of the cell across (not m): found without branches, since
        // a search loop's exits are unpredictable and cost more than the cell's load.
        const auto& w = cells_[next.value].v;
        iy = static_cast<int>(w[1] == x) + 2 * static_cast<int>(w[2] == x) +
             3 * static_cast<int>(w[3] == x);
        ix = m;
        cur = next;
      }
    }
  }
  for (const CellId c : region) {
    for (const VertexId v : cells_[c.value].v) vertex_cell_[v.value] = kNoCell;
    kill_cell(c);
  }
  for (const CellId c : created) {
    for (const VertexId v : cells_[c.value].v) vertex_cell_[v.value] = c;
  }
  if (keep_history_) {
    const auto first = static_cast<std::uint32_t>(history_children_.size());
    history_children_.insert(history_children_.end(), created.begin(), created.end());
    for (const CellId c : region) {
      history_first_[c.value] = first;
      history_count_[c.value] = static_cast<std::uint32_t>(created.size());
    }
  }
  if (observer_.p) observer_.p->cells_born(*this, created);
}

void Tds3::raise_dimension(VertexId top, VertexId bottom, VertexId p) {
  if (p.value >= vertex_cell_.size() || vertex_cell_[p.value] != kNoCell) {
    fail("raise_dimension: the new vertex must exist and be in no cell");
  }
  struct Glue {
    CellId a;
    int i;
    CellId c;
    int j;
  };
  std::vector<Glue> glue;
  std::vector<CellId> doomed;
  for (std::uint32_t k = 0; k < cells_.size(); ++k) {
    const CellId c{k};
    if (!live_[k]) continue;
    const int it = index_of(c, top);
    if (it >= 0) cells_[k].v[at(it)] = p;
    const int ib = index_of(c, bottom), ii = index_of(c, kInfiniteVertex);
    if (ib >= 0 && ii >= 0) {
      doomed.push_back(c);
      glue.push_back(
          {neighbour(c, ib), mirror_index(c, ib), neighbour(c, ii), mirror_index(c, ii)});
    }
  }
  for (const CellId c : doomed) kill_cell(c);
  for (const Glue& g : glue) link(g.a, g.i, g.c, g.j);
  vertex_cell_[top.value] = kNoCell;
  vertex_cell_[bottom.value] = kNoCell;
  for (std::uint32_t k = 0; k < cells_.size(); ++k) {
    if (!live_[k]) continue;
    const int ib = index_of(CellId{k}, bottom);
    if (ib >= 0) cells_[k].v[at(ib)] = kInfiniteVertex;
    for (const VertexId v : cells_[k].v) vertex_cell_[v.value] = CellId{k};
  }
  if (observer_.p) observer_.p->cells_renamed(*this);
}

std::array<CellId, 4> Tds3::flip14(CellId c, VertexId p) {
  if (p.value >= vertex_cell_.size() || vertex_cell_[p.value] != kNoCell) {
    fail("flip14: the new vertex must exist and be in no cell");
  }
  std::array<std::array<VertexId, 4>, 4> nc;
  for (int k = 0; k < 4; ++k) {
    nc[at(k)] = cells_[c.value].v;
    nc[at(k)][at(k)] = p;
  }
  const CellId old[1] = {c};
  const auto ids = replace(old, nc);
  return {ids[0], ids[1], ids[2], ids[3]};
}

// Cells (x, y, z, p) and (y, x, z, q) -- (x, y, z) facet i of c in table order, p its apex,
// q the apex across -- become (x, y, q, p), (y, z, q, p), (z, x, q, p): the cyclic rotations
// of the facet keep the orientation, and each new cell has the edge q p.
std::array<CellId, 3> Tds3::flip23(CellId c, int i) {
  const CellId d = neighbour(c, i);
  const Cell& cc = cells_[c.value];
  const VertexId p = cc.v[at(i)];
  const VertexId q = vertex(d, mirror_index(c, i));
  const auto& f = kFacetVertex[at(i)];
  const VertexId x = cc.v[at(f[0])], y = cc.v[at(f[1])], z = cc.v[at(f[2])];
  const std::array<std::array<VertexId, 4>, 3> nc = {{{x, y, q, p}, {y, z, q, p}, {z, x, q, p}}};
  const CellId old[2] = {c, d};
  const auto ids = replace(old, nc);
  return {ids[0], ids[1], ids[2]};
}

// The inverse: with c = (a, b, s, t) up to an even permutation, s t the edge and a, b, g its
// link in rotation order, the cells (a, b, s, t), (b, g, s, t), (g, a, s, t) become
// (a, b, g, t) and (b, a, g, s).
std::array<CellId, 2> Tds3::flip32(CellId c, int i, int j) {
  const std::vector<CellId> star = edge_star(c, i, j);
  if (star.size() != 3) fail("flip32: the edge does not have exactly three cells");
  int k = -1, l = -1;
  for (int m = 0; m < 4; ++m) {
    if (m == i || m == j) continue;
    (k < 0 ? k : l) = m;
  }
  if (!is_even_permutation({k, l, i, j})) std::swap(k, l);
  const Cell& cc = cells_[c.value];
  const VertexId a = cc.v[at(k)], b = cc.v[at(l)], s = cc.v[at(i)], t = cc.v[at(j)];
  const CellId across_a = neighbour(c, k);  // (b, g, s, t)
  VertexId g = kInfiniteVertex;
  for (const VertexId v : cells_[across_a.value].v) {
    if (v != b && v != s && v != t) g = v;
  }
  const std::array<std::array<VertexId, 4>, 2> nc = {{{a, b, g, t}, {b, a, g, s}}};
  const auto ids = replace(star, nc);
  return {ids[0], ids[1]};
}

CellId Tds3::flip41(CellId c, int i) {
  const VertexId p = vertex(c, i);
  const std::vector<CellId> star = incident_cells(p);
  if (star.size() != 4) fail("flip41: the vertex does not have exactly four cells");
  const int k = (i + 1) % 4;
  const CellId across = neighbour(c, k);  // contains p and the fourth link vertex as its apex
  std::array<VertexId, 4> nc = cells_[c.value].v;
  nc[at(i)] = vertex(across, mirror_index(c, k));
  const std::array<std::array<VertexId, 4>, 1> cells = {nc};
  return replace(star, cells)[0];
}

std::vector<CellId> Tds3::split_facet(CellId c, int i, VertexId p) {
  if (p.value >= vertex_cell_.size() || vertex_cell_[p.value] != kNoCell) {
    fail("split_facet: the new vertex must exist and be in no cell");
  }
  const CellId d = neighbour(c, i);
  const int j = mirror_index(c, i);
  std::vector<std::array<VertexId, 4>> nc;
  for (const auto& [cell, facet] : {std::pair{c, i}, std::pair{d, j}}) {
    for (const int k : kFacetVertex[at(facet)]) {
      std::array<VertexId, 4> v = cells_[cell.value].v;
      v[at(k)] = p;
      nc.push_back(v);
    }
  }
  const CellId old[2] = {c, d};
  return replace(old, nc);
}

std::vector<CellId> Tds3::split_edge(CellId c, int i, int j, VertexId p) {
  if (p.value >= vertex_cell_.size() || vertex_cell_[p.value] != kNoCell) {
    fail("split_edge: the new vertex must exist and be in no cell");
  }
  const VertexId s = vertex(c, i), t = vertex(c, j);
  const std::vector<CellId> star = edge_star(c, i, j);
  std::vector<std::array<VertexId, 4>> nc;
  for (const CellId e : star) {
    for (const VertexId end : {s, t}) {
      std::array<VertexId, 4> v = cells_[e.value].v;
      v[at(index_of(e, end))] = p;
      nc.push_back(v);
    }
  }
  return replace(star, nc);
}

std::vector<CellId> Tds3::incident_cells(VertexId v) const {
  std::vector<CellId> out;
  incident_cells(v, out);
  return out;
}

// A breadth-first walk over the facets that contain v. The cells seen are kept in a small
// open-addressing set (on the stack up to 128 cells, then on the heap): a linear search of
// `out` made this quadratic in the star size, and stars of surface samples have 20 to 60 cells.
void Tds3::incident_cells(VertexId v, std::vector<CellId>& out) const {
  out.clear();
  const CellId start = incident_cell(v);
  if (start == kNoCell) return;
  constexpr std::uint32_t kEmpty = ~std::uint32_t{0};
  std::uint32_t local[256];
  std::vector<std::uint32_t> heap;
  std::uint32_t* table = local;
  std::size_t mask = 255;
  std::fill(local, local + 256, kEmpty);
  auto slot = [&](std::uint32_t id) {
    std::size_t h = (id * std::size_t{0x9E3779B1u}) & mask;
    while (table[h] != kEmpty && table[h] != id) h = (h + 1) & mask;
    return h;
  };
  // True when id was not in the set (and is now).
  auto add = [&](std::uint32_t id) {
    const std::size_t h = slot(id);
    if (table[h] == id) return false;
    table[h] = id;
    if (2 * out.size() + 2 > mask) {  // keep the load under one half
      std::vector<std::uint32_t> grown((mask + 1) * 2, kEmpty);
      heap.swap(grown);
      std::uint32_t* old = table;
      const std::size_t old_size = mask + 1;
      table = heap.data();
      mask = heap.size() - 1;
      for (std::size_t k = 0; k < old_size; ++k) {
        if (old[k] != kEmpty) table[slot(old[k])] = old[k];
      }
    }
    return true;
  };
  add(start.value);
  out.push_back(start);
  for (std::size_t n = 0; n < out.size(); ++n) {
    const CellId c = out[n];
    const int iv = index_of(c, v);
    for (int i = 0; i < 4; ++i) {
      if (i == iv) continue;  // the facet opposite v does not contain v
      const CellId d = neighbour(c, i);
      if (add(d.value)) out.push_back(d);
    }
  }
}

// The link of the edge s t is a cycle u_0, u_1, ...; the cells around it are (s, t, u_k, u_k+1).
// Leaving (s, t, u_k, u_k+1) through the facet opposite u_k leads to (s, t, u_k+1, u_k+2), where
// we leave opposite u_k+1, and so on around.
std::vector<CellId> Tds3::edge_star(CellId c, int i, int j) const {
  const VertexId s = vertex(c, i), t = vertex(c, j);
  int leave = 0;
  while (leave == i || leave == j) ++leave;
  std::vector<CellId> out;
  CellId cur = c;
  do {
    out.push_back(cur);
    if (out.size() > live_cells_) fail("edge_star: the rotation does not close");
    VertexId keep{};
    for (int m = 0; m < 4; ++m) {
      const VertexId v = vertex(cur, m);
      if (v != s && v != t && m != leave) keep = v;
    }
    cur = neighbour(cur, leave);
    leave = index_of(cur, keep);
    if (leave < 0) fail("edge_star: corrupted neighbours");
  } while (cur != c);
  return out;
}

std::vector<VertexId> Tds3::adjacent_vertices(VertexId v) const {
  std::vector<VertexId> out;
  for (const CellId c : incident_cells(v)) {
    for (const VertexId w : cells_[c.value].v) {
      if (w != v) out.push_back(w);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void Tds3::keep_history(bool on) {
  if (on == keep_history_) return;
  keep_history_ = on;
  if (on) {
    history_first_.assign(cells_.size(), 0);
    history_count_.assign(cells_.size(), 0);
    return;
  }
  history_first_ = {};
  history_count_ = {};
  history_children_ = {};
  for (std::uint32_t c = 0; c < cells_.size(); ++c) {
    if (!live_[c] && std::find(free_.begin(), free_.end(), CellId{c}) == free_.end()) {
      free_.push_back(CellId{c});
    }
  }
}

std::span<const CellId> Tds3::children(CellId c) const {
  if (!keep_history_ || c.value >= history_count_.size() || live_[c.value]) return {};
  return std::span<const CellId>(history_children_)
      .subspan(history_first_[c.value], history_count_[c.value]);
}

bool Tds3::is_valid(std::string* why) const {
  auto bad = [&](std::uint32_t c, const std::string& what) {
    if (why) *why = "cell " + std::to_string(c) + ": " + what;
    return false;
  };
  std::size_t live = 0;
  for (std::uint32_t c = 0; c < cells_.size(); ++c) {
    if (!live_[c]) continue;
    ++live;
    if (traversal_mark(CellId{c}) != 0) return bad(c, "a traversal mark is left set");
    const Cell& cl = cells_[c];
    for (int i = 0; i < 4; ++i) {
      if (cl.v[at(i)].value >= vertex_cell_.size()) return bad(c, "unknown vertex");
      if (vertex_cell_[cl.v[at(i)].value] == kNoCell) return bad(c, "vertex without incident cell");
      for (int j = 0; j < i; ++j) {
        if (cl.v[at(i)] == cl.v[at(j)]) return bad(c, "repeated vertex");
      }
    }
    for (int i = 0; i < 4; ++i) {
      const CellId d = neighbour(CellId{c}, i);
      const int j = mirror_index(CellId{c}, i);
      if (!is_live(d)) return bad(c, "neighbour " + std::to_string(i) + " is not a live cell");
      if (neighbour(d, j) != CellId{c} || mirror_index(d, j) != i) {
        return bad(c, "neighbour " + std::to_string(i) + " does not point back");
      }
      const FacetKey a = facet_key(cl, i), b = facet_key(cells_[d.value], j);
      if (a.v != b.v) return bad(c, "facet " + std::to_string(i) + " differs from its mirror");
      if (a.odd == b.odd)
        return bad(c, "facet " + std::to_string(i) + " has the same orientation on both sides");
    }
  }
  if (live != live_cells_) return bad(0, "live cell count is off");
  for (std::uint32_t v = 0; v < vertex_cell_.size(); ++v) {
    const CellId c = vertex_cell_[v];
    if (c == kNoCell) continue;
    if (!is_live(c) || !has_vertex(c, VertexId{v})) {
      if (why) *why = "vertex " + std::to_string(v) + ": its incident cell does not contain it";
      return false;
    }
  }
  return true;
}

std::array<std::size_t, 4> Tds3::face_counts() const {
  std::size_t vertices = 0;
  for (const CellId c : vertex_cell_) vertices += c != kNoCell;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(6 * live_cells_);
  for (std::uint32_t c = 0; c < cells_.size(); ++c) {
    if (!live_[c]) continue;
    for (int i = 0; i < 4; ++i) {
      for (int j = i + 1; j < 4; ++j) {
        auto a = cells_[c].v[at(i)].value, b = cells_[c].v[at(j)].value;
        edges.emplace_back(std::min(a, b), std::max(a, b));
      }
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return {vertices, edges.size(), 2 * live_cells_, live_cells_};
}

std::size_t Tds3::history_bytes() const {
  return history_first_.capacity() * sizeof(std::uint32_t) +
         history_count_.capacity() * sizeof(std::uint32_t) +
         history_children_.capacity() * sizeof(CellId);
}

void Tds3::shrink_to_fit() {
  // Copying the cells costs as much as a few percent of a construction: only when the slack
  // is worth it.
  if (cells_.capacity() > cells_.size() + cells_.size() / 16) {
    cells_.shrink_to_fit();
    live_.shrink_to_fit();
  }
  free_.shrink_to_fit();
  vertex_cell_.shrink_to_fit();
}

void Tds3::renumber_cells(std::span<const CellId> order) {
  if (keep_history_) fail("renumber_cells: the history would name the old cells");
  if (order.size() != live_cells_) fail("renumber_cells: the order must list every live cell");
  constexpr std::uint32_t kUnset = ~0u;
  std::vector<std::uint32_t> to(cells_.size(), kUnset);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const CellId c = order[k];
    if (c.value >= cells_.size() || !live_[c.value] || to[c.value] != kUnset)
      fail("renumber_cells: a dead, unknown or repeated cell in the order");
    to[c.value] = static_cast<std::uint32_t>(k);
  }
  base::PodVector<Cell> cells;
  // The old array's capacity is kept: the structure will grow again (the volume mesher's
  // refinement adds a third to the stream's cells), and a growth by realloc from an array
  // of exactly the live cells copies it into fresh pages, whose zeroing is slow on a VM.
  cells.reserve(std::max<std::size_t>(order.size(), cells_.capacity()));
  for (const CellId c : order) {
    Cell x = cells_[c.value];
    for (std::uint32_t& n : x.n) n = (to[n >> 2] << 2) | (n & 3u);
    cells.push_back(x);
  }
  cells_.swap(cells);
  live_.clear();
  for (std::size_t k = 0; k < order.size(); ++k) live_.push_back(1);
  free_.clear();
  for (CellId& c : vertex_cell_)
    if (c != kNoCell) c = CellId{to[c.value]};
}

std::size_t Tds3::bytes() const {
  return cells_.capacity() * sizeof(Cell) + live_.capacity() + free_.capacity() * sizeof(CellId) +
         vertex_cell_.capacity() * sizeof(CellId) + history_bytes();
}

}  // namespace skinmesh::delaunay
