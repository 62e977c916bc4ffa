// SPDX-License-Identifier: MIT
// The local refinement to Conditions [L] and [U] (thesis §3.4.4); the plan is in
// surface_refine.hpp.
#include "surface_refine.hpp"

#include "mesh_normals.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

namespace skinmesh::mesh::detail {

namespace {

using Tri = std::array<std::uint32_t, 3>;
constexpr std::uint32_t kNone = ~std::uint32_t{0};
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

class Refiner {
 public:
  Refiner(const skin::Skin& skin, SurfaceMesh& m) : skin_(skin), m_(m) {
    star_.resize(m.vertex_count());
    for (std::uint32_t t = 0; t < m.triangles.size(); ++t) add(t, m.triangles[t], false);
  }

  RefineCounts run(std::size_t max_operations) {
    for (std::uint32_t t = 0; t < m_.triangles.size(); ++t) push_triangle(t);
    std::size_t ops = 0;
    while (ops < max_operations) {
      if (!flips_.empty()) {
        const auto [a, b] = flips_.back();
        flips_.pop_back();
        if (flip_if_not_delaunay(a, b)) ++ops, ++counts_.flips;
      } else if (!contractions_.empty()) {
        const auto [a, b] = contractions_.back();
        contractions_.pop_back();
        if (contract(a, b)) ++ops, ++counts_.contractions;
      } else if (!insertions_.empty()) {
        const auto [t, tri] = insertions_.back();
        insertions_.pop_back();
        if (insert(t, tri)) ++ops, ++counts_.insertions;
      } else {
        counts_.finished = true;
        break;
      }
    }
    // The dead triangles go, and the vertices the contractions left without one.
    std::vector<std::uint32_t> id(m_.vertex_count(), kNone);
    SurfaceMesh out;
    for (std::uint32_t v = 0; v < m_.vertex_count(); ++v) {
      if (star_[v].empty()) continue;
      id[v] = static_cast<std::uint32_t>(out.positions.size());
      out.positions.push_back(m_.positions[v]);
      out.normals.push_back(m_.normals[v]);
      out.rho.push_back(m_.rho[v]);
    }
    for (std::uint32_t t = 0; t < m_.triangles.size(); ++t)
      if (alive_[t]) out.triangles.push_back({id[m_.triangles[t][0]], id[m_.triangles[t][1]], id[m_.triangles[t][2]]});
    m_ = std::move(out);
    return counts_;
  }

 private:
  // ---- the mesh ----------------------------------------------------------------------------
  void add(std::uint32_t t, const Tri& tri, bool fresh) {
    if (fresh) {
      if (t == m_.triangles.size()) {
        m_.triangles.push_back(tri);
      } else {
        m_.triangles[t] = tri;
      }
    }
    if (alive_.size() <= t) alive_.resize(t + 1, 0);
    alive_[t] = 1;
    for (const std::uint32_t v : tri) star_[v].push_back(t);
  }
  void remove(std::uint32_t t) {
    alive_[t] = 0;
    for (const std::uint32_t v : m_.triangles[t]) {
      auto& s = star_[v];
      s.erase(std::remove(s.begin(), s.end(), t), s.end());
    }
  }
  std::uint32_t new_triangle(const Tri& tri) {
    const auto t = static_cast<std::uint32_t>(m_.triangles.size());
    add(t, tri, true);
    return t;
  }
  void replace(std::uint32_t t, const Tri& tri) {
    remove(t);
    add(t, tri, true);
  }
  // The live triangle holding the directed side a -> b, or kNone.
  std::uint32_t side(std::uint32_t a, std::uint32_t b) const {
    for (const std::uint32_t t : star_[a]) {
      const Tri& x = m_.triangles[t];
      for (int j = 0; j < 3; ++j)
        if (x[static_cast<std::size_t>(j)] == a && x[static_cast<std::size_t>((j + 1) % 3)] == b) return t;
    }
    return kNone;
  }
  static std::uint32_t third(const Tri& t, std::uint32_t a, std::uint32_t b) {
    for (const std::uint32_t v : t)
      if (v != a && v != b) return v;
    return kNone;
  }
  bool adjacent(std::uint32_t a, std::uint32_t b) const {
    return side(a, b) != kNone || side(b, a) != kNone;
  }
  std::vector<std::uint32_t> neighbours(std::uint32_t v) const {
    std::vector<std::uint32_t> out;
    for (const std::uint32_t t : star_[v])
      for (const std::uint32_t x : m_.triangles[t])
        if (x != v && std::find(out.begin(), out.end(), x) == out.end()) out.push_back(x);
    return out;
  }
  bool faces_out(const Tri& t) const { return faces_normals(m_, t); }
  std::uint32_t add_vertex(const skin::Crossing& c) {
    m_.positions.push_back(c.point);
    m_.normals.push_back(skin_.normal_in(c.cell, c.point));
    m_.rho.push_back(skin_.local_length_scale_in(c.cell, c.point));
    star_.emplace_back();
    return static_cast<std::uint32_t>(m_.positions.size() - 1);
  }
  void drop_last_vertex() {
    m_.positions.pop_back();
    m_.normals.pop_back();
    m_.rho.pop_back();
    star_.pop_back();
  }

  // ---- the stacks --------------------------------------------------------------------------
  void push_triangle(std::uint32_t t) {
    const Tri& x = m_.triangles[t];
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t a = x[static_cast<std::size_t>(j)], b = x[static_cast<std::size_t>((j + 1) % 3)];
      if (a < b) flips_.push_back({a, b});
      if (a < b && short_edge(m_, a, b)) contractions_.push_back({a, b});
    }
    if (large_triangle(m_, x)) insertions_.push_back({t, x});
  }
  void push_star(std::uint32_t v) {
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
  double angle_at(std::uint32_t c, std::uint32_t a, std::uint32_t b) const {
    const Vec3 u = m_.positions[a] - m_.positions[c], v = m_.positions[b] - m_.positions[c];
    return std::atan2(norm(cross(u, v)), dot(u, v));
  }

  // Edge ab of t1 = (a, b, c) and t2 = (b, a, d): flipped to cd when the angles at c and d
  // add up to more than pi (not locally Delaunay).
  bool flip_if_not_delaunay(std::uint32_t a, std::uint32_t b) {
    std::uint32_t t1 = side(a, b), t2 = side(b, a);
    if (t1 == kNone || t2 == kNone) return false;
    const std::uint32_t c = third(m_.triangles[t1], a, b), d = third(m_.triangles[t2], a, b);
    if (c == d || adjacent(c, d)) return false;
    if (!(angle_at(c, a, b) + angle_at(d, a, b) > std::numbers::pi + 1e-9)) return false;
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
  bool contract(std::uint32_t a, std::uint32_t b) {
    if (!adjacent(a, b) || !short_edge(m_, a, b)) return false;
    return collapse(b, a) || collapse(a, b);
  }
  // Vertex gone merged into vertex kept, along their edge.
  bool collapse(std::uint32_t gone, std::uint32_t kept) {
    const std::uint32_t t1 = side(kept, gone), t2 = side(gone, kept);
    if (t1 == kNone || t2 == kNone) return false;
    const std::uint32_t c = third(m_.triangles[t1], kept, gone), d = third(m_.triangles[t2], kept, gone);
    // The link condition: the two ends share exactly the two opposite vertices.
    const auto ng = neighbours(gone), nk = neighbours(kept);
    std::size_t common = 0;
    for (const std::uint32_t x : ng)
      if (std::find(nk.begin(), nk.end(), x) != nk.end()) ++common;
    if (common != 2 || star_[c].size() <= 3 || star_[d].size() <= 3) return false;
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
    remove(t1);
    remove(t2);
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
  bool insert(std::uint32_t t, const Tri& tri) {
    if (!alive_[t] || m_.triangles[t] != tri || !large_triangle(m_, tri)) return false;
    return insert_circumcentre(t, tri) || split_longest(tri);
  }
  // Otherwise (a circumcentre too far to walk to, or whose vertex would turn a triangle away):
  // the midpoint of the longest side, on the skin along its ends' normals.
  bool split_longest(const Tri& tri) {
    std::size_t k = 0;
    double longest = -1;
    for (std::size_t j = 0; j < 3; ++j) {
      const double e = norm(m_.positions[tri[j]] - m_.positions[tri[(j + 1) % 3]]);
      if (e > longest) longest = e, k = j;
    }
    const std::uint32_t p = tri[k], q = tri[(k + 1) % 3];
    const Point3 mid = m_.positions[p] + 0.5 * (m_.positions[q] - m_.positions[p]);
    const Vec3 dir = m_.normals[p] + m_.normals[q];
    if (!(norm(dir) > 0)) return false;
    const auto on = skin_.project(mid, dir / norm(dir));
    if (!on || !(norm(on->point - mid) <= longest / 2)) return false;
    return split(p, q, *on);
  }
  bool insert_circumcentre(std::uint32_t t, const Tri& tri) {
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
      if (next == kNone) return false;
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
    const std::uint32_t v = add_vertex(*on);
    const Tri n1{v, x[0], x[1]}, n2{v, x[1], x[2]}, n3{v, x[2], x[0]};
    bool ok = faces_out(n1) && faces_out(n2) && faces_out(n3);
    for (const std::uint32_t y : x) ok = ok && !short_edge(m_, v, y);
    if (!ok) {
      drop_last_vertex();
      return false;
    }
    replace(at, n1);
    new_triangle(n2);
    new_triangle(n3);
    push_star(v);
    return true;
  }
  // Side pq split at the skin point c (its two triangles into four).
  bool split(std::uint32_t p, std::uint32_t q, const skin::Crossing& c) {
    const std::uint32_t t1 = side(p, q), t2 = side(q, p);
    if (t1 == kNone || t2 == kNone) return false;
    const std::uint32_t w = third(m_.triangles[t1], p, q), z = third(m_.triangles[t2], p, q);
    const std::uint32_t x = add_vertex(c);
    const Tri n1{p, x, w}, n2{x, q, w}, n3{q, x, z}, n4{x, p, z};
    bool ok = faces_out(n1) && faces_out(n2) && faces_out(n3) && faces_out(n4);
    for (const std::uint32_t y : {p, q, w, z}) ok = ok && !short_edge(m_, x, y);
    if (!ok) {
      drop_last_vertex();
      return false;
    }
    replace(t1, n1);
    replace(t2, n3);
    new_triangle(n2);
    new_triangle(n4);
    push_star(x);
    return true;
  }

  const skin::Skin& skin_;
  SurfaceMesh& m_;
  std::vector<std::vector<std::uint32_t>> star_;  // per vertex, its live triangles
  std::vector<char> alive_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> flips_, contractions_;
  std::vector<std::pair<std::uint32_t, Tri>> insertions_;
  RefineCounts counts_;
};

}  // namespace

RefineCounts refine_to_conditions(const skin::Skin& skin, SurfaceMesh& mesh,
                                  std::size_t max_operations) {
  if (max_operations == 0) max_operations = 20 * std::max<std::size_t>(mesh.triangle_count(), 1);
  Refiner r(skin, mesh);
  return r.run(max_operations);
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
