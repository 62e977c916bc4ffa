// SPDX-License-Identifier: MIT
#include "support/gmp_oracle.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace skinmesh::test::oracle {
namespace {

constexpr std::size_t kMaxPoints = 5;

// ---- exact conversion ------------------------------------------------------------------------

// x = m 2^e with m odd (or x = 0, m = 0).
struct Dyadic {
  std::int64_t m = 0;
  int e = 0;
};

Dyadic decompose(double x) {
  if (!std::isfinite(x)) throw std::invalid_argument("oracle: non-finite input");
  if (x == 0.0) return {};
  int e = 0;
  const double f = std::frexp(x, &e);  // x = f 2^e, 0.5 <= |f| < 1, exact (also subnormals)
  std::int64_t m = static_cast<std::int64_t>(std::ldexp(f, 53));  // |m| < 2^53: exact
  e -= 53;
  const int tz = std::countr_zero(static_cast<std::uint64_t>(m < 0 ? -m : m));
  m /= std::int64_t{1} << tz;  // exact: the low tz bits are zero
  return {m, e + tz};
}

int floor_half(int e) { return e >= 0 ? e / 2 : -((-e + 1) / 2); }

void set_shifted(mpz_class& r, const Dyadic& d, int e_min) {
  mpz_set_si(r.get_mpz_t(), static_cast<long>(d.m));
  if (d.m != 0) mpz_mul_2exp(r.get_mpz_t(), r.get_mpz_t(), static_cast<mp_bitcnt_t>(d.e - e_min));
}

// The integer images of up to five weighted points: P = p 2^-E, W = w 2^-2E.
struct Scaled {
  std::size_t n = 0;
  int e = 0;  // the E above
  std::array<std::array<mpz_class, 3>, kMaxPoints> p;
  std::array<mpz_class, kMaxPoints> w;
};

using Vec = std::array<mpz_class, 3>;
using Matrix = std::array<std::array<mpz_class, kMaxPoints>, kMaxPoints>;

// Scratch integers, reused from call to call: the oracle runs millions of times per test run,
// and allocating fresh GMP integers for each call dominated its cost (under AddressSanitizer
// most of all). Each function below uses only its own fields, so nested calls do not clash.
struct Workspace {
  Scaled scaled;                                        // the entry points' scaled input
  Matrix m;                                             // determinant_sign, power5_det_sign
  mpz_class t, prev;                                    // determinant_sign
  std::array<Vec, 3> v;                                 // solve_orthosphere
  std::array<std::array<mpz_class, 4>, 3> a, original;  // solve_orthosphere
  mpz_class gt, gprev, lhs, rhs;                        // solve_orthosphere
  Vec vq, r;                                            // power_value
  mpz_class d2, acc, acc2;                              // power_value, weight_value
};

Workspace& workspace() {
  thread_local Workspace ws;
  return ws;
}

void scale(std::span<const WeightedPoint> pts, Scaled& s) {
  if (pts.size() > kMaxPoints) throw std::invalid_argument("oracle: too many points");
  std::array<std::array<Dyadic, 3>, kMaxPoints> dp{};
  std::array<Dyadic, kMaxPoints> dw{};
  bool any = false;
  int e_min = 0;
  const auto take = [&](int e) {
    e_min = any ? std::min(e_min, e) : e;
    any = true;
  };
  for (std::size_t i = 0; i < pts.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) {
      dp[i][k] = decompose(pts[i].p[static_cast<int>(k)]);
      if (dp[i][k].m != 0) take(dp[i][k].e);
    }
    dw[i] = decompose(pts[i].w);
    // The weight must become an integer after scaling by 2^-2E: 2E <= e_w.
    if (dw[i].m != 0) take(floor_half(dw[i].e));
  }
  s.n = pts.size();
  s.e = any ? e_min : 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) set_shifted(s.p[i][k], dp[i][k], s.e);
    set_shifted(s.w[i], dw[i], 2 * s.e);
  }
}

Scaled& scaled_input(std::span<const WeightedPoint> pts) {
  Scaled& s = workspace().scaled;
  scale(pts, s);
  return s;
}

Scaled& scaled_points(std::span<const Point3> pts) {
  std::array<WeightedPoint, kMaxPoints> wp{};
  for (std::size_t i = 0; i < pts.size(); ++i) wp[i] = {pts[i], 0.0};
  return scaled_input(std::span<const WeightedPoint>(wp.data(), pts.size()));
}

Sign to_sign(int s) { return s > 0 ? Sign::kPositive : (s < 0 ? Sign::kNegative : Sign::kZero); }

// ---- determinants --------------------------------------------------------------------------

// Sign of the n x n determinant by Bareiss' fraction-free elimination (every division exact:
// after step k the entries are (k+1) x (k+1) minors of the input). Row swaps flip the sign.
int determinant_sign(Matrix& m, std::size_t n) {
  Workspace& ws = workspace();
  int sign = 1;
  mpz_set_ui(ws.prev.get_mpz_t(), 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (sgn(m[k][k]) == 0) {
      std::size_t r = k + 1;
      while (r < n && sgn(m[r][k]) == 0) ++r;
      if (r == n) return 0;  // a zero column below the diagonal: singular
      for (std::size_t j = 0; j < n; ++j) mpz_swap(m[k][j].get_mpz_t(), m[r][j].get_mpz_t());
      sign = -sign;
    }
    for (std::size_t i = k + 1; i < n; ++i) {
      for (std::size_t j = k + 1; j < n; ++j) {
        mpz_mul(ws.t.get_mpz_t(), m[k][k].get_mpz_t(), m[i][j].get_mpz_t());
        mpz_submul(ws.t.get_mpz_t(), m[i][k].get_mpz_t(), m[k][j].get_mpz_t());
        mpz_divexact(m[i][j].get_mpz_t(), ws.t.get_mpz_t(), ws.prev.get_mpz_t());
      }
    }
    mpz_set(ws.prev.get_mpz_t(), m[k][k].get_mpz_t());
  }
  return sign * sgn(m[n - 1][n - 1]);
}

// r = |v|^2
void squared_norm(mpz_class& r, const Vec& v) {
  mpz_mul(r.get_mpz_t(), v[0].get_mpz_t(), v[0].get_mpz_t());
  mpz_addmul(r.get_mpz_t(), v[1].get_mpz_t(), v[1].get_mpz_t());
  mpz_addmul(r.get_mpz_t(), v[2].get_mpz_t(), v[2].get_mpz_t());
}

// r = a . b
void dot(mpz_class& r, const Vec& a, const Vec& b) {
  mpz_mul(r.get_mpz_t(), a[0].get_mpz_t(), b[0].get_mpz_t());
  mpz_addmul(r.get_mpz_t(), a[1].get_mpz_t(), b[1].get_mpz_t());
  mpz_addmul(r.get_mpz_t(), a[2].get_mpz_t(), b[2].get_mpz_t());
}

// r = P_i - P_j
void difference(Vec& r, const Scaled& s, std::size_t i, std::size_t j) {
  for (std::size_t c = 0; c < 3; ++c)
    mpz_sub(r[c].get_mpz_t(), s.p[i][c].get_mpz_t(), s.p[j][c].get_mpz_t());
}

// The sign of minus the 5x5 determinant with rows (1, X, Y, Z, |P|^2 - W): the power test's
// polynomial (insphere when all W are zero).
int power5_det_sign(const Scaled& s) {
  Matrix& m = workspace().m;
  for (std::size_t i = 0; i < 5; ++i) {
    mpz_set_ui(m[i][0].get_mpz_t(), 1);
    for (std::size_t k = 0; k < 3; ++k) mpz_set(m[i][k + 1].get_mpz_t(), s.p[i][k].get_mpz_t());
    squared_norm(m[i][4], s.p[i]);
    mpz_sub(m[i][4].get_mpz_t(), m[i][4].get_mpz_t(), s.w[i].get_mpz_t());
  }
  return -determinant_sign(m, 5);
}

// ---- smallest orthosphere --------------------------------------------------------------------

// The smallest orthosphere of the scaled spheres 0..k (k = 0..3), as u = D (z - z_0) and the
// non-zero integer D.
struct Ortho {
  mpz_class d;
  Vec u;
};

// Solves for the smallest orthosphere into `out`; false when the centres are affinely
// dependent.
bool solve_orthosphere(const Scaled& s, std::size_t k, Ortho& out) {
  if (k == 0) {  // the sphere itself: z = z_0
    mpz_set_ui(out.d.get_mpz_t(), 1);
    for (mpz_class& c : out.u) mpz_set_ui(c.get_mpz_t(), 0);
    return true;
  }
  Workspace& ws = workspace();
  auto& v = ws.v;
  auto& m = ws.a;
  for (std::size_t j = 0; j < k; ++j) difference(v[j], s, j + 1, 0);
  // Augmented system [2 G | beta] in the unknowns t_1..t_k, G_ij = v_i . v_j,
  // beta_i = |v_i|^2 - w_i + w_0.
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = 0; j < k; ++j) {
      dot(m[i][j], v[i], v[j]);
      mpz_mul_2exp(m[i][j].get_mpz_t(), m[i][j].get_mpz_t(), 1);
    }
    squared_norm(m[i][k], v[i]);
    mpz_sub(m[i][k].get_mpz_t(), m[i][k].get_mpz_t(), s.w[i + 1].get_mpz_t());
    mpz_add(m[i][k].get_mpz_t(), m[i][k].get_mpz_t(), s.w[0].get_mpz_t());
    for (std::size_t j = 0; j <= k; ++j)
      mpz_set(ws.original[i][j].get_mpz_t(), m[i][j].get_mpz_t());
  }
  // Fraction-free Gauss-Jordan: after the step on column c every row i != c has a zero in
  // column c and the diagonal entries of rows 0..c all equal the current pivot (a (c+1)-minor);
  // at the end m[i][i] = D and m[i][k] = D t_i.
  mpz_set_ui(ws.gprev.get_mpz_t(), 1);
  for (std::size_t c = 0; c < k; ++c) {
    if (sgn(m[c][c]) == 0) {
      std::size_t r = c + 1;
      while (r < k && sgn(m[r][c]) == 0) ++r;
      if (r == k) return false;  // singular Gram matrix: dependent centres
      for (std::size_t j = 0; j <= k; ++j) mpz_swap(m[c][j].get_mpz_t(), m[r][j].get_mpz_t());
    }
    for (std::size_t i = 0; i < k; ++i) {
      if (i == c) continue;
      for (std::size_t j = 0; j <= k; ++j) {
        if (j == c) continue;
        mpz_mul(ws.gt.get_mpz_t(), m[c][c].get_mpz_t(), m[i][j].get_mpz_t());
        mpz_submul(ws.gt.get_mpz_t(), m[i][c].get_mpz_t(), m[c][j].get_mpz_t());
        mpz_divexact(m[i][j].get_mpz_t(), ws.gt.get_mpz_t(), ws.gprev.get_mpz_t());
      }
      mpz_set_ui(m[i][c].get_mpz_t(), 0);
    }
    mpz_set(ws.gprev.get_mpz_t(), m[c][c].get_mpz_t());
  }
  mpz_set(out.d.get_mpz_t(), ws.gprev.get_mpz_t());
  for (std::size_t i = 0; i < k; ++i) {
    if (m[i][i] != out.d) throw std::logic_error("oracle: Gauss-Jordan diagonal mismatch");
  }
  // Guard the oracle itself: the solution n_i = m[i][k] satisfies the original system,
  // A n = D beta.
  for (std::size_t i = 0; i < k; ++i) {
    mpz_set_ui(ws.lhs.get_mpz_t(), 0);
    for (std::size_t j = 0; j < k; ++j) {
      mpz_addmul(ws.lhs.get_mpz_t(), ws.original[i][j].get_mpz_t(), m[j][k].get_mpz_t());
    }
    mpz_mul(ws.rhs.get_mpz_t(), out.d.get_mpz_t(), ws.original[i][k].get_mpz_t());
    if (ws.lhs != ws.rhs) throw std::logic_error("oracle: orthosphere solve failed");
  }
  for (std::size_t c = 0; c < 3; ++c) {
    mpz_set_ui(out.u[c].get_mpz_t(), 0);
    for (std::size_t j = 0; j < k; ++j)
      mpz_addmul(out.u[c].get_mpz_t(), m[j][k].get_mpz_t(), v[j][c].get_mpz_t());
  }
  return true;
}

// r = D^2 w_X = |u|^2 - D^2 w_0.
void weight_value(mpz_class& r, const Scaled& s, const Ortho& o) {
  Workspace& ws = workspace();
  squared_norm(r, o.u);
  mpz_mul(ws.acc2.get_mpz_t(), o.d.get_mpz_t(), o.d.get_mpz_t());
  mpz_submul(r.get_mpz_t(), ws.acc2.get_mpz_t(), s.w[0].get_mpz_t());
}

// Sign of D^2 (pi(z_X, q) - w_X) = |u - D (P_q - P_0)|^2 - D^2 W_q - D^2 w_X, q a scaled sphere.
int power_value_sign(const Scaled& s, const Ortho& o, std::size_t q) {
  Workspace& ws = workspace();
  difference(ws.vq, s, q, 0);
  for (std::size_t c = 0; c < 3; ++c) {
    mpz_set(ws.r[c].get_mpz_t(), o.u[c].get_mpz_t());
    mpz_submul(ws.r[c].get_mpz_t(), o.d.get_mpz_t(), ws.vq[c].get_mpz_t());
  }
  squared_norm(ws.acc, ws.r);
  mpz_mul(ws.d2.get_mpz_t(), o.d.get_mpz_t(), o.d.get_mpz_t());
  mpz_submul(ws.acc.get_mpz_t(), ws.d2.get_mpz_t(), s.w[q].get_mpz_t());
  mpz_class& wx = ws.d2;  // D^2 no longer needed
  weight_value(wx, s, o);
  mpz_sub(ws.acc.get_mpz_t(), ws.acc.get_mpz_t(), wx.get_mpz_t());
  return sgn(ws.acc);
}

// -sign(pi(z_X, q) - w_X) for X = spheres 0..k-1 and q = sphere k: the k+1-point power test.
// ZERO when the orthosphere does not exist (the documented degenerate answer).
int orthosphere_test_sign(const Scaled& s, std::size_t k) {
  thread_local Ortho o;
  if (!solve_orthosphere(s, k - 1, o)) return 0;
  return -power_value_sign(s, o, k);
}

// ---- perturbation by brute force -----------------------------------------------------------

// The sign of `value` at w_i(eps) = w_i + eps^(N - key_i). Every value used here is affine in
// the weights, so with value(w) = 0 the perturbed value is sum_i c_i eps^(N - key_i) with
// c_i = value(w + e_i) - value(w) = value(w + e_i) (adding 1 to a scaled weight is adding a
// positive amount to the real one; only the sign of c_i matters); the term of the largest key
// with c_i != 0 dominates.
template <class Value>
Sign perturbed(Scaled& s, std::span<const PerturbationKey> keys, Value value) {
  for (std::size_t i = 0; i < keys.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (keys[i] == keys[j]) throw std::invalid_argument("oracle: keys must be distinct");
    }
  }
  const int v0 = value(s);
  if (v0 != 0) return to_sign(v0);
  // Argument positions by decreasing key. (An insertion sort: at most five entries, and GCC 12
  // raises a false -Warray-bounds on std::sort over a prefix of a std::array.)
  std::array<std::size_t, kMaxPoints> order{};
  for (std::size_t i = 0; i < keys.size(); ++i) {
    std::size_t j = i;
    while (j > 0 && keys[order[j - 1]] < keys[i]) {
      order[j] = order[j - 1];
      --j;
    }
    order[j] = i;
  }
  for (std::size_t r = 0; r < keys.size(); ++r) {
    const std::size_t i = order[r];
    mpz_add_ui(s.w[i].get_mpz_t(), s.w[i].get_mpz_t(), 1);
    const int c = value(s);
    mpz_sub_ui(s.w[i].get_mpz_t(), s.w[i].get_mpz_t(), 1);
    if (c != 0) return to_sign(c);
  }
  return Sign::kZero;
}

std::array<WeightedPoint, 5> unweighted(const Point3& a, const Point3& b, const Point3& c,
                                        const Point3& d, const Point3& e) {
  return {{{a, 0.0}, {b, 0.0}, {c, 0.0}, {d, 0.0}, {e, 0.0}}};
}

std::optional<Sign> weight_sign(std::span<const WeightedPoint> pts) {
  const Scaled& s = scaled_input(pts);
  thread_local Ortho o;
  if (!solve_orthosphere(s, pts.size() - 1, o)) return std::nullopt;
  thread_local mpz_class w;
  weight_value(w, s, o);
  return to_sign(sgn(w));
}

Sign power_sign_of(std::span<const WeightedPoint> pts) {
  const Scaled& s = scaled_input(pts);
  thread_local Ortho o;
  if (!solve_orthosphere(s, pts.size() - 2, o)) return Sign::kZero;
  return to_sign(power_value_sign(s, o, pts.size() - 1));
}

}  // namespace

// ---- exact signs ---------------------------------------------------------------------------

Sign orient2d(const Point3& a, const Point3& b, const Point3& c, Axis dropped) {
  const std::array<Point3, 3> pts{a, b, c};
  const Scaled& s = scaled_points(pts);
  // The remaining axes in cyclic order: drop z -> (x, y), drop x -> (y, z), drop y -> (z, x).
  const std::size_t u = (static_cast<std::size_t>(dropped) + 1) % 3;
  const std::size_t v = (static_cast<std::size_t>(dropped) + 2) % 3;
  Matrix& m = workspace().m;
  for (std::size_t i = 0; i < 3; ++i) {
    mpz_set_ui(m[i][0].get_mpz_t(), 1);
    mpz_set(m[i][1].get_mpz_t(), s.p[i][u].get_mpz_t());
    mpz_set(m[i][2].get_mpz_t(), s.p[i][v].get_mpz_t());
  }
  return to_sign(determinant_sign(m, 3));
}

Sign orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const std::array<Point3, 4> pts{a, b, c, d};
  const Scaled& s = scaled_points(pts);
  Matrix& m = workspace().m;
  for (std::size_t i = 0; i < 4; ++i) {
    mpz_set_ui(m[i][0].get_mpz_t(), 1);
    for (std::size_t k = 0; k < 3; ++k) mpz_set(m[i][k + 1].get_mpz_t(), s.p[i][k].get_mpz_t());
  }
  return to_sign(determinant_sign(m, 4));
}

Sign insphere(const Point3& a, const Point3& b, const Point3& c, const Point3& d, const Point3& e) {
  const std::array<WeightedPoint, 5> pts = unweighted(a, b, c, d, e);
  return to_sign(power5_det_sign(scaled_input(pts)));
}

Sign power_test(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                const WeightedPoint& d, const WeightedPoint& e) {
  const std::array<WeightedPoint, 5> pts{a, b, c, d, e};
  return to_sign(power5_det_sign(scaled_input(pts)));
}

Sign power_test(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                const WeightedPoint& d) {
  const std::array<WeightedPoint, 4> pts{a, b, c, d};
  return to_sign(orthosphere_test_sign(scaled_input(pts), 3));
}

Sign power_test(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c) {
  const std::array<WeightedPoint, 3> pts{a, b, c};
  return to_sign(orthosphere_test_sign(scaled_input(pts), 2));
}

Sign power_test(const WeightedPoint& a, const WeightedPoint& b) {
  const std::array<WeightedPoint, 2> pts{a, b};
  return to_sign(orthosphere_test_sign(scaled_input(pts), 1));
}

Sign orthosphere_power_sign(const WeightedPoint& a, const WeightedPoint& b,
                            const WeightedPoint& q) {
  const std::array<WeightedPoint, 3> pts{a, b, q};
  return power_sign_of(pts);
}

Sign orthosphere_power_sign(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                            const WeightedPoint& q) {
  const std::array<WeightedPoint, 4> pts{a, b, c, q};
  return power_sign_of(pts);
}

std::optional<Sign> orthosphere_weight_sign(const WeightedPoint& a, const WeightedPoint& b) {
  const std::array<WeightedPoint, 2> pts{a, b};
  return weight_sign(pts);
}

std::optional<Sign> orthosphere_weight_sign(const WeightedPoint& a, const WeightedPoint& b,
                                            const WeightedPoint& c) {
  const std::array<WeightedPoint, 3> pts{a, b, c};
  return weight_sign(pts);
}

std::optional<Sign> orthosphere_weight_sign(const WeightedPoint& a, const WeightedPoint& b,
                                            const WeightedPoint& c, const WeightedPoint& d) {
  const std::array<WeightedPoint, 4> pts{a, b, c, d};
  return weight_sign(pts);
}

// ---- perturbed signs ------------------------------------------------------------------------

Sign insphere_sos(const Point3& a, const Point3& b, const Point3& c, const Point3& d,
                  const Point3& e, const std::array<PerturbationKey, 5>& keys) {
  const std::array<WeightedPoint, 5> pts = unweighted(a, b, c, d, e);
  return perturbed(scaled_input(pts), keys, [](const Scaled& s) { return power5_det_sign(s); });
}

Sign power_test_sos(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                    const WeightedPoint& d, const WeightedPoint& e,
                    const std::array<PerturbationKey, 5>& keys) {
  const std::array<WeightedPoint, 5> pts{a, b, c, d, e};
  return perturbed(scaled_input(pts), keys, [](const Scaled& s) { return power5_det_sign(s); });
}

Sign power_test_sos(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                    const WeightedPoint& d, const std::array<PerturbationKey, 4>& keys) {
  const std::array<WeightedPoint, 4> pts{a, b, c, d};
  return perturbed(scaled_input(pts), keys,
                   [](const Scaled& s) { return orthosphere_test_sign(s, 3); });
}

Sign power_test_sos(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                    const std::array<PerturbationKey, 3>& keys) {
  const std::array<WeightedPoint, 3> pts{a, b, c};
  return perturbed(scaled_input(pts), keys,
                   [](const Scaled& s) { return orthosphere_test_sign(s, 2); });
}

Sign power_test_sos(const WeightedPoint& a, const WeightedPoint& b,
                    const std::array<PerturbationKey, 2>& keys) {
  const std::array<WeightedPoint, 2> pts{a, b};
  return perturbed(scaled_input(pts), keys,
                   [](const Scaled& s) { return orthosphere_test_sign(s, 1); });
}

// ---- by predicate id ------------------------------------------------------------------------

std::optional<Sign> predicate_sign(kernel::PredicateId p, std::span<const WeightedPoint> x,
                                   Axis dropped) {
  using kernel::PredicateId;
  const auto need = [&](std::size_t n) { return x.size() == n; };
  switch (p) {
    case PredicateId::kOrient2d:
      if (!need(3)) return std::nullopt;
      return orient2d(x[0].p, x[1].p, x[2].p, dropped);
    case PredicateId::kOrient3d:
      if (!need(4)) return std::nullopt;
      return orient3d(x[0].p, x[1].p, x[2].p, x[3].p);
    case PredicateId::kInsphere:
      if (!need(5)) return std::nullopt;
      return insphere(x[0].p, x[1].p, x[2].p, x[3].p, x[4].p);
    case PredicateId::kPowerTest5:
      if (!need(5)) return std::nullopt;
      return power_test(x[0], x[1], x[2], x[3], x[4]);
    case PredicateId::kPowerTest4:
      if (!need(4)) return std::nullopt;
      return power_test(x[0], x[1], x[2], x[3]);
    case PredicateId::kPowerTest3:
      if (!need(3)) return std::nullopt;
      return power_test(x[0], x[1], x[2]);
    case PredicateId::kPowerTest2:
      if (!need(2)) return std::nullopt;
      return power_test(x[0], x[1]);
    case PredicateId::kOrthoWeight2:
      if (!need(2)) return std::nullopt;
      return orthosphere_weight_sign(x[0], x[1]);
    case PredicateId::kOrthoWeight3:
      if (!need(3)) return std::nullopt;
      return orthosphere_weight_sign(x[0], x[1], x[2]);
    case PredicateId::kOrthoWeight4:
      if (!need(4)) return std::nullopt;
      return orthosphere_weight_sign(x[0], x[1], x[2], x[3]);
    case PredicateId::kLambda4:
    case PredicateId::kDot3:
    case PredicateId::kCount:
      break;
  }
  return std::nullopt;
}

// ---- exact smallest orthosphere --------------------------------------------------------------

mpq_class to_rational(double x) {
  if (!std::isfinite(x)) throw std::invalid_argument("oracle: non-finite input");
  mpq_class q;
  mpq_set_d(q.get_mpq_t(), x);  // exact: every finite double is a dyadic rational
  return q;
}

std::optional<RationalSphere> orthosphere(std::span<const WeightedPoint> spheres) {
  if (spheres.empty() || spheres.size() > 4) throw std::invalid_argument("oracle: 1..4 spheres");
  const Scaled& s = scaled_input(spheres);
  Ortho o;
  if (!solve_orthosphere(s, spheres.size() - 1, o)) return std::nullopt;
  // Back to the input's units: centre = 2^E (P_0 + u / D), weight = 2^2E (D^2 w_X) / D^2.
  const auto unscale = [](mpq_class& q, int e) {
    if (e >= 0) {
      mpq_mul_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(e));
    } else {
      mpq_div_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(-e));
    }
  };
  RationalSphere r;
  for (std::size_t c = 0; c < 3; ++c) {
    mpq_class z(o.u[c], o.d);
    z.canonicalize();
    z += mpq_class(s.p[0][c]);
    unscale(z, s.e);
    r.centre[c] = z;
  }
  mpz_class wd2;
  weight_value(wd2, s, o);
  mpq_class w(wd2, o.d * o.d);
  w.canonicalize();
  unscale(w, 2 * s.e);
  r.weight = w;
  return r;
}

bool closed_balls_meet(const WeightedPoint& a, const WeightedPoint& b) {
  const double dist2 = squared_distance(a.p, b.p);
  const double reach = std::sqrt(a.w) + std::sqrt(b.w);
  if (dist2 > reach * reach * (1 + 1e-6)) return false;
  if (dist2 < reach * reach * (1 - 1e-6)) return true;
  const mpq_class dx = mpq_class(a.p.x) - b.p.x, dy = mpq_class(a.p.y) - b.p.y,
                  dz = mpq_class(a.p.z) - b.p.z;
  const mpq_class d = dx * dx + dy * dy + dz * dz - a.w - b.w;
  return d <= 0 || d * d <= 4 * mpq_class(a.w) * b.w;
}

}  // namespace skinmesh::test::oracle
