// SPDX-License-Identifier: MIT
// Cost per call of the staged predicates, on random and on near-degenerate input, beside the
// plain double evaluation of the same polynomial, with the share of calls each stage decided.
//
//   build/release/bench/bench_predicates                      all benchmarks
//   build/release/bench/bench_predicates --benchmark_filter=orient3d
//
// Counters: ns_per_call; filter, expansion, exact, perturbed = share of calls decided by that
// stage (from a separate counting pass over the same inputs, so the timed loop counts nothing
// when SKINMESH_PREDICATE_COUNTERS is OFF, the default).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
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

// One benchmark per (predicate, evaluation, input): `eval` maps a tuple to a Sign; `counted`
// is the same call through the counting instantiation, run once to report stage shares.
template <std::size_t n, class Eval, class Counted>
void run(benchmark::State& state, Input kind, k::PredicateId id, Eval eval, Counted counted) {
  const auto tuples = make_tuples<n>(kind);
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
