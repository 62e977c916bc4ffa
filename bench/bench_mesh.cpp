// SPDX-License-Identifier: MIT
// The epsilon-sampling mesher (Chapter 4) on molecules: triangles per second (the mesher alone,
// the skin built outside the timed loop), the minimum angle, and peak memory (the process's
// maximum resident set, so the first benchmark to mesh a large molecule sets it).
//   build/release/bench/bench_mesh
//   build/release/bench/bench_mesh --benchmark_filter=1hpv
// Each molecule four times: with the scaffold (the default: sphere centres and points outside
// the body), with the centres alone (/inner) and without (/plain), the gains they give; and
// with the scaffold and the epsilon termination (/epsilon), the cost of the cover. And the
// sweeping mesher (Chapter 3 in part, BM_SweepMesh) on the same molecules, for Table 6.2's
// comparison at the two meshers' own densities (a molecule the sweep cannot finish reports 0
// triangles).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <filesystem>
#include <string>
#include <vector>

#include "molecules.hpp"
#include "skinmesh/mesh/mesh_quality.hpp"
#include "skinmesh/mesh/sample_mesher.hpp"
#include "skinmesh/mesh/sweep_mesher.hpp"
#include "skinmesh/skin/molecule_io.hpp"
#include "skinmesh/skin/skin.hpp"

namespace {

using namespace skinmesh;

double peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) * 1024.0;
}

enum class Scaffold { kFull, kInner, kNone, kEpsilon };

// The counters both meshers' benchmarks report.
void report(benchmark::State& state, std::size_t atoms, std::size_t triangles, double min_angle) {
  state.counters["atoms"] = static_cast<double>(atoms);
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["triangles_per_second"] =
      benchmark::Counter(static_cast<double>(triangles) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  state.counters["min_angle_deg"] = min_angle;
}

void mesh_molecule(benchmark::State& state, const std::string& path, Scaffold scaffold) {
  const std::vector<WeightedPoint> spheres = skin::read_spheres_file(path, {});
  const skin::Skin sk(spheres, {0.5});
  std::size_t triangles = 0, vertices = 0;
  double min_angle = 0;
  mesh::SampleOptions o;
  o.scaffold = scaffold != Scaffold::kNone;
  if (scaffold == Scaffold::kInner) o.outer_scaffold_distance = 0;
  if (scaffold == Scaffold::kEpsilon) o.termination = mesh::Termination::kEpsilon;
  for (auto _ : state) {
    const mesh::SampleResult r = mesh::sample_mesh(sk, o);
    triangles = r.mesh.triangle_count();
    vertices = r.mesh.vertex_count();
    min_angle = mesh::min_angle_deg(r.mesh);
    benchmark::DoNotOptimize(triangles);
  }
  report(state, spheres.size(), triangles, min_angle);
  state.counters["peak_rss_per_vertex"] = peak_rss_bytes() / static_cast<double>(vertices);
}

void sweep_molecule(benchmark::State& state, const std::string& path) {
  const std::vector<WeightedPoint> spheres = skin::read_spheres_file(path, {});
  const skin::Skin sk(spheres, {0.5});
  std::size_t triangles = 0;
  double min_angle = 0;
  for (auto _ : state) {
    const mesh::SweepResult r = mesh::sweep_mesh(sk);
    triangles = r.ok ? r.mesh.triangle_count() : 0;
    min_angle = r.ok ? mesh::min_angle_deg(r.mesh) : 0;
    benchmark::DoNotOptimize(triangles);
  }
  report(state, spheres.size(), triangles, min_angle);
}

}  // namespace

int main(int argc, char** argv) {
  // pymol-data's, then those of SKINMESH_MOLECULES (molecules.hpp).
  std::vector<std::filesystem::path> files = {"/usr/share/pymol/data/demo/pept.pdb",
                                              "/usr/share/pymol/data/tut/1hpv.pdb"};
  for (const auto& f : skinmesh::bench::extra_molecules({"1crn.pdb", "1t7i.pdb", "1hsi.pdb", "1iye.pdb"}))
    files.push_back(f);
  std::error_code ec;
  for (const auto& f : files) {
    if (!std::filesystem::exists(f, ec)) continue;
    for (const Scaffold scaffold :
         {Scaffold::kFull, Scaffold::kInner, Scaffold::kNone, Scaffold::kEpsilon}) {
      const std::string name = "BM_SampleMesh/" + f.filename().string() +
                               (scaffold == Scaffold::kFull    ? ""
                                : scaffold == Scaffold::kInner ? "/inner"
                                : scaffold == Scaffold::kNone  ? "/plain"
                                                               : "/epsilon");
      benchmark::RegisterBenchmark(
          name.c_str(),
          [p = f.string(), scaffold](benchmark::State& s) { mesh_molecule(s, p, scaffold); })
          ->Unit(benchmark::kSecond)
          ->Iterations(1)
          ->UseRealTime();
    }
  }
  for (const auto& f : files) {
    if (!std::filesystem::exists(f, ec)) continue;
    const std::string name = "BM_SweepMesh/" + f.filename().string();
    benchmark::RegisterBenchmark(name.c_str(),
                                 [p = f.string()](benchmark::State& s) { sweep_molecule(s, p); })
        ->Unit(benchmark::kSecond)
        ->Iterations(1)
        ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
