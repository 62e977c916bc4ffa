// SPDX-License-Identifier: MIT
// Exact self-intersections of surface meshes (self_intersections.hpp): a grid of bounding boxes
// proposes the pairs, the shared vertex ids decide which common points are allowed, and the
// kernel's exact closed-triangle intersection (kernel/triangle_intersection.hpp) decides.
#include "skinmesh/mesh/self_intersections.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <queue>
#include <utility>

#include "skinmesh/kernel/predicates.hpp"
#include "skinmesh/kernel/triangle_intersection.hpp"

namespace skinmesh::mesh {
namespace {

using kernel::Axis;
using kernel::closed_triangles_meet;
using kernel::ClosedTriangle;
using kernel::collinear;
using kernel::lex_less;
using kernel::lex_max;
using kernel::lex_min;
using kernel::make_closed_segment;
using kernel::make_closed_triangle;

// Triangles (v, a, b) and (v, c, d) share exactly the vertex v: do they have a common point
// other than v? Take such a point x; the ray from v through x leaves each triangle at an "exit"
// point: on the opposite edge [a, b] of a proper triangle, at a or b for a degenerate one. The
// nearer of the two exits lies in both triangles, and it is not v. Conversely an exit point
// other than v lying in the other triangle is such a common point.
bool exits_meet(const Point3& v, const Point3& a, const Point3& b, const ClosedTriangle& self,
                const ClosedTriangle& other) {
  if (self.proper) return closed_triangles_meet(make_closed_segment(a, b), other);
  for (const Point3* p : {&a, &b}) {
    if (!(*p == v) && closed_triangles_meet(make_closed_segment(*p, *p), other)) return true;
  }
  return false;
}

// Does the pair of mesh triangles i, j intersect improperly (see find_self_intersections)?
bool improper_pair(const SurfaceMesh& mesh, std::size_t i, std::size_t j, const ClosedTriangle& si,
                   const ClosedTriangle& sj) {
  const auto& ti = mesh.triangles[i];
  const auto& tj = mesh.triangles[j];
  int shared = 0;
  std::size_t ki[3] = {0, 0, 0}, kj[3] = {0, 0, 0};  // positions of the shared ids in ti, tj
  for (std::size_t a = 0; a < 3; ++a) {
    for (std::size_t b = 0; b < 3; ++b) {
      if (ti[a] == tj[b]) {
        ki[shared] = a;
        kj[shared] = b;
        ++shared;
      }
    }
  }
  const auto& P = mesh.positions;
  switch (shared) {
    case 0:
      return closed_triangles_meet(si, sj);
    case 1: {
      const Point3& v = P[ti[ki[0]]];
      const Point3& a = P[ti[(ki[0] + 1) % 3]];
      const Point3& b = P[ti[(ki[0] + 2) % 3]];
      const Point3& c = P[tj[(kj[0] + 1) % 3]];
      const Point3& d = P[tj[(kj[0] + 2) % 3]];
      return exits_meet(v, a, b, si, sj) || exits_meet(v, c, d, sj, si);
    }
    case 2: {
      const Point3& u = P[ti[ki[0]]];
      const Point3& v = P[ti[ki[1]]];
      const Point3& a = P[ti[3 - ki[0] - ki[1]]];
      const Point3& b = P[tj[3 - kj[0] - kj[1]]];
      if (u == v) {
        // Both are the segments [u, a] and [u, b]: more than u in common iff they leave u in
        // the same direction.
        if (a == u || b == u || !collinear(u, a, b)) return false;
        return lex_less(u, a) == lex_less(u, b);
      }
      if (si.proper && sj.proper) {
        // Planes through the line uv: they meet in [u, v] only, unless they are one plane and
        // the triangles lie on the same side of the edge.
        if (kernel::orient3d(u, v, a, b) != Sign::kZero) return false;
        const Sign sa = kernel::orient2d(u, v, a, si.axis), sb = kernel::orient2d(u, v, b, si.axis);
        return sa != Sign::kZero && sa == sb;
      }
      // A proper triangle meets the line uv in [u, v] only.
      if (si.proper || sj.proper) return false;
      // Both on the line uv: they overlap beyond [u, v] iff both reach past the same end.
      const Point3& lo = lex_min(u, v);
      const Point3& hi = lex_max(u, v);
      return (lex_less(hi, a) && lex_less(hi, b)) || (lex_less(a, lo) && lex_less(b, lo));
    }
    default:
      return true;  // the same three vertices: a duplicated triangle
  }
}

struct Box {
  Point3 lo, hi;
};

bool boxes_overlap(const Box& a, const Box& b) {
  return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y &&
         a.lo.z <= b.hi.z && b.lo.z <= a.hi.z;
}

}  // namespace

// =============================================================================================
// Self-intersections of a mesh
// =============================================================================================
//
// Candidate pairs are the pairs of overlapping bounding boxes (closed boxes: touching counts).
// They are found with a uniform grid whose cell size is twice the median of the triangles'
// largest box extents; each triangle is entered in every cell its box covers, and a pair seen in
// a cell is tested only in the cell holding the lower corner of the intersection of the two
// boxes (that point lies in both boxes, so both triangles are entered there), hence exactly once.
// Triangles covering more than kMaxCellsPerTriangle cells are kept out of the grid and tested
// against every box. The cost is about linear for meshes of triangles of similar size.

std::vector<SelfIntersection> find_self_intersections(const SurfaceMesh& mesh,
                                                      std::size_t max_report) {
  mesh.validate();
  const std::size_t nt = mesh.triangle_count();
  std::vector<SelfIntersection> result;
  if (nt < 2 || max_report == 0) return result;

  std::vector<Box> box(nt);
  std::vector<ClosedTriangle> shape(nt);
  std::vector<double> extent(nt);
  Box all{mesh.positions[mesh.triangles[0][0]], mesh.positions[mesh.triangles[0][0]]};
  for (std::size_t t = 0; t < nt; ++t) {
    const Point3& a = mesh.positions[mesh.triangles[t][0]];
    const Point3& b = mesh.positions[mesh.triangles[t][1]];
    const Point3& c = mesh.positions[mesh.triangles[t][2]];
    box[t].lo = {std::min({a.x, b.x, c.x}), std::min({a.y, b.y, c.y}), std::min({a.z, b.z, c.z})};
    box[t].hi = {std::max({a.x, b.x, c.x}), std::max({a.y, b.y, c.y}), std::max({a.z, b.z, c.z})};
    shape[t] = make_closed_triangle(a, b, c);
    extent[t] =
        std::max({box[t].hi.x - box[t].lo.x, box[t].hi.y - box[t].lo.y, box[t].hi.z - box[t].lo.z});
    all.lo = {std::min(all.lo.x, box[t].lo.x), std::min(all.lo.y, box[t].lo.y),
              std::min(all.lo.z, box[t].lo.z)};
    all.hi = {std::max(all.hi.x, box[t].hi.x), std::max(all.hi.y, box[t].hi.y),
              std::max(all.hi.z, box[t].hi.z)};
  }

  // The first max_report pairs in (t1, t2) order: a max-heap of the best ones so far.
  const auto pair_less = [](const SelfIntersection& x, const SelfIntersection& y) {
    return x.t1 != y.t1 ? x.t1 < y.t1 : x.t2 < y.t2;
  };
  std::priority_queue<SelfIntersection, std::vector<SelfIntersection>, decltype(pair_less)> best(
      pair_less);
  const auto test = [&](std::size_t i, std::size_t j) {
    if (i > j) std::swap(i, j);
    const SelfIntersection candidate{i, j};
    if (best.size() == max_report && !pair_less(candidate, best.top())) return;
    if (!improper_pair(mesh, i, j, shape[i], shape[j])) return;
    best.push(candidate);
    if (best.size() > max_report) best.pop();
  };

  // Grid geometry. The extents are finite (finite coordinates), but their differences may
  // overflow for coordinates near the double range: such a mesh gets one cell.
  std::vector<double> sorted_extent = extent;
  std::nth_element(sorted_extent.begin(),
                   sorted_extent.begin() + static_cast<std::ptrdiff_t>(nt / 2),
                   sorted_extent.end());
  const double span = std::max({all.hi.x - all.lo.x, all.hi.y - all.lo.y, all.hi.z - all.lo.z});
  double h = 2 * sorted_extent[nt / 2];
  if (!(h > 0)) h = span / std::cbrt(static_cast<double>(nt));
  if (!(h > 0) || !std::isfinite(span) || !std::isfinite(h)) h = 0;
  constexpr std::size_t kMaxCellsPerTriangle = 64;
  std::array<std::size_t, 3> dims = {1, 1, 1};
  if (h > 0) {
    // Keep the grid at most about 8 cells per triangle (and well inside 64-bit keys).
    const double max_cells = 8.0 * static_cast<double>(nt) + 64;
    for (;;) {
      double cells = 1;
      for (int k = 0; k < 3; ++k) {
        cells *= std::floor((all.hi[k] - all.lo[k]) / h) + 1;
      }
      if (cells <= max_cells) break;
      h *= 2;
    }
    for (int k = 0; k < 3; ++k) {
      dims[static_cast<std::size_t>(k)] =
          static_cast<std::size_t>(std::floor((all.hi[k] - all.lo[k]) / h)) + 1;
    }
  }
  const auto cell_of = [&](double x, int k) -> std::size_t {
    if (h == 0) return 0;
    const double c = std::floor((x - all.lo[k]) / h);
    const std::size_t dim = dims[static_cast<std::size_t>(k)];
    if (!(c > 0)) return 0;
    return std::min(static_cast<std::size_t>(c), dim - 1);
  };

  struct Entry {
    std::uint64_t cell;
    std::uint32_t tri;
  };
  std::vector<Entry> entries;
  entries.reserve(2 * nt);
  std::vector<std::size_t> big;
  std::vector<bool> is_big(nt, false);
  for (std::size_t t = 0; t < nt; ++t) {
    std::array<std::size_t, 3> lo{}, hi{};
    std::size_t cells = 1;
    for (int k = 0; k < 3; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      lo[uk] = cell_of(box[t].lo[k], k);
      hi[uk] = cell_of(box[t].hi[k], k);
      cells *= hi[uk] - lo[uk] + 1;
    }
    if (cells > kMaxCellsPerTriangle) {
      big.push_back(t);
      is_big[t] = true;
      continue;
    }
    for (std::size_t x = lo[0]; x <= hi[0]; ++x) {
      for (std::size_t y = lo[1]; y <= hi[1]; ++y) {
        for (std::size_t z = lo[2]; z <= hi[2]; ++z) {
          entries.push_back({(static_cast<std::uint64_t>(x) * dims[1] + y) * dims[2] + z,
                             static_cast<std::uint32_t>(t)});
        }
      }
    }
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.cell != b.cell ? a.cell < b.cell : a.tri < b.tri;
  });
  for (std::size_t g0 = 0; g0 < entries.size();) {
    std::size_t g1 = g0 + 1;
    while (g1 < entries.size() && entries[g1].cell == entries[g0].cell) ++g1;
    const std::uint64_t cell = entries[g0].cell;
    for (std::size_t a = g0; a < g1; ++a) {
      const std::size_t i = entries[a].tri;
      for (std::size_t b = a + 1; b < g1; ++b) {
        const std::size_t j = entries[b].tri;
        if (!boxes_overlap(box[i], box[j])) continue;
        const std::uint64_t owner =
            (static_cast<std::uint64_t>(cell_of(std::max(box[i].lo.x, box[j].lo.x), 0)) * dims[1] +
             cell_of(std::max(box[i].lo.y, box[j].lo.y), 1)) *
                dims[2] +
            cell_of(std::max(box[i].lo.z, box[j].lo.z), 2);
        if (owner == cell) test(i, j);
      }
    }
    g0 = g1;
  }
  for (const std::size_t i : big) {
    for (std::size_t j = 0; j < nt; ++j) {
      if (j == i || (is_big[j] && j < i)) continue;
      if (boxes_overlap(box[i], box[j])) test(i, j);
    }
  }

  result.resize(best.size());
  for (std::size_t k = result.size(); k-- > 0;) {
    result[k] = best.top();
    best.pop();
  }
  return result;
}

}  // namespace skinmesh::mesh
