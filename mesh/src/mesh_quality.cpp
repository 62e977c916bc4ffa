// SPDX-License-Identifier: MIT
// Angles, topology, exact self-intersections and volume of surface meshes (mesh_quality.hpp).
#include "skinmesh/mesh/mesh_quality.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

#include "skinmesh/base/union_find.hpp"
#include "skinmesh/kernel/predicates.hpp"
#include "skinmesh/mesh/half_edges.hpp"

namespace skinmesh::mesh {
namespace {

using kernel::Axis;

// ---- preconditions ---------------------------------------------------------------------------

// The analyses need valid triangles; SurfaceMesh::validate() says what is wrong otherwise.
void check_triangles(const SurfaceMesh& mesh) { mesh.validate(); }

void check_geometry(const SurfaceMesh& mesh) {
  check_triangles(mesh);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const Point3& p = mesh.positions[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      throw std::invalid_argument("surface mesh: vertex " + std::to_string(v) +
                                  " has a non-finite coordinate");
    }
  }
}

// Union-find with path halving and union by size.
// Components of triangles across shared edges: the union-find of delaunay/ (32-bit ids).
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

// =============================================================================================
// Angles
// =============================================================================================

namespace {

double corner_angle_deg(Vec3 u, Vec3 v) {
  return std::atan2(norm(cross(u, v)), dot(u, v)) * (180.0 / std::numbers::pi);
}

}  // namespace

std::array<double, 3> triangle_angles_deg(const Point3& a, const Point3& b, const Point3& c) {
  return {corner_angle_deg(b - a, c - a), corner_angle_deg(c - b, a - b),
          corner_angle_deg(a - c, b - c)};
}

double triangle_min_angle_deg(const Point3& a, const Point3& b, const Point3& c) {
  const auto angles = triangle_angles_deg(a, b, c);
  return std::min({angles[0], angles[1], angles[2]});
}

double min_angle_deg(const SurfaceMesh& mesh) {
  check_triangles(mesh);
  if (mesh.triangles.empty()) return std::numeric_limits<double>::quiet_NaN();
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : mesh.triangles) {
    const double m =
        triangle_min_angle_deg(mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]);
    if (!(m >= best)) best = m;  // a NaN angle (non-finite input) wins, so it is not hidden
  }
  return best;
}

std::size_t AngleHistogram::bin_of(double min_angle_deg) {
  if (!(min_angle_deg >= kEdgesDeg[1])) return 0;  // also NaN
  if (min_angle_deg < kEdgesDeg[2]) return 1;
  if (min_angle_deg < kEdgesDeg[3]) return 2;
  return 3;
}

AngleHistogram angle_histogram(const SurfaceMesh& mesh) {
  check_triangles(mesh);
  AngleHistogram h;
  for (const auto& t : mesh.triangles) {
    ++h.bins[AngleHistogram::bin_of(
        triangle_min_angle_deg(mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]))];
  }
  return h;
}

// =============================================================================================
// Topology
// =============================================================================================

MeshTopology analyse_topology(const SurfaceMesh& mesh) {
  check_triangles(mesh);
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
  for (const std::size_t g : group_start) --out.component_euler[out.triangle_component[he[g].triangle]];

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
    // kSmall triangles (most of a mesh; the sort and binary searches below were 1% of a mesher
    // run), by sorting otherwise.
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

// =============================================================================================
// Exact intersection of closed triangles
// =============================================================================================
//
// Everything below is decided by the signs of orient3d and orient2d, which the kernel evaluates
// exactly for every finite double input, and by comparisons of coordinates. No tolerance, no
// constructed point.
//
// Point sets. A triangle with non-collinear corners is "proper"; one with collinear corners is
// the segment between its two extreme corners (lexicographic order is monotone along a line),
// and a point if they coincide. A segment [p, q] may have p == q.
//
// Facts used:
//   * Two proper triangles meet iff an edge of one meets the other. (Not coplanar: their
//     intersection is a segment of the line common to the two planes, and each end of it is an
//     end of one triangle's chord of that line, so on an edge of that triangle. Coplanar: two
//     convex polygons meet iff their boundaries cross or one holds a corner of the other.)
//   * A segment pq not in the plane of a proper triangle abc meets it iff p and q are not
//     strictly on one side of the plane and the line pq passes through abc: the three signs
//     orient3d(p,q,a,b), orient3d(p,q,b,c), orient3d(p,q,c,a) are not of mixed sign.
//   * Coplanar pieces are projected along an axis the plane is not parallel to (an axis whose
//     orient2d of a proper triangle is not zero): an affine bijection of the plane, so every
//     orientation sign is preserved, and the 2D tests are exact too.

namespace {

int o3(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  return to_int(kernel::orient3d(a, b, c, d));
}
int o2(const Point3& a, const Point3& b, const Point3& c, Axis ax) {
  return to_int(kernel::orient2d(a, b, c, ax));
}

bool lex_less(const Point3& a, const Point3& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}
const Point3& lex_min(const Point3& a, const Point3& b) { return lex_less(b, a) ? b : a; }
const Point3& lex_max(const Point3& a, const Point3& b) { return lex_less(a, b) ? b : a; }

constexpr std::array<Axis, 3> kAxes = {Axis::kX, Axis::kY, Axis::kZ};

// An axis along which the projection of the plane of a, b, c is a bijection, if the three are
// not collinear.
bool proper_axis(const Point3& a, const Point3& b, const Point3& c, Axis& axis) {
  for (const Axis ax : kAxes) {
    if (o2(a, b, c, ax) != 0) {
      axis = ax;
      return true;
    }
  }
  return false;
}

bool collinear(const Point3& a, const Point3& b, const Point3& c) {
  Axis unused = Axis::kZ;
  return !proper_axis(a, b, c, unused);
}

// A closed triangle as a point set: proper (p[0..2], axis), or the segment [p[0], p[1]].
struct Shape {
  bool proper = false;
  Axis axis = Axis::kZ;
  std::array<Point3, 3> p{};
};

Shape make_shape(const Point3& a, const Point3& b, const Point3& c) {
  Shape s;
  if (proper_axis(a, b, c, s.axis)) {
    s.proper = true;
    s.p = {a, b, c};
  } else {
    s.p = {lex_min(lex_min(a, b), c), lex_max(lex_max(a, b), c), Point3{}};
  }
  return s;
}

Shape make_segment(const Point3& p, const Point3& q) { return {false, Axis::kZ, {p, q, Point3{}}}; }

// [p, q] and [r, s], all four on one line.
bool collinear_overlap(const Point3& p, const Point3& q, const Point3& r, const Point3& s) {
  const Point3& lo1 = lex_min(p, q);
  const Point3& hi1 = lex_max(p, q);
  const Point3& lo2 = lex_min(r, s);
  const Point3& hi2 = lex_max(r, s);
  return !lex_less(hi1, lo2) && !lex_less(hi2, lo1);
}

// Closed segments of one plane, projected along `ax` (faithful for that plane).
bool segments_meet_2d(const Point3& p, const Point3& q, const Point3& r, const Point3& s, Axis ax) {
  const int a = o2(p, q, r, ax), b = o2(p, q, s, ax);
  const int c = o2(r, s, p, ax), d = o2(r, s, q, ax);
  if (a == 0 && b == 0 && c == 0 && d == 0) return collinear_overlap(p, q, r, s);
  // When only one pair vanishes, that segment is a point off the other's line, and the other
  // pair has equal non-zero signs: the products below reject it.
  return a * b <= 0 && c * d <= 0;
}

// p in the closed proper triangle t (coplanar with it).
bool point_in_triangle_2d(const Point3& p, const Shape& t) {
  const int a = o2(t.p[0], t.p[1], p, t.axis);
  const int b = o2(t.p[1], t.p[2], p, t.axis);
  const int c = o2(t.p[2], t.p[0], p, t.axis);
  const bool neg = a < 0 || b < 0 || c < 0;
  const bool pos = a > 0 || b > 0 || c > 0;
  return !(neg && pos);
}

// Closed segment [p, q] and closed proper triangle t, all in one plane.
bool segment_meets_triangle_2d(const Point3& p, const Point3& q, const Shape& t) {
  if (point_in_triangle_2d(p, t) || point_in_triangle_2d(q, t)) return true;
  for (std::size_t k = 0; k < 3; ++k) {
    if (segments_meet_2d(p, q, t.p[k], t.p[(k + 1) % 3], t.axis)) return true;
  }
  return false;
}

// Closed segment [p, q] (p == q allowed) and closed proper triangle t, in space.
bool segment_meets_triangle(const Point3& p, const Point3& q, const Shape& t) {
  const int sp = o3(t.p[0], t.p[1], t.p[2], p);
  const int sq = o3(t.p[0], t.p[1], t.p[2], q);
  if (sp * sq > 0) return false;
  if (sp == 0 && sq == 0) return segment_meets_triangle_2d(p, q, t);
  // The segment crosses (or ends on) the plane at a single point; it is in t iff the line pq
  // passes through t.
  const int a = o3(p, q, t.p[0], t.p[1]);
  const int b = o3(p, q, t.p[1], t.p[2]);
  const int c = o3(p, q, t.p[2], t.p[0]);
  const bool neg = a < 0 || b < 0 || c < 0;
  const bool pos = a > 0 || b > 0 || c > 0;
  return !(neg && pos);
}

// Closed segments [p, q] and [r, s] (either may be a point), in space.
bool segments_meet(const Point3& p, const Point3& q, const Point3& r, const Point3& s) {
  if (o3(p, q, r, s) != 0) return false;
  // Coplanar: project along an axis that is faithful for their plane, found from a triple that
  // is not collinear; if every triple is collinear, so are all four points.
  for (const Axis ax : kAxes) {
    if (o2(p, q, r, ax) != 0 || o2(p, q, s, ax) != 0 || o2(p, r, s, ax) != 0 ||
        o2(q, r, s, ax) != 0) {
      return segments_meet_2d(p, q, r, s, ax);
    }
  }
  return collinear_overlap(p, q, r, s);
}

bool proper_triangles_meet(const Shape& t1, const Shape& t2) {
  // Quick rejection: one triangle strictly on one side of the other's plane.
  int d[3], e[3];
  for (std::size_t k = 0; k < 3; ++k) {
    d[k] = o3(t1.p[0], t1.p[1], t1.p[2], t2.p[k]);
    e[k] = o3(t2.p[0], t2.p[1], t2.p[2], t1.p[k]);
  }
  if ((d[0] > 0 && d[1] > 0 && d[2] > 0) || (d[0] < 0 && d[1] < 0 && d[2] < 0)) return false;
  if ((e[0] > 0 && e[1] > 0 && e[2] > 0) || (e[0] < 0 && e[1] < 0 && e[2] < 0)) return false;
  if (d[0] == 0 && d[1] == 0 && d[2] == 0) {
    if (point_in_triangle_2d(t2.p[0], t1) || point_in_triangle_2d(t1.p[0], t2)) return true;
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        if (segments_meet_2d(t1.p[i], t1.p[(i + 1) % 3], t2.p[j], t2.p[(j + 1) % 3], t1.axis)) {
          return true;
        }
      }
    }
    return false;
  }
  for (std::size_t k = 0; k < 3; ++k) {
    if (segment_meets_triangle(t1.p[k], t1.p[(k + 1) % 3], t2)) return true;
    if (segment_meets_triangle(t2.p[k], t2.p[(k + 1) % 3], t1)) return true;
  }
  return false;
}

bool shapes_meet(const Shape& a, const Shape& b) {
  if (a.proper && b.proper) return proper_triangles_meet(a, b);
  if (a.proper) return segment_meets_triangle(b.p[0], b.p[1], a);
  if (b.proper) return segment_meets_triangle(a.p[0], a.p[1], b);
  return segments_meet(a.p[0], a.p[1], b.p[0], b.p[1]);
}

// Triangles (v, a, b) and (v, c, d) share exactly the vertex v: do they have a common point
// other than v? Take such a point x; the ray from v through x leaves each triangle at an "exit"
// point: on the opposite edge [a, b] of a proper triangle, at a or b for a degenerate one. The
// nearer of the two exits lies in both triangles, and it is not v. Conversely an exit point
// other than v lying in the other triangle is such a common point.
bool exits_meet(const Point3& v, const Point3& a, const Point3& b, const Shape& self,
                const Shape& other) {
  if (self.proper) return shapes_meet(make_segment(a, b), other);
  for (const Point3* p : {&a, &b}) {
    if (!(*p == v) && shapes_meet(make_segment(*p, *p), other)) return true;
  }
  return false;
}

// Does the pair of mesh triangles i, j intersect improperly (see find_self_intersections)?
bool improper_pair(const SurfaceMesh& mesh, std::size_t i, std::size_t j, const Shape& si,
                   const Shape& sj) {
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
      return shapes_meet(si, sj);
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
        if (o3(u, v, a, b) != 0) return false;
        return o2(u, v, a, si.axis) * o2(u, v, b, si.axis) > 0;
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

bool triangles_intersect(const std::array<Point3, 3>& t1, const std::array<Point3, 3>& t2) {
  return shapes_meet(make_shape(t1[0], t1[1], t1[2]), make_shape(t2[0], t2[1], t2[2]));
}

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
  check_geometry(mesh);
  const std::size_t nt = mesh.triangle_count();
  std::vector<SelfIntersection> result;
  if (nt < 2 || max_report == 0) return result;

  std::vector<Box> box(nt);
  std::vector<Shape> shape(nt);
  std::vector<double> extent(nt);
  Box all{mesh.positions[mesh.triangles[0][0]], mesh.positions[mesh.triangles[0][0]]};
  for (std::size_t t = 0; t < nt; ++t) {
    const Point3& a = mesh.positions[mesh.triangles[t][0]];
    const Point3& b = mesh.positions[mesh.triangles[t][1]];
    const Point3& c = mesh.positions[mesh.triangles[t][2]];
    box[t].lo = {std::min({a.x, b.x, c.x}), std::min({a.y, b.y, c.y}), std::min({a.z, b.z, c.z})};
    box[t].hi = {std::max({a.x, b.x, c.x}), std::max({a.y, b.y, c.y}), std::max({a.z, b.z, c.z})};
    shape[t] = make_shape(a, b, c);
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

// =============================================================================================
// Volume
// =============================================================================================

double orientation_volume(const SurfaceMesh& mesh) {
  check_geometry(mesh);
  if (mesh.positions.empty()) return 0;
  Point3 lo = mesh.positions[0], hi = mesh.positions[0];
  for (const Point3& p : mesh.positions) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const Point3 o{lo.x + 0.5 * (hi.x - lo.x), lo.y + 0.5 * (hi.y - lo.y),
                 lo.z + 0.5 * (hi.z - lo.z)};
  double six_v = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.positions[t[0]] - o;
    const Vec3 b = mesh.positions[t[1]] - o;
    const Vec3 c = mesh.positions[t[2]] - o;
    six_v += dot(a, cross(b, c));
  }
  return six_v / 6;
}

}  // namespace skinmesh::mesh
