// SPDX-License-Identifier: MIT
#include "support/test_random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <string>

namespace skinmesh::test {
namespace {

// FNV-1a: a fixed, platform-independent hash, so the default seed of a test never changes.
std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char ch : s) {
    h ^= static_cast<unsigned char>(ch);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string current_test_name() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  if (info == nullptr) return "<outside a test>";
  return std::string(info->test_suite_name()) + "." + info->name();
}

// State of the announcement: the test that last asked for a seed, and how many generators it
// has made (each gets its own stream).
struct SeedState {
  std::string test;
  std::uint64_t seed = 0;
  std::uint64_t generators = 0;
};

SeedState& seed_state() {
  static SeedState state;
  return state;
}

}  // namespace

std::uint64_t test_seed() {
  SeedState& st = seed_state();
  const std::string name = current_test_name();
  if (name == st.test) return st.seed;
  st.test = name;
  st.generators = 0;
  const char* env = std::getenv("SKINMESH_TEST_SEED");
  bool from_env = false;
  if (env != nullptr && *env != '\0') {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(env, &end, 0);
    if (end != env && *end == '\0') {
      st.seed = v;
      from_env = true;
    } else {
      std::cerr << "SKINMESH_TEST_SEED='" << env << "' is not an integer; ignored\n";
    }
  }
  if (!from_env) st.seed = fnv1a(name);
  std::cerr << "[   seed   ] " << name << " seed=" << st.seed
            << (from_env ? " (from SKINMESH_TEST_SEED)" : " (override with SKINMESH_TEST_SEED)")
            << '\n';
  if (::testing::UnitTest::GetInstance()->current_test_info() != nullptr) {
    ::testing::Test::RecordProperty("seed", std::to_string(st.seed));
  }
  return st.seed;
}

Rng::Rng() : seed_(0), engine_() {
  const std::uint64_t base = test_seed();
  SeedState& st = seed_state();
  seed_ = base + st.generators;
  ++st.generators;
  engine_.seed(seed_);
}

double Rng::unit() { return std::ldexp(static_cast<double>(engine_() >> 11), -53); }

double Rng::uniform(double lo, double hi) {
  const double x = lo + (hi - lo) * unit();
  return x < hi ? x : lo;  // guard the rounding of lo + (hi - lo) * u up to hi
}

std::int64_t Rng::uniform_int(std::int64_t lo, std::int64_t hi) {
  const std::uint64_t span = static_cast<std::uint64_t>(hi) - static_cast<std::uint64_t>(lo);
  if (span == std::numeric_limits<std::uint64_t>::max())
    return static_cast<std::int64_t>(engine_());
  const std::uint64_t n = span + 1;
  // Rejection sampling: accept only below the largest multiple of n, so every value is
  // equally likely.
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t r = engine_();
  while (r >= limit) r = engine_();
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(lo) + r % n);
}

std::size_t Rng::index(std::size_t n) {
  return static_cast<std::size_t>(uniform_int(std::int64_t{0}, static_cast<std::int64_t>(n) - 1));
}

// ---- scalars -------------------------------------------------------------------------------

double nudge_ulps(double x, int k) {
  const double towards =
      k > 0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
  for (int i = 0; i < std::abs(k); ++i) x = std::nextafter(x, towards);
  return x;
}

Point3 nudge_ulps(Rng& rng, const Point3& p, int max_ulps) {
  return {nudge_ulps(p.x, rng.uniform_int(-max_ulps, max_ulps)),
          nudge_ulps(p.y, rng.uniform_int(-max_ulps, max_ulps)),
          nudge_ulps(p.z, rng.uniform_int(-max_ulps, max_ulps))};
}

double random_power_of_two(Rng& rng, int min_exp, int max_exp) {
  return std::ldexp(1.0, rng.uniform_int(min_exp, max_exp));
}

double wide_double(Rng& rng, int min_exp10, int max_exp10) {
  const double m = rng.uniform(1.0, 10.0);
  const double v = m * std::pow(10.0, rng.uniform_int(min_exp10, max_exp10));
  return rng.coin() ? v : -v;
}

// ---- points --------------------------------------------------------------------------------

Point3 uniform_point(Rng& rng, double lo, double hi) {
  const double x = rng.uniform(lo, hi);
  const double y = rng.uniform(lo, hi);
  const double z = rng.uniform(lo, hi);
  return {x, y, z};
}

WeightedPoint uniform_weighted(Rng& rng, double lo, double hi, double w_lo, double w_hi) {
  const Point3 p = uniform_point(rng, lo, hi);
  return {p, rng.uniform(w_lo, w_hi)};
}

Vec3 int_vec(Rng& rng, int lim) {
  const double x = rng.uniform_int(-lim, lim);
  const double y = rng.uniform_int(-lim, lim);
  const double z = rng.uniform_int(-lim, lim);
  return {x, y, z};
}

Point3 int_point(Rng& rng, int lim) { return Point3{} + int_vec(rng, lim); }

Point3 grid_point(Rng& rng, int n, double spacing, const Point3& origin) {
  const double x = origin.x + spacing * rng.uniform_int(0, n - 1);
  const double y = origin.y + spacing * rng.uniform_int(0, n - 1);
  const double z = origin.z + spacing * rng.uniform_int(0, n - 1);
  return {x, y, z};
}

Point3 nudged_grid_point(Rng& rng, int n, double spacing, int max_ulps, const Point3& origin) {
  return nudge_ulps(rng, grid_point(rng, n, spacing, origin), max_ulps);
}

Point3 wide_point(Rng& rng, int min_exp10, int max_exp10) {
  const double x = wide_double(rng, min_exp10, max_exp10);
  const double y = wide_double(rng, min_exp10, max_exp10);
  const double z = wide_double(rng, min_exp10, max_exp10);
  return {x, y, z};
}

double wide_weight(Rng& rng, int min_exp10, int max_exp10) {
  if (rng.coin(0.1)) return 0.0;
  return wide_double(rng, 2 * min_exp10, 2 * max_exp10);
}

// ---- exact rational points on the unit sphere ------------------------------------------------

RationalSpherePoint rational_sphere_point(Rng& rng, int max_param) {
  const std::int64_t a = rng.uniform_int(-max_param, max_param);
  const std::int64_t b = rng.uniform_int(-max_param, max_param);
  const std::int64_t c = rng.uniform_int(1, max_param);
  RationalSpherePoint r{2 * a * c, 2 * b * c, a * a + b * b - c * c, a * a + b * b + c * c};
  // The projection misses a neighbourhood of one pole; random axis order and signs spread the
  // points over the whole sphere.
  if (rng.coin()) std::swap(r.x, r.z);
  if (rng.coin()) std::swap(r.y, r.z);
  if (rng.coin()) r.x = -r.x;
  if (rng.coin()) r.y = -r.y;
  if (rng.coin()) r.z = -r.z;
  return r;
}

Point3 near_sphere_point(Rng& rng, const Point3& centre, double radius, int max_param) {
  const RationalSpherePoint r = rational_sphere_point(rng, max_param);
  const double d = static_cast<double>(r.d);
  return {centre.x + radius * (static_cast<double>(r.x) / d),
          centre.y + radius * (static_cast<double>(r.y) / d),
          centre.z + radius * (static_cast<double>(r.z) / d)};
}

std::vector<Point3> lattice_sphere_points(std::int64_t r2) {
  std::vector<Point3> out;
  std::int64_t r = 0;
  while ((r + 1) * (r + 1) <= r2) ++r;
  for (std::int64_t x = -r; x <= r; ++x) {
    for (std::int64_t y = -r; y <= r; ++y) {
      const std::int64_t rest = r2 - x * x - y * y;
      if (rest < 0) continue;
      std::int64_t z = 0;
      while ((z + 1) * (z + 1) <= rest) ++z;
      if (z * z != rest) continue;
      out.push_back({static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)});
      if (z != 0) {
        out.push_back({static_cast<double>(x), static_cast<double>(y), static_cast<double>(-z)});
      }
    }
  }
  return out;
}

std::vector<Point3> lattice_circle_points(std::int64_t r2) {
  std::vector<Point3> out;
  for (const Point3& p : lattice_sphere_points(r2)) {
    if (p.z == 0.0) out.push_back(p);
  }
  return out;
}

// ---- co-orthogonal weighted points ---------------------------------------------------------

WeightedPoint near_orthogonal(const Point3& p, const Point3& z, double big_w) {
  return {p, squared_distance(p, z) - big_w};
}

// ---- nearly coplanar / collinear -----------------------------------------------------------

Point3 affine_combination(const Point3& a, const Point3& b, const Point3& c, double s, double t) {
  return {a.x + s * (b.x - a.x) + t * (c.x - a.x), a.y + s * (b.y - a.y) + t * (c.y - a.y),
          a.z + s * (b.z - a.z) + t * (c.z - a.z)};
}

Point3 affine_combination(const Point3& a, const Point3& b, double s) {
  return {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), a.z + s * (b.z - a.z)};
}

// ---- whole predicate inputs, by family ------------------------------------------------------

std::string_view name(Family f) {
  switch (f) {
    case Family::kUniform:
      return "uniform";
    case Family::kGridNudged:
      return "grid_nudged";
    case Family::kNearDegenerate:
      return "near_degenerate";
    case Family::kNearDegenerateScaled:
      return "near_degenerate_scaled";
    case Family::kNearDegenerateTranslated:
      return "near_degenerate_translated";
    case Family::kWideExponents:
      return "wide_exponents";
    case Family::kExactlyDegenerate:
      return "exactly_degenerate";
    case Family::kExactlyDegenerateScaled:
      return "exactly_degenerate_scaled";
    case Family::kExtremeExponents:
      return "extreme_exponents";
  }
  return "?";
}

std::string hex(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", x);
  return buf;
}

// Built with snprintf and append (not "(" + std::string), which GCC 12 at -O3 misreports
// under -Wrestrict.
std::string hex(const Point3& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%a, %a, %a)", p.x, p.y, p.z);
  return buf;
}

std::string hex(const WeightedPoint& q) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "(%a, %a, %a; w=%a)", q.p.x, q.p.y, q.p.z, q.w);
  return buf;
}

std::string describe(const Input& in, std::size_t n, bool weights) {
  std::string s;
  for (std::size_t i = 0; i < n && i < in.x.size(); ++i) {
    s.push_back(static_cast<char>('a' + i));
    s.push_back('=');
    s.append(weights ? hex(in.x[i]) : hex(in.x[i].p));
    s.push_back(' ');
  }
  s.append("axis=");
  s.append(std::to_string(static_cast<int>(in.axis)));
  return s;
}

void scale_input(Input& in, double s) {
  for (WeightedPoint& q : in.x) {
    q.p = {q.p.x * s, q.p.y * s, q.p.z * s};
    q.w = q.w * (s * s);
  }
}

namespace {

using kernel::PredicateId;

bool is_weighted(PredicateId p) {
  return p != PredicateId::kOrient2d && p != PredicateId::kOrient3d && p != PredicateId::kInsphere;
}

Vec3 uniform_vec(Rng& rng, double lim) {
  const Point3 q = uniform_point(rng, -lim, lim);
  return {q.x, q.y, q.z};
}

Vec3 nonzero_int_vec(Rng& rng, int lim) {
  Vec3 v = int_vec(rng, lim);
  while (v == Vec3{}) v = int_vec(rng, lim);
  return v;
}

void set_coordinate(Point3& p, kernel::Axis axis, double v) {
  switch (axis) {
    case kernel::Axis::kX:
      p.x = v;
      break;
    case kernel::Axis::kY:
      p.y = v;
      break;
    case kernel::Axis::kZ:
      p.z = v;
      break;
  }
}

kernel::Axis random_axis(Rng& rng) { return static_cast<kernel::Axis>(rng.uniform_int(0, 2)); }

// Shuffle the first n points, so the special one (the affine combination, the query) is not
// always in the same argument position.
void shuffle_points(Input& in, std::size_t n, Rng& rng) {
  rng.shuffle(std::span<WeightedPoint>(in.x.data(), n));
}

// A sphere (z, W) with z at unit scale; W may be negative (an imaginary orthosphere).
struct Ortho {
  Point3 z;
  double w;
};

Input uniform_input(PredicateId p, Rng& rng) {
  Input in;
  in.axis = random_axis(rng);
  const double l = random_power_of_two(rng, -8, 8);
  const Point3 origin = rng.coin() ? Point3{} : uniform_point(rng, -4 * l, 4 * l);
  const bool nonnegative = rng.coin();
  for (WeightedPoint& q : in.x) {
    q.p = origin + l * uniform_vec(rng, 1.0);
    q.w = nonnegative ? rng.uniform(0.0, l * l) : rng.uniform(-l * l, l * l);
  }
  (void)p;
  return in;
}

Input grid_input(PredicateId p, Rng& rng) {
  Input in;
  in.axis = random_axis(rng);
  const double h = random_power_of_two(rng, -3, 3);
  const Point3 origin{h * rng.uniform_int(-4, 4), h * rng.uniform_int(-4, 4),
                      h * rng.uniform_int(-4, 4)};
  for (WeightedPoint& q : in.x) {
    q.p = grid_point(rng, 3, h, origin);
    if (rng.coin(0.8)) q.p = nudge_ulps(rng, q.p, 4);
    // Few distinct weights (so equal weights, hence exact co-orthogonality before nudging, are
    // common); the weight is nudged as well.
    q.w = 0.25 * h * h * rng.uniform_int(-2, 6);
    if (is_weighted(p) && rng.coin(0.7)) q.w = nudge_ulps(q.w, rng.uniform_int(-4, 4));
  }
  return in;
}

// Points of the plane through `origin` spanned by u, v, or of the line through it along u.
Point3 in_plane(Rng& rng, const Point3& origin, const Vec3& u, const Vec3& v) {
  const double s = rng.uniform(-1.5, 1.5);
  const double t = rng.uniform(-1.5, 1.5);
  return origin + (s * u + t * v);
}
Point3 on_line(Rng& rng, const Point3& origin, const Vec3& u) {
  return origin + rng.uniform(-1.5, 1.5) * u;
}

Input near_degenerate_input(PredicateId p, Rng& rng) {
  Input in;
  in.axis = random_axis(rng);
  auto& x = in.x;
  const Ortho o{uniform_point(rng, -1, 1), rng.uniform(-1.0, 1.0)};
  const auto orthogonal = [&](const Point3& q, double big_w) {
    return near_orthogonal(q, o.z, big_w);
  };
  switch (p) {
    case PredicateId::kOrient2d: {
      x[0].p = uniform_point(rng, -1, 1);
      x[1].p = uniform_point(rng, -1, 1);
      x[2].p = affine_combination(x[0].p, x[1].p, rng.uniform(-1.5, 2.5));
      // Collinear in 3D, or only in the projection (the dropped coordinate is free).
      if (rng.coin()) set_coordinate(x[2].p, in.axis, rng.uniform(-1, 1));
      shuffle_points(in, 3, rng);
      break;
    }
    case PredicateId::kOrient3d: {
      for (std::size_t i = 0; i < 3; ++i) x[i].p = uniform_point(rng, -1, 1);
      x[3].p = affine_combination(x[0].p, x[1].p, x[2].p, rng.uniform(-1, 2), rng.uniform(-1, 2));
      shuffle_points(in, 4, rng);
      break;
    }
    case PredicateId::kInsphere: {
      const double r = rng.uniform(0.25, 2.0);
      for (WeightedPoint& q : x) q.p = near_sphere_point(rng, o.z, r);
      break;
    }
    case PredicateId::kPowerTest5: {
      for (WeightedPoint& q : x) q = orthogonal(o.z + uniform_vec(rng, 2.0), o.w);
      break;
    }
    case PredicateId::kPowerTest4: {
      const Vec3 u = uniform_vec(rng, 1.0);
      const Vec3 v = uniform_vec(rng, 1.0);
      for (std::size_t i = 0; i < 3; ++i) x[i] = orthogonal(in_plane(rng, o.z, u, v), o.w);
      x[3] = orthogonal(rng.coin() ? o.z + uniform_vec(rng, 2.0) : in_plane(rng, o.z, u, v), o.w);
      break;
    }
    case PredicateId::kPowerTest3: {
      const Vec3 u = uniform_vec(rng, 1.0);
      for (std::size_t i = 0; i < 2; ++i) x[i] = orthogonal(on_line(rng, o.z, u), o.w);
      x[2] = orthogonal(rng.coin() ? o.z + uniform_vec(rng, 2.0) : on_line(rng, o.z, u), o.w);
      break;
    }
    case PredicateId::kPowerTest2: {
      x[0] = uniform_weighted(rng, -1, 1, -1, 1);
      x[1].p = uniform_point(rng, -1, 1);
      // power_test(a, b) = -sign(|z_a - z_b|^2 + w_a - w_b) is not symmetric: b gets the
      // weight that makes it (nearly) zero.
      x[1].w = squared_distance(x[0].p, x[1].p) + x[0].w;
      break;
    }
    case PredicateId::kOrthoWeight2: {
      const Vec3 u = uniform_vec(rng, 1.0);
      for (std::size_t i = 0; i < 2; ++i) x[i] = orthogonal(on_line(rng, o.z, u), 0.0);
      break;
    }
    case PredicateId::kOrthoWeight3: {
      const Vec3 u = uniform_vec(rng, 1.0);
      const Vec3 v = uniform_vec(rng, 1.0);
      for (std::size_t i = 0; i < 3; ++i) x[i] = orthogonal(in_plane(rng, o.z, u, v), 0.0);
      break;
    }
    case PredicateId::kOrthoWeight4: {
      for (std::size_t i = 0; i < 4; ++i) x[i] = orthogonal(o.z + uniform_vec(rng, 2.0), 0.0);
      break;
    }
    default:
      break;
  }
  return in;
}

// Integer data on which the predicate's exact value is zero (before any scaling).
Input exactly_degenerate_input(PredicateId p, Rng& rng) {
  Input in;
  in.axis = random_axis(rng);
  auto& x = in.x;
  const Point3 z = int_point(rng, 1 << 10);
  const double big_w = rng.uniform_int(-(1 << 20), 1 << 20);
  // |p - z|^2 - W with integer data below 2^25: exact in double.
  const auto orthogonal = [&](const Point3& q, double w_x) {
    return WeightedPoint{q, squared_distance(q, z) - w_x};
  };
  const auto lattice = [&](const Point3& origin, const Vec3& u, int lim) {
    return origin + static_cast<double>(rng.uniform_int(-lim, lim)) * u;
  };
  const auto lattice2 = [&](const Point3& origin, const Vec3& u, const Vec3& v, int lim) {
    return origin + (static_cast<double>(rng.uniform_int(-lim, lim)) * u +
                     static_cast<double>(rng.uniform_int(-lim, lim)) * v);
  };
  switch (p) {
    case PredicateId::kOrient2d: {
      const Point3 a = int_point(rng, 1 << 20);
      const Vec3 u = nonzero_int_vec(rng, 1 << 16);
      for (std::size_t i = 0; i < 3; ++i) x[i].p = lattice(a, u, 8);
      if (rng.coin())
        set_coordinate(x[rng.index(3)].p, in.axis, rng.uniform_int(-(1 << 20), 1 << 20));
      break;
    }
    case PredicateId::kOrient3d: {
      const Point3 a = int_point(rng, 1 << 20);
      const Vec3 u = nonzero_int_vec(rng, 1 << 12);
      const Vec3 v = nonzero_int_vec(rng, 1 << 12);
      for (std::size_t i = 0; i < 4; ++i) x[i].p = lattice2(a, u, v, 8);
      break;
    }
    case PredicateId::kInsphere: {
      static const std::array<std::vector<Point3>, 4> spheres = {
          lattice_sphere_points(81), lattice_sphere_points(325), lattice_sphere_points(675),
          lattice_sphere_points(4225)};
      const std::vector<Point3>& s = spheres[rng.index(spheres.size())];
      const double m = rng.uniform_int(1, 64);
      std::array<std::size_t, 5> pick{};
      for (std::size_t i = 0; i < 5; ++i) {
        bool fresh = false;
        while (!fresh) {
          pick[i] = rng.index(s.size());
          fresh = true;
          for (std::size_t j = 0; j < i; ++j) fresh = fresh && pick[j] != pick[i];
        }
        const Point3& q = s[pick[i]];
        x[i].p = z + Vec3{m * q.x, m * q.y, m * q.z};
      }
      break;
    }
    case PredicateId::kPowerTest5: {
      for (WeightedPoint& q : x) q = orthogonal(z + int_vec(rng, 1 << 10), big_w);
      break;
    }
    case PredicateId::kPowerTest4: {
      const Vec3 u = nonzero_int_vec(rng, 1 << 6);
      const Vec3 v = nonzero_int_vec(rng, 1 << 6);
      for (std::size_t i = 0; i < 3; ++i) x[i] = orthogonal(lattice2(z, u, v, 16), big_w);
      x[3] = orthogonal(rng.coin() ? z + int_vec(rng, 1 << 10) : lattice2(z, u, v, 16), big_w);
      break;
    }
    case PredicateId::kPowerTest3: {
      const Vec3 u = nonzero_int_vec(rng, 1 << 6);
      for (std::size_t i = 0; i < 2; ++i) x[i] = orthogonal(lattice(z, u, 16), big_w);
      x[2] = orthogonal(rng.coin() ? z + int_vec(rng, 1 << 10) : lattice(z, u, 16), big_w);
      break;
    }
    case PredicateId::kPowerTest2: {
      x[0] = {int_point(rng, 1 << 10), static_cast<double>(rng.uniform_int(-(1 << 20), 1 << 20))};
      x[1].p = x[0].p + int_vec(rng, 1 << 10);
      // power_test(a, b) = -sign(|z_a - z_b|^2 + w_a - w_b) is not symmetric: b gets the
      // weight that makes it (nearly) zero.
      x[1].w = squared_distance(x[0].p, x[1].p) + x[0].w;
      break;
    }
    case PredicateId::kOrthoWeight2: {
      const Vec3 u = nonzero_int_vec(rng, 1 << 6);
      x[0] = orthogonal(lattice(z, u, 16), 0.0);
      do {
        x[1] = orthogonal(lattice(z, u, 16), 0.0);
      } while (x[1].p == x[0].p);
      break;
    }
    case PredicateId::kOrthoWeight3: {
      const Vec3 u = nonzero_int_vec(rng, 1 << 6);
      const Vec3 v = nonzero_int_vec(rng, 1 << 6);
      for (std::size_t i = 0; i < 3; ++i) x[i] = orthogonal(lattice2(z, u, v, 16), 0.0);
      break;
    }
    case PredicateId::kOrthoWeight4: {
      for (std::size_t i = 0; i < 4; ++i) x[i] = orthogonal(z + int_vec(rng, 1 << 10), 0.0);
      break;
    }
    default:
      break;
  }
  return in;
}

Input extreme_input(PredicateId p, Rng& rng) {
  Input in;
  in.axis = random_axis(rng);
  const int mode = rng.uniform_int(0, 3);
  const auto subnormal = [&] {
    const double v = std::ldexp(static_cast<double>(rng.uniform_int(1, 1 << 20)), -1074);
    return rng.coin() ? v : -v;
  };
  switch (mode) {
    case 0:  // huge: squares overflow
      for (WeightedPoint& q : in.x) {
        q.p = wide_point(rng, 195, 205);
        q.w = rng.coin(0.3) ? 0.0 : wide_double(rng, 295, 305);
      }
      break;
    case 1:  // tiny: squares underflow; some subnormal coordinates and weights
      for (WeightedPoint& q : in.x) {
        q.p = wide_point(rng, -205, -195);
        if (rng.coin(0.2)) q.p.x = subnormal();
        q.w = rng.coin(0.3) ? 0.0 : (rng.coin(0.3) ? subnormal() : wide_double(rng, -305, -295));
      }
      break;
    case 2:  // 1 and 1e-200 in one call
      for (WeightedPoint& q : in.x) {
        const double x = rng.coin() ? rng.uniform(-1, 1) : wide_double(rng, -205, -195);
        const double y = rng.coin() ? rng.uniform(-1, 1) : wide_double(rng, -205, -195);
        const double z = rng.coin() ? rng.uniform(-1, 1) : wide_double(rng, -205, -195);
        q.p = {x, y, z};
        const int k = rng.uniform_int(0, 2);
        q.w = k == 0 ? 0.0 : (k == 1 ? rng.uniform(0, 1) : wide_double(rng, -205, -195));
      }
      break;
    default: {  // exactly degenerate integers times 2^+-650 (2^+-400 when weights scale too)
      in = exactly_degenerate_input(p, rng);
      const int e = is_weighted(p) ? 400 : 650;
      scale_input(in, std::ldexp(1.0, rng.coin() ? e : -e));
      break;
    }
  }
  return in;
}

}  // namespace

Input make_input(PredicateId p, Family f, Rng& rng) {
  switch (f) {
    case Family::kUniform:
      return uniform_input(p, rng);
    case Family::kGridNudged:
      return grid_input(p, rng);
    case Family::kNearDegenerate:
      return near_degenerate_input(p, rng);
    case Family::kNearDegenerateScaled: {
      Input in = near_degenerate_input(p, rng);
      scale_input(in, random_power_of_two(rng, -100, 100));
      return in;
    }
    case Family::kNearDegenerateTranslated: {
      Input in = near_degenerate_input(p, rng);
      const Vec3 t = std::pow(10.0, rng.uniform_int(1, 12)) * uniform_vec(rng, 1.0);
      for (WeightedPoint& q : in.x) q.p = q.p + t;
      return in;
    }
    case Family::kWideExponents: {
      Input in;
      in.axis = random_axis(rng);
      for (WeightedPoint& q : in.x) q = {wide_point(rng), wide_weight(rng)};
      return in;
    }
    case Family::kExactlyDegenerate:
      return exactly_degenerate_input(p, rng);
    case Family::kExactlyDegenerateScaled: {
      Input in = exactly_degenerate_input(p, rng);
      scale_input(in, random_power_of_two(rng, -250, 250));
      return in;
    }
    case Family::kExtremeExponents:
      return extreme_input(p, rng);
  }
  return {};
}

std::string random_bytes(Rng& rng, std::size_t max_len) {
  std::string s(rng.bits() % (max_len + 1), '\0');
  for (char& c : s) c = static_cast<char>(rng.bits() & 0xff);
  return s;
}

std::string mutated(Rng& rng, std::string s, std::string_view alphabet, int max_edits) {
  const int edits = 1 + static_cast<int>(rng.bits() % static_cast<std::uint64_t>(max_edits));
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = rng.bits() % (s.size() + 1);
    const char c = alphabet[rng.bits() % alphabet.size()];
    switch (rng.bits() % 3) {
      case 0:
        s.insert(s.begin() + static_cast<std::ptrdiff_t>(at), c);
        break;
      case 1:
        if (at < s.size()) s[at] = c;
        break;
      default:
        if (at < s.size()) s.erase(at, 1 + rng.bits() % 4);
        break;
    }
  }
  return s;
}

}  // namespace skinmesh::test
