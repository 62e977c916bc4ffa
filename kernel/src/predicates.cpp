// SPDX-License-Identifier: MIT
// The public predicates: argument order -> spec order, the staged evaluation, and the symbolic
// perturbation of Devillers and Teillaud (2011) for the power tests (see predicates.hpp).
#include "skinmesh/kernel/predicates.hpp"

#include <algorithm>
#include <cassert>

#include "detail/staged.hpp"

namespace skinmesh::kernel {
namespace {

using detail::RawInput;
using detail::Staged;

// Raw input in a spec's point order, from points or from spheres.
template <class... P>
RawInput<sizeof...(P)> points(const P&... p) {
  return {{&p...}, {}};
}
template <class... W>
RawInput<sizeof...(W)> spheres(const W&... b) {
  return {{&b.p...}, {b.w...}};
}

template <class Spec, bool kCount>
Sign staged(const RawInput<Spec::kPoints>& in) {
  return Staged<Spec>::template sign<kCount>(in);
}

// The exact sign for a perturbed predicate: counted under the deciding stage unless it is
// zero, in which case the caller counts the call under Stage::kPerturbed.
template <class Spec, bool kCount>
Sign staged_unless_zero(const RawInput<Spec::kPoints>& in) {
  Stage stage;
  const Sign s = Staged<Spec>::template sign<kCount>(in, &stage);
  if (s != Sign::kZero) detail::count<kCount>(Spec::kId, stage);
  return s;
}

// Positions 0..n-1 ordered by decreasing key: the order of dominance of the perturbations.
template <std::size_t n>
std::array<int, n> by_decreasing_key(const std::array<PerturbationKey, n>& keys) {
  std::array<int, n> order;
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int i, int j) {
    return keys[static_cast<std::size_t>(i)] > keys[static_cast<std::size_t>(j)];
  });
  assert(std::adjacent_find(order.begin(), order.end(),
                            [&](int i, int j) {
                              return keys[static_cast<std::size_t>(i)] ==
                                     keys[static_cast<std::size_t>(j)];
                            }) == order.end() &&
         "perturbation keys must be distinct");
  return order;
}

// The perturbed lifted orient4d (insphere and the 5-point power test). With the weight of
// point j (1-based, argument order) raised by eps_j, det[(1, p, |p|^2 - w)] changes by
// -eps_j * C_j where C_j = (-1)^(j+5) M_j is the cofactor of its lift entry and M_j the 4x4
// minor with rows (1, p) of the other four points, i.e. orient3d of those four in order. The
// predicate is -sign det, hence sign(C_j) for the dominant j whose minor is not zero.
template <bool kCount>
Sign perturbed_lifted_orient4d(const std::array<const Point3*, 5>& p,
                               const std::array<PerturbationKey, 5>& keys) {
  for (const int j : by_decreasing_key(keys)) {
    std::array<const Point3*, 4> q;
    for (int i = 0, k = 0; i < 5; ++i) {
      if (i != j) q[static_cast<std::size_t>(k++)] = p[static_cast<std::size_t>(i)];
    }
    const Sign minor = orient3d<kCount>(*q[0], *q[1], *q[2], *q[3]);
    if (minor != Sign::kZero) return (j % 2 == 0) ? minor : -minor;
  }
  return Sign::kZero;  // all five centres coplanar: a dimensional degeneracy, not a tie
}

bool same_centre(const WeightedPoint& a, const WeightedPoint& b) { return a.p == b.p; }

}  // namespace

template <bool kCount>
Sign orient2d(const Point3& a, const Point3& b, const Point3& c, Axis dropped) {
  switch (dropped) {
    case Axis::kX:
      return staged<detail::Orient2dSpec<1, 2>, kCount>(points(a, b, c));
    case Axis::kY:
      return staged<detail::Orient2dSpec<2, 0>, kCount>(points(a, b, c));
    case Axis::kZ:
      break;
  }
  return staged<detail::Orient2dSpec<0, 1>, kCount>(points(a, b, c));
}

template <bool kCount>
Sign orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  return staged<detail::Orient3dSpec, kCount>(points(a, b, c, d));
}

template <bool kCount>
Sign insphere(const Point3& a, const Point3& b, const Point3& c, const Point3& d, const Point3& e) {
  return staged<detail::InsphereSpec, kCount>(points(e, a, b, c, d));
}

template <bool kCount>
Sign power_test(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                const WeightedPoint& d, const WeightedPoint& e) {
  return staged<detail::PowerTest5Spec, kCount>(spheres(e, a, b, c, d));
}

template <bool kCount>
Sign power_test(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                const WeightedPoint& d) {
  return staged<detail::PowerTest4Spec, kCount>(spheres(a, b, c, d));
}

template <bool kCount>
Sign power_test(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c) {
  return staged<detail::PowerTest3Spec, kCount>(spheres(a, b, c));
}

template <bool kCount>
Sign power_test(const WeightedPoint& a, const WeightedPoint& b) {
  return staged<detail::PowerTest2Spec, kCount>(spheres(a, b));
}

template <bool kCount>
Sign insphere_sos(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                  const Point3& e, const std::array<PerturbationKey, 5>& keys) {
  const Sign s = staged_unless_zero<detail::InsphereSpec, kCount>(points(e, a, b, c, d));
  if (s != Sign::kZero) return s;
  const Sign p = perturbed_lifted_orient4d<kCount>({&a, &b, &c, &d, &e}, keys);
  detail::count<kCount>(PredicateId::kInsphere, Stage::kPerturbed);
  return p;
}

template <bool kCount>
Sign power_test_sos(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                    const WeightedPoint& d, const WeightedPoint& e,
                    const std::array<PerturbationKey, 5>& keys) {
  const Sign s = staged_unless_zero<detail::PowerTest5Spec, kCount>(spheres(e, a, b, c, d));
  if (s != Sign::kZero) return s;
  const Sign p = perturbed_lifted_orient4d<kCount>({&a.p, &b.p, &c.p, &d.p, &e.p}, keys);
  detail::count<kCount>(PredicateId::kPowerTest5, Stage::kPerturbed);
  return p;
}

// 4 points: (pi - w)(eps) = (pi - w) - eps_d + sum_j lambda_j eps_j over the vertices j of abc,
// lambda_j the barycentric coordinate of the projection of d (predicates.hpp); the predicate is
// minus its sign. lambda_a, lambda_b, lambda_c have the same denominator |n|^2 > 0, and their
// numerators come from Lambda4Spec with (j, k, l) a cyclic rotation of (a, b, c).
template <bool kCount>
Sign power_test_sos(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                    const WeightedPoint& d, const std::array<PerturbationKey, 4>& keys) {
  const Sign s = staged_unless_zero<detail::PowerTest4Spec, kCount>(spheres(a, b, c, d));
  if (s != Sign::kZero) return s;
  Sign p = Sign::kZero;
  const bool collinear = orient2d<kCount>(a.p, b.p, c.p, Axis::kX) == Sign::kZero &&
                         orient2d<kCount>(a.p, b.p, c.p, Axis::kY) == Sign::kZero &&
                         orient2d<kCount>(a.p, b.p, c.p, Axis::kZ) == Sign::kZero;
  if (!collinear) {
    const WeightedPoint* rot[3][3] = {{&a, &b, &c}, {&b, &c, &a}, {&c, &a, &b}};
    for (const int j : by_decreasing_key(keys)) {
      if (j == 3) {
        p = Sign::kPositive;  // d's own weight dominates: d moves inside the circle
        break;
      }
      const auto& r = rot[j];
      const Sign lambda =
          staged<detail::Lambda4Spec, kCount>(points(d.p, r[0]->p, r[1]->p, r[2]->p));
      if (lambda != Sign::kZero) {
        p = -lambda;
        break;
      }
    }
  }
  detail::count<kCount>(PredicateId::kPowerTest4, Stage::kPerturbed);
  return p;
}

// 3 points: P(eps) = P - |b'|^2 eps_c + ((a - b).(c - b)) eps_a + ((b - a).(c - a)) eps_b.
template <bool kCount>
Sign power_test_sos(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                    const std::array<PerturbationKey, 3>& keys) {
  const Sign s = staged_unless_zero<detail::PowerTest3Spec, kCount>(spheres(a, b, c));
  if (s != Sign::kZero) return s;
  Sign p = Sign::kZero;
  if (!same_centre(a, b)) {
    for (const int j : by_decreasing_key(keys)) {
      if (j == 2) {
        p = Sign::kPositive;
        break;
      }
      const Sign mu = j == 0 ? staged<detail::Dot3Spec, kCount>(points(b.p, a.p, c.p))
                             : staged<detail::Dot3Spec, kCount>(points(a.p, b.p, c.p));
      if (mu != Sign::kZero) {
        p = -mu;
        break;
      }
    }
  }
  detail::count<kCount>(PredicateId::kPowerTest3, Stage::kPerturbed);
  return p;
}

// 2 points: P(eps) = P + eps_a - eps_b.
template <bool kCount>
Sign power_test_sos(const WeightedPoint& a, const WeightedPoint& b,
                    const std::array<PerturbationKey, 2>& keys) {
  const Sign s = staged_unless_zero<detail::PowerTest2Spec, kCount>(spheres(a, b));
  if (s != Sign::kZero) return s;
  assert(keys[0] != keys[1] && "perturbation keys must be distinct");
  detail::count<kCount>(PredicateId::kPowerTest2, Stage::kPerturbed);
  return keys[1] > keys[0] ? Sign::kPositive : Sign::kNegative;
}

template <bool kCount>
Sign orthosphere_weight_sign(const WeightedPoint& a, const WeightedPoint& b) {
  return staged<detail::OrthoWeight2Spec, kCount>(spheres(a, b));
}

template <bool kCount>
Sign orthosphere_weight_sign(const WeightedPoint& a, const WeightedPoint& b,
                             const WeightedPoint& c) {
  return staged<detail::OrthoWeight3Spec, kCount>(spheres(a, b, c));
}

template <bool kCount>
Sign orthosphere_weight_sign(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                             const WeightedPoint& d) {
  return staged<detail::OrthoWeight4Spec, kCount>(spheres(a, b, c, d));
}

// Both instantiations of every predicate: the default entry points use one of them, the
// counting one is always available to tests and benchmarks.
#define SKINMESH_INSTANTIATE(kCount)                                                             \
  template Sign orient2d<kCount>(const Point3&, const Point3&, const Point3&, Axis);             \
  template Sign orient3d<kCount>(const Point3&, const Point3&, const Point3&, const Point3&);    \
  template Sign insphere<kCount>(const Point3&, const Point3&, const Point3&, const Point3&,     \
                                 const Point3&);                                                 \
  template Sign power_test<kCount>(const WeightedPoint&, const WeightedPoint&,                   \
                                   const WeightedPoint&, const WeightedPoint&,                   \
                                   const WeightedPoint&);                                        \
  template Sign power_test<kCount>(const WeightedPoint&, const WeightedPoint&,                   \
                                   const WeightedPoint&, const WeightedPoint&);                  \
  template Sign power_test<kCount>(const WeightedPoint&, const WeightedPoint&,                   \
                                   const WeightedPoint&);                                        \
  template Sign power_test<kCount>(const WeightedPoint&, const WeightedPoint&);                  \
  template Sign insphere_sos<kCount>(const Point3&, const Point3&, const Point3&, const Point3&, \
                                     const Point3&, const std::array<PerturbationKey, 5>&);      \
  template Sign power_test_sos<kCount>(                                                          \
      const WeightedPoint&, const WeightedPoint&, const WeightedPoint&, const WeightedPoint&,    \
      const WeightedPoint&, const std::array<PerturbationKey, 5>&);                              \
  template Sign power_test_sos<kCount>(const WeightedPoint&, const WeightedPoint&,               \
                                       const WeightedPoint&, const WeightedPoint&,               \
                                       const std::array<PerturbationKey, 4>&);                   \
  template Sign power_test_sos<kCount>(const WeightedPoint&, const WeightedPoint&,               \
                                       const WeightedPoint&,                                     \
                                       const std::array<PerturbationKey, 3>&);                   \
  template Sign power_test_sos<kCount>(const WeightedPoint&, const WeightedPoint&,               \
                                       const std::array<PerturbationKey, 2>&);                   \
  template Sign orthosphere_weight_sign<kCount>(const WeightedPoint&, const WeightedPoint&);     \
  template Sign orthosphere_weight_sign<kCount>(const WeightedPoint&, const WeightedPoint&,      \
                                                const WeightedPoint&);                           \
  template Sign orthosphere_weight_sign<kCount>(const WeightedPoint&, const WeightedPoint&,      \
                                                const WeightedPoint&, const WeightedPoint&);

SKINMESH_INSTANTIATE(false)
SKINMESH_INSTANTIATE(true)
#undef SKINMESH_INSTANTIATE

}  // namespace skinmesh::kernel
