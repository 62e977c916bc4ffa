// SPDX-License-Identifier: MIT
// Alpha filtration, dual complex, voids and Betti numbers; the method is in the header.
#include "skinmesh/delaunay/alpha_complex.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "skinmesh/base/union_find.hpp"
#include "skinmesh/kernel/constructions.hpp"
#include "skinmesh/kernel/predicates.hpp"

namespace skinmesh::delaunay {
namespace {

constexpr std::size_t at(int i) { return static_cast<std::size_t>(i); }
constexpr double kInf = std::numeric_limits<double>::infinity();

std::uint32_t narrow(std::size_t n) {
  if (n >= kOutside) throw std::length_error("alpha complex: more than 2^32 - 1 simplices");
  return static_cast<std::uint32_t>(n);
}

// The smallest orthosphere of the spheres X (1 to 4 of them).
kernel::Orthosphere smallest_orthosphere(std::span<const WeightedPoint> s,
                                         std::span<const std::uint32_t> x) {
  switch (x.size()) {
    case 1:
      return kernel::orthosphere(s[x[0]]);
    case 2:
      return kernel::orthosphere(s[x[0]], s[x[1]]);
    case 3:
      return kernel::orthosphere(s[x[0]], s[x[1]], s[x[2]]);
    default:
      return kernel::orthosphere(s[x[0]], s[x[1]], s[x[2]], s[x[3]]);
  }
}

// Exact: is the weight (squared radius) of X's smallest orthosphere at most 0, i.e. do the
// closed balls of X have a common point? For one sphere the orthosphere is (z, -w).
bool balls_meet(std::span<const WeightedPoint> s, std::span<const std::uint32_t> x) {
  switch (x.size()) {
    case 1:
      return s[x[0]].w >= 0;
    case 2:
      return kernel::orthosphere_weight_sign(s[x[0]], s[x[1]]) != Sign::kPositive;
    case 3:
      return kernel::orthosphere_weight_sign(s[x[0]], s[x[1]], s[x[2]]) != Sign::kPositive;
    default:
      return kernel::orthosphere_weight_sign(s[x[0]], s[x[1]], s[x[2]], s[x[3]]) != Sign::kPositive;
  }
}

// Exact: is sphere q strictly closer than orthogonal to X's smallest orthosphere, i.e. does q
// attach X (X of 1 to 3 spheres; a tie leaves X unattached)?
bool attaches(std::span<const WeightedPoint> s, std::span<const std::uint32_t> x, std::uint32_t q) {
  switch (x.size()) {
    case 1:
      return kernel::power_test(s[x[0]], s[q]) == Sign::kPositive;
    case 2:
      return kernel::orthosphere_power_sign(s[x[0]], s[x[1]], s[q]) == Sign::kNegative;
    default:
      return kernel::orthosphere_power_sign(s[x[0]], s[x[1]], s[x[2]], s[q]) == Sign::kNegative;
  }
}

// Sorts 2 to 4 ids in place (a sorting network: std::sort costs more than the rest of the
// work on a simplex).
template <std::size_t N>
void sort_small(std::array<std::uint32_t, N>& a) {
  auto cs = [&](std::size_t i, std::size_t j) {
    if (a[j] < a[i]) std::swap(a[i], a[j]);
  };
  if constexpr (N == 2) {
    cs(0, 1);
  } else if constexpr (N == 3) {
    cs(0, 1);
    cs(1, 2);
    cs(0, 1);
  } else {
    cs(0, 1);
    cs(2, 3);
    cs(0, 2);
    cs(1, 3);
    cs(1, 2);
  }
}

double tetrahedron_volume(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  return std::abs(dot(b - a, cross(c - a, d - a))) / 6.0;
}

}  // namespace

AlphaComplex::AlphaComplex(const RegularTriangulation& rt) : dimension_(rt.dimension()) {
  spheres_.reserve(rt.size());
  for (std::uint32_t i = 0; i < rt.size(); ++i) spheres_.push_back(rt.sphere(i));
  if (dimension_ == 3) {
    build_from_cells(rt);
  } else if (dimension_ >= 0) {
    build_from_simplices(rt.finite_simplices());
  }
}

AlphaComplex::AlphaComplex(std::span<const WeightedPoint> spheres, int dimension,
                           std::span<const std::vector<std::uint32_t>> top_simplices)
    : dimension_(dimension), spheres_(spheres.begin(), spheres.end()) {
  if (dimension < -1 || dimension > 3) throw std::invalid_argument("alpha complex: dimension");
  for (const auto& t : top_simplices) {
    if (t.size() != at(dimension + 1))
      throw std::invalid_argument("alpha complex: a top simplex of the wrong size");
    for (const std::uint32_t v : t) {
      if (v >= spheres_.size()) throw std::invalid_argument("alpha complex: a vertex out of range");
    }
  }
  if (dimension_ >= 0) build_from_simplices(top_simplices);
}

// Dimension 3, straight from the cells: tetrahedra (no link: their power cell is the power
// vertex), triangles (one per facet; the link is the apexes of the two cells), then edges and
// vertices together, vertex by vertex over the vertex's star: the edges ab with b > a are
// found in the star of a with their link vertices and triangles, and when a is done all its
// edges are (those with smaller partners were done at the partner).
//
// Memory locality decides the speed (each simplex costs a few predicates and a few reads):
// the input order of the spheres is arbitrary, and the cells of the triangulation sit in
// recycled slots. So the passes work on a copy: the vertices renumbered along a Hilbert curve
// (the spheres copied in that order), the cells, one cache line each, sorted by their
// smallest vertex. A star and the neighbours of a cell are then mostly close in memory. The
// simplices get their input indices back at the end.
void AlphaComplex::build_from_cells(const RegularTriangulation& rt) {
  const Tds3& tds = rt.tds();
  const std::size_t slots = tds.cell_slots();
  const std::size_t n = spheres_.size();

  struct alignas(64) LocalCell {
    std::array<std::uint32_t, 4> v;  // local vertex ids; kOutside for the infinite vertex
    std::array<std::uint32_t, 4> n;  // as Tds3: neighbour slot << 2 | mirror index
    std::array<std::uint32_t, 4> t;  // the triangle of each facet; kOutside if it holds infinity
    double birth;                    // of the tetrahedron; +infinity for an infinite cell
    std::uint32_t tet;               // index of the tetrahedron, kOutside for an infinite cell
    bool member;                     // the tetrahedron is in K_0
    bool live;
  };
  // Local vertex ids: the vertices in Hilbert-curve order.
  std::vector<std::uint32_t> global_of;
  std::vector<Point3> centres;
  for (std::uint32_t g = 0; g < n; ++g) {
    if (rt.state(g) != RegularTriangulation::State::kVertex) continue;
    global_of.push_back(g);
    centres.push_back(spheres_[g].p);
  }
  {
    const std::vector<std::uint32_t> order = insertion_order(centres, InsertionOrder::kHilbert, 0);
    std::vector<std::uint32_t> sorted_globals(order.size());
    for (std::size_t r = 0; r < order.size(); ++r) sorted_globals[r] = global_of[order[r]];
    global_of = std::move(sorted_globals);
  }
  base::LargeVector<std::uint32_t> local_of(n, kOutside);
  std::vector<WeightedPoint> ls(global_of.size());
  for (std::uint32_t r = 0; r < global_of.size(); ++r) {
    local_of[global_of[r]] = r;
    ls[r] = spheres_[global_of[r]];
  }
  // Local cell ids: the live cells sorted by their smallest local vertex (a counting sort).
  const std::size_t nv = global_of.size();
  base::LargeVector<std::uint32_t> new_of(slots, kOutside);
  std::size_t live = 0;
  {
    std::vector<std::uint32_t> bucket(nv + 1, 0);
    auto key = [&](const Tds3::Cell& tc) {
      std::uint32_t low = kOutside;
      for (const VertexId v : tc.v) {
        if (v != kInfiniteVertex) low = std::min(low, local_of[RegularTriangulation::index_of(v)]);
      }
      return low;
    };
    for (std::uint32_t k = 0; k < slots; ++k) {
      if (tds.is_live(CellId{k})) {
        new_of[k] = key(tds.cell(CellId{k}));
        ++bucket[new_of[k] + 1];
        ++live;
      }
    }
    for (std::size_t v = 0; v < nv; ++v) bucket[v + 1] += bucket[v];
    for (std::uint32_t k = 0; k < slots; ++k) {
      if (new_of[k] != kOutside) new_of[k] = bucket[new_of[k]]++;
    }
  }
  if (live >= (std::size_t{1} << 30))  // neighbour references pack a cell id with 2 bits
    throw std::length_error("alpha complex: more than 2^30 cells");
  base::LargeVector<LocalCell> cells(live);
  for (std::uint32_t k = 0; k < slots; ++k) {
    if (new_of[k] == kOutside) continue;
    const Tds3::Cell& tc = tds.cell(CellId{k});
    LocalCell& lc = cells[new_of[k]];
    lc.live = true;
    lc.tet = kOutside;
    lc.birth = kInf;
    lc.member = false;
    for (std::size_t i = 0; i < 4; ++i) {
      lc.n[i] = new_of[tc.n[i] >> 2] << 2 | (tc.n[i] & 3u);
      lc.t[i] = kOutside;
      lc.v[i] =
          tc.v[i] == kInfiniteVertex ? kOutside : local_of[RegularTriangulation::index_of(tc.v[i])];
    }
  }
  new_of = {};
  const std::span<const WeightedPoint> s = ls;
  auto finite = [](const LocalCell& lc) {
    return lc.live && lc.v[0] != kOutside && lc.v[1] != kOutside && lc.v[2] != kOutside &&
           lc.v[3] != kOutside;
  };

  // ---- tetrahedra (local vertex ids until the end)
  // The counts are known in advance (every vector is sized once: fresh memory is expensive):
  // T finite cells and H hull facets give F = (4T + H) / 2 triangles, and V - E + F - T = 1.
  const auto hull =
      static_cast<std::size_t>(std::count_if(cells.begin(), cells.end(), [](const LocalCell& lc) {
        return lc.v[0] == kOutside || lc.v[1] == kOutside || lc.v[2] == kOutside ||
               lc.v[3] == kOutside;
      }));
  const std::size_t n_tets = cells.size() - hull;
  const std::size_t n_triangles = (4 * n_tets + hull) / 2;
  const std::size_t n_edges = nv + n_triangles - n_tets - 1;
  tetrahedra_.reserve(n_tets);
  triangles_.reserve(n_triangles);
  cofaces_.reserve(n_triangles);
  edges_.reserve(n_edges);
  vertices_.reserve(nv);
  for (std::size_t d = 0; d < 4; ++d) {
    const std::size_t count = std::array{nv, n_edges, n_triangles, n_tets}[d];
    birth_[d].reserve(count);
    flags_[d].reserve(count);
  }
  for (std::uint32_t k = 0; k < cells.size(); ++k) {
    LocalCell& lc = cells[k];
    if (!finite(lc)) continue;
    const Decision d = decide(s, lc.v, {}, kInf, false);
    lc.tet = narrow(tetrahedra_.size());
    lc.birth = d.birth;
    lc.member = (d.flags & kMember) != 0;
    tetrahedra_.push_back(lc.v);
    birth_[3].push_back(d.birth);
    flags_[3].push_back(d.flags);
  }

  // ---- triangles
  for (std::uint32_t k = 0; k < cells.size(); ++k) {
    LocalCell& lc = cells[k];
    if (!lc.live) continue;
    const bool infinite = lc.tet == kOutside;
    for (std::size_t i = 0; i < 4; ++i) {
      if (lc.t[i] != kOutside) continue;
      if (infinite && lc.v[i] != kOutside) continue;  // the facet holds the infinite vertex
      LocalCell& nc = cells[lc.n[i] >> 2];
      const std::size_t m = lc.n[i] & 3u;
      const std::uint32_t t = narrow(triangles_.size());
      lc.t[i] = t;
      nc.t[m] = t;
      const auto& fv = kFacetVertex[i];
      const std::array<std::uint32_t, 3> x = {lc.v[at(fv[0])], lc.v[at(fv[1])], lc.v[at(fv[2])]};
      std::array<std::uint32_t, 2> apex{};
      std::size_t links = 0;
      if (lc.v[i] != kOutside) apex[links++] = lc.v[i];
      if (nc.v[m] != kOutside) apex[links++] = nc.v[m];
      const Decision d = decide(s, x, std::span(apex.data(), links), std::min(lc.birth, nc.birth),
                                lc.member || nc.member);
      std::array<std::uint32_t, 2> co = {lc.tet, nc.tet};
      if (co[0] == kOutside) std::swap(co[0], co[1]);
      triangles_.push_back(x);
      cofaces_.push_back(co);
      birth_[2].push_back(d.birth);
      flags_[2].push_back(d.flags);
    }
  }

  // ---- edges and vertices, over the vertex stars (finite cells per local vertex, CSR)
  std::vector<std::uint32_t> first(nv + 1, 0);
  for (std::uint32_t k = 0; k < cells.size(); ++k) {
    if (cells[k].tet == kOutside) continue;
    for (const std::uint32_t v : cells[k].v) ++first[v + 1];
  }
  for (std::size_t v = 0; v < nv; ++v) first[v + 1] += first[v];
  base::LargeVector<std::uint32_t> star(first[nv]);
  {
    std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
    for (std::uint32_t k = 0; k < cells.size(); ++k) {
      if (cells[k].tet == kOutside) continue;
      for (const std::uint32_t v : cells[k].v) star[fill[v]++] = k;
    }
  }
  struct Incidence {
    std::uint32_t b;       // the other end of the edge
    std::uint32_t p, q;    // the cell's two other vertices: link vertices of ab
    std::uint32_t tp, tq;  // the cell's facets opposite p and q: triangles around ab
  };
  std::vector<Incidence> inc;
  std::vector<std::uint32_t> link, neighbours;
  std::vector<double> vertex_edge_birth(nv, kInf);
  std::vector<unsigned char> vertex_edge_member(nv, 0);
  std::vector<Decision> vertex_decision(nv);
  for (std::uint32_t a = 0; a < nv; ++a) {
    inc.clear();
    neighbours.clear();
    for (std::uint32_t e = first[a]; e < first[a + 1]; ++e) {
      const LocalCell& lc = cells[star[e]];
      const int ia = lc.v[0] == a ? 0 : lc.v[1] == a ? 1 : lc.v[2] == a ? 2 : 3;
      for (int j = 0; j < 4; ++j) {
        if (j == ia) continue;
        const std::uint32_t b = lc.v[at(j)];
        neighbours.push_back(b);
        if (b < a) continue;
        int p = -1, q = -1;
        for (int r = 0; r < 4; ++r) {
          if (r != ia && r != j) (p < 0 ? p : q) = r;
        }
        inc.push_back({b, lc.v[at(p)], lc.v[at(q)], lc.t[at(p)], lc.t[at(q)]});
      }
    }
    std::sort(inc.begin(), inc.end(),
              [](const Incidence& x, const Incidence& y) { return x.b < y.b; });
    for (std::size_t g = 0; g < inc.size();) {
      const std::uint32_t b = inc[g].b;
      link.clear();
      double coface_birth = kInf;
      bool coface_member = false;
      for (; g < inc.size() && inc[g].b == b; ++g) {
        link.push_back(inc[g].p);
        link.push_back(inc[g].q);
        for (const std::uint32_t t : {inc[g].tp, inc[g].tq}) {
          coface_birth = std::min(coface_birth, birth_[2][t]);
          coface_member = coface_member || (flags_[2][t] & kMember) != 0;
        }
      }
      // Link vertices come twice (once per cell on each side); a repeat only repeats a test.
      const std::array<std::uint32_t, 2> x = {a, b};
      const Decision d = decide(s, x, link, coface_birth, coface_member);
      edges_.push_back(x);
      birth_[1].push_back(d.birth);
      flags_[1].push_back(d.flags);
      for (const std::uint32_t v : x) {
        vertex_edge_birth[v] = std::min(vertex_edge_birth[v], d.birth);
        vertex_edge_member[v] |= (d.flags & kMember) != 0;
      }
    }
    vertex_decision[a] =
        decide(s, std::span(&a, 1), neighbours, vertex_edge_birth[a], vertex_edge_member[a] != 0);
  }
  (void)narrow(edges_.size());

  // ---- vertices in input order; every simplex back to input indices
  for (std::uint32_t g = 0; g < n; ++g) {
    if (rt.state(g) != RegularTriangulation::State::kVertex) continue;
    vertices_.push_back(g);
    birth_[0].push_back(vertex_decision[local_of[g]].birth);
    flags_[0].push_back(vertex_decision[local_of[g]].flags);
  }
  auto to_input = [&](auto& simplices) {
    for (auto& x : simplices) {
      for (auto& v : x) v = global_of[v];
      sort_small(x);
    }
  };
  to_input(edges_);
  to_input(triangles_);
  to_input(tetrahedra_);
}

// Any dimension, from the top simplices: the faces of each level are generated from the level
// above with the apex each coface adds (its link vertex), sorted and grouped.
void AlphaComplex::build_from_simplices(std::span<const std::vector<std::uint32_t>> top) {
  const std::span<const WeightedPoint> s = spheres_;
  const int d = dimension_;
  // Level k: simplices (sorted), and per simplex its cofaces (indices one level up) and apexes.
  std::vector<std::vector<std::uint32_t>> level(top.begin(), top.end());
  for (auto& x : level) std::sort(x.begin(), x.end());
  std::sort(level.begin(), level.end());
  level.erase(std::unique(level.begin(), level.end()), level.end());
  std::vector<std::vector<std::uint32_t>> cofaces(level.size()), apexes(level.size());

  for (int k = d; k >= 0; --k) {
    const std::size_t dim = at(k);
    auto& birth = birth_[dim];
    auto& flags = flags_[dim];
    for (std::size_t i = 0; i < level.size(); ++i) {
      double coface_birth = kInf;
      bool coface_member = false;
      for (const std::uint32_t c : cofaces[i]) {
        coface_birth = std::min(coface_birth, birth_[dim + 1][c]);
        coface_member = coface_member || (flags_[dim + 1][c] & kMember) != 0;
      }
      const Decision dec = decide(s, level[i], apexes[i], coface_birth, coface_member);
      birth.push_back(dec.birth);
      flags.push_back(dec.flags);
    }
    // Store this level.
    switch (k) {
      case 0:
        for (const auto& x : level) vertices_.push_back(x[0]);
        break;
      case 1:
        for (const auto& x : level) edges_.push_back({x[0], x[1]});
        break;
      case 2:
        for (std::size_t i = 0; i < level.size(); ++i) {
          const auto& x = level[i];
          triangles_.push_back({x[0], x[1], x[2]});
          if (d == 3) {
            const auto& c = cofaces[i];
            cofaces_.push_back({c.at(0), c.size() > 1 ? c[1] : kOutside});
          }
        }
        break;
      default:
        for (const auto& x : level) tetrahedra_.push_back({x[0], x[1], x[2], x[3]});
        break;
    }
    if (k == 0) break;
    // The faces of this level, with their coface and apex.
    struct Face {
      std::vector<std::uint32_t> v;
      std::uint32_t coface;
      std::uint32_t apex;
    };
    std::vector<Face> faces;
    for (std::size_t i = 0; i < level.size(); ++i) {
      const auto& x = level[i];
      for (std::size_t drop = 0; drop < x.size(); ++drop) {
        Face f{{}, narrow(i), x[drop]};
        for (std::size_t j = 0; j < x.size(); ++j) {
          if (j != drop) f.v.push_back(x[j]);
        }
        faces.push_back(std::move(f));
      }
    }
    std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) {
      return a.v != b.v ? a.v < b.v : a.coface < b.coface;
    });
    level.clear();
    cofaces.clear();
    apexes.clear();
    for (const Face& f : faces) {
      if (level.empty() || level.back() != f.v) {
        level.push_back(f.v);
        cofaces.emplace_back();
        apexes.emplace_back();
      }
      cofaces.back().push_back(f.coface);
      apexes.back().push_back(f.apex);
    }
  }
}

// Birth and flags of X from its link (the vertices its cofaces add) and its cofaces. The birth
// uses the double orthosphere (attached when a link vertex is closer than orthogonal to it);
// membership in K_0 is exact: a member coface, or balls with a common point (exact sign of
// w_X) and no link vertex attaching X (exact power test; a tie does not attach).
AlphaComplex::Decision AlphaComplex::decide(std::span<const WeightedPoint> s,
                                            std::span<const std::uint32_t> x,
                                            std::span<const std::uint32_t> link,
                                            double coface_birth, bool coface_member) {
  const kernel::Orthosphere o = smallest_orthosphere(s, x);
  bool attached = false;
  for (const std::uint32_t q : link) {
    if (power_distance(o.centre, s[q]) < o.weight) {
      attached = true;
      break;
    }
  }
  bool member = coface_member;
  if (!member && balls_meet(s, x)) {
    member = true;
    for (const std::uint32_t q : link) {
      if (attaches(s, x, q)) {
        member = false;
        break;
      }
    }
  }
  return {attached ? coface_birth : std::min(o.weight, coface_birth),
          static_cast<unsigned char>((attached ? kAttached : 0) | (member ? kMember : 0))};
}

kernel::Orthosphere AlphaComplex::orthosphere(int dim, std::size_t i) const {
  switch (dim) {
    case 0:
      return kernel::orthosphere(spheres_[vertices_[i]]);
    case 1:
      return smallest_orthosphere(spheres_, edges_[i]);
    case 2:
      return smallest_orthosphere(spheres_, triangles_[i]);
    default:
      return smallest_orthosphere(spheres_, tetrahedra_[i]);
  }
}

Subcomplex AlphaComplex::dual_complex() const {
  Subcomplex k;
  for (std::size_t d = 0; d < 4; ++d) {
    k.member[d].resize(flags_[d].size());
    for (std::size_t i = 0; i < flags_[d].size(); ++i) {
      k.member[d][i] = (flags_[d][i] & kMember) != 0;
      k.counts[d] += k.member[d][i];
    }
  }
  return k;
}

Subcomplex AlphaComplex::complex_at(double alpha) const {
  if (alpha == 0) return dual_complex();
  Subcomplex k;
  for (std::size_t d = 0; d < 4; ++d) {
    k.member[d].resize(birth_[d].size());
    for (std::size_t i = 0; i < birth_[d].size(); ++i) {
      k.member[d][i] = birth_[d][i] <= alpha;
      k.counts[d] += k.member[d][i];
    }
  }
  return k;
}

Topology AlphaComplex::topology(const Subcomplex& k, bool list_voids) const {
  for (std::size_t d = 0; d < 4; ++d) {
    if (k.member[d].size() != birth_[d].size())
      throw std::invalid_argument("topology: the subcomplex is not of this complex");
  }
  Topology t;
  t.euler = k.euler();
  // Components: union-find over the vertices and edges of K.
  base::UnionFind uf(spheres_.size());
  for (std::size_t e = 0; e < edges_.size(); ++e) {
    if (k.member[1][e]) uf.unite(edges_[e][0], edges_[e][1]);
  }
  t.component.assign(spheres_.size(), kOutside);
  std::vector<std::uint32_t> label(spheres_.size(), kOutside);
  std::uint32_t components = 0;
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    if (!k.member[0][i]) continue;
    const std::uint32_t root = uf.find(vertices_[i]);
    if (label[root] == kOutside) label[root] = components++;
    t.component[vertices_[i]] = label[root];
  }
  t.betti[0] = components;

  // Voids (Algorithm 4.1): union-find over the tetrahedra outside K and the outside.
  long long bounded = 0;
  if (dimension_ == 3) {
    const auto outside = narrow(tetrahedra_.size());
    base::UnionFind vf(tetrahedra_.size() + 1);
    for (std::size_t f = 0; f < triangles_.size(); ++f) {
      if (k.member[2][f]) continue;
      const auto [c0, c1] = cofaces_[f];
      vf.unite(c0 == kOutside ? outside : c0, c1 == kOutside ? outside : c1);
    }
    const std::uint32_t outer = vf.find(outside);
    std::vector<std::uint32_t> void_of(tetrahedra_.size() + 1, kOutside);
    std::vector<Void> voids;
    for (std::uint32_t c = 0; c < tetrahedra_.size(); ++c) {
      if (k.member[3][c]) continue;
      const std::uint32_t root = vf.find(c);
      if (root == outer) continue;
      if (void_of[root] == kOutside) {
        void_of[root] = narrow(voids.size());
        voids.emplace_back();
      }
      if (list_voids) voids[void_of[root]].tetrahedra.push_back(c);
    }
    bounded = static_cast<long long>(voids.size());
    if (list_voids) {
      Void unbounded;
      unbounded.bounded = false;
      for (std::uint32_t c = 0; c < tetrahedra_.size(); ++c) {
        if (!k.member[3][c] && vf.find(c) == outer) unbounded.tetrahedra.push_back(c);
      }
      voids.push_back(std::move(unbounded));
      for (Void& v : voids) {
        double best = -kInf;
        for (const std::uint32_t c : v.tetrahedra) {
          const auto& x = tetrahedra_[c];
          v.volume += tetrahedron_volume(spheres_[x[0]].p, spheres_[x[1]].p, spheres_[x[2]].p,
                                         spheres_[x[3]].p);
          if (v.bounded && birth_[3][c] > best) {
            best = birth_[3][c];
            v.interior_point = orthosphere(3, c).centre;
            v.has_interior_point = true;
          }
        }
      }
      // The largest cavities first; the unbounded component stays last.
      std::stable_sort(voids.begin(), voids.end() - 1,
                       [](const Void& a, const Void& b) { return a.volume > b.volume; });
      t.voids = std::move(voids);
    }
  }
  if (dimension_ < 3 && list_voids) {  // a flat complex: only the outside, no tetrahedra
    Void outside;
    outside.bounded = false;
    t.voids.push_back(outside);
  }
  t.betti[2] = bounded;
  t.betti[1] = t.betti[0] + t.betti[2] - t.euler;
  return t;
}

std::vector<FiltrationEntry> AlphaComplex::filtration() const {
  std::vector<FiltrationEntry> f;
  f.reserve(birth_[0].size() + birth_[1].size() + birth_[2].size() + birth_[3].size());
  for (std::size_t d = 0; d < 4; ++d) {
    for (std::size_t i = 0; i < birth_[d].size(); ++i) {
      f.push_back({birth_[d][i], static_cast<std::uint32_t>(i), static_cast<std::uint8_t>(d)});
    }
  }
  std::sort(f.begin(), f.end(), [](const FiltrationEntry& a, const FiltrationEntry& b) {
    if (a.birth != b.birth) return a.birth < b.birth;
    if (a.dimension != b.dimension) return a.dimension < b.dimension;
    return a.index < b.index;
  });
  return f;
}

std::vector<BettiStep> AlphaComplex::betti_curve() const {
  const std::vector<FiltrationEntry> f = filtration();
  // Per filter entry, which Betti number it changes and how: +1/-1 on b0, b1 or b2.
  std::vector<signed char> delta(f.size(), 0);  // encoded: (dim + 1) * sign
  base::UnionFind uf(spheres_.size());
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f[i].dimension == 0) {
      delta[i] = +1;
    } else if (f[i].dimension == 1) {
      const auto& e = edges_[f[i].index];
      delta[i] = uf.unite(e[0], e[1]) ? -1 : +2;
    }
  }
  // Triangles and tetrahedra by the backward scan (Algorithm 4.1 along the whole filter).
  const auto outside = narrow(tetrahedra_.size());
  base::UnionFind vf(tetrahedra_.size() + 1);
  for (std::size_t i = f.size(); i-- > 0;) {
    if (f[i].dimension == 3) {
      delta[i] = -3;
    } else if (f[i].dimension == 2) {
      if (dimension_ < 3) {
        delta[i] = -2;  // a flat complex bounds no void: the triangle kills a cycle
        continue;
      }
      const auto [c0, c1] = cofaces_[f[i].index];
      delta[i] = vf.unite(c0 == kOutside ? outside : c0, c1 == kOutside ? outside : c1) ? +3 : -2;
    }
  }
  std::vector<BettiStep> curve;
  std::array<long long, 3> b{};
  for (std::size_t i = 0; i < f.size(); ++i) {
    const int code = delta[i];
    b[at(std::abs(code) - 1)] += code > 0 ? 1 : -1;
    const bool run_ends = i + 1 == f.size() || f[i + 1].birth != f[i].birth;
    if (run_ends && (curve.empty() || curve.back().betti != b)) curve.push_back({f[i].birth, b});
  }
  return curve;
}

std::size_t AlphaComplex::bytes() const {
  std::size_t total =
      spheres_.capacity() * sizeof(WeightedPoint) + vertices_.capacity() * sizeof(std::uint32_t) +
      edges_.capacity() * sizeof(edges_[0]) + triangles_.capacity() * sizeof(triangles_[0]) +
      tetrahedra_.capacity() * sizeof(tetrahedra_[0]) + cofaces_.capacity() * sizeof(cofaces_[0]);
  for (std::size_t d = 0; d < 4; ++d) {
    total += birth_[d].capacity() * sizeof(double) + flags_[d].capacity();
  }
  return total;
}

}  // namespace skinmesh::delaunay
