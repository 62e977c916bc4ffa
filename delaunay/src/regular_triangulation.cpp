// SPDX-License-Identifier: MIT
// Incremental regular triangulation; the method and its references are in the header.
#include "skinmesh/delaunay/regular_triangulation.hpp"

#include <algorithm>
#include <array>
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
    const std::uint32_t index = base + k;
    if (dimension_ < 3) {
      pending_.push_back(index);
      start_3d();
    } else {
      insert_3d(index, std::nullopt);
    }
  }
  release_scratch();
}

void RegularTriangulation::release_scratch() {
  visit_ = {};
  epoch_ = 0;
  region_ = {};
  created_ = {};
  touched_ = {};
  tds_.shrink_to_fit();
}

std::uint32_t RegularTriangulation::insert(const WeightedPoint& sphere,
                                           std::optional<CellId> hint) {
  const auto index = static_cast<std::uint32_t>(spheres_.size());
  all_weights_zero_ &= sphere.w == 0;
  spheres_.push_back(sphere);
  state_.push_back(State::kPending);
  tds_.add_vertex();
  if (dimension_ < 3) {
    pending_.push_back(index);
    start_3d();
  } else {
    insert_3d(index, hint);
  }
  return index;
}

// The first cells: four pending spheres with affinely independent centres, the finite cell on
// them and the four infinite cells on its facets; then the other pending spheres.
bool RegularTriangulation::start_3d() {
  const auto& P = pending_;
  if (P.size() < 4) return false;
  const Point3& a = spheres_[P[0]].p;
  std::size_t ib = 0, ic = 0, id = 0;
  for (std::size_t k = 1; k < P.size() && ib == 0; ++k) {
    if (spheres_[P[k]].p != a) ib = k;
  }
  if (ib == 0) return false;
  const Point3& b = spheres_[P[ib]].p;
  for (std::size_t k = 1; k < P.size() && ic == 0; ++k) {
    const Point3& c = spheres_[P[k]].p;
    if (kernel::orient2d(a, b, c, kernel::Axis::kX) != Sign::kZero ||
        kernel::orient2d(a, b, c, kernel::Axis::kY) != Sign::kZero ||
        kernel::orient2d(a, b, c, kernel::Axis::kZ) != Sign::kZero) {
      ic = k;
    }
  }
  if (ic == 0) return false;
  const Point3& c = spheres_[P[ic]].p;
  Sign o = Sign::kZero;
  for (std::size_t k = 1; k < P.size() && id == 0; ++k) {
    o = kernel::orient3d(a, b, c, spheres_[P[k]].p);
    if (o != Sign::kZero) id = k;
  }
  if (id == 0) return false;

  std::array<VertexId, 4> f = {vertex_of(P[0]), vertex_of(P[ib]), vertex_of(P[ic]),
                               vertex_of(P[id])};
  if (o == Sign::kNegative) std::swap(f[0], f[1]);
  const CellId finite = tds_.create_cell(f);
  std::array<CellId, 4> inf;
  for (int i = 0; i < 4; ++i) {
    // Replace v_i by the infinite vertex and reverse the facet: the infinite vertex then lies
    // on the positive side of the hull facet, outside.
    std::array<VertexId, 4> v = f;
    v[at(i)] = kInfiniteVertex;
    std::swap(v[at(kFacetVertex[at(i)][0])], v[at(kFacetVertex[at(i)][1])]);
    inf[at(i)] = tds_.create_cell(v);
    tds_.link(finite, i, inf[at(i)], i);
  }
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) {
      const CellId ci = inf[at(i)], cj = inf[at(j)];
      tds_.link(ci, tds_.index_of(ci, f[at(j)]), cj, tds_.index_of(cj, f[at(i)]));
    }
  }
  roots_ = {finite, inf[0], inf[1], inf[2], inf[3]};
  last_cell_ = finite;
  dimension_ = 3;
  const std::array<std::size_t, 4> used = {0, ib, ic, id};
  for (const std::size_t k : used) state_[P[k]] = State::kVertex;
  stats_.inserted += 4;
  stats_.cells_created += 5;
  std::vector<std::uint32_t> rest;
  for (std::size_t k = 0; k < P.size(); ++k) {
    if (std::find(used.begin(), used.end(), k) == used.end()) rest.push_back(P[k]);
  }
  pending_.clear();
  for (const std::uint32_t index : rest) insert_3d(index, std::nullopt);
  return true;
}

bool RegularTriangulation::in_conflict(CellId c, std::uint32_t q) const {
  const Tds3::Cell& cell = tds_.cell(c);
  const int inf = tds_.index_of(c, kInfiniteVertex);
  const WeightedPoint& s = spheres_[q];
  if (inf < 0) {
    const std::array<std::uint32_t, 4> i = {index_of(cell.v[0]), index_of(cell.v[1]),
                                            index_of(cell.v[2]), index_of(cell.v[3])};
    const std::array<PerturbationKey, 5> keys = {i[0], i[1], i[2], i[3], q};
    if (all_weights_zero_) {
      // The zero-weight case on the cheaper in-sphere polynomial: the same sign, perturbation
      // included (insphere_sos is power_test_sos with zero weights).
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

bool RegularTriangulation::contains_closure(CellId c, std::uint32_t q) const {
  const Tds3::Cell& cell = tds_.cell(c);
  const Point3& p = spheres_[q].p;
  for (int i = 0; i < 4; ++i) {
    const auto& f = kFacetVertex[at(i)];
    if (kernel::orient3d(spheres_[index_of(cell.v[at(f[0])])].p,
                         spheres_[index_of(cell.v[at(f[1])])].p,
                         spheres_[index_of(cell.v[at(f[2])])].p, p) == Sign::kNegative) {
      return false;
    }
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
    const Tds3::Cell& cell = tds_.cell(c);
    const int start = static_cast<int>(next_random(rng) & 3u);
    bool moved = false;
    for (int k = 0; k < 4 && !moved; ++k) {
      const int i = (start + k) & 3;
      const CellId next = tds_.neighbour(c, i);
      if (next == previous) continue;
      const auto& f = kFacetVertex[at(i)];
      if (kernel::orient3d(spheres_[index_of(cell.v[at(f[0])])].p,
                           spheres_[index_of(cell.v[at(f[1])])].p,
                           spheres_[index_of(cell.v[at(f[2])])].p, p) == Sign::kNegative) {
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
    const Tds3::Cell& cell = tds_.cell(x);
    const auto& f = kFacetVertex[at(inf)];
    return kernel::orient3d(spheres_[index_of(cell.v[at(f[0])])].p,
                            spheres_[index_of(cell.v[at(f[1])])].p,
                            spheres_[index_of(cell.v[at(f[2])])].p, p) == Sign::kPositive;
  };
  CellId c = roots_[0];
  for (const CellId r : roots_) {
    if (qualifies(r)) {
      c = r;
      break;
    }
  }
  while (!tds_.is_live(c)) {
    ++stats_.dag_steps;
    const auto kids = tds_.children(c);
    CellId next = kids.front();
    for (const CellId k : kids) {
      if (qualifies(k)) {
        next = k;
        break;
      }
    }
    c = next;
  }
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
  if (!in_conflict(c, q)) {
    // A centre on the hull's boundary may conflict with a neighbouring hull cell instead; look
    // among the infinite cells around before calling the sphere redundant.
    bool found = false;
    if (tds_.is_infinite(c)) {
      std::vector<CellId> seen = {c};
      for (std::size_t k = 0; k < seen.size() && !found; ++k) {
        for (int i = 0; i < 4; ++i) {
          const CellId d = tds_.neighbour(seen[k], i);
          if (!tds_.is_infinite(d) || std::find(seen.begin(), seen.end(), d) != seen.end())
            continue;
          if (in_conflict(d, q)) {
            c = d;
            found = true;
            break;
          }
          seen.push_back(d);
        }
      }
    }
    if (!found) {
      state_[q] = State::kRedundant;
      ++stats_.redundant_on_arrival;
      return;
    }
  }
  // The conflict region, by breadth-first search from c (each cell tested once: marks 2e for
  // "in the region", 2e + 1 for "tested, not in conflict" in epoch e).
  if (visit_.size() < tds_.cell_slots())
    visit_.resize(tds_.cell_slots() + tds_.cell_slots() / 2 + 16, 0);
  if (epoch_ >= 0x7ffffffeu) {
    std::fill(visit_.begin(), visit_.end(), 0);
    epoch_ = 0;
  }
  ++epoch_;
  const std::uint32_t in = 2 * epoch_, out = 2 * epoch_ + 1;
  region_.clear();
  region_.push_back(c);
  visit_[c.value] = in;
  for (std::size_t k = 0; k < region_.size(); ++k) {
    const CellId r = region_[k];
    for (int i = 0; i < 4; ++i) {
      const CellId d = tds_.neighbour(r, i);
      if (visit_[d.value] == in || visit_[d.value] == out) continue;
      if (in_conflict(d, q)) {
        visit_[d.value] = in;
        region_.push_back(d);
      } else {
        visit_[d.value] = out;
      }
    }
  }
  touched_.clear();
  for (const CellId r : region_) {
    for (const VertexId t : tds_.cell(r).v) touched_.push_back(t);
  }
  tds_.cone(region_, vertex_of(q), created_);
  stats_.cells_created += created_.size();
  stats_.cells_destroyed += region_.size();
  state_[q] = State::kVertex;
  ++stats_.inserted;
  for (const VertexId t : touched_) {
    if (t != kInfiniteVertex && tds_.incident_cell(t) == kNoCell &&
        state_[index_of(t)] == State::kVertex) {
      state_[index_of(t)] = State::kRedundant;
      ++stats_.hidden_later;
    }
  }
  last_cell_ = created_.front();
}

std::vector<std::array<std::uint32_t, 4>> RegularTriangulation::finite_cells() const {
  std::vector<std::array<std::uint32_t, 4>> out;
  for (std::uint32_t k = 0; k < tds_.cell_slots(); ++k) {
    const CellId c{k};
    if (!tds_.is_live(c) || tds_.is_infinite(c)) continue;
    const auto& v = tds_.cell(c).v;
    out.push_back({index_of(v[0]), index_of(v[1]), index_of(v[2]), index_of(v[3])});
  }
  return out;
}

std::size_t RegularTriangulation::redundant_count() const {
  return static_cast<std::size_t>(std::count(state_.begin(), state_.end(), State::kRedundant));
}

std::size_t RegularTriangulation::bytes() const {
  return tds_.bytes() + spheres_.capacity() * sizeof(WeightedPoint) + state_.capacity() +
         pending_.capacity() * sizeof(std::uint32_t) + visit_.capacity() * sizeof(std::uint32_t) +
         (region_.capacity() + created_.capacity()) * sizeof(CellId) +
         touched_.capacity() * sizeof(VertexId);
}

bool RegularTriangulation::is_valid(std::string* why) const {
  auto bad = [&](const std::string& what) {
    if (why) *why = what;
    return false;
  };
  std::string tds_why;
  if (!tds_.is_valid(&tds_why)) return bad("combinatorics: " + tds_why);
  if (dimension_ < 3) {
    for (std::uint32_t i = 0; i < state_.size(); ++i) {
      if (state_[i] != State::kPending)
        return bad("sphere " + std::to_string(i) + " placed without cells");
    }
    return true;
  }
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

}  // namespace skinmesh::delaunay
