// SPDX-License-Identifier: MIT
// The skin surface (skin.hpp): the cost of building a Skin (regular triangulation, alpha and
// dual complex, mixed complex, components) on random spheres and molecules, and the cost of
// its point and line queries on a skin built once.
//
//   build/release/bench/bench_skin --benchmark_filter=Build
//   build/release/bench/bench_skin --benchmark_filter='/molecule/near'
//
// Build counters: bytes_per_sphere = Skin::bytes() / N; mixed_cells = cells of all dimensions;
// components = skin components (outer skins and cavities); ns_per_sphere = build time / N (the
// destructor is not timed).
//
// Queries run on two skins, each built once on first use (outside any timed loop): "molecule"
// (1t7i.pdb from the directory SKINMESH_MOLECULES, else pymol-data's 1hpv.pdb, else 2000
// random spheres; the label names it) and "random1e5" (random_spheres(100000)). Each has 1e5 query
// points in two distributions, made beforehand:
//   random  uniform in the skin's box [box_min, box_max];
//   near    crossings of the skin with segments from a sphere centre to a random point three
//           radii away, moved in a random direction by up to 1% of the local length scale.
// One query per iteration, cycling through the points; ns_per_query = time per query.
// Cold locate and the other point queries take the points in generation order; the hinted
// locate takes them in Hilbert order (spatial_sort.hpp), each query hinted with the previous
// answer. Segments start at the query points, length two mean sphere radii, random direction.
// project uses the gradient at the point (precomputed) as direction.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "molecules.hpp"
#include "random_spheres.hpp"
#include "skinmesh/delaunay/spatial_sort.hpp"
#include "skinmesh/skin/molecule_io.hpp"
#include "skinmesh/skin/skin.hpp"

namespace {

using skinmesh::Point3;
using skinmesh::Vec3;
using skinmesh::WeightedPoint;
namespace sk = skinmesh::skin;
using clock_type = std::chrono::steady_clock;

constexpr double kShrink = 0.5;
constexpr std::size_t kQueries = 100000;

double seconds_since(clock_type::time_point t) {
  return std::chrono::duration<double>(clock_type::now() - t).count();
}

// --- build -----------------------------------------------------------------------------

void build(benchmark::State& state, const std::vector<WeightedPoint>& s) {
  double seconds = 0;
  std::size_t bytes = 0, cells = 0, components = 0;
  for (auto _ : state) {
    const auto t0 = clock_type::now();
    auto skin = std::make_unique<sk::Skin>(s, sk::SkinOptions{kShrink});
    seconds += seconds_since(t0);
    state.PauseTiming();
    bytes = skin->bytes();
    const auto c = skin->mixed_cells();
    cells = c[0] + c[1] + c[2] + c[3];
    components = skin->components().size();
    benchmark::DoNotOptimize(components);
    skin.reset();
    state.ResumeTiming();
  }
  const double n = static_cast<double>(s.size());
  state.counters["spheres"] = n;
  state.counters["bytes_per_sphere"] = static_cast<double>(bytes) / n;
  state.counters["mixed_cells"] = static_cast<double>(cells);
  state.counters["components"] = static_cast<double>(components);
  state.counters["ns_per_sphere"] = 1e9 * seconds / static_cast<double>(state.iterations()) / n;
}

void BM_SkinBuild(benchmark::State& state) {
  build(state, skinmesh::bench::random_spheres(static_cast<std::size_t>(state.range(0))));
}
BENCHMARK(BM_SkinBuild)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SkinBuild)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();
BENCHMARK(BM_SkinBuild)->Arg(1000000)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

// --- query scenes ----------------------------------------------------------------------

struct Points {
  std::vector<Point3> x;        // generation order
  std::vector<Point3> sorted;   // Hilbert order
  std::vector<Point3> seg_end;  // x[i] + 2 mean radii in a random direction
  std::vector<Vec3> direction;  // gradient at x[i] (for project), never zero
};

struct Scene {
  std::string name;
  std::unique_ptr<sk::Skin> skin;
  Points random, near;
};

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0, 1);
  for (;;) {
    const Vec3 v{g(rng), g(rng), g(rng)};
    const double len = skinmesh::norm(v);
    if (len > 1e-12) return v / len;
  }
}

void finish(const sk::Skin& skin, double length, std::mt19937_64& rng, Points& p) {
  const auto order =
      skinmesh::delaunay::insertion_order(p.x, skinmesh::delaunay::InsertionOrder::kHilbert);
  p.sorted.reserve(p.x.size());
  for (const std::uint32_t i : order) p.sorted.push_back(p.x[i]);
  p.seg_end.reserve(p.x.size());
  p.direction.reserve(p.x.size());
  for (const Point3& x : p.x) {
    p.seg_end.push_back(x + length * random_unit(rng));
    const Vec3 g = skin.gradient(x);
    p.direction.push_back(skinmesh::norm(g) > 0 ? g : Vec3{0, 0, 1});
  }
}

std::unique_ptr<Scene> make_scene(std::string name, const std::vector<WeightedPoint>& s) {
  auto scene = std::make_unique<Scene>();
  scene->name = std::move(name);
  scene->skin = std::make_unique<sk::Skin>(s, sk::SkinOptions{kShrink});
  const sk::Skin& skin = *scene->skin;
  std::mt19937_64 rng(20240917);

  std::vector<std::uint32_t> real;  // spheres of positive radius
  double radius_sum = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i].w > 0) {
      real.push_back(static_cast<std::uint32_t>(i));
      radius_sum += std::sqrt(s[i].w);
    }
  }
  const double mean_radius =
      real.empty() ? 1e-3 * skin.scale() : radius_sum / static_cast<double>(real.size());

  const Point3 lo = skin.box_min(), hi = skin.box_max();
  std::uniform_real_distribution<double> unit(0, 1);
  scene->random.x.reserve(kQueries);
  for (std::size_t i = 0; i < kQueries; ++i) {
    scene->random.x.push_back({lo.x + unit(rng) * (hi.x - lo.x), lo.y + unit(rng) * (hi.y - lo.y),
                               lo.z + unit(rng) * (hi.z - lo.z)});
  }

  if (!real.empty()) {
    std::uniform_int_distribution<std::size_t> pick(0, real.size() - 1);
    scene->near.x.reserve(kQueries);
    for (std::size_t attempt = 0; scene->near.x.size() < kQueries && attempt < 50 * kQueries;
         ++attempt) {
      const WeightedPoint& b = s[real[pick(rng)]];
      const Point3 far = b.p + 3 * std::sqrt(b.w) * random_unit(rng);
      const auto crossings = skin.intersect_segment(b.p, far);
      if (crossings.empty()) continue;
      const Point3 on = crossings.front().point;
      const double rho = skin.local_length_scale(on);
      scene->near.x.push_back(on + 0.01 * rho * unit(rng) * random_unit(rng));
    }
  }
  finish(skin, 2 * mean_radius, rng, scene->random);
  finish(skin, 2 * mean_radius, rng, scene->near);
  return scene;
}

const Scene& molecule_scene() {
  static const std::unique_ptr<Scene> scene = [] {
    std::error_code ec;
    std::vector<std::filesystem::path> files = skinmesh::bench::extra_molecules({"1t7i.pdb"});
    files.emplace_back("/usr/share/pymol/data/tut/1hpv.pdb");
    for (const std::filesystem::path& f : files) {
      if (!std::filesystem::exists(f, ec)) continue;
      try {
        return make_scene(f.filename().string(), sk::read_spheres_file(f.string(), {}));
      } catch (const std::exception&) {
        continue;
      }
    }
    return make_scene("random2000", skinmesh::bench::random_spheres(2000));
  }();
  return *scene;
}

const Scene& random_scene() {
  static const std::unique_ptr<Scene> scene =
      make_scene("random1e5", skinmesh::bench::random_spheres(100000));
  return *scene;
}

// --- query benchmarks ------------------------------------------------------------------

enum class Query {
  kLocate,
  kLocateHint,
  kValue,
  kGradient,
  kNormal,
  kIntersectSegment,
  kProject,
  kClosestPoint
};

// One query per iteration over the n prepared points, cycling.
template <class F>
void per_query(benchmark::State& state, std::size_t n, F&& f) {
  std::size_t i = 0;
  const auto t0 = clock_type::now();
  for (auto _ : state) {
    f(i);
    if (++i == n) i = 0;
  }
  const double seconds = seconds_since(t0);
  state.SetItemsProcessed(state.iterations());
  state.counters["ns_per_query"] = 1e9 * seconds / static_cast<double>(state.iterations());
}

void run_query(benchmark::State& state, const Scene& scene, const Points& p, Query q) {
  const sk::Skin& skin = *scene.skin;
  const std::size_t n = p.x.size();
  state.SetLabel(scene.name);
  if (n == 0) {
    state.SkipWithError("no query points");
    return;
  }
  const sk::SkinStats before = skin.stats();
  std::size_t crossings = 0, misses = 0;
  switch (q) {
    case Query::kLocate:
      per_query(state, n, [&](std::size_t i) { benchmark::DoNotOptimize(skin.locate(p.x[i])); });
      break;
    case Query::kLocateHint: {
      sk::MixedCell hint;
      per_query(state, n, [&](std::size_t i) {
        hint = skin.locate(p.sorted[i], hint);
        benchmark::DoNotOptimize(hint);
      });
      break;
    }
    case Query::kValue:
      per_query(state, n, [&](std::size_t i) { benchmark::DoNotOptimize(skin.value(p.x[i])); });
      break;
    case Query::kGradient:
      per_query(state, n, [&](std::size_t i) { benchmark::DoNotOptimize(skin.gradient(p.x[i])); });
      break;
    case Query::kNormal:
      per_query(state, n, [&](std::size_t i) { benchmark::DoNotOptimize(skin.normal(p.x[i])); });
      break;
    case Query::kIntersectSegment:
      per_query(state, n, [&](std::size_t i) {
        const auto r = skin.intersect_segment(p.x[i], p.seg_end[i]);
        crossings += r.size();
        benchmark::DoNotOptimize(r.data());
      });
      break;
    case Query::kProject:
      per_query(state, n, [&](std::size_t i) {
        const auto r = skin.project(p.x[i], p.direction[i]);
        if (!r) ++misses;
        benchmark::DoNotOptimize(r);
      });
      break;
    case Query::kClosestPoint:
      per_query(state, n, [&](std::size_t i) {
        const auto r = skin.closest_point(p.x[i]);
        if (!r) ++misses;
        benchmark::DoNotOptimize(r);
      });
      break;
  }
  const sk::SkinStats after = skin.stats();
  const double calls = static_cast<double>(after.locate_calls - before.locate_calls);
  const double iterations = static_cast<double>(state.iterations());
  if (q == Query::kLocate || q == Query::kLocateHint) {
    state.counters["steps_per_locate"] =
        calls > 0 ? static_cast<double>(after.locate_steps - before.locate_steps) / calls : 0;
    state.counters["stochastic"] =
        static_cast<double>(after.stochastic_walks - before.stochastic_walks);
    state.counters["brute_force"] = static_cast<double>(after.brute_force - before.brute_force);
  }
  if (q == Query::kIntersectSegment)
    state.counters["crossings_per_query"] = static_cast<double>(crossings) / iterations;
  if (q == Query::kProject || q == Query::kClosestPoint)
    state.counters["misses"] = static_cast<double>(misses);
  state.counters["points"] = static_cast<double>(n);
}

void register_queries(const std::string& scene_name, const Scene& (*scene)()) {
  struct Named {
    const char* name;
    Query q;
    bool near_only;
  };
  static constexpr Named kQueriesList[] = {
      {"BM_Locate", Query::kLocate, false},
      {"BM_LocateHint", Query::kLocateHint, false},
      {"BM_Value", Query::kValue, false},
      {"BM_Gradient", Query::kGradient, false},
      {"BM_Normal", Query::kNormal, false},
      {"BM_IntersectSegment", Query::kIntersectSegment, false},
      {"BM_Project", Query::kProject, true},
      {"BM_ClosestPoint", Query::kClosestPoint, true},
  };
  for (const Named& e : kQueriesList) {
    for (const bool near : {false, true}) {
      if (e.near_only && !near) continue;
      const std::string name =
          std::string(e.name) + "/" + scene_name + "/" + (near ? "near" : "random");
      const Query q = e.q;
      benchmark::RegisterBenchmark(name.c_str(), [scene, q, near](benchmark::State& st) {
        const Scene& s = scene();  // built on first use, before the timed loop
        run_query(st, s, near ? s.near : s.random, q);
      });
    }
  }
}

}  // namespace

// Molecules for the build: the thesis's radius convention sqrt(2) (r_vdw + 1.4), Bondi radii,
// from Debian's pymol-data and from the directory SKINMESH_MOLECULES (molecules.hpp).
int main(int argc, char** argv) {
  std::vector<std::filesystem::path> files = {"/usr/share/pymol/data/tut/1hpv.pdb",
                                              "/usr/share/pymol/data/demo/1tii.pdb"};
  for (const auto& f : skinmesh::bench::extra_molecules({"1t7i.pdb", "1iye.pdb", "1aon.pdb"}))
    files.push_back(f);
  std::error_code ec;
  for (const auto& f : files) {
    if (!std::filesystem::exists(f, ec)) continue;
    std::vector<WeightedPoint> s;
    try {
      s = sk::read_spheres_file(f.string(), {});
    } catch (const std::exception&) {
      continue;  // not a molecule the readers take (reported by the tools, not here)
    }
    auto* b =
        benchmark::RegisterBenchmark(("BM_SkinBuildMolecule/" + f.filename().string()).c_str(),
                                     [s](benchmark::State& st) { build(st, s); });
    b->Unit(benchmark::kMillisecond)->UseRealTime();
    if (s.size() > 20000) b->Iterations(2);
  }
  register_queries("molecule", molecule_scene);
  register_queries("random1e5", random_scene);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
