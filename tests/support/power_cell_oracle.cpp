// SPDX-License-Identifier: MIT
#include "support/power_cell_oracle.hpp"

#include <cmath>
#include <cstddef>
#include <numeric>
#include <stdexcept>
#include <utility>
#include <vector>

namespace skinmesh::test::oracle {
namespace {

using Vec = std::array<mpq_class, 3>;

// a.x <= c for an inequality, a.x == c for an equality.
struct Constraint {
  Vec a;
  mpq_class c;
};

mpq_class exact(double x) {
  // mpq_class(double) is exact for finite doubles; NaN and infinities have no rational value.
  if (!std::isfinite(x)) throw std::invalid_argument("power_cell_oracle: non-finite input");
  return mpq_class(x);
}

mpq_class dot(const Vec& u, const Vec& v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; }

bool is_zero(const Vec& v) { return v[0] == 0 && v[1] == 0 && v[2] == 0; }

// The orthogonal projection of p onto {x : a.x = c for every row}: x = p + sum_j l_j a_j with
// G l = c - A p, G = A A^T. G is singular exactly when the normals are linearly dependent, and
// then nullopt is returned, so this doubles as the independence test of the enumeration.
std::optional<Vec> project(const Vec& p, const std::vector<const Constraint*>& rows) {
  const std::size_t m = rows.size();
  std::vector<std::vector<mpq_class>> g(m, std::vector<mpq_class>(m + 1));
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = 0; j < m; ++j) g[i][j] = dot(rows[i]->a, rows[j]->a);
    g[i][m] = rows[i]->c - dot(rows[i]->a, p);
  }
  // Gauss-Jordan elimination; exact, so any non-zero pivot will do.
  for (std::size_t col = 0; col < m; ++col) {
    std::size_t piv = col;
    while (piv < m && g[piv][col] == 0) ++piv;
    if (piv == m) return std::nullopt;
    std::swap(g[piv], g[col]);
    const mpq_class inv = 1 / g[col][col];
    for (std::size_t j = col; j <= m; ++j) g[col][j] *= inv;
    for (std::size_t r = 0; r < m; ++r) {
      if (r == col || g[r][col] == 0) continue;
      const mpq_class f = g[r][col];
      for (std::size_t j = col; j <= m; ++j) g[r][j] -= f * g[col][j];
    }
  }
  Vec x = p;
  for (std::size_t j = 0; j < m; ++j) {
    for (std::size_t d = 0; d < 3; ++d) x[d] += g[j][m] * rows[j]->a[d];
  }
  return x;
}

void validate(std::span<const WeightedPoint> spheres, std::span<const std::uint32_t> simplex) {
  if (simplex.empty() || simplex.size() > 4) {
    throw std::invalid_argument("power_cell_oracle: a simplex has 1..4 vertices");
  }
  for (std::size_t i = 0; i < simplex.size(); ++i) {
    if (simplex[i] >= spheres.size()) {
      throw std::invalid_argument("power_cell_oracle: sphere index out of range");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (simplex[i] == simplex[j]) {
        throw std::invalid_argument("power_cell_oracle: repeated vertex in a simplex");
      }
    }
  }
}

}  // namespace

PowerCellMin power_cell_min(std::span<const WeightedPoint> spheres,
                            std::span<const std::uint32_t> simplex) {
  validate(spheres, simplex);
  const std::size_t n = spheres.size();
  std::vector<Vec> z(n);
  std::vector<mpq_class> lift(n);  // |z|^2 - w
  for (std::size_t k = 0; k < n; ++k) {
    z[k] = {exact(spheres[k].p.x), exact(spheres[k].p.y), exact(spheres[k].p.z)};
    lift[k] = dot(z[k], z[k]) - exact(spheres[k].w);
  }
  const std::size_t i0 = simplex[0];
  const Vec& p = z[i0];
  const mpq_class w0 = exact(spheres[i0].w);

  // pi(x, b_i0) - pi(x, b_k) = 2 x.(z_k - z_i0) - (lift_k - lift_i0): "<= 0" is a.x <= c.
  const auto against = [&](std::size_t k) {
    Constraint q;
    for (std::size_t d = 0; d < 3; ++d) q.a[d] = 2 * (z[k][d] - p[d]);
    q.c = lift[k] - lift[i0];
    return q;
  };
  std::vector<Constraint> equalities;
  std::vector<Constraint> inequalities;
  std::vector<bool> in_simplex(n, false);
  for (const std::uint32_t v : simplex) in_simplex[v] = true;
  for (std::size_t j = 1; j < simplex.size(); ++j) equalities.push_back(against(simplex[j]));
  for (std::size_t k = 0; k < n; ++k) {
    if (!in_simplex[k]) inequalities.push_back(against(k));
  }

  PowerCellMin result;  // empty until a feasible point is found
  // A zero normal (coincident centres) makes the constraint a constant: either it holds
  // everywhere and says nothing, or nowhere and the cell is empty. Such rows must stay out of
  // the projections, where they would make the Gram matrix singular for no geometric reason.
  std::vector<const Constraint*> basis;  // independent equality normals
  for (const Constraint& e : equalities) {
    if (is_zero(e.a)) {
      if (e.c != 0) return result;
      continue;
    }
    basis.push_back(&e);
    // Dependent equalities (duplicated or coplanar centres) are left out of the basis; they are
    // still checked at every candidate, which rejects them all if they contradict the basis.
    if (!project(p, basis)) basis.pop_back();
  }
  std::vector<const Constraint*> active_pool;  // inequalities that can be active
  for (const Constraint& q : inequalities) {
    if (is_zero(q.a)) {
      if (q.c < 0) return result;
      continue;
    }
    active_pool.push_back(&q);
  }

  const auto feasible = [&](const Vec& x) {
    for (const Constraint& e : equalities) {
      if (dot(e.a, x) != e.c) return false;
    }
    for (const Constraint& q : inequalities) {
      if (dot(q.a, x) > q.c) return false;
    }
    return true;
  };

  // Every subset S of the pool with |S| <= 3 - rank, in increasing size.
  const std::size_t max_extra = 3 - basis.size();
  const std::size_t pool = active_pool.size();
  for (std::size_t size = 0; size <= max_extra && size <= pool; ++size) {
    std::vector<std::size_t> idx(size);
    std::iota(idx.begin(), idx.end(), std::size_t{0});
    while (true) {
      std::vector<const Constraint*> rows = basis;
      for (const std::size_t s : idx) rows.push_back(active_pool[s]);
      const std::optional<Vec> x = project(p, rows);
      if (x && feasible(*x)) {
        Vec diff;
        for (std::size_t d = 0; d < 3; ++d) diff[d] = (*x)[d] - p[d];
        const mpq_class value = dot(diff, diff) - w0;
        if (result.empty || value < result.min_power) {
          result.empty = false;
          result.min_power = value;
          result.argmin = *x;
        }
        // The projection onto the equality flat alone minimises over the whole flat: when it is
        // feasible no other candidate can be smaller.
        if (size == 0) return result;
      }
      // Next combination in lexicographic order.
      std::size_t i = size;
      while (i > 0 && idx[i - 1] == pool - size + (i - 1)) --i;
      if (i == 0) break;
      ++idx[i - 1];
      for (std::size_t j = i; j < size; ++j) idx[j] = idx[j - 1] + 1;
    }
  }
  return result;
}

std::optional<mpq_class> birth(std::span<const WeightedPoint> spheres,
                               std::span<const std::uint32_t> simplex) {
  PowerCellMin m = power_cell_min(spheres, simplex);
  if (m.empty) return std::nullopt;
  return std::move(m.min_power);
}

bool meets_union(std::span<const WeightedPoint> spheres, std::span<const std::uint32_t> simplex) {
  return in_alpha_complex(spheres, simplex, mpq_class(0));
}

bool in_alpha_complex(std::span<const WeightedPoint> spheres,
                      std::span<const std::uint32_t> simplex, const mpq_class& alpha) {
  const PowerCellMin m = power_cell_min(spheres, simplex);
  return !m.empty && m.min_power <= alpha;
}

}  // namespace skinmesh::test::oracle
