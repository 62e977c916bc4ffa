// SPDX-License-Identifier: MIT
// The kernel's public predicates as data, for the suites that run one check over all of them.
//
// One table of the predicates (name, input shape, arity) and one switch from a predicate to its
// overload in predicates.hpp (kernel_dispatch.cpp), shared by the suites, so that a predicate
// added or changed in predicates.hpp is updated in one place rather than in a copy per suite.
// The switch serves all three ways a test calls the kernel: the default entry point (no
// template argument, as production code calls it), `<true>` (always counts) and `<false>`
// (never counts). It has no `default:` branch, so -Wswitch reports a predicate missing from it.
//
// The oracle helpers below only call the public interface of gmp_oracle.hpp. The oracle itself
// does not include this header and does not use kernel/src code, so it stays independent.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <utility>

#include "skinmesh/kernel/predicate_stats.hpp"
#include "skinmesh/kernel/predicates.hpp"
#include "support/test_random.hpp"

namespace skinmesh::test {

// The public predicates under test, in the order of kPreds. The two orthosphere_power_sign
// overloads take the input shapes of the 3- and 4-point power tests.
enum class Pred {
  kOrient2d,
  kOrient3d,
  kInsphere,
  kPowerTest5,
  kPowerTest4,
  kPowerTest3,
  kPowerTest2,
  kOrthoWeight2,
  kOrthoWeight3,
  kOrthoWeight4,
  kOrthoPower2,
  kOrthoPower3,
};

struct PredInfo {
  Pred pred;
  const char* name;        // also the gtest parameter name, so it must not change
  kernel::PredicateId id;  // the input shape, and the counter the call is counted under
  std::size_t arity;
  bool weighted;
};

inline constexpr std::array<PredInfo, 12> kPreds = {{
    {Pred::kOrient2d, "orient2d", kernel::PredicateId::kOrient2d, 3, false},
    {Pred::kOrient3d, "orient3d", kernel::PredicateId::kOrient3d, 4, false},
    {Pred::kInsphere, "insphere", kernel::PredicateId::kInsphere, 5, false},
    {Pred::kPowerTest5, "power_test5", kernel::PredicateId::kPowerTest5, 5, true},
    {Pred::kPowerTest4, "power_test4", kernel::PredicateId::kPowerTest4, 4, true},
    {Pred::kPowerTest3, "power_test3", kernel::PredicateId::kPowerTest3, 3, true},
    {Pred::kPowerTest2, "power_test2", kernel::PredicateId::kPowerTest2, 2, true},
    {Pred::kOrthoWeight2, "orthosphere_weight_sign2", kernel::PredicateId::kOrthoWeight2, 2, true},
    {Pred::kOrthoWeight3, "orthosphere_weight_sign3", kernel::PredicateId::kOrthoWeight3, 3, true},
    {Pred::kOrthoWeight4, "orthosphere_weight_sign4", kernel::PredicateId::kOrthoWeight4, 4, true},
    {Pred::kOrthoPower2, "orthosphere_power_sign2", kernel::PredicateId::kPowerTest3, 3, true},
    {Pred::kOrthoPower3, "orthosphere_power_sign3", kernel::PredicateId::kPowerTest4, 4, true},
}};

// The predicates with a PredicateId and a staged evaluation of their own: the first ten entries
// of kPreds. kLambda4 and kDot3 have no public entry point, and the orthosphere_power_sign calls
// are counted under the power tests.
inline constexpr std::span<const PredInfo, 10> kStagedPreds = std::span(kPreds).first<10>();

// pred_info() below indexes the table directly, so the order of the table must match the
// order of both enums. Checked here when the header is compiled.
static_assert([] {
  for (std::size_t i = 0; i < kPreds.size(); ++i) {
    if (kPreds[i].pred != static_cast<Pred>(i)) return false;
  }
  for (std::size_t i = 0; i < kStagedPreds.size(); ++i) {
    if (kStagedPreds[i].id != static_cast<kernel::PredicateId>(i)) return false;
  }
  return true;
}());

constexpr const PredInfo& pred_info(Pred p) { return kPreds[static_cast<std::size_t>(p)]; }
// The entry of a staged predicate; throws std::invalid_argument for kLambda4 / kDot3 / kCount.
const PredInfo& pred_info(kernel::PredicateId id);

// The kernel's default entry point, called without template arguments (as production code
// does). It counts only when SKINMESH_PREDICATE_COUNTERS is ON.
Sign kernel_default(Pred p, const Input& in);
// An explicit instantiation: <true> always counts, <false> never does. Both are instantiated in
// kernel_dispatch.cpp.
template <bool kCount>
Sign kernel_explicit(Pred p, const Input& in);
extern template Sign kernel_explicit<true>(Pred p, const Input& in);
extern template Sign kernel_explicit<false>(Pred p, const Input& in);

// The first `arity` points of an input: the argument list of the public function.
std::span<const WeightedPoint> points(const Input& in, const PredInfo& info);

// The oracle's exact sign; nullopt when the input violates the predicate's precondition
// (orthosphere_weight_sign on affinely dependent centres).
std::optional<Sign> oracle_sign(const PredInfo& info, const Input& in);

// An input of family f on which the oracle is defined (the precondition of
// orthosphere_weight_sign holds), with the oracle's sign.
std::pair<Input, Sign> draw(const PredInfo& info, Family f, Rng& rng);

// gtest prints parameters with this (instead of their bytes).
void PrintTo(const PredInfo& p, std::ostream* os);
// Names the instances of a parameterised suite after the predicate.
std::string param_name(const ::testing::TestParamInfo<PredInfo>& p);

}  // namespace skinmesh::test
