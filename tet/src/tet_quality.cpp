// SPDX-License-Identifier: MIT
#include "skinmesh/tet/tet_quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "skinmesh/kernel/constructions.hpp"

namespace skinmesh::tet {
namespace {

Vec3 sub(const Point3& a, const Point3& b) { return a - b; }

std::size_t bin_of(double x, const std::array<double, 5>& lower) {
  std::size_t b = 0;
  while (b + 1 < lower.size() && !(x < lower[b + 1])) ++b;
  return b;
}

}  // namespace

double radius_edge_ratio(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const Point3 o = kernel::circumcentre(a, b, c, d);
  const double r = norm(sub(o, a));
  const Point3* p[4] = {&a, &b, &c, &d};
  double shortest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) shortest = std::min(shortest, norm(sub(*p[i], *p[j])));
  const double q = r / shortest;
  return std::isfinite(q) ? q : std::numeric_limits<double>::infinity();
}

// The dihedral angle at edge (i, j) is the angle between the outward normals of the two
// faces holding it, subtracted from 180 degrees: the faces opposite the other two vertices.
std::array<double, 6> dihedral_angles_deg(const Point3& a, const Point3& b, const Point3& c,
                                          const Point3& d) {
  const Point3* p[4] = {&a, &b, &c, &d};
  // Face k is opposite vertex k; its normal oriented away from vertex k.
  Vec3 n[4];
  for (int k = 0; k < 4; ++k) {
    const Point3& x = *p[(k + 1) % 4];
    const Point3& y = *p[(k + 2) % 4];
    const Point3& z = *p[(k + 3) % 4];
    Vec3 m = cross(sub(y, x), sub(z, x));
    if (dot(m, sub(*p[k], x)) > 0) m = {-m.x, -m.y, -m.z};
    n[k] = m;
  }
  constexpr int edges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  std::array<double, 6> out{};
  for (int e = 0; e < 6; ++e) {
    // The faces holding edge (i, j) are those opposite the other two vertices k, l.
    int k = -1, l = -1;
    for (int v = 0; v < 4; ++v) {
      if (v == edges[e][0] || v == edges[e][1]) continue;
      (k < 0 ? k : l) = v;
    }
    const Vec3& u = n[k];
    const Vec3& w = n[l];
    const double nu = norm(u), nw = norm(w);
    double cosine = nu > 0 && nw > 0 ? dot(u, w) / (nu * nw) : 1;
    cosine = std::clamp(cosine, -1.0, 1.0);
    out[static_cast<std::size_t>(e)] = 180.0 - std::acos(cosine) * 180.0 / std::numbers::pi;
  }
  return out;
}

DihedralRange dihedral_range_deg(const Point3& a, const Point3& b, const Point3& c,
                                 const Point3& d) {
  const auto angles = dihedral_angles_deg(a, b, c, d);
  const auto [lo, hi] = std::minmax_element(angles.begin(), angles.end());
  return {*lo, *hi};
}

TetQuality measure_tets(std::span<const Point3> positions,
                        std::span<const std::array<std::uint32_t, 4>> tets, double ratio_bound,
                        double sliver_angle_deg) {
  TetQuality q;
  q.tets = tets.size();
  q.min_dihedral_deg = 180;
  q.max_dihedral_deg = 0;
  double volume = 0, compensation = 0;  // Kahan: the certificate compares to 1e-9
  for (const auto& t : tets) {
    const Point3& a = positions[t[0]];
    const Point3& b = positions[t[1]];
    const Point3& c = positions[t[2]];
    const Point3& d = positions[t[3]];
    const double ratio = radius_edge_ratio(a, b, c, d);
    const DihedralRange range = dihedral_range_deg(a, b, c, d);
    q.radius_edge_max = std::max(q.radius_edge_max, ratio);
    q.min_dihedral_deg = std::min(q.min_dihedral_deg, range.min_deg);
    q.max_dihedral_deg = std::max(q.max_dihedral_deg, range.max_deg);
    ++q.radius_edge_histogram[bin_of(ratio, kRadiusEdgeBins)];
    ++q.dihedral_histogram[bin_of(range.min_deg, kDihedralBins)];
    if (ratio > ratio_bound) {
      ++q.skinny;
    } else if (range.min_deg < sliver_angle_deg) {
      ++q.slivers;
    }
    const double v = dot(cross(sub(b, a), sub(c, a)), sub(d, a)) / 6.0;
    const double y = v - compensation;
    const double s = volume + y;
    compensation = (s - volume) - y;
    volume = s;
  }
  q.volume = volume;
  return q;
}

}  // namespace skinmesh::tet
