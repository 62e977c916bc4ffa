// SPDX-License-Identifier: MIT
// Which stage decided each predicate call (filter, expansion, exact, perturbed).
//
// Counted only by the counting instantiations of the predicates (`orient3d<true>(...)`, or every
// call when SKINMESH_PREDICATE_COUNTERS is ON). Each counted call adds one to exactly one cell:
// its predicate and the stage that fixed its final sign. The perturbed predicates count their
// exact evaluation under their own id and, when the perturbation decided, count the call under
// Stage::kPerturbed instead; the orientation tests they call count as calls of their own.
// The counters are thread-local, so parallel runs never race; read them on the thread that
// made the calls.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace skinmesh::kernel {

enum class PredicateId : unsigned char {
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
  kLambda4,  // barycentric sign used by the perturbation of power_test(a,b,c,d)
  kDot3,     // dot-product sign used by the perturbation of power_test(a,b,c)
  kCount
};

enum class Stage : unsigned char { kFilter, kExpansion, kExact, kPerturbed, kCount };

inline constexpr int kPredicateCount = static_cast<int>(PredicateId::kCount);
inline constexpr int kStageCount = static_cast<int>(Stage::kCount);

struct PredicateCounters {
  std::array<std::array<std::uint64_t, kStageCount>, kPredicateCount> calls{};

  std::uint64_t operator()(PredicateId p, Stage s) const {
    return calls[static_cast<std::size_t>(p)][static_cast<std::size_t>(s)];
  }
  std::uint64_t total(PredicateId p) const;
};

// The counters of the calling thread since its last reset.
const PredicateCounters& predicate_counters();
void reset_predicate_counters();

std::string_view name(PredicateId p);
std::string_view name(Stage s);

}  // namespace skinmesh::kernel
