// SPDX-License-Identifier: MIT
#include "support/z2_homology.hpp"

#include <algorithm>
#include <bit>
#include <limits>
#include <map>
#include <stdexcept>
#include <utility>

namespace skinmesh::test::oracle {
namespace {

template <std::size_t N>
using Simplex = std::array<std::uint32_t, N>;

// Simplex -> its row (or column) in the boundary matrices.
template <std::size_t N>
using Index = std::map<Simplex<N>, std::size_t>;

const char* kind(std::size_t n) {
  static constexpr const char* kNames[] = {"", "vertex", "edge", "triangle", "tetrahedron"};
  return kNames[n];
}

template <std::size_t N>
std::string describe(const Simplex<N>& s) {
  std::string out = "{";
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) out += ", ";
    out += std::to_string(s[i]);
  }
  return out + "}";
}

// Faces are looked up by their sorted vertex ids, so a simplex may list its ids in any order.
template <std::size_t N>
Simplex<N> normalised(Simplex<N> s) {
  std::sort(s.begin(), s.end());
  for (std::size_t i = 1; i < N; ++i) {
    if (s[i] == s[i - 1]) {
      throw std::invalid_argument(std::string("z2_homology: ") + kind(N) + " " + describe(s) +
                                  " repeats a vertex");
    }
  }
  return s;
}

template <std::size_t N>
Index<N> make_index(std::span<const Simplex<N>> list, bool allow_duplicates) {
  Index<N> index;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Simplex<N> s = normalised(list[i]);
    // A duplicate would count twice in n_k and add a spurious cycle, so the Betti numbers
    // refuse it; the closure check does not care.
    if (!index.emplace(s, i).second && !allow_duplicates) {
      throw std::invalid_argument(std::string("z2_homology: ") + kind(N) + " " + describe(s) +
                                  " is listed twice");
    }
  }
  return index;
}

Index<1> make_vertex_index(std::span<const std::uint32_t> vertices, bool allow_duplicates) {
  std::vector<Simplex<1>> list;
  list.reserve(vertices.size());
  for (const std::uint32_t v : vertices) list.push_back({v});
  return make_index<1>(list, allow_duplicates);
}

// The facet of s without its vertex `drop` (s sorted, so the facet is sorted too).
template <std::size_t N>
Simplex<N - 1> facet(const Simplex<N>& s, std::size_t drop) {
  Simplex<N - 1> f{};
  for (std::size_t i = 0, j = 0; i < N; ++i) {
    if (i != drop) f[j++] = s[i];
  }
  return f;
}

template <std::size_t N>
std::string missing_facet(std::span<const Simplex<N>> list, const Index<N - 1>& faces) {
  for (const Simplex<N>& raw : list) {
    const Simplex<N> s = normalised(raw);
    for (std::size_t drop = 0; drop < N; ++drop) {
      const Simplex<N - 1> f = facet(s, drop);
      if (!faces.contains(f)) {
        return std::string(kind(N - 1)) + " " + describe(f) + " of " + kind(N) + " " + describe(s);
      }
    }
  }
  return {};
}

// The rows of d_{N-1}: one per listed simplex, with a bit at each of its facets.
template <std::size_t N>
std::vector<std::vector<std::uint64_t>> boundary_rows(std::span<const Simplex<N>> list,
                                                      const Index<N - 1>& faces) {
  const std::size_t words = (faces.size() + 63) / 64;
  std::vector<std::vector<std::uint64_t>> rows(list.size(), std::vector<std::uint64_t>(words, 0));
  for (std::size_t r = 0; r < list.size(); ++r) {
    const Simplex<N> s = normalised(list[r]);
    for (std::size_t drop = 0; drop < N; ++drop) {
      const std::size_t col = faces.at(facet(s, drop));
      rows[r][col / 64] |= std::uint64_t{1} << (col % 64);
    }
  }
  return rows;
}

}  // namespace

std::size_t gf2_rank(std::vector<std::vector<std::uint64_t>> rows) {
  std::size_t width = 0;
  for (const auto& r : rows) width = std::max(width, r.size());
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  // pivot_of[c]: the stored row whose highest set bit is column c. A stored row is trimmed to
  // end at its highest word, so cancelling that bit touches only words the pivot can reach, and
  // the highest bit of the row being reduced strictly decreases: the loop terminates.
  std::vector<std::size_t> pivot_of(width * 64, kNone);
  std::vector<std::vector<std::uint64_t>> pivots;
  for (auto& r : rows) {
    std::size_t w = r.size();
    while (w > 0) {
      if (r[w - 1] == 0) {
        --w;
        continue;
      }
      const std::size_t bit = 63 - static_cast<std::size_t>(std::countl_zero(r[w - 1]));
      const std::size_t col = (w - 1) * 64 + bit;
      if (pivot_of[col] == kNone) {
        r.resize(w);
        pivot_of[col] = pivots.size();
        pivots.push_back(std::move(r));
        break;
      }
      const std::vector<std::uint64_t>& p = pivots[pivot_of[col]];
      for (std::size_t i = 0; i < p.size(); ++i) r[i] ^= p[i];
    }
  }
  return pivots.size();
}

std::string first_missing_face(std::span<const std::uint32_t> vertices,
                               std::span<const std::array<std::uint32_t, 2>> edges,
                               std::span<const std::array<std::uint32_t, 3>> triangles,
                               std::span<const std::array<std::uint32_t, 4>> tetrahedra) {
  const Index<1> v = make_vertex_index(vertices, true);
  const Index<2> e = make_index<2>(edges, true);
  const Index<3> t = make_index<3>(triangles, true);
  make_index<4>(tetrahedra, true);  // rejects repeated vertices, like the other lists
  std::string missing = missing_facet<2>(edges, v);
  if (missing.empty()) missing = missing_facet<3>(triangles, e);
  if (missing.empty()) missing = missing_facet<4>(tetrahedra, t);
  return missing;
}

std::string first_missing_face(const SimplicialComplex& k) {
  return first_missing_face(k.vertices, k.edges, k.triangles, k.tetrahedra);
}

std::array<long long, 4> z2_betti(std::span<const std::uint32_t> vertices,
                                  std::span<const std::array<std::uint32_t, 2>> edges,
                                  std::span<const std::array<std::uint32_t, 3>> triangles,
                                  std::span<const std::array<std::uint32_t, 4>> tetrahedra) {
  const Index<1> v = make_vertex_index(vertices, false);
  const Index<2> e = make_index<2>(edges, false);
  const Index<3> t = make_index<3>(triangles, false);
  make_index<4>(tetrahedra, false);
  const std::string missing = first_missing_face(vertices, edges, triangles, tetrahedra);
  if (!missing.empty()) throw std::invalid_argument("z2_betti: missing " + missing);

  const auto rank = [](std::vector<std::vector<std::uint64_t>> rows) {
    return static_cast<long long>(gf2_rank(std::move(rows)));
  };
  const long long r1 = rank(boundary_rows<2>(edges, v));
  const long long r2 = rank(boundary_rows<3>(triangles, e));
  const long long r3 = rank(boundary_rows<4>(tetrahedra, t));
  const auto count = [](std::size_t n) { return static_cast<long long>(n); };
  return {count(vertices.size()) - r1, count(edges.size()) - r1 - r2,
          count(triangles.size()) - r2 - r3, count(tetrahedra.size()) - r3};
}

std::array<long long, 4> z2_betti(const SimplicialComplex& k) {
  return z2_betti(k.vertices, k.edges, k.triangles, k.tetrahedra);
}

}  // namespace skinmesh::test::oracle
