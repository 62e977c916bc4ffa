// SPDX-License-Identifier: MIT
// An exact reference for Betti numbers: simplicial homology over GF(2) straight from the
// definition, b_k = n_k - rank d_k - rank d_{k+1}, with the boundary matrices d_k (a k-simplex
// maps to the sum of its k+1 facets) reduced by Gaussian elimination on bitset rows. It shares
// nothing with the incremental (Delfinado-Edelsbrunner) or union-find/Alexander-duality routes
// of the library: no geometry, no orientation, no embedding is used, so it also holds for
// complexes that are not embedded in R^3 (a torus, a projective plane).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace skinmesh::test::oracle {

// Simplices by dimension as vertex ids (any ids, any order within a simplex).
struct SimplicialComplex {
  std::vector<std::uint32_t> vertices;
  std::vector<std::array<std::uint32_t, 2>> edges;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::array<std::uint32_t, 4>> tetrahedra;
};

// b0, b1, b2, b3 over GF(2). Throws std::invalid_argument when a simplex repeats a vertex, when
// a simplex is listed twice, or when a facet of a listed simplex is not listed (the lists must
// form a simplicial complex).
std::array<long long, 4> z2_betti(std::span<const std::uint32_t> vertices,
                                  std::span<const std::array<std::uint32_t, 2>> edges,
                                  std::span<const std::array<std::uint32_t, 3>> triangles,
                                  std::span<const std::array<std::uint32_t, 4>> tetrahedra);
std::array<long long, 4> z2_betti(const SimplicialComplex& k);

// The first facet (in the order of the lists: edges, triangles, tetrahedra) that is missing,
// described as e.g. "edge {1, 2} of triangle {1, 2, 3}"; empty when the lists are closed under
// taking faces. Duplicates are allowed here; a simplex repeating a vertex throws
// std::invalid_argument.
std::string first_missing_face(std::span<const std::uint32_t> vertices,
                               std::span<const std::array<std::uint32_t, 2>> edges,
                               std::span<const std::array<std::uint32_t, 3>> triangles,
                               std::span<const std::array<std::uint32_t, 4>> tetrahedra);
std::string first_missing_face(const SimplicialComplex& k);

// The rank over GF(2) of a matrix given as rows of 64-bit words (bit j of the row is column
// j: word j / 64, bit j % 64). Rows may have different lengths.
std::size_t gf2_rank(std::vector<std::vector<std::uint64_t>> rows);

}  // namespace skinmesh::test::oracle
