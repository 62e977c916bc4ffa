// SPDX-License-Identifier: MIT
// The benchmarks' random input (skin-delaunay --random N --seed 42): centres uniform
// in the unit cube; weighted: radii uniform in [0, 0.5 n^(-1/3)] (about half the mean
// spacing), so that some spheres are redundant, as in molecules.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "skinmesh/kernel/types.hpp"

namespace skinmesh::bench {

inline std::vector<WeightedPoint> random_spheres(std::size_t n, bool weighted = true) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(0, 1);
  const double rmax = weighted ? 0.5 / std::cbrt(static_cast<double>(n)) : 0.0;
  std::uniform_real_distribution<double> radius(0, rmax);
  std::vector<WeightedPoint> s(n);
  for (auto& b : s) {
    b.p = {unit(rng), unit(rng), unit(rng)};
    const double r = radius(rng);
    b.w = r * r;
  }
  return s;
}

}  // namespace skinmesh::bench
