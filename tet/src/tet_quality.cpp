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

// Adds tetrahedron abcd's volume to a sum with Kahan's compensation (the certificate compares
// volumes to 1e-9).
void add_volume(double& sum, double& compensation, const Point3& a, const Point3& b,
                const Point3& c, const Point3& d) {
  const double v = dot(cross(sub(b, a), sub(c, a)), sub(d, a)) / 6.0;
  const double y = v - compensation;
  const double s = sum + y;
  compensation = (s - sum) - y;
  sum = s;
}

std::size_t bin_of(double x, const std::array<double, 5>& lower) {
  std::size_t b = 0;
  while (b + 1 < lower.size() && !(x < lower[b + 1])) ++b;
  return b;
}

}  // namespace

Point3 tet_circumcentre(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  // o - a = (|u|^2 (v x w) + |v|^2 (w x u) + |w|^2 (u x v)) / (2 u . (v x w)).
  const Vec3 u = b - a, v = c - a, w = d - a;
  const Vec3 vw = cross(v, w), wu = cross(w, u), uv = cross(u, v);
  const double det = 2 * dot(u, vw);
  const Vec3 n = squared_norm(u) * vw + squared_norm(v) * wu + squared_norm(w) * uv;
  const Point3 o = a + n / det;
  if (std::isfinite(o.x) && std::isfinite(o.y) && std::isfinite(o.z)) return o;
  if (!(det != 0)) return o;  // flat: no circumcentre
  return kernel::circumcentre(a, b, c, d);
}

double radius_edge_ratio(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const Point3 o = tet_circumcentre(a, b, c, d);
  const double r = norm(sub(o, a));
  const Point3* p[4] = {&a, &b, &c, &d};
  double shortest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) shortest = std::min(shortest, norm(sub(*p[i], *p[j])));
  const double q = r / shortest;
  return std::isfinite(q) ? q : std::numeric_limits<double>::infinity();
}

namespace {

// The cosines of the six dihedral angles, at edges ab, ac, ad, bc, bd, cd. The dihedral angle
// at edge (i, j) is 180 degrees minus the angle between the outward normals of the two faces
// holding it (those opposite the other two vertices), so its cosine is minus theirs.
std::array<double, 6> dihedral_cosines(const Point3& a, const Point3& b, const Point3& c,
                                       const Point3& d) {
  // Outward normals of the faces opposite a, b, c, d (any positive scale), for either
  // orientation of the tetrahedron.
  const Vec3 ab = b - a, ac = c - a, ad = d - a, bc = c - b, bd = d - b;
  const double volume6 = dot(cross(ab, ac), ad);
  const double s = volume6 < 0 ? -1.0 : 1.0;
  const Vec3 n[4] = {s * cross(bd, bc), s * cross(ac, ad), s * cross(ad, ab), s * cross(ab, ac)};
  double len[4];
  for (int k = 0; k < 4; ++k) len[k] = norm(n[k]);
  // Edge (i, j) lies on the faces opposite the two other vertices.
  constexpr int faces[6][2] = {{2, 3}, {1, 3}, {1, 2}, {0, 3}, {0, 2}, {0, 1}};
  std::array<double, 6> out{};
  for (int e = 0; e < 6; ++e) {
    const int k = faces[e][0], l = faces[e][1];
    const double denominator = len[k] * len[l];
    const double cosine = denominator > 0 ? -dot(n[k], n[l]) / denominator : -1.0;
    out[static_cast<std::size_t>(e)] = std::clamp(cosine, -1.0, 1.0);
  }
  return out;
}

double degrees_of(double cosine) { return std::acos(cosine) * 180.0 / std::numbers::pi; }

}  // namespace

std::array<double, 6> dihedral_angles_deg(const Point3& a, const Point3& b, const Point3& c,
                                          const Point3& d) {
  const auto cosines = dihedral_cosines(a, b, c, d);
  std::array<double, 6> out{};
  for (std::size_t e = 0; e < 6; ++e) out[e] = degrees_of(cosines[e]);
  return out;
}

double min_dihedral_deg(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const auto cosines = dihedral_cosines(a, b, c, d);
  return degrees_of(*std::max_element(cosines.begin(), cosines.end()));
}

// The least angle has the largest cosine: two arc cosines instead of six.
DihedralRange dihedral_range_deg(const Point3& a, const Point3& b, const Point3& c,
                                 const Point3& d) {
  const auto cosines = dihedral_cosines(a, b, c, d);
  const auto [lo, hi] = std::minmax_element(cosines.begin(), cosines.end());
  return {degrees_of(*hi), degrees_of(*lo)};
}

QualityTally::QualityTally(double ratio_bound, double sliver_angle_deg)
    : ratio_bound_(ratio_bound), sliver_angle_deg_(sliver_angle_deg) {
  q_.min_dihedral_deg = 180;
  q_.max_dihedral_deg = 0;
}

void QualityTally::add(double ratio, const DihedralRange& range, const Point3& a,
                       const Point3& b, const Point3& c, const Point3& d) {
  ++q_.tets;
  q_.radius_edge_max = std::max(q_.radius_edge_max, ratio);
  q_.min_dihedral_deg = std::min(q_.min_dihedral_deg, range.min_deg);
  q_.max_dihedral_deg = std::max(q_.max_dihedral_deg, range.max_deg);
  ++q_.radius_edge_histogram[bin_of(ratio, kRadiusEdgeBins)];
  ++q_.dihedral_histogram[bin_of(range.min_deg, kDihedralBins)];
  if (ratio > ratio_bound_) {
    ++q_.skinny;
  } else if (range.min_deg < sliver_angle_deg_) {
    ++q_.slivers;
  }
  add_volume(q_.volume, compensation_, a, b, c, d);
}

double measure_volume(std::span<const Point3> positions,
                      std::span<const std::array<std::uint32_t, 4>> tets) {
  double volume = 0, compensation = 0;
  for (const auto& t : tets)
    add_volume(volume, compensation, positions[t[0]], positions[t[1]], positions[t[2]],
               positions[t[3]]);
  return volume;
}

TetQuality measure_tets(std::span<const Point3> positions,
                        std::span<const std::array<std::uint32_t, 4>> tets, double ratio_bound,
                        double sliver_angle_deg) {
  QualityTally tally(ratio_bound, sliver_angle_deg);
  for (const auto& t : tets) {
    const Point3& a = positions[t[0]];
    const Point3& b = positions[t[1]];
    const Point3& c = positions[t[2]];
    const Point3& d = positions[t[3]];
    tally.add(radius_edge_ratio(a, b, c, d), dihedral_range_deg(a, b, c, d), a, b, c, d);
  }
  return tally.result();
}

}  // namespace skinmesh::tet
