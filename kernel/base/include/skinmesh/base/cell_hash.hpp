// SPDX-License-Identifier: MIT
// The key of a cell (i, j, k) of a uniform grid in a hash map (the classic product of the
// indices with three large primes, xor-ed): for the hash grids of the Morse-Smale tracer, the
// contraction's sphere pairs and the sweep's front. Distinct cells may share a key; callers
// test the distance of what they find.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace skinmesh::base {

inline std::uint64_t cell_hash(long long i, long long j, long long k) {
  return (static_cast<std::uint64_t>(i) * 73856093u) ^ (static_cast<std::uint64_t>(j) * 19349663u) ^
         (static_cast<std::uint64_t>(k) * 83492791u);
}

inline std::uint64_t cell_hash(const std::array<long long, 3>& c) {
  return cell_hash(c[0], c[1], c[2]);
}

// The cell of a point (anything with x, y, z) in the grid of cells of side `size`.
template <class P>
std::array<long long, 3> grid_cell(const P& p, double size) {
  return {static_cast<long long>(std::floor(p.x / size)),
          static_cast<long long>(std::floor(p.y / size)),
          static_cast<long long>(std::floor(p.z / size))};
}

}  // namespace skinmesh::base
