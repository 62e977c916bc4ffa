// SPDX-License-Identifier: MIT
// skin-mesh: a surface mesh of the skin of a set of spheres. `--algorithm sample` is the
// epsilon-sampling mesher with a restricted union of balls (thesis Chapter 4).
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>

#include "cli.hpp"
#include "skinmesh/mesh/mesh_io.hpp"
#include "skinmesh/mesh/mesh_quality.hpp"
#include "skinmesh/mesh/sample_mesher.hpp"
#include "skinmesh/skin/skin.hpp"
#include "sphere_input.hpp"

namespace {

constexpr const char* kTool = "skin-mesh";

constexpr const char* kUsage = R"(usage: skin-mesh INPUT [--algorithm sample] [-o FILE] [options]
       skin-mesh --random N [--seed S] [options]

A triangle mesh of the skin surface of the spheres. --algorithm sample (the default) is the
epsilon-sampling mesher of the thesis's Chapter 4: it samples the skin so that the samples
form an even epsilon-sampling and outputs their restricted Delaunay triangulation, which is
homeomorphic to the skin and has no angle below arcsin(gamma (1 - epsilon) / (2 epsilon)).

)";

constexpr const char* kOptions =
    R"(--algorithm A    sample (Chapter 4; the default); sweep (Chapter 3) is not built yet
-o FILE          write the mesh; the format follows the extension: .off, .ply (binary, with
                 normals), .obj, .stl (binary), .vtk, .vert/.face (MSMS, both files)
--gamma G        gamma-ball radius factor, 0 < G <= E/(1+E) (default 0.15)
--epsilon E      sampling density, 0 < E < 0.279 (default 0.18)
--cavities C     keep (default), remove or only: the skins of the voids of the dual complex
--shrink S       the skin's shrink factor, 0 < S < 1 (default 0.5)
--no-scaffold    do not put the larger spheres' centres and points around the body into
                 the samples' Delaunay triangulation first (the same kind of mesh, slower;
                 for experiments)
--json           print one JSON object on stdout
--help           this text

Exit status: 0 success, 1 failure of the algorithm (with the reason), 2 bad input or usage.
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace skinmesh;
  // The resident memory of the started process (code and shared libraries, about 3 MB),
  // so that the report can say what the job itself added.
  struct rusage at_start {};
  getrusage(RUSAGE_SELF, &at_start);
  const double start_bytes = static_cast<double>(at_start.ru_maxrss) * 1024.0;
  cli::SphereInput in;
  bool json = false;
  double shrink = 0.5;
  std::string output;
  mesh::SampleOptions opt;
  cli::parse_options(
      argc, argv, kTool, cli::SphereInput::help_text(kUsage, kOptions),
      [&](const std::string& a, auto&& value) {
        if (a == "--json") {
          json = true;
        } else if (a == "--algorithm") {
          const std::string v = value();
          if (v == "sweep") {
            cli::usage_error(kTool, "--algorithm sweep (Chapter 3) is not built yet; use sample");
          } else if (v != "sample") {
            cli::usage_error(kTool, "--algorithm needs sample or sweep, got '" + v + "'");
          }
        } else if (a == "-o" || a == "--output") {
          output = value();
          try {
            (void)mesh::format_from_path(output);
          } catch (const std::exception& e) {
            cli::usage_error(kTool, e.what());
          }
        } else if (a == "--gamma") {
          opt.gamma = cli::parse_finite(kTool, a, value());
        } else if (a == "--epsilon") {
          opt.epsilon = cli::parse_finite(kTool, a, value());
        } else if (a == "--shrink") {
          shrink = cli::parse_finite(kTool, a, value());
          if (!(shrink > 0 && shrink < 1)) {
            cli::usage_error(kTool, "--shrink needs a number strictly between 0 and 1");
          }
        } else if (a == "--no-scaffold") {
          opt.scaffold = false;
        } else if (a == "--cavities") {
          const std::string v = value();
          if (v == "keep") {
            opt.cavities = mesh::Cavities::kKeep;
          } else if (v == "remove") {
            opt.cavities = mesh::Cavities::kRemove;
          } else if (v == "only") {
            opt.cavities = mesh::Cavities::kOnly;
          } else {
            cli::usage_error(kTool, "--cavities needs keep, remove or only, got '" + v + "'");
          }
        } else {
          return in.parse(kTool, a, value);
        }
        return true;
      });
  if (const std::string why = mesh::check_parameters(opt.gamma, opt.epsilon); !why.empty()) {
    cli::usage_error(kTool, why);
  }
  const std::vector<WeightedPoint> spheres = in.load(kTool);
  opt.progress = spheres.size() > 2000;

  using clock = std::chrono::steady_clock;
  auto secs = [](clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  const auto t0 = clock::now();
  const skin::Skin sk(spheres, {shrink});
  const auto t1 = clock::now();
  const mesh::SampleResult r = mesh::sample_mesh(sk, opt);
  const auto t2 = clock::now();
  const mesh::MeshTopology& topo = r.topology;
  const mesh::AngleHistogram hist = mesh::angle_histogram(r.mesh);
  const double min_angle = r.mesh.triangles.empty() ? 0 : mesh::min_angle_deg(r.mesh);
  if (!output.empty()) {
    try {
      mesh::write_mesh(output, r.mesh);
    } catch (const std::exception& e) {
      std::cerr << kTool << ": " << e.what() << "\n";
      return 1;
    }
  }
  const auto t3 = clock::now();
  // The process's peak resident memory (Linux reports kilobytes), and per output vertex.
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  const double peak_bytes = static_cast<double>(usage.ru_maxrss) * 1024.0;
  const double per_vertex =
      peak_bytes / static_cast<double>(std::max<std::size_t>(r.mesh.vertex_count(), 1));
  const double job_per_vertex =
      (peak_bytes - start_bytes) /
      static_cast<double>(std::max<std::size_t>(r.mesh.vertex_count(), 1));

  const std::size_t expected = mesh::meshed_components(sk, opt.cavities);
  const bool ok = topo.closed && topo.edge_manifold && topo.vertex_manifold && topo.oriented &&
                  topo.components == expected && sk.singular_points().empty();
  if (json) {
    cli::JsonObject o;
    std::vector<std::string> bins, comps;
    for (const std::size_t b : hist.bins) bins.push_back(cli::json_number(b));
    for (const mesh::ComponentSummary& c : r.components) {
      cli::JsonObject co;
      co.number("component", c.component)
          .string("kind", c.cavity ? "cavity" : "outer")
          .number("vertices", c.vertices)
          .number("triangles", c.triangles)
          .number("euler", c.euler);
      comps.push_back(co.text());
    }
    o.number("spheres", spheres.size())
        .number("vertices", r.mesh.vertex_count())
        .number("triangles", r.mesh.triangle_count())
        .number("components", topo.components)
        .number("euler", topo.euler)
        .number("skin_euler", sk.euler())
        .number("min_angle_deg", min_angle)
        .number("angle_bound_deg", r.angle_bound_deg)
        .add("angle_histogram", cli::json_array(bins))
        .add("component_list", cli::json_array(comps))
        .boolean("closed", topo.closed)
        .boolean("manifold", topo.edge_manifold && topo.vertex_manifold)
        .boolean("oriented", topo.oriented)
        .number("gamma", opt.gamma)
        .number("epsilon", opt.epsilon)
        .number("shrink", shrink)
        .number("samples", r.stats.samples)
        .number("rejected", r.stats.rejected)
        .number("gap_points", r.stats.gap_points)
        .number("gap_rounds", r.stats.gap_rounds)
        .number("scaffold", r.stats.scaffold)
        .number("scaffold_outer", r.stats.scaffold_outer)
        .number("scaffold_cuts", r.stats.scaffold_cuts)
        .boolean("scaffold_rerun", r.stats.scaffold_rerun)
        .number("front_edges", r.stats.front_edges)
        .number("candidates", r.stats.candidates)
        .number("stale_candidates", r.stats.stale)
        .number("restricted_tests", r.stats.restricted_tests)
        .number("witnesses_reused", r.stats.witnesses_reused)
        .number("peak_memory_bytes", peak_bytes)
        .number("bytes_per_vertex", per_vertex)
        .number("start_memory_bytes", start_bytes)
        .number("job_bytes_per_vertex", job_per_vertex)
        .add("output", output.empty() ? "null" : cli::JsonObject::str(output))
        .number("seconds_skin", secs(t0, t1))
        .number("seconds_sampling", r.stats.seconds_sampling)
        .number("seconds_gaps", r.stats.seconds_gaps)
        .number("seconds_extraction", r.stats.seconds_extraction)
        .number("seconds_write", secs(t2, t3))
        .number("triangles_per_second",
                static_cast<double>(r.mesh.triangle_count()) / std::max(secs(t1, t2), 1e-9))
        .number("seconds", secs(t0, t3));
    std::cout << o.text() << "\n";
  } else {
    std::cout << "spheres          " << spheres.size() << "\n"
              << "mesh             " << r.mesh.vertex_count() << " vertices, "
              << r.mesh.triangle_count() << " triangles, " << topo.components
              << " components, euler " << topo.euler << " (skin " << sk.euler() << ")\n"
              << "min angle        " << min_angle << " degrees (bound " << r.angle_bound_deg
              << " for gamma " << opt.gamma << ", epsilon " << opt.epsilon << ")\n"
              << "angle histogram  [0,20) " << hist.bins[0] << "  [20,30) " << hist.bins[1]
              << "  [30,50) " << hist.bins[2] << "  [50,60] " << hist.bins[3] << "\n";
    for (const mesh::ComponentSummary& c : r.components) {
      std::cout << "  component " << c.component << (c.cavity ? " (cavity)" : " (outer)") << ": "
                << c.vertices << " vertices, " << c.triangles << " triangles, euler " << c.euler
                << "\n";
    }
    if (!output.empty()) std::cout << "written          " << output << "\n";
    std::cout << "seconds          " << secs(t0, t3) << " (skin " << secs(t0, t1) << ", sampling "
              << r.stats.seconds_sampling << ", gaps " << r.stats.seconds_gaps << ", extraction "
              << r.stats.seconds_extraction << ", write " << secs(t2, t3) << ")\n"
              << "rate             "
              << static_cast<double>(r.mesh.triangle_count()) / std::max(secs(t1, t2), 1e-9)
              << " triangles per second (the mesher, skin built)\n"
              << "peak memory      " << peak_bytes / 1048576.0 << " MiB, " << per_vertex
              << " bytes per vertex (" << job_per_vertex << " above the process's start, "
              << start_bytes / 1048576.0 << " MiB)\n";
  }
  if (!ok) {
    std::cerr << kTool << ": the mesh is not "
              << (topo.problem.empty() ? "as expected" : topo.problem) << " (closed " << topo.closed
              << ", manifold " << (topo.edge_manifold && topo.vertex_manifold) << ", oriented "
              << topo.oriented << ", " << topo.components << " components for " << expected
              << " skin components"
              << (sk.singular_points().empty() ? "" : "; the skin has singular points") << ")\n";
    return 1;
  }
  return 0;
}
