// SPDX-License-Identifier: MIT
// Components of the skin with a seed point on each (thesis §4.3).
//
// The body of the skin lies in the union of balls (pi_lambda = sum lambda_i pi_i, so a shrunk
// combination ball is covered by its own balls) and the two are homotopy equivalent, as are
// their complements; body components are thus named by the dual complex's components, and
// complement components by its voids (plus the unbounded one). In R^3 the regions -- body
// components and complement components -- are the nodes of a tree whose edges are the
// components of the skin (Jordan-Brouwer: every closed connected surface separates space in
// two). The tree is read off the dual complex: a component C and a complement region R are
// adjacent when a vertex of C is a vertex of a tetrahedron of R (or lies on the hull, for the
// unbounded region). Rooted at the unbounded region, an edge is the outer skin of C when R is
// C's parent, and the skin of cavity R otherwise; there are b0 + b2 edges.
//
// The seed of edge (C, R): a segment from the centre z_i of a sphere of C (inside the body,
// F(z_i) <= -s w_i) to a point of R outside every ball (the power vertex of a tetrahedron of R,
// or a point beyond the box for the unbounded region). Along it the regions visited form a
// walk in the tree from C to R; since C and R are adjacent, after the walk leaves C for the
// last time it is in R. So the exit point of the last stretch of the segment that lies in the
// body and in component C is on the skin component (C, R). The body component of a stretch is
// that of a ball containing its middle point.
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <unordered_map>

#include "skin_impl.hpp"

namespace skinmesh::skin {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Candidate {
  std::uint32_t sphere = kNone;  // a sphere of the component, largest weight preferred
  double w = -kInf;
  Point3 target;  // a point of the region outside every ball
  bool has_target = false;
};

void consider(Candidate& c, std::uint32_t sphere, double w, const Point3* target) {
  const bool better = target ? (!c.has_target || w > c.w) : (!c.has_target && w > c.w);
  if (!better) return;
  c.sphere = sphere;
  c.w = w;
  if (target) {
    c.target = *target;
    c.has_target = true;
  }
}

}  // namespace

void Skin::build_components() {
  components_.clear();
  const delaunay::Topology& topo = topology_;
  const auto b0 = static_cast<std::size_t>(topo.betti[0]);
  const auto b2 = static_cast<std::size_t>(topo.betti[2]);
  if (b0 == 0) return;
  const Impl& m = *impl_;

  std::vector<Candidate> unbounded(b0);
  std::unordered_map<std::uint64_t, Candidate> bounded;  // key: component << 32 | void
  const auto tets = alpha_->tetrahedra();
  for (std::size_t v = 0; v < topo.voids.size(); ++v) {
    const delaunay::Void& vd = topo.voids[v];
    for (const std::uint32_t T : vd.tetrahedra) {
      const Point3 target = m.centre[3][T];
      for (const std::uint32_t i : tets[T]) {
        const std::uint32_t C = topo.component[i];
        if (C == delaunay::kOutside) continue;
        if (vd.bounded) {
          consider(bounded[(std::uint64_t{C} << 32) | v], i, spheres_[i].w, &target);
        } else {
          consider(unbounded[C], i, spheres_[i].w, &target);
        }
      }
    }
  }
  // The hull touches the unbounded region (below dimension 3, everything does).
  const auto tris = alpha_->triangles();
  const auto cof = alpha_->triangle_cofaces();
  auto hull_vertex = [&](std::uint32_t i) {
    const std::uint32_t C = topo.component[i];
    if (C != delaunay::kOutside) consider(unbounded[C], i, spheres_[i].w, nullptr);
  };
  if (alpha_->dimension() == 3) {
    for (std::size_t t = 0; t < tris.size() && t < cof.size(); ++t) {
      if (cof[t][0] != delaunay::kOutside && cof[t][1] != delaunay::kOutside) continue;
      for (const std::uint32_t i : tris[t]) hull_vertex(i);
    }
  } else {
    for (const std::uint32_t i : alpha_->vertices()) hull_vertex(i);
  }

  // The region tree, rooted at the unbounded region. Nodes: components 0..b0-1, bounded
  // voids b0..b0+b2-1, the unbounded region b0+b2.
  struct Edge {
    std::uint32_t body, region;  // region: void index, or b2 for the unbounded one
    Candidate cand;
  };
  std::vector<Edge> edges;
  for (std::uint32_t C = 0; C < b0; ++C) {
    if (unbounded[C].sphere != kNone)
      edges.push_back({C, static_cast<std::uint32_t>(b2), unbounded[C]});
  }
  for (const auto& [key, cand] : bounded) {
    edges.push_back({static_cast<std::uint32_t>(key >> 32),
                     static_cast<std::uint32_t>(key & 0xffffffffu), cand});
  }
  const std::size_t nodes = b0 + b2 + 1;
  std::vector<std::vector<std::uint32_t>> adj(nodes);
  for (const Edge& e : edges) {
    adj[e.body].push_back(static_cast<std::uint32_t>(b0 + e.region));
    adj[b0 + e.region].push_back(e.body);
  }
  std::vector<std::uint32_t> parent(nodes, kNone);
  std::deque<std::uint32_t> queue{static_cast<std::uint32_t>(b0 + b2)};
  parent[b0 + b2] = static_cast<std::uint32_t>(b0 + b2);
  while (!queue.empty()) {
    const std::uint32_t n = queue.front();
    queue.pop_front();
    for (const std::uint32_t k : adj[n]) {
      if (parent[k] != kNone) continue;
      parent[k] = n;
      queue.push_back(k);
    }
  }

  std::vector<SkinComponent> outer, cavity;
  for (const Edge& e : edges) {
    const std::uint32_t region_node = static_cast<std::uint32_t>(b0 + e.region);
    SkinComponent sc;
    sc.body = e.body;
    if (parent[e.body] == region_node) {
      sc.kind = SkinComponent::Kind::kOuter;
      sc.region = e.region == b2 ? kNone : e.region;
    } else if (parent[region_node] == e.body) {
      sc.kind = SkinComponent::Kind::kCavity;
      sc.region = e.region;
    } else {
      continue;  // not a tree edge: cannot happen for a complex in R^3
    }
    const WeightedPoint& b = spheres_[e.cand.sphere];
    const Point3 a = b.p;
    const Point3 far = e.cand.has_target
                           ? e.cand.target
                           : Point3{a.x, box_max_.y + scale_, a.z};  // beyond every ball
    // F(z_i) <= -s w_i (the combination lambda = e_i), so z_i is in the body unless w_i <= 0.
    if (!(b.w > 0)) continue;
    const MixedCell from = vertex_cell(e.cand.sphere);
    const std::vector<Crossing> xs = intersect_segment_from(a, far, from);
    // Stretches in the body: [0, xs[0]], [xs[1], xs[2]], ...; each ends at an exit crossing.
    std::optional<Crossing> seed;
    double start = 0;
    for (std::size_t k = 0; k < xs.size(); k += 2) {
      const double mid = 0.5 * (start + xs[k].t);
      const Point3 pm = a + mid * (far - a);
      if (body_component_near(pm, xs[k].cell) == e.body) seed = xs[k];
      if (k + 1 < xs.size()) start = xs[k + 1].t;
    }
    if (!seed) continue;
    sc.seed = seed->point;
    sc.cell = seed->cell;
    const Vec3 g = gradient_in(seed->cell, seed->point);
    sc.normal = g / norm(g);
    (sc.kind == SkinComponent::Kind::kOuter ? outer : cavity).push_back(sc);
  }
  std::sort(outer.begin(), outer.end(),
            [](const SkinComponent& x, const SkinComponent& y) { return x.body < y.body; });
  std::sort(cavity.begin(), cavity.end(),
            [](const SkinComponent& x, const SkinComponent& y) { return x.region < y.region; });
  components_ = std::move(outer);
  components_.insert(components_.end(), cavity.begin(), cavity.end());
}

}  // namespace skinmesh::skin
