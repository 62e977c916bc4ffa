// SPDX-License-Identifier: MIT
// Cost of the insertion orders of spatial_sort.hpp on N = 1e4, 1e5, 1e6 points uniform in the
// unit cube, and how much each shortens the insertion path.
//
//   build/release/bench/bench_spatial_sort                          all sizes and orders
//   build/release/bench/bench_spatial_sort --benchmark_filter=brio
//
// Counters: items_per_second = points ordered per second; path_ratio = length of
// the polygonal path through the points in the order, divided by its length in input order
// (the input is i.i.d. uniform, so input order is a random order: kInput and kRandom give
// about 1; the Hilbert curve far less, see docs/performance.md). path_ratio is measured once,
// outside the timed loop.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <vector>

#include "skinmesh/delaunay/spatial_sort.hpp"

namespace {

using skinmesh::Point3;
using skinmesh::delaunay::insertion_order;
using skinmesh::delaunay::InsertionOrder;

// N points uniform in [0, 1)^3 from a fixed seed (53 random bits per coordinate), made once
// per N and shared by the benchmarks.
const std::vector<Point3>& uniform_points(std::size_t n) {
  static std::map<std::size_t, std::vector<Point3>> cache;
  auto [it, fresh] = cache.try_emplace(n);
  if (fresh) {
    std::mt19937_64 rng(20240601 + n);
    auto unit = [&rng] { return static_cast<double>(rng() >> 11) * 0x1p-53; };
    it->second.resize(n);
    for (Point3& p : it->second) p = {unit(), unit(), unit()};
  }
  return it->second;
}

double path_length(const std::vector<Point3>& pts, const std::vector<std::uint32_t>& order) {
  double len = 0;
  for (std::size_t i = 1; i < order.size(); ++i) {
    const skinmesh::Vec3 d = pts[order[i]] - pts[order[i - 1]];
    len += std::sqrt(skinmesh::squared_norm(d));
  }
  return len;
}

void order_points(benchmark::State& state, InsertionOrder order) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const std::vector<Point3>& pts = uniform_points(n);
  constexpr std::uint64_t kSeed = 1;
  for (auto _ : state) {
    std::vector<std::uint32_t> o = insertion_order(pts, order, kSeed);
    benchmark::DoNotOptimize(o.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  const std::vector<std::uint32_t> o = insertion_order(pts, order, kSeed);
  const std::vector<std::uint32_t> input = insertion_order(pts, InsertionOrder::kInput);
  state.counters["path_ratio"] = path_length(pts, o) / path_length(pts, input);
}

void sizes(benchmark::internal::Benchmark* b) {
  b->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
}

BENCHMARK_CAPTURE(order_points, input, InsertionOrder::kInput)->Apply(sizes);
BENCHMARK_CAPTURE(order_points, random, InsertionOrder::kRandom)->Apply(sizes);
BENCHMARK_CAPTURE(order_points, hilbert, InsertionOrder::kHilbert)->Apply(sizes);
BENCHMARK_CAPTURE(order_points, brio, InsertionOrder::kBrioHilbert)->Apply(sizes);

}  // namespace

BENCHMARK_MAIN();
