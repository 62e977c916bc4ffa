// SPDX-License-Identifier: MIT
// skin-mesh --fallback sample: the sweep, with the sample mesher's mesh for the components it
// stops in (sweep_mesher.hpp, sweep_mesh_or_sample).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <unordered_map>
#include <vector>

#include "skinmesh/base/cell_hash.hpp"
#include "skinmesh/mesh/mesh_topology.hpp"
#include "skinmesh/mesh/self_intersections.hpp"
#include "skinmesh/mesh/sweep_mesher.hpp"

namespace skinmesh::mesh {
namespace {

// The component of the sample mesh's vertex nearest to a point (by a hash grid of cells about
// two edges long; the rings grow until a vertex is found).
class NearestComponent {
 public:
  explicit NearestComponent(const SurfaceMesh& m) : m_(m) {
    double sum = 0;
    for (const auto& t : m.triangles) sum += norm(m.positions[t[1]] - m.positions[t[0]]);
    cell_ = m.triangles.empty() ? 1.0 : 2 * sum / static_cast<double>(m.triangles.size());
    if (!(cell_ > 0)) cell_ = 1.0;
    for (std::uint32_t v = 0; v < m.vertex_count(); ++v)
      grid_[base::cell_hash(base::grid_cell(m.positions[v], cell_))].push_back(v);
  }

  std::uint32_t operator()(const Point3& p) const {
    const auto c = base::grid_cell(p, cell_);
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t found = 0;
    // A vertex in ring k lies at least (k - 1) cells away: stop one ring after the first find.
    for (long long k = 0, stop = -1; k < 64 && (stop < 0 || k <= stop); ++k) {
      for (long long i = -k; i <= k; ++i)
        for (long long j = -k; j <= k; ++j)
          for (long long l = -k; l <= k; ++l) {
            if (std::max({std::llabs(i), std::llabs(j), std::llabs(l)}) != k) continue;
            const auto it = grid_.find(base::cell_hash({c[0] + i, c[1] + j, c[2] + l}));
            if (it == grid_.end()) continue;
            for (const std::uint32_t v : it->second) {
              const double d = squared_norm(m_.positions[v] - p);
              if (d < best) best = d, found = v;
            }
          }
      if (stop < 0 && std::isfinite(best)) stop = k + 1;
    }
    return m_.component[found];
  }

 private:
  const SurfaceMesh& m_;
  double cell_ = 1;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid_;
};

// `to` gets the triangles of `from` in the listed components, with their vertices.
void append_components(const SurfaceMesh& from, const std::vector<std::uint32_t>& components,
                       SurfaceMesh& to) {
  std::vector<std::uint32_t> id(from.vertex_count(), ~std::uint32_t{0});
  const auto wanted = [&](std::uint32_t v) {
    return std::find(components.begin(), components.end(), from.component[v]) != components.end();
  };
  if (!from.has_normals() || !from.has_rho() || !from.has_component())
    throw std::logic_error("sweep_mesh_or_sample: the sample mesh lacks its normals, rho or components");
  for (std::uint32_t v = 0; v < from.vertex_count(); ++v) {
    if (!wanted(v)) continue;
    id[v] = static_cast<std::uint32_t>(to.positions.size());
    to.positions.push_back(from.positions[v]);
    to.normals.push_back(from.normals[v]);
    to.rho.push_back(from.rho[v]);
  }
  for (const auto& t : from.triangles)
    if (wanted(t[0])) to.triangles.push_back({id[t[0]], id[t[1]], id[t[2]]});
}

}  // namespace

SweepResult sweep_mesh_or_sample(const skin::Skin& skin, const SweepOptions& options,
                                 const SampleOptions& sample_options) {
  SweepResult r = sweep_mesh(skin, options);
  // The sample mesher runs only when something falls back.
  std::optional<SampleResult> sample;
  std::optional<NearestComponent> nearest;
  const auto sampled = [&]() -> const SampleResult& {
    if (!sample) {
      sample = sample_mesh(skin, sample_options);
      nearest.emplace(sample->mesh);
    }
    return *sample;
  };
  const auto component_of = [&](const Point3& p) {
    (void)sampled();
    return (*nearest)(p);
  };
  std::vector<std::uint32_t> fallen;
  std::vector<std::string> reasons;
  SweepOptions o = options;
  o.skip_seed = [&](const Point3& p) {
    return std::find(fallen.begin(), fallen.end(), component_of(p)) != fallen.end();
  };
  const auto fall_back = [&](std::uint32_t k, const std::string& why) {
    if (std::find(fallen.begin(), fallen.end(), k) != fallen.end()) return false;
    fallen.push_back(k);
    reasons.push_back(why);
    return true;
  };
  for (;;) {
    if (r.ok) {
      // Triangles of the sweep that intersect (a front's checks are local and in a tangent
      // plane; the certificate would refuse them): their components fall back too.
      // A refined mesh is given up for the unrefined one first (undo_refinement).
      std::vector<SelfIntersection> bad = find_self_intersections(r.mesh, 64);
      if (!bad.empty() && undo_refinement(r)) bad = find_self_intersections(r.mesh, 64);
      if (bad.empty()) break;
      bool more = false;
      for (const SelfIntersection& x : bad) {
        const std::string why = "the sweep's triangles " + std::to_string(x.t1) + " and " +
                                std::to_string(x.t2) + " intersect";
        for (const std::size_t t : {x.t1, x.t2})
          more |= fall_back(component_of(r.mesh.positions[r.mesh.triangles[t][0]]), why);
      }
      if (!more) throw std::logic_error("the sweep's triangles intersect in a component that fell back");
      r = sweep_mesh(skin, o);
      continue;
    }
    if (!r.failed_at) {
      // Not at a place (the triangle limit, the critical points): every component falls back.
      fallen.clear();
      reasons.clear();
      for (std::uint32_t k = 0; k < sampled().components.size(); ++k) fall_back(k, r.status);
      SweepResult none;  // (the critical points as the sweep found them, no mesh)
      none.before = r.before;
      none.after = r.after;
      none.contracted_pairs = r.contracted_pairs;
      none.complex_consistent = r.complex_consistent;
      none.complex_status = r.complex_status;
      r = std::move(none);
      break;
    }
    if (!fall_back(component_of(*r.failed_at), r.status))
      throw std::logic_error("the sweep stopped again in a component that fell back");
    r = sweep_mesh(skin, o);
  }
  // The sweep's components first, then the sample mesher's. (The triangles were searched for
  // intersections above: no unrefined mesh is kept for the certificate.)
  r.unrefined.reset();
  SurfaceMesh& m = r.mesh;
  if (m.normals.size() != m.positions.size() || m.rho.size() != m.positions.size())
    throw std::logic_error("sweep_mesh_or_sample: the sweep's mesh lacks its normals or rho");
  if (!fallen.empty()) append_components(sampled().mesh, fallen, m);
  // The whole must have the skin's topology (the triangles were checked for intersections
  // above; the certificate takes the rest); otherwise every component is the sample mesher's.
  const MeshTopology t = analyse_topology(m);
  std::string why;
  if (!t.closed_oriented_manifold()) {
    why = "the sweep's mesh is not a closed oriented manifold: " + t.problem;
  } else if (t.components != skin.components().size() || t.euler != skin.euler()) {
    why = "the sweep's mesh has " + std::to_string(t.components) +
          " components and Euler characteristic " + std::to_string(t.euler) + ", the skin " +
          std::to_string(skin.components().size()) + " and " + std::to_string(skin.euler());
  }
  if (!why.empty()) {
    fallen.clear();
    reasons.clear();
    for (std::uint32_t k = 0; k < sampled().components.size(); ++k) fall_back(k, why);
    m = SurfaceMesh{};
    append_components(sample->mesh, fallen, m);
  }
  if (fallen.empty()) return r;
  std::vector<std::size_t> order(fallen.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return fallen[a] < fallen[b]; });
  for (const std::size_t i : order) {
    r.fallback_components.push_back(fallen[i]);
    r.fallback_reasons.push_back(reasons[i]);
  }
  r.ok = true;
  r.status = "ok";
  return r;
}

}  // namespace skinmesh::mesh
