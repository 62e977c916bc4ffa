// SPDX-License-Identifier: MIT
// The driver of tet_mesher.hpp: the steps in order, then the output mesh.
#include "skinmesh/tet/tet_mesher.hpp"

#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>

#include "skinmesh/base/text_fields.hpp"
#include "volume_state.hpp"

namespace skinmesh::tet {
namespace {

using detail::CellId;
using detail::RegularTriangulation;
using detail::VertexId;
using detail::VolumeState;

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

TetMesh extract(const VolumeState& s, std::vector<RegionSummary>* regions) {
  const RegularTriangulation& dt = s.dt;
  const detail::Tds3& tds = dt.tds();
  TetMesh m;
  // Output ids: the boundary vertices keep theirs (the surface's first), then the interior
  // vertices in a meshed cell, in insertion order.
  constexpr std::uint32_t kUnused = 0xffffffffu;
  std::vector<std::uint32_t> id(dt.size(), kUnused);
  const std::vector<CellId> cells = s.meshed_cells();
  std::vector<bool> used(dt.size(), false);
  for (const CellId c : cells)
    for (const VertexId v : tds.cell(c).v) used[RegularTriangulation::index_of(v)] = true;
  bool weighted = false;
  for (std::uint32_t i = 0; i < dt.size(); ++i) {
    if (i >= s.boundary_vertices && !used[i]) continue;
    id[i] = static_cast<std::uint32_t>(m.positions.size());
    m.positions.push_back(dt.sphere(i).p);
    m.kind.push_back(s.kind[i]);
    m.weights.push_back(dt.sphere(i).w);
    weighted |= dt.sphere(i).w != 0;
  }
  if (!weighted) m.weights.clear();
  std::map<std::uint32_t, RegionSummary> summary;
  m.tets.reserve(cells.size());
  for (const CellId c : cells) {
    const auto& v = tds.cell(c).v;
    std::array<std::uint32_t, 4> t{};
    for (int i = 0; i < 4; ++i)
      t[static_cast<std::size_t>(i)] = id[RegularTriangulation::index_of(v[static_cast<std::size_t>(i)])];
    m.tets.push_back(t);
    const std::uint32_t r = s.region_of(c);
    m.tet_region.push_back(r);
    RegionSummary& rs = summary[r];
    rs.region = r;
    ++rs.tets;
  }
  // Region volumes from the measured tetrahedra, compensated (the certificate compares them
  // with the surface's enclosed volume to 1e-9).
  for (auto& [r, rs] : summary) {
    std::vector<std::array<std::uint32_t, 4>> part;
    for (std::size_t k = 0; k < m.tets.size(); ++k)
      if (m.tet_region[k] == r) part.push_back(m.tets[k]);
    rs.volume = measure_tets(m.positions, part, s.options.ratio, s.options.sliver_angle_deg).volume;
    if (r >= kFirstCavityRegion) rs.void_index = r - kFirstCavityRegion;
    regions->push_back(rs);
  }
  const mesh::SurfaceMesh& surface = *s.surface;
  for (std::uint32_t k = 0; k < surface.triangle_count(); ++k) {
    m.faces.push_back(surface.triangles[k]);
    m.face_marker.push_back(
        skin_marker(surface.has_component() ? surface.component[surface.triangles[k][0]] : 0));
  }
  for (std::size_t k = 0; k < s.box_faces.size(); ++k) {
    const auto& f = s.box_faces[k];
    m.faces.push_back({id[f[0]], id[f[1]], id[f[2]]});
    m.face_marker.push_back(s.box_markers[k]);
  }
  m.validate();
  return m;
}

}  // namespace

std::string check_options(const TetOptions& o) {
  if (!(o.ratio > 1) || !std::isfinite(o.ratio))
    return "the radius-edge bound must be a number above 1 (got " + base::shortest(o.ratio) +
           "): Delaunay refinement ends only for c > 1 (thesis §5.2)";
  if (!(o.sliver_angle_deg > 0 && o.sliver_angle_deg < 70.5))
    return "the sliver angle must be between 0 and 70.5 degrees (got " +
           base::shortest(o.sliver_angle_deg) +
           "); the regular tetrahedron's dihedral angle is 70.53 degrees";
  if (!(o.improve_angle_deg >= 0 && o.improve_angle_deg < 70.5))
    return "the angle to improve to must be between 0 and 70.5 degrees (got " +
           base::shortest(o.improve_angle_deg) + ")";
  if (!(o.pump_omega > 0 && o.pump_omega < 0.5))
    return "the pumping bound omega must lie in (0, 1/2) (got " + base::shortest(o.pump_omega) +
           "): it keeps the pumped spheres disjoint (Cheng et al.)";
  if (!(o.box_margin >= 0) || !std::isfinite(o.box_margin))
    return "the box margin must be a finite number of at least 0 (got " +
           base::shortest(o.box_margin) + ")";
  if (!(o.max_steiner_factor > 0)) return "the Steiner bound must be positive";
  return {};
}

TetResult tet_mesh(const skin::Skin& skin, const mesh::SampleResult& surface,
                   const mesh::SampleOptions& surface_options, const TetOptions& options) {
  if (const std::string why = check_options(options); !why.empty())
    throw std::invalid_argument(why);
  if (surface_options.cavities == mesh::Cavities::kOnly)
    throw std::invalid_argument(
        "a volume mesh needs the outer skin: the cavities alone bound no body");
  if (surface.mesh.triangle_count() == 0)
    throw std::runtime_error("the surface mesh is empty: there is no body to mesh");
  using Clock = std::chrono::steady_clock;
  delaunay::TriangulationOptions dto;
  VolumeState s(dto);
  s.skin = &skin;
  s.surface = &surface.mesh;
  s.options = options;
  const double g = surface_options.gamma, e = surface_options.epsilon;
  s.stats.theorem_bound = 2 * e / (g * (1 - e));

  TetResult result;
  auto t = Clock::now();
  detail::sculpt(s, {});
  s.stats.seconds_sculpture = seconds_since(t);
  result.t0 = s.quality();

  t = Clock::now();
  detail::refine(s);
  s.stats.seconds_refinement = seconds_since(t);
  result.refined = s.quality();

  t = Clock::now();
  detail::exude(s);
  s.stats.seconds_exudation = seconds_since(t);
  t = Clock::now();
  detail::clean_up(s);
  s.stats.seconds_cleanup = seconds_since(t);

  result.mesh = extract(s, &result.regions);
  result.final = measure(result.mesh, options.ratio, options.sliver_angle_deg);
  result.stats = s.stats;
  result.stats.skinny_left = result.final.skinny;
  result.stats.slivers_left = result.final.slivers;
  std::size_t flat = 0;
  for (const auto& tt : result.mesh.tets) {
    int b = 0;
    for (const std::uint32_t v : tt) b += result.mesh.kind[v] != VertexKind::kInterior;
    if (b == 4) {
      const DihedralRange d = dihedral_range_deg(result.mesh.positions[tt[0]],
                                                 result.mesh.positions[tt[1]],
                                                 result.mesh.positions[tt[2]],
                                                 result.mesh.positions[tt[3]]);
      if (d.min_deg < options.sliver_angle_deg &&
          !(radius_edge_ratio(result.mesh.positions[tt[0]], result.mesh.positions[tt[1]],
                              result.mesh.positions[tt[2]], result.mesh.positions[tt[3]]) >
            options.ratio))
        ++flat;
    }
  }
  result.stats.slivers_left_surface = flat;
  return result;
}

}  // namespace skinmesh::tet
