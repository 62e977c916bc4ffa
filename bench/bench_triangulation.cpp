// SPDX-License-Identifier: MIT
// Regular triangulation: points per second for uniform random points, weighted and
// unweighted, for each locator and insertion order; cells created per insertion, walk and DAG
// steps, bytes per vertex.
//
//   build/release/bench/bench_triangulation --benchmark_filter='/100000/'
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "random_spheres.hpp"
#include "skinmesh/delaunay/regular_triangulation.hpp"
#include "skinmesh/kernel/predicate_stats.hpp"

namespace {

using skinmesh::WeightedPoint;
namespace d = skinmesh::delaunay;

void BM_triangulate(benchmark::State& state, d::Locator locator, d::InsertionOrder order,
                    bool weighted, d::Insertion insertion = d::Insertion::kCavity) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto s = skinmesh::bench::random_spheres(n, weighted);
  d::TriangulationStats stats;
  std::size_t bytes = 0, cells = 0, redundant = 0, history = 0, dag_nodes = 0;
  skinmesh::kernel::reset_predicate_counters();
  for (auto _ : state) {
    d::RegularTriangulation t({locator, order, 1, insertion});
    t.insert_all(s);
    stats = t.stats();
    bytes = t.bytes();
    history = t.tds().history_bytes();
    cells = t.tds().live_cell_count();
    redundant = t.redundant_count();
    dag_nodes = t.tds().keeps_history() ? t.tds().cell_slots() : 0;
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
  state.counters["flip23_per_insert"] = static_cast<double>(stats.flip23) / nn;
  state.counters["flip32_per_insert"] = static_cast<double>(stats.flip32) / nn;
  state.counters["flip41"] = static_cast<double>(stats.flip41);
  state.counters["dag_nodes"] = static_cast<double>(dag_nodes);
  state.counters["dag_max_depth"] = static_cast<double>(stats.dag_max_depth);
  // Predicate stages: only when the default entry points count (configure with
  // -DSKINMESH_PREDICATE_COUNTERS=ON); zero cost otherwise.
  if constexpr (skinmesh::kernel::kPredicateCountersDefault) {
    namespace k = skinmesh::kernel;
    const auto& c = k::predicate_counters();
    for (const auto id :
         {k::PredicateId::kPowerTest5, k::PredicateId::kInsphere, k::PredicateId::kOrient3d}) {
      const double total = static_cast<double>(c.total(id));
      if (total == 0) continue;
      state.counters[std::string(k::name(id)) + "_calls_per_insert"] = total / nn;
      state.counters[std::string(k::name(id)) + "_past_filter"] =
          (total - static_cast<double>(c(id, k::Stage::kFilter))) / total;
    }
  }
}

void apply_sizes(benchmark::internal::Benchmark* b) {
  b->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->Iterations(1);
}

// Every locator and order, weighted and unweighted, at 10^4, 10^5 and 10^6 points (the DAG
// and the unsorted orders take minutes at 10^6: filter them out for quick runs).
#define SKINMESH_TRI(name, loc, ord, w, ins)                                          \
  BENCHMARK_CAPTURE(BM_triangulate, name, d::Locator::loc, d::InsertionOrder::ord, w, \
                    d::Insertion::ins)                                                \
      ->Apply(apply_sizes)
SKINMESH_TRI(walk_brio_weighted, kWalk, kBrioHilbert, true, kCavity);
SKINMESH_TRI(walk_brio_unweighted, kWalk, kBrioHilbert, false, kCavity);
SKINMESH_TRI(walk_hilbert_weighted, kWalk, kHilbert, true, kCavity);
SKINMESH_TRI(walk_hilbert_unweighted, kWalk, kHilbert, false, kCavity);
SKINMESH_TRI(walk_random_weighted, kWalk, kRandom, true, kCavity);
SKINMESH_TRI(walk_input_weighted, kWalk, kInput, true, kCavity);
SKINMESH_TRI(dag_brio_weighted, kDag, kBrioHilbert, true, kCavity);
SKINMESH_TRI(dag_random_weighted, kDag, kRandom, true, kCavity);
SKINMESH_TRI(dag_random_unweighted, kDag, kRandom, false, kCavity);
SKINMESH_TRI(flips_walk_brio_weighted, kWalk, kBrioHilbert, true, kFlips);
SKINMESH_TRI(flips_walk_brio_unweighted, kWalk, kBrioHilbert, false, kFlips);
#undef SKINMESH_TRI

}  // namespace

BENCHMARK_MAIN();
