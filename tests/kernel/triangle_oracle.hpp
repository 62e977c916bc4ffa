// SPDX-License-Identifier: MIT
// An exact oracle for the intersection of small-integer triangles, written by a different route
// from the kernel's: whether a linear program "x >= 0, A x = b" is feasible, decided by trying
// every set of independent columns in exact rational arithmetic. Convex-hull membership for two
// triangles (the kernel's triangles_intersect), cone intersections at a shared vertex and
// half-plane overlap at a shared edge (the mesh's find_self_intersections). Coordinates must be
// small integers (the products stay in long long).
#pragma once

#include <algorithm>
#include <array>
#include <numeric>
#include <utility>
#include <vector>

#include "skinmesh/kernel/types.hpp"

namespace skinmesh::test {

struct Q {
  long long n = 0, d = 1;
};
inline Q make_q(long long n, long long d) {
  if (d < 0) n = -n, d = -d;
  const long long g = std::gcd(n < 0 ? -n : n, d);
  return g > 1 ? Q{n / g, d / g} : Q{n, d};
}
inline Q operator-(Q a, Q b) { return make_q(a.n * b.d - b.n * a.d, a.d * b.d); }
inline Q operator*(Q a, Q b) { return make_q(a.n * b.n, a.d * b.d); }
inline Q operator/(Q a, Q b) { return make_q(a.n * b.d, a.d * b.n); }

// A basic solution exists whenever any solution does (Caratheodory): try every set of columns,
// keep those that are linearly independent and reach b, and look for one with x >= 0.
inline bool feasible(const std::vector<std::vector<long long>>& A,
                     const std::vector<long long>& b) {
  const std::size_t m = A.size(), n = A[0].size();
  if (std::all_of(b.begin(), b.end(), [](long long x) { return x == 0; })) return true;
  for (unsigned mask = 1; mask < (1u << n); ++mask) {
    std::vector<std::size_t> cols;
    for (std::size_t j = 0; j < n; ++j) {
      if (mask & (1u << j)) cols.push_back(j);
    }
    const std::size_t k = cols.size();
    if (k > m) continue;
    std::vector<std::vector<Q>> M(m, std::vector<Q>(k + 1));
    for (std::size_t i = 0; i < m; ++i) {
      for (std::size_t j = 0; j < k; ++j) M[i][j] = {A[i][cols[j]], 1};
      M[i][k] = {b[i], 1};
    }
    bool independent = true;
    for (std::size_t c = 0; c < k && independent; ++c) {
      std::size_t pivot = c;
      while (pivot < m && M[pivot][c].n == 0) ++pivot;
      if (pivot == m) {
        independent = false;
        break;
      }
      std::swap(M[c], M[pivot]);
      for (std::size_t i = 0; i < m; ++i) {
        if (i == c || M[i][c].n == 0) continue;
        const Q f = M[i][c] / M[c][c];
        for (std::size_t j = c; j <= k; ++j) M[i][j] = M[i][j] - f * M[c][j];
      }
    }
    if (!independent) continue;
    bool consistent = true;
    for (std::size_t i = k; i < m; ++i) consistent = consistent && M[i][k].n == 0;
    if (!consistent) continue;
    bool nonnegative = true;
    for (std::size_t c = 0; c < k; ++c) {
      const Q x = M[c][k] / M[c][c];
      nonnegative = nonnegative && x.n >= 0;
    }
    if (nonnegative) return true;
  }
  return false;
}

inline long long as_int(double x) { return static_cast<long long>(x); }

// Closed convex hulls of p[0..2] and q[0..2] meet: sum l_i p_i = sum m_j q_j, sums 1, l, m >= 0.
inline bool oracle_meet(const std::array<Point3, 3>& p, const std::array<Point3, 3>& q) {
  std::vector<std::vector<long long>> A(5, std::vector<long long>(6, 0));
  for (int ax = 0; ax < 3; ++ax) {
    for (std::size_t i = 0; i < 3; ++i) {
      A[static_cast<std::size_t>(ax)][i] = as_int(p[i][ax]);
      A[static_cast<std::size_t>(ax)][3 + i] = -as_int(q[i][ax]);
    }
  }
  for (std::size_t i = 0; i < 3; ++i) A[3][i] = A[4][3 + i] = 1;
  return feasible(A, {0, 0, 0, 1, 1});
}

// Proper triangles (v, a, b) and (v, c, d): their cones at v meet beyond the apex.
inline bool oracle_cones_meet(const Point3& v, const Point3& a, const Point3& b, const Point3& c,
                              const Point3& d) {
  std::vector<std::vector<long long>> A(4, std::vector<long long>(4, 0));
  for (int ax = 0; ax < 3; ++ax) {
    const auto r = static_cast<std::size_t>(ax);
    A[r] = {as_int(a[ax] - v[ax]), as_int(b[ax] - v[ax]), -as_int(c[ax] - v[ax]),
            -as_int(d[ax] - v[ax])};
  }
  A[3] = {1, 1, 0, 0};
  return feasible(A, {0, 0, 0, 1});
}

// Proper triangles (u, v, a) and (u, v, b): a - u = r (v - u) + s (b - u), s >= 0, r free (the
// half-planes of the edge overlap).
inline bool oracle_half_planes_meet(const Point3& u, const Point3& v, const Point3& a,
                                    const Point3& b) {
  std::vector<std::vector<long long>> A(3);
  std::vector<long long> rhs(3);
  for (int ax = 0; ax < 3; ++ax) {
    const auto r = static_cast<std::size_t>(ax);
    A[r] = {as_int(v[ax] - u[ax]), -as_int(v[ax] - u[ax]), as_int(b[ax] - u[ax])};
    rhs[r] = as_int(a[ax] - u[ax]);
  }
  return feasible(A, rhs);
}

}  // namespace skinmesh::test
