// SPDX-License-Identifier: MIT
// Cost per call of the staged predicates, on random and on near-degenerate input, beside the
// plain double evaluation of the same polynomial, with the share of calls each stage decided.
//
//   build/release/bench/bench_predicates                      all benchmarks
//   build/release/bench/bench_predicates --benchmark_filter=orient3d
//   build/release/bench/bench_predicates --benchmark_filter='cospherical|coorthogonal'
//                                        (the expansion stage of the lifted determinants)
//
// Counters: ns_per_call; filter, expansion, exact, perturbed = share of calls decided by that
// stage (from a separate counting pass over the same inputs, so the timed loop counts nothing
// when SKINMESH_PREDICATE_COUNTERS is OFF, the default).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "skinmesh/kernel/detail/stage_access.hpp"
#include "skinmesh/kernel/predicate_stats.hpp"
#include "skinmesh/kernel/predicates.hpp"

namespace {

using skinmesh::Point3;
using skinmesh::Sign;
using skinmesh::WeightedPoint;
namespace k = skinmesh::kernel;

constexpr std::size_t kTuples = 4096;  // inputs per iteration: fits in L2 with room to spare

enum class Input { kRandom, kNearDegenerate };

// kRandom: centres uniform in the unit cube, radii uniform in [0.05, 0.25] (weights r^2).
// kNearDegenerate: centres on the integer grid {1..4}^3 (so most 4- and 5-tuples are coplanar
// or co-spherical) moved by up to 3 ulps per coordinate, equal weights 1 moved by up to 3 ulps.
std::vector<WeightedPoint> make_points(Input kind, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<WeightedPoint> pts(n);
  std::uniform_real_distribution<double> unit(0.0, 1.0), radius(0.05, 0.25);
  std::uniform_int_distribution<int> grid(1, 4), nudge(-3, 3);
  auto nudged = [&](double x) {
    for (int s = nudge(rng); s != 0; s += (s > 0 ? -1 : 1)) {
      x = std::nextafter(x, s > 0 ? INFINITY : -INFINITY);
    }
    return x;
  };
  for (auto& p : pts) {
    if (kind == Input::kRandom) {
      p.p = {unit(rng), unit(rng), unit(rng)};
      p.w = radius(rng) * radius(rng);
    } else {
      p.p = {nudged(grid(rng)), nudged(grid(rng)), nudged(grid(rng))};
      p.w = nudged(1.0);
    }
  }
  return pts;
}

template <std::size_t n>
std::vector<std::array<WeightedPoint, n>> make_tuples(Input kind) {
  const auto pts = make_points(kind, kTuples * n, kind == Input::kRandom ? 1 : 2);
  std::vector<std::array<WeightedPoint, n>> t(kTuples);
  for (std::size_t i = 0; i < kTuples; ++i) {
    for (std::size_t j = 0; j < n; ++j) t[i][j] = pts[i * n + j];
  }
  return t;
}

void report_stages(benchmark::State& state, k::PredicateId id) {
  const auto& c = k::predicate_counters();
  const double total = static_cast<double>(c.total(id));
  if (total == 0) return;
  for (int s = 0; s < k::kStageCount; ++s) {
    const auto stage = static_cast<k::Stage>(s);
    state.counters[std::string(k::name(stage))] = static_cast<double>(c(id, stage)) / total;
  }
}

void per_call(benchmark::State& state) {
  state.counters["ns_per_call"] = benchmark::Counter(
      static_cast<double>(kTuples),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// The surface mesher's hard case for the lifted 4x4 determinant: five points of one sphere
// patch, each computed from an exact rational point of the unit sphere (the inverse
// stereographic projection of (a/c, b/c)) and rounded to double, so co-spherical up to
// rounding: the filter cannot decide them and the expansion stage does.
//   kFar:    small spheres (radius 0.5 .. 2) with centres in [10, 50]^3, like atoms of a
//            molecule away from the origin: every coordinate difference is exact in double
//            (Sterbenz), the common case in the mesher.
//   kOrigin: spheres centred at the origin: coordinates straddle 0, so most tuples have some
//            coordinate difference that is not a double.
// With `weighted`, the points move off the sphere by random amounts and take the weights that
// make them orthogonal to it up to rounding (w = |p - z|^2 - R^2 in double): the 5-point power
// test is nearly zero.
enum class Sphere { kFar, kOrigin };

std::vector<std::array<WeightedPoint, 5>> make_cospherical_tuples(Sphere where, bool weighted) {
  std::mt19937_64 rng(where == Sphere::kFar ? 3 : 4);
  std::uniform_real_distribution<double> centre(10.0, 50.0), radius(0.5, 2.0), spread(0.5, 1.5);
  std::uniform_int_distribution<std::int64_t> param(-1000, 1000), positive(1, 1000);
  std::vector<std::array<WeightedPoint, 5>> t(kTuples);
  for (auto& tuple : t) {
    const Point3 z =
        where == Sphere::kFar ? Point3{centre(rng), centre(rng), centre(rng)} : Point3{0, 0, 0};
    const double r = radius(rng);
    for (auto& q : tuple) {
      const std::int64_t a = param(rng), b = param(rng), c = positive(rng);
      const double d = static_cast<double>(a * a + b * b + c * c);
      const double u[3] = {static_cast<double>(2 * a * c) / d, static_cast<double>(2 * b * c) / d,
                           static_cast<double>(a * a + b * b - c * c) / d};
      const double s = weighted ? r * spread(rng) : r;
      q.p = {z.x + s * u[0], z.y + s * u[1], z.z + s * u[2]};
      q.w = weighted ? skinmesh::squared_distance(q.p, z) - r * r : 0.0;
    }
  }
  return t;
}

// Exactly co-spherical (co-orthogonal) tuples: five distinct integer points of the sphere
// x^2 + y^2 + z^2 = 2210, times s (a 20-bit mantissa, so that s times an integer below 2^30 is
// exact) about an integer centre in [2^20, 2^21]^3: every coordinate and every difference is
// exact, the determinant is zero, and the expansion stage must evaluate it exactly (weights for
// the power test: all equal).
std::vector<std::array<WeightedPoint, 5>> make_exactly_cospherical_tuples() {
  std::vector<Point3> lattice;
  for (int x = -47; x <= 47; ++x) {
    for (int y = -47; y <= 47; ++y) {
      for (int z = -47; z <= 47; ++z) {
        if (x * x + y * y + z * z == 2210)
          lattice.push_back(
              {static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)});
      }
    }
  }
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::size_t> pick(0, lattice.size() - 1);
  std::uniform_int_distribution<int> offset(1 << 20, 1 << 21), mantissa(1 << 19, (1 << 20) - 1);
  std::vector<std::array<WeightedPoint, 5>> t(kTuples);
  for (auto& tuple : t) {
    const double s = std::ldexp(static_cast<double>(mantissa(rng)), -30);
    const double c[3] = {static_cast<double>(offset(rng)), static_cast<double>(offset(rng)),
                         static_cast<double>(offset(rng))};
    for (std::size_t i = 0; i < 5; ++i) {
      bool fresh = false;
      while (!fresh) {
        const Point3& q = lattice[pick(rng)];
        tuple[i].p = {s * (q.x + c[0]), s * (q.y + c[1]), s * (q.z + c[2])};
        fresh = true;
        for (std::size_t j = 0; j < i; ++j) fresh = fresh && !(tuple[j].p == tuple[i].p);
      }
      tuple[i].w = s * s;
    }
  }
  return t;
}

// One benchmark per (predicate, evaluation, input): `eval` maps a tuple to a Sign; `counted`
// is the same call through the counting instantiation, run once to report stage shares.
template <std::size_t n, class Eval, class Counted>
void run_tuples(benchmark::State& state, const std::vector<std::array<WeightedPoint, n>>& tuples,
                k::PredicateId id, Eval eval, Counted counted) {
  for (auto _ : state) {
    int acc = 0;
    for (const auto& t : tuples) acc += skinmesh::to_int(eval(t));
    benchmark::DoNotOptimize(acc);
  }
  per_call(state);
  k::reset_predicate_counters();
  for (const auto& t : tuples) benchmark::DoNotOptimize(counted(t));
  report_stages(state, id);
}

template <std::size_t n, class Eval, class Counted>
void run(benchmark::State& state, Input kind, k::PredicateId id, Eval eval, Counted counted) {
  run_tuples<n>(state, make_tuples<n>(kind), id, eval, counted);
}

// ---- orient3d -------------------------------------------------------------------------------
template <bool kCount>
Sign orient3d_t(const std::array<WeightedPoint, 4>& t) {
  return k::orient3d<kCount>(t[0].p, t[1].p, t[2].p, t[3].p);
}
Sign orient3d_plain_t(const std::array<WeightedPoint, 4>& t) {
  return k::detail::orient3d_plain(t[0].p, t[1].p, t[2].p, t[3].p);
}

// ---- insphere -------------------------------------------------------------------------------
template <bool kCount>
Sign insphere_t(const std::array<WeightedPoint, 5>& t) {
  return k::insphere<kCount>(t[0].p, t[1].p, t[2].p, t[3].p, t[4].p);
}
template <bool kCount>
Sign insphere_sos_t(const std::array<WeightedPoint, 5>& t) {
  return k::insphere_sos<kCount>(t[0].p, t[1].p, t[2].p, t[3].p, t[4].p, {0, 1, 2, 3, 4});
}
Sign insphere_plain_t(const std::array<WeightedPoint, 5>& t) {
  return k::detail::insphere_plain(t[0].p, t[1].p, t[2].p, t[3].p, t[4].p);
}

// ---- power tests ----------------------------------------------------------------------------
template <bool kCount>
Sign power5_t(const std::array<WeightedPoint, 5>& t) {
  return k::power_test<kCount>(t[0], t[1], t[2], t[3], t[4]);
}
template <bool kCount>
Sign power5_sos_t(const std::array<WeightedPoint, 5>& t) {
  return k::power_test_sos<kCount>(t[0], t[1], t[2], t[3], t[4], {0, 1, 2, 3, 4});
}
Sign power5_plain_t(const std::array<WeightedPoint, 5>& t) {
  return k::detail::power_test_plain(t[0], t[1], t[2], t[3], t[4]);
}
template <bool kCount>
Sign power4_t(const std::array<WeightedPoint, 4>& t) {
  return k::power_test<kCount>(t[0], t[1], t[2], t[3]);
}
template <bool kCount>
Sign power3_t(const std::array<WeightedPoint, 3>& t) {
  return k::power_test<kCount>(t[0], t[1], t[2]);
}
template <bool kCount>
Sign orient2d_t(const std::array<WeightedPoint, 3>& t) {
  return k::orient2d<kCount>(t[0].p, t[1].p, t[2].p, k::Axis::kZ);
}
template <bool kCount>
Sign ortho_weight3_t(const std::array<WeightedPoint, 3>& t) {
  return k::orthosphere_weight_sign<kCount>(t[0], t[1], t[2]);
}
template <bool kCount>
Sign ortho_weight4_t(const std::array<WeightedPoint, 4>& t) {
  return k::orthosphere_weight_sign<kCount>(t[0], t[1], t[2], t[3]);
}

#define SKINMESH_BENCH(label, n, id, eval, counted, input)   \
  void BM_##label(benchmark::State& state) {                 \
    run<n>(state, input, k::PredicateId::id, eval, counted); \
  }                                                          \
  BENCHMARK(BM_##label)

SKINMESH_BENCH(orient3d_plain_random, 4, kOrient3d, orient3d_plain_t, orient3d_t<true>,
               Input::kRandom);
SKINMESH_BENCH(orient3d_random, 4, kOrient3d, orient3d_t<false>, orient3d_t<true>, Input::kRandom);
SKINMESH_BENCH(orient3d_near_degenerate, 4, kOrient3d, orient3d_t<false>, orient3d_t<true>,
               Input::kNearDegenerate);
SKINMESH_BENCH(insphere_plain_random, 5, kInsphere, insphere_plain_t, insphere_t<true>,
               Input::kRandom);
SKINMESH_BENCH(insphere_random, 5, kInsphere, insphere_t<false>, insphere_t<true>, Input::kRandom);
SKINMESH_BENCH(insphere_near_degenerate, 5, kInsphere, insphere_t<false>, insphere_t<true>,
               Input::kNearDegenerate);
SKINMESH_BENCH(insphere_sos_near_degenerate, 5, kInsphere, insphere_sos_t<false>,
               insphere_sos_t<true>, Input::kNearDegenerate);
SKINMESH_BENCH(power_test_plain_random, 5, kPowerTest5, power5_plain_t, power5_t<true>,
               Input::kRandom);
SKINMESH_BENCH(power_test_random, 5, kPowerTest5, power5_t<false>, power5_t<true>, Input::kRandom);
SKINMESH_BENCH(power_test_near_degenerate, 5, kPowerTest5, power5_t<false>, power5_t<true>,
               Input::kNearDegenerate);
SKINMESH_BENCH(power_test_sos_near_degenerate, 5, kPowerTest5, power5_sos_t<false>,
               power5_sos_t<true>, Input::kNearDegenerate);
SKINMESH_BENCH(power_test4_random, 4, kPowerTest4, power4_t<false>, power4_t<true>, Input::kRandom);
SKINMESH_BENCH(power_test3_random, 3, kPowerTest3, power3_t<false>, power3_t<true>, Input::kRandom);
SKINMESH_BENCH(orient2d_random, 3, kOrient2d, orient2d_t<false>, orient2d_t<true>, Input::kRandom);
SKINMESH_BENCH(orthosphere_weight3_random, 3, kOrthoWeight3, ortho_weight3_t<false>,
               ortho_weight3_t<true>, Input::kRandom);
SKINMESH_BENCH(orthosphere_weight4_random, 4, kOrthoWeight4, ortho_weight4_t<false>,
               ortho_weight4_t<true>, Input::kRandom);

// ---- the expansion stage on co-spherical input ----------------------------------------------
// The whole predicate (filter, then expansions) and the expansion stage alone
// (detail::evaluate_stage), for insphere and the 5-point power test.
Sign insphere_expansion_t(const std::array<WeightedPoint, 5>& t) {
  return k::detail::evaluate_stage(k::PredicateId::kInsphere, k::Stage::kExpansion, t)
      .value_or(Sign::kZero);
}
Sign power5_expansion_t(const std::array<WeightedPoint, 5>& t) {
  return k::detail::evaluate_stage(k::PredicateId::kPowerTest5, k::Stage::kExpansion, t)
      .value_or(Sign::kZero);
}

#define SKINMESH_BENCH_SPHERE(label, id, eval, counted, where, weighted)                     \
  void BM_##label(benchmark::State& state) {                                                 \
    run_tuples<5>(state, make_cospherical_tuples(where, weighted), k::PredicateId::id, eval, \
                  counted);                                                                  \
  }                                                                                          \
  BENCHMARK(BM_##label)

SKINMESH_BENCH_SPHERE(insphere_cospherical_far, kInsphere, insphere_t<false>, insphere_t<true>,
                      Sphere::kFar, false);
SKINMESH_BENCH_SPHERE(insphere_expansion_stage_cospherical_far, kInsphere, insphere_expansion_t,
                      insphere_t<true>, Sphere::kFar, false);
SKINMESH_BENCH_SPHERE(insphere_cospherical_origin, kInsphere, insphere_t<false>, insphere_t<true>,
                      Sphere::kOrigin, false);
SKINMESH_BENCH_SPHERE(insphere_expansion_stage_cospherical_origin, kInsphere, insphere_expansion_t,
                      insphere_t<true>, Sphere::kOrigin, false);
SKINMESH_BENCH_SPHERE(power_test_coorthogonal_far, kPowerTest5, power5_t<false>, power5_t<true>,
                      Sphere::kFar, true);
SKINMESH_BENCH_SPHERE(power_test_expansion_stage_coorthogonal_far, kPowerTest5, power5_expansion_t,
                      power5_t<true>, Sphere::kFar, true);
SKINMESH_BENCH_SPHERE(power_test_coorthogonal_origin, kPowerTest5, power5_t<false>, power5_t<true>,
                      Sphere::kOrigin, true);

void BM_insphere_exactly_cospherical(benchmark::State& state) {
  run_tuples<5>(state, make_exactly_cospherical_tuples(), k::PredicateId::kInsphere,
                insphere_t<false>, insphere_t<true>);
}
BENCHMARK(BM_insphere_exactly_cospherical);
void BM_power_test_exactly_coorthogonal(benchmark::State& state) {
  run_tuples<5>(state, make_exactly_cospherical_tuples(), k::PredicateId::kPowerTest5,
                power5_t<false>, power5_t<true>);
}
BENCHMARK(BM_power_test_exactly_coorthogonal);

// Stage shares over a large random sample (1,048,576 calls each): the target is fewer than
// 1 in 10,000 calls leaving the filter. Reported as counters, timed loop is the counting pass.
template <std::size_t n, class Counted>
void stage_survey(benchmark::State& state, k::PredicateId id, Counted counted) {
  constexpr std::size_t kRounds = 256;
  for (auto _ : state) {
    k::reset_predicate_counters();
    for (std::size_t r = 0; r < kRounds; ++r) {
      const auto pts = make_points(Input::kRandom, kTuples * n, 1000 + r);
      for (std::size_t i = 0; i < kTuples; ++i) {
        std::array<WeightedPoint, n> t;
        for (std::size_t j = 0; j < n; ++j) t[j] = pts[i * n + j];
        benchmark::DoNotOptimize(counted(t));
      }
    }
  }
  const auto& c = k::predicate_counters();
  state.counters["calls"] = static_cast<double>(c.total(id));
  state.counters["left_filter"] = static_cast<double>(c.total(id) - c(id, k::Stage::kFilter));
}
void BM_survey_orient3d(benchmark::State& s) {
  stage_survey<4>(s, k::PredicateId::kOrient3d, orient3d_t<true>);
}
void BM_survey_insphere(benchmark::State& s) {
  stage_survey<5>(s, k::PredicateId::kInsphere, insphere_t<true>);
}
void BM_survey_power_test(benchmark::State& s) {
  stage_survey<5>(s, k::PredicateId::kPowerTest5, power5_t<true>);
}
BENCHMARK(BM_survey_orient3d)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_survey_insphere)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_survey_power_test)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
