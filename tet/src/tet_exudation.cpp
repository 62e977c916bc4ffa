// SPDX-License-Identifier: MIT
// Steps 3 and 4 of tet_mesher.hpp: sliver exudation by pumping (thesis Algorithms 5.2 and
// 5.3; Cheng et al., "Sliver exudation", 2000) and the random insertions near the slivers
// left (Li and Teng, SODA 2001).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "skinmesh/kernel/constructions.hpp"
#include "volume_state.hpp"

namespace skinmesh::tet::detail {
namespace {

// The angle steps 3 and 4 work to: every tetrahedron whose least dihedral angle is below it
// is treated as a sliver there (the report counts slivers by the sliver angle alone).
double target_angle(const VolumeState& s) {
  return std::max(s.options.sliver_angle_deg, s.options.improve_angle_deg);
}

// What a star is worth: fewer skinny cells first, then a larger least dihedral angle.
struct StarScore {
  std::size_t skinny = 0;
  std::size_t slivers = 0;
  double min_dihedral = 180;
  bool better_than(const StarScore& o) const {
    if (skinny != o.skinny) return skinny < o.skinny;
    return min_dihedral > o.min_dihedral;
  }
  // One cell of the star, of this shape.
  void add(const VolumeState& s, double ratio, const DihedralRange& d) {
    if (ratio > s.options.ratio) {
      ++skinny;
    } else if (d.min_deg < target_angle(s)) {
      ++slivers;
    }
    min_dihedral = std::min(min_dihedral, d.min_deg);
  }
};

StarScore score_cells(const VolumeState& s, std::span<const CellId> cells) {
  StarScore score;
  for (const CellId c : cells) {
    if (s.dt.tds().is_infinite(c)) continue;
    score.add(s, s.radius_edge(c), s.dihedrals(c));
  }
  return score;
}

bool is_sliver(const VolumeState& s, CellId c) {
  return !(s.radius_edge(c) > s.options.ratio) &&
         s.dihedrals(c).min_deg < s.options.sliver_angle_deg;
}

// Below the target angle and not skinny: what steps 3 and 4 act on.
bool is_poor(const VolumeState& s, CellId c) {
  return !(s.radius_edge(c) > s.options.ratio) && s.dihedrals(c).min_deg < target_angle(s);
}

// What step 4 acts on: the poor cells, and the skinny ones Algorithm 5.1 left because their
// circumcentre lies in the protecting region (its guarantee is Thm. 5.3.1's bound; the
// clean-up's point is one accepted only with a good star, so it cannot cascade).
bool needs_cleanup(const VolumeState& s, CellId c) {
  return s.radius_edge(c) > s.options.ratio || is_poor(s, c);
}

// A cell remembered across changes: its vertices, and the slot it had (a cell an undo
// brings back may have another).
struct CellRef {
  CellId slot;
  std::array<VertexId, 4> v;
};
CellRef ref_of(const Tds3& tds, CellId c) { return {c, tds.cell(c).v}; }

// The live cell with the remembered vertices (its slot updated), or kNoCell.
CellId find_cell(const Tds3& tds, CellRef& ref) {
  const auto& v = ref.v;
  const auto has_all = [&](CellId c) {
    return tds.has_vertex(c, v[0]) && tds.has_vertex(c, v[1]) && tds.has_vertex(c, v[2]) &&
           tds.has_vertex(c, v[3]);
  };
  if (tds.is_live(ref.slot) && has_all(ref.slot)) return ref.slot;
  if (tds.incident_cell(v[0]) == delaunay::kNoCell) return delaunay::kNoCell;
  for (const CellId c : tds.incident_cells(v[0])) {
    if (has_all(c)) {
      ref.slot = c;
      return c;
    }
  }
  return delaunay::kNoCell;
}

// The orthosphere of a finite cell by its closed form on the offsets from the first corner
// (the kernel's scaled construction only when that overflows): the critical weights only
// order the weight raises, whose flips the exact tests decide.
kernel::Orthosphere orthosphere_of(const RegularTriangulation& dt, CellId c) {
  const auto& v = dt.tds().cell(c).v;
  const WeightedPoint& a = dt.sphere(RegularTriangulation::index_of(v[0]));
  const WeightedPoint& b = dt.sphere(RegularTriangulation::index_of(v[1]));
  const WeightedPoint& e = dt.sphere(RegularTriangulation::index_of(v[2]));
  const WeightedPoint& f = dt.sphere(RegularTriangulation::index_of(v[3]));
  // 2 (p_i - a).(o - a) = |p_i - a|^2 - (w_i - w_a) for the other three corners.
  const Vec3 u = b.p - a.p, s = e.p - a.p, t = f.p - a.p;
  const Vec3 st = cross(s, t), tu = cross(t, u), us = cross(u, s);
  const double det = 2 * dot(u, st);
  const Vec3 n = (squared_norm(u) - (b.w - a.w)) * st + (squared_norm(s) - (e.w - a.w)) * tu +
                 (squared_norm(t) - (f.w - a.w)) * us;
  const Vec3 offset = n / det;
  const Point3 o = a.p + offset;
  if (!std::isfinite(o.x) || !std::isfinite(o.y) || !std::isfinite(o.z)) return dt.orthosphere(c);
  return {o, squared_norm(offset) - a.w};
}

// A clean-up point replacing more cells is no local repair (its star would be large and
// seldom good), and its undo is costly.
constexpr std::size_t kMostReplaced = 160;
// At most this many circumcentres follow a clean-up point (see clean_up).
constexpr int kLocalRefinement = 6;
// A poor star is kept in the late rounds only this much (degrees) above the cell it removes.
constexpr double kLeastGain = 0.1;
// From this round on the last resort (see clean_up) is tried without waiting for an idle round.
constexpr int kLastResortRound = 3;

// Algorithm 5.3 for sphere x: walk the critical weights upwards, keep the best star.
//
// Each step is previewed (RegularTriangulation::preview_weight: the cells the raise would
// replace and the cone it would make, nothing changed), and only the best weight is raised
// to at the end. The regular triangulation for given weights is unique, so the star at each
// weight is the one the raises step by step made; the walk did a raise and its undo per step
// (most steps are past the best), and pumping spent most of its time there.
constexpr std::size_t kPatience = 8;
// What the pumps reuse: the star's link, and a stamp per sphere (the corners a previewed star
// keeps carry the step's stamp).
struct PumpScratch {
  std::vector<Tds3::Facet> link;
  std::vector<std::uint32_t> stamp;
  std::uint32_t step = 0;
};
void pump(VolumeState& s, std::uint32_t x, PumpScratch& scratch) {
  RegularTriangulation& dt = s.dt;
  const Tds3& tds = dt.tds();
  const VertexId vx = RegularTriangulation::vertex_of(x);
  const Point3 px = dt.sphere(x).p;
  // N(x): the distance to the nearest other vertex (a nearest vertex is adjacent in the
  // Delaunay triangulation; with the small weights of pumping we take the adjacent ones), read
  // off the star's corners (each met several times; the minimum is the same).
  const std::vector<CellId> star = tds.incident_cells(vx);
  double nearest = std::numeric_limits<double>::infinity();
  for (const CellId c : star) {
    for (const VertexId v : tds.cell(c).v) {
      if (v == vx || !s.is_finite_sphere_vertex(v)) continue;
      nearest = std::min(nearest, squared_distance(px, s.point(v)));
    }
  }
  const double omega = s.options.pump_omega;
  double cap = omega * omega * nearest;
  // No weight may bring x's sphere closer than orthogonal to a protecting sphere: then the
  // protecting sphere stays orthogonal to its three vertices and further than orthogonal
  // from every other sphere, and its triangle stays regular (§5.3.3).
  cap = std::min(cap, 0.999 * s.protecting.least_power(px, cap));
  const double w0 = dt.sphere(x).w;
  if (!(cap > w0)) return;

  const StarScore start = score_cells(s, star);
  StarScore best = start;
  double best_weight = w0;
  std::size_t steps = 0, best_steps = 0;
  // The star at the current weight as its link: each facet (a cell of the triangulation as it
  // is, and the index of its corner opposite the facet) is the one opposite x in a star cell.
  std::vector<Tds3::Facet>& link = scratch.link;
  link.clear();
  for (const CellId c : star) link.push_back({c, tds.index_of(c, vx)});
  std::vector<std::uint32_t>& stamp = scratch.stamp;
  if (stamp.size() < dt.size()) stamp.resize(dt.size(), 0);
  double w = w0;
  for (int step = 0; step < 64; ++step) {
    // The critical weights: for each link facet not protected, the weight at which x's sphere
    // is orthogonal to the orthosphere of the cell across it.
    double next = std::numeric_limits<double>::infinity();
    for (const Tds3::Facet& f : link) {
      const CellId d = tds.neighbour(f.cell, f.index);
      if (tds.is_infinite(d)) continue;
      const auto& fv = delaunay::kFacetVertex[static_cast<std::size_t>(f.index)];
      int on_boundary = 0;
      for (std::size_t k = 0; k < 3; ++k) {
        const VertexId u = tds.vertex(f.cell, fv[k]);
        on_boundary += s.is_finite_sphere_vertex(u) &&
                       s.kind[RegularTriangulation::index_of(u)] != VertexKind::kInterior;
      }
      if (on_boundary == 3 && s.protected_facets.count(facet_key_of(tds, f.cell, f.index)))
        continue;  // (a protected facet has three surface corners; x is interior)
      const kernel::Orthosphere o = orthosphere_of(dt, d);
      const double critical = squared_distance(px, o.centre) - o.weight;
      if (critical > w && critical < next) next = critical;
    }
    if (!(next < cap)) break;
    // Just past the critical weight, so that the exact test sees the flip.
    w = std::min(cap, next + std::max(next * 1e-9, 1e-300));
    ++s.stats.pump_flips;
    // The raise to w, previewed: refused when it would hide a sphere or join regions (remove
    // a protected facet); else the star it would make, scored as score_cells() scores cells
    // (the same corners in the same order, so the same figures).
    bool refused = false;
    StarScore now;
    dt.preview_weight(x, w, [&](std::span<const CellId> region) {
      std::uint32_t home = kNoRegion;
      for (const CellId c : region) {
        if (tds.is_infinite(c)) continue;
        if (home == kNoRegion) home = s.region_of(c);
        if (s.region_of(c) != home) {
          refused = true;
          return;
        }
      }
      link.assign(dt.conflict_boundary().begin(), dt.conflict_boundary().end());
      if (++scratch.step == 0) {  // (the stamps wrapped: start again)
        std::fill(stamp.begin(), stamp.end(), 0);
        scratch.step = 1;
      }
      const std::uint32_t mark = scratch.step;
      for (const Tds3::Facet& f : link) {
        std::array<VertexId, 4> v = tds.cell(f.cell).v;
        v[static_cast<std::size_t>(f.index)] = vx;
        bool finite = true;
        for (const VertexId u : v) {
          if (s.is_finite_sphere_vertex(u)) {
            stamp[RegularTriangulation::index_of(u)] = mark;
          } else {
            finite = false;
          }
        }
        if (!finite) continue;
        const Point3 a = s.point(v[0]), b = s.point(v[1]), c = s.point(v[2]), d = s.point(v[3]);
        now.add(s, radius_edge_ratio(a, b, c, d), dihedral_range_deg(a, b, c, d));
      }
      // A corner of the region that no new cell has would be hidden.
      for (const CellId c : region) {
        for (const VertexId u : tds.cell(c).v) {
          if (s.is_finite_sphere_vertex(u) && stamp[RegularTriangulation::index_of(u)] != mark) {
            refused = true;
            return;
          }
        }
      }
    });
    if (refused) break;
    ++steps;
    if (now.better_than(best)) {
      best = now;
      best_weight = w;
      best_steps = steps;
    }
    // Algorithm 5.3 walks every critical weight below the cap; past a few flips without a
    // better star the weight is large and the best seldom changes (a bound on the work).
    if (steps - best_steps >= kPatience) break;
  }
  if (best_steps == 0) return;
  const auto change = dt.raise_weight(x, best_weight);
  bool hid = false;
  for (const auto& st : change.states)
    if (st.first != x) hid = true;
  if (hid || s.keeper.broke)
    throw std::logic_error("pumping: a weight raise did what its preview did not");
}

}  // namespace

void count_refined_slivers(VolumeState& s) {
  for (const CellId c : s.meshed_cells()) {
    if (!is_sliver(s, c)) continue;
    ++s.stats.slivers_refined;
    if (s.boundary_corners(c) == 4) ++s.stats.slivers_surface;
  }
}

void exude(VolumeState& s, bool first) {
  const Tds3& tds = s.dt.tds();
  // Algorithm 5.2 pumps the vertices of the slivers; the cells between the sliver angle and
  // the improve angle are left to the clean-up, whose points cost less than the pumping of
  // all their corners (on crambin, a quarter of the weight changes for the same final angle).
  // The later passes take every poor cell the clean-up left: they are few.
  const auto wanted = [&](CellId c) { return first ? is_sliver(s, c) : is_poor(s, c); };
  std::vector<CellRef> slivers;
  for (const CellId c : s.meshed_cells())
    if (wanted(c)) slivers.push_back(ref_of(tds, c));
  if (!s.options.exude) return;
  std::vector<bool> pumped(s.dt.size(), false);
  PumpScratch scratch;
  for (CellRef& ref : slivers) {
    const CellId c = find_cell(tds, ref);
    if (c == delaunay::kNoCell || !wanted(c)) continue;  // gone already
    for (const VertexId u : ref.v) {
      const std::uint32_t x = RegularTriangulation::index_of(u);
      // Algorithm 5.2: interior vertices.
      if (s.kind[x] != VertexKind::kInterior || pumped[x]) continue;
      pumped[x] = true;
      s.keeper.remember = true;
      pump(s, x, scratch);
      s.keeper.remember = false;
      s.keeper.forget();
    }
  }
  if (!first) return;
  std::size_t left = 0;
  for (const CellId c : s.meshed_cells())
    if (is_sliver(s, c)) ++left;
  s.stats.slivers_after_pumping = left;
}

std::size_t poor_cells(const VolumeState& s) {
  std::size_t n = 0;
  for (const CellId c : s.meshed_cells()) n += needs_cleanup(s, c);
  return n;
}

namespace {

// A clean-up trial: points inserted one by one with weight 0 (each first inserted hidden, so
// that its weight raise is a record undo() reverses), kept or undone together.
class Trial {
 public:
  std::vector<std::uint32_t> points;

  Trial(VolumeState& s, double hidden) : s_(s), hidden_(hidden) {}

  // What inserting q with weight 0 would make, seen from its conflict region before anything
  // changes (the probe: insert_unless, always vetoed, with the perturbation key q will have):
  // nothing (refused) when the region reaches beyond the hull (whose cells conflict with a
  // point beyond them whatever its weight: hidden, it would enter as a vertex), into another
  // region than `home` (a protected facet would go), or past a local repair; else the score of
  // the star it would have, the cone from q over the region's boundary, whose cells are
  // measured on their corners. A star too near a pumped vertex counts as skinny.
  //
  // `good_only`: the caller keeps only a good star (no skinny cell, none poor), so the first
  // bad cell refuses the point and the rest are not measured (a point accepted so has no
  // skinny or poor cell in its score). Without it only the region is judged: the callers that
  // insert whatever the star (the late rounds) measure the star after the insertion, and the
  // score is not computed.
  std::optional<StarScore> predict(const Point3& q, CellId hint, std::uint32_t home,
                                   bool good_only, double w = 0) {
    const RegularTriangulation& dt = s_.dt;
    const Tds3& tds = dt.tds();
    std::optional<StarScore> out;
    (void)s_.dt.insert_unless({q, w}, hint, [&](std::span<const CellId> region, std::uint32_t) {
      if (region.size() > kMostReplaced) return true;
      for (const CellId x : region)
        if (tds.is_infinite(x) || s_.region_of(x) != home) return true;
      if (!good_only) {
        out = StarScore{};
        return true;
      }
      // The star's cells, one per facet of the region's boundary (the triangulation's own
      // list: the outcome is the same in any order, a refusal at any bad cell or the least
      // angle of all).
      StarScore score;
      for (const Tds3::Facet& b : dt.conflict_boundary()) {
        const auto& f = delaunay::kFacetVertex[static_cast<std::size_t>(b.index)];
        Point3 p[3];
        for (std::size_t k = 0; k < 3; ++k) {
          const VertexId u = tds.vertex(b.cell, f[k]);
          p[k] = s_.point(u);
          // Pumping chose w_x <= (omega N(x))^2 with the points of its time; a later point
          // may come nearer, but never so near that Cheng et al.'s limit omega < 1/2 breaks
          // on the final points: no new point within 2 sqrt(w_x) of a pumped vertex x, so
          // w_x < (N(x)/2)^2 still and any two spheres (the new one's too, pumped to its own
          // bound) stay disjoint. A star that near counts as skinny.
          const double wu = dt.sphere(RegularTriangulation::index_of(u)).w;
          if (wu > 0 && !(0.25 * squared_distance(q, p[k]) > wu)) return true;
        }
        if (radius_edge_ratio(q, p[0], p[1], p[2]) > s_.options.ratio) return true;
        const double least = min_dihedral_deg(q, p[0], p[1], p[2]);
        if (least < target_angle(s_)) return true;
        score.min_dihedral = std::min(score.min_dihedral, least);
      }
      out = score;
      return true;
    });
    return out;
  }

  // The weight that lets q replace the cell of orthosphere `own` (near `hint`) without
  // reaching into another region than `home`, when weight 0 would: a little below the least
  // power distance from q to the orthospheres of the other region's cells its weight-0
  // conflict region holds, if that is above the power distance to `own` (so that q still
  // conflicts with the cell); else nothing. A lower weight only shrinks the conflict region
  // (the cells whose orthosphere is closer than orthogonal to q's sphere), so the other
  // region's cells all leave it.
  std::optional<double> weight_within(const Point3& q, CellId hint, std::uint32_t home,
                                      const kernel::Orthosphere& own) {
    const RegularTriangulation& dt = s_.dt;
    const Tds3& tds = dt.tds();
    const auto power = [&](CellId x) {
      const kernel::Orthosphere o = orthosphere_of(dt, x);
      return squared_distance(q, o.centre) - o.weight;
    };
    double least = 0;
    bool crosses = false, beyond = false;
    (void)s_.dt.insert_unless({q, 0}, hint, [&](std::span<const CellId> region, std::uint32_t) {
      for (const CellId x : region) {
        if (tds.is_infinite(x)) {
          beyond = true;  // (a hull cell conflicts with a point beyond it whatever its weight)
        } else if (s_.region_of(x) != home) {
          crosses = true;
          least = std::min(least, power(x));
        }
      }
      return true;
    });
    if (!crosses || beyond) return std::nullopt;
    const double mine = squared_distance(q, own.centre) - own.weight;
    if (!(mine < least)) return std::nullopt;
    return least - 1e-6 * (least - mine);
  }

  // Inserts q with weight w unless predict() refuses it, it would hide a sphere, join
  // regions, or come too near a pumped vertex; false (and nothing changed) then.
  bool place(const Point3& q, CellId hint, std::uint32_t home, double w = 0) {
    return predict(q, hint, home, /*good_only=*/false, w) && insert(q, hint, w);
  }

  // place() for a point predict() has accepted.
  bool insert(const Point3& q, CellId hint, double w = 0) {
    RegularTriangulation& dt = s_.dt;
    const Tds3& tds = dt.tds();
    const std::uint32_t index = dt.insert({q, hidden_}, hint);
    s_.kind.push_back(VertexKind::kInterior);
    if (dt.state(index) != RegularTriangulation::State::kRedundant)
      throw std::logic_error("clean-up: a hidden sphere became a vertex");
    s_.keeper.remember = true;
    auto change = dt.raise_weight(index, w, hint);  // (the walk from the trial's cell)
    bool ok = change.created > 0 && !s_.keeper.broke;
    for (const auto& st : change.states)
      if (st.first != index) ok = false;
    if (ok) {
      // One walk of the star for both checks (a vertex met twice is checked twice).
      const VertexId vq = RegularTriangulation::vertex_of(index);
      tds.incident_cells(vq, star_);
      for (const CellId b : star_)
        if (tds.is_infinite(b) || !s_.is_meshed(b)) ok = false;
      // The keep-out around the pumped vertices (see predict()), on the star as it is.
      for (std::size_t k = 0; ok && k < star_.size(); ++k) {
        for (const VertexId u : tds.cell(star_[k]).v) {
          if (u == vq || !s_.is_finite_sphere_vertex(u)) continue;
          const double wu = dt.sphere(RegularTriangulation::index_of(u)).w;
          if (wu > 0 && !(0.25 * squared_distance(q, s_.point(u)) > wu)) ok = false;
        }
      }
    }
    if (!ok) {
      if (change.created > 0) dt.undo(change);
      s_.keeper.broke = false;
      return false;
    }
    points.push_back(index);
    changes_.push_back(std::move(change));
    cells_known_ = false;
    return true;
  }

  // The cells of the points' stars (every cell the trial made and that is left), sorted.
  // Kept until the trial changes: the late rounds ask for them twice per point (good() and
  // worst_skinny()), and the walks and the sort were a fifth of those rounds.
  const std::vector<CellId>& cells() const {
    if (cells_known_) return cells_;
    cells_.clear();
    for (const std::uint32_t i : points) {
      s_.dt.tds().incident_cells(RegularTriangulation::vertex_of(i), star_);
      cells_.insert(cells_.end(), star_.begin(), star_.end());
    }
    std::sort(cells_.begin(), cells_.end(), [](CellId a, CellId b) { return a.value < b.value; });
    cells_.erase(std::unique(cells_.begin(), cells_.end()), cells_.end());
    cells_known_ = true;
    return cells_;
  }

  StarScore score() const { return score_cells(s_, cells()); }
  // No cell of the stars skinny or poor.
  bool good() const {
    const StarScore sc = score();
    return sc.skinny == 0 && sc.slivers == 0;
  }

  // The stars' skinny cell of the largest circumradius (Algorithm 5.1 takes the largest
  // distance to the samples; here all are near the same sliver), or kNoCell.
  CellId worst_skinny() const {
    CellId worst = delaunay::kNoCell;
    double largest = -1;
    for (const CellId c : cells()) {
      if (!(s_.radius_edge(c) > s_.options.ratio)) continue;
      const auto p = s_.corners(c);
      const double r2 = squared_distance(tet_circumcentre(p[0], p[1], p[2], p[3]), p[0]);
      if (r2 > largest) {
        largest = r2;
        worst = c;
      }
    }
    return worst;
  }

  void undo() {
    while (!changes_.empty()) {
      s_.dt.undo(changes_.back());
      changes_.pop_back();
    }
    points.clear();
    cells_known_ = false;
  }

 private:
  VolumeState& s_;
  double hidden_;
  std::vector<RegularTriangulation::WeightChange> changes_;
  mutable std::vector<CellId> star_;   // scratch: one vertex's star
  mutable std::vector<CellId> cells_;  // cells(), while cells_known_
  mutable bool cells_known_ = false;
};

}  // namespace

void clean_up(VolumeState& s, bool against_skin_only) {
  if (!s.options.cleanup) return;
  RegularTriangulation& dt = s.dt;
  const Tds3& tds = dt.tds();
  // A weight low enough that a sphere conflicts with no cell: it enters redundant, and a
  // weight raise to 0 then inserts it with a record that undo() reverses.
  Point3 lo = dt.sphere(0).p, hi = lo;
  for (std::uint32_t i = 0; i < dt.size(); ++i) {
    const Point3& p = dt.sphere(i).p;
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const double hidden = -(4 * squared_distance(lo, hi) + 1);
  std::uint64_t rng = s.options.seed * 0x9e3779b97f4a7c15ULL + 0x632be59bd9b4e019ULL;
  auto uniform = [&rng] {
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return static_cast<double>(rng >> 11) * 0x1p-53;
  };
  constexpr int kTries = 60;
  // The picking ball's radius, in circumradii. On 1IYE 0.5 takes 204,892 trials, 0.35 took
  // 229,942, 0.2 393,357 (and a least angle of 9.5 degrees), 0.6 210,758, 0.75 233,615.
  constexpr double kDelta = 0.5;
  // Against the skin: four surface corners (nothing to pump) or a protected circumcentre.
  auto is_against_skin = [&](CellId c, const Point3& o) {
    return s.boundary_corners(c) == 4 || s.protecting.contains(o);
  };
  // One scan: an accepted point's star has no cell that needs the clean-up, and nothing else
  // changes here, so each round's cells are the previous round's that are left.
  std::vector<CellRef> slivers;
  for (const CellId c : s.meshed_cells())
    if (needs_cleanup(s, c)) slivers.push_back(ref_of(tds, c));
  // A bound on the trials (a small fraction of a normal run's; options that make most of T0
  // poor, a huge --ratio for instance, would otherwise try to rebuild the whole mesh).
  const std::size_t budget = s.stats.cleanup_trials + 4096 + 32 * slivers.size();
  // Rounds go on while they remove cells (the last few, each with its own neighbourhood,
  // often need several), up to a bound.
  constexpr int kRounds = 12, kIdleRounds = 3;
  for (int round = 0, idle = 0; round < kRounds && idle < kIdleRounds && !slivers.empty();
       ++round) {
    std::vector<CellRef> left;
    for (CellRef& ref : slivers) {
      const CellId c = find_cell(tds, ref);
      if (c == delaunay::kNoCell || !needs_cleanup(s, c)) continue;
      const auto p = s.corners(c);
      const Point3 o = tet_circumcentre(p[0], p[1], p[2], p[3]);
      // The pass against the skin drops the other cells at once (the later pass lists its
      // own): on 1IYE they were 38,000 cells walked in each of four idle rounds.
      if (against_skin_only && !is_against_skin(c, o)) continue;
      left.push_back(ref);
      const double r = std::sqrt(squared_distance(o, p[0]));
      const kernel::Orthosphere own = orthosphere_of(dt, c);  // (c's slot may change below)
      const double least_here = s.dihedrals(c).min_deg;
      // A sliver of four surface vertices lies against the skin with its circumcentre near
      // it (Lemma 5.3.1): only the half of the ball on its own region's side can help (the
      // body's, against the skin's outward normal; the solvent's or a cavity's, along it).
      // The side is read off the sliver's protected faces (the surface triangles it rests
      // on): their normals turned away from the sliver point out of its region.
      const bool against_skin = is_against_skin(c, o);
      Vec3 outward{};
      if (against_skin) {
        for (int i = 0; i < 4; ++i) {
          if (!s.protected_facets.count(facet_key_of(tds, c, i))) continue;
          const auto& f = delaunay::kFacetVertex[static_cast<std::size_t>(i)];
          const Point3 a = s.point(tds.vertex(c, f[0])), b = s.point(tds.vertex(c, f[1])),
                       e = s.point(tds.vertex(c, f[2]));
          Vec3 n = cross(b - a, e - a);
          const double len = norm(n);
          if (!(len > 0)) continue;
          n = n / len;
          if (dot(n, s.point(tds.vertex(c, i)) - a) > 0) n = -n;  // away from the sliver
          outward = outward + n;
        }
        if (squared_norm(outward) == 0) {
          outward = s.skin->normal(o);
          if (s.region_of(c) != kBodyRegion) outward = -outward;
        }
      }
      // Four times the trials in the late rounds for the cells against the skin, and for
      // every cell after a round that removed nothing: 1chb's and 1acb's last interior cells
      // (12.02 and 14.17 degrees, after the pumping's change of cell numbering) took more
      // than 60 trials, and giving every late cell 240 cost 1IYE 0.4 s.
      const int tries = round >= 2 && (against_skin || idle > 0) ? 4 * kTries : kTries;
      for (int k = 0; k < tries && s.stats.cleanup_trials < budget; ++k) {
        ++s.stats.cleanup_trials;
        Vec3 d;
        if (against_skin && k < 4) {
          // First straight in from the circumcentre, at four depths (the apex of a good
          // tetrahedron on the sliver's surface triangles), then at random.
          const double n = norm(outward);
          d = n > 0 ? -(0.35 + 0.2 * k) / n * outward : Vec3{};
        } else {
          do {
            d = {2 * uniform() - 1, 2 * uniform() - 1, 2 * uniform() - 1};
          } while (squared_norm(d) > 1);
        }
        if (dot(d, outward) > 0) d = -d;
        // A point in the body near the skin makes tetrahedra with the surface triangles that
        // are as tall as its depth: for those, the whole inner half of the circumball (a
        // tetrahedron on a triangle of circumradius rho needs a height near rho to keep
        // r/l <= 1.5).
        const double reach = against_skin ? (k % 2 ? 0.95 : 0.5) : kDelta;
        // Inside the protecting region too: Algorithm 5.1 keeps out of it so that its
        // insertions cannot cascade near the surface, but this is one point, accepted only
        // if every protected facet survives (the region check below) and its star is good;
        // it is how the slivers with four surface vertices, whose circumcentres lie near the
        // skin (Lemma 5.3.1), are removed without touching the surface.
        const Point3 q = o + reach * r * d;
        const std::uint32_t home = s.region_of(c);
        Trial trial(s, hidden);
        // Most trial points are refused; their star is judged before anything changes.
        // The first two rounds keep good stars only; the later ones any star whose region is
        // fit, judged after the insertion.
        const bool good_only = round < 2;
        std::optional<StarScore> predicted = trial.predict(q, c, home, good_only);
        // A point whose conflict region would reach across the skin (or a box face) may
        // still replace the cell with a negative weight, which keeps its conflict region on
        // this side: the slivers of four surface vertices that no weight-0 point can remove
        // without a protected facet (the last ones of the crambin box run). Tried in the late
        // rounds only, for the few cells left (one more probe per refused point).
        double w = 0;
        if (!predicted && round >= 2) {
          if (const auto within = trial.weight_within(q, c, home, own)) {
            w = *within;
            predicted = trial.predict(q, c, home, good_only, w);
          }
        }
        if (!predicted) continue;
        if (!trial.insert(q, c, w)) continue;
        bool ok = trial.good();
        // Li and Teng's point alone leaves skinny cells in its star where the sliver sits
        // among cells much larger than itself (its star's cells reach twice its circumradius).
        // In the late rounds, the few slivers that are left get Algorithm 5.1 locally: the
        // skinny cells of the new stars are split at their circumcentres, a few times, and
        // the points are kept together only when all their stars are good.
        for (int extra = 0; !ok && round >= 2 && extra < kLocalRefinement; ++extra) {
          const CellId b = trial.worst_skinny();
          if (b == delaunay::kNoCell) break;  // poor but not skinny: no refinement helps
          ++s.stats.cleanup_trials;
          const auto pb = s.corners(b);
          const Point3 ob = tet_circumcentre(pb[0], pb[1], pb[2], pb[3]);
          if (!std::isfinite(ob.x) || !std::isfinite(ob.y) || !std::isfinite(ob.z) ||
              s.protecting.contains(ob) || !trial.place(ob, b, home))
            break;
          ok = trial.good();
        }
        // The last resort, after a round that removed nothing or from the fourth round on:
        // points whose stars are poor but not skinny are kept when every cell they make is
        // better than the cell they remove (by kLeastGain), so that the least angle around it
        // rises; their poor cells join the next round (1hpv's last poor cell lay among
        // interior points where no point made a good star). Waiting for an idle round cost
        // 1IYE seven rounds of a second of local refinement for its last 28 cells (each round
        // removed a few), which the last resort then settled in two; from the fourth round
        // on, the 26 molecules' least angle rose from 12.02 to 13.94 degrees (docs/performance.md).
        std::vector<CellRef> still_poor;
        if (!ok && round >= 2 && (idle > 0 || round >= kLastResortRound)) {
          const StarScore score = trial.score();
          if (score.skinny == 0 && score.min_dihedral > least_here + kLeastGain) {
            ok = true;
            for (const CellId x : trial.cells())
              if (needs_cleanup(s, x)) still_poor.push_back(ref_of(tds, x));
          }
        }
        if (!ok) trial.undo();
        s.keeper.remember = false;
        s.keeper.forget();
        s.keeper.broke = false;
        if (ok) {
          left.insert(left.end(), still_poor.begin(), still_poor.end());
          s.stats.cleanup_points += trial.points.size();
          s.stats.cleanup_weighted += w < 0;
          break;
        }
      }
    }
    idle = left.size() < slivers.size() ? 0 : idle + 1;
    slivers.swap(left);
  }
}

}  // namespace skinmesh::tet::detail
