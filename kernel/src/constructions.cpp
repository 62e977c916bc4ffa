// SPDX-License-Identifier: MIT
// Circumcentres and smallest orthospheres in double; formulas in constructions.hpp.
#include "skinmesh/kernel/constructions.hpp"

namespace skinmesh::kernel {
namespace {

// beta_j = |z_j - z_a|^2 - w_j + w_a: twice the component of the orthocentre along z_j - z_a.
double beta(const WeightedPoint& a, const WeightedPoint& j) {
  return squared_distance(j.p, a.p) - j.w + a.w;
}

Orthosphere from_offset(const WeightedPoint& a, Vec3 offset) {
  return {a.p + offset, squared_norm(offset) - a.w};
}

}  // namespace

Orthosphere orthosphere(const WeightedPoint& a) { return {a.p, -a.w}; }

Orthosphere orthosphere(const WeightedPoint& a, const WeightedPoint& b) {
  const Vec3 bb = b.p - a.p;
  return from_offset(a, (beta(a, b) / (2 * squared_norm(bb))) * bb);
}

Orthosphere orthosphere(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c) {
  const Vec3 bb = b.p - a.p, cc = c.p - a.p;
  const Vec3 n = cross(bb, cc);
  const Vec3 v = beta(a, b) * cross(cc, n) + beta(a, c) * cross(n, bb);
  return from_offset(a, v / (2 * squared_norm(n)));
}

Orthosphere orthosphere(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                        const WeightedPoint& d) {
  const Vec3 bb = b.p - a.p, cc = c.p - a.p, dd = d.p - a.p;
  const Vec3 cd = cross(cc, dd), db = cross(dd, bb), bc = cross(bb, cc);
  const Vec3 v = beta(a, b) * cd + beta(a, c) * db + beta(a, d) * bc;
  return from_offset(a, v / (2 * dot(bb, cd)));
}

Point3 circumcentre(const Point3& a, const Point3& b) {
  return orthosphere(WeightedPoint{a, 0}, WeightedPoint{b, 0}).centre;
}
Point3 circumcentre(const Point3& a, const Point3& b, const Point3& c) {
  return orthosphere(WeightedPoint{a, 0}, WeightedPoint{b, 0}, WeightedPoint{c, 0}).centre;
}
Point3 circumcentre(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  return orthosphere(WeightedPoint{a, 0}, WeightedPoint{b, 0}, WeightedPoint{c, 0},
                     WeightedPoint{d, 0})
      .centre;
}

}  // namespace skinmesh::kernel
