// SPDX-License-Identifier: MIT
// Critical points of a height function h(x) = <d, x> on the skin surface (thesis §3.2).
//
// On the patch of mixed cell X the skin is the quadric y^T A y = w_X, y = x - z_X, with
// A = P_delta/(1-s) - P_nu/s (skin.hpp). A point is critical when the normal 2Ay is parallel
// to d: y = t A^{-1} d, and the quadric gives t^2 <d, A^{-1} d> = w_X, so each patch has two
// candidates or none, y = +-t A^{-1} d with A^{-1} d = (1-s) d_delta - s d_nu. Near such a
// point the surface over its tangent plane is h = h_c - v^T A v / (2t) + O(|v|^3), so the
// candidate is a minimum, a maximum or a saddle by the signs of -A/t restricted to d's
// orthogonal plane: the thesis's rule (spheres give a minimum and a maximum, one-sheeted
// hyperboloids saddles, two-sheeted ones a minimum or a maximum) for any shrink factor.
//
// A candidate counts when it lies in its mixed cell. One within a small tolerance of the
// cell's boundary, or with a singular Hessian, is degenerate: the thesis discards such
// points in pairs; we report them, and count_critical_points() then re-counts for a slightly
// tilted direction, for which every critical point is interior to one cell, so that the
// alternating sum is the Euler characteristic of the skin.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "skinmesh/skin/skin.hpp"

namespace skinmesh::morse {

enum class CriticalKind : unsigned char { kMin, kSaddle, kMax };

const char* to_string(CriticalKind k);

struct CriticalPoint {
  Point3 point;
  CriticalKind kind = CriticalKind::kMin;
  skin::MixedCell cell;
  double margin = 0;        // signed distance inside the cell (negative: outside, discarded)
  bool degenerate = false;  // on (within tolerance of) a cell face, or a singular Hessian
};

// Every candidate of every patch that lies in its cell or within tolerance of it (the
// non-degenerate ones are the critical points of h on the skin).
std::vector<CriticalPoint> critical_points(const skin::Skin& skin, Vec3 direction);

struct CriticalCounts {
  std::size_t min = 0, saddle = 0, max = 0;
  std::size_t degenerate = 0;  // degenerate candidates for the requested direction
  Vec3 direction;              // the direction counted (tilted when degenerate ones occurred)
  bool perturbed = false;
  long long euler() const {
    return static_cast<long long>(min) - static_cast<long long>(saddle) +
           static_cast<long long>(max);
  }
};

// Counts of the non-degenerate critical points; when the requested direction has degenerate
// ones, the counts are those of a direction tilted by about 1e-6 rad (documented above).
CriticalCounts count_critical_points(const skin::Skin& skin, Vec3 direction = {0, 1, 0});
// The same, with the candidates of the direction counted (critical_points of counts.direction,
// without scanning the skin again for it).
CriticalCounts count_critical_points(const skin::Skin& skin, Vec3 direction,
                                     std::vector<CriticalPoint>& points);

// The skin's bounding box, exact to rounding: its extreme points in +-x, +-y, +-z are critical
// points of the coordinate functions.
struct Box {
  Point3 lo, hi;
  bool empty = true;
};
Box skin_bounding_box(const skin::Skin& skin);

// Both at once, in one pass over the cells.
struct SkinSummary {
  CriticalCounts counts;
  Box box;
};
SkinSummary summarize(const skin::Skin& skin, Vec3 direction = {0, 1, 0});

}  // namespace skinmesh::morse
