// SPDX-License-Identifier: MIT
#include "support/brute_force_regular.hpp"

#include <algorithm>

#include "skinmesh/kernel/predicates.hpp"

namespace skinmesh::test {

std::vector<CellQuad> brute_force_regular_cells(std::span<const WeightedPoint> s) {
  using kernel::PerturbationKey;
  const auto n = static_cast<std::uint32_t>(s.size());
  std::vector<CellQuad> cells;
  for (std::uint32_t a = 0; a < n; ++a) {
    for (std::uint32_t b = a + 1; b < n; ++b) {
      for (std::uint32_t c = b + 1; c < n; ++c) {
        for (std::uint32_t d = c + 1; d < n; ++d) {
          const Sign o = kernel::orient3d(s[a].p, s[b].p, s[c].p, s[d].p);
          if (o == Sign::kZero) continue;
          // Positive order: swapping a and b flips the orientation.
          std::array<std::uint32_t, 4> q = {a, b, c, d};
          if (o == Sign::kNegative) std::swap(q[0], q[1]);
          bool empty = true;
          for (std::uint32_t e = 0; e < n && empty; ++e) {
            if (e == a || e == b || e == c || e == d) continue;
            const std::array<PerturbationKey, 5> keys = {q[0], q[1], q[2], q[3], e};
            empty = kernel::power_test_sos(s[q[0]], s[q[1]], s[q[2]], s[q[3]], s[e], keys) !=
                    Sign::kPositive;
          }
          if (empty) cells.push_back({a, b, c, d});
        }
      }
    }
  }
  return cells;
}

std::vector<std::uint32_t> vertices_of_no_cell(std::span<const WeightedPoint> spheres,
                                               std::span<const CellQuad> cells) {
  std::vector<unsigned char> used(spheres.size(), 0);
  for (const CellQuad& c : cells) {
    for (const std::uint32_t v : c) used[v] = 1;
  }
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < spheres.size(); ++i) {
    if (!used[i]) out.push_back(i);
  }
  return out;
}

}  // namespace skinmesh::test
