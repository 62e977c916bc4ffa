// SPDX-License-Identifier: MIT
#include "support/kernel_dispatch.hpp"

#include <stdexcept>

#include "support/gmp_oracle.hpp"

namespace skinmesh::test {
namespace {

// The one switch behind kernel_default and kernel_explicit. kCount is empty for the default
// entry point: `f<>(...)` takes the default template argument, as a call without template
// arguments does, so kernel_default still checks what production code gets.
template <bool... kCount>
Sign dispatch(Pred p, const Input& in) {
  static_assert(sizeof...(kCount) <= 1);
  const auto& x = in.x;
  switch (p) {
    case Pred::kOrient2d:
      return kernel::orient2d<kCount...>(x[0].p, x[1].p, x[2].p, in.axis);
    case Pred::kOrient3d:
      return kernel::orient3d<kCount...>(x[0].p, x[1].p, x[2].p, x[3].p);
    case Pred::kInsphere:
      return kernel::insphere<kCount...>(x[0].p, x[1].p, x[2].p, x[3].p, x[4].p);
    case Pred::kPowerTest5:
      return kernel::power_test<kCount...>(x[0], x[1], x[2], x[3], x[4]);
    case Pred::kPowerTest4:
      return kernel::power_test<kCount...>(x[0], x[1], x[2], x[3]);
    case Pred::kPowerTest3:
      return kernel::power_test<kCount...>(x[0], x[1], x[2]);
    case Pred::kPowerTest2:
      return kernel::power_test<kCount...>(x[0], x[1]);
    case Pred::kOrthoWeight2:
      return kernel::orthosphere_weight_sign<kCount...>(x[0], x[1]);
    case Pred::kOrthoWeight3:
      return kernel::orthosphere_weight_sign<kCount...>(x[0], x[1], x[2]);
    case Pred::kOrthoWeight4:
      return kernel::orthosphere_weight_sign<kCount...>(x[0], x[1], x[2], x[3]);
    case Pred::kOrthoPower2:
      return kernel::orthosphere_power_sign<kCount...>(x[0], x[1], x[2]);
    case Pred::kOrthoPower3:
      return kernel::orthosphere_power_sign<kCount...>(x[0], x[1], x[2], x[3]);
  }
  return Sign::kZero;
}

}  // namespace

const PredInfo& pred_info(kernel::PredicateId id) {
  const auto i = static_cast<std::size_t>(id);
  if (i >= kStagedPreds.size()) throw std::invalid_argument("no public predicate of its own");
  return kStagedPreds[i];
}

Sign kernel_default(Pred p, const Input& in) { return dispatch<>(p, in); }

template <bool kCount>
Sign kernel_explicit(Pred p, const Input& in) {
  return dispatch<kCount>(p, in);
}
template Sign kernel_explicit<true>(Pred p, const Input& in);
template Sign kernel_explicit<false>(Pred p, const Input& in);

std::span<const WeightedPoint> points(const Input& in, const PredInfo& info) {
  return {in.x.data(), info.arity};
}

std::optional<Sign> oracle_sign(const PredInfo& info, const Input& in) {
  const auto& x = in.x;
  switch (info.pred) {
    // These two share their id (input shape) with a power test, so the oracle's dispatch by id
    // would evaluate that power test instead.
    case Pred::kOrthoPower2:
      return oracle::orthosphere_power_sign(x[0], x[1], x[2]);
    case Pred::kOrthoPower3:
      return oracle::orthosphere_power_sign(x[0], x[1], x[2], x[3]);
    default:
      break;
  }
  return oracle::predicate_sign(info.id, points(in, info), in.axis);
}

std::pair<Input, Sign> draw(const PredInfo& info, Family f, Rng& rng) {
  for (;;) {
    Input in = make_input(info.id, f, rng);
    if (const std::optional<Sign> s = oracle_sign(info, in)) return {in, *s};
  }
}

void PrintTo(const PredInfo& p, std::ostream* os) { *os << p.name; }

std::string param_name(const ::testing::TestParamInfo<PredInfo>& p) { return p.param.name; }

}  // namespace skinmesh::test
