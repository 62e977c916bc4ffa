// SPDX-License-Identifier: MIT
// Step 1 of tet_mesher.hpp: the samples' Delaunay triangulation, its protected facets, the
// regions, and T0 (thesis §5.3.1).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "skinmesh/base/background.hpp"
#include "skinmesh/kernel/constructions.hpp"
#include "skinmesh/kernel/predicates.hpp"
#include "skinmesh/tet/tet_quality.hpp"
#include "volume_state.hpp"

namespace skinmesh::tet::detail {
namespace {

std::string fmt(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

}  // namespace

FacetKey facet_key(VertexId a, VertexId b, VertexId c) {
  std::uint32_t x = a.value, y = b.value, z = c.value;
  if (y < x) std::swap(x, y);
  if (z < y) std::swap(y, z);
  if (y < x) std::swap(x, y);
  return {{x, y, z}};
}

FacetKey facet_key_of(const Tds3& tds, CellId c, int i) {
  const auto& f = delaunay::kFacetVertex[static_cast<std::size_t>(i)];
  return facet_key(tds.vertex(c, f[0]), tds.vertex(c, f[1]), tds.vertex(c, f[2]));
}

RegionKeeper::QuadKey RegionKeeper::quad_key(const Tds3& tds, CellId c) {
  QuadKey k{};
  for (int i = 0; i < 4; ++i) k.v[i] = tds.vertex(c, i).value;
  std::sort(std::begin(k.v), std::end(k.v));
  return k;
}

// Infinite cells (region none) die with the hull facets a point on the box replaces; the
// finite cells decide the region.
//
// The memo is needed only by the undo of a change that joined regions: the undo of any other
// change kills cells of one region r (the change gave r to all it made, and no infinite cell
// is made where none died) and brings back cells that all had r, which the rule above gives
// them. So only such a change, or one that kills an infinite cell, is remembered: pumping and
// the clean-up spent a third of their time on the memo of every change (on 1IYE), whose
// regions come out the same.
void RegionKeeper::cells_dying(const Tds3& tds, std::span<const CellId> dying) {
  dying_region_ = kNoRegion;
  bool first = true, joined = false, infinite = false;
  for (const CellId c : dying) {
    if (tds.is_infinite(c)) {
      infinite = true;
      continue;
    }
    if (first) dying_region_ = region[c.value];
    first = false;
    if (region[c.value] != dying_region_) joined = true;
  }
  broke |= joined;
  if (remember && (joined || infinite))
    for (const CellId c : dying) memo_.emplace(quad_key(tds, c), region[c.value]);
}

void RegionKeeper::fit(std::size_t slots) const {
  if (shape_known.size() >= slots) return;
  shape_known.resize(slots, 0);
  shape.resize(slots);
}

void RegionKeeper::cells_born(const Tds3& tds, std::span<const CellId> cells) {
  if (region.size() < tds.cell_slots()) region.resize(tds.cell_slots(), kNoRegion);
  if (generation.size() < tds.cell_slots()) generation.resize(tds.cell_slots(), 0);
  fit(tds.cell_slots());
  for (const CellId c : cells) {
    shape_known[c.value] = 0;
    ++generation[c.value];
  }
  for (const CellId c : cells) {
    std::uint32_t r = tds.is_infinite(c) ? kNoRegion : dying_region_;
    if (remember && !memo_.empty()) {
      const auto it = memo_.find(quad_key(tds, c));
      if (it != memo_.end()) r = it->second;
    }
    region[c.value] = r;
  }
  born.assign(cells.begin(), cells.end());
}

std::array<Point3, 4> VolumeState::corners(CellId c) const {
  const auto& v = dt.tds().cell(c).v;
  return {point(v[0]), point(v[1]), point(v[2]), point(v[3])};
}

const RegionKeeper::Shape& VolumeState::shape(CellId c) const {
  if (keeper.shape_known.size() <= c.value) keeper.fit(dt.tds().cell_slots());
  RegionKeeper::Shape& sh = keeper.shape[c.value];
  if (!keeper.shape_known[c.value]) {
    const auto p = corners(c);
    sh.ratio = radius_edge_ratio(p[0], p[1], p[2], p[3]);
    sh.dihedral = dihedral_range_deg(p[0], p[1], p[2], p[3]);
    keeper.shape_known[c.value] = 1;
  }
  return sh;
}

std::vector<CellId> VolumeState::meshed_cells() const {
  std::vector<CellId> out;
  const Tds3& tds = dt.tds();
  for (std::uint32_t k = 0; k < tds.cell_slots(); ++k) {
    const CellId c{k};
    if (tds.is_live(c) && !tds.is_infinite(c) && is_meshed(c)) out.push_back(c);
  }
  return out;
}

void VolumeState::fill_shapes(std::span<const CellId> cells) const {
  keeper.fit(dt.tds().cell_slots());
  // Each cell's own slot is written: the two halves share nothing but the read-only mesh.
  auto fill = [&](std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to; ++k) (void)shape(cells[k]);
  };
  base::Background half([&] { fill(cells.size() / 2, cells.size()); });
  fill(0, cells.size() / 2);
  half.wait();
}

TetQuality VolumeState::quality() const {
  // measure_tets's figures on the corners in cell order (the output's tetrahedra have them
  // in the same order), with the shapes from the cache.
  QualityTally tally(options.ratio, options.sliver_angle_deg);
  const std::vector<CellId> cells = meshed_cells();
  fill_shapes(cells);
  for (const CellId c : cells) {
    const RegionKeeper::Shape& sh = shape(c);
    const auto p = corners(c);
    tally.add(sh.ratio, sh.dihedral, p[0], p[1], p[2], p[3]);
  }
  return tally.result();
}

int VolumeState::boundary_corners(CellId c) const {
  int n = 0;
  for (const VertexId v : dt.tds().cell(c).v)
    if (is_finite_sphere_vertex(v) && kind[RegularTriangulation::index_of(v)] != VertexKind::kInterior) ++n;
  return n;
}

IndexBuild::IndexBuild(const mesh::SurfaceMesh& surface, std::span<const Point3> box_points)
    : thread_([this, &surface, box_points] {
        std::vector<Point3> boundary(surface.positions);
        boundary.insert(boundary.end(), box_points.begin(), box_points.end());
        built_.nearest = NearestPoints(boundary);
        std::vector<Ball> balls;
        balls.reserve(surface.triangle_count());
        for (const auto& t : surface.triangles) {
          const Point3& a = surface.positions[t[0]];
          const Point3 o =
              kernel::circumcentre(a, surface.positions[t[1]], surface.positions[t[2]]);
          balls.push_back({o, squared_distance(o, a)});
        }
        built_.protecting = BallGrid(std::move(balls));
      }) {}

SampleIndexes IndexBuild::take() {
  thread_.wait();
  return std::move(built_);
}

void sculpt(VolumeState& s, std::span<const Point3> box_points, SampleStream::Built* streamed,
            IndexBuild& indexes) {
  const mesh::SurfaceMesh& surface = *s.surface;
  const std::size_t ns = surface.vertex_count();
  std::vector<WeightedPoint> points;
  points.reserve(ns + box_points.size());
  for (const Point3& p : surface.positions) points.push_back({p, 0});
  for (const Point3& p : box_points) points.push_back({p, 0});
  // The stream's triangulation is the same complex (sample_stream.hpp); its points are
  // compared exactly, and it is taken only with every sample a vertex of the surface. The
  // box's points follow (their indices too), one at a time.
  const bool adopt = streamed && streamed->dt.dimension() == 3 &&
                     std::equal(streamed->points.begin(), streamed->points.end(),
                                surface.positions.begin(), surface.positions.end());
  if (adopt) {
    s.dt = std::move(streamed->dt);
    for (const Point3& p : box_points) (void)s.dt.insert({p, 0});
    s.stats.streamed_triangulation = true;
  } else {
    s.dt.insert_all(points);
  }
  if (s.dt.dimension() != 3)
    throw std::runtime_error("the samples span no volume (their dimension is " +
                             std::to_string(s.dt.dimension()) + ")");
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    if (s.dt.state(i) != RegularTriangulation::State::kVertex)
      throw std::runtime_error("sample " + std::to_string(i) +
                               " repeats another one: it is not a vertex of their Delaunay "
                               "triangulation");
  }
  s.boundary_vertices = static_cast<std::uint32_t>(points.size());
  s.kind.assign(ns, VertexKind::kSkin);
  s.kind.resize(points.size(), VertexKind::kBox);
  s.stats.surface_vertices = ns;
  s.stats.surface_triangles = surface.triangle_count();
  s.stats.box_vertices = box_points.size();

  const Tds3& tds = s.dt.tds();
  // The surface triangles as facets: each must be one (a restricted Delaunay triangle is a
  // Delaunay facet, §5.3.1). inner[k] is the cell on the body's side of triangle k. Each
  // triangle is looked for among the cells of its least vertex: the cells are listed per
  // corner in one pass over them (CSR), in slot order, which walks memory in order where a
  // search of each vertex's star jumps (a third of the sculpture's time before).
  const std::uint32_t nt = static_cast<std::uint32_t>(surface.triangle_count());
  const std::uint32_t slots = static_cast<std::uint32_t>(tds.cell_slots());
  std::vector<CellId> inner(nt), outer(nt);
  // f(cell, surface vertex) for every live cell and each of its corners that is a sample.
  const auto for_each_sample_corner = [&](auto&& f) {
    for (std::uint32_t k = 0; k < slots; ++k) {
      if (!tds.is_live(CellId{k})) continue;
      for (const VertexId v : tds.cell(CellId{k}).v)
        if (s.is_finite_sphere_vertex(v) && RegularTriangulation::index_of(v) < ns)
          f(CellId{k}, RegularTriangulation::index_of(v));
    }
  };
  std::vector<std::uint32_t> first(ns + 1, 0);
  for_each_sample_corner([&](CellId, std::uint32_t v) { ++first[v + 1]; });
  for (std::size_t v = 0; v < ns; ++v) first[v + 1] += first[v];
  std::vector<CellId> cells_of(first[ns]);
  {
    std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
    for_each_sample_corner([&](CellId c, std::uint32_t v) { cells_of[fill[v]++] = c; });
  }
  // A bit per cell facet: protected (the flood fill below stops there).
  std::vector<unsigned char> guarded(slots, 0);
  s.protected_facets.reserve(nt);
  for (std::uint32_t k = 0; k < nt; ++k) {
    const auto& t = surface.triangles[k];
    const std::uint32_t least = std::min({t[0], t[1], t[2]});
    const VertexId a = RegularTriangulation::vertex_of(t[0]);
    const VertexId b = RegularTriangulation::vertex_of(t[1]);
    const VertexId c = RegularTriangulation::vertex_of(t[2]);
    CellId found = delaunay::kNoCell;
    int opposite = -1;
    for (std::uint32_t j = first[least]; j < first[least + 1]; ++j) {
      const CellId x = cells_of[j];
      if (tds.has_vertex(x, a) && tds.has_vertex(x, b) && tds.has_vertex(x, c)) {
        found = x;
        for (int i = 0; i < 4; ++i) {
          const VertexId v = tds.vertex(x, i);
          if (v != a && v != b && v != c) opposite = i;
        }
        break;
      }
    }
    if (found == delaunay::kNoCell)
      throw std::runtime_error("surface triangle " + std::to_string(k) + " (" +
                               std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " +
                               std::to_string(t[2]) +
                               ") is not a facet of the samples' Delaunay triangulation");
    const CellId across = tds.neighbour(found, opposite);
    guarded[found.value] |= static_cast<unsigned char>(1u << opposite);
    guarded[across.value] |= static_cast<unsigned char>(1u << tds.mirror_index(found, opposite));
    // The cell whose apex lies below the triangle (against its outward normal) is inner.
    const VertexId apex = tds.vertex(found, opposite);
    bool found_inner;
    if (apex == delaunay::kInfiniteVertex) {
      found_inner = false;
    } else {
      found_inner = kernel::orient3d(surface.positions[t[0]], surface.positions[t[1]],
                                     surface.positions[t[2]], s.point(apex)) == Sign::kNegative;
    }
    inner[k] = found_inner ? found : across;
    outer[k] = found_inner ? across : found;
    s.protected_facets.insert(facet_key(a, b, c));
  }
  cells_of = {};
  first = {};

  // Regions: flood fill across the facets that are not protected.
  constexpr std::uint32_t kUnset = 0xffffffffu;
  std::vector<std::uint32_t> group(slots, kUnset);
  std::uint32_t groups = 0;
  std::vector<CellId> stack;
  for (std::uint32_t k = 0; k < slots; ++k) {
    const CellId c0{k};
    if (!tds.is_live(c0) || tds.is_infinite(c0) || group[k] != kUnset) continue;
    group[k] = groups;
    stack.assign(1, c0);
    while (!stack.empty()) {
      const CellId c = stack.back();
      stack.pop_back();
      for (int i = 0; i < 4; ++i) {
        if (guarded[c.value] & (1u << i)) continue;
        const CellId d = tds.neighbour(c, i);
        if (tds.is_infinite(d) || group[d.value] != kUnset) continue;
        group[d.value] = groups;
        stack.push_back(d);
      }
    }
    ++groups;
  }
  const bool box = !box_points.empty();
  std::vector<std::uint32_t> label(groups, kUnset);
  auto give = [&](CellId c, std::uint32_t r, std::uint32_t k) {
    if (tds.is_infinite(c)) {
      if (r == kBodyRegion)
        throw std::runtime_error("surface triangle " + std::to_string(k) +
                                 " has the hull of the samples on its inner side");
      return;
    }
    std::uint32_t& l = label[group[c.value]];
    if (l == kUnset) l = r;
    if (l != r)
      throw std::runtime_error("the surface does not separate the regions: the cells on the " +
                               std::string(r == kBodyRegion ? "inner" : "outer") +
                               " side of surface triangle " + std::to_string(k) +
                               " are joined to cells on the other side of the surface");
  };
  const auto& components = s.skin->components();
  std::uint32_t max_region = box ? kSolventRegion : kBodyRegion;
  for (std::uint32_t k = 0; k < surface.triangle_count(); ++k) {
    const auto& t = surface.triangles[k];
    const std::uint32_t comp = surface.has_component() ? surface.component[t[0]] : 0;
    std::uint32_t out_region = kNoRegion;
    if (comp < components.size() &&
        components[comp].kind == skin::SkinComponent::Kind::kCavity &&
        components[comp].region != skin::kNone) {
      out_region = kFirstCavityRegion + components[comp].region;
    } else {
      out_region = kSolventRegion;
    }
    max_region = std::max(max_region, out_region);
    give(inner[k], kBodyRegion, k);
    give(outer[k], out_region, k);
  }
  // The per-slot arrays sized for the triangulation's capacity up front: the refinement's
  // cells would otherwise grow them by copies into fresh pages (whose zeroing is slow on a VM).
  {
    const std::size_t room = std::max<std::size_t>(tds.cell_capacity(), slots + slots / 2);
    s.keeper.region.reserve(room);
    s.keeper.generation.reserve(room);
    s.keeper.shape.reserve(room);
    s.keeper.shape_known.reserve(room);
  }
  s.keeper.region.assign(slots, kNoRegion);
  for (std::uint32_t k = 0; k < slots; ++k) {
    const CellId c{k};
    if (!tds.is_live(c) || tds.is_infinite(c)) continue;
    const std::uint32_t l = label[group[k]];
    // A group no surface triangle bounds lies between the surface and the hull: solvent.
    s.keeper.region[k] = l == kUnset ? kSolventRegion : l;
  }
  s.meshed.assign(max_region + 1, box);
  s.meshed[kNoRegion] = false;
  s.meshed[kBodyRegion] = true;
  s.keeper.forget_shapes();  // (any shape asked before the keeper saw the changes)
  s.dt.set_observer(&s.keeper);

  // T0 (§5.3.1): the cells whose circumcentre lies inside the body, against the regions. The
  // comparison changes nothing the mesher uses (the regions come from the flood fill): it runs
  // on a second thread, on a copy of T0, while the refinement goes on (finish_sculpture_check).
  auto check = std::make_unique<SculptureCheck>();
  check->points.reserve(points.size());
  for (const WeightedPoint& p : points) check->points.push_back(p.p);
  check->cells.reserve(tds.live_cell_count());
  for (std::uint32_t k = 0; k < slots; ++k) {
    const CellId c{k};
    if (!tds.is_live(c) || tds.is_infinite(c)) continue;
    const auto& v = tds.cell(c).v;
    check->cells.push_back({{RegularTriangulation::index_of(v[0]), RegularTriangulation::index_of(v[1]),
                             RegularTriangulation::index_of(v[2]), RegularTriangulation::index_of(v[3])},
                            s.keeper.region[k] == kBodyRegion, s.is_meshed(c)});
  }
  s.sculpture_check = std::move(check);
  s.sculpture_checking = std::make_unique<base::Background>(
      [&check = *s.sculpture_check, &sk = *s.skin, filled = s.voids_filled,
       sliver = s.options.sliver_angle_deg, ratio = s.options.ratio] {
        // T0's quality, as VolumeState::quality() measures it (the same cells in the same
        // order, the same shape functions), here while the refinement changes the cells.
        QualityTally tally(ratio, sliver);
        for (const SculptureCheck::Cell& c : check.cells) {
          if (!c.meshed) continue;
          const Point3 &a = check.points[c.v[0]], &b = check.points[c.v[1]],
                       &e = check.points[c.v[2]], &d = check.points[c.v[3]];
          tally.add(radius_edge_ratio(a, b, e, d), dihedral_range_deg(a, b, e, d), a, b, e, d);
        }
        check.t0 = tally.result();
        for (const SculptureCheck::Cell& c : check.cells) {
          const Point3 &a = check.points[c.v[0]], &b = check.points[c.v[1]],
                       &e = check.points[c.v[2]], &d = check.points[c.v[3]];
          const double f = sk.value(tet_circumcentre(a, b, e, d));
          const bool inside = f < 0;
          if (inside == c.body) continue;
          if (filled && c.body) {
            // With the voids filled (Cavities::kRemove) the body's region holds them: their
            // cells have F > 0 and are not compared (a real mismatch of that kind is not seen
            // then).
            ++check.filled;
            continue;
          }
          ++check.mismatches;
          // T0's corners are all samples (skin or box): four boundary corners.
          const DihedralRange range = dihedral_range_deg(a, b, e, d);
          ++check.flat_surface_mismatches;
          if (check.notes.size() < 5) {
            std::string note = "the tetrahedron of samples " + std::to_string(c.v[0]) + ", " +
                               std::to_string(c.v[1]) + ", " + std::to_string(c.v[2]) + ", " +
                               std::to_string(c.v[3]) + " has its circumcentre " +
                               (inside ? "inside" : "outside") + " the skin (F = " + fmt(f) +
                               ") but lies " + (c.body ? "inside" : "outside") +
                               " the surface mesh; its least dihedral angle is " +
                               fmt(range.min_deg) + " degrees";
            note += range.min_deg < sliver
                        ? " and its four vertices are samples: the flat tetrahedron between "
                          "surface triangles and the skin of Lemma 5.3.1"
                        : "";
            check.notes.push_back(note);
          }
        }
      });

  SampleIndexes built = indexes.take();
  s.nearest = std::move(built.nearest);
  s.protecting = std::move(built.protecting);
}

void finish_sculpture_check(VolumeState& s) {
  if (!s.sculpture_checking) return;
  s.sculpture_checking->wait();
  const SculptureCheck& check = *s.sculpture_check;
  s.stats.sculpture_mismatches += check.mismatches;
  s.stats.sculpture_flat_surface_mismatches += check.flat_surface_mismatches;
  s.stats.sculpture_filled += check.filled;
  s.t0_quality = check.t0;
  s.stats.sculpture_notes.insert(s.stats.sculpture_notes.end(), check.notes.begin(),
                                 check.notes.end());
  s.sculpture_checking.reset();
  s.sculpture_check.reset();
}

}  // namespace skinmesh::tet::detail
