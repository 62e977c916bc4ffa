// SPDX-License-Identifier: MIT
// Procedural meshes for the mesh tests: Platonic solids, subdivided icospheres, a torus grid,
// an open disk and the usual non-manifold suspects. Every closed one is built outward
// (counter-clockwise seen from outside); the tests check that independently (signed volume,
// orientation of the edges).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <utility>
#include <vector>

#include "skinmesh/kernel/types.hpp"
#include "skinmesh/mesh/surface_mesh.hpp"

namespace skinmesh::test {

using mesh::SurfaceMesh;
using Tri = std::array<std::uint32_t, 3>;

// Turns every triangle so that its normal points away from `centre` (for star-shaped solids).
inline void orient_away_from(SurfaceMesh& m, const Point3& centre) {
  for (auto& t : m.triangles) {
    const Point3& a = m.positions[t[0]];
    const Point3& b = m.positions[t[1]];
    const Point3& c = m.positions[t[2]];
    if (dot(cross(b - a, c - a), a - centre) < 0) std::swap(t[1], t[2]);
  }
}

inline SurfaceMesh tetrahedron() {
  SurfaceMesh m;
  m.positions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  m.triangles = {Tri{0, 1, 2}, Tri{0, 1, 3}, Tri{0, 2, 3}, Tri{1, 2, 3}};
  orient_away_from(m, {0, 0, 0});
  return m;
}

inline SurfaceMesh octahedron() {
  SurfaceMesh m;
  m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const std::uint32_t x : {0u, 1u}) {
    for (const std::uint32_t y : {2u, 3u}) {
      for (const std::uint32_t z : {4u, 5u}) m.triangles.push_back({x, y, z});
    }
  }
  orient_away_from(m, {0, 0, 0});
  return m;
}

// The cube [0, side]^3, two triangles per face.
inline SurfaceMesh cube(double side = 1) {
  SurfaceMesh m;
  for (std::uint32_t i = 0; i < 8; ++i) {
    m.positions.push_back({(i & 1) ? side : 0, (i & 2) ? side : 0, (i & 4) ? side : 0});
  }
  // Faces as corner quadruples in cyclic order.
  const std::array<std::array<std::uint32_t, 4>, 6> faces = {
      {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}}};
  for (const auto& f : faces) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  orient_away_from(m, {side / 2, side / 2, side / 2});
  return m;
}

// The icosahedron subdivided `levels` times (each triangle into four at its edge midpoints),
// projected to the sphere: 10 4^k + 2 vertices, 20 4^k triangles.
inline SurfaceMesh icosphere(int levels, double radius = 1, Point3 centre = {}) {
  const double phi = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> v;
  for (const double s : {-1.0, 1.0}) {
    for (const double t : {-1.0, 1.0}) {
      v.push_back({0, s, t * phi});
      v.push_back({s, t * phi, 0});
      v.push_back({t * phi, 0, s});
    }
  }
  SurfaceMesh m;
  for (const Vec3& p : v) m.positions.push_back(Point3{} + p);
  // The faces: triples of vertices at mutual distance 2 (the edge length).
  const auto edge = [&](std::size_t i, std::size_t j) {
    return std::abs(squared_norm(v[i] - v[j]) - 4) < 1e-9;
  };
  for (std::uint32_t i = 0; i < 12; ++i) {
    for (std::uint32_t j = i + 1; j < 12; ++j) {
      for (std::uint32_t k = j + 1; k < 12; ++k) {
        if (edge(i, j) && edge(j, k) && edge(i, k)) m.triangles.push_back({i, j, k});
      }
    }
  }
  orient_away_from(m, {0, 0, 0});
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const Point3& p = m.positions[a];
      const Point3& q = m.positions[b];
      m.positions.push_back({(p.x + q.x) / 2, (p.y + q.y) / 2, (p.z + q.z) / 2});
      const auto id = static_cast<std::uint32_t>(m.positions.size() - 1);
      mid.emplace(key, id);
      return id;
    };
    std::vector<Tri> next;
    for (const Tri& t : m.triangles) {
      const std::uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]),
                          ca = midpoint(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({t[1], bc, ab});
      next.push_back({t[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    m.triangles = std::move(next);
  }
  for (Point3& p : m.positions) {
    const Vec3 u = p - Point3{};
    p = centre + (radius / norm(u)) * u;
  }
  return m;
}

// A torus of radii R > r around the z axis, an n x k grid of quads split into triangles.
inline SurfaceMesh torus(std::uint32_t n, std::uint32_t k, double R, double r) {
  SurfaceMesh m;
  for (std::uint32_t i = 0; i < n; ++i) {
    const double u = 2 * std::numbers::pi * i / n;
    for (std::uint32_t j = 0; j < k; ++j) {
      const double w = 2 * std::numbers::pi * j / k;
      m.positions.push_back({(R + r * std::cos(w)) * std::cos(u),
                             (R + r * std::cos(w)) * std::sin(u), r * std::sin(w)});
    }
  }
  const auto id = [&](std::uint32_t i, std::uint32_t j) { return (i % n) * k + (j % k); };
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t j = 0; j < k; ++j) {
      // (u, v) counter-clockwise: the normal d/du x d/dv points away from the core circle.
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

// A fan of k triangles around the origin in the plane z = 0, counter-clockwise seen from +z.
inline SurfaceMesh disk(std::uint32_t k) {
  SurfaceMesh m;
  m.positions.push_back({0, 0, 0});
  for (std::uint32_t i = 0; i < k; ++i) {
    const double a = 2 * std::numbers::pi * i / k;
    m.positions.push_back({std::cos(a), std::sin(a), 0});
  }
  for (std::uint32_t i = 0; i < k; ++i) m.triangles.push_back({0, 1 + i, 1 + (i + 1) % k});
  return m;
}

// The disjoint union (vertex ids of b shifted).
inline SurfaceMesh merged(const SurfaceMesh& a, const SurfaceMesh& b) {
  SurfaceMesh m = a;
  const auto shift = static_cast<std::uint32_t>(a.positions.size());
  m.positions.insert(m.positions.end(), b.positions.begin(), b.positions.end());
  for (const Tri& t : b.triangles)
    m.triangles.push_back({t[0] + shift, t[1] + shift, t[2] + shift});
  return m;
}

// Two tetrahedra meeting at one vertex (the second is the first reflected through vertex 0).
inline SurfaceMesh bow_tie() {
  const SurfaceMesh t = tetrahedron();
  SurfaceMesh m = t;
  const Point3 o = t.positions[0];
  for (std::uint32_t i = 1; i < 4; ++i) m.positions.push_back(o + (o - t.positions[i]));
  const auto map = [](std::uint32_t v) { return v == 0 ? 0u : v + 3; };
  for (const Tri& tri : t.triangles) {
    // A point reflection reverses orientation: swap two corners to stay outward.
    m.triangles.push_back({map(tri[0]), map(tri[2]), map(tri[1])});
  }
  return m;
}

// Three triangles hinged on the edge (0, 1).
inline SurfaceMesh book_of_three() {
  SurfaceMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  m.triangles = {Tri{0, 1, 2}, Tri{1, 0, 3}, Tri{0, 1, 4}};
  return m;
}

}  // namespace skinmesh::test
