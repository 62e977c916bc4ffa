// SPDX-License-Identifier: MIT
// Test and benchmark access to the single stages of the staged predicates. Not for production
// code: the public predicates in predicates.hpp always run the stages in order.
#pragma once

#include <optional>
#include <span>

#include "skinmesh/kernel/predicate_stats.hpp"
#include "skinmesh/kernel/predicates.hpp"
#include "skinmesh/kernel/types.hpp"

namespace skinmesh::kernel::detail {

// The number of points a predicate takes (orient2d: 3 plus the dropped axis).
int arity(PredicateId p);

// The sign that one stage alone gives for the predicate on `points` (in the argument order of
// the public function; weights are ignored by unweighted predicates), or nullopt when that
// stage cannot decide: the filter when its error bound does not separate the value from zero
// or the scale is outside its safe range, the expansion stage when the input's exponents could
// make an expansion underflow or overflow. Stage::kExact always answers; Stage::kPerturbed is
// not a stage of its own here (nullopt). `dropped` is used by kOrient2d only. The internal
// helpers take their points in their own order: kLambda4 (q, j, k, l) is the sign of
// ((k - q) x (l - q)) . ((k - j) x (l - j)), kDot3 (p, q, r) the sign of (q - p) . (r - p).
std::optional<Sign> evaluate_stage(PredicateId p, Stage s, std::span<const WeightedPoint> points,
                                   Axis dropped = Axis::kZ);

// The unfiltered double evaluation of the same polynomial (the benchmarks' baseline); its sign
// can be wrong near degeneracies.
Sign orient3d_plain(const Point3& a, const Point3& b, const Point3& c, const Point3& d);
Sign insphere_plain(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                    const Point3& e);
Sign power_test_plain(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                      const WeightedPoint& d, const WeightedPoint& e);

}  // namespace skinmesh::kernel::detail
