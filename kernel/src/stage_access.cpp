// SPDX-License-Identifier: MIT
#include "skinmesh/kernel/detail/stage_access.hpp"

#include "detail/staged.hpp"

namespace skinmesh::kernel::detail {
namespace {

template <class Spec>
std::optional<Sign> run_stage(Stage s, std::span<const WeightedPoint> points,
                              const std::array<int, Spec::kPoints>& order) {
  RawInput<Spec::kPoints> in;
  for (int i = 0; i < Spec::kPoints; ++i) {
    const WeightedPoint& q = points[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])];
    in.p[i] = &q.p;
    in.w[i] = q.w;
  }
  switch (s) {
    case Stage::kFilter:
      return Staged<Spec>::filter(in);
    case Stage::kExpansion:
      return Staged<Spec>::expansion(in);
    case Stage::kExact:
      return Staged<Spec>::exact(in);
    default:
      return std::nullopt;
  }
}

}  // namespace

int arity(PredicateId p) {
  switch (p) {
    case PredicateId::kOrient2d:
      return 3;
    case PredicateId::kOrient3d:
      return 4;
    case PredicateId::kInsphere:
      return 5;
    case PredicateId::kPowerTest5:
      return 5;
    case PredicateId::kPowerTest4:
      return 4;
    case PredicateId::kPowerTest3:
      return 3;
    case PredicateId::kPowerTest2:
      return 2;
    case PredicateId::kOrthoWeight2:
      return 2;
    case PredicateId::kOrthoWeight3:
      return 3;
    case PredicateId::kOrthoWeight4:
      return 4;
    case PredicateId::kLambda4:
      return 4;
    case PredicateId::kDot3:
      return 3;
    case PredicateId::kCount:
      break;
  }
  return 0;
}

// Spec point orders relative to the public argument order (see predicates.cpp).
std::optional<Sign> evaluate_stage(PredicateId p, Stage s, std::span<const WeightedPoint> pts,
                                   Axis dropped) {
  if (static_cast<int>(pts.size()) != arity(p)) return std::nullopt;
  switch (p) {
    case PredicateId::kOrient2d:
      switch (dropped) {
        case Axis::kX:
          return run_stage<Orient2dSpec<1, 2>>(s, pts, {0, 1, 2});
        case Axis::kY:
          return run_stage<Orient2dSpec<2, 0>>(s, pts, {0, 1, 2});
        case Axis::kZ:
          return run_stage<Orient2dSpec<0, 1>>(s, pts, {0, 1, 2});
      }
      return std::nullopt;
    case PredicateId::kOrient3d:
      return run_stage<Orient3dSpec>(s, pts, {0, 1, 2, 3});
    case PredicateId::kInsphere:
      return run_stage<InsphereSpec>(s, pts, {4, 0, 1, 2, 3});
    case PredicateId::kPowerTest5:
      return run_stage<PowerTest5Spec>(s, pts, {4, 0, 1, 2, 3});
    case PredicateId::kPowerTest4:
      return run_stage<PowerTest4Spec>(s, pts, {0, 1, 2, 3});
    case PredicateId::kPowerTest3:
      return run_stage<PowerTest3Spec>(s, pts, {0, 1, 2});
    case PredicateId::kPowerTest2:
      return run_stage<PowerTest2Spec>(s, pts, {0, 1});
    case PredicateId::kOrthoWeight2:
      return run_stage<OrthoWeight2Spec>(s, pts, {0, 1});
    case PredicateId::kOrthoWeight3:
      return run_stage<OrthoWeight3Spec>(s, pts, {0, 1, 2});
    case PredicateId::kOrthoWeight4:
      return run_stage<OrthoWeight4Spec>(s, pts, {0, 1, 2, 3});
    // lambda4(q; j, k, l) and dot3(p; q, r) take their points in spec order.
    case PredicateId::kLambda4:
      return run_stage<Lambda4Spec>(s, pts, {0, 1, 2, 3});
    case PredicateId::kDot3:
      return run_stage<Dot3Spec>(s, pts, {0, 1, 2});
    case PredicateId::kCount:
      break;
  }
  return std::nullopt;
}

Sign orient3d_plain(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  return Staged<Orient3dSpec>::plain({{&a, &b, &c, &d}, {}});
}

Sign insphere_plain(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                    const Point3& e) {
  return Staged<InsphereSpec>::plain({{&e, &a, &b, &c, &d}, {}});
}

Sign power_test_plain(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                      const WeightedPoint& d, const WeightedPoint& e) {
  return Staged<PowerTest5Spec>::plain({{&e.p, &a.p, &b.p, &c.p, &d.p}, {e.w, a.w, b.w, c.w, d.w}});
}

}  // namespace skinmesh::kernel::detail
