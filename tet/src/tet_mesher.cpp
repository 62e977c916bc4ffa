// SPDX-License-Identifier: MIT
// The driver of tet_mesher.hpp: the steps in order, then the output mesh.
#include "skinmesh/tet/tet_mesher.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>

#include "skinmesh/base/text_fields.hpp"
#include "skinmesh/kernel/predicates.hpp"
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
    rs.volume = measure_volume(m.positions, part);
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

// The box's samples: each edge of the box divided into equal parts of about `h`, each face a
// grid of those divisions (shared edges and corners once). The box is the hull of the
// triangulation; the grid's squares are cospherical, and the perturbation picks a diagonal.
std::vector<Point3> box_samples(const Point3& lo, const Point3& hi, double h) {
  const Vec3 side = hi - lo;
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(std::ceil(side[a] / h)));
  auto at = [&](int a, int i) {
    const double lo_a = a == 0 ? lo.x : (a == 1 ? lo.y : lo.z);
    const double hi_a = a == 0 ? hi.x : (a == 1 ? hi.y : hi.z);
    return i == n[a] ? hi_a : lo_a + side[a] * static_cast<double>(i) / n[a];
  };
  std::vector<Point3> out;
  for (int i = 0; i <= n[0]; ++i)
    for (int j = 0; j <= n[1]; ++j)
      for (int k = 0; k <= n[2]; ++k) {
        const bool face = i == 0 || i == n[0] || j == 0 || j == n[1] || k == 0 || k == n[2];
        if (face) out.push_back({at(0, i), at(1, j), at(2, k)});
      }
  return out;
}

// The hull facets as the box's output faces: counter-clockwise seen from outside, marked by
// their plane.
void box_faces(VolumeState& s) {
  const detail::Tds3& tds = s.dt.tds();
  for (std::uint32_t k = 0; k < tds.cell_slots(); ++k) {
    const CellId c{k};
    if (!tds.is_live(c) || tds.is_infinite(c)) continue;
    for (int i = 0; i < 4; ++i) {
      if (!tds.is_infinite(tds.neighbour(c, i))) continue;
      const auto& f = delaunay::kFacetVertex[static_cast<std::size_t>(i)];
      std::array<std::uint32_t, 3> t = {RegularTriangulation::index_of(tds.vertex(c, f[0])),
                                        RegularTriangulation::index_of(tds.vertex(c, f[1])),
                                        RegularTriangulation::index_of(tds.vertex(c, f[2]))};
      const Point3& a = s.dt.sphere(t[0]).p;
      const Point3& b = s.dt.sphere(t[1]).p;
      const Point3& cc = s.dt.sphere(t[2]).p;
      if (kernel::orient3d(a, b, cc, s.point(tds.vertex(c, i))) == Sign::kPositive)
        std::swap(t[1], t[2]);
      std::uint32_t face = 0;
      const double lo[3] = {s.box_lo.x, s.box_lo.y, s.box_lo.z};
      const double hi[3] = {s.box_hi.x, s.box_hi.y, s.box_hi.z};
      for (int axis = 0; axis < 3; ++axis) {
        if (a[axis] == lo[axis] && b[axis] == lo[axis] && cc[axis] == lo[axis])
          face = static_cast<std::uint32_t>(2 * axis);
        if (a[axis] == hi[axis] && b[axis] == hi[axis] && cc[axis] == hi[axis])
          face = static_cast<std::uint32_t>(2 * axis + 1);
      }
      s.box_faces.push_back(t);
      s.box_markers.push_back(kBoxMarker + face);
    }
  }
}

}  // namespace

std::string check_options(const TetOptions& o) {
  if (!(o.ratio > 1) || !std::isfinite(o.ratio))
    return "the radius-edge bound must be a number above 1 (got " + base::shortest(o.ratio) +
           "): Delaunay refinement ends only for c > 1 (thesis §5.2)";
  // Above 30 degrees nearly every tetrahedron of a Delaunay mesh would be a sliver to remove
  // (the thesis's last bin is [30, inf); the regular tetrahedron's angle is 70.5): steps 3
  // and 4 would try to rebuild the whole mesh.
  if (!(o.sliver_angle_deg > 0 && o.sliver_angle_deg <= 30))
    return "the sliver angle must be between 0 and 30 degrees (got " +
           base::shortest(o.sliver_angle_deg) +
           "); above it nearly every tetrahedron of a Delaunay mesh would count as one";
  if (!(o.improve_angle_deg >= 0 && o.improve_angle_deg <= 30))
    return "the angle to improve to must be between 0 and 30 degrees (got " +
           base::shortest(o.improve_angle_deg) +
           "); above it nearly every tetrahedron of a Delaunay mesh would be poor";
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
                   const mesh::SampleOptions& surface_options, const TetOptions& options,
                   SampleStream* stream) {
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
  s.voids_filled = surface_options.cavities == mesh::Cavities::kRemove;
  const double g = surface_options.gamma, e = surface_options.epsilon;
  s.stats.theorem_bound = 2 * e / (g * (1 - e));

  TetResult result;
  auto t = Clock::now();
  std::vector<Point3> box_points;
  if (options.box_margin > 0) {
    // The molecule's box: the skin's samples' bounding box, M beyond on every side.
    Point3 lo = surface.mesh.positions[0], hi = lo;
    for (const Point3& p : surface.mesh.positions) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    const double m = options.box_margin;
    // The box's samples must stay clear of the skin's (a margin below the surface's longest
    // edge puts them among the skin's Delaunay neighbours, and the surface triangles stop
    // being Delaunay facets), and the box's squared size must be a double.
    double longest = 0;
    for (const auto& tri : surface.mesh.triangles) {
      for (std::size_t i = 0; i < 3; ++i) {
        longest = std::max(longest, squared_distance(surface.mesh.positions[tri[i]],
                                                     surface.mesh.positions[tri[(i + 1) % 3]]));
      }
    }
    longest = std::sqrt(longest);
    if (!(m >= longest))
      throw std::invalid_argument("the box margin " + base::shortest(m) +
                                  " is below the surface mesh's longest edge (" +
                                  base::shortest(longest) +
                                  "): the box would crowd the skin's samples; give at least that");
    const Vec3 extent = (hi - lo) + Vec3{2 * m, 2 * m, 2 * m};
    if (!std::isfinite(squared_norm(extent)) || !(squared_norm(extent) < 1e200))
      throw std::invalid_argument("the box margin " + base::shortest(m) +
                                  " makes a box whose size squared exceeds 1e200 (the predicates square it again)");
    s.box = true;
    s.box_lo = {lo.x - m, lo.y - m, lo.z - m};
    s.box_hi = {hi.x + m, hi.y + m, hi.z + m};
    // Coarse far out: the grid's spacing is half the margin (the refinement grades the
    // solvent from the skin's spacing to it), but no more than 64 divisions of the largest side.
    const Vec3 side = s.box_hi - s.box_lo;
    const double h = std::max(m / 2, std::max({side.x, side.y, side.z}) / 64);
    box_points = box_samples(s.box_lo, s.box_hi, h);
  }
  // The indexes from now on: the wait for the stream's last insertions and its renumbering
  // (0.1 s on 1IYE) left this core idle.
  detail::IndexBuild indexes(surface.mesh, box_points);
  SampleStream::Built streamed;
  if (stream) streamed = stream->finish();
  detail::sculpt(s, box_points, stream ? &streamed : nullptr, indexes);
  s.stats.seconds_sculpture = seconds_since(t);

  t = Clock::now();
  detail::refine(s);
  s.stats.seconds_refinement = seconds_since(t);
  detail::finish_sculpture_check(s);  // (F at T0's circumcentres, meanwhile on a second thread)
  result.t0 = s.t0_quality;           // (measured there too)
  result.refined = s.quality();

  // The clean-up of what no pumping can help (the cells against the skin) first, while no
  // vertex has a weight; then pumping and the clean-up of the rest; what is left (the
  // clean-up's points' stars included) is pumped and cleaned once more.
  detail::count_refined_slivers(s);
  t = Clock::now();
  detail::clean_up(s, true);
  s.stats.seconds_cleanup += seconds_since(t);
  for (int pass = 0; pass < 2; ++pass) {
    if (pass > 0 && detail::poor_cells(s) == 0) break;
    t = Clock::now();
    detail::exude(s, pass == 0);
    s.stats.seconds_exudation += seconds_since(t);
    t = Clock::now();
    detail::clean_up(s, false);
    s.stats.seconds_cleanup += seconds_since(t);
  }

  if (s.box) box_faces(s);
  result.mesh = extract(s, &result.regions);
  result.final = s.quality();  // (the certificate measures the output again)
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
  // Counted on the output: a vertex may be pumped in both passes, or a box point added.
  result.stats.box_vertices = result.stats.box_triangles = result.stats.pumped_vertices = 0;
  for (std::size_t v = 0; v < result.mesh.vertex_count(); ++v) {
    result.stats.box_vertices += result.mesh.kind[v] == VertexKind::kBox;
    result.stats.pumped_vertices += !result.mesh.weights.empty() && result.mesh.weights[v] > 0;
  }
  for (const std::uint32_t k : result.mesh.face_marker) result.stats.box_triangles += k >= kBoxMarker;
  return result;
}

}  // namespace skinmesh::tet
