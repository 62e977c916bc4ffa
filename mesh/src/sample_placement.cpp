// SPDX-License-Identifier: MIT
// The sample mesher's front and point placement (sample_placement.hpp).
#include "sample_placement.hpp"

#include <algorithm>
#include <utility>
#include <cmath>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "skinmesh/mesh/sample_tolerances.hpp"

namespace skinmesh::mesh::detail {

namespace d = skinmesh::delaunay;

namespace {

// Grid cells of twice a gamma-ball's reach gamma rho / (1 - gamma) (ball_free) on a typical
// patch: the sphere patches' rho is the shrunk radius, that of the median sphere (the largest
// would do on a molecule, whose radii differ little, but one sphere far larger than the others
// would make each query read every sample of their cluster). A query then meets 2 cells per
// axis there, 8 hash probes, most of them misses (smaller cells cost more probes).
double grid_cell(const skin::Skin& sk, double gamma) {
  std::vector<double> w;
  for (const WeightedPoint& b : sk.spheres()) {
    if (b.w > 0) w.push_back(b.w);
  }
  double r = 0;
  if (!w.empty()) {
    const auto mid = w.begin() + static_cast<std::ptrdiff_t>(w.size() / 2);
    std::nth_element(w.begin(), mid, w.end());
    r = *mid;
  }
  r = std::sqrt(std::max(r, tolerance::kGridWeightFloor) * sk.shrink());
  return std::max(2 * gamma * r / (1 - gamma), tolerance::kGridCellFloor * sk.scale());
}

}  // namespace

SamplePlacement::SamplePlacement(const skin::Skin& skin, const SamplingParameters& parameters,
                                 double progress_seconds, std::string progress_label,
                                 SampleSet& samples,
                                 SampleTriangulation& triangulation, CandidateTriangles& candidates,
                                 FrontEdges& front)
    : sk_(skin),
      par_(parameters),
      samples_(samples),
      tri_(triangulation),
      candidates_(candidates),
      front_(front),
      progress_seconds_(progress_seconds),
      progress_label_(std::move(progress_label)) {
  grid_.reset(grid_cell(skin, parameters.gamma));
}

// Greedy descent on the Delaunay graph of the samples: ends at the nearest sample.
std::uint32_t SamplePlacement::nearest(const Point3& x, std::uint32_t start) const {
  const std::vector<SampleSite>& sites = samples_.sites;
  const std::uint32_t off = tri_.scaffold;
  std::uint32_t cur = start;
  double best = squared_distance(x, sites[cur].p);
  for (;;) {
    std::uint32_t next = cur;
    for (const std::uint32_t su : tri_.dt.adjacent_spheres(cur + off)) {
      if (su < off || su - off >= samples_.size()) continue;  // scaffold, virtual vertices
      const std::uint32_t u = su - off;
      const double d2 = squared_distance(x, sites[u].p);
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
bool SamplePlacement::ball_free(const Point3& v, double rho_v, double slack) const {
  const double g = par_.gamma;
  const double reach = g * rho_v / (1 - g) * (1 + tolerance::kBallReach);
  bool free = true;
  const double own = slack * g * rho_v;
  const std::vector<SampleSite>& sites = samples_.sites;
  grid_.visit(v, reach, [&](std::uint32_t u) {
    // |u - v| < slack gamma max(rho_v, rho_u), squared (no root per sample).
    const double r = std::max(own, slack * g * sites[u].rho);
    if (squared_distance(sites[u].p, v) < r * r) free = false;
    return free;
  });
  return free;
}

// t's normal, turned to the side of its vertices' skin normals, of length twice its area: the
// front test only compares the signs of dot products (no root and division per triangle).
Vec3 SamplePlacement::oriented_normal(const SampleTriangle& t) const {
  const std::vector<SampleSite>& sites = samples_.sites;
  const Point3& a = sites[t[0]].p;
  const Vec3 n = cross(sites[t[1]].p - a, sites[t[2]].p - a);
  const std::vector<SampleAttributes>& at = samples_.attributes;
  const Vec3 avg = at[t[0]].n + at[t[1]].n + at[t[2]].n;
  return dot(n, avg) < 0 ? -n : n;
}

bool SamplePlacement::insert(const Point3& p, std::uint32_t component, std::uint32_t near,
                             skin::MixedCell hint_cell, bool hint_holds_p) {
  SampleAttributes s;
  const skin::MixedCell cell = hint_holds_p ? hint_cell : sk_.locate(p, hint_cell);
  if (!cell.valid()) return false;
  s.cell = cell;
  const double rho = sk_.local_length_scale_in(cell, p);
  const Vec3 g = sk_.gradient_in(cell, p);
  if (!(rho > 0) || !(norm(g) > 0)) return false;
  s.n = g / norm(g);
  s.component = component;
  if (!ball_free(p, rho)) {
    ++rejected_;
    return false;
  }
  std::optional<d::CellId> hint;
  if (!samples_.empty() && tri_.dt.dimension() == 3) {
    hint = tri_.dt.tds().incident_cell(tri_.vertex_of_sample(near));
  }
  const std::uint32_t index = tri_.dt.insert(WeightedPoint{p, 0}, hint) - tri_.scaffold;
  samples_.sites.push_back({p, rho});
  samples_.attributes.push_back(s);
  grid_.add(p, index);
  candidates_.add_sample();
  if (index != samples_.size() - 1) throw std::logic_error("sample mesher: index mismatch");
  if (sink_) sink_->sample(index, p);
  ++inserted_;
  if (!tri_.is_vertex(index)) return true;
  if (tri_.dt.dimension() == 3) candidates_.mark_star(index, true);
  return true;
}

// A front edge: dangling in the candidates, or shared by candidates folded by more than 90
// degrees. The new point goes across ab from the candidates (§4.4.2).
void SamplePlacement::process(std::uint32_t a, std::uint32_t b) {
  ++front_edges_;
  std::vector<SampleTriangle>& tris = tris_;
  tris.clear();
  for (const CandidateTriangles::Entry& e : candidates_.at(a)) {
    if (e.u == b || e.w == b) tris.push_back(sorted_triangle(a, e.u, e.w));
  }
  if (tris.empty()) return;
  if (tris.size() == 2 && dot(oriented_normal(tris[0]), oriented_normal(tris[1])) >= 0) return;
  const SampleAttributes& A = samples_.attributes[a];
  const SampleSite &As = samples_.sites[a], &Bs = samples_.sites[b];
  Vec3 ab = Bs.p - As.p;
  ab = ab - dot(ab, A.n) * A.n;  // in a's tangent plane
  const double len = norm(ab);
  if (!(len > 0)) return;
  const Vec3 u = ab / len;
  Vec3 w = cross(A.n, u);
  const Point3 t = As.p + 0.5 * ab;
  double side = 0;
  for (const SampleTriangle& tr : tris) {
    for (const std::uint32_t k : tr) {
      if (k != a && k != b) side += dot(samples_.sites[k].p - t, w);
    }
  }
  if (side > 0) w = -w;
  // The corner point m of the gamma-circles of a and b in the tangent plane.
  const double ra = par_.gamma * As.rho, rb = par_.gamma * Bs.rho;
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
      ++rejected_;
      continue;
    }
    const auto c = sk_.project(vp, A.n, A.cell);
    if (!c || norm(c->point - vp) > 0.5 * As.rho) continue;
    if (insert(c->point, A.component, a, c->cell, true)) return;
  }
}

// The seed and three points at distance h around it (at 0 and +-60 degrees in the tangent
// plane), projected on the skin along the seed's normal: two equilateral triangles of side
// about h, circumradius h / sqrt 3. The front starts only if their gamma-balls are empty and
// they are candidates. Empty balls: |p - q| >= gamma max(rho(p), rho(q)), and rho(q) <=
// rho + h (rho is 1-Lipschitz), so h >= gamma rho / (1 - gamma). Candidates: h / sqrt 3 below
// eps/(1-eps) rho_abc (Lemma 4.2.1), and the crossing within eps^2/2 rho_abc of the
// circumcentre (Lemma 4.2.2), which lies about R^2 / (2 rho) from it on a patch whose radius of
// curvature is at least rho: R < eps rho, so h < sqrt 3 eps rho, taken with a margin of 0.7
// (rho_abc is below rho by up to h). The interval is not empty: gamma / (1 - gamma) <= eps for
// gamma <= eps/(1+eps) (Theorem 4.2.2); h is its midpoint (0.197 rho for the defaults). A
// fixed h (a quarter of rho, once) made the seed triangles too large for eps below about 0.12,
// and then no candidate ever started the front.
void SamplePlacement::seed(const skin::SkinComponent& c, std::uint32_t index) {
  const double rho = sk_.local_length_scale(c.seed);
  const Vec3 n = c.normal;
  const Vec3 helper = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  Vec3 t1 = cross(n, helper);
  t1 = t1 / norm(t1);
  const Vec3 t2 = cross(n, t1);
  const double h =
      0.5 * (par_.gamma / (1 - par_.gamma) + 0.7 * std::sqrt(3.0) * par_.epsilon) * rho;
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
  if (tri_.dt.dimension() == 3) {
    for (std::uint32_t v = first; v < samples_.size(); ++v) candidates_.mark_star(v, false);
  }
}

void SamplePlacement::progress() {
  if (!(progress_seconds_ > 0)) return;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_progress_).count() < progress_seconds_) return;
  last_progress_ = now;
  std::cerr << progress_label_ << ": " << samples_.size() << " samples, " << candidates_.size()
            << " candidate triangles, front " << front_.size() << "\n";
}

// Last in, first out: the edges of the newest candidates come first, so the front grows around
// the latest sample and the work stays in the few cells, samples and mixed cells already in
// cache. In first-in-first-out order the front is a ring around the seed whose length grows
// with the surface, and each step reads records last touched one ring ago: that order took
// more time, for the same guarantees (none of them depends on the order).
//
// A hole (front_edges.hpp) is tried as soon as it is seen, before the edges: its witness is the
// point of the uncovered patch farthest from the samples around it, the place of the next
// sample that a front edge's placement would only approach from the patch's rim (taken after
// the edges instead, like a pass after the front, they left three times as many triangles in
// [20, 30) degrees on crambin: docs/performance.md).
void SamplePlacement::drain_front() {
  while (!front_.empty()) {
    if (front_.has_holes()) {
      const FrontEdges::Hole h = front_.pop_hole();
      if (insert(h.z, samples_.attributes[h.sample].component, h.sample, h.cell, true))
        ++hole_points_;
    } else {
      const auto [a, b] = front_.pop();
      process(a, b);
    }
    progress();
  }
}

}  // namespace skinmesh::mesh::detail
