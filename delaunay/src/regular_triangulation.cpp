// SPDX-License-Identifier: MIT
// Incremental regular triangulation; the method and its references are in the header.
#include "skinmesh/delaunay/regular_triangulation.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <stdexcept>

#include "skinmesh/kernel/predicates.hpp"

namespace skinmesh::delaunay {
namespace {

using kernel::PerturbationKey;

constexpr std::size_t at(int i) { return static_cast<std::size_t>(i); }

// splitmix64: a small, fully specified generator, so that walks are reproducible everywhere.
std::uint64_t next_random(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

RegularTriangulation::RegularTriangulation(TriangulationOptions options)
    : options_(options), rng_state_(options.seed ^ 0x5eed5eed5eed5eedULL) {
  if (options_.locator == Locator::kDag) tds_.keep_history(true);
  for (std::uint32_t v = 1; v < kFirstSphereVertex; ++v) tds_.add_vertex();
}

void RegularTriangulation::insert_all(std::span<const WeightedPoint> spheres) {
  const auto base = static_cast<std::uint32_t>(spheres_.size());
  std::vector<Point3> centres;
  centres.reserve(spheres.size());
  for (const WeightedPoint& s : spheres) {
    all_weights_zero_ &= s.w == 0;
    spheres_.push_back(s);
    state_.push_back(State::kPending);
    tds_.add_vertex();
    centres.push_back(s.p);
  }
  // About 6.7 cells per vertex for points spread in 3D; reserving avoids the slack of growth.
  tds_.reserve_cells(7 * (spheres_.size() + 1));
  for (const std::uint32_t k : insertion_order(centres, options_.order, options_.seed)) {
    insert_index(base + k, std::nullopt);
  }
  release_scratch();
}

void RegularTriangulation::compact_cells() {
  if (dimension_ != 3 || options_.locator == Locator::kDag) return;
  // Each cell goes with its corner first on the Hilbert curve of the centres (a counting sort
  // by that rank: the curve's order of the points, which are fewer than the cells, and one
  // linear pass over the cells).
  std::vector<Point3> centres;
  centres.reserve(spheres_.size());
  for (const WeightedPoint& s : spheres_) centres.push_back(s.p);
  std::vector<std::uint32_t> rank(spheres_.size());
  {
    const std::vector<std::uint32_t> curve = insertion_order(centres, InsertionOrder::kHilbert);
    for (std::size_t k = 0; k < curve.size(); ++k) rank[curve[k]] = static_cast<std::uint32_t>(k);
  }
  std::vector<std::uint32_t> key(tds_.cell_slots());
  std::vector<std::uint32_t> first(spheres_.size() + 1, 0);
  for (std::uint32_t k = 0; k < tds_.cell_slots(); ++k) {
    if (!tds_.is_live(CellId{k})) continue;
    std::uint32_t least = ~0u;
    for (const VertexId v : tds_.cell(CellId{k}).v)
      if (v.value >= kFirstSphereVertex) least = std::min(least, rank[index_of(v)]);
    key[k] = least;
    ++first[least + 1];
  }
  for (std::size_t i = 0; i < spheres_.size(); ++i) first[i + 1] += first[i];
  std::vector<CellId> order(tds_.live_cell_count());
  for (std::uint32_t k = 0; k < tds_.cell_slots(); ++k)
    if (tds_.is_live(CellId{k})) order[first[key[k]]++] = CellId{k};
  std::vector<std::uint32_t> to(tds_.cell_slots(), 0);
  for (std::size_t k = 0; k < order.size(); ++k) to[order[k].value] = static_cast<std::uint32_t>(k);
  if (last_cell_ != kNoCell)
    last_cell_ = tds_.is_live(last_cell_) ? CellId{to[last_cell_.value]} : kNoCell;
  // The walk's fallback start (the DAG's roots, with history, are never renumbered).
  std::vector<CellId> roots;
  for (const CellId r : roots_)
    if (r.value < to.size() && tds_.is_live(r)) roots.push_back(r);
  tds_.renumber_cells(order);
  for (CellId& r : roots) r = CellId{to[r.value]};
  if (roots.empty()) roots.push_back(CellId{0});
  roots_ = std::move(roots);
}

void RegularTriangulation::release_scratch() {
  left_ = {};
  region_ = {};
  boundary_ = {};
  created_ = {};
  touched_ = {};
  preview_seed_ = {};
  tds_.shrink_to_fit();
}

std::uint32_t RegularTriangulation::insert(const WeightedPoint& sphere,
                                           std::optional<CellId> hint) {
  const auto index = static_cast<std::uint32_t>(spheres_.size());
  all_weights_zero_ &= sphere.w == 0;
  spheres_.push_back(sphere);
  state_.push_back(State::kPending);
  tds_.add_vertex();
  insert_index(index, hint);
  return index;
}

void RegularTriangulation::insert_index(std::uint32_t index, std::optional<CellId> hint) {
  if (dimension_ == 3) {
    insert_3d(index, hint);
  } else if (dimension_ < 0) {
    start(index);
  } else if (!in_flat(index)) {
    raise(index);
  } else {
    insert_flat(index);
  }
}

// One sphere: the 0-sphere {a, infinity} joined with the three virtual pairs, 16 cells. The
// cell (x0, x1, x2, x3), x_k the first or second member of pair k, is oriented like the facet
// (s0 e0, s1 e1, s2 e2, s3 e3) of the cross-polytope in R^4: by the product of the signs.
void RegularTriangulation::start(std::uint32_t q) {
  const VertexId pair[4][2] = {{vertex_of(q), kInfiniteVertex},
                               {VertexId{1}, VertexId{2}},
                               {VertexId{3}, VertexId{4}},
                               {VertexId{5}, VertexId{6}}};
  std::array<CellId, 16> cells;
  for (unsigned m = 0; m < 16; ++m) {
    std::array<VertexId, 4> v;
    for (int k = 0; k < 4; ++k) v[at(k)] = pair[k][(m >> k) & 1u];
    if (std::popcount(m) % 2 == 1) std::swap(v[2], v[3]);
    cells[m] = tds_.create_cell(v);
  }
  for (unsigned m = 0; m < 16; ++m) {
    for (int k = 0; k < 4; ++k) {
      const unsigned n = m ^ (1u << k);
      if (n < m) continue;
      const VertexId here = pair[k][(m >> k) & 1u], there = pair[k][(n >> k) & 1u];
      tds_.link(cells[m], tds_.index_of(cells[m], here), cells[n], tds_.index_of(cells[n], there));
    }
  }
  if (CellObserver* o = tds_.observer()) o->cells_born(tds_, cells);
  flat_[0] = q;
  dimension_ = 0;
  state_[q] = State::kVertex;
  ++stats_.inserted;
  stats_.cells_created += 16;
  last_cell_ = cells[0];
  roots_.assign(cells.begin(), cells.end());
}

bool RegularTriangulation::in_flat(std::uint32_t q) const {
  const Point3& p = spheres_[q].p;
  switch (dimension_) {
    case 0:
      return p == spheres_[flat_[0]].p;
    case 1: {
      const Point3 &a = spheres_[flat_[0]].p, &b = spheres_[flat_[1]].p;
      return kernel::orient2d(a, b, p, kernel::Axis::kX) == Sign::kZero &&
             kernel::orient2d(a, b, p, kernel::Axis::kY) == Sign::kZero &&
             kernel::orient2d(a, b, p, kernel::Axis::kZ) == Sign::kZero;
    }
    case 2:
      return kernel::orient3d(spheres_[flat_[0]].p, spheres_[flat_[1]].p, spheres_[flat_[2]].p,
                              p) == Sign::kZero;
    default:
      return true;
  }
}

// The first sphere off the flat becomes the apex of the cone over the flat's triangulation
// (Tds3::raise_dimension with the next virtual pair). In 3D the finite cells must come out
// positively oriented; if T3 lies on the wrong side, B3 takes its role.
void RegularTriangulation::raise(std::uint32_t q) {
  const int j = dimension_ + 1;
  VertexId top{static_cast<std::uint32_t>(2 * j - 1)}, bottom{static_cast<std::uint32_t>(2 * j)};
  if (j == 3) {
    for (std::uint32_t k = 0; k < tds_.cell_slots(); ++k) {
      const CellId c{k};
      if (!tds_.is_live(c) || tds_.is_infinite(c) || tds_.index_of(c, top) < 0) continue;
      std::array<Point3, 4> x;
      for (int i = 0; i < 4; ++i) {
        const VertexId v = tds_.vertex(c, i);
        x[at(i)] = v == top ? spheres_[q].p : spheres_[index_of(v)].p;
      }
      if (kernel::orient3d(x[0], x[1], x[2], x[3]) == Sign::kNegative) std::swap(top, bottom);
      break;
    }
  }
  tds_.raise_dimension(top, bottom, vertex_of(q));
  ++stats_.raises;
  if (j < 3) flat_[j] = q;
  if (j == 1) {
    const Point3 &a = spheres_[flat_[0]].p, &b = spheres_[q].p;
    line_axis_ = a.x != b.x ? 0 : (a.y != b.y ? 1 : 2);
  } else if (j == 2) {
    for (const kernel::Axis axis : {kernel::Axis::kZ, kernel::Axis::kX, kernel::Axis::kY}) {
      if (kernel::orient2d(spheres_[flat_[0]].p, spheres_[flat_[1]].p, spheres_[q].p, axis) !=
          Sign::kZero) {
        plane_drop_ = axis;
        break;
      }
    }
  }
  dimension_ = j;
  state_[q] = State::kVertex;
  ++stats_.inserted;
  last_cell_ = tds_.incident_cell(vertex_of(q));
  // The history before the change of dimension describes a different structure: restart the
  // DAG from the cells as they are now.
  roots_.clear();
  for (std::uint32_t k = 0; k < tds_.cell_slots(); ++k) {
    if (tds_.is_live(CellId{k})) roots_.push_back(CellId{k});
  }
}

// A sphere in the flat: a conflicting cell by scanning, then the same cavity as in 3D.
void RegularTriangulation::insert_flat(std::uint32_t q) {
  for (std::uint32_t k = 0; k < tds_.cell_slots(); ++k) {
    const CellId c{k};
    if (tds_.is_live(c) && in_conflict(c, q)) {
      ++stats_.inserted;
      ++stats_.cavities;
      recone(q, {c}, nullptr);
      return;
    }
  }
  state_[q] = State::kRedundant;
  ++stats_.redundant_on_arrival;
}

bool RegularTriangulation::in_conflict(CellId c, std::uint32_t q) const {
  const Tds3::Cell& cell = tds_.cell(c);
  if (dimension_ < 3) return in_conflict_flat(cell, c, q);
  const int inf = tds_.index_of(c, kInfiniteVertex);
  const WeightedPoint& s = spheres_[q];
  if (inf < 0) {
    const std::array<std::uint32_t, 4> i = {index_of(cell.v[0]), index_of(cell.v[1]),
                                            index_of(cell.v[2]), index_of(cell.v[3])};
    const std::array<PerturbationKey, 5> keys = {i[0], i[1], i[2], i[3], q};
    // The zero-weight case on the cheaper in-sphere polynomial: the same sign, perturbation
    // included (insphere_sos is power_test_sos with zero weights). Also test by test: after
    // the volume mesher's pumping most cells still have four weightless corners (the filter
    // costs 12 ns against 21, bench_predicates).
    if (all_weights_zero_ || (s.w == 0 && spheres_[i[0]].w == 0 && spheres_[i[1]].w == 0 &&
                              spheres_[i[2]].w == 0 && spheres_[i[3]].w == 0)) {
      return kernel::insphere_sos(spheres_[i[0]].p, spheres_[i[1]].p, spheres_[i[2]].p,
                                  spheres_[i[3]].p, s.p, keys) == Sign::kPositive;
    }
    return kernel::power_test_sos(spheres_[i[0]], spheres_[i[1]], spheres_[i[2]], spheres_[i[3]], s,
                                  keys) == Sign::kPositive;
  }
  const auto& f = kFacetVertex[at(inf)];
  const std::array<std::uint32_t, 3> i = {index_of(cell.v[at(f[0])]), index_of(cell.v[at(f[1])]),
                                          index_of(cell.v[at(f[2])])};
  const Sign side = kernel::orient3d(spheres_[i[0]].p, spheres_[i[1]].p, spheres_[i[2]].p, s.p);
  if (side != Sign::kZero) return side == Sign::kPositive;
  const std::array<PerturbationKey, 4> keys = {i[0], i[1], i[2], q};
  return kernel::power_test_sos(spheres_[i[0]], spheres_[i[1]], spheres_[i[2]], s, keys) ==
         Sign::kPositive;
}

// Conflict in the flat of dimension k < 3, from the cell's k-simplex (its vertices that are
// not virtual, the infinite one included).
bool RegularTriangulation::in_conflict_flat(const Tds3::Cell& cell, CellId c,
                                            std::uint32_t q) const {
  std::array<VertexId, 4> real{};
  int n = 0, inf = -1;
  for (int i = 0; i < 4; ++i) {
    const VertexId v = cell.v[at(i)];
    if (is_virtual(v)) continue;
    if (v == kInfiniteVertex) inf = i;
    real[at(n++)] = v;
  }
  const WeightedPoint& s = spheres_[q];
  // The apex of the finite simplex adjacent to an infinite one: the finite vertex of the
  // neighbour across the facet opposite the infinite vertex that is not in this simplex.
  auto across_infinite = [&]() {
    const CellId d = tds_.neighbour(c, inf);
    for (const VertexId v : tds_.cell(d).v) {
      if (!is_virtual(v) && v != kInfiniteVertex &&
          std::find(real.begin(), real.begin() + n, v) == real.begin() + n) {
        return index_of(v);
      }
    }
    throw std::logic_error("RegularTriangulation: an infinite simplex without a finite neighbour");
  };
  std::array<std::uint32_t, 3> f{};  // the finite vertices of the simplex, as sphere indices
  int m = 0;
  for (int i = 0; i < n; ++i) {
    if (real[at(i)] != kInfiniteVertex) f[at(m++)] = index_of(real[at(i)]);
  }
  switch (dimension_) {
    case 0:
      return inf < 0 && kernel::power_test_sos(spheres_[f[0]], s, {f[0], q}) == Sign::kPositive;
    case 1: {
      if (inf < 0) {
        return kernel::power_test_sos(spheres_[f[0]], spheres_[f[1]], s, {f[0], f[1], q}) ==
               Sign::kPositive;
      }
      const double a = spheres_[f[0]].p[line_axis_], x = s.p[line_axis_];
      if (x == a) return kernel::power_test_sos(spheres_[f[0]], s, {f[0], q}) == Sign::kPositive;
      const double b = spheres_[across_infinite()].p[line_axis_];
      return (x > a) != (b > a);  // beyond the end a of the segment
    }
    case 2: {
      if (inf < 0) {
        return kernel::power_test_sos(spheres_[f[0]], spheres_[f[1]], spheres_[f[2]], s,
                                      {f[0], f[1], f[2], q}) == Sign::kPositive;
      }
      const Point3 &a = spheres_[f[0]].p, &b = spheres_[f[1]].p;
      const Sign side = kernel::orient2d(a, b, s.p, plane_drop_);
      if (side != Sign::kZero) {
        return side == -kernel::orient2d(a, b, spheres_[across_infinite()].p, plane_drop_);
      }
      return kernel::power_test_sos(spheres_[f[0]], spheres_[f[1]], s, {f[0], f[1], q}) ==
             Sign::kPositive;
    }
    default:
      return false;
  }
}

// Which side of facet i of c the point p lies on: positive on the side of v_i (the cell's
// side), negative across. Facet i must be finite.
Sign RegularTriangulation::facet_side(CellId c, int i, const Point3& p) const {
  const Tds3::Cell& cell = tds_.cell(c);
  const auto& f = kFacetVertex[at(i)];
  return kernel::orient3d(spheres_[index_of(cell.v[at(f[0])])].p,
                          spheres_[index_of(cell.v[at(f[1])])].p,
                          spheres_[index_of(cell.v[at(f[2])])].p, p);
}

bool RegularTriangulation::contains_closure(CellId c, std::uint32_t q) const {
  for (int i = 0; i < 4; ++i) {
    if (facet_side(c, i, spheres_[q].p) == Sign::kNegative) return false;
  }
  return true;
}

// Remembering stochastic walk: from a finite cell, leave through a facet that has the target
// strictly on its other side, trying the facets in a random cyclic order and never straight
// back; stop in a finite cell whose closure holds the target, or in the infinite cell beyond
// the hull facet it crossed (the target then lies strictly outside the hull).
CellId RegularTriangulation::walk(std::uint32_t q, CellId c) {
  return walk_from(q, c, rng_state_, &stats_.walk_steps);
}

CellId RegularTriangulation::walk_from(std::uint32_t q, CellId c, std::uint64_t& rng,
                                       std::uint64_t* steps) const {
  const Point3& p = spheres_[q].p;
  if (tds_.is_infinite(c)) c = tds_.neighbour(c, tds_.index_of(c, kInfiniteVertex));
  CellId previous = kNoCell;
  const std::uint64_t limit = 16 * tds_.live_cell_count() + 64;
  for (std::uint64_t step = 0; step < limit; ++step) {
    if (steps) ++*steps;
    if (tds_.is_infinite(c)) return c;
    const int start = static_cast<int>(next_random(rng) & 3u);
    bool moved = false;
    for (int k = 0; k < 4 && !moved; ++k) {
      const int i = (start + k) & 3;
      const CellId next = tds_.neighbour(c, i);
      if (next == previous) continue;
      if (facet_side(c, i, p) == Sign::kNegative) {
        previous = c;
        c = next;
        moved = true;
      }
    }
    if (!moved) {
      // Not even through the facet we came from? Then the closure of c holds p.
      if (previous == kNoCell || contains_closure(c, q)) return c;
      previous = kNoCell;  // retry with every facet allowed
    }
  }
  // The walk is guaranteed to end with probability 1; as a safeguard, scan.
  for (std::uint32_t k = 0; k < tds_.cell_slots(); ++k) {
    const CellId x{k};
    if (!tds_.is_live(x)) continue;
    if (tds_.is_infinite(x) ? in_conflict(x, q) : contains_closure(x, q)) return x;
  }
  throw std::logic_error("RegularTriangulation: point location failed");
}

// Descend the history from the first cells to a live cell near the target. A finite child is
// taken when its closure holds the target, an infinite one when the target lies strictly beyond
// its hull facet; when no child qualifies (the target left the region this history covers) any
// child is taken, and the walk finishes the location.
CellId RegularTriangulation::descend_dag(std::uint32_t q) {
  const Point3& p = spheres_[q].p;
  auto qualifies = [&](CellId x) {
    const int inf = tds_.index_of(x, kInfiniteVertex);
    if (inf < 0) return contains_closure(x, q);
    return facet_side(x, inf, p) == Sign::kPositive;  // beyond the hull facet
  };
  CellId c = roots_[0];
  for (const CellId r : roots_) {
    if (qualifies(r)) {
      c = r;
      break;
    }
  }
  std::uint64_t depth = 0;
  while (!tds_.is_live(c)) {
    ++stats_.dag_steps;
    ++depth;
    const auto kids = tds_.children(c);
    // Every cell killed by an insertion has children; the cells a dimension change removed
    // have none, but the roots restart after it, so the descent never meets them.
    if (kids.empty())
      throw std::logic_error("RegularTriangulation: a history cell without children");
    CellId next = kids.front();
    for (const CellId k : kids) {
      if (qualifies(k)) {
        next = k;
        break;
      }
    }
    c = next;
  }
  stats_.dag_max_depth = std::max(stats_.dag_max_depth, depth);
  return c;
}

CellId RegularTriangulation::locate(std::uint32_t q, std::optional<CellId> hint) {
  if (options_.locator == Locator::kDag) return walk(q, descend_dag(q));
  CellId start = hint && tds_.is_live(*hint) ? *hint : last_cell_;
  if (!tds_.is_live(start)) start = roots_[0];
  if (!tds_.is_live(start)) {
    for (std::uint32_t k = 0; k < tds_.cell_slots(); ++k) {
      if (tds_.is_live(CellId{k})) {
        start = CellId{k};
        break;
      }
    }
  }
  return walk(q, start);
}

void RegularTriangulation::insert_3d(std::uint32_t q, std::optional<CellId> hint) {
  CellId c = locate(q, hint);
  // The located cell decides: the walk returns an infinite cell only after crossing its hull
  // facet strictly (then q conflicts with it), and a finite cell whose closure holds q conflicts
  // with q exactly when every cell holding q does -- a centre on a hull facet included, whose
  // 4-point test above the facet has the same perturbed sign as the cell below it.
  if (!in_conflict(c, q)) {
    state_[q] = State::kRedundant;
    ++stats_.redundant_on_arrival;
    return;
  }
  if (options_.insertion == Insertion::kFlips) {
    insert_by_flips(q, c);
    return;
  }
  ++stats_.inserted;
  ++stats_.cavities;
  recone(q, {c}, nullptr);
}

// The region made of `seed` and every cell the sphere conflicts with that is reachable from it
// through such cells, replaced by the cone from the sphere over the region's boundary. With
// seed = one conflicting cell this is Bowyer-Watson insertion; with seed = the star of a
// vertex it rebuilds that star after a weight change or an unfinished flip sequence. Vertices
// left without cells are hidden (redundant). `record`, if given, receives what undo() needs.
void RegularTriangulation::recone(std::uint32_t q, const std::vector<CellId>& seed,
                                  WeightChange* record) {
  grow_region(q, seed, record);
  cone_region(q, record);
}

// The region's cells carry Tds3::kTraversalIn, the cells tested and left kTraversalOut (in
// the cells' live byte, read anyway: no array indexed by cell); the out marks are cleared
// here, the in marks by the cone (which kills the region) or by drop_region().
void RegularTriangulation::grow_region(std::uint32_t q, const std::vector<CellId>& seed,
                                       WeightChange* record) {
  constexpr unsigned char in = Tds3::kTraversalIn, out = Tds3::kTraversalOut;
  boundary_.clear();
  touched_.clear();
  region_ = seed;
  for (const CellId c : region_) tds_.set_traversal_mark(c, in);
  left_.clear();
  // Without weights a vertex is hidden only by a sphere at its centre, which lies in the
  // closure of the located cell only as one of its corners (every cell holding a vertex's
  // point has the vertex): when no corner of the seed is q, no vertex can lose its cells, and
  // the region's vertices need not be looked at again after the cone.
  bool may_hide = !all_weights_zero_ || seed.size() != 1;
  if (!may_hide) {
    const Point3& x = spheres_[q].p;
    for (const VertexId v : tds_.cell(seed[0]).v) {
      if (v.value >= kFirstSphereVertex && spheres_[index_of(v)].p == x) may_hide = true;
    }
  }
  // One pass grows the region and finds its boundary: a neighbour outside it makes a
  // boundary facet.
  for (std::size_t k = 0; k < region_.size(); ++k) {
    const CellId r = region_[k];
    if (record) record->removed.push_back(tds_.cell(r).v);
    // The four neighbours' records are loaded together, not one miss after another.
    for (int i = 0; i < 4; ++i) tds_.prefetch(tds_.neighbour(r, i));
    for (int i = 0; i < 4; ++i) {
      if (may_hide) touched_.push_back(tds_.vertex(r, i));
      const CellId d = tds_.neighbour(r, i);
      unsigned char mark = tds_.traversal_mark(d);
      if (mark == 0) {
        const bool take = in_conflict(d, q);
        mark = take ? in : out;
        tds_.set_traversal_mark(d, mark);
        (take ? region_ : left_).push_back(d);
      }
      if (mark != in) boundary_.push_back({r, i});
    }
  }
  for (const CellId c : left_) tds_.set_traversal_mark(c, 0);
}

void RegularTriangulation::drop_region() {
  for (const CellId c : region_) tds_.set_traversal_mark(c, 0);
  region_.clear();
  boundary_.clear();
  touched_.clear();
}

void RegularTriangulation::cone_region(std::uint32_t q, WeightChange* record) {
  tds_.cone(region_, boundary_, vertex_of(q), created_);
  stats_.cells_created += created_.size();
  stats_.cells_destroyed += region_.size();
  if (record) record->created = created_.size();
  if (state_[q] != State::kVertex) {
    if (record) record->states.emplace_back(q, state_[q]);
    state_[q] = State::kVertex;
  }
  for (const VertexId t : touched_) {
    if (t == kInfiniteVertex || tds_.incident_cell(t) != kNoCell) continue;
    const std::uint32_t i = index_of(t);
    if (state_[i] == State::kVertex) {
      if (record) record->states.emplace_back(i, State::kVertex);
      state_[i] = State::kRedundant;
      ++stats_.hidden_later;
    }
  }
  last_cell_ = created_.front();
}

std::optional<std::uint32_t> RegularTriangulation::insert_unless(
    const WeightedPoint& sphere, std::optional<CellId> hint, const InsertionVeto& veto) {
  if (dimension_ != 3)
    throw std::logic_error("insert_unless: the triangulation is not 3-dimensional");
  const auto q = static_cast<std::uint32_t>(spheres_.size());
  const bool zero_before = all_weights_zero_;
  all_weights_zero_ &= sphere.w == 0;
  spheres_.push_back(sphere);
  state_.push_back(State::kPending);
  tds_.add_vertex();
  auto withdraw = [&] {
    spheres_.pop_back();
    state_.pop_back();
    tds_.remove_last_vertex();
    all_weights_zero_ = zero_before;
    return std::nullopt;
  };
  const CellId c = locate(q, hint);
  if (!in_conflict(c, q)) return withdraw();  // it would be redundant: not inserted
  grow_region(q, {c}, nullptr);
  if (veto && veto(region_, q)) {
    drop_region();
    return withdraw();
  }
  ++stats_.inserted;
  ++stats_.cavities;
  cone_region(q, nullptr);
  return q;
}

// Edelsbrunner-Shah insertion by flips (see Insertion::kFlips). With the link facet (a, b, e)
// of the new vertex p in table order (p on its positive side) and t the apex across, the line
// p t meets the facet's plane inside the triangle iff orient3d(p, t, x, y) < 0 for its three
// edges x y; one positive edge is reflex (3-2 flip if it has degree 3), two positive edges
// make their common vertex reflex (4-1 flip if it has degree 4).
void RegularTriangulation::insert_by_flips(std::uint32_t q, CellId c) {
  const VertexId p = vertex_of(q);
  const Point3& x = spheres_[q].p;
  auto pos = [&](VertexId v) -> const Point3& { return spheres_[index_of(v)].p; };
  if (tds_.is_infinite(c)) {
    recone(q, {c}, nullptr);  // outside the hull: the hull flips are left to the cavity
    ++stats_.inserted;
    ++stats_.flip_fallbacks;
    ++stats_.cavities;
    return;
  }
  int zero[4], zeros = 0;
  for (int i = 0; i < 4; ++i) {
    if (facet_side(c, i, x) == Sign::kZero) zero[zeros++] = i;
  }
  if (zeros == 0) {
    tds_.flip14(c, p);
    ++stats_.flip14;
    stats_.cells_created += 4;
    stats_.cells_destroyed += 1;
  } else if (zeros == 1) {
    stats_.cells_created += tds_.split_facet(c, zero[0], p).size();
    stats_.cells_destroyed += 2;
    ++stats_.split_facet;
  } else if (zeros == 2) {
    int e[2], n = 0;
    for (int i = 0; i < 4; ++i) {
      if (i != zero[0] && i != zero[1]) e[n++] = i;
    }
    const auto made = tds_.split_edge(c, e[0], e[1], p);
    stats_.cells_created += made.size();
    stats_.cells_destroyed += made.size() / 2;
    ++stats_.split_edge;
  } else {
    recone(q, {c}, nullptr);  // the centre of a vertex: the old vertex is hidden
    ++stats_.inserted;
    ++stats_.flip_fallbacks;
    ++stats_.cavities;
    return;
  }
  state_[q] = State::kVertex;
  ++stats_.inserted;
  std::vector<Tds3::Facet> stack;
  auto push_star = [&](std::span<const CellId> cells) {
    for (const CellId n : cells) {
      const int ip = tds_.index_of(n, p);
      if (ip >= 0) stack.push_back({n, ip});
    }
  };
  push_star(tds_.incident_cells(p));
  bool left = false;
  while (!stack.empty()) {
    const auto [cell, i] = stack.back();
    stack.pop_back();
    if (!tds_.is_live(cell) || tds_.vertex(cell, i) != p) continue;
    const CellId d = tds_.neighbour(cell, i);
    if (!in_conflict(d, q)) continue;
    if (tds_.is_infinite(cell) || tds_.is_infinite(d)) {
      left = true;
      continue;
    }
    const VertexId t = tds_.vertex(d, tds_.mirror_index(cell, i));
    const auto& f = kFacetVertex[at(i)];
    const VertexId v[3] = {tds_.vertex(cell, f[0]), tds_.vertex(cell, f[1]),
                           tds_.vertex(cell, f[2])};
    Sign side[3];
    int positive = 0;
    bool degenerate = false;
    for (int k = 0; k < 3; ++k) {
      side[k] = kernel::orient3d(x, pos(t), pos(v[k]), pos(v[(k + 1) % 3]));
      positive += side[k] == Sign::kPositive;
      degenerate |= side[k] == Sign::kZero;
    }
    if (degenerate) {
      left = true;
      continue;
    }
    if (positive == 0) {
      const auto out = tds_.flip23(cell, i);
      push_star(out);
      ++stats_.flip23;
      stats_.cells_created += 3;
      stats_.cells_destroyed += 2;
    } else if (positive == 1) {
      int k = 0;
      while (side[k] != Sign::kPositive) ++k;
      const int ia = tds_.index_of(cell, v[k]), ib = tds_.index_of(cell, v[(k + 1) % 3]);
      if (tds_.edge_star(cell, ia, ib).size() == 3) {
        const auto out = tds_.flip32(cell, ia, ib);
        push_star(out);
        ++stats_.flip32;
        stats_.cells_created += 2;
        stats_.cells_destroyed += 3;
      } else {
        left = true;
      }
    } else {
      // The vertex shared by the two reflex edges k-1 and k is v[k].
      int k = 0;
      while (!(side[k] == Sign::kPositive && side[(k + 2) % 3] == Sign::kPositive)) ++k;
      const VertexId w = v[k];
      if (tds_.incident_cells(w).size() == 4) {
        const CellId out = tds_.flip41(cell, tds_.index_of(cell, w));
        state_[index_of(w)] = State::kRedundant;
        ++stats_.hidden_later;
        const CellId one[1] = {out};
        push_star(one);
        ++stats_.flip41;
        stats_.cells_created += 1;
        stats_.cells_destroyed += 4;
      } else {
        left = true;
      }
    }
  }
  if (left) {
    // Some link facet may still be non-regular: rebuild the star with the cavity if so.
    const std::vector<CellId> star = tds_.incident_cells(p);
    bool regular = true;
    for (const CellId n : star) {
      regular &= !in_conflict(tds_.neighbour(n, tds_.index_of(n, p)), q);
    }
    if (!regular) {
      recone(q, star, nullptr);
      ++stats_.flip_fallbacks;
    }
  }
  last_cell_ = tds_.incident_cell(p);
}

RegularTriangulation::WeightChange RegularTriangulation::raise_weight(std::uint32_t q,
                                                                      double weight,
                                                                      std::optional<CellId> hint) {
  if (dimension_ != 3)
    throw std::logic_error("raise_weight: the triangulation is not 3-dimensional");
  if (!(weight >= spheres_[q].w)) throw std::logic_error("raise_weight: lower a weight by undo()");
  WeightChange change;
  change.index = q;
  change.old_weight = spheres_[q].w;
  spheres_[q].w = weight;
  all_weights_zero_ &= weight == 0;
  const State before = state_[q];
  std::vector<CellId> seed;
  if (before == State::kVertex) {
    seed = tds_.incident_cells(vertex_of(q));
  } else {
    const CellId c = locate(q, hint);
    if (in_conflict(c, q)) seed.push_back(c);
  }
  if (seed.empty()) return change;  // still redundant: nothing changes
  recone(q, seed, &change);
  return change;
}

void RegularTriangulation::preview_weight(std::uint32_t q, double weight,
                                          const WeightPreview& look) {
  if (dimension_ != 3)
    throw std::logic_error("preview_weight: the triangulation is not 3-dimensional");
  if (state_[q] != State::kVertex) throw std::logic_error("preview_weight: not a vertex");
  if (!(weight >= spheres_[q].w)) throw std::logic_error("preview_weight: a lower weight");
  // The region as raise_weight grows it, with the weight in place meanwhile (the conflict
  // tests read it), put back whatever `look` does.
  struct Restore {
    RegularTriangulation& t;
    std::uint32_t q;
    double w;
    bool zero;
    ~Restore() {
      t.drop_region();
      t.spheres_[q].w = w;
      t.all_weights_zero_ = zero;
    }
  } restore{*this, q, spheres_[q].w, all_weights_zero_};
  spheres_[q].w = weight;
  all_weights_zero_ &= weight == 0;
  tds_.incident_cells(vertex_of(q), preview_seed_);
  grow_region(q, preview_seed_, nullptr);
  look(region_);
}

// The cells a change created are exactly the cells incident to its sphere once every later
// change is undone (the cone covers the sphere's whole star), so they are found by vertex,
// not by id (ids change when later changes are undone).
void RegularTriangulation::undo(const WeightChange& change) {
  if (change.created != 0) {
    const std::vector<CellId> now = tds_.incident_cells(vertex_of(change.index));
    if (now.size() != change.created) {
      throw std::logic_error("undo: changes must be undone in reverse order");
    }
    const std::vector<CellId> restored = tds_.replace(now, change.removed);
    // The next walk starts here, not at the first live slot (anywhere in space).
    if (!tds_.is_live(last_cell_) && !restored.empty()) last_cell_ = restored.front();
  }
  spheres_[change.index].w = change.old_weight;
  for (auto it = change.states.rbegin(); it != change.states.rend(); ++it)
    state_[it->first] = it->second;
  for (std::uint32_t k = 0; k < tds_.cell_slots() && !tds_.is_live(last_cell_); ++k)
    last_cell_ = CellId{k};
}

kernel::Orthosphere RegularTriangulation::orthosphere(CellId c) const {
  const auto& v = tds_.cell(c).v;
  return kernel::orthosphere(spheres_[index_of(v[0])], spheres_[index_of(v[1])],
                             spheres_[index_of(v[2])], spheres_[index_of(v[3])]);
}

RegularTriangulation::PowerEdge RegularTriangulation::power_edge(CellId c, int i) const {
  const CellId d = tds_.neighbour(c, i);
  PowerEdge e;
  const bool ci = tds_.is_infinite(c), di = tds_.is_infinite(d);
  if (!ci && !di) {
    e.from = orthosphere(c).centre;
    e.to = orthosphere(d).centre;
    return e;
  }
  // One side infinite: the ray leaves the finite cell's power vertex through the hull facet.
  const CellId finite = ci ? d : c, infinite = ci ? c : d;
  const int k = tds_.index_of(infinite, kInfiniteVertex);
  const auto& f = kFacetVertex[static_cast<std::size_t>(k)];
  const Point3& a = spheres_[index_of(tds_.vertex(infinite, f[0]))].p;
  const Point3& b = spheres_[index_of(tds_.vertex(infinite, f[1]))].p;
  const Point3& cc = spheres_[index_of(tds_.vertex(infinite, f[2]))].p;
  e.from = orthosphere(finite).centre;
  e.direction = cross(b - a, cc - a);  // the infinite vertex lies on the positive side: outward
  e.ray = true;
  return e;
}

std::vector<CellId> RegularTriangulation::incident_cells(std::uint32_t q) const {
  return tds_.incident_cells(vertex_of(q));
}

std::vector<Tds3::Facet> RegularTriangulation::incident_facets(std::uint32_t q) const {
  std::vector<Tds3::Facet> out;
  const VertexId v = vertex_of(q);
  for (const CellId c : tds_.incident_cells(v)) {
    const int iv = tds_.index_of(c, v);
    for (int i = 0; i < 4; ++i) {
      if (i == iv) continue;
      // Each facet through v is seen from two cells; keep the side with the smaller cell id.
      const CellId d = tds_.neighbour(c, i);
      if (c.value < d.value) out.push_back({c, i});
    }
  }
  return out;
}

std::vector<std::uint32_t> RegularTriangulation::adjacent_spheres(std::uint32_t q) const {
  std::vector<std::uint32_t> out;
  for (const VertexId w : tds_.adjacent_vertices(vertex_of(q))) {
    if (w != kInfiniteVertex && !is_virtual(w)) out.push_back(index_of(w));
  }
  return out;
}

RegularTriangulation::PowerCell RegularTriangulation::power_cell(std::uint32_t q) const {
  if (dimension_ != 3) throw std::logic_error("power_cell: the triangulation is not 3-dimensional");
  PowerCell pc;
  const VertexId v = vertex_of(q);
  const std::vector<CellId> cells = tds_.incident_cells(v);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> corner_of;  // cell id -> corner index
  for (const CellId c : cells) {
    if (tds_.is_infinite(c)) {
      pc.bounded = false;
      continue;
    }
    corner_of.emplace_back(c.value, static_cast<std::uint32_t>(pc.vertices.size()));
    pc.vertices.push_back(orthosphere(c).centre);
    pc.cells.push_back(c);
  }
  std::sort(corner_of.begin(), corner_of.end());
  auto corner = [&](CellId c) {
    return std::lower_bound(corner_of.begin(), corner_of.end(), std::make_pair(c.value, 0u))
        ->second;
  };
  for (const std::uint32_t u : adjacent_spheres(q)) {
    // A cell holding the edge (v, u), then the rotation around the edge.
    const VertexId w = vertex_of(u);
    CellId start = kNoCell;
    for (const CellId c : cells) {
      if (tds_.has_vertex(c, w)) {
        start = c;
        break;
      }
    }
    PowerFace face;
    face.neighbour = u;
    const auto star = tds_.edge_star(start, tds_.index_of(start, v), tds_.index_of(start, w));
    // Start the polygon after an infinite cell, if any, so an open polygon is in order.
    std::size_t first = 0;
    for (std::size_t k = 0; k < star.size(); ++k) {
      if (tds_.is_infinite(star[k])) {
        first = (k + 1) % star.size();
        face.bounded = false;
      }
    }
    for (std::size_t k = 0; k < star.size(); ++k) {
      const CellId c = star[(first + k) % star.size()];
      if (!tds_.is_infinite(c)) face.corners.push_back(corner(c));
    }
    pc.faces.push_back(std::move(face));
  }
  return pc;
}

std::vector<std::array<std::uint32_t, 4>> RegularTriangulation::finite_cells() const {
  std::vector<std::array<std::uint32_t, 4>> out;
  if (dimension_ < 3) return out;  // below 3D the cells hold virtual vertices, not spheres
  for (std::uint32_t k = 0; k < tds_.cell_slots(); ++k) {
    const CellId c{k};
    if (!tds_.is_live(c) || tds_.is_infinite(c)) continue;
    const auto& v = tds_.cell(c).v;
    out.push_back({index_of(v[0]), index_of(v[1]), index_of(v[2]), index_of(v[3])});
  }
  return out;
}

std::vector<std::vector<std::uint32_t>> RegularTriangulation::finite_simplices() const {
  std::vector<std::vector<std::uint32_t>> out;
  for (std::uint32_t k = 0; k < tds_.cell_slots(); ++k) {
    const CellId c{k};
    if (!tds_.is_live(c) || tds_.is_infinite(c)) continue;
    std::vector<std::uint32_t> simplex;
    for (const VertexId v : tds_.cell(c).v) {
      if (!is_virtual(v)) simplex.push_back(index_of(v));
    }
    std::sort(simplex.begin(), simplex.end());
    out.push_back(simplex);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());  // 2^(3-k) copies in the join
  return out;
}

std::size_t RegularTriangulation::redundant_count() const {
  return static_cast<std::size_t>(std::count(state_.begin(), state_.end(), State::kRedundant));
}

std::size_t RegularTriangulation::bytes() const {
  return tds_.bytes() + spheres_.capacity() * sizeof(WeightedPoint) + state_.capacity() +
         (region_.capacity() + created_.capacity() + left_.capacity()) * sizeof(CellId) +
         touched_.capacity() * sizeof(VertexId);
}

bool RegularTriangulation::is_valid(std::string* why) const {
  auto bad = [&](const std::string& what) {
    if (why) *why = what;
    return false;
  };
  std::string tds_why;
  if (!tds_.is_valid(&tds_why)) return bad("combinatorics: " + tds_why);
  if (dimension_ < 0) {
    for (std::uint32_t i = 0; i < state_.size(); ++i) {
      if (state_[i] != State::kPending)
        return bad("sphere " + std::to_string(i) + " placed without cells");
    }
    return true;
  }
  if (dimension_ < 3) return flat_is_valid(why);
  for (std::uint32_t k = 0; k < tds_.cell_slots(); ++k) {
    const CellId c{k};
    if (!tds_.is_live(c)) continue;
    const auto& v = tds_.cell(c).v;
    if (!tds_.is_infinite(c) &&
        kernel::orient3d(spheres_[index_of(v[0])].p, spheres_[index_of(v[1])].p,
                         spheres_[index_of(v[2])].p,
                         spheres_[index_of(v[3])].p) != Sign::kPositive) {
      return bad("cell " + std::to_string(k) + " is not positively oriented");
    }
    for (int i = 0; i < 4; ++i) {
      const CellId d = tds_.neighbour(c, i);
      const VertexId apex = tds_.vertex(d, tds_.mirror_index(c, i));
      if (apex == kInfiniteVertex) continue;
      if (in_conflict(c, index_of(apex))) {
        return bad("facet " + std::to_string(i) + " of cell " + std::to_string(k) +
                   " is not locally regular (sphere " + std::to_string(index_of(apex)) + ")");
      }
    }
  }
  for (std::uint32_t q = 0; q < state_.size(); ++q) {
    if (state_[q] == State::kPending) return bad("sphere " + std::to_string(q) + " still pending");
    if (state_[q] == State::kVertex) {
      if (tds_.incident_cell(vertex_of(q)) == kNoCell)
        return bad("vertex " + std::to_string(q) + " has no cell");
      continue;
    }
    if (tds_.incident_cell(vertex_of(q)) != kNoCell)
      return bad("redundant sphere " + std::to_string(q) + " has cells");
    // Truly redundant: the cell whose closure holds the centre (found by walking; the centre
    // is inside the hull of the vertices) does not conflict with the sphere. Conflict is the
    // same for every cell whose closure holds the centre (the perturbed lifted value depends
    // only on the smallest face holding it), so one cell decides.
    std::uint64_t rng = 0x12345678u + q;
    CellId start = roots_[0];
    for (std::uint32_t k = 0; !tds_.is_live(start) && k < tds_.cell_slots(); ++k) start = CellId{k};
    const CellId c = walk_from(q, start, rng, nullptr);
    if (tds_.is_infinite(c))
      return bad("redundant sphere " + std::to_string(q) + " lies outside the hull");
    if (in_conflict(c, q))
      return bad("redundant sphere " + std::to_string(q) + " conflicts with a cell");
  }
  return true;
}

// Validity below dimension 3: every facet locally regular (its opposite apex, if a sphere,
// does not conflict), the finite triangles consistently oriented in the plane (dimension 2),
// the edges joining consecutive vertices along the line (dimension 1), and redundancy exact
// (a redundant sphere lies in the flat and conflicts with no cell; a vertex has cells).
bool RegularTriangulation::flat_is_valid(std::string* why) const {
  auto bad = [&](const std::string& what) {
    if (why) *why = what;
    return false;
  };
  int orientation = 0;
  for (std::uint32_t k = 0; k < tds_.cell_slots(); ++k) {
    const CellId c{k};
    if (!tds_.is_live(c)) continue;
    for (int i = 0; i < 4; ++i) {
      const VertexId apex = tds_.vertex(tds_.neighbour(c, i), tds_.mirror_index(c, i));
      if (is_virtual(apex) || apex == kInfiniteVertex) continue;
      if (in_conflict(c, index_of(apex))) {
        return bad("facet " + std::to_string(i) + " of cell " + std::to_string(k) +
                   " is not locally regular");
      }
    }
    if (dimension_ == 2 && !tds_.is_infinite(c)) {
      // The facet opposite the virtual vertex of pair 3 is the triangle; T3 and B3 see it
      // from opposite sides.
      int j = tds_.index_of(c, VertexId{5}), sign = 1;
      if (j < 0) {
        j = tds_.index_of(c, VertexId{6});
        sign = -1;
      }
      const auto& f = kFacetVertex[at(j)];
      const Sign o = kernel::orient2d(spheres_[index_of(tds_.vertex(c, f[0]))].p,
                                      spheres_[index_of(tds_.vertex(c, f[1]))].p,
                                      spheres_[index_of(tds_.vertex(c, f[2]))].p, plane_drop_);
      if (o == Sign::kZero) return bad("cell " + std::to_string(k) + ": a flat triangle");
      const int s = sign * to_int(o);
      if (orientation == 0) orientation = s;
      if (s != orientation) return bad("cell " + std::to_string(k) + ": a triangle folded over");
    }
  }
  if (dimension_ == 1) {
    std::vector<std::pair<double, std::uint32_t>> along;
    for (std::uint32_t q = 0; q < state_.size(); ++q) {
      if (state_[q] == State::kVertex) along.emplace_back(spheres_[q].p[line_axis_], q);
    }
    std::sort(along.begin(), along.end());
    std::vector<std::vector<std::uint32_t>> expected;
    for (std::size_t i = 0; i + 1 < along.size(); ++i) {
      std::vector<std::uint32_t> e = {along[i].second, along[i + 1].second};
      std::sort(e.begin(), e.end());
      expected.push_back(e);
    }
    std::sort(expected.begin(), expected.end());
    if (finite_simplices() != expected) return bad("the edges do not join consecutive vertices");
  }
  for (std::uint32_t q = 0; q < state_.size(); ++q) {
    const bool has_cell = tds_.incident_cell(vertex_of(q)) != kNoCell;
    if (state_[q] == State::kPending) return bad("sphere " + std::to_string(q) + " still pending");
    if (state_[q] == State::kVertex) {
      if (!has_cell) return bad("vertex " + std::to_string(q) + " has no cell");
      continue;
    }
    if (has_cell) return bad("redundant sphere " + std::to_string(q) + " has cells");
    if (!in_flat(q)) return bad("redundant sphere " + std::to_string(q) + " off the flat");
    for (std::uint32_t k = 0; k < tds_.cell_slots(); ++k) {
      if (tds_.is_live(CellId{k}) && in_conflict(CellId{k}, q)) {
        return bad("redundant sphere " + std::to_string(q) + " conflicts with a cell");
      }
    }
  }
  return true;
}

}  // namespace skinmesh::delaunay
