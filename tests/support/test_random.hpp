// SPDX-License-Identifier: MIT
// Seeded random inputs for the kernel tests, in the families that are known to break
// geometric code (docs/design.md §7): uniform boxes, coarse grids nudged by a few ulps, nearly
// co-spherical and nearly co-orthogonal sets, nearly coplanar and collinear sets, and
// coordinates whose exponents span 1e-30 .. 1e+30 within one call.
//
// Reproducibility: every test's generator is seeded from a hash of the test's full name, or from
// the environment variable SKINMESH_TEST_SEED when it is set. The seed is printed once per test
// (stderr and the gtest XML property "seed"), so a failure can be replayed with
//     SKINMESH_TEST_SEED=<seed> ./test_kernel --gtest_filter=<the test>
// The generator is std::mt19937_64 (its output sequence is fixed by the standard); the
// distributions are written out here rather than taken from <random>, whose distributions differ
// between standard libraries.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "skinmesh/kernel/predicate_stats.hpp"
#include "skinmesh/kernel/predicates.hpp"
#include "skinmesh/kernel/types.hpp"

namespace skinmesh::test {

// The seed of the running test (see the file comment). Announces it once per test.
std::uint64_t test_seed();

class Rng {
 public:
  // Seeded from test_seed(); the k-th generator made inside one test gets the stream
  // test_seed() + k, so two generators in one test never repeat each other.
  Rng();
  explicit Rng(std::uint64_t seed) : seed_(seed), engine_(seed) {}

  std::uint64_t seed() const { return seed_; }
  std::uint64_t bits() { return engine_(); }

  double unit();                                               // uniform in [0, 1), 53 random bits
  double uniform(double lo, double hi);                        // uniform in [lo, hi)
  std::int64_t uniform_int(std::int64_t lo, std::int64_t hi);  // uniform in [lo, hi], inclusive
  int uniform_int(int lo, int hi) {
    return static_cast<int>(
        uniform_int(static_cast<std::int64_t>(lo), static_cast<std::int64_t>(hi)));
  }
  std::size_t index(std::size_t n);  // uniform in [0, n), n > 0
  bool coin(double p_true = 0.5) { return unit() < p_true; }

  template <class T>
  void shuffle(std::span<T> v) {
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[index(i)]);
  }

 private:
  std::uint64_t seed_;
  std::mt19937_64 engine_;
};

// ---- scalars -------------------------------------------------------------------------------

// x moved by k ulps (k > 0 towards +inf, k < 0 towards -inf) with std::nextafter.
double nudge_ulps(double x, int k);
// Each coordinate moved by an independent k in [-max_ulps, max_ulps].
Point3 nudge_ulps(Rng& rng, const Point3& p, int max_ulps = 4);
// A random power of two 2^k, k uniform in [min_exp, max_exp].
double random_power_of_two(Rng& rng, int min_exp, int max_exp);
// sign * m * 10^k with m uniform in [1, 10) and k uniform in [min_exp10, max_exp10].
double wide_double(Rng& rng, int min_exp10 = -30, int max_exp10 = 30);

// ---- points --------------------------------------------------------------------------------

Point3 uniform_point(Rng& rng, double lo, double hi);
WeightedPoint uniform_weighted(Rng& rng, double lo, double hi, double w_lo, double w_hi);

// Integer coordinates, each uniform in [-lim, lim] (drawn in the order x, y, z).
Vec3 int_vec(Rng& rng, int lim);
Point3 int_point(Rng& rng, int lim);

// Integer grid point with coordinates in [0, n) times `spacing`, plus `origin`.
Point3 grid_point(Rng& rng, int n, double spacing, const Point3& origin = {});
// The same, then each coordinate nudged by up to max_ulps ulps.
Point3 nudged_grid_point(Rng& rng, int n, double spacing, int max_ulps = 4,
                         const Point3& origin = {});

// Every coordinate with its own exponent in [min_exp10, max_exp10] (so one point, and one
// call, mixes very different scales).
Point3 wide_point(Rng& rng, int min_exp10 = -30, int max_exp10 = 30);
// A weight of a size comparable to the squares of such coordinates (or zero, now and then).
double wide_weight(Rng& rng, int min_exp10 = -30, int max_exp10 = 30);

// ---- exact rational points on the unit sphere ------------------------------------------------

// (X, Y, Z, D) with X^2 + Y^2 + Z^2 = D^2 exactly: the inverse stereographic projection of the
// rational point (a/c, b/c), |a|, |b| <= max_param, 1 <= c <= max_param:
// (2ac, 2bc, a^2 + b^2 - c^2) / (a^2 + b^2 + c^2).
struct RationalSpherePoint {
  std::int64_t x, y, z, d;
};
RationalSpherePoint rational_sphere_point(Rng& rng, int max_param);

// A point of the sphere (centre, radius), computed from a rational sphere point and rounded to
// double (a few ulps off the sphere, so sets of them are nearly co-spherical).
Point3 near_sphere_point(Rng& rng, const Point3& centre, double radius, int max_param = 1000);

// All integer points with x^2 + y^2 + z^2 == r2 (exactly co-spherical).
std::vector<Point3> lattice_sphere_points(std::int64_t r2);
// All integer points (x, y) with x^2 + y^2 == r2, returned with z = 0.
std::vector<Point3> lattice_circle_points(std::int64_t r2);

// ---- co-orthogonal weighted points ---------------------------------------------------------

// The weighted point at p orthogonal to the sphere (z, W) up to rounding: w = |p - z|^2 - W
// evaluated in double. Sets of these are nearly co-orthogonal (the power tests nearly zero).
WeightedPoint near_orthogonal(const Point3& p, const Point3& z, double big_w);

// ---- nearly coplanar / collinear -----------------------------------------------------------

// a + s (b - a) + t (c - a), rounded by double arithmetic.
Point3 affine_combination(const Point3& a, const Point3& b, const Point3& c, double s, double t);
// a + s (b - a), rounded.
Point3 affine_combination(const Point3& a, const Point3& b, double s);

// ---- keys -----------------------------------------------------------------------------------

// N distinct perturbation keys in random order, drawn from [0, max_key].
template <std::size_t N>
std::array<kernel::PerturbationKey, N> distinct_keys(Rng& rng,
                                                     kernel::PerturbationKey max_key = 1000) {
  std::array<kernel::PerturbationKey, N> keys{};
  for (std::size_t i = 0; i < N; ++i) {
    bool fresh = false;
    while (!fresh) {
      keys[i] = static_cast<kernel::PerturbationKey>(
          rng.uniform_int(std::int64_t{0}, static_cast<std::int64_t>(max_key)));
      fresh = true;
      for (std::size_t j = 0; j < i; ++j) fresh = fresh && keys[j] != keys[i];
    }
  }
  return keys;
}

// ---- whole predicate inputs, by family ------------------------------------------------------

// The input families of the predicate tests. "Near-degenerate" is meant for the predicate the
// input is made for: nearly collinear projections for orient2d, nearly coplanar for orient3d,
// nearly co-spherical for insphere, nearly co-orthogonal for the power tests (with the centre of
// the orthosphere in the affine hull of the first k centres for the k+1-point tests), and a
// nearly zero orthosphere weight for orthosphere_weight_sign.
enum class Family {
  kUniform,               // uniform in a box of random size 2^k and offset
  kGridNudged,            // a 3x3x3 grid of spacing 2^k, coordinates and weights nudged <= 4 ulps
  kNearDegenerate,        // the predicate's own near-degeneracy, unit scale, rounded to double
  kNearDegenerateScaled,  // the same times 2^k, k in [-100, 100] (about 1e-30 .. 1e+30)
  kNearDegenerateTranslated,  // the same far from the origin (offsets up to 1e12): mixed scales
  kWideExponents,             // every coordinate with its own exponent in 1e-30 .. 1e+30
  kExactlyDegenerate,         // integer data (below 2^25) on which the exact value is zero
  kExactlyDegenerateScaled,   // the same times 2^k, k in [-250, 250]
  kExtremeExponents,          // 1e+-200, mixtures of 1e-200 and 1, subnormals (the exact stage)
};
std::string_view name(Family f);
inline constexpr std::array<Family, 5> kNearDegenerateFamilies = {
    Family::kGridNudged, Family::kNearDegenerate, Family::kNearDegenerateScaled,
    Family::kNearDegenerateTranslated, Family::kWideExponents};

// One input of a predicate: up to five weighted points in the argument order of the public
// function (unweighted predicates ignore the weights) and, for orient2d, the dropped axis
// (random). The shape follows kernel::PredicateId: kPowerTest3 / kPowerTest4 shapes also serve
// orthosphere_power_sign with 2 / 3 spheres. kLambda4 and kDot3 are not supported.
struct Input {
  std::array<WeightedPoint, 5> x{};
  kernel::Axis axis = kernel::Axis::kZ;
};
Input make_input(kernel::PredicateId p, Family f, Rng& rng);

// The first n points of an input as C99 hex floats (%a), exact and pasteable into a reproducer:
// "a=(x, y, z; w) b=..." (the weights only when `weights`), and the dropped axis for orient2d.
std::string describe(const Input& in, std::size_t n, bool weights = true);
std::string hex(double x);
std::string hex(const Point3& p);
std::string hex(const WeightedPoint& q);

// Coordinates times s, weights times s^2 (exact when s is a power of two and nothing under- or
// overflows): the predicates' signs are invariant under this scaling.
void scale_input(Input& in, double s);

// Fuzzing input for the readers: up to max_len random bytes, and a text mutated by up to
// max_edits random insertions, replacements and deletions drawn from `alphabet`.
std::string random_bytes(Rng& rng, std::size_t max_len);
std::string mutated(Rng& rng, std::string text, std::string_view alphabet, int max_edits);

}  // namespace skinmesh::test
