// SPDX-License-Identifier: MIT
#include "support/skin_oracle.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <utility>

namespace skinmesh::test {
namespace {

using Real = long double;

struct LVec {
  Real x = 0, y = 0, z = 0;
};

LVec diff(const Point3& a, const Point3& b) {
  return {static_cast<Real>(a.x) - static_cast<Real>(b.x),
          static_cast<Real>(a.y) - static_cast<Real>(b.y),
          static_cast<Real>(a.z) - static_cast<Real>(b.z)};
}
LVec operator-(const LVec& a, const LVec& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Real ldot(const LVec& a, const LVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

constexpr std::size_t kMaxSupport = 4;
constexpr Real kDependentGram = 1e-20L;  // relative Gram determinant below which S is skipped
constexpr Real kNegativeLambda = -1e-13L;

struct Candidate {
  Real value = std::numeric_limits<Real>::infinity();
  std::size_t size = 0;
  std::array<std::size_t, kMaxSupport> index{};
  std::array<Real, kMaxSupport> lambda{};
};

Real determinant(const std::array<std::array<Real, 3>, 3>& g, std::size_t k) {
  if (k == 1) return g[0][0];
  if (k == 2) return g[0][0] * g[1][1] - g[0][1] * g[1][0];
  return g[0][0] * (g[1][1] * g[2][2] - g[1][2] * g[2][1]) -
         g[0][1] * (g[1][0] * g[2][2] - g[1][2] * g[2][0]) +
         g[0][2] * (g[1][0] * g[2][1] - g[1][1] * g[2][0]);
}

// Solves g mu = r (k <= 3) by Gaussian elimination with partial pivoting; false when singular.
bool solve(std::array<std::array<Real, 3>, 3> g, std::array<Real, 3> r, std::size_t k,
           std::array<Real, 3>& mu) {
  for (std::size_t c = 0; c < k; ++c) {
    std::size_t pivot = c;
    for (std::size_t i = c + 1; i < k; ++i) {
      if (std::fabs(g[i][c]) > std::fabs(g[pivot][c])) pivot = i;
    }
    if (g[pivot][c] == 0) return false;
    std::swap(g[c], g[pivot]);
    std::swap(r[c], r[pivot]);
    for (std::size_t i = c + 1; i < k; ++i) {
      const Real f = g[i][c] / g[c][c];
      for (std::size_t j = c; j < k; ++j) g[i][j] -= f * g[c][j];
      r[i] -= f * r[c];
    }
  }
  for (std::size_t c = k; c-- > 0;) {
    Real acc = r[c];
    for (std::size_t j = c + 1; j < k; ++j) acc -= g[c][j] * mu[j];
    mu[c] = acc / g[c][c];
  }
  return true;
}

// The stationary point of the objective on the affine hull of the spheres `index[0..m)`, as a
// candidate when it lies in the simplex (up to kNegativeLambda). Everything is computed
// relative to the first centre z_0: d = x - z_0, e_j = z_j - z_0, lambda = (1 - sum mu, mu), and
// the objective is ||d - E mu||^2 - s sum_i lambda_i (w_i - ||e_i - E mu||^2) (translation
// invariant form of F's objective). Its gradient in mu vanishes where
//     (1 - s) G mu = E^T d + (s / 2) a,   G = E^T E,  a_j = w_j - w_0 - ||e_j||^2.
bool stationary_candidate(std::span<const WeightedPoint> spheres, Real s, const Point3& x,
                          const std::array<std::size_t, kMaxSupport>& index, std::size_t m,
                          Candidate& out) {
  const std::size_t k = m - 1;
  const WeightedPoint& b0 = spheres[index[0]];
  std::array<LVec, kMaxSupport> e{};  // e[0] = 0
  for (std::size_t j = 1; j < m; ++j) e[j] = diff(spheres[index[j]].p, b0.p);
  const LVec d = diff(x, b0.p);

  std::array<Real, kMaxSupport> lambda{};
  if (k == 0) {
    lambda[0] = 1;
  } else {
    std::array<std::array<Real, 3>, 3> g{};
    std::array<Real, 3> r{};
    Real diagonal_product = 1;
    for (std::size_t a = 0; a < k; ++a) {
      for (std::size_t b = 0; b < k; ++b) g[a][b] = ldot(e[a + 1], e[b + 1]);
      diagonal_product *= g[a][a];
    }
    const Real det = determinant(g, k);
    if (!(det > kDependentGram * diagonal_product)) return false;  // affinely dependent
    for (std::size_t a = 0; a < k; ++a) {
      const Real w_diff = static_cast<Real>(spheres[index[a + 1]].w) - static_cast<Real>(b0.w);
      r[a] = (ldot(e[a + 1], d) + s / 2 * (w_diff - g[a][a])) / (1 - s);
    }
    std::array<Real, 3> mu{};
    if (!solve(g, r, k, mu)) return false;
    Real sum = 0;
    for (std::size_t a = 0; a < k; ++a) {
      lambda[a + 1] = mu[a];
      sum += mu[a];
    }
    lambda[0] = 1 - sum;
  }

  // Keep only points of the simplex; clamp the rounding-level negatives so the candidate is
  // a feasible combination.
  Real total = 0;
  for (std::size_t i = 0; i < m; ++i) {
    if (!(lambda[i] >= kNegativeLambda)) return false;
    if (lambda[i] < 0) lambda[i] = 0;
    total += lambda[i];
  }
  for (std::size_t i = 0; i < m; ++i) lambda[i] /= total;

  LVec p{};  // the combined centre, relative to z_0
  for (std::size_t i = 1; i < m; ++i) {
    p.x += lambda[i] * e[i].x;
    p.y += lambda[i] * e[i].y;
    p.z += lambda[i] * e[i].z;
  }
  const LVec dp = d - p;
  Real weight = 0;  // w_lambda = sum lambda_i (w_i - ||z_i - p||^2)
  for (std::size_t i = 0; i < m; ++i) {
    const LVec ep = e[i] - p;
    weight += lambda[i] * (static_cast<Real>(spheres[index[i]].w) - ldot(ep, ep));
  }
  out.value = ldot(dp, dp) - s * weight;
  out.size = m;
  out.index = index;
  out.lambda = lambda;
  return true;
}

// Advances `index[0..m)` to the next m-subset of {0..n-1} in lexicographic order.
bool next_subset(std::array<std::size_t, kMaxSupport>& index, std::size_t m, std::size_t n) {
  for (std::size_t i = m; i-- > 0;) {
    if (index[i] < n - m + i) {
      ++index[i];
      for (std::size_t j = i + 1; j < m; ++j) index[j] = index[j - 1] + 1;
      return true;
    }
  }
  return false;
}

}  // namespace

SkinOracle skin_oracle(std::span<const WeightedPoint> spheres, double s, const Point3& x) {
  if (spheres.empty()) throw std::invalid_argument("skin_oracle: no spheres");
  if (!(s > 0 && s < 1)) throw std::invalid_argument("skin_oracle: s must be in (0, 1)");
  if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z)) {
    throw std::invalid_argument("skin_oracle: non-finite query point");
  }
  for (const WeightedPoint& b : spheres) {
    if (!std::isfinite(b.p.x) || !std::isfinite(b.p.y) || !std::isfinite(b.p.z) ||
        !std::isfinite(b.w)) {
      throw std::invalid_argument("skin_oracle: non-finite sphere");
    }
  }

  const std::size_t n = spheres.size();
  const Real ls = static_cast<Real>(s);
  Candidate best;
  Candidate trial;
  for (std::size_t m = 1; m <= kMaxSupport && m <= n; ++m) {
    std::array<std::size_t, kMaxSupport> index{};
    for (std::size_t i = 0; i < m; ++i) index[i] = i;
    do {
      if (stationary_candidate(spheres, ls, x, index, m, trial) && trial.value < best.value) {
        best = trial;
      }
    } while (next_subset(index, m, n));
  }

  SkinOracle result;
  result.value = static_cast<double>(best.value);
  for (std::size_t i = 0; i < best.size; ++i) {
    if (best.lambda[i] > 0) {
      result.support.push_back(static_cast<std::uint32_t>(best.index[i]));
      result.lambda.push_back(static_cast<double>(best.lambda[i]));
    }
  }
  return result;
}

double skin_oracle_value(std::span<const WeightedPoint> spheres, double s, const Point3& x) {
  return skin_oracle(spheres, s, x).value;
}

}  // namespace skinmesh::test
