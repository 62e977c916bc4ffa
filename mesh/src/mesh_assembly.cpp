// SPDX-License-Identifier: MIT
// A mesher's output from its samples and triangles (mesh_assembly.hpp).
#include "skinmesh/mesh/mesh_assembly.hpp"

#include "skinmesh/mesh/half_edges.hpp"

namespace skinmesh::mesh {

AssembledMesh assemble_mesh(const skin::Skin& skin, SampleSet samples,
                            std::vector<std::array<std::uint32_t, 3>> triangles) {
  AssembledMesh out;
  // Compact the vertices used, in the samples' order (when every sample is used, vertex i is
  // sample i: the volume mesher's streamed triangulation, tet/sample_stream.hpp, relies on it).
  constexpr std::uint32_t kUnused = ~std::uint32_t{0};
  std::vector<std::uint32_t> remap(samples.size(), kUnused);
  for (const auto& f : triangles)
    for (const std::uint32_t v : f) remap[v] = 0;
  std::size_t used = 0;
  for (std::uint32_t& r : remap)
    if (r != kUnused) r = static_cast<std::uint32_t>(used++);
  SurfaceMesh& m = out.mesh;
  m.positions.resize(used);
  m.normals.resize(used);
  m.rho.resize(used);
  m.component.resize(used);
  m.atom.resize(used);
  m.patch.resize(used);
  for (std::uint32_t v = 0; v < samples.size(); ++v) {
    const std::uint32_t k = remap[v];
    if (k == kUnused) continue;
    const SampleSite& site = samples.sites[v];
    const SampleAttributes& s = samples.attributes[v];
    m.positions[k] = site.p;
    m.normals[k] = s.n;
    m.rho[k] = site.rho;
    m.component[k] = s.component;
    m.atom[k] = skin.nearest_sphere(site.p, s.cell);
    m.patch[k] = {s.cell.index, s.cell.dim};  // the cell the sample was located in
  }
  samples = {};
  m.triangles.reserve(triangles.size());
  for (const auto& f : triangles) m.triangles.push_back({remap[f[0]], remap[f[1]], remap[f[2]]});
  triangles = {};
  remap = {};
  // Per-component summaries: vertices, triangles, and the distinct (component, edge) pairs
  // (the half-edges of one edge are adjacent; a component is the one of a triangle's vertices).
  const auto& comps = skin.components();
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
  return out;
}

}  // namespace skinmesh::mesh
