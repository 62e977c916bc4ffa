// SPDX-License-Identifier: MIT
// A brute-force regular triangulation, the oracle for the incremental one on small inputs
// (the triangulation's acceptance: for n <= 30 the set of cells equals a brute-force enumeration
// of all 4-subsets whose orthosphere is empty under the same perturbed predicate).
//
// A 4-subset {a, b, c, d} with non-coplanar centres is a cell of the regular triangulation of
// the perturbed weights iff no other sphere q is closer than orthogonal to its orthosphere:
// power_test_sos(a, b, c, d, q) <= 0 with (a, b, c, d) positively oriented and the keys the
// input indices. (Redundant spheres are never in conflict with a regular cell, so they need no
// special treatment.) O(n^5): for tests only.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "skinmesh/kernel/types.hpp"

namespace skinmesh::test {

using CellQuad = std::array<std::uint32_t, 4>;  // input indices, increasing

// The finite cells, each as its sorted input indices, in increasing lexicographic order.
// Empty when the centres span less than three dimensions.
std::vector<CellQuad> brute_force_regular_cells(std::span<const WeightedPoint> spheres);

// The input indices that are vertices of no cell (redundant spheres, or all of them for
// lower-dimensional input), increasing.
std::vector<std::uint32_t> vertices_of_no_cell(std::span<const WeightedPoint> spheres,
                                               std::span<const CellQuad> cells);

}  // namespace skinmesh::test
