// SPDX-License-Identifier: MIT
// The volume mesher (Chapter 5) on molecules: tetrahedra per second end to end (the skin, the
// surface and the volume, as skin-tet runs them without writing), and per phase.
//   build/release/bench/bench_tet
//   SKINMESH_MOLECULES=DIR build/release/bench/bench_tet --benchmark_filter=1crn  (DIR: PDB files)
// Each molecule four ways: the default (slivers pumped and cleaned up to 15 degrees), /thesis
// (the thesis's steps: pumping of the 5-degree slivers only, no clean-up), /refine (steps 1
// and 2 alone) and /box10 (the solvent in a box 10 Å beyond the molecule).
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "molecules.hpp"
#include "skinmesh/mesh/sample_mesher.hpp"
#include "skinmesh/skin/molecule_io.hpp"
#include "skinmesh/skin/skin.hpp"
#include "skinmesh/tet/tet_mesher.hpp"

namespace {

using namespace skinmesh;

// kDefault as skin-tet runs (the samples' triangulation streamed beside the surface mesher,
// tet/sample_stream.hpp); kBuiltAfter the same without the stream, the triangulation built
// after the surface.
enum class Variant { kDefault, kBuiltAfter, kThesis, kRefine, kBox };

void mesh_volume(benchmark::State& state, const std::string& path, Variant variant) {
  const std::vector<WeightedPoint> spheres = skin::read_spheres_file(path, {});
  tet::TetOptions o;
  if (variant == Variant::kThesis) {
    o.improve_angle_deg = 0;
    o.cleanup = false;
  }
  if (variant == Variant::kRefine) o.exude = o.cleanup = false;
  if (variant == Variant::kBox) o.box_margin = 10;
  std::size_t tets = 0;
  double surface = 0, sculpture = 0, refinement = 0, exudation = 0, cleanup = 0, min_dihedral = 0;
  for (auto _ : state) {
    const auto t = std::chrono::steady_clock::now();
    const skin::Skin sk(spheres, {0.5});
    const mesh::SampleOptions so;
    tet::SampleStream stream;
    tet::SampleStream* sink = variant == Variant::kBuiltAfter ? nullptr : &stream;
    const mesh::SampleResult s = mesh::sample_mesh(sk, so, sink);
    surface = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    const tet::TetResult r = tet::tet_mesh(sk, s, so, o, sink);
    tets = r.mesh.tet_count();
    sculpture = r.stats.seconds_sculpture;
    refinement = r.stats.seconds_refinement;
    exudation = r.stats.seconds_exudation;
    cleanup = r.stats.seconds_cleanup;
    min_dihedral = r.final.min_dihedral_deg;
    benchmark::DoNotOptimize(tets);
  }
  state.counters["tets"] = static_cast<double>(tets);
  state.counters["tets_per_second"] = benchmark::Counter(
      static_cast<double>(tets) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
  state.counters["s_surface"] = surface;
  state.counters["s_sculpture"] = sculpture;
  state.counters["s_refinement"] = refinement;
  state.counters["s_exudation"] = exudation;
  state.counters["s_cleanup"] = cleanup;
  state.counters["min_dihedral_deg"] = min_dihedral;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::filesystem::path> files = {"/usr/share/pymol/data/demo/pept.pdb",
                                              "/usr/share/pymol/data/tut/1hpv.pdb"};
  for (const auto& f : skinmesh::bench::extra_molecules({"1crn.pdb", "1acb.pdb"}))
    files.push_back(f);
  std::error_code ec;
  for (const auto& f : files) {
    if (!std::filesystem::exists(f, ec)) continue;
    for (const Variant v : {Variant::kDefault, Variant::kBuiltAfter, Variant::kThesis,
                            Variant::kRefine, Variant::kBox}) {
      const std::string name = "BM_TetMesh/" + f.filename().string() +
                               (v == Variant::kDefault      ? ""
                                : v == Variant::kBuiltAfter ? "/built_after"
                                : v == Variant::kThesis ? "/thesis"
                                : v == Variant::kRefine ? "/refine"
                                                        : "/box10");
      benchmark::RegisterBenchmark(name.c_str(),
                                   [p = f.string(), v](benchmark::State& s) { mesh_volume(s, p, v); })
          ->Unit(benchmark::kSecond)
          ->Iterations(1)
          ->UseRealTime();
    }
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
