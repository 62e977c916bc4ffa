// SPDX-License-Identifier: MIT
// Step 2 of tet_mesher.hpp: prioritized Delaunay refinement (thesis Algorithm 5.1).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "skinmesh/kernel/constructions.hpp"
#include "refinement_queue.hpp"
#include "volume_state.hpp"

namespace skinmesh::tet::detail {

void refine(VolumeState& s) {
  const Tds3& tds = s.dt.tds();
  RefinementQueue queue;
  auto consider = [&](CellId c) {
    if (tds.is_infinite(c) || !s.is_meshed(c)) return;
    const auto p = s.corners(c);
    const Point3 t = tet_circumcentre(p[0], p[1], p[2], p[3]);
    // r/l > c, with the circumcentre computed once.
    const double r2 = squared_distance(t, p[0]);
    double l2 = squared_distance(p[0], p[1]);
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        l2 = std::min(l2, squared_distance(p[static_cast<std::size_t>(i)],
                                           p[static_cast<std::size_t>(j)]));
    const double c2 = s.options.ratio * s.options.ratio;
    if (!std::isfinite(r2)) return;  // a flat cell: it has no circumcentre to insert
    if (!(r2 > c2 * l2)) return;
    // d'(t): no vertex lies inside a Delaunay cell's circumsphere, so a corner that is a
    // sample is a nearest sample; only the cells of Steiner points search.
    double d2 = std::numeric_limits<double>::infinity();
    for (const VertexId v : tds.cell(c).v) {
      if (RegularTriangulation::index_of(v) < s.boundary_vertices)
        d2 = std::min(d2, squared_distance(t, s.point(v)));
    }
    if (!std::isfinite(d2)) d2 = s.nearest.squared_distance(t);
    queue.push({d2, c.value, s.keeper.generation_of(c)});
  };
  for (const CellId c : s.meshed_cells()) consider(c);

  const double limit = s.options.max_steiner_factor *
                       static_cast<double>(std::max<std::uint32_t>(s.boundary_vertices, 1));
  // The veto (RegularTriangulation::insert_unless): the conflict region must lie in the
  // skinny cell's region; crossing into another means removing a protected facet between
  // them (regions are separated by protected facets only), which Algorithm 5.1 must not do.
  std::uint32_t want = kNoRegion;
  bool outside = false;
  bool on_box = false;  // a point on the box's faces: the hull cells beyond it change too
  Point3 point;             // the point offered
  double shortest_new = 0;  // with a point moved onto the box: the least new edge allowed
  auto veto = [&](std::span<const CellId> region, std::uint32_t) {
    for (const CellId c : region) {
      if (tds.is_infinite(c)) {
        if (on_box) continue;
        outside = true;
        return true;
      }
      if (s.region_of(c) == kNoRegion) {
        outside = true;
        return true;
      }
      if (s.region_of(c) != want) return true;
      // A point moved onto the box is not the circumcentre: its new edges (to the region's
      // vertices) have no lower bound by the skinny cell's circumradius, and short ones would
      // cascade along the box. It is kept only where they are not much shorter than that.
      if (on_box) {
        for (const VertexId v : tds.cell(c).v) {
          if (!s.is_finite_sphere_vertex(v)) continue;
          if (squared_distance(point, s.point(v)) < shortest_new) {
            outside = true;
            return true;
          }
        }
      }
    }
    return false;
  };
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last = start;
  const auto stale = [&](const RefinementEntry& x) {
    return !tds.is_live(CellId{x.cell}) || s.keeper.generation_of(CellId{x.cell}) != x.generation;
  };
  while (!queue.empty()) {
    const std::optional<RefinementEntry> popped = queue.pop(stale);
    if (!popped) break;
    const RefinementEntry e = *popped;
    // The next candidate's record on its way while this one is handled (the priority order
    // jumps across the molecule: its loads miss the cache).
    if (const RefinementEntry* next = queue.next()) tds.prefetch(CellId{next->cell});
    const CellId c{e.cell};
    if (stale(e)) continue;  // (it went stale in the top bucket)
    const auto p = s.corners(c);
    Point3 t = tet_circumcentre(p[0], p[1], p[2], p[3]);
    if (s.protecting.contains(t)) {
      ++s.stats.protected_skips;
      continue;
    }
    // With a box, a circumcentre beyond it is moved to the nearest point of the box: that
    // splits the box's faces where the solvent's tetrahedra need it (Shewchuk's split of an
    // encroached boundary facet, done at the projection; the box has no acute angle).
    on_box = false;
    if (s.box) {
      const Point3 clamped{std::clamp(t.x, s.box_lo.x, s.box_hi.x),
                           std::clamp(t.y, s.box_lo.y, s.box_hi.y),
                           std::clamp(t.z, s.box_lo.z, s.box_hi.z)};
      on_box = !(clamped == t);
      t = clamped;
      if (on_box && s.protecting.contains(t)) {
        ++s.stats.protected_skips;
        continue;
      }
    }
    want = s.region_of(c);
    outside = false;
    point = t;
    // Half the circumradius (squared): each new edge at least R/2 (read only on the box).
    if (on_box)
      shortest_new =
          0.25 * squared_distance(kernel::circumcentre(p[0], p[1], p[2], p[3]), p[0]);
    const auto index = s.dt.insert_unless({t, 0}, c, veto);
    if (!index) {
      if (outside) {
        ++s.stats.outside_skips;
      } else {
        ++s.stats.veto_skips;
      }
      continue;
    }
    if (s.keeper.broke)
      throw std::logic_error("refinement: an insertion joined two regions");
    s.kind.push_back(on_box ? VertexKind::kBox : VertexKind::kInterior);
    ++(on_box ? s.stats.box_points : s.stats.steiner_points);
    if (static_cast<double>(s.stats.steiner_points + s.stats.box_points) > limit)
      throw std::runtime_error("the refinement inserted more than " +
                               std::to_string(static_cast<long long>(limit)) +
                               " points (the safety bound; Theorem 5.3.1 proves termination)");
    for (const CellId b : s.keeper.born) consider(b);
    if (s.options.progress_seconds > 0) {
      const auto now = Clock::now();
      if (std::chrono::duration<double>(now - last).count() >= s.options.progress_seconds) {
        last = now;
        std::fprintf(stderr, "skin-tet: refinement: %zu points inserted, %zu queued\n",
                     s.stats.steiner_points, queue.size());
      }
    }
  }
}

}  // namespace skinmesh::tet::detail
