// SPDX-License-Identifier: MIT
// Exact (GMP rational) circumcentres and smallest orthospheres, and their correctly rounded
// conversion to double (MPFR, round to nearest). Same formulas as constructions.hpp, evaluated
// over the rationals: every double input converts exactly, so the results are exact.
#pragma once

#include <gmpxx.h>

#include <optional>

#include "skinmesh/kernel/constructions.hpp"
#include "skinmesh/kernel/types.hpp"

namespace skinmesh::kernel {

struct ExactPoint3 {
  mpq_class x, y, z;
};

struct ExactOrthosphere {
  ExactPoint3 centre;
  mpq_class weight;
};

// nullopt when the centres are not affinely independent (no unique smallest orthosphere).
std::optional<ExactOrthosphere> orthosphere_exact(const WeightedPoint& a, const WeightedPoint& b);
std::optional<ExactOrthosphere> orthosphere_exact(const WeightedPoint& a, const WeightedPoint& b,
                                                  const WeightedPoint& c);
std::optional<ExactOrthosphere> orthosphere_exact(const WeightedPoint& a, const WeightedPoint& b,
                                                  const WeightedPoint& c, const WeightedPoint& d);

// The double nearest to an exact rational (ties to even), via MPFR.
double round_to_double(const mpq_class& q);
Point3 round_to_double(const ExactPoint3& p);
Orthosphere round_to_double(const ExactOrthosphere& s);

}  // namespace skinmesh::kernel
