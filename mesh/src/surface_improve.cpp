// SPDX-License-Identifier: MIT
// Edge flips and tangential moves on a mesh of the skin; the plan is in surface_improve.hpp.
#include "surface_improve.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace skinmesh::mesh::detail {

namespace {

constexpr double kNormalCos = 0.7071;  // a triangle within 45 degrees of its vertices' normals
constexpr double kGain = 1e-12;        // a move must raise least()'s value by more

using Tri = std::array<std::uint32_t, 3>;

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

  bool faces_out(const Tri& t) const {
    const Point3 &a = m_.positions[t[0]], &b = m_.positions[t[1]], &c = m_.positions[t[2]];
    const Vec3 n = cross(b - a, c - a);
    const double l = norm(n);
    if (!(l > 0)) return false;
    for (const std::uint32_t v : t)
      if (!(dot(n, m_.normals[v]) > kNormalCos * l)) return false;
    return true;
  }
  double least_of(const Tri& t) const {
    return least(m_.positions[t[0]], m_.positions[t[1]], m_.positions[t[2]]);
  }

  // The directed edges' triangles, built once and kept through the flips.
  void index_edges() {
    edge_.reserve(3 * m_.triangles.size());
    for (std::uint32_t t = 0; t < m_.triangles.size(); ++t)
      for (int j = 0; j < 3; ++j) edge_[side(m_.triangles[t], j)] = t;
  }
  static std::uint64_t side(const Tri& t, int j) {
    return key(t[static_cast<std::size_t>(j)], t[static_cast<std::size_t>((j + 1) % 3)]);
  }

  // Flips until none raises the least angle, starting from the triangles in `work`: each flip
  // puts its two new triangles back on it (the flips raise the sorted angles, so this ends).
  std::size_t flip_all(std::vector<std::uint32_t> work) {
    auto& edge = edge_;
    std::size_t flips = 0;
    while (!work.empty()) {
      const std::uint32_t t1 = work.back();
      work.pop_back();
      for (int k = 0; k < 3; ++k) {
        const Tri T1 = m_.triangles[t1];
        const std::uint32_t a = T1[static_cast<std::size_t>(k)], b = T1[static_cast<std::size_t>((k + 1) % 3)],
                            c = T1[static_cast<std::size_t>((k + 2) % 3)];
        const auto it = edge.find(key(b, a));
        if (it == edge.end()) continue;
        const std::uint32_t t2 = it->second;
        const Tri T2 = m_.triangles[t2];
        std::uint32_t d = T2[0];
        for (const std::uint32_t x : T2)
          if (x != a && x != b) d = x;
        if (c == d || edge.count(key(c, d)) || edge.count(key(d, c))) continue;
        const Tri N1{a, d, c}, N2{d, b, c};
        const double before = std::min(least_of(T1), least_of(T2));
        const double after = std::min(least_of(N1), least_of(N2));
        if (!(after > before + kGain) || !faces_out(N1) || !faces_out(N2)) continue;
        for (const Tri& T : {T1, T2})
          for (int j = 0; j < 3; ++j) edge.erase(side(T, j));
        m_.triangles[t1] = N1;
        m_.triangles[t2] = N2;
        for (const std::uint32_t t : {t1, t2})
          for (int j = 0; j < 3; ++j) edge[side(m_.triangles[t], j)] = t;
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
    std::vector<std::vector<std::uint32_t>> star(V);
    for (std::uint32_t t = 0; t < m_.triangles.size(); ++t)
      for (const std::uint32_t v : m_.triangles[t]) star[v].push_back(t);
    std::vector<std::uint32_t> touched;
    for (std::uint32_t v = 0; v < V; ++v) {
      if (star[v].empty()) continue;
      Vec3 sum{};
      std::size_t count = 0;
      double before = 4;
      for (const std::uint32_t t : star[v]) {
        before = std::min(before, least_of(m_.triangles[t]));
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
      const auto on = skin_.project(q, n);
      if (!on || !(norm(on->point - q) <= norm(d) + 1e-12)) continue;
      m_.positions[v] = on->point;
      const Vec3 n_new = skin_.normal(on->point);
      m_.normals[v] = n_new;
      bool ok = norm(n_new) > 0.5;
      double after = 4;
      for (const std::uint32_t t : star[v]) {
        ok = ok && faces_out(m_.triangles[t]);
        after = std::min(after, least_of(m_.triangles[t]));
      }
      if (ok && after > before + kGain) {
        if (!m_.rho.empty()) m_.rho[v] = skin_.local_length_scale_in(on->cell, on->point);
        ++moves_;
        touched.insert(touched.end(), star[v].begin(), star[v].end());
      } else {
        m_.positions[v] = p;
        m_.normals[v] = n;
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
  std::unordered_map<std::uint64_t, std::uint32_t> edge_;  // directed edge -> triangle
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
