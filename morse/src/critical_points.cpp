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
Hessian classify(const skin::PatchQuadric& q, double s, Vec3 d, double t) {
  const auto e = skin::tangent_eigenvalues(q, s, d);
  const double l1 = -e[0] / t, l2 = -e[1] / t;
  const double size = std::max(std::abs(l1), std::abs(l2));
  if (!(size > 0) || std::min(std::abs(l1), std::abs(l2)) <= 1e-9 * size) return Hessian::kSingular;
  if (l1 > 0 && l2 > 0) return Hessian::kPositive;
  if (l1 < 0 && l2 < 0) return Hessian::kNegative;
  return Hessian::kIndefinite;
}

void scan_cell(const skin::Skin& skin, skin::MixedCell c, const skin::PatchQuadric& q, Vec3 d,
               double tol, std::vector<CriticalPoint>& out) {
  const double s = skin.shrink();
  const Vec3 dd = q.delta_part(d), dn = d - dd;
  const double D = (1 - s) * squared_norm(dd) - s * squared_norm(dn);
  const double w = q.weight;
  if (D == 0 || !(w / D > 0)) return;
  const double t0 = std::sqrt(w / D);
  const Vec3 g = (1 - s) * dd - s * dn;  // A^{-1} d
  for (const double t : {t0, -t0}) {
    const Point3 x = q.centre + t * g;
    const double margin = skin.margin(c, x, -tol);
    if (margin < -tol) continue;
    CriticalPoint cp;
    cp.point = x;
    cp.cell = c;
    cp.margin = margin;
    const Hessian h = classify(q, s, d, t);
    cp.degenerate = margin <= tol || h == Hessian::kSingular;
    cp.kind = h == Hessian::kPositive   ? CriticalKind::kMin
              : h == Hessian::kNegative ? CriticalKind::kMax
                                        : CriticalKind::kSaddle;
    out.push_back(cp);
  }
}

// One pass over the cells for several directions (the quadric of a cell is formed once).
std::vector<std::vector<CriticalPoint>> scan(const skin::Skin& skin, std::span<const Vec3> dirs) {
  std::vector<std::vector<CriticalPoint>> out(dirs.size());
  std::vector<Vec3> unit;
  for (const Vec3 d : dirs) unit.push_back(norm(d) > 0 ? d / norm(d) : Vec3{});
  const double tol = 1e-10 * skin.scale();
  const auto counts = skin.mixed_cells();
  for (std::uint8_t dim = 0; dim < 4; ++dim) {
    for (std::uint32_t i = 0; i < counts[dim]; ++i) {
      const skin::MixedCell c{dim, i};
      const skin::PatchQuadric q = skin.quadric(c);
      for (std::size_t k = 0; k < unit.size(); ++k) {
        if (norm(unit[k]) > 0) scan_cell(skin, c, q, unit[k], tol, out[k]);
      }
    }
  }
  return out;
}

Box box_of(std::span<const std::vector<CriticalPoint>> axes) {
  Box box;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
  for (int a = 0; a < 3; ++a) {
    for (const CriticalPoint& p : axes[static_cast<std::size_t>(a)]) {
      lo[a] = std::min(lo[a], p.point[a]);
      hi[a] = std::max(hi[a], p.point[a]);
      box.empty = false;
    }
  }
  box.lo = {lo[0], lo[1], lo[2]};
  box.hi = {hi[0], hi[1], hi[2]};
  return box;
}

// Counts for `requested` from its points; re-counted for tilted directions while degenerate.
CriticalCounts counts_of(const skin::Skin& skin, Vec3 requested, std::vector<CriticalPoint> pts,
                         std::vector<CriticalPoint>* kept = nullptr) {
  CriticalCounts counts;
  counts.direction = requested / norm(requested);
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
  if (kept) *kept = std::move(pts);
  return counts;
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
  if (!(norm(direction) > 0)) return {};
  const Vec3 dirs[1] = {direction};
  return std::move(scan(skin, dirs)[0]);
}

CriticalCounts count_critical_points(const skin::Skin& skin, Vec3 direction) {
  return counts_of(skin, direction, critical_points(skin, direction));
}

CriticalCounts count_critical_points(const skin::Skin& skin, Vec3 direction,
                                     std::vector<CriticalPoint>& points) {
  return counts_of(skin, direction, critical_points(skin, direction), &points);
}

Box skin_bounding_box(const skin::Skin& skin) {
  const Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  return box_of(scan(skin, axes));
}

SkinSummary summarize(const skin::Skin& skin, Vec3 direction) {
  const Vec3 dirs[4] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, direction};
  auto pts = scan(skin, dirs);
  SkinSummary out;
  out.box = box_of(std::span(pts).first(3));
  out.counts = counts_of(skin, direction, std::move(pts[3]));
  return out;
}

}  // namespace skinmesh::morse
