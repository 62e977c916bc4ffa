// SPDX-License-Identifier: MIT
// Critical points of height functions on the skin; the derivation is in critical_points.hpp.
#include "skinmesh/morse/critical_points.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace skinmesh::morse {

namespace {

enum class Hessian { kPositive, kNegative, kIndefinite, kSingular };

// Signs of -A/t on the plane orthogonal to d (unit).
Hessian classify(const skin::Skin& skin, skin::MixedCell c, Vec3 d, double t) {
  const double s = skin.shrink();
  const Vec3 helper = std::abs(d.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  Vec3 e1 = cross(d, helper);
  e1 = e1 / norm(e1);
  const Vec3 e2 = cross(d, e1);
  auto form = [&](Vec3 u, Vec3 v) {
    const Vec3 ud = skin.delta_part(c, u);
    return -(dot(ud, v) / (1 - s) - dot(u - ud, v) / s) / t;
  };
  const double m11 = form(e1, e1), m12 = form(e1, e2), m22 = form(e2, e2);
  const double mean = (m11 + m22) / 2;
  const double disc = std::sqrt(std::max(0.0, (m11 - m22) * (m11 - m22) / 4 + m12 * m12));
  const double l1 = mean + disc, l2 = mean - disc;
  const double size = std::max(std::abs(l1), std::abs(l2));
  if (!(size > 0) || std::min(std::abs(l1), std::abs(l2)) <= 1e-9 * size) return Hessian::kSingular;
  if (l1 > 0 && l2 > 0) return Hessian::kPositive;
  if (l1 < 0 && l2 < 0) return Hessian::kNegative;
  return Hessian::kIndefinite;
}

void scan_cell(const skin::Skin& skin, skin::MixedCell c, Vec3 d, double tol,
               std::vector<CriticalPoint>& out) {
  const double s = skin.shrink();
  const Vec3 dd = skin.delta_part(c, d), dn = d - dd;
  const double D = (1 - s) * squared_norm(dd) - s * squared_norm(dn);
  const double w = skin.weight(c);
  if (D == 0 || !(w / D > 0)) return;
  const double t0 = std::sqrt(w / D);
  const Vec3 g = (1 - s) * dd - s * dn;  // A^{-1} d
  const Point3 z = skin.centre(c);
  for (const double t : {t0, -t0}) {
    const Point3 x = z + t * g;
    const double margin = skin.margin(c, x, -tol);
    if (margin < -tol) continue;
    CriticalPoint cp;
    cp.point = x;
    cp.cell = c;
    cp.margin = margin;
    const Hessian h = classify(skin, c, d, t);
    cp.degenerate = margin <= tol || h == Hessian::kSingular;
    cp.kind = h == Hessian::kPositive   ? CriticalKind::kMin
              : h == Hessian::kNegative ? CriticalKind::kMax
                                        : CriticalKind::kSaddle;
    out.push_back(cp);
  }
}

}  // namespace

const char* to_string(CriticalKind k) {
  switch (k) {
    case CriticalKind::kMin:
      return "min";
    case CriticalKind::kSaddle:
      return "saddle";
    default:
      return "max";
  }
}

std::vector<CriticalPoint> critical_points(const skin::Skin& skin, Vec3 direction) {
  std::vector<CriticalPoint> out;
  const double len = norm(direction);
  if (!(len > 0)) return out;
  const Vec3 d = direction / len;
  const double tol = 1e-10 * skin.scale();
  const auto counts = skin.mixed_cells();
  for (std::uint8_t dim = 0; dim < 4; ++dim) {
    for (std::uint32_t i = 0; i < counts[dim]; ++i) scan_cell(skin, {dim, i}, d, tol, out);
  }
  return out;
}

CriticalCounts count_critical_points(const skin::Skin& skin, Vec3 direction) {
  CriticalCounts counts;
  counts.direction = direction / norm(direction);
  std::vector<CriticalPoint> pts = critical_points(skin, direction);
  for (const CriticalPoint& p : pts) counts.degenerate += p.degenerate ? 1 : 0;
  // Tilts that are unlikely to be special for any input: irrational-looking components.
  const Vec3 tilts[] = {{0.5257311121, 0.1176470588, 0.8506508084},
                        {-0.7071067812, 0.3090169944, 0.6180339887},
                        {0.2672612419, -0.5345224838, 0.8017837257}};
  Vec3 d = counts.direction;
  for (int attempt = 0; attempt < 3; ++attempt) {
    const bool degenerate =
        std::any_of(pts.begin(), pts.end(), [](const CriticalPoint& p) { return p.degenerate; });
    if (!degenerate) break;
    d = counts.direction + 1e-6 * static_cast<double>(1 << (3 * attempt)) * tilts[attempt];
    d = d / norm(d);
    pts = critical_points(skin, d);
    counts.perturbed = true;
  }
  counts.direction = d;
  for (const CriticalPoint& p : pts) {
    if (p.degenerate) continue;
    switch (p.kind) {
      case CriticalKind::kMin:
        ++counts.min;
        break;
      case CriticalKind::kSaddle:
        ++counts.saddle;
        break;
      case CriticalKind::kMax:
        ++counts.max;
        break;
    }
  }
  return counts;
}

Box skin_bounding_box(const skin::Skin& skin) {
  Box box;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  box.lo = {kInf, kInf, kInf};
  box.hi = {-kInf, -kInf, -kInf};
  const Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
  for (int a = 0; a < 3; ++a) {
    for (const CriticalPoint& p : critical_points(skin, axes[a])) {
      lo[a] = std::min(lo[a], p.point[a]);
      hi[a] = std::max(hi[a], p.point[a]);
      box.empty = false;
    }
  }
  box.lo = {lo[0], lo[1], lo[2]};
  box.hi = {hi[0], hi[1], hi[2]};
  return box;
}

}  // namespace skinmesh::morse
