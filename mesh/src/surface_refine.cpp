// SPDX-License-Identifier: MIT
// The local refinement to Conditions [L] and [U] (thesis §3.4.4); the plan is in
// surface_refine.hpp.
#include "surface_refine.hpp"

#include "mesh_normals.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

namespace skinmesh::mesh::detail {

namespace {

using Tri = LocalRefiner::Tri;
constexpr std::uint32_t kNone = LocalRefiner::kNone;
// A circumcentre this near a side (its barycentric coordinate across it) splits the side: a
// vertex inside so near it would make a sliver whose normal says nothing.
constexpr double kOnSide = 0.1;

double circumradius(const Point3& a, const Point3& b, const Point3& c) {
  const double la = norm(b - c), lb = norm(c - a), lc = norm(a - b);
  const double twice_area = norm(cross(b - a, c - a));
  return twice_area > 0 ? la * lb * lc / (2 * twice_area) : std::numeric_limits<double>::infinity();
}

bool short_edge(const SurfaceMesh& m, std::uint32_t a, std::uint32_t b) {
  return !(norm(m.positions[a] - m.positions[b]) / 2 >
           kConditionC / kConditionQ * std::max(m.rho[a], m.rho[b]));
}

bool large_triangle(const SurfaceMesh& m, const Tri& t) {
  const double rho = std::min({m.rho[t[0]], m.rho[t[1]], m.rho[t[2]]});
  return !(circumradius(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]) <
           kConditionC * kConditionQ * rho);
}

}  // namespace

LocalRefiner::LocalRefiner(const skin::Skin& skin, SurfaceMesh& m, FrontHooks* front)
    : skin_(skin), m_(m), front_(front) {
  star_.resize(m.vertex_count());
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t) add(t, m.triangles[t], false, false);
}

bool LocalRefiner::run(std::size_t max_operations) {
  for (std::size_t made = 0; made < max_operations;) {
    if (!flips_.empty()) {
      const auto [a, b] = flips_.back();
      flips_.pop_back();
      if (flip_if_not_delaunay(a, b)) ++made, ++counts_.flips;
    } else if (!contractions_.empty()) {
      const auto [a, b] = contractions_.back();
      contractions_.pop_back();
      if (contract(a, b)) ++made, ++counts_.contractions;
    } else if (!insertions_.empty()) {
      const auto [t, tri] = insertions_.back();
      insertions_.pop_back();
      if (insert(t, tri)) ++made, ++counts_.insertions;
    } else {
      counts_.finished = true;
      return true;
    }
  }
  counts_.finished = false;
  return false;
}

void LocalRefiner::clear() {
  flips_.clear();
  contractions_.clear();
  insertions_.clear();
}

void LocalRefiner::compact() {
  // The dead triangles go, and the vertices the contractions left without one (the stacks,
  // in the old numbering, too).
  clear();
  std::vector<std::uint32_t> id(m_.vertex_count(), kNone);
  SurfaceMesh out;
  for (std::uint32_t v = 0; v < m_.vertex_count(); ++v) {
    if (v >= star_.size() || star_[v].empty()) continue;
    id[v] = static_cast<std::uint32_t>(out.positions.size());
    out.positions.push_back(m_.positions[v]);
    out.normals.push_back(m_.normals[v]);
    out.rho.push_back(m_.rho[v]);
  }
  for (std::uint32_t t = 0; t < m_.triangles.size(); ++t)
    if (alive_[t]) out.triangles.push_back({id[m_.triangles[t][0]], id[m_.triangles[t][1]], id[m_.triangles[t][2]]});
  m_ = std::move(out);
  star_.clear();
  alive_.clear();
}

// ---- the mesh ------------------------------------------------------------------------------
void LocalRefiner::vertex_added() { star_.resize(m_.vertex_count()); }
std::uint32_t LocalRefiner::add_triangle(const Tri& tri) {
  const auto t = static_cast<std::uint32_t>(m_.triangles.size());
  add(t, tri, true, false);
  return t;
}
void LocalRefiner::replace_triangle(std::uint32_t t, const Tri& tri) {
  remove(t, false);
  add(t, tri, true, false);
}
void LocalRefiner::add(std::uint32_t t, const Tri& tri, bool fresh, bool notify) {
  if (fresh) {
    if (t == m_.triangles.size()) {
      m_.triangles.push_back(tri);
    } else {
      m_.triangles[t] = tri;
    }
  }
  if (alive_.size() <= t) alive_.resize(t + 1, 0);
  alive_[t] = 1;
  if (star_.size() < m_.vertex_count()) star_.resize(m_.vertex_count());
  for (const std::uint32_t v : tri) star_[v].push_back(t);
  if (notify && front_) front_->triangle_changed(tri, 1);
}
void LocalRefiner::remove(std::uint32_t t, bool notify) {
  alive_[t] = 0;
  for (const std::uint32_t v : m_.triangles[t]) {
    auto& s = star_[v];
    s.erase(std::remove(s.begin(), s.end(), t), s.end());
  }
  if (notify && front_) front_->triangle_changed(m_.triangles[t], -1);
}
std::uint32_t LocalRefiner::new_triangle(const Tri& tri) {
  const auto t = static_cast<std::uint32_t>(m_.triangles.size());
  add(t, tri, true, true);
  return t;
}
void LocalRefiner::replace(std::uint32_t t, const Tri& tri) {
  remove(t, true);
  add(t, tri, true, true);
}
std::uint32_t LocalRefiner::side(std::uint32_t a, std::uint32_t b) const {
  for (const std::uint32_t t : star_[a]) {
    const Tri& x = m_.triangles[t];
    for (int j = 0; j < 3; ++j)
      if (x[static_cast<std::size_t>(j)] == a && x[static_cast<std::size_t>((j + 1) % 3)] == b) return t;
  }
  return kNone;
}
std::uint32_t LocalRefiner::third(const Tri& t, std::uint32_t a, std::uint32_t b) {
  for (const std::uint32_t v : t)
    if (v != a && v != b) return v;
  return kNone;
}
bool LocalRefiner::adjacent(std::uint32_t a, std::uint32_t b) const {
  return side(a, b) != kNone || side(b, a) != kNone;
}
std::vector<std::uint32_t> LocalRefiner::neighbours(std::uint32_t v) const {
  std::vector<std::uint32_t> out;
  for (const std::uint32_t t : star_[v])
    for (const std::uint32_t x : m_.triangles[t])
      if (x != v && std::find(out.begin(), out.end(), x) == out.end()) out.push_back(x);
  return out;
}
bool LocalRefiner::faces_out(const Tri& t) const { return faces_normals(m_, t); }
std::uint32_t LocalRefiner::add_vertex(const skin::Crossing& c) {
  m_.positions.push_back(c.point);
  m_.normals.push_back(skin_.normal_in(c.cell, c.point));
  m_.rho.push_back(skin_.local_length_scale_in(c.cell, c.point));
  star_.emplace_back();
  return static_cast<std::uint32_t>(m_.positions.size() - 1);
}
void LocalRefiner::drop_last_vertex() {
  m_.positions.pop_back();
  m_.normals.pop_back();
  m_.rho.pop_back();
  star_.pop_back();
}

// ---- the stacks --------------------------------------------------------------------------
void LocalRefiner::push_triangle(std::uint32_t t) {
  const Tri& x = m_.triangles[t];
  for (int j = 0; j < 3; ++j) {
    const std::uint32_t a = x[static_cast<std::size_t>(j)], b = x[static_cast<std::size_t>((j + 1) % 3)];
    if (a < b) flips_.push_back({a, b});
    if (a < b && short_edge(m_, a, b)) contractions_.push_back({a, b});
  }
  if (large_triangle(m_, x)) insertions_.push_back({t, x});
}
void LocalRefiner::push_star(std::uint32_t v) {
  for (const std::uint32_t t : star_[v]) {
    push_triangle(t);
    // The edges across from v too (a flip there may now be due).
    const Tri& x = m_.triangles[t];
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t a = x[static_cast<std::size_t>(j)], b = x[static_cast<std::size_t>((j + 1) % 3)];
      if (a != v && b != v) flips_.push_back({std::min(a, b), std::max(a, b)});
    }
  }
}

// ---- the operations ----------------------------------------------------------------------
// The angle at c of triangle (a, b, c), in radians.
double LocalRefiner::angle_at(std::uint32_t c, std::uint32_t a, std::uint32_t b) const {
  const Vec3 u = m_.positions[a] - m_.positions[c], v = m_.positions[b] - m_.positions[c];
  return std::atan2(norm(cross(u, v)), dot(u, v));
}

// Edge ab of t1 = (a, b, c) and t2 = (b, a, d): flipped to cd when the angles at c and d
// add up to more than pi (not locally Delaunay).
bool LocalRefiner::flip_if_not_delaunay(std::uint32_t a, std::uint32_t b) {
  std::uint32_t t1 = side(a, b), t2 = side(b, a);
  if (t1 == kNone || t2 == kNone) return false;
  const std::uint32_t c = third(m_.triangles[t1], a, b), d = third(m_.triangles[t2], a, b);
  if (c == d || adjacent(c, d)) return false;
  if (!(angle_at(c, a, b) + angle_at(d, a, b) > std::numbers::pi + 1e-9)) return false;
  // Only a flip whose new edge is locally Delaunay in its turn: on a quad bent out of its
  // plane both diagonals can fail the test, and two flips could undo each other (on the
  // closed meshes of 112 inputs this refused nothing; docs/thesis.md).
  if (!(angle_at(a, c, d) + angle_at(b, c, d) < std::numbers::pi - 1e-9)) return false;
  const Tri n1{a, d, c}, n2{d, b, c};
  if (!faces_out(n1) || !faces_out(n2)) return false;
  replace(t1, n1);
  replace(t2, n2);
  push_triangle(t1);
  push_triangle(t2);
  for (const auto& [x, y] : {std::pair{a, d}, std::pair{d, b}, std::pair{b, c}, std::pair{c, a}})
    flips_.push_back({std::min(x, y), std::max(x, y)});
  return true;
}

// Edge ab, [L] refusing it: b (or else a) is removed, its triangles given to the other.
bool LocalRefiner::contract(std::uint32_t a, std::uint32_t b) {
  if (!adjacent(a, b) || !short_edge(m_, a, b)) return false;
  return collapse(b, a) || collapse(a, b);
}
// Vertex gone merged into vertex kept, along their edge.
// A front vertex is never the one removed (§3.4.4: the front stays where the sweep put it).
bool LocalRefiner::collapse(std::uint32_t gone, std::uint32_t kept) {
  if (front_ && front_->on_front(gone)) return false;
  const std::uint32_t t1 = side(kept, gone), t2 = side(gone, kept);
  if (t1 == kNone || t2 == kNone) return false;
  const std::uint32_t c = third(m_.triangles[t1], kept, gone), d = third(m_.triangles[t2], kept, gone);
  // The link condition: the two ends share exactly the two opposite vertices.
  const auto ng = neighbours(gone), nk = neighbours(kept);
  std::size_t common = 0;
  for (const std::uint32_t x : ng)
    if (std::find(nk.begin(), nk.end(), x) != nk.end()) ++common;
  // (A vertex of degree 3 would be left with 2; a front vertex needs one triangle left.)
  const auto too_few = [&](std::uint32_t x) {
    return front_ && front_->on_front(x) ? star_[x].size() < 2 : star_[x].size() <= 3;
  };
  if (common != 2 || too_few(c) || too_few(d)) return false;
  std::vector<std::pair<std::uint32_t, Tri>> moved;
  for (const std::uint32_t t : star_[gone]) {
    if (t == t1 || t == t2) continue;
    Tri x = m_.triangles[t];
    for (std::uint32_t& v : x)
      if (v == gone) v = kept;
    if (!faces_out(x)) return false;
    moved.push_back({t, x});
  }
  // (A triangle it makes larger than [U] allows goes on the insertion stack, §3.4.4.)
  remove(t1, true);
  remove(t2, true);
  for (const auto& [t, x] : moved) replace(t, x);
  push_star(kept);
  return true;
}

// Triangle tri (slot t), [U] refusing it: a vertex at its circumcentre on the skin (Cheng et
// al.'s point equidistant from its corners, found along the triangle's normal), inserted into
// the triangle the circumcentre lies in (a walk from tri across the sides it lies beyond), or
// onto the side it lies on. Refused (the triangle stays) when the new vertex would make an
// edge [L] refuses or a triangle turned away from the skin: that keeps the stacks from
// undoing each other.
bool LocalRefiner::insert(std::uint32_t t, const Tri& tri) {
  if (!alive_[t] || m_.triangles[t] != tri || !large_triangle(m_, tri)) return false;
  inserting_ = t;
  waiting_ = false;
  if (insert_circumcentre(t, tri)) return true;
  // (Waiting for the front to pass, it is pushed again then.)
  return !waiting_ && split_longest(tri);
}
// Otherwise (a circumcentre too far to walk to, or whose vertex would turn a triangle away):
// the midpoint of the longest side, on the skin along its ends' normals.
bool LocalRefiner::split_longest(const Tri& tri) {
  std::size_t k = 0;
  double longest = -1;
  for (std::size_t j = 0; j < 3; ++j) {
    const double e = norm(m_.positions[tri[j]] - m_.positions[tri[(j + 1) % 3]]);
    if (e > longest) longest = e, k = j;
  }
  return split_at_midpoint(tri[k], tri[(k + 1) % 3]);
}
// Side p -> q split at its midpoint, on the skin along its ends' normals (a front edge's too:
// split() hands it to split_front).
bool LocalRefiner::split_at_midpoint(std::uint32_t p, std::uint32_t q) {
  const double l = norm(m_.positions[q] - m_.positions[p]);
  const Point3 mid = m_.positions[p] + 0.5 * (m_.positions[q] - m_.positions[p]);
  const Vec3 dir = m_.normals[p] + m_.normals[q];
  if (!(norm(dir) > 0)) return false;
  const auto on = skin_.project(mid, dir / norm(dir));
  if (!on || !(norm(on->point - mid) <= l / 2)) return false;
  return split(p, q, *on);
}
bool LocalRefiner::insert_circumcentre(std::uint32_t t, const Tri& tri) {
  const Point3 &a = m_.positions[tri[0]], &b = m_.positions[tri[1]], &c = m_.positions[tri[2]];
  const Vec3 ab = b - a, ac = c - a, n = cross(ab, ac);
  if (!(squared_norm(n) > 0)) return false;
  const Point3 o = a + (squared_norm(ac) * cross(n, ab) + squared_norm(ab) * cross(ac, n)) /
                           (2 * squared_norm(n));
  // The walk, in the planes of the triangles passed.
  std::uint32_t at = t;
  int side_on = -1;
  for (int step = 0;; ++step) {
    if (step > 64) return false;
    const Tri& x = m_.triangles[at];
    const Point3 &p0 = m_.positions[x[0]], &p1 = m_.positions[x[1]], &p2 = m_.positions[x[2]];
    const Vec3 u = cross(p1 - p0, p2 - p0);
    const Point3* q[3] = {&p0, &p1, &p2};
    // w: o's barycentric coordinate for the corner across side j (below 0: beyond it).
    int out = -1;
    double worst = 0, least = kOnSide;
    side_on = -1;
    for (int j = 0; j < 3; ++j) {
      const Point3& s0 = *q[j];
      const Point3& s1 = *q[(j + 1) % 3];
      const double w = dot(cross(s1 - s0, o - s0), u) / squared_norm(u);
      if (w < worst) worst = w, out = j;
      if (w >= 0 && w < least) least = w, side_on = j;
    }
    if (out < 0) break;
    const std::uint32_t next =
        side(x[static_cast<std::size_t>((out + 1) % 3)], x[static_cast<std::size_t>(out)]);
    if (next == kNone) {
      // Beyond the partial mesh, across a front edge: that edge is split instead (§3.4.4).
      return front_ && split_at_midpoint(x[static_cast<std::size_t>(out)],
                                         x[static_cast<std::size_t>((out + 1) % 3)]);
    }
    at = next;
  }
  const Tri x = m_.triangles[at];
  const Point3 &p0 = m_.positions[x[0]], &p1 = m_.positions[x[1]], &p2 = m_.positions[x[2]];
  Vec3 u = cross(p1 - p0, p2 - p0);
  u = u / norm(u);
  const auto on = skin_.project(o, u);
  const double R = norm(o - a);
  if (!on || !(norm(on->point - o) <= R)) return false;
  if (side_on >= 0)
    return split(x[static_cast<std::size_t>(side_on)], x[static_cast<std::size_t>((side_on + 1) % 3)], *on);
  const auto v = static_cast<std::uint32_t>(m_.vertex_count());
  const Tri n1{v, x[0], x[1]}, n2{v, x[1], x[2]}, n3{v, x[2], x[0]};
  if (!accept(*on, {n1, n2, n3}, {x[0], x[1], x[2]})) return false;
  replace(at, n1);
  new_triangle(n2);
  new_triangle(n3);
  push_star(v);
  return true;
}
// Side pq split at the skin point c (its two triangles into four).
// On a front edge (one triangle), split_front.
bool LocalRefiner::split(std::uint32_t p, std::uint32_t q, const skin::Crossing& c) {
  const std::uint32_t t1 = side(p, q), t2 = side(q, p);
  if (front_ && t1 != kNone && t2 == kNone) return split_front(p, q, c);
  if (front_ && t1 == kNone && t2 != kNone) return split_front(q, p, c);
  if (t1 == kNone || t2 == kNone) return false;
  const std::uint32_t w = third(m_.triangles[t1], p, q), z = third(m_.triangles[t2], p, q);
  const auto x = static_cast<std::uint32_t>(m_.vertex_count());
  const Tri n1{p, x, w}, n2{x, q, w}, n3{q, x, z}, n4{x, p, z};
  if (!accept(c, {n1, n2, n3, n4}, {p, q, w, z})) return false;
  replace(t1, n1);
  replace(t2, n3);
  new_triangle(n2);
  new_triangle(n4);
  push_star(x);
  return true;
}

// Front edge p -> q (its triangle (p, q, w)) split at skin point c: (p, c, w) and (c, q, w),
// and the front p -> c -> q (the thesis's split of a front edge in place of an insertion
// beyond the partial mesh, §3.4.4). Refused as split() is.
bool LocalRefiner::split_front(std::uint32_t p, std::uint32_t q, const skin::Crossing& c) {
  const std::uint32_t t = side(p, q);
  if (t == kNone || side(q, p) != kNone) return false;
  if (!front_->may_split(p, q)) return wait(p, q);
  const std::uint32_t w = third(m_.triangles[t], p, q);
  const auto x = static_cast<std::uint32_t>(m_.vertex_count());
  const Tri n1{p, x, w}, n2{x, q, w};
  if (!accept(c, {n1, n2}, {p, q, w})) return false;
  replace(t, n1);
  new_triangle(n2);
  front_->front_split(p, q, x);
  ++counts_.front_splits;
  push_star(x);
  return true;
}
// The insertion being tried waits for front edge p -> q to leave the front (false: nothing
// was made).
bool LocalRefiner::wait(std::uint32_t p, std::uint32_t q) {
  if (!waiting_ && inserting_ != kNone) {
    front_->wait_for(p, q, inserting_);
    ++counts_.waits;
  }
  waiting_ = true;
  return false;
}
// A new vertex at skin point c (the mesh's next), kept only when the triangles it is to make
// all face out and its edges to `ends` all pass [L] (and then reported to the front).
bool LocalRefiner::accept(const skin::Crossing& c, std::initializer_list<Tri> made,
                          std::initializer_list<std::uint32_t> ends) {
  const std::uint32_t x = add_vertex(c);
  bool ok = true;
  for (const Tri& t : made) ok = ok && faces_out(t);
  for (const std::uint32_t y : ends) ok = ok && !short_edge(m_, x, y);
  if (!ok) {
    drop_last_vertex();
    return false;
  }
  if (front_) front_->vertex_added(x, c);
  return true;
}

RefineCounts refine_to_conditions(const skin::Skin& skin, SurfaceMesh& mesh,
                                  std::size_t max_operations) {
  if (max_operations == 0) max_operations = 20 * std::max<std::size_t>(mesh.triangle_count(), 1);
  LocalRefiner r(skin, mesh);
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) r.push_triangle(t);
  r.run(max_operations);
  r.compact();
  return r.counts();
}

ConditionCheck check_conditions(const SurfaceMesh& m) {
  ConditionCheck c;
  for (const Tri& t : m.triangles) {
    c.large_triangles += large_triangle(m, t);
    // Each edge once: from its side whose tail has the smaller id (a closed mesh has both).
    for (std::size_t j = 0; j < 3; ++j)
      if (t[j] < t[(j + 1) % 3]) c.short_edges += short_edge(m, t[j], t[(j + 1) % 3]);
  }
  return c;
}

}  // namespace skinmesh::mesh::detail
