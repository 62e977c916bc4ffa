// SPDX-License-Identifier: MIT
// Combinatorial topology of surface meshes (mesh_topology.hpp).
#include "skinmesh/mesh/mesh_topology.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <string>

#include "skinmesh/base/union_find.hpp"
#include "skinmesh/mesh/half_edges.hpp"

namespace skinmesh::mesh {
namespace {

// Components of triangles across shared edges (32-bit ids).
using base::UnionFind;

std::string edge_name(std::uint32_t a, std::uint32_t b) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "(" + std::to_string(a).
  std::string s(1, '(');
  s += std::to_string(a);
  s += ',';
  s += std::to_string(b);
  s += ')';
  return s;
}

// Vertex -> incident triangles, in compressed rows.
struct Incidence {
  std::vector<std::size_t> offset;  // vertex_count + 1 entries
  std::vector<std::uint32_t> tri;
};

Incidence incidence(const SurfaceMesh& mesh) {
  Incidence inc;
  inc.offset.assign(mesh.vertex_count() + 1, 0);
  for (const auto& t : mesh.triangles) {
    for (const std::uint32_t v : t) ++inc.offset[v + 1];
  }
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) inc.offset[v + 1] += inc.offset[v];
  inc.tri.resize(inc.offset.back());
  std::vector<std::size_t> fill(inc.offset.begin(), inc.offset.end() - 1);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (const std::uint32_t v : mesh.triangles[t]) {
      inc.tri[fill[v]++] = static_cast<std::uint32_t>(t);
    }
  }
  return inc;
}

}  // namespace

MeshTopology analyse_topology(const SurfaceMesh& mesh) {
  mesh.validate();
  const std::size_t nv = mesh.vertex_count();
  const std::size_t nt = mesh.triangle_count();
  MeshTopology out;
  out.triangles = nt;

  // Half-edges a -> b of every triangle, grouped by the unordered pair {a, b}.
  const std::vector<HalfEdge> he = sorted_half_edges(mesh.triangles, nv);

  std::string bad_edge, bad_vertex, bad_orientation, boundary, isolated;
  UnionFind uf(nt);
  std::vector<std::size_t> group_start;  // first half-edge of every edge
  for (std::size_t g0 = 0; g0 < he.size();) {
    std::size_t g1 = g0 + 1;
    while (g1 < he.size() && he[g1].lo == he[g0].lo && he[g1].hi == he[g0].hi) ++g1;
    group_start.push_back(g0);
    const std::size_t count = g1 - g0;
    const std::uint32_t lo = he[g0].lo, hi = he[g0].hi;
    if (count > 2) {
      out.edge_manifold = false;
      if (bad_edge.empty()) {
        bad_edge = "edge " + edge_name(lo, hi) + " is in " + std::to_string(count) + " triangles";
      }
    }
    if (count != 2) out.closed = false;
    if (count == 1) {
      ++out.boundary_edges;
      if (boundary.empty()) {
        boundary = "edge " + edge_name(lo, hi) + " is on the boundary (only in triangle " +
                   std::to_string(he[g0].triangle) + "): the mesh is not closed";
      }
    }
    for (const bool dir : {true, false}) {
      std::size_t first = g1, second = g1;
      for (std::size_t g = g0; g < g1; ++g) {
        if (he[g].forward != dir) continue;
        if (first == g1) {
          first = g;
        } else if (second == g1) {
          second = g;
        }
      }
      if (second != g1) {
        out.oriented = false;
        if (bad_orientation.empty()) {
          const std::uint32_t from = dir ? lo : hi, to = dir ? hi : lo;
          bad_orientation = "triangles " + std::to_string(he[first].triangle) + " and " +
                            std::to_string(he[second].triangle) + " both run along edge " +
                            edge_name(lo, hi) + " from " + std::to_string(from) + " to " +
                            std::to_string(to) + ": inconsistent orientation";
        }
      }
    }
    for (std::size_t g = g0 + 1; g < g1; ++g) uf.unite(he[g0].triangle, he[g].triangle);
    g0 = g1;
  }
  out.edges = group_start.size();

  // Components, numbered in the order of their smallest triangle.
  constexpr std::uint32_t kUnset = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> label(nt, kUnset);
  out.triangle_component.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const std::size_t r = uf.find(static_cast<std::uint32_t>(t));  // validate(): < 2^32
    if (label[r] == kUnset) label[r] = static_cast<std::uint32_t>(out.components++);
    out.triangle_component[t] = label[r];
  }
  out.component_euler.assign(out.components, 0);
  for (std::size_t t = 0; t < nt; ++t) ++out.component_euler[out.triangle_component[t]];
  for (const std::size_t g : group_start)
    --out.component_euler[out.triangle_component[he[g].triangle]];

  // Per vertex: its components, and whether its triangles form one fan.
  const Incidence inc = incidence(mesh);
  std::vector<std::uint32_t> comps, link_vertices;
  std::vector<std::array<std::uint32_t, 2>> link;
  std::vector<int> degree;
  UnionFind local(0);
  for (std::size_t v = 0; v < nv; ++v) {
    const std::size_t b = inc.offset[v], e = inc.offset[v + 1];
    if (b == e) {
      ++out.isolated_vertices;
      if (isolated.empty()) isolated = "vertex " + std::to_string(v) + " is used by no triangle";
      continue;
    }
    ++out.vertices;
    constexpr std::size_t kSmall = 16;
    const bool small = e - b <= kSmall;
    comps.clear();
    link.clear();
    link_vertices.clear();
    for (std::size_t i = b; i < e; ++i) {
      const std::uint32_t t = inc.tri[i];
      comps.push_back(out.triangle_component[t]);
      const auto& tri = mesh.triangles[t];
      const std::size_t k = tri[0] == v ? 0 : (tri[1] == v ? 1 : 2);
      const std::array<std::uint32_t, 2> ab = {tri[(k + 1) % 3], tri[(k + 2) % 3]};
      link.push_back(ab);
      if (!small) {
        link_vertices.push_back(ab[0]);
        link_vertices.push_back(ab[1]);
      }
    }
    std::sort(comps.begin(), comps.end());
    comps.erase(std::unique(comps.begin(), comps.end()), comps.end());
    for (const std::uint32_t c : comps) ++out.component_euler[c];

    // The link's vertices, numbered: by a scan of the few seen so far for a vertex of up to
    // kSmall triangles (most of a mesh, where the sort and binary searches below cost more),
    // by sorting otherwise.
    std::uint32_t seen[2 * kSmall];
    std::size_t n_seen = 0;
    if (small) {
      for (const auto& ab : link) {
        for (const std::uint32_t x : ab) {
          std::size_t i = 0;
          while (i < n_seen && seen[i] != x) ++i;
          if (i == n_seen) seen[n_seen++] = x;
        }
      }
    } else {
      std::sort(link_vertices.begin(), link_vertices.end());
      link_vertices.erase(std::unique(link_vertices.begin(), link_vertices.end()),
                          link_vertices.end());
    }
    const std::size_t n_link = small ? n_seen : link_vertices.size();
    const auto local_id = [&](std::uint32_t x) {
      if (small) {
        std::size_t i = 0;
        while (seen[i] != x) ++i;
        return i;
      }
      return static_cast<std::size_t>(
          std::lower_bound(link_vertices.begin(), link_vertices.end(), x) - link_vertices.begin());
    };
    local.reset(n_link);
    degree.assign(n_link, 0);
    for (const auto& ab : link) {
      const std::size_t x = local_id(ab[0]), y = local_id(ab[1]);
      ++degree[x];
      ++degree[y];
      local.unite(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y));
    }
    std::size_t fans = 0;
    for (std::size_t i = 0; i < n_link; ++i)
      fans += local.find(static_cast<std::uint32_t>(i)) == i ? std::size_t{1} : 0;
    const bool branching = std::any_of(degree.begin(), degree.end(), [](int d) { return d > 2; });
    if (fans > 1 || branching) {
      out.vertex_manifold = false;
      if (bad_vertex.empty()) {
        bad_vertex = "vertex " + std::to_string(v) + ": its " + std::to_string(e - b) +
                     " triangles form " +
                     (fans > 1 ? std::to_string(fans) + " fans"
                               : std::string("no single fan (an edge at it is in more than 2 "
                                             "triangles)"));
      }
    }
  }
  out.euler = static_cast<long long>(out.vertices) - static_cast<long long>(out.edges) +
              static_cast<long long>(out.triangles);
  if (out.isolated_vertices > 1) {
    isolated += " (" + std::to_string(out.isolated_vertices) + " isolated vertices in all)";
  }
  for (const std::string* p : {&bad_edge, &bad_vertex, &bad_orientation, &boundary, &isolated}) {
    if (!p->empty()) {
      out.problem = *p;
      break;
    }
  }
  return out;
}

}  // namespace skinmesh::mesh
