// SPDX-License-Identifier: MIT
// Edge flips and tangential moves on a mesh of the skin; the plan is in surface_improve.hpp.
#include "surface_improve.hpp"

#include "mesh_normals.hpp"
#include "skinmesh/mesh/half_edges.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

namespace skinmesh::mesh::detail {

namespace {

constexpr double kGain = 1e-12;        // a move must raise least()'s value by more

using Tri = std::array<std::uint32_t, 3>;
constexpr std::uint32_t kNone = ~std::uint32_t{0};

// The least angle's order without its arc cosine: minus the largest cosine of the three angles
// (larger is better; only compared).
double least(const Point3& a, const Point3& b, const Point3& c) {
  const Vec3 ab = b - a, bc = c - b, ca = a - c;
  const double lab = norm(ab), lbc = norm(bc), lca = norm(ca);
  if (!(lab > 0 && lbc > 0 && lca > 0)) return -1;
  const double ca_ = -dot(ab, ca) / (lab * lca), cb = -dot(bc, ab) / (lbc * lab),
               cc = -dot(ca, bc) / (lca * lbc);
  return -std::max({ca_, cb, cc});
}

std::uint64_t key(std::uint32_t a, std::uint32_t b) {
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

class Improver {
 public:
  Improver(const skin::Skin& skin, SurfaceMesh& m) : skin_(skin), m_(m) {}

  bool faces_out(const Tri& t) const { return faces_normals(m_, t); }
  double least_of(const Tri& t) const {
    return least(m_.positions[t[0]], m_.positions[t[1]], m_.positions[t[2]]);
  }
  // least_of of triangle t as it stands, kept through the flips and moves (each triangle's
  // value was computed three times per flip test and once per star it is in, per move).
  double quality(std::uint32_t t) const { return quality_[t]; }

  // The sides' neighbours and the vertices' neighbours, built once and kept through the
  // flips: side j of triangle t runs from t[j] to t[j + 1], and opp_[3t + j] is the side
  // running back along it (kNone on a boundary). Arrays, not a hash of the directed edges,
  // whose lookups missed the cache on every side tested (half of a large sweep's time).
  void index_edges() {
    const std::size_t T = m_.triangles.size();
    opp_.assign(3 * T, kNone);
    // The half-edges grouped by edge (half_edges.hpp): an edge of two sides pairs them (an
    // edge of more, on a mesh that is not manifold there, is left without flips).
    const std::vector<HalfEdge> halves = sorted_half_edges(m_.triangles, m_.positions.size());
    const auto side_index = [&](const HalfEdge& h) {
      const Tri& t = m_.triangles[h.triangle];
      const std::uint32_t from = h.forward ? h.lo : h.hi;
      std::uint32_t j = 0;
      while (j < 3 && t[j] != from) ++j;
      return 3 * h.triangle + j;
    };
    for (std::size_t i = 0; i < halves.size();) {
      std::size_t e = i;
      while (e < halves.size() && halves[e].lo == halves[i].lo && halves[e].hi == halves[i].hi) ++e;
      if (e - i == 2 && halves[i].forward != halves[i + 1].forward) {
        const std::uint32_t x = side_index(halves[i]), y = side_index(halves[i + 1]);
        opp_[x] = y;
        opp_[y] = x;
      }
      i = e;
    }
    quality_.resize(T);
    for (std::size_t t = 0; t < T; ++t) quality_[t] = least_of(m_.triangles[t]);
    dirty_.assign(m_.positions.size(), 1);
    cell_.assign(m_.positions.size(), skin::MixedCell{});
    near_.assign(m_.positions.size(), {});
    for (const HalfEdge& h : halves) {
      auto& n = near_[h.lo];
      if (std::find(n.begin(), n.end(), h.hi) == n.end()) n.push_back(h.hi);
      auto& o = near_[h.hi];
      if (std::find(o.begin(), o.end(), h.lo) == o.end()) o.push_back(h.lo);
    }
  }
  static std::uint64_t side(const Tri& t, std::uint32_t j) { return key(t[j], t[(j + 1) % 3]); }
  bool adjacent(std::uint32_t u, std::uint32_t v) const {
    return std::find(near_[u].begin(), near_[u].end(), v) != near_[u].end();
  }
  void forget(std::uint32_t u, std::uint32_t v) {
    auto& n = near_[u];
    n.erase(std::remove(n.begin(), n.end(), v), n.end());
  }

  // Edge ab of t1 = (a, b, c) and t2 = (b, a, d) becomes cd: t1 = (a, d, c), t2 = (d, b, c),
  // the sides' neighbours relinked.
  void flip(std::uint32_t t1, std::uint32_t k, std::uint32_t t2, std::uint32_t k2, double q1,
            double q2) {
    // The four outer sides, by their directed edge, with the side across each.
    std::array<std::pair<std::uint64_t, std::uint32_t>, 4> outer{};
    std::size_t n = 0;
    for (const auto& [t, j0] : {std::pair{t1, k}, std::pair{t2, k2}})
      for (std::uint32_t j = 1; j < 3; ++j) {
        const std::uint32_t jj = (j0 + j) % 3;
        outer[n++] = {side(m_.triangles[t], jj), opp_[3 * t + jj]};
      }
    const Tri T1 = m_.triangles[t1], T2 = m_.triangles[t2];
    const std::uint32_t a = T1[k], b = T1[(k + 1) % 3], c = T1[(k + 2) % 3], d = T2[(k2 + 2) % 3];
    m_.triangles[t1] = {a, d, c};
    m_.triangles[t2] = {d, b, c};
    quality_[t1] = q1;
    quality_[t2] = q2;
    for (const std::uint32_t t : {t1, t2})
      for (std::uint32_t j = 0; j < 3; ++j) {
        const std::uint32_t h = 3 * t + j;
        const std::uint64_t e = side(m_.triangles[t], j);
        if (e == key(d, c)) {
          opp_[h] = 3 * t2 + 2;  // (t2's side c -> d)
        } else if (e == key(c, d)) {
          opp_[h] = 3 * t1 + 1;  // (t1's side d -> c)
        } else {
          for (const auto& [oe, across] : outer)
            if (oe == e) {
              opp_[h] = across;
              if (across != kNone) opp_[across] = h;
            }
        }
      }
    forget(a, b);
    forget(b, a);
    for (const std::uint32_t x : {a, b, c, d}) dirty_[x] = 1;
    near_[c].push_back(d);
    near_[d].push_back(c);
  }

  // Flips until none raises the least angle, starting from the triangles in `work`: each flip
  // puts its two new triangles back on it (the flips raise the sorted angles, so this ends).
  std::size_t flip_all(std::vector<std::uint32_t> work) {
    std::size_t flips = 0;
    while (!work.empty()) {
      const std::uint32_t t1 = work.back();
      work.pop_back();
      for (std::uint32_t k = 0; k < 3; ++k) {
        const std::uint32_t across = opp_[3 * t1 + k];
        if (across == kNone) continue;
        const Tri T1 = m_.triangles[t1];
        const std::uint32_t c = T1[(k + 2) % 3];
        const std::uint32_t t2 = across / 3, k2 = across % 3;
        const Tri T2 = m_.triangles[t2];
        const std::uint32_t d = T2[(k2 + 2) % 3];
        if (c == d || adjacent(c, d)) continue;
        const Tri N1{T1[k], d, c}, N2{d, T1[(k + 1) % 3], c};
        const double before = std::min(quality(t1), quality(t2));
        const double q1 = least_of(N1);
        if (!(q1 > before + kGain)) continue;
        const double q2 = least_of(N2);
        if (!(q2 > before + kGain) || !faces_out(N1) || !faces_out(N2)) continue;
        flip(t1, k, t2, k2, q1, q2);
        ++flips;
        work.push_back(t2);
        work.push_back(t1);
        break;  // t1 is looked at again, whole
      }
    }
    return flips;
  }

  // Moves every vertex once; returns the triangles of the vertices moved (for the next flips).
  std::vector<std::uint32_t> move_pass() {
    const std::size_t V = m_.positions.size();
    // The vertices' stars in one array (offsets by a counting pass; no list per vertex).
    std::vector<std::uint32_t> first(V + 1, 0), star_of(3 * m_.triangles.size());
    for (const Tri& t : m_.triangles)
      for (const std::uint32_t v : t) ++first[v + 1];
    for (std::size_t v = 0; v < V; ++v) first[v + 1] += first[v];
    {
      std::vector<std::uint32_t> at(first.begin(), first.end() - 1);
      for (std::uint32_t t = 0; t < m_.triangles.size(); ++t)
        for (const std::uint32_t v : m_.triangles[t]) star_of[at[v]++] = t;
    }
    std::vector<std::uint32_t> touched;
    for (std::uint32_t v = 0; v < V; ++v) {
      const std::span<const std::uint32_t> star(star_of.data() + first[v], first[v + 1] - first[v]);
      // A vertex whose star has not changed since its last move was refused would be refused
      // again (the same positions give the same centroid and projection): skipped.
      if (star.empty() || !dirty_[v]) continue;
      Vec3 sum{};
      std::size_t count = 0;
      double before = 4;
      for (const std::uint32_t t : star) {
        before = std::min(before, quality(t));
        for (const std::uint32_t x : m_.triangles[t])
          if (x != v) {
            sum = sum + (m_.positions[x] - Point3{});
            ++count;
          }
      }
      const Point3 p = m_.positions[v];
      const Vec3 n = m_.normals[v];
      const Point3 centroid = Point3{} + sum / static_cast<double>(count);
      const Vec3 d = centroid - p;
      const Point3 q = p + (d - dot(d, n) * n);
      // The walks start at the patch of v's last projection (a few steps away, where a walk
      // from the location grid takes dozens), and the normal is the gradient of the crossing's
      // own patch (the skin is C^1: the neighbouring patch's differs by rounding only).
      const auto on = skin_.project(q, n, cell_[v]);
      if (!on) continue;
      cell_[v] = on->cell;  // (near v, moved or not)
      if (!(norm(on->point - q) <= norm(d) + 1e-12)) continue;
      m_.positions[v] = on->point;
      const Vec3 n_new = skin_.normal_in(on->cell, on->point);
      m_.normals[v] = n_new;
      bool ok = norm(n_new) > 0.5;
      double after = 4;
      scratch_.clear();
      for (const std::uint32_t t : star) {
        ok = ok && faces_out(m_.triangles[t]);
        scratch_.push_back(least_of(m_.triangles[t]));
        after = std::min(after, scratch_.back());
      }
      if (ok && after > before + kGain) {
        for (std::size_t i = 0; i < star.size(); ++i) quality_[star[i]] = scratch_[i];
        if (!m_.rho.empty()) m_.rho[v] = skin_.local_length_scale_in(on->cell, on->point);
        ++moves_;
        touched.insert(touched.end(), star.begin(), star.end());
        for (const std::uint32_t t : star)
          for (const std::uint32_t x : m_.triangles[t]) dirty_[x] = 1;
      } else {
        m_.positions[v] = p;
        m_.normals[v] = n;
        dirty_[v] = 0;
      }
    }
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    std::reverse(touched.begin(), touched.end());  // (popped from the back: in order)
    return touched;
  }
  std::size_t moves() const { return moves_; }

 private:
  const skin::Skin& skin_;
  SurfaceMesh& m_;
  std::vector<std::uint32_t> opp_;                  // per side, the side across it
  std::vector<std::vector<std::uint32_t>> near_;    // per vertex, its neighbours
  std::vector<char> dirty_;  // per vertex: its star changed since its last move was refused
  std::vector<skin::MixedCell> cell_;  // per vertex: the patch of its last projection
  std::vector<double> quality_;  // per triangle, least_of
  std::vector<double> scratch_;  // a star's new values during a move
  std::size_t moves_ = 0;
};

}  // namespace

ImproveCounts improve_surface(const skin::Skin& skin, SurfaceMesh& mesh, int rounds) {
  ImproveCounts c;
  Improver im(skin, mesh);
  im.index_edges();
  std::vector<std::uint32_t> work(mesh.triangles.size());
  for (std::uint32_t t = 0; t < work.size(); ++t) work[t] = static_cast<std::uint32_t>(work.size() - 1 - t);
  for (int r = 0; r < rounds && !work.empty(); ++r) {
    c.flips += im.flip_all(std::move(work));
    work = im.move_pass();
  }
  c.flips += im.flip_all(std::move(work));
  c.moves = im.moves();
  return c;
}

}  // namespace skinmesh::mesh::detail
