// SPDX-License-Identifier: MIT
// Regular triangulation: points per second for uniform random points, weighted and
// unweighted, for each locator and insertion order; cells created per insertion, walk and DAG
// steps, bytes per vertex.
//
//   build/release/bench/bench_triangulation --benchmark_filter='/100000/'
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "skinmesh/delaunay/regular_triangulation.hpp"

namespace {

using skinmesh::WeightedPoint;
namespace d = skinmesh::delaunay;

// Centres uniform in the unit cube; weighted: radii uniform in [0, 0.5 n^(-1/3)] (about half
// the mean spacing), so that some spheres are redundant, as in molecules.
std::vector<WeightedPoint> spheres(std::size_t n, bool weighted) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(0, 1);
  const double rmax = weighted ? 0.5 / std::cbrt(static_cast<double>(n)) : 0.0;
  std::uniform_real_distribution<double> radius(0, rmax);
  std::vector<WeightedPoint> s(n);
  for (auto& b : s) {
    b.p = {unit(rng), unit(rng), unit(rng)};
    const double r = radius(rng);
    b.w = r * r;
  }
  return s;
}

void BM_triangulate(benchmark::State& state, d::Locator locator, d::InsertionOrder order,
                    bool weighted, d::Insertion insertion = d::Insertion::kCavity) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto s = spheres(n, weighted);
  d::TriangulationStats stats;
  std::size_t bytes = 0, cells = 0, redundant = 0, history = 0;
  for (auto _ : state) {
    d::RegularTriangulation t({locator, order, 1, insertion});
    t.insert_all(s);
    stats = t.stats();
    bytes = t.bytes();
    history = t.tds().history_bytes();
    cells = t.tds().live_cell_count();
    redundant = t.redundant_count();
    benchmark::DoNotOptimize(cells);
  }
  const double nn = static_cast<double>(n);
  state.counters["points_per_s"] =
      benchmark::Counter(nn, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["cells_per_insert"] = static_cast<double>(stats.cells_created) / nn;
  state.counters["walk_steps"] = static_cast<double>(stats.walk_steps) / nn;
  state.counters["dag_steps"] = static_cast<double>(stats.dag_steps) / nn;
  state.counters["bytes_per_vertex"] = static_cast<double>(bytes) / nn;
  state.counters["history_bytes_per_vertex"] = static_cast<double>(history) / nn;
  state.counters["redundant"] = static_cast<double>(redundant);
  state.counters["cells"] = static_cast<double>(cells);
  const double flips = static_cast<double>(stats.flip23 + stats.flip32 + stats.flip41);
  state.counters["flips_per_insert"] = flips / nn;
  state.counters["flip_fallbacks"] = static_cast<double>(stats.flip_fallbacks);
}

void apply_sizes(benchmark::internal::Benchmark* b) {
  b->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->Iterations(1);
}

BENCHMARK_CAPTURE(BM_triangulate, walk_brio_weighted, d::Locator::kWalk,
                  d::InsertionOrder::kBrioHilbert, true)
    ->Apply(apply_sizes);
BENCHMARK_CAPTURE(BM_triangulate, walk_brio_unweighted, d::Locator::kWalk,
                  d::InsertionOrder::kBrioHilbert, false)
    ->Apply(apply_sizes);
BENCHMARK_CAPTURE(BM_triangulate, walk_hilbert_weighted, d::Locator::kWalk,
                  d::InsertionOrder::kHilbert, true)
    ->Apply(apply_sizes);
BENCHMARK_CAPTURE(BM_triangulate, dag_random_weighted, d::Locator::kDag, d::InsertionOrder::kRandom,
                  true)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_triangulate, walk_random_weighted, d::Locator::kWalk,
                  d::InsertionOrder::kRandom, true)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_triangulate, flips_walk_brio_weighted, d::Locator::kWalk, d::InsertionOrder::kBrioHilbert, true, d::Insertion::kFlips)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_triangulate, walk_input_weighted, d::Locator::kWalk, d::InsertionOrder::kInput,
                  true)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
