// SPDX-License-Identifier: MIT
#include "skinmesh/kernel/predicate_stats.hpp"

#include "detail/staged.hpp"

namespace skinmesh::kernel {

std::uint64_t PredicateCounters::total(PredicateId p) const {
  std::uint64_t sum = 0;
  for (const std::uint64_t c : calls[static_cast<std::size_t>(p)]) sum += c;
  return sum;
}

const PredicateCounters& predicate_counters() { return detail::t_counters; }

void reset_predicate_counters() { detail::t_counters = PredicateCounters{}; }

std::string_view name(PredicateId p) {
  switch (p) {
    case PredicateId::kOrient2d:
      return "orient2d";
    case PredicateId::kOrient3d:
      return "orient3d";
    case PredicateId::kInsphere:
      return "insphere";
    case PredicateId::kPowerTest5:
      return "power_test5";
    case PredicateId::kPowerTest4:
      return "power_test4";
    case PredicateId::kPowerTest3:
      return "power_test3";
    case PredicateId::kPowerTest2:
      return "power_test2";
    case PredicateId::kOrthoWeight2:
      return "orthosphere_weight2";
    case PredicateId::kOrthoWeight3:
      return "orthosphere_weight3";
    case PredicateId::kOrthoWeight4:
      return "orthosphere_weight4";
    case PredicateId::kLambda4:
      return "lambda4";
    case PredicateId::kDot3:
      return "dot3";
    case PredicateId::kCount:
      break;
  }
  return "?";
}

std::string_view name(Stage s) {
  switch (s) {
    case Stage::kFilter:
      return "filter";
    case Stage::kExpansion:
      return "expansion";
    case Stage::kExact:
      return "exact";
    case Stage::kPerturbed:
      return "perturbed";
    case Stage::kCount:
      break;
  }
  return "?";
}

}  // namespace skinmesh::kernel
