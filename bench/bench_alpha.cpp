// SPDX-License-Identifier: MIT
// The alpha complex: classification of every simplex (births, exact K_0) plus components,
// voids and Betti numbers, against the regular triangulation's own time (issue target: at
// most half of it); the whole Betti curve; molecules when their files are present.
//
//   build/release/bench/bench_alpha --benchmark_filter=random
//   build/release/bench/bench_alpha --benchmark_filter=molecule
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "molecules.hpp"
#include "random_spheres.hpp"
#include "skinmesh/delaunay/alpha_complex.hpp"
#include "skinmesh/delaunay/regular_triangulation.hpp"
#include "skinmesh/skin/molecule_io.hpp"

namespace {

using skinmesh::WeightedPoint;
namespace d = skinmesh::delaunay;
using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t) {
  return std::chrono::duration<double>(clock_type::now() - t).count();
}

void run(benchmark::State& state, const std::vector<WeightedPoint>& s, bool curve) {
  const auto t0 = clock_type::now();
  d::RegularTriangulation rt;
  rt.insert_all(s);
  const double triangulation = seconds_since(t0);
  double alpha = 0;
  d::Topology topo;
  std::size_t simplices = 0, bytes = 0, steps = 0;
  for (auto _ : state) {
    const auto t1 = clock_type::now();
    const d::AlphaComplex ac(rt);
    topo = ac.topology(ac.dual_complex());
    if (curve) steps = ac.betti_curve().size();
    alpha += seconds_since(t1);
    const auto c = ac.counts();
    simplices = c[0] + c[1] + c[2] + c[3];
    bytes = ac.bytes();
    benchmark::DoNotOptimize(topo.betti);
  }
  const double per = alpha / static_cast<double>(state.iterations());
  state.counters["spheres"] = static_cast<double>(s.size());
  state.counters["simplices"] = static_cast<double>(simplices);
  state.counters["triangulation_s"] = triangulation;
  state.counters["alpha_s"] = per;
  state.counters["alpha_over_triangulation"] = per / triangulation;
  state.counters["ns_per_simplex"] = 1e9 * per / static_cast<double>(simplices);
  state.counters["bytes_per_simplex"] = static_cast<double>(bytes) / static_cast<double>(simplices);
  state.counters["b0"] = static_cast<double>(topo.betti[0]);
  state.counters["b1"] = static_cast<double>(topo.betti[1]);
  state.counters["b2"] = static_cast<double>(topo.betti[2]);
  if (curve) state.counters["curve_steps"] = static_cast<double>(steps);
}

void BM_alpha_random(benchmark::State& state) {
  run(state, skinmesh::bench::random_spheres(static_cast<std::size_t>(state.range(0))), false);
}
BENCHMARK(BM_alpha_random)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_alpha_random)->Arg(1000000)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_betti_curve_random(benchmark::State& state) {
  run(state, skinmesh::bench::random_spheres(static_cast<std::size_t>(state.range(0))), true);
}
BENCHMARK(BM_betti_curve_random)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

// Molecules: the thesis's radius convention sqrt(2) (r_vdw + 1.4), Bondi radii, from
// Debian's pymol-data and every .pdb/.pqr of the directory SKINMESH_MOLECULES (molecules.hpp).
int main(int argc, char** argv) {
  std::vector<std::filesystem::path> files;
  const std::filesystem::path extra = skinmesh::bench::molecule_dir();
  std::error_code ec;
  if (!extra.empty() && std::filesystem::is_directory(extra, ec)) {
    for (const auto& e : std::filesystem::directory_iterator(extra, ec)) {
      const auto ext = e.path().extension().string();
      if (ext == ".pdb" || ext == ".pqr") files.push_back(e.path());
    }
  }
  for (const char* p :
       {"/usr/share/pymol/data/demo/pept.pdb", "/usr/share/pymol/data/tut/1hpv.pdb",
        "/usr/share/pymol/data/demo/il2.pdb", "/usr/share/pymol/data/demo/1tii.pdb"}) {
    if (std::filesystem::exists(p, ec)) files.emplace_back(p);
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::vector<WeightedPoint> s;
    try {
      s = skinmesh::skin::read_spheres_file(f.string(), {});
    } catch (const std::exception&) {
      continue;  // not a molecule the readers take (reported by the tools, not here)
    }
    benchmark::RegisterBenchmark(("BM_alpha_molecule/" + f.filename().string()).c_str(),
                                 [s](benchmark::State& st) { run(st, s, true); })
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
