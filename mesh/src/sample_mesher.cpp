// SPDX-License-Identifier: MIT
// The epsilon-sampling mesher (thesis Chapter 4); the algorithm and its bounds are described
// in sample_mesher.hpp.
#include "skinmesh/mesh/sample_mesher.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <span>
#include <stdexcept>
#include <tuple>

#include "incidence_lists.hpp"
#include "skinmesh/base/flat_map.hpp"
#include "skinmesh/delaunay/regular_triangulation.hpp"
#include "skinmesh/mesh/half_edges.hpp"
#include "skinmesh/mesh/mesh_quality.hpp"

namespace skinmesh::mesh {

namespace d = skinmesh::delaunay;
using skin::Crossing;

double angle_bound_deg(double gamma, double epsilon) {
  const double x = gamma * (1 - epsilon) / (2 * epsilon);
  return std::asin(std::clamp(x, -1.0, 1.0)) * 180 / M_PI;
}

std::string check_parameters(double gamma, double epsilon) {
  if (!(epsilon > 0 && epsilon < 0.279)) {
    return "epsilon must lie in (0, 0.279) (Theorem 4.2.1), got " + std::to_string(epsilon);
  }
  if (!(gamma > 0 && gamma <= epsilon / (1 + epsilon))) {
    return "gamma must lie in (0, epsilon/(1+epsilon)] = (0, " +
           std::to_string(epsilon / (1 + epsilon)) + "] (Theorem 4.2.2), got " +
           std::to_string(gamma);
  }
  return {};
}

namespace {

// Sorted sample indices. Compared member by member: std::array's == and < go through
// memcmp, which showed in the profile (hash probes and candidate lists compare many).
struct Tri : std::array<std::uint32_t, 3> {
  friend bool operator==(const Tri& x, const Tri& y) {
    return x[0] == y[0] && x[1] == y[1] && x[2] == y[2];
  }
};

struct U64Hash {
  std::uint64_t operator()(std::uint64_t k) const { return base::mix64(k); }
};

// Three compare-exchanges (std::sort's call showed in the profile: 2% of a run).
Tri sorted(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  if (b < a) std::swap(a, b);
  if (c < b) std::swap(b, c);
  if (b < a) std::swap(a, b);
  return Tri{a, b, c};
}

// A hash grid of the samples for the gamma-ball queries (the Delaunay graph's vertex stars
// cost a cell walk per visit). Each bucket holds the last sample added to it, and each sample
// the one added before it in its bucket: 4 bytes per sample and 12 per bucket slot, where a
// vector per bucket cost about 100 bytes per sample.
class SampleGrid {
 public:
  void reset(double cell) {
    inv_ = 1 / cell;
    head_ = {};
    next_.clear();
  }
  // Samples are added in index order 0, 1, 2, ...
  void add(const Point3& p, std::uint32_t id) {
    if (id != next_.size()) throw std::logic_error("SampleGrid: samples out of order");
    auto [head, fresh] = head_.emplace(key(p));
    next_.push_back(fresh ? kNone : *head);
    *head = id;
  }
  // Calls f(id) for every sample in the buckets meeting the ball (x, r), and possibly for
  // others (the callers test the distances), until f is false. A ball that meets more
  // buckets than are occupied (a patch whose length scale is many times the cells', as on
  // one sphere far larger than the rest) reads the occupied ones instead: a query costs at
  // most the grid's size, never the volume of its box.
  template <class F>
  void visit(const Point3& x, double r, F&& f) const {
    const auto lo = coords({x.x - r, x.y - r, x.z - r}), hi = coords({x.x + r, x.y + r, x.z + r});
    const double box = static_cast<double>(hi[0] - lo[0] + 1) *
                       static_cast<double>(hi[1] - lo[1] + 1) *
                       static_cast<double>(hi[2] - lo[2] + 1);
    if (box > static_cast<double>(head_.size())) {
      head_.for_each([&](std::uint64_t, std::uint32_t head) {
        for (std::uint32_t id = head; id != kNone; id = next_[id]) {
          if (!f(id)) return false;
        }
        return true;
      });
      return;
    }
    for (std::int64_t i = lo[0]; i <= hi[0]; ++i)
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
        for (std::int64_t k = lo[2]; k <= hi[2]; ++k) {
          const std::uint32_t* head = head_.find(pack({i, j, k}));
          if (!head) continue;
          for (std::uint32_t id = *head; id != kNone; id = next_[id]) {
            if (!f(id)) return;
          }
        }
  }

 private:
  static constexpr std::uint32_t kNone = ~std::uint32_t{0};
  // Bucket coordinates, clamped to +-2^40 (a cell far smaller than the coordinates must not
  // overflow the conversion; pack() folds them to 21 bits anyway, and the callers filter).
  std::array<std::int64_t, 3> coords(const Point3& p) const {
    auto c = [&](double v) {
      return static_cast<std::int64_t>(std::clamp(std::floor(v * inv_), -0x1p40, 0x1p40));
    };
    return {c(p.x), c(p.y), c(p.z)};
  }
  static std::uint64_t pack(const std::array<std::int64_t, 3>& c) {
    auto u = [](std::int64_t v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1fffff; };
    return u(c[0]) | u(c[1]) << 21 | u(c[2]) << 42;
  }
  std::uint64_t key(const Point3& p) const { return pack(coords(p)); }
  double inv_ = 1;
  base::FlatMap<std::uint64_t, std::uint32_t, U64Hash> head_;
  std::vector<std::uint32_t> next_;
};

// A sample: its position and local length scale apart from the rest (Mesher::sites_), 32
// bytes in a row: the tests and the extraction's scan read them at random, the rest rarely.
struct Site {
  Point3 p;
  double rho = 0;
};
struct Sample {
  Vec3 n;
  std::uint32_t component = 0;
  skin::MixedCell cell;  // its patch: a start for walks near it
};

// The long-edge shortcut (Algorithm 4.3): a triangle's circumradius is at least half its
// longest edge, so one with a squared edge length above (2 limit)^2 has no circumradius below
// limit (with a relative margin of 1e-9 for the rounding of the lengths).
bool has_long_edge(double ab2, double bc2, double ac2, double limit) {
  const double l2 = 4 * limit * limit * (1 + 1e-9);
  return ab2 > l2 || bc2 > l2 || ac2 > l2;
}

// Circumcentre of a triangle in space.
Point3 circumcentre(const Point3& a, const Point3& b, const Point3& c) {
  const Vec3 ab = b - a, ac = c - a;
  const Vec3 n = cross(ab, ac);
  const double n2 = squared_norm(n);
  const Vec3 off = (squared_norm(ab) * cross(ac, n) + squared_norm(ac) * cross(n, ab)) / (2 * n2);
  return a + off;
}

// The candidates are the marked facets of the samples' Delaunay triangulation, which reports
// the marked triangles each insertion destroyed: mark_star drops them (the gap rounds ask for
// all destroyed triangles).
d::TriangulationOptions triangulation_options() {
  d::TriangulationOptions o;
  o.insertion = d::Insertion::kCavity;
  o.record_cavity = d::CavityRecord::kMarked;
  return o;
}

class Mesher {
 public:
  Mesher(const skin::Skin& sk, const SampleOptions& o)
      : sk_(sk),
        g_(o.gamma),
        e_(o.epsilon),
        small_(e_ / (1 - e_)),
        narrow_(e_ * e_ / 2),
        opt_(o),
        dt_(triangulation_options()) {}

  SampleResult run();

 private:
  // The triangulation's spheres are the scaffold (off_ of them) and then the samples.
  bool is_sample_vertex(d::VertexId v) const {
    return v.value >= d::RegularTriangulation::kFirstSphereVertex + off_;
  }
  std::uint32_t sample_of(d::VertexId v) const {
    return d::RegularTriangulation::index_of(v) - off_;
  }
  d::VertexId vertex_of_sample(std::uint32_t s) const {
    return d::RegularTriangulation::vertex_of(s + off_);
  }
  std::uint32_t nearest(const Point3& x, std::uint32_t start) const;
  bool ball_free(const Point3& v, double rho_v, double slack = 1) const;
  bool insert(const Point3& p, std::uint32_t component, std::uint32_t near,
              skin::MixedCell hint_cell = {}, bool hint_holds_p = false);
  bool restricted(d::CellId c, int i, const Tri& t, double radius_factor, bool near_o, Crossing* z,
                  double* circumradius = nullptr) const;
  void mark_star(std::uint32_t v, bool after_insert);
  void add_candidate(d::CellId c, int i, const Tri& t, bool flip);
  bool witness_flip(const Tri& t, const Crossing& z) const;
  bool reusable_witness(d::CellId c, int i, const Tri& t, bool* flip) const;
  void remove_candidate(const Tri& t);
  void push_edges(const Tri& t);
  void drain_front();
  void process(std::uint32_t a, std::uint32_t b);
  void seed(const skin::SkinComponent& c, std::uint32_t index);
  Vec3 oriented_normal(const Tri& t) const;
  bool facet_triangle(d::CellId c, int i, Tri* t) const;
  template <class F>
  void output_test(d::CellId c, int i, const Tri& t, F&& f) const;
  template <class F>
  void extract(F&& f) const;
  template <class F>
  void extract_around(std::uint32_t first, std::vector<Tri>& old, F&& f);
  void progress();
  void release_front();
  void insert_scaffold();
  std::vector<std::uint32_t> scaffold_centres(double f, double w_max) const;
  std::vector<Point3> outer_scaffold(double r_max) const;

  const skin::Skin& sk_;
  double g_, e_;
  // The factors of rho in the tests: the small circumradius eps/(1-eps) (Lemma 4.2.1; twice
  // it is the reach of a witness, restricted()) and the narrow window eps^2/2 (Lemma 4.2.2).
  double small_, narrow_;
  SampleOptions opt_;
  d::RegularTriangulation dt_;
  std::vector<Site> sites_;
  std::vector<Sample> samples_;  // parallel to sites_
  SampleGrid grid_;
  detail::IncidenceLists incident_;  // candidate triangles at each sample
  // The candidate triangles are the marked facets of dt_ (a triangle destroyed is no longer
  // one); their number:
  std::size_t candidate_count_ = 0;
  // The front edges still to look at, taken last in, first out (the thesis's queue Q leaves
  // the order open; see drain_front()).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> front_;
  // Scratch of mark_star and process, kept to reuse its storage.
  std::vector<d::CellId> star_;
  std::vector<Tri> dead_;
  std::vector<Tri> tris_;  // process()'s candidates at the edge
  mutable std::vector<Crossing> crossings_;  // restricted()'s walks
  // When set, the triangles insertions destroy whose vertices are all below destroyed_below_
  // (the ones an extraction before them may have kept).
  std::vector<Tri>* destroyed_log_ = nullptr;
  std::uint32_t destroyed_below_ = 0;
  std::uint32_t off_ = 0;                  // scaffold spheres in dt_ before the samples
  mutable std::size_t scaffold_cuts_ = 0;  // tests whose window a scaffold cell cut
  mutable std::size_t witnesses_reused_ = 0;  // output tests answered by reusable_witness()
  SampleStats stats_;
  std::chrono::steady_clock::time_point last_progress_ = std::chrono::steady_clock::now();
};

// Greedy descent on the Delaunay graph of the samples: ends at the nearest sample.
std::uint32_t Mesher::nearest(const Point3& x, std::uint32_t start) const {
  std::uint32_t cur = start;
  double best = squared_distance(x, sites_[cur].p);
  for (;;) {
    std::uint32_t next = cur;
    for (const std::uint32_t su : dt_.adjacent_spheres(cur + off_)) {
      if (su < off_ || su - off_ >= samples_.size()) continue;  // scaffold, virtual vertices
      const std::uint32_t u = su - off_;
      const double d2 = squared_distance(x, sites_[u].p);
      if (d2 < best) {
        best = d2;
        next = u;
      }
    }
    if (next == cur) return cur;
    cur = next;
  }
}

// The gamma-ball of a new point v is empty, and v lies outside every sample's gamma-ball.
// A sample p with |p - v| < gamma rho(p) <= gamma (rho(v) + |p - v|) lies within
// gamma rho(v) / (1 - gamma) of v (rho is 1-Lipschitz), so only samples that close are
// examined (a hash grid).
bool Mesher::ball_free(const Point3& v, double rho_v, double slack) const {
  const double reach = g_ * rho_v / (1 - g_) * (1 + 1e-9);
  bool free = true;
  const double own = slack * g_ * rho_v;
  grid_.visit(v, reach, [&](std::uint32_t u) {
    // |u - v| < slack gamma max(rho_v, rho_u), squared (no root per sample).
    const double r = std::max(own, slack * g_ * sites_[u].rho);
    if (squared_distance(sites_[u].p, v) < r * r) free = false;
    return free;
  });
  return free;
}

// t's normal, turned to the side of its vertices' skin normals, of length twice its area: the
// front test only compares the signs of dot products (no root and division per triangle).
Vec3 Mesher::oriented_normal(const Tri& t) const {
  const Point3& a = sites_[t[0]].p;
  const Vec3 n = cross(sites_[t[1]].p - a, sites_[t[2]].p - a);
  const Vec3 avg = samples_[t[0]].n + samples_[t[1]].n + samples_[t[2]].n;
  return dot(n, avg) < 0 ? -n : n;
}

// Facet i of cell c, the triangle t, is not a candidate yet. `flip`: its witness's normal asks
// for the order t0 t2 t1 (witness_flip), kept in the order of t0's entry (reusable_witness).
void Mesher::add_candidate(d::CellId c, int i, const Tri& t, bool flip) {
  dt_.mark_facet(c, i, true);
  ++candidate_count_;
  incident_.push(t[0], flip ? detail::IncidenceLists::Entry{t[2], t[1]}
                            : detail::IncidenceLists::Entry{t[1], t[2]});
  incident_.push(t[1], {t[0], t[2]});
  incident_.push(t[2], {t[0], t[1]});
  ++stats_.candidates;
  push_edges(t);
}

// t was a candidate, destroyed by the last insertion.
void Mesher::remove_candidate(const Tri& t) {
  --candidate_count_;
  incident_.erase_unordered(t[0], t[1], t[2]);
  incident_.erase(t[1], {t[0], t[2]});
  incident_.erase(t[2], {t[0], t[1]});
  ++stats_.stale;
  push_edges(t);
}

// Whether the skin's outward normal at the witness z of t (sorted) asks for the order t0 t2 t1.
bool Mesher::witness_flip(const Tri& t, const Crossing& z) const {
  // The crossing's own patch: no point location (it was 1% of the run, perf on 1t7i).
  const Vec3 nz = sk_.gradient_in(z.cell, z.point);
  const Point3& a = sites_[t[0]].p;
  const Vec3 fn = cross(sites_[t[1]].p - a, sites_[t[2]].p - a);
  return dot(fn, nz) < 0;
}

// A candidate's own test stands for its output test when facet i of c (the triangle t) still
// has the two cells it was tested with. A cell is made, at the insertion of its newest vertex,
// and never changes; so when neither apex is newer than t's newest vertex t2, both cells were
// made at t2's insertion and the facet has had them ever since, its test included: its Voronoi
// edge is the one tested. The output test would then find the same crossing: it searches the
// same narrow window first (eps^2/2 rho about o; its wide window sqrt(reach^2 - R^2) holds it,
// R < eps/(1-eps) rho being at most half the reach), finds the crossing there, and takes it
// (restricted()). Its verdict, its witness's orientation (kept in the candidate's entry) and
// "no gap" (R < eps/(1-eps) rho) are known: no walk. 98% of the output's triangles are
// candidates, 61% with both cells unchanged (1t7i).
bool Mesher::reusable_witness(d::CellId c, int i, const Tri& t, bool* flip) const {
  const d::Tds3& tds = dt_.tds();
  if (!tds.facet_marked(c, i)) return false;
  const d::CellId nb = tds.neighbour(c, i);
  for (const d::VertexId apex : {tds.vertex(c, i), tds.vertex(nb, tds.mirror_index(c, i))}) {
    if (is_sample_vertex(apex) && sample_of(apex) > t[2]) return false;
  }
  const detail::IncidenceLists::Entry* e = incident_.find_unordered(t[0], t[1], t[2]);
  if (!e) return false;  // not reached: a marked facet of samples is a candidate
  *flip = e->u == t[2];
  return true;
}

void Mesher::push_edges(const Tri& t) {
  front_.emplace_back(t[0], t[1]);
  front_.emplace_back(t[1], t[2]);
  front_.emplace_back(t[0], t[2]);
}

// Facet i of cell c is the triangle t: is it restricted (its Voronoi edge meets the skin at a
// point z with |o - z| < eps^2/2 rho_t) with a circumradius below radius_factor rho_t?
bool Mesher::restricted(d::CellId c, int i, const Tri& t, double radius_factor, bool near_o,
                        Crossing* z, double* circumradius) const {
  const Point3 &a = sites_[t[0]].p, &b = sites_[t[1]].p, &cc = sites_[t[2]].p;
  const double rho = std::min({sites_[t[0]].rho, sites_[t[1]].rho, sites_[t[2]].rho});
  const double reach = 2 * small_ * rho;
  // Most facets of a new vertex's star reach across the body: rejected before any construction.
  if (has_long_edge(squared_distance(a, b), squared_distance(b, cc), squared_distance(a, cc),
                    std::min(radius_factor * rho, reach)))
    return false;
  const Point3 o = circumcentre(a, b, cc);
  const double R = norm(o - a);
  if (circumradius) *circumradius = R;
  if (!(R < radius_factor * rho)) return false;
  // Only the part of the Voronoi edge near o can hold the witness: within eps^2/2 rho of o for
  // a candidate (Lemma 4.2.2), within 2 eps/(1-eps) rho of the vertices for the output
  // (Lemma 4.2.1, with a factor 2 of slack: sparse spots, components meshed alone). The edge
  // lies on the line through o along the triangle's normal; it is clipped to that stretch
  // first, so that the walk is short and starts next to the samples.
  if (!(R <= reach)) return false;  // every point z of the Voronoi edge has |z - a| >= R
  const double half = near_o ? narrow_ * rho : std::sqrt(std::max(0.0, reach * reach - R * R));
  Vec3 nt = cross(b - a, cc - a);
  nt = nt / norm(nt);
  const d::RegularTriangulation::PowerEdge pe = dt_.power_edge(c, i);
  double lo = -half, hi = half;
  const double s0 = dot(pe.from - o, nt);
  // The edge's ends are the power vertices of c and of its neighbour d across facet i (a ray
  // from the finite one when the other is infinite). One with a scaffold apex that cuts the
  // window means the scaffold changed what this test sees: noted (Scaffold, below).
  const d::CellId d_cell = dt_.tds().neighbour(c, i);
  auto scaffold_apex = [&](d::CellId cell, int apex) {
    const d::VertexId v = dt_.tds().vertex(cell, apex);
    return !is_sample_vertex(v) && v.value >= d::RegularTriangulation::kFirstSphereVertex;
  };
  auto note_cut = [&](double sk, d::CellId cell, int apex) {
    if (off_ > 0 && sk > -half && sk < half && scaffold_apex(cell, apex)) ++scaffold_cuts_;
  };
  if (pe.ray) {
    const bool c_finite = !dt_.tds().is_infinite(c);
    note_cut(s0, c_finite ? c : d_cell, c_finite ? i : dt_.tds().mirror_index(c, i));
    const double dir = dot(pe.direction, nt);
    if (dir > 0) {
      lo = std::max(lo, s0);
    } else {
      hi = std::min(hi, s0);
    }
  } else {
    const double s1 = dot(pe.to - o, nt);
    note_cut(s0, c, i);
    note_cut(s1, d_cell, dt_.tds().mirror_index(c, i));
    lo = std::max(lo, std::min(s0, s1));
    hi = std::min(hi, std::max(s0, s1));
  }
  if (!(lo <= hi)) return false;
  const skin::MixedCell hint = samples_[t[0]].cell;
  // The crossing of [o + from nt, o + to nt] nearest to o.
  auto nearest_crossing = [&](double from, double to, Crossing* best, double* best_d) {
    std::vector<Crossing>& xs = crossings_;
    sk_.intersect_segment(o + from * nt, o + to * nt, hint, xs);
    *best_d = std::numeric_limits<double>::infinity();
    for (const Crossing& x : xs) {
      const double dist = norm(x.point - o);
      if (dist < *best_d) {
        *best_d = dist;
        *best = x;
      }
    }
    return !xs.empty();
  };
  Crossing best;
  double best_d = 0;
  const double narrow = narrow_ * rho;
  bool found = false;
  if (!near_o) {
    // An output test looks for the crossing nearest o in a candidate's narrow window first:
    // one found there at distance d <= narrow is the nearest of the whole window (a nearer
    // one would lie in the narrow window too), and the walk is some 25 times shorter.
    const double nlo = std::max(lo, -narrow), nhi = std::min(hi, narrow);
    found = nlo <= nhi && nearest_crossing(nlo, nhi, &best, &best_d) && best_d <= narrow;
  }
  if (!found && !nearest_crossing(lo, hi, &best, &best_d)) return false;
  if (near_o && !(best_d < narrow)) return false;
  if (!(norm(best.point - a) <= reach)) return false;
  if (z) *z = best;
  return true;
}

// Algorithm 4.3 on the triangles of the new vertex's star, after removing the candidates
// that its insertion destroyed, when `after_insert` (the triangulation's last insertion is
// v's). The star's triangles all contain v, so right after its insertion none is a candidate.
void Mesher::mark_star(std::uint32_t v, bool after_insert) {
  if (dt_.dimension() < 3) return;
  const d::Tds3& tds = dt_.tds();
  const d::VertexId vv = vertex_of_sample(v);
  std::vector<Tri>& dead = dead_;
  dead.clear();
  if (after_insert) {
    // The marked ones were candidates (sample triangles); the others come only for the log.
    for (const auto& f : dt_.destroyed_facets()) {
      const auto& fv = f.v;
      if (!is_sample_vertex(fv[0]) || !is_sample_vertex(fv[1]) || !is_sample_vertex(fv[2]))
        continue;
      const Tri t = sorted(sample_of(fv[0]), sample_of(fv[1]), sample_of(fv[2]));
      if (destroyed_log_ && t[2] < destroyed_below_) destroyed_log_->push_back(t);
      if (f.marked) dead.push_back(t);
    }
  }
  // Right after a cavity insertion v's star is the set of cells it made (no walk: the walk
  // was 5% of the run, perf on 1t7i).
  std::span<const d::CellId> star = dt_.created_cells();
  if (!after_insert || star.empty()) {
    tds.incident_cells(vv, star_);
    star = star_;
  }
  for (const Tri& t : dead) remove_candidate(t);
  // The facets containing v: in each star cell, the three facets other than the one opposite
  // v; each is shared by two star cells, taken from the one with the smaller id. Most of them
  // reach across the body: the long-edge shortcut is applied here first, on the distances of
  // the cell's corners measured once (restricted() applies it again, exactly; this one is
  // looser by 1e-6, so it never drops a triangle that restricted() would take).
  const Site& sv = sites_[v];
  for (const d::CellId c : star) {
    const int iv = tds.index_of(c, vv);
    std::array<const Site*, 4> s{};
    std::array<std::uint32_t, 4> id{};
    std::array<double, 4> dv{};
    for (int j = 0; j < 4; ++j) {
      const d::VertexId x = tds.vertex(c, j);
      if (j == iv || !is_sample_vertex(x)) continue;
      const auto k = static_cast<std::size_t>(j);
      id[k] = sample_of(x);
      s[k] = &sites_[id[k]];
      dv[k] = squared_distance(sv.p, s[k]->p);
    }
    for (int i = 0; i < 4; ++i) {
      if (i == iv) continue;
      const d::CellId nb = tds.neighbour(c, i);
      if (nb.value < c.value) continue;
      const auto& other = d::kOtherTwo[static_cast<std::size_t>(iv)][static_cast<std::size_t>(i)];
      const auto j = static_cast<std::size_t>(other[0]), k = static_cast<std::size_t>(other[1]);
      if (!s[j] || !s[k]) continue;  // a scaffold, virtual or infinite corner
      if (!after_insert && dt_.facet_marked(c, i)) continue;
      ++stats_.restricted_tests;
      const double rho = std::min({sv.rho, s[j]->rho, s[k]->rho});
      if (has_long_edge(dv[j], dv[k], squared_distance(s[j]->p, s[k]->p),
                        small_ * rho * (1 + 1e-6)))
        continue;
      const Tri t = sorted(v, id[j], id[k]);
      Crossing z;
      if (restricted(c, i, t, small_, true, &z)) add_candidate(c, i, t, witness_flip(t, z));
    }
  }
}

// hint_holds_p: p is a crossing found in hint_cell (Skin::project), which holds it up to the
// rounding of the walk; its location would only confirm it (a plane evaluation per candidate
// point, 1% of the run).
bool Mesher::insert(const Point3& p, std::uint32_t component, std::uint32_t near,
                    skin::MixedCell hint_cell, bool hint_holds_p) {
  Sample s;
  const skin::MixedCell cell = hint_holds_p ? hint_cell : sk_.locate(p, hint_cell);
  if (!cell.valid()) return false;
  s.cell = cell;
  const double rho = sk_.local_length_scale_in(cell, p);
  const Vec3 g = sk_.gradient_in(cell, p);
  if (!(rho > 0) || !(norm(g) > 0)) return false;
  s.n = g / norm(g);
  s.component = component;
  if (!ball_free(p, rho)) {
    ++stats_.rejected;
    return false;
  }
  std::optional<d::CellId> hint;
  if (!samples_.empty() && dt_.dimension() == 3) {
    hint = dt_.tds().incident_cell(vertex_of_sample(near));
  }
  const std::uint32_t index = dt_.insert(WeightedPoint{p, 0}, hint) - off_;
  sites_.push_back({p, rho});
  samples_.push_back(s);
  grid_.add(p, index);
  incident_.add_list();
  if (index != samples_.size() - 1) throw std::logic_error("sample mesher: index mismatch");
  ++stats_.samples;
  if (dt_.state(index + off_) != d::RegularTriangulation::State::kVertex) return true;
  if (dt_.dimension() == 3) mark_star(index, true);
  return true;
}

// A front edge: dangling in the candidates, or shared by candidates folded by more than 90
// degrees. The new point goes across ab from the candidates (§4.4.2).
void Mesher::process(std::uint32_t a, std::uint32_t b) {
  ++stats_.front_edges;
  std::vector<Tri>& tris = tris_;
  tris.clear();
  for (const detail::IncidenceLists::Entry& e : incident_.at(a)) {
    if (e.u == b || e.w == b) tris.push_back(sorted(a, e.u, e.w));
  }
  if (tris.empty()) return;
  if (tris.size() == 2 && dot(oriented_normal(tris[0]), oriented_normal(tris[1])) >= 0) return;
  const Sample& A = samples_[a];
  const Site &As = sites_[a], &Bs = sites_[b];
  Vec3 ab = Bs.p - As.p;
  ab = ab - dot(ab, A.n) * A.n;  // in a's tangent plane
  const double len = norm(ab);
  if (!(len > 0)) return;
  const Vec3 u = ab / len;
  Vec3 w = cross(A.n, u);
  const Point3 t = As.p + 0.5 * ab;
  double side = 0;
  for (const Tri& tr : tris) {
    for (const std::uint32_t k : tr) {
      if (k != a && k != b) side += dot(sites_[k].p - t, w);
    }
  }
  if (side > 0) w = -w;
  // The corner point m of the gamma-circles of a and b in the tangent plane.
  const double ra = g_ * As.rho, rb = g_ * Bs.rho;
  const double x = (len * len + ra * ra - rb * rb) / (2 * len);
  const double y2 = ra * ra - x * x;
  // The thesis's placement first; when it lands inside the restricted union of balls (or its
  // own ball is not empty), a few nearby placements along the Voronoi direction before the
  // edge is given up: the tangent-plane construction misjudges curved and graded regions.
  static constexpr double kFactors[] = {1.3660254037844386, 1.15, 1.6, 1.02};  // (1+sqrt 3)/2 first
  // When the balls do not meet, the first placement is the equilateral apex over ab.
  const double y = y2 > 0 ? std::sqrt(y2) : std::sqrt(3.0) / 2 * len / kFactors[0];
  for (const double f : kFactors) {
    const Point3 vp = t + (f * y) * w;
    // Cheap pre-check on the unprojected point (projection moves it by about y^2 / rho):
    // clearly inside a gamma-ball means rejected after projection too.
    if (!ball_free(vp, 0.9 * As.rho, 0.9)) {
      ++stats_.rejected;
      continue;
    }
    const auto c = sk_.project(vp, A.n, A.cell);
    if (!c || norm(c->point - vp) > 0.5 * As.rho) continue;
    if (insert(c->point, A.component, a, c->cell, true)) return;
  }
}

// Scaffold (SampleOptions::scaffold). A sphere's centre z lies at depth at least its shrunk
// radius sqrt(s) r inside the body (the body holds every shrunk ball: F(x) <= |x - z|^2 - s r^2
// by DESIGN.md's definition of F). On the sphere patches the local length scale is a shrunk
// radius sqrt(s) r_k, and the tests look only at points y within about
// (eps / (1 - eps) + eps^2 / 2) rho < rho / 4 of a triangle's vertices, near the skin. With
// r >= 3/4 r_k, z is farther than 3/4 rho from the patches of sphere k, and such a y is
// nearer to the vertices than to z: z changes no verdict there. Only spheres k with
// |z_k - z| < 2 r_k + r can have such y near z (the patch of k lies within sqrt(s) r_k of
// z_k, its tests within a quarter of that beyond), so the rule is local: r at least 3/4 of
// the largest radius among those spheres (scaffold_centres). Elsewhere rho can exceed the
// shrunk radii (the concave patches of a large void), so the argument is not a proof; the
// result is certified instead (sample_mesh(): no test window cut by a scaffold cell, and one
// closed manifold per component) and the run repeated without the scaffold when it is not.
// Outside the body the tetrahedra span the concavities and the space around the molecule,
// and most of them are destroyed and rebuilt by each insertion nearby: outer points cut
// them. The body lies in the union of the spheres (a convex combination's power function is
// the same combination of the spheres' ones, so where it is negative one of theirs is; and
// shrinking a ball keeps it inside), so a point at least D from every sphere is at least D
// from the skin; with D = r_max / 2 it is farther than the tests look (about rho / 4 beyond
// the vertices, rho at most sqrt(s) r_max on the sphere patches), and the same certificate
// covers the rest. On 1t7i: 30.8 -> 26.3 cells made per sample, 30% fewer star triangles
// tested, 7.0% fewer instructions, 6% less time (16% on 1iye); no structure of
// ../shared/data/pdb repeats the run (at r_max / 4 1t7i did).
// Triangles with a scaffold vertex are never samples' triangles (is_sample_vertex).
void Mesher::insert_scaffold() {
  double w_max = 0;
  for (const WeightedPoint& b : sk_.spheres()) w_max = std::max(w_max, b.w);
  std::vector<WeightedPoint> points;
  for (const std::uint32_t j : scaffold_centres(opt_.scaffold_min_radius, w_max))
    points.push_back({sk_.spheres()[j].p, 0});
  if (points.size() < 4) return;  // no gain; and keep the start of tiny inputs as it was
  const std::vector<Point3> outer = outer_scaffold(std::sqrt(w_max));
  for (const Point3& q : outer) points.push_back({q, 0});
  dt_.insert_all(points);
  off_ = static_cast<std::uint32_t>(points.size());
  stats_.scaffold = points.size();
  stats_.scaffold_outer = outer.size();
}

// The scaffold's grids are sized by the spheres' radii; where they differ much, one bucket
// can hold many spheres. Past this many distance tests per sphere the scaffold's searches
// give up (the shared molecules make 300 to 570; the scaffold only saves time).
constexpr std::size_t kScaffoldTestsPerSphere = 4096;

// The spheres whose centres join the scaffold, in input order: radius r_j > 0 and at least
// f times the radius of every sphere k with |z_k - z_j| < 2 r_k + r_j. Only a sphere with
// r_k > r_j / f can exclude j, and it lies within 3 r_k of z_j; so each sphere is kept in
// the grid of its level L (the least with 2^L >= 3 r_k, cells of side 2^L) and j queries
// the 27 cells around it at the levels that can hold such spheres. Inputs with many large
// spheres on one spot could make that quadratic: past kScaffoldTestsPerSphere distance
// tests per sphere the global rule r_j >= f r_max, which implies the local one, decides.
std::vector<std::uint32_t> Mesher::scaffold_centres(double f, double w_max) const {
  const std::span<const WeightedPoint> spheres = sk_.spheres();
  std::vector<std::uint32_t> out;
  auto global_rule = [&] {
    out.clear();
    for (std::uint32_t j = 0; j < spheres.size(); ++j) {
      if (spheres[j].w >= f * f * w_max && spheres[j].w > 0) out.push_back(j);
    }
    return out;
  };
  if (!(f > 0) || !(w_max > 0)) return global_rule();
  auto level_of = [](double r) {  // the least L with 2^L >= 3 r
    int e = 0;
    (void)std::frexp(3 * r, &e);  // 3 r = m 2^e, 1/2 <= m < 1: 2^e >= 3 r > 2^(e-1)
    return e;
  };
  struct Level {
    SampleGrid grid;
    std::vector<std::uint32_t> sphere;  // grid id -> sphere index
  };
  std::map<int, Level> levels;  // by L, a few dozen at most: radii span a few octaves
  for (std::uint32_t k = 0; k < spheres.size(); ++k) {
    if (!(spheres[k].w > 0)) continue;
    const int L = level_of(std::sqrt(spheres[k].w));
    auto [it, fresh] = levels.try_emplace(L);
    if (fresh) it->second.grid.reset(std::ldexp(1.0, L));
    it->second.grid.add(spheres[k].p, static_cast<std::uint32_t>(it->second.sphere.size()));
    it->second.sphere.push_back(k);
  }
  std::size_t budget = kScaffoldTestsPerSphere * spheres.size();
  for (std::uint32_t j = 0; j < spheres.size(); ++j) {
    if (!(spheres[j].w > 0)) continue;
    const double rj = std::sqrt(spheres[j].w);
    bool keep = true;
    // Levels holding radii above rj / f: 2^L / 3 >= r_k > rj / f.
    for (auto it = levels.lower_bound(level_of(rj / f)); keep && it != levels.end(); ++it) {
      const Level& lv = it->second;
      lv.grid.visit(spheres[j].p, std::ldexp(1.0, it->first), [&](std::uint32_t id) {
        if (budget == 0) return false;
        --budget;
        const WeightedPoint& k = spheres[lv.sphere[id]];
        const double rk = std::sqrt(k.w);
        if (rj < f * rk && squared_distance(k.p, spheres[j].p) < (2 * rk + rj) * (2 * rk + rj))
          keep = false;
        return keep;
      });
      if (budget == 0) return global_rule();
    }
    if (keep) out.push_back(j);
  }
  return out;
}

// The outer scaffold points (SampleOptions::outer_scaffold_distance): candidates at distance
// r_i + D from each sphere's centre along the 6 axes and the 8 diagonals, taken in that
// order when no sphere is nearer than D (|q - z_j| >= r_j + D) and no point taken is
// within 0.6 r_max. The grid's buckets are sized by the largest sphere: where most spheres
// are far smaller, a bucket holds many of them, so the distance tests are counted and the
// points found so far are used past kScaffoldTestsPerSphere per sphere.
std::vector<Point3> Mesher::outer_scaffold(double r_max) const {
  const double dist = opt_.outer_scaffold_distance * r_max;
  std::vector<Point3> out;
  if (!(dist > 0)) return out;
  const double spacing = 0.6 * r_max;
  const std::span<const WeightedPoint> spheres = sk_.spheres();
  SampleGrid near_spheres, taken;
  near_spheres.reset(r_max + dist);
  taken.reset(spacing);
  for (std::uint32_t j = 0; j < spheres.size(); ++j) near_spheres.add(spheres[j].p, j);
  const double a = 1 / std::sqrt(3.0);
  const Vec3 directions[14] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},   {0, -1, 0},  {0, 0, 1},
                               {0, 0, -1}, {a, a, a},  {a, a, -a},  {a, -a, a},  {a, -a, -a},
                               {-a, a, a}, {-a, a, -a}, {-a, -a, a}, {-a, -a, -a}};
  std::size_t budget = kScaffoldTestsPerSphere * spheres.size();
  for (const WeightedPoint& b : spheres) {
    if (!(b.w > 0)) continue;
    const double r = std::sqrt(b.w);
    for (const Vec3& u : directions) {
      const Point3 q = b.p + (r + dist) * u;
      bool free = true;
      near_spheres.visit(q, r_max + dist, [&](std::uint32_t j) {
        if (budget == 0) return free = false;
        --budget;
        const double rj = std::sqrt(std::max(spheres[j].w, 0.0));
        free = squared_distance(q, spheres[j].p) >= (rj + dist) * (rj + dist) * (1 - 1e-12);
        return free;
      });
      if (budget == 0) return out;
      if (!free) continue;
      taken.visit(q, spacing, [&](std::uint32_t k) {
        free = squared_distance(q, out[k]) >= spacing * spacing;
        return free;
      });
      if (!free) continue;
      taken.add(q, static_cast<std::uint32_t>(out.size()));
      out.push_back(q);
    }
  }
  return out;
}

// Two seed triangles around the component's seed point (§4.4.1, Fig. 4.6): the seed and three
// points at a quarter of rho around it, projected on the skin along the seed's normal. Their
// triangles are small (circumradius 0.14 rho) and their gamma-balls empty.
void Mesher::seed(const skin::SkinComponent& c, std::uint32_t index) {
  const double rho = sk_.local_length_scale(c.seed);
  const Vec3 n = c.normal;
  const Vec3 helper = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  Vec3 t1 = cross(n, helper);
  t1 = t1 / norm(t1);
  const Vec3 t2 = cross(n, t1);
  const double h = 0.25 * rho;
  std::vector<Point3> pts{c.seed};
  for (const double ang : {0.0, M_PI / 3, -M_PI / 3}) {
    const Point3 q = c.seed + h * (std::cos(ang) * t1 + std::sin(ang) * t2);
    const auto p = sk_.project(q, n);
    if (p && norm(p->point - q) < 0.5 * rho) pts.push_back(p->point);
  }
  const std::uint32_t first = static_cast<std::uint32_t>(samples_.size());
  for (const Point3& p : pts) {
    insert(p, index, samples_.empty() ? 0 : (samples_.size() > first ? first : nearest(p, 0)));
  }
  // Until the triangulation is 3D no star was examined: do it once it is.
  if (dt_.dimension() == 3) {
    for (std::uint32_t v = first; v < samples_.size(); ++v) mark_star(v, false);
  }
}

// Frees the triangulation and the front's structures (for the output's memory).
void Mesher::release_front() {
  dt_ = d::RegularTriangulation(triangulation_options());
  candidate_count_ = 0;
  incident_ = {};
  grid_ = {};
  front_ = {};
  star_ = {};
  dead_ = {};
  tris_ = {};
}

void Mesher::progress() {
  if (!opt_.progress) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_progress_ < std::chrono::seconds(3)) return;
  last_progress_ = now;
  std::cerr << "skin-mesh: " << samples_.size() << " samples, " << candidate_count_
            << " candidate triangles, front " << front_.size() << "\n";
}

// Facet i of cell c as sorted sample indices; false when it has the infinite vertex.
bool Mesher::facet_triangle(d::CellId c, int i, Tri* t) const {
  const d::Tds3& tds = dt_.tds();
  const auto& fv = d::kFacetVertex[static_cast<std::size_t>(i)];
  const d::VertexId x = tds.vertex(c, fv[0]), y = tds.vertex(c, fv[1]), w = tds.vertex(c, fv[2]);
  if (!is_sample_vertex(x) || !is_sample_vertex(y) || !is_sample_vertex(w)) return false;
  *t = sorted(sample_of(x), sample_of(y), sample_of(w));
  return true;
}

// Calls f(t, flip, gap) when facet i of cell c, the triangle t, is restricted Delaunay: its
// Voronoi edge meets the skin; flip is witness_flip() of the crossing nearest its circumcentre
// (the witness), and gap that crossing's point when the circumradius is at least
// eps/(1-eps) rho_t (Lemma 4.2.1's bound: a gap in the sampling), else null.
template <class F>
void Mesher::output_test(d::CellId c, int i, const Tri& t, F&& f) const {
  bool flip = false;
  if (reusable_witness(c, i, t, &flip)) {
    ++witnesses_reused_;
    f(t, flip, nullptr);
    return;
  }
  Crossing z;
  double R = 0;
  if (!restricted(c, i, t, std::numeric_limits<double>::infinity(), false, &z, &R)) return;
  const double rho = std::min({sites_[t[0]].rho, sites_[t[1]].rho, sites_[t[2]].rho});
  f(t, witness_flip(t, z), R >= small_ * rho ? &z.point : nullptr);
}

// output_test on every triangle of the samples' Delaunay triangulation. Each cell's vertices
// are read once and its six edges measured: a facet with an edge longer than twice the reach
// 2 eps/(1-eps) rho_t has no witness near enough (restricted()'s long-edge shortcut), and
// most facets of the triangulation, which spans the body, go here before anything else.
template <class F>
void Mesher::extract(F&& f) const {
  if (dt_.dimension() < 3) return;
  const d::Tds3& tds = dt_.tds();
  const double reach_factor = 2 * small_;
  for (std::uint32_t k = 0; k < tds.cell_slots(); ++k) {
    const d::CellId c{k};
    if (!tds.is_live(c) || tds.is_infinite(c)) continue;
    std::array<std::uint32_t, 4> id{};
    std::array<const Site*, 4> s{};
    bool any_virtual = false;
    for (std::size_t j = 0; j < 4; ++j) {
      const d::VertexId v = tds.vertex(c, static_cast<int>(j));
      if (!is_sample_vertex(v)) {
        any_virtual = true;
        continue;
      }
      id[j] = sample_of(v);
      s[j] = &sites_[id[j]];
    }
    double d2[4][4] = {};
    for (std::size_t j = 0; j < 4; ++j)
      for (std::size_t l = j + 1; l < 4; ++l) {
        if (s[j] && s[l]) d2[j][l] = d2[l][j] = squared_distance(s[j]->p, s[l]->p);
      }
    for (int i = 0; i < 4; ++i) {
      const auto& fv = d::kFacetVertex[static_cast<std::size_t>(i)];
      const auto x = static_cast<std::size_t>(fv[0]), y = static_cast<std::size_t>(fv[1]),
                 w = static_cast<std::size_t>(fv[2]);
      if (any_virtual && (!s[x] || !s[y] || !s[w])) continue;
      if (has_long_edge(d2[x][y], d2[y][w], d2[x][w],
                        reach_factor * std::min({s[x]->rho, s[y]->rho, s[w]->rho})))
        continue;
      // Each facet once, from the cell with the smaller id unless the other is infinite
      // (tested after the lengths: it reads the neighbour's record).
      const d::CellId nb = tds.neighbour(c, i);
      if (nb.value < c.value && !tds.is_infinite(nb)) continue;
      output_test(c, i, sorted(id[x], id[y], id[w]), f);
    }
  }
}

// output_test on every triangle of a cell incident to a sample numbered `first` or more (a
// new sample), each once. These are the facets of every cell made since sample `first` was
// inserted (a cell is made in a new vertex's star), so every other triangle has both its
// cells, hence its Voronoi edge, unchanged since then. A triangle with a new vertex is taken
// in the star of its least new vertex u, from the smaller of its two cells (both contain u).
// One with none is the facet opposite v of a cell whose only new vertex is v; its other cell
// is in the star of its fourth vertex w too when w is new, and it is taken from the star of
// the smaller of v and w. It is added to `old`: the older triangles whose verdict may have
// changed (no set: each is appended once, in the order of the tests).
template <class F>
void Mesher::extract_around(std::uint32_t first, std::vector<Tri>& old, F&& f) {
  if (dt_.dimension() < 3) return;
  const d::Tds3& tds = dt_.tds();
  for (std::uint32_t v = first; v < samples_.size(); ++v) {
    if (dt_.state(v + off_) != d::RegularTriangulation::State::kVertex) continue;
    const d::VertexId vv = vertex_of_sample(v);
    tds.incident_cells(vv, star_);
    for (const d::CellId c : star_) {
      if (tds.is_infinite(c)) continue;  // its finite facet is also one of a finite star cell
      const int iv = tds.index_of(c, vv);
      for (int i = 0; i < 4; ++i) {
        Tri t;
        if (!facet_triangle(c, i, &t)) continue;
        if (i == iv) {
          if (t[2] >= first) continue;  // sorted: t[2] is the largest; a new vertex takes it
          const d::CellId nb = tds.neighbour(c, i);
          const d::VertexId w = tds.vertex(nb, tds.mirror_index(c, i));
          if (is_sample_vertex(w) && sample_of(w) >= first && sample_of(w) < v)
            continue;  // taken in w's star
          old.push_back(t);
        } else {
          std::uint32_t least_new = v;
          for (const std::uint32_t u : t) {
            if (u >= first) least_new = std::min(least_new, u);
          }
          const d::CellId nb = tds.neighbour(c, i);
          if (least_new != v || (!tds.is_infinite(nb) && nb.value < c.value)) continue;
        }
        output_test(c, i, t, f);
      }
    }
  }
}

// Last in, first out: the edges of the newest candidates come first, so the front grows around
// the latest sample and the work stays in the few cells, samples and mixed cells already in
// cache. In first-in-first-out order the front is a ring around the seed whose length grows
// with the surface, and each step reads records last touched one ring ago: that order took 12%
// more time on 1t7i and 20% more on 1iye (user time, 10 and 5 interleaved runs), for the same
// guarantees (none of them depends on the order).
void Mesher::drain_front() {
  while (!front_.empty()) {
    const auto [a, b] = front_.back();
    front_.pop_back();
    process(a, b);
    progress();
  }
}

SampleResult Mesher::run() {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const auto& comps = sk_.components();
  {
    // Grid cells of twice a gamma-ball's reach gamma rho / (1 - gamma) (ball_free) on a
    // typical patch: the sphere patches' rho is the shrunk radius, that of the median sphere
    // (the largest would do on a molecule, whose radii differ little; one sphere 50 times the
    // others made each query read every sample of their cluster: 92% of the run). A query
    // then meets 2 cells per axis there, 8 hash probes, most of them misses (cells of one
    // reach, 2 to 3 per axis, cost 2-4% more time; of half a ball, 5 to 6 per axis, 150
    // probes per query were 5% of the run).
    std::vector<double> w;
    for (const WeightedPoint& b : sk_.spheres()) {
      if (b.w > 0) w.push_back(b.w);
    }
    double r = 0;
    if (!w.empty()) {
      const auto mid = w.begin() + static_cast<std::ptrdiff_t>(w.size() / 2);
      std::nth_element(w.begin(), mid, w.end());
      r = *mid;
    }
    r = std::sqrt(std::max(r, 1e-300) * sk_.shrink());
    grid_.reset(std::max(2 * g_ * r / (1 - g_), 1e-9 * sk_.scale()));
  }
  if (opt_.scaffold) insert_scaffold();
  for (std::uint32_t k = 0; k < comps.size(); ++k) {
    if (!meshes_component(comps[k], opt_.cavities)) continue;
    seed(comps[k], k);
    drain_front();
  }
  const auto t1 = clock::now();

  // Gaps: the front can stop short (a placement discarded for a neighbouring ball on a curved
  // or graded patch). A restricted triangle with circumradius at least eps/(1-eps) rho_abc
  // (Lemma 4.2.1's bound) marks one; its witness z is a skin point with no sample nearer than
  // |z - a| > gamma rho, so inserting it keeps every gamma-ball empty (checked) and the front
  // then continues from it (Delaunay refinement on the restricted triangulation).
  // The last round that inserts nothing has extracted the output: the restricted Delaunay
  // triangulation of the samples.
  // A restricted triangle (sorted indices), and whether the skin's outward normal at its
  // witness asks for the order t0 t2 t1 (decided at once: the witness is not kept, 24 bytes
  // a triangle at the peak of memory).
  struct Restricted {
    Tri t;
    bool flip;
  };
  std::vector<Restricted> found;
  std::vector<std::pair<Point3, std::uint32_t>> gaps;
  auto visit = [&](std::vector<Restricted>& into) {
    return [&](const Tri& t, bool flip, const Point3* gap) {
      into.push_back({t, flip});
      if (gap) gaps.emplace_back(*gap, t[0]);
    };
  };
  found.reserve(candidate_count_ + candidate_count_ / 8);  // about the output's size
  extract(visit(found));
  const auto t1x = clock::now();
  // Later rounds re-test only the triangles of the cells the round made: a triangle that the
  // round destroyed, or that is a facet of a new cell, is replaced by the re-test, and every
  // other one has both cells, hence its Voronoi edge and its verdict, unchanged.
  std::size_t rounds = 0;
  std::vector<Tri> destroyed;
  if (!gaps.empty()) dt_.set_cavity_record(d::CavityRecord::kAll);
  for (; !gaps.empty() && rounds < 32; ++rounds) {
    const auto first = static_cast<std::uint32_t>(samples_.size());
    destroyed.clear();
    destroyed_log_ = &destroyed;
    destroyed_below_ = first;
    const std::vector<std::pair<Point3, std::uint32_t>> pending = std::move(gaps);
    gaps.clear();
    std::size_t inserted = 0;
    for (const auto& [z, a] : pending) {
      if (insert(z, samples_[a].component, a, samples_[a].cell)) ++inserted;
      drain_front();
    }
    destroyed_log_ = nullptr;
    stats_.gap_points += inserted;
    if (samples_.size() == first) break;  // nothing changed
    // The triangles whose verdict may have changed, as a sorted list (a hash set of them was
    // the peak of memory: 32 bytes a triangle against 12).
    std::vector<Tri>& stale = destroyed;
    std::vector<Restricted> fresh;
    extract_around(first, stale, visit(fresh));
    std::sort(stale.begin(), stale.end());
    stale.erase(std::unique(stale.begin(), stale.end()), stale.end());
    std::erase_if(found, [&](const Restricted& r) {
      return std::binary_search(stale.begin(), stale.end(), r.t);
    });
    found.insert(found.end(), fresh.begin(), fresh.end());
  }
  // A canonical order: the triangles by their sample indices, whatever the cell ids.
  std::sort(found.begin(), found.end(), [](const Restricted& x, const Restricted& y) {
    return std::tie(x.t[0], x.t[1], x.t[2]) < std::tie(y.t[0], y.t[1], y.t[2]);
  });
  const auto t1b = clock::now();

  // The output, oriented by the skin's normal at the witness. The triangulation and the
  // front's structures go first: the mesh is built in their memory (peak memory per vertex).
  std::vector<Tri> faces;
  faces.reserve(found.size());
  for (const auto& [t, flip] : found) faces.push_back(flip ? Tri{t[0], t[2], t[1]} : t);
  found = {};
  release_front();
  // Compact the vertices used.
  SampleResult out;
  std::vector<std::uint32_t> remap(samples_.size(), ~std::uint32_t{0});
  std::size_t used = 0;
  for (const Tri& f : faces) {
    for (const std::uint32_t v : f) {
      if (remap[v] == ~std::uint32_t{0}) remap[v] = static_cast<std::uint32_t>(used++);
    }
  }
  SurfaceMesh& m = out.mesh;
  m.positions.resize(used);
  m.normals.resize(used);
  m.rho.resize(used);
  m.component.resize(used);
  m.atom.resize(used);
  for (std::uint32_t v = 0; v < samples_.size(); ++v) {
    const std::uint32_t k = remap[v];
    if (k == ~std::uint32_t{0}) continue;
    const Sample& s = samples_[v];
    m.positions[k] = sites_[v].p;
    m.normals[k] = s.n;
    m.rho[k] = sites_[v].rho;
    m.component[k] = s.component;
    m.atom[k] = sk_.nearest_sphere(sites_[v].p, s.cell);
  }
  samples_ = {};
  sites_ = {};
  m.triangles.reserve(faces.size());
  for (const Tri& f : faces) m.triangles.push_back({remap[f[0]], remap[f[1]], remap[f[2]]});
  faces = {};
  remap = {};
  // Per-component summaries: vertices, triangles, and the distinct (component, edge) pairs
  // (the half-edges of one edge are adjacent; a component is the one of a triangle's vertices).
  std::vector<ComponentSummary> summary(comps.size());
  std::vector<std::size_t> edge_count(comps.size(), 0);
  for (const auto& f : m.triangles) ++summary[m.component[f[0]]].triangles;
  {
    const std::vector<HalfEdge> he = sorted_half_edges(m.triangles, used);
    for (std::size_t g0 = 0; g0 < he.size();) {
      std::size_t g1 = g0 + 1;
      while (g1 < he.size() && he[g1].lo == he[g0].lo && he[g1].hi == he[g0].hi) ++g1;
      for (std::size_t g = g0; g < g1; ++g) {
        const std::uint32_t k = m.component[m.triangles[he[g].triangle][0]];
        bool seen = false;
        for (std::size_t h = g0; h < g && !seen; ++h)
          seen = m.component[m.triangles[he[h].triangle][0]] == k;
        if (!seen) ++edge_count[k];
      }
      g0 = g1;
    }
  }
  for (const std::uint32_t c : m.component) ++summary[c].vertices;
  for (std::uint32_t k = 0; k < comps.size(); ++k) {
    ComponentSummary& cs = summary[k];
    if (cs.triangles == 0 && cs.vertices == 0) continue;
    cs.component = k;
    cs.cavity = comps[k].kind == skin::SkinComponent::Kind::kCavity;
    cs.euler = static_cast<long long>(cs.vertices) - static_cast<long long>(edge_count[k]) +
               static_cast<long long>(cs.triangles);
    out.components.push_back(cs);
  }
  const auto t2 = clock::now();
  stats_.seconds_sampling = std::chrono::duration<double>(t1 - t0).count();
  stats_.seconds_gaps = std::chrono::duration<double>(t1b - t1x).count();
  stats_.seconds_extraction = std::chrono::duration<double>((t1x - t1) + (t2 - t1b)).count();
  stats_.gap_rounds = rounds;
  stats_.scaffold_cuts = scaffold_cuts_;
  stats_.witnesses_reused = witnesses_reused_;
  out.stats = stats_;
  out.angle_bound_deg = angle_bound_deg(g_, e_);
  return out;
}

}  // namespace

bool meshes_component(const skin::SkinComponent& c, Cavities which) {
  const bool cavity = c.kind == skin::SkinComponent::Kind::kCavity;
  return !((which == Cavities::kRemove && cavity) || (which == Cavities::kOnly && !cavity));
}

std::size_t meshed_components(const skin::Skin& skin, Cavities which) {
  std::size_t n = 0;
  for (const skin::SkinComponent& c : skin.components()) n += meshes_component(c, which) ? 1u : 0u;
  return n;
}

// With a scaffold the result is taken only when nothing shows that the scaffold mattered: no
// test window was cut by a scaffold cell (then every verdict on a triangle of the samples is
// the one without it), and the output is a closed oriented manifold with one component per
// meshed skin component. Its triangles are restricted Delaunay for the samples alone (a
// witness nearest to a, b, c among samples and scaffold is nearest among the samples), so a
// closed surface of them, one per component, is the samples' whole restricted Delaunay
// triangulation. Otherwise the run is repeated without the scaffold.
SampleResult sample_mesh(const skin::Skin& skin, const SampleOptions& options) {
  const std::string why = check_parameters(options.gamma, options.epsilon);
  if (!why.empty()) throw std::invalid_argument(why);
  SampleResult r = Mesher(skin, options).run();
  r.topology = analyse_topology(r.mesh);
  if (r.stats.scaffold == 0) return r;
  const MeshTopology& topo = r.topology;
  if (r.stats.scaffold_cuts == 0 && topo.closed_oriented_manifold() &&
      topo.components == meshed_components(skin, options.cavities))
    return r;
  SampleOptions plain = options;
  plain.scaffold = false;
  const SampleStats first = r.stats;
  r = Mesher(skin, plain).run();
  r.topology = analyse_topology(r.mesh);
  r.stats.scaffold_rerun = true;
  r.stats.scaffold_cuts = first.scaffold_cuts;
  return r;
}

}  // namespace skinmesh::mesh
