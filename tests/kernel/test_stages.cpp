// SPDX-License-Identifier: MIT
// Every stage of every staged predicate runs, and each stage on its own is right.
//
// predicates.hpp evaluates each predicate as filter -> expansion -> exact (-> perturbed for the
// _sos functions), and predicate_stats.hpp counts which stage decided each counted call. Here:
//   * every stage of every predicate is reached by some input: well-conditioned random input
//     stops at the filter, near-degenerate input in normal ranges needs the expansions, and
//     1e+-200 (or 1e-200 mixed with 1) needs GMP; the perturbed stage is reached by insphere_sos
//     and every power_test_sos on exactly degenerate input, and the helpers kLambda4 / kDot3
//     (the barycentric signs of the 4- and 3-point perturbations) are reached through them;
//   * detail::evaluate_stage: whenever a stage answers, it agrees with the oracle; the expansion
//     stage answers except for extreme exponents; the exact stage always answers;
//   * the counters: one cell per counted call, the one of the first stage that answers; nothing
//     counted by the default entry points unless SKINMESH_PREDICATE_COUNTERS is ON; per thread;
//   * the filter decides all but a tiny fraction of random calls (the rate is printed).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "skinmesh/kernel/detail/stage_access.hpp"
#include "skinmesh/kernel/predicate_stats.hpp"
#include "skinmesh/kernel/predicates.hpp"
#include "support/gmp_oracle.hpp"
#include "support/kernel_dispatch.hpp"
#include "support/report.hpp"
#include "support/test_random.hpp"

namespace skinmesh::test {
namespace {

using kernel::Axis;
using kernel::PredicateId;
using kernel::Stage;

std::uint64_t all_cells(const kernel::PredicateCounters& c) {
  std::uint64_t n = 0;
  for (const auto& row : c.calls) {
    for (const std::uint64_t v : row) n += v;
  }
  return n;
}

// Whether the expansion stage has no excuse to decline the input. An expansion evaluation of a
// polynomial of degree d in the coordinates (weights count as degree 2) forms products of up to
// d coordinate differences and their roundoff tails, as small as about (2^(e-53))^d for
// coordinates of exponent e, and as large as 2^(d e). With every non-zero coordinate of
// magnitude in [2^-E, 2^E], E = 900 / d - 53, and every non-zero weight in [2^-2E, 2^2E], both
// stay at least 2^100 inside the normal double range, so no expansion can under- or overflow.
// d is an upper bound on the degree of the natural formulation of each predicate: 2, 3, 5 for
// orient2d / orient3d / insphere and the 5-point power test 5; the smallest-orthosphere tests
// from the closed forms of constructions.hpp cleared of denominators: power_test with 4 points
// 6, with 3 points 4, with 2 points 2; orthosphere_weight_sign with 2, 3, 4 spheres 6, 10, 8.
// Outside this range (grid points nudged from 0 are subnormal; the families scaled by 2^+-250;
// the extreme family) the expansion stage may decline.
int degree_bound(PredicateId p) {
  switch (p) {
    case PredicateId::kOrient2d:
      return 2;
    case PredicateId::kOrient3d:
      return 3;
    case PredicateId::kInsphere:
      return 5;
    case PredicateId::kPowerTest5:
      return 5;
    case PredicateId::kPowerTest4:
      return 6;
    case PredicateId::kPowerTest3:
      return 4;
    case PredicateId::kPowerTest2:
      return 2;
    case PredicateId::kOrthoWeight2:
      return 6;
    case PredicateId::kOrthoWeight3:
      return 10;
    case PredicateId::kOrthoWeight4:
      return 8;
    default:
      break;
  }
  return 10;
}

bool moderate_exponents(const Input& in, const PredInfo& p) {
  const int e = 900 / degree_bound(p.id) - 53;
  const auto moderate = [](double v, int bound) {
    return v == 0.0 ||
           (std::fabs(v) >= std::ldexp(1.0, -bound) && std::fabs(v) <= std::ldexp(1.0, bound));
  };
  for (std::size_t i = 0; i < p.arity; ++i) {
    const WeightedPoint& q = in.x[i];
    if (!moderate(q.p.x, e) || !moderate(q.p.y, e) || !moderate(q.p.z, e)) return false;
    if (p.weighted && !moderate(q.w, 2 * e)) return false;
  }
  return true;
}

class StageReach : public ::testing::TestWithParam<PredInfo> {};

// Filter on well-conditioned random input; expansions on near-degenerate input in normal
// ranges (grids nudged by ulps, rounded near-degenerate sets, exactly degenerate integers);
// GMP on 1e+-200 and 1e-200 mixed with 1.
TEST_P(StageReach, FilterExpansionAndExactAreReached) {
  const PredInfo& p = GetParam();
  Rng rng;
  struct Target {
    Stage stage;
    std::array<Family, 3> families;
  };
  const std::array<Target, 3> targets = {{
      {Stage::kFilter, {Family::kUniform, Family::kUniform, Family::kUniform}},
      {Stage::kExpansion,
       {Family::kNearDegenerate, Family::kGridNudged, Family::kExactlyDegenerate}},
      {Stage::kExact,
       {Family::kExtremeExponents, Family::kExtremeExponents, Family::kExtremeExponents}},
  }};
  for (const Target& t : targets) {
    kernel::reset_predicate_counters();
    for (const Family f : t.families) {
      for (int i = 0; i < 300; ++i) {
        const auto [in, expected] = draw(p, f, rng);
        const Sign got = kernel_explicit<true>(p.pred, in);
        EXPECT_EQ(got, expected) << p.name << " " << describe(in, p.arity, p.weighted);
      }
    }
    const kernel::PredicateCounters& c = kernel::predicate_counters();
    std::fprintf(stderr, "  %-26s aiming at %-9s: filter %4llu expansion %4llu exact %4llu\n",
                 p.name, std::string(kernel::name(t.stage)).c_str(),
                 static_cast<unsigned long long>(c(p.id, Stage::kFilter)),
                 static_cast<unsigned long long>(c(p.id, Stage::kExpansion)),
                 static_cast<unsigned long long>(c(p.id, Stage::kExact)));
    EXPECT_GT(c(p.id, t.stage), 0U)
        << p.name << ": stage " << kernel::name(t.stage) << " never decided";
    EXPECT_EQ(c(p.id, Stage::kPerturbed), 0U) << "the exact predicates never perturb";
    EXPECT_EQ(c.total(p.id), 900U);
  }
}

class StageAlone : public ::testing::TestWithParam<PredInfo> {};

// Each stage alone (detail::evaluate_stage) against the oracle, on every family. Also: one
// counted call adds one to exactly one cell, the one of the first stage that answers.
TEST_P(StageAlone, EachStageAgreesWithTheOracle) {
  const PredInfo& p = GetParam();
  Rng rng;
  struct Quota {
    Family family;
    int count;
    bool expansion_must_answer;
  };
  // kExactlyDegenerateScaled reaches 2^+-250 (degree-5 terms far outside double), so there,
  // as for the extreme family, the expansion stage may decline; elsewhere it must answer on
  // inputs of moderate exponents (see moderate_exponents).
  const std::array<Quota, 9> quotas = {{{Family::kUniform, 1500, true},
                                        {Family::kGridNudged, 1500, true},
                                        {Family::kNearDegenerate, 1500, true},
                                        {Family::kNearDegenerateScaled, 800, true},
                                        {Family::kNearDegenerateTranslated, 500, true},
                                        {Family::kWideExponents, 800, true},
                                        {Family::kExactlyDegenerate, 800, true},
                                        {Family::kExactlyDegenerateScaled, 600, false},
                                        {Family::kExtremeExponents, 600, false}}};
  int failures = 0;
  const auto fail = [&](const std::string& what) {
    if (++failures <= 10) ADD_FAILURE() << what;
  };
  for (const Quota& q : quotas) {
    int filter_declined = 0;
    int expansion_declined = 0;
    for (int i = 0; i < q.count; ++i) {
      const auto [in, expected] = draw(p, q.family, rng);
      const std::span<const WeightedPoint> x = points(in, p);
      const std::string where = std::string(p.name) + " [" + std::string(name(q.family)) + "] " +
                                describe(in, p.arity, p.weighted) + ": ";
      const std::optional<Sign> f =
          kernel::detail::evaluate_stage(p.id, Stage::kFilter, x, in.axis);
      const std::optional<Sign> e =
          kernel::detail::evaluate_stage(p.id, Stage::kExpansion, x, in.axis);
      const std::optional<Sign> g = kernel::detail::evaluate_stage(p.id, Stage::kExact, x, in.axis);
      if (f && *f != expected)
        fail(where + "filter says " + sign_name(*f) + ", exact is " + sign_name(expected));
      if (e && *e != expected)
        fail(where + "expansion says " + sign_name(*e) + ", exact is " + sign_name(expected));
      if (!g) {
        fail(where + "the exact stage declined");
      } else if (*g != expected) {
        fail(where + "exact stage says " + sign_name(*g) + ", oracle " + sign_name(expected));
      }
      if (!e && q.expansion_must_answer && moderate_exponents(in, p)) {
        fail(where + "the expansion stage declined");
      }
      if (kernel::detail::evaluate_stage(p.id, Stage::kPerturbed, x, in.axis)) {
        fail(where + "kPerturbed is not a stage of its own and must give nullopt");
      }
      filter_declined += f ? 0 : 1;
      expansion_declined += e ? 0 : 1;
      // The counted call lands in the cell of the first stage that answers.
      if (i % 4 == 0) {
        kernel::reset_predicate_counters();
        (void)kernel_explicit<true>(p.pred, in);
        const kernel::PredicateCounters& c = kernel::predicate_counters();
        const Stage first = f ? Stage::kFilter : (e ? Stage::kExpansion : Stage::kExact);
        if (all_cells(c) != 1 || c(p.id, first) != 1) {
          fail(where + "expected exactly one count, under " + std::string(kernel::name(first)) +
               "; counted " + std::to_string(all_cells(c)) + " cells, " +
               std::to_string(c(p.id, first)) + " in that one");
        }
      }
    }
    std::fprintf(stderr, "  %-26s %-28s filter declined %5.1f%%, expansion declined %5.1f%%\n",
                 p.name, std::string(name(q.family)).c_str(), 100.0 * filter_declined / q.count,
                 100.0 * expansion_declined / q.count);
  }
  EXPECT_EQ(failures, 0) << p.name;
}

class FilterEfficiency : public ::testing::TestWithParam<PredInfo> {};

// Random uniform input in [-1,1]^3 with weights in [0,1): the target is that fewer than 1 call
// in 10,000 leaves the filter; asserted with margin at 1 in 1,000 so that the test is not flaky.
TEST_P(FilterEfficiency, FilterDecidesRandomInput) {
  const PredInfo& p = GetParam();
  Rng rng;
  kernel::reset_predicate_counters();
  const int n = 30000;
  for (int i = 0; i < n; ++i) {
    Input in;
    in.axis = static_cast<Axis>(i % 3);
    for (WeightedPoint& q : in.x) q = uniform_weighted(rng, -1, 1, 0, 1);
    (void)kernel_explicit<true>(p.pred, in);
  }
  const kernel::PredicateCounters& c = kernel::predicate_counters();
  ASSERT_EQ(c.total(p.id), static_cast<std::uint64_t>(n));
  const std::uint64_t left = c.total(p.id) - c(p.id, Stage::kFilter);
  const double rate = static_cast<double>(left) / n;
  std::fprintf(stderr, "  %-26s %llu of %d random calls left the filter (%.2e)\n", p.name,
               static_cast<unsigned long long>(left), n, rate);
  EXPECT_LE(rate, 1e-3) << p.name;
}

// The predicates with a public entry point (kLambda4 and kDot3 are reached through the
// perturbed 4- and 3-point tests, see PerturbedStageReach.HelpersLambda4AndDot3ReachEveryStage).
INSTANTIATE_TEST_SUITE_P(Stages, StageReach, ::testing::ValuesIn(kStagedPreds), param_name);
INSTANTIATE_TEST_SUITE_P(Stages, StageAlone, ::testing::ValuesIn(kStagedPreds), param_name);
INSTANTIATE_TEST_SUITE_P(Stages, FilterEfficiency, ::testing::ValuesIn(kStagedPreds), param_name);

// ---- the perturbed stage and its helpers -----------------------------------------------------

// insphere_sos and every power_test_sos on exactly degenerate input are decided by the
// perturbation, and the call is counted once, under kPerturbed; on non-degenerate input under a
// numerical stage.
TEST(PerturbedStageReach, SosPredicatesReachThePerturbedStage) {
  // Unit-cube corners (co-spherical, co-orthogonal with equal weights).
  const Point3 o{0, 0, 0}, ex{1, 0, 0}, ey{0, 1, 0}, ez{0, 0, 1}, exy{1, 1, 0};
  const WeightedPoint a{o, 0.5}, b{ex, 0.5}, c{ey, 0.5}, d{ez, 0.5}, e{exy, 0.5};
  const WeightedPoint far{{3, 3, 3}, 0.5};
  struct Call {
    const char* what;
    PredicateId id;
    std::function<Sign()> degenerate;
    std::function<Sign()> generic;
    std::function<Sign()> oracle_degenerate;
  };
  const WeightedPoint t0{o, 0}, t1{{2, 0, 0}, 0}, t2{{1, 1, 0}, 0}, t3{{1, 5, 0}, 0};
  const std::vector<Call> calls = {
      {"insphere_sos", PredicateId::kInsphere,
       [&] {
         return kernel::insphere_sos<true>(o, ex, ey, ez, exy, {4, 3, 2, 1, 0});
       },
       [&] {
         return kernel::insphere_sos<true>(o, ex, ey, ez, far.p, {4, 3, 2, 1, 0});
       },
       [&] {
         return oracle::insphere_sos(o, ex, ey, ez, exy, {4, 3, 2, 1, 0});
       }},
      {"power_test_sos(5)", PredicateId::kPowerTest5,
       [&] {
         return kernel::power_test_sos<true>(a, b, c, d, e, {0, 1, 2, 3, 4});
       },
       [&] {
         return kernel::power_test_sos<true>(a, b, c, d, far, {0, 1, 2, 3, 4});
       },
       [&] {
         return oracle::power_test_sos(a, b, c, d, e, {0, 1, 2, 3, 4});
       }},
      {"power_test_sos(4)", PredicateId::kPowerTest4,
       [&] {
         return kernel::power_test_sos<true>(a, b, c, e, {0, 1, 2, 3});
       },
       [&] {
         return kernel::power_test_sos<true>(a, b, c, far, {0, 1, 2, 3});
       },
       [&] {
         return oracle::power_test_sos(a, b, c, e, {0, 1, 2, 3});
       }},
      {"power_test_sos(3)", PredicateId::kPowerTest3,
       [&] {
         return kernel::power_test_sos<true>(t0, t1, t2, {0, 1, 2});
       },
       [&] {
         return kernel::power_test_sos<true>(t0, t1, t3, {0, 1, 2});
       },
       [&] {
         return oracle::power_test_sos(t0, t1, t2, {0, 1, 2});
       }},
      {"power_test_sos(2)", PredicateId::kPowerTest2,
       [&] {
         return kernel::power_test_sos<true>(a, a, {7, 3});
       },
       [&] {
         return kernel::power_test_sos<true>(a, far, {7, 3});
       },
       [&] {
         return oracle::power_test_sos(a, a, {7, 3});
       }},
  };
  for (const Call& k : calls) {
    kernel::reset_predicate_counters();
    const Sign s = k.degenerate();
    EXPECT_EQ(s, k.oracle_degenerate()) << k.what;
    EXPECT_NE(s, Sign::kZero) << k.what;
    const kernel::PredicateCounters& cnt = kernel::predicate_counters();
    EXPECT_EQ(cnt(k.id, Stage::kPerturbed), 1U) << k.what;
    EXPECT_EQ(cnt.total(k.id), 1U) << k.what << ": the call counts once, under kPerturbed";
    kernel::reset_predicate_counters();
    (void)k.generic();
    EXPECT_EQ(kernel::predicate_counters()(k.id, Stage::kPerturbed), 0U) << k.what;
    EXPECT_EQ(kernel::predicate_counters().total(k.id), 1U) << k.what;
  }
}

// kLambda4 (sign of a barycentric coordinate, for power_test_sos with 4 points) and kDot3 (the
// same along a line, for 3 points) are reached through the perturbed tests when a sphere other
// than the last has the largest key. Each of their stages is reached:
//   filter     well-conditioned configurations;
//   expansion  the projection of the last centre falls exactly on the first sphere's opposite
//              facet (barycentric coordinate exactly zero): d = b + 7 e_z with w_d = 49 keeps
//              the 4-point test zero; c = b + 7 e_z with w_c = 49 keeps the 3-point test zero;
//   exact      the well-conditioned ones times 2^+-600 (weights zero), beyond the expansions.
TEST(PerturbedStageReach, HelpersLambda4AndDot3ReachEveryStage) {
  // a, b, c, d on the circle of radius 5 about the origin in z = 0.
  const std::array<WeightedPoint, 4> well4 = {
      {{{5, 0, 0}, 0}, {{0, 5, 0}, 0}, {{-5, 0, 0}, 0}, {{3, -4, 0}, 0}}};
  const std::array<WeightedPoint, 4> flat4 = {
      {{{5, 0, 0}, 0}, {{0, 5, 0}, 0}, {{-5, 0, 0}, 0}, {{0, 5, 7}, 49}}};
  const std::array<WeightedPoint, 3> well3 = {{{{-5, 0, 0}, 0}, {{5, 0, 0}, 0}, {{3, 4, 0}, 0}}};
  const std::array<WeightedPoint, 3> flat3 = {{{{-5, 0, 0}, 0}, {{5, 0, 0}, 0}, {{5, 0, 7}, 49}}};
  // The points times s (weights stay zero); generic for the 4- and the 3-point arrays.
  const auto scaled = [](auto x, double s) {
    for (WeightedPoint& q : x) q.p = {q.p.x * s, q.p.y * s, q.p.z * s};
    return x;
  };
  // Keys: the first sphere largest, the last smallest, every order of the middle ones.
  const std::array<std::array<kernel::PerturbationKey, 4>, 2> keys4 = {
      {{30, 20, 10, 0}, {30, 10, 20, 0}}};
  const std::array<kernel::PerturbationKey, 3> keys3 = {20, 10, 0};
  struct Stage4 {
    Stage stage;
    std::vector<std::array<WeightedPoint, 4>> inputs;
  };
  const std::array<Stage4, 3> stages4 = {
      {{Stage::kFilter, {well4}},
       {Stage::kExpansion, {flat4}},
       {Stage::kExact,
        {scaled(well4, std::ldexp(1.0, 600)), scaled(well4, std::ldexp(1.0, -600))}}}};
  for (const Stage4& s : stages4) {
    kernel::reset_predicate_counters();
    for (const auto& x : s.inputs) {
      for (const auto& k : keys4) {
        ASSERT_EQ(oracle::power_test(x[0], x[1], x[2], x[3]), Sign::kZero);
        const Sign got = kernel::power_test_sos<true>(x[0], x[1], x[2], x[3], k);
        EXPECT_EQ(got, oracle::power_test_sos(x[0], x[1], x[2], x[3], k))
            << hex(x[0]) << hex(x[1]) << hex(x[2]) << hex(x[3]);
      }
    }
    const kernel::PredicateCounters& c = kernel::predicate_counters();
    EXPECT_GT(c.total(PredicateId::kLambda4), 0U) << "kLambda4 never called";
    EXPECT_GT(c(PredicateId::kLambda4, s.stage), 0U) << "kLambda4 stage " << kernel::name(s.stage);
    EXPECT_GT(c(PredicateId::kPowerTest4, Stage::kPerturbed), 0U);
  }
  struct Stage3 {
    Stage stage;
    std::vector<std::array<WeightedPoint, 3>> inputs;
  };
  const std::array<Stage3, 3> stages3 = {
      {{Stage::kFilter, {well3}},
       {Stage::kExpansion, {flat3}},
       {Stage::kExact,
        {scaled(well3, std::ldexp(1.0, 600)), scaled(well3, std::ldexp(1.0, -600))}}}};
  for (const Stage3& s : stages3) {
    kernel::reset_predicate_counters();
    for (const auto& x : s.inputs) {
      ASSERT_EQ(oracle::power_test(x[0], x[1], x[2]), Sign::kZero);
      const Sign got = kernel::power_test_sos<true>(x[0], x[1], x[2], keys3);
      EXPECT_EQ(got, oracle::power_test_sos(x[0], x[1], x[2], keys3))
          << hex(x[0]) << hex(x[1]) << hex(x[2]);
    }
    const kernel::PredicateCounters& c = kernel::predicate_counters();
    EXPECT_GT(c.total(PredicateId::kDot3), 0U) << "kDot3 never called";
    EXPECT_GT(c(PredicateId::kDot3, s.stage), 0U) << "kDot3 stage " << kernel::name(s.stage);
    EXPECT_GT(c(PredicateId::kPowerTest3, Stage::kPerturbed), 0U);
  }
}

// ---- the counters themselves -----------------------------------------------------------------

TEST(PredicateCounters, DefaultEntryPointsFollowTheBuildOption) {
  Rng rng;
  kernel::reset_predicate_counters();
  EXPECT_EQ(all_cells(kernel::predicate_counters()), 0U) << "reset clears every cell";
  for (const PredInfo& p : kStagedPreds) {
    kernel::reset_predicate_counters();
    const auto [in, expected] = draw(p, Family::kUniform, rng);
    EXPECT_EQ(kernel_default(p.pred, in), expected);
    const std::uint64_t n = all_cells(kernel::predicate_counters());
    EXPECT_EQ(n, kernel::kPredicateCountersDefault ? 1U : 0U) << p.name;
  }
}

TEST(PredicateCounters, CountsArePerThread) {
  Rng rng;
  const auto [in, expected] = draw(kStagedPreds[1], Family::kUniform, rng);
  kernel::reset_predicate_counters();
  (void)kernel_explicit<true>(Pred::kOrient3d, in);
  std::uint64_t other_before = 0;
  std::uint64_t other_after = 0;
  std::thread worker([&] {
    other_before = all_cells(kernel::predicate_counters());
    for (int i = 0; i < 10; ++i) (void)kernel_explicit<true>(Pred::kOrient3d, in);
    other_after = kernel::predicate_counters().total(PredicateId::kOrient3d);
  });
  worker.join();
  EXPECT_EQ(other_before, 0U) << "a new thread starts from zero";
  EXPECT_EQ(other_after, 10U);
  EXPECT_EQ(kernel::predicate_counters().total(PredicateId::kOrient3d), 1U)
      << "the other thread's calls do not show here";
  (void)expected;
}

TEST(PredicateCounters, NamesAreDistinct) {
  std::set<std::string> names;
  for (int i = 0; i < kernel::kPredicateCount; ++i) {
    const std::string n(kernel::name(static_cast<PredicateId>(i)));
    EXPECT_FALSE(n.empty());
    names.insert(n);
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(kernel::kPredicateCount));
  std::set<std::string> stages;
  for (int i = 0; i < kernel::kStageCount; ++i) {
    stages.insert(std::string(kernel::name(static_cast<Stage>(i))));
  }
  EXPECT_EQ(stages.size(), static_cast<std::size_t>(kernel::kStageCount));
}

// detail::arity is the number of points of the public signature.
TEST(StageAccess, ArityMatchesTheSignatures) {
  for (const PredInfo& p : kStagedPreds)
    EXPECT_EQ(kernel::detail::arity(p.id), static_cast<int>(p.arity)) << p.name;
}

}  // namespace
}  // namespace skinmesh::test
