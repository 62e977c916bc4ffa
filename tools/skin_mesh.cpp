// SPDX-License-Identifier: MIT
// skin-mesh: a surface mesh of the skin of a set of spheres. `--algorithm sample` is the
// epsilon-sampling mesher with a restricted union of balls (thesis Chapter 4).
//
// Exit 0 only for a certified mesh (docs/design.md §5): every property the report states is
// checked on the mesh as the file stores it, and on any other exit no file is written.
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cli.hpp"
#include "skinmesh/base/huge_heap.hpp"
#include "surface_options.hpp"
#include "skinmesh/base/atomic_file.hpp"
#include "skinmesh/mesh/mesh_certificate.hpp"
#include "skinmesh/mesh/mesh_io.hpp"
#include "skinmesh/mesh/mesh_quality.hpp"
#include "skinmesh/mesh/sample_mesher.hpp"
#include "skinmesh/mesh/sweep_mesher.hpp"
#include "skinmesh/mesh/size_estimate.hpp"
#include "skinmesh/skin/local_frame.hpp"
#include "skinmesh/skin/skin.hpp"
#include "sphere_input.hpp"

namespace {

constexpr const char* kTool = "skin-mesh";

constexpr const char* kUsage = R"(usage: skin-mesh INPUT [--algorithm sample|sweep] [-o FILE] [options]
       skin-mesh --random N [--seed S] [options]

A triangle mesh of the skin surface of the spheres. --algorithm sample (the default) is the
epsilon-sampling mesher of the thesis's Chapter 4: it samples the skin so that the samples
form an even epsilon-sampling and outputs their restricted Delaunay triangulation, which is
homeomorphic to the skin and has no angle below arcsin(gamma (1 - epsilon) / (2 epsilon)).
The mesh is written only when it is certified: closed, manifold, oriented, free of
self-intersections, one component per skin component, the skin's Euler characteristic, no
angle below the bound -- all checked on the coordinates as the file stores them.
--algorithm sweep is the thesis's Chapter 3: the Morse-Smale complex of the height, its noisy
pairs contracted, an advancing front from the minima upwards, flips and moves for the angles,
then the local refinement of its Section 3.4.4 to Conditions [L] and [U]; where both hold
everywhere the bound arcsin(1/1.65^2) = 21.55 degrees is claimed (and checked), otherwise no
bound. When it cannot finish it exits 1 and says why.

)";

constexpr const char* kOptions =
    R"(--algorithm A    sample (Chapter 4; the default) or sweep (Chapter 3, in part; every skin
                 component, so --cavities keep only; gamma and epsilon do not apply)
--height-axis X  x, y (default) or z: the sweep's height direction
--saddle-hold    with the sweep, the thesis's rule at saddles (an experiment): a front vertex
                 inside a saddle's protecting sphere waits there until the front reaches the
                 sphere from another side, then the two sides are bridged (docs/thesis.md)
--refine-in-sweep  with the sweep, the thesis's local refinement during the sweep (an
                 experiment): after each step, flips, contractions and insertions on its new
                 triangles, front edges kept and split for insertions beyond the front; the
                 refinement of the closed mesh runs after it as without
--fallback sample  with the sweep: a component the sweep cannot finish, or whose triangles
                 intersect, is meshed by the sample mesher instead (all of them when the
                 whole lacks the skin's topology; the report says which and why; the mesh is
                 certified as a whole)
-o FILE          write the mesh; the format follows the extension: .off, .ply (binary
                 doubles, with normals), .obj, .stl (binary, float32 by definition), .vtk
                 (legacy) and .vtu (XML; both with normals, rho, component, atom and skin
                 patch per vertex), .vert/.face (MSMS, both files: face number, closest
                 sphere, face type); -o - writes to standard output (then --output-format
                 names the format and the report goes to standard error). The certificate
                 is taken on the coordinates as the file stores them.
--float32        PLY vertices as float32 (smaller; the rounded mesh is certified)
--ascii          ASCII PLY or STL (TetGen, gmsh and PyMOL read only ASCII PLY)
--output-format F  off, ply, obj, stl, vtk or vtu: the format of -o -
--gamma G        gamma-ball radius factor, 0 < G <= E/(1+E) (default 0.15)
--epsilon E      sampling density, 0 < E < 0.279 (default 0.18)
--termination T  cover (the default, the thesis's Algorithm 4.2): sample until the gamma-balls
                 cover the skin; epsilon: stop when the front is empty and fill only the holes
                 whose triangles break the epsilon bound (fewer, less regular triangles)
--cavities C     keep (default), remove or only: the skins of the voids of the dual complex
--shrink S       the skin's shrink factor; the mesher's guarantees are proven for 1/2 only
                 (the default), and other values are refused (docs/thesis.md: for s != 1/2
                 the local length scale is not 1-Lipschitz; skin-info serves every s)
--max-triangles N  refuse a run whose estimated output exceeds N triangles (default
                 50000000, about 15 GiB of peak memory; 0: no limit)
--local-frame    write and certify the vertices in the input's exact local frame (the input
                 less the offset the report gives, scaled by 2^-exponent): far from the
                 origin the input's coordinates cannot hold a fine mesh (at 1e12 a double's
                 ulp is 1.2e-4), and the certificate on them fails
--progress S     a progress line on standard error every S seconds (default 3), and the
                 totals after a run that long
--quiet          no progress lines on standard error
--no-scaffold    do not put the larger spheres' centres and points around the body into
                 the samples' Delaunay triangulation first (the same kind of mesh, slower;
                 for experiments)
--json           print one JSON object on stdout
--version        the version and commit
--help           this text

Exit status: 0 a certified mesh (written when -o is given); 1 the algorithm failed (the
reason on standard error; nothing written); 2 bad input or usage, an estimate above
--max-triangles, or an output that cannot be written (nothing written).
)";

// Exit 2 for a path that cannot be written, before any work (cli::check_writable), MSMS's two
// files both.
void check_writable(const std::string& path) {
  if (path == "-") return;
  std::vector<std::string> targets{path};
  if (skinmesh::mesh::format_from_path(path) == skinmesh::mesh::MeshFormat::kMsms) {
    const std::filesystem::path p(path);
    const std::filesystem::path stem = p.parent_path() / p.stem();
    targets = {stem.string() + ".vert", stem.string() + ".face"};
  }
  skinmesh::cli::check_writable(kTool, targets);
}


// The sweep's mesh in the sample mesher's result: its topology, and per component (the
// mesh's connected ones, in the component attribute) its counts, a cavity where the enclosed
// volume is negative (a void's skin is oriented into the void).
skinmesh::mesh::SampleResult sweep_result(skinmesh::mesh::SweepResult& s) {
  using namespace skinmesh;
  mesh::SampleResult r;
  r.mesh = std::move(s.mesh);
  r.topology = mesh::analyse_topology(r.mesh);
  r.mesh.component.assign(r.mesh.vertex_count(), 0);
  for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t)
    for (const std::uint32_t v : r.mesh.triangles[t]) r.mesh.component[v] = r.topology.triangle_component[t];
  std::vector<mesh::ComponentSummary> comps(r.topology.components);
  for (std::uint32_t k = 0; k < comps.size(); ++k) {
    comps[k].component = k;
    comps[k].euler = k < r.topology.component_euler.size() ? r.topology.component_euler[k] : 0;
  }
  for (const std::uint32_t c : r.mesh.component) ++comps[c].vertices;
  for (const std::uint32_t c : r.topology.triangle_component) ++comps[c].triangles;
  const std::vector<mesh::Measures> m = mesh::measures_by_component(r.mesh);
  for (mesh::ComponentSummary& c : comps) c.cavity = c.component < m.size() && m[c.component].volume < 0;
  r.components = std::move(comps);
  // The bound of Conditions [L] and [U] (surface_refine.hpp) when the refinement left none
  // failing and the sweep meshed every component; otherwise none is claimed.
  r.angle_bound_deg = s.conditions_hold() && s.fallback_components.empty()
                          ? mesh::sweep_angle_bound_deg()
                          : 0;
  return r;
}

// The sweep's figures for the report.
std::string sweep_json(const skinmesh::mesh::SweepResult& s) {
  using namespace skinmesh;
  auto counts = [](const morse::CriticalCounts& c) {
    cli::JsonObject o;
    o.number("min", c.min).number("saddle", c.saddle).number("max", c.max);
    return o.text();
  };
  cli::JsonObject o;
  o.add("critical_points", counts(s.before))
      .add("critical_points_simplified", counts(s.after))
      .number("contracted_pairs", s.contracted_pairs)
      .boolean("complex_consistent", s.complex_consistent)
      .string("complex_problem", s.complex_consistent ? "" : s.complex_status)
      .number("creations", s.creations)
      .number("creeps", s.creeps)
      .number("wings", s.wings)
      .number("joins", s.joins)
      .number("seals", s.seals)
      .number("postponed", s.postponed)
      .number("covers", s.covers)
      .number("slits", s.slits)
      .number("bridges", s.bridges)
      .number("bridges_within_1_radius", s.bridges_within_1)
      .number("bridges_within_2_radii", s.bridges_within_2)
      .number("bridge_farthest_radii", s.bridge_farthest)
      .boolean("saddle_hold", s.saddle_hold)
      .number("holds", s.holds)
      .number("bridges_held", s.bridges_held)
      .number("bridges_in_sphere", s.bridges_in_sphere)
      .number("saddles_released", s.saddles_released)
      .add("fallback", [&] {
        if (s.fallback_components.empty()) return std::string("[]");
        std::string list = "[";
        for (std::size_t k = 0; k < s.fallback_components.size(); ++k) {
          cli::JsonObject f;
          f.number("component", s.fallback_components[k]).string("reason", s.fallback_reasons[k]);
          list += (k ? ", " : "") + f.text();
        }
        return list + "]";
      }())
      .add("refinement_in_sweep", [&] {
        cli::JsonObject f;
        f.boolean("on", s.refine_in_sweep)
            .number("flips", s.sweep_refine_flips)
            .number("contractions", s.sweep_contractions)
            .number("insertions", s.sweep_insertions)
            .number("front_splits", s.front_splits)
            .number("waits", s.sweep_waits)
            .number("stalls", s.sweep_refine_stalls)
            .boolean("finished", s.sweep_refine_finished);
        return f.text();
      }())
      .add("refinement", [&] {
        cli::JsonObject f;
        f.number("flips", s.refine_flips)
            .number("contractions", s.contractions)
            .number("insertions", s.insertions)
            .boolean("finished", s.refine_finished)
            .boolean("undone", s.refine_undone)
            .number("short_edges", s.short_edges)
            .number("large_triangles", s.large_triangles)
            .boolean("conditions_hold", s.conditions_hold());
        return f.text();
      }())
      .number("flips", s.flips)
      .number("moves", s.moves)
      .add("seconds", [&] {
        cli::JsonObject f;
        f.number("complex", s.seconds_complex)
            .number("front", s.seconds_front)
            .number("improve", s.seconds_improve)
            .number("refine", s.seconds_refine);
        return f.text();
      }());
  return o.text();
}

}  // namespace

int main(int argc, char** argv) {
  skinmesh::base::use_huge_page_heap();  // (huge_heap.hpp: fewer page faults)
  using namespace skinmesh;
  // The resident memory of the started process (code and shared libraries, about 3 MB),
  // so that the report can say what the job itself added.
  struct rusage at_start {};
  getrusage(RUSAGE_SELF, &at_start);
  const double start_bytes = static_cast<double>(at_start.ru_maxrss) * 1024.0;
  cli::SphereInput in;
  bool json = false;
  cli::SurfaceOptions so;
  std::string output, output_format;
  bool sweep = false, height_given = false, fallback = false, saddle_hold = false;
  bool refine_in_sweep = false;
  Vec3 height{0, 1, 0};
  mesh::SampleOptions& opt = so.sample;
  mesh::WriteOptions write_options;
  cli::parse_options(
      argc, argv, kTool, cli::SphereInput::help_text(kUsage, kOptions),
      [&](const std::string& a, auto&& value) {
        if (so.parse(kTool, a, value)) return true;
        if (a == "--json") {
          json = true;
        } else if (a == "--algorithm") {
          const std::string v = value();
          if (v == "sweep") {
            sweep = true;
          } else if (v != "sample") {
            cli::usage_error(kTool, "--algorithm needs sample or sweep, got '" + v + "'.");
          }
        } else if (a == "--fallback") {
          const std::string v = value();
          if (v != "sample") cli::usage_error(kTool, "--fallback needs sample, got '" + v + "'.");
          fallback = true;
        } else if (a == "--saddle-hold") {
          saddle_hold = true;
        } else if (a == "--refine-in-sweep") {
          refine_in_sweep = true;
        } else if (a == "--height-axis") {
          const std::string v = value();
          if (v == "x") {
            height = {1, 0, 0};
          } else if (v == "y") {
            height = {0, 1, 0};
          } else if (v == "z") {
            height = {0, 0, 1};
          } else {
            cli::usage_error(kTool, "--height-axis needs x, y or z, got '" + v + "'.");
          }
          height_given = true;
        } else if (a == "-o" || a == "--output") {
          output = value();
          if (output != "-") {
            try {
              (void)mesh::format_from_path(output);
            } catch (const std::exception& e) {
              cli::usage_error(kTool, e.what());
            }
          }
        } else if (a == "--float32") {
          write_options.float32 = true;
        } else if (a == "--ascii") {
          write_options.ascii = true;
        } else if (a == "--output-format") {
          output_format = value();
        } else {
          return in.parse(kTool, a, value);
        }
        return true;
      });
  so.check(kTool);
  if (height_given && !sweep) cli::usage_error(kTool, "--height-axis needs --algorithm sweep.");
  if (fallback && !sweep) cli::usage_error(kTool, "--fallback needs --algorithm sweep.");
  if (saddle_hold && !sweep) cli::usage_error(kTool, "--saddle-hold needs --algorithm sweep.");
  if (refine_in_sweep && !sweep) cli::usage_error(kTool, "--refine-in-sweep needs --algorithm sweep.");
  if (sweep && opt.cavities != mesh::Cavities::kKeep)
    cli::usage_error(kTool, "--algorithm sweep meshes every skin component: --cavities remove and "
                            "only need --algorithm sample.");
  mesh::MeshFormat format = mesh::MeshFormat::kOff;
  if (output == "-") {
    if (output_format.empty()) cli::usage_error(kTool, "-o - needs --output-format.");
    try {
      format = mesh::format_from_path("stdout." + output_format);
    } catch (const std::exception& e) {
      cli::usage_error(kTool, "--output-format: " + std::string(e.what()));
    }
    if (format == mesh::MeshFormat::kMsms) {
      cli::usage_error(kTool, "MSMS output is two files and cannot go to standard output.");
    }
  } else if (!output_format.empty()) {
    cli::usage_error(kTool, "--output-format names the format of -o - only.");
  } else if (!output.empty()) {
    format = mesh::format_from_path(output);
  }
  if (!output.empty()) {
    if (const std::string why = mesh::write_options_problem(format, write_options); !why.empty()) {
      cli::usage_error(kTool, why);
    }
    check_writable(output);
  } else if (write_options.float32 || write_options.ascii) {
    cli::usage_error(kTool, "--float32 and --ascii choose how -o writes its file; there is no -o.");
  }
  std::ostream& report = output == "-" ? std::cerr : std::cout;

  const std::vector<WeightedPoint> spheres = in.load(kTool);


  using clock = std::chrono::steady_clock;
  auto secs = [](clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  const auto t0 = clock::now();
  // The skin and the mesh in the exact local frame (skin/local_frame.hpp), so that a translation
  // changes neither the mesh nor the time; the vertices go back to the input's coordinates
  // before the certificate, which is taken on them.
  const skin::LocalFrame frame = skin::local_frame(spheres);
  const skin::Skin sk(frame.spheres, {so.shrink});
  if (const int status = cli::refuse_skin(kTool, sk, frame, so); status != 0) return status;
  const mesh::SizeEstimate estimate = mesh::estimate_size(sk, opt.gamma);  // for the report
  const auto t1 = clock::now();
  mesh::SampleResult r;
  mesh::SweepResult swept;
  try {
    if (sweep) {
      mesh::SweepOptions sweep_options;
      sweep_options.direction = height;
      sweep_options.hold_at_saddles = saddle_hold;
      sweep_options.refine_in_sweep = refine_in_sweep;
      sweep_options.max_triangles = so.max_triangles > 0
                                        ? static_cast<std::size_t>(so.max_triangles)
                                        : ~std::size_t{0};
      // (the sweep has no progress lines of its own yet: one line before a long run)
      if (!so.quiet && spheres.size() > 2000)
        std::cerr << kTool << ": the sweep: Morse-Smale complex, contraction and front of "
                  << spheres.size() << " spheres...\n";
      swept = fallback ? mesh::sweep_mesh_or_sample(sk, sweep_options, opt)
                       : mesh::sweep_mesh(sk, sweep_options);
      if (!swept.ok) {
        std::cerr << kTool << ": the sweep could not finish: " << swept.status
                  << "; use --algorithm sample. Nothing was written.\n";
        return 1;
      }
      r = sweep_result(swept);
    } else {
      r = mesh::sample_mesh(sk, opt);
    }
  } catch (const std::exception& e) {  // a broken invariant of the mesher: its failure, exit 1
    std::cerr << kTool << ": the mesher failed: " << e.what() << "; nothing was written.\n";
    return 1;
  }
  // The certificate, on the mesh as the file stores it (float32 PLY and STL, MSMS's three
  // decimals: a reader sees the rounded coordinates, so the report gives their quality).
  write_options.msms_probe = in.molecular_radii ? in.molecule.probe : 0;
  write_options.msms_spheres = spheres.size();
  const bool exact = output.empty() || mesh::writes_exactly(format, write_options);
  mesh::SurfaceMesh rounded;
  const std::size_t expected = mesh::meshed_components(sk, opt.cavities);
  // The mesh in the input's coordinates, rounded as stored, and certified (nullopt when the
  // format cannot store it).
  const auto certify_result = [&]() -> std::optional<mesh::MeshCertificate> {
    if (!so.local_frame && (frame.exponent != 0 || !(frame.offset == Vec3{}))) {
      for (Point3& p : r.mesh.positions) p = frame.to_input(p);
      for (double& rho : r.mesh.rho) rho = frame.length_to_input(rho);
    }
    if (!exact) {
      try {
        rounded = mesh::as_written(r.mesh, format, write_options);
      } catch (const std::invalid_argument& e) {
        std::cerr << kTool << ": the mesh cannot be stored as " << mesh::to_string(format)
                  << " (" << e.what() << "); nothing was written.\n";
        return std::nullopt;
      }
    }
    mesh::MeshClaims claims;
    claims.components = expected;
    if (opt.cavities == mesh::Cavities::kKeep) claims.euler = sk.euler();
    claims.angle_bound_deg = r.angle_bound_deg;
    return mesh::certify(exact ? r.mesh : rounded, claims, exact ? &r.topology : nullptr);
  };
  const auto t2 = clock::now();
  std::optional<mesh::MeshCertificate> certified = certify_result();
  if (!certified) return 1;
  // The sweep's refinement is checked against the skin's normals only: when the refined
  // triangles intersect, the mesh before the refinement is certified instead (sweep_mesher.hpp).
  if (sweep && certified->self_intersections && mesh::undo_refinement(swept)) {
    r = sweep_result(swept);
    certified = certify_result();
    if (!certified) return 1;
  }
  const mesh::MeshCertificate& cert = *certified;
  const mesh::SurfaceMesh& written = exact ? r.mesh : rounded;
  const mesh::MeshTopology& topo = cert.topology;
  const mesh::AngleHistogram& hist = cert.histogram;
  const double min_angle = cert.min_angle_deg;
  const std::vector<mesh::Measures>& measures = cert.measures;
  const bool ok = cert.holds();
  const auto t2c = clock::now();

  bool wrote = false;
  if (ok && !output.empty()) {
    try {
      if (output == "-") {
        std::cout << mesh::encode_mesh(r.mesh, format, write_options);
        std::cout.flush();
        if (!std::cout) throw std::runtime_error("standard output refused the mesh");
      } else {
        mesh::write_mesh(output, r.mesh, write_options);
      }
      wrote = true;
    } catch (const std::exception& e) {
      std::cerr << kTool << ": " << e.what() << "\n";
      return 2;
    }
  }
  const auto t3 = clock::now();
  // The process's peak resident memory (Linux reports kilobytes), and per output vertex.
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  const double peak_bytes = static_cast<double>(usage.ru_maxrss) * 1024.0;
  const double per_vertex =
      peak_bytes / static_cast<double>(std::max<std::size_t>(written.vertex_count(), 1));
  const double job_per_vertex =
      (peak_bytes - start_bytes) /
      static_cast<double>(std::max<std::size_t>(written.vertex_count(), 1));
  double total_area = 0, total_volume = 0;
  for (const mesh::Measures& m : measures) {
    total_area += m.area;
    total_volume += m.volume;
  }
  auto measure_of = [&](std::uint32_t k) {
    return k < measures.size() ? measures[k] : mesh::Measures{};
  };

  if (json) {
    cli::JsonObject o;
    std::vector<std::string> bins, comps;
    for (const std::size_t b : hist.bins) bins.push_back(cli::json_number(b));
    for (const mesh::ComponentSummary& c : r.components) {
      cli::JsonObject co;
      const mesh::Measures m = measure_of(c.component);
      co.number("component", c.component)
          .string("kind", c.cavity ? "cavity" : "outer")
          .number("vertices", c.vertices)
          .number("triangles", c.triangles)
          .number("euler", c.euler)
          .number("area", m.area)
          .number("volume", std::abs(m.volume));
      comps.push_back(co.text());
    }
    std::vector<std::string> failures;
    for (const std::string& f : cert.failures) failures.push_back(cli::JsonObject::str(f));
    o.string("version", std::string(cli::kVersion) + " (commit " + cli::kCommit + ")");
    in.add_json(o);
    o.number("spheres", spheres.size())
        .number("vertices", written.vertex_count())
        .number("triangles", written.triangle_count())
        .number("components", topo.components)
        .number("euler", topo.euler)
        .number("skin_euler", sk.euler())
        .string("algorithm", sweep ? "sweep" : "sample")
        .add("sweep", sweep ? sweep_json(swept) : "null")
        .number("min_angle_deg", min_angle)
        .number("angle_bound_deg", r.angle_bound_deg)
        .add("angle_histogram", cli::json_array(bins))
        .add("component_list", cli::json_array(comps))
        .number("area", total_area)
        .number("volume", total_volume)
        .boolean("closed", topo.closed)
        .boolean("manifold", topo.edge_manifold && topo.vertex_manifold)
        .boolean("oriented", topo.oriented)
        .boolean("self_intersections", cert.self_intersections)
        .boolean("certified", ok)
        .add("stored", exact ? "\"exactly\"" : "\"rounded\"")
        .add("failures", cli::json_array(failures))
        .number("estimated_triangles", estimate.triangles)
        .add("local_frame", cli::local_frame_json(frame, so.local_frame))
        .number("gamma", opt.gamma)
        .number("epsilon", opt.epsilon)
        .number("shrink", so.shrink)
        .number("samples", r.stats.samples)
        .number("rejected", r.stats.rejected)
        .string("termination", opt.termination == mesh::Termination::kCover ? "cover" : "epsilon")
        .number("hole_points", r.stats.hole_points)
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
        .add("output", wrote ? cli::JsonObject::str(output) : "null")
        .number("seconds_skin", secs(t0, t1))
        .number("seconds_sampling", r.stats.seconds_sampling)
        .number("seconds_gaps", r.stats.seconds_gaps)
        .number("seconds_extraction", r.stats.seconds_extraction)
        .number("seconds_certificate", secs(t2, t2c))
        .number("seconds_write", secs(t2c, t3))
        .number("triangles_per_second",
                static_cast<double>(written.triangle_count()) / std::max(secs(t1, t2), 1e-9))
        .number("seconds", secs(t0, t3));
    report << o.text() << "\n";
  } else {
    if (!in.random) {
      report << "input            " << (in.path == "-" ? "standard input" : in.path) << ": " << in.report.atoms_read() << " read, "
             << in.report.atoms_skipped() << " skipped\n";
    }
    report << "spheres          " << spheres.size() << "\n"
           << "mesh             " << written.vertex_count() << " vertices, "
           << written.triangle_count() << " triangles, " << topo.components
           << " components, euler " << topo.euler << " (skin " << sk.euler() << ")\n"
           << "min angle        " << min_angle << " degrees";
    if (sweep) {
      if (r.angle_bound_deg > 0) {
        report << " (bound " << r.angle_bound_deg << ": Conditions [L] and [U] hold)\n";
      } else {
        report << " (no bound claimed: " << swept.short_edges << " edges fail [L], "
               << swept.large_triangles << " triangles [U]"
               << (swept.fallback_components.empty() ? "" : ", components fell back") << ")\n";
      }
      report << "sweep            critical points " << swept.before.min << "/" << swept.before.saddle
             << "/" << swept.before.max << " min/saddle/max, " << swept.after.min << "/"
             << swept.after.saddle << "/" << swept.after.max << " after " << swept.contracted_pairs
             << " contractions; " << swept.creations << " bowls, " << swept.creeps << " creeps, "
             << swept.wings << " wings, " << swept.joins << " joins, " << swept.seals
             << " seals, " << swept.slits << " slits, " << swept.postponed << " postponed; "
             << swept.bridges << " bridges (" << swept.bridges_within_1 << " within 1, "
             << swept.bridges_within_2 << " within 2 protecting radii of a saddle, "
             << swept.bridges_in_sphere << " across a saddle's sphere, " << swept.bridges_held
             << " made from inside one; " << swept.holds << " holds, " << swept.saddles_released
             << " saddles given up); " << swept.flips << " flips, " << swept.moves << " moves\n"
             << "refinement       " << swept.refine_flips << " flips, " << swept.contractions
             << " contractions, " << swept.insertions << " insertions"
             << (swept.refine_finished ? "" : " (stopped at its operation limit)")
             << (swept.refine_undone ? " (undone: its triangles intersected)" : "") << "\n";
      if (swept.refine_in_sweep)
        report << "in the sweep      " << swept.sweep_refine_flips << " flips, " << swept.sweep_contractions
               << " contractions, " << swept.sweep_insertions << " insertions (" << swept.front_splits
               << " splitting a front edge, " << swept.sweep_waits << " waits for the front)"
               << (swept.sweep_refine_finished ? ""
                                                  : " (" + std::to_string(swept.sweep_refine_stalls) +
                                                        (swept.sweep_refine_stalls == 1 ? " step" : " steps") +
                                                        " stopped at the operation limit)")
               << "\n";
      if (!swept.complex_consistent)
        report << "                 the complex is not consistent (" << swept.complex_status
               << "): the bowls start at the minima its arcs leave\n";
      for (std::size_t k = 0; k < swept.fallback_components.size(); ++k)
        report << "fallback         component " << swept.fallback_components[k]
               << " meshed by the sample mesher: " << swept.fallback_reasons[k] << "\n";
    } else {
      report << " (bound " << r.angle_bound_deg << " for gamma " << opt.gamma << ", epsilon "
             << opt.epsilon << ", termination "
             << (opt.termination == mesh::Termination::kCover ? "cover" : "epsilon") << ")\n";
    }
    report
           << "angle histogram  [0,20) " << hist.bins[0] << "  [20,30) " << hist.bins[1]
           << "  [30,50) " << hist.bins[2] << "  [50,60] " << hist.bins[3] << "\n"
           << "area, volume     " << total_area << " A^2, " << total_volume << " A^3\n";
    for (const mesh::ComponentSummary& c : r.components) {
      const mesh::Measures m = measure_of(c.component);
      report << "  component " << c.component << (c.cavity ? " (cavity)" : " (outer)") << ": "
             << c.vertices << " vertices, " << c.triangles << " triangles, euler " << c.euler
             << ", area " << m.area << ", volume " << std::abs(m.volume) << "\n";
    }
    report << "certified        "
           << (ok ? "yes (closed, manifold, oriented, no self-intersections, components, "
                    "euler, angles)"
                  : "no")
           << "\n";
    if (so.local_frame) {
      report << "local frame      the vertices less (" << frame.offset.x << ", " << frame.offset.y
             << ", " << frame.offset.z << "), scaled by 2^" << -frame.exponent << "\n";
    }
    if (wrote) report << "written          " << output << "\n";
    report << "seconds          " << secs(t0, t3) << " (skin " << secs(t0, t1) << ", sampling "
           << r.stats.seconds_sampling << ", gaps " << r.stats.seconds_gaps << ", extraction "
           << r.stats.seconds_extraction << ", certificate " << secs(t2, t2c) << ", write "
           << secs(t2c, t3) << ")\n"
           << "rate             "
           << static_cast<double>(written.triangle_count()) / std::max(secs(t1, t2), 1e-9)
           << " triangles per second (the mesher, skin built)\n"
           << "peak memory      " << peak_bytes / 1048576.0 << " MiB, " << per_vertex
           << " bytes per vertex (" << job_per_vertex << " above the process's start, "
           << start_bytes / 1048576.0 << " MiB)\n";
  }
  if (!ok) {
    // (A sweep's mesh that fails, its triangles intersecting for one, has the sample mesher
    // to turn to, as the sweep's own failures say.)
    std::cerr << kTool << ": the mesh is not certified: " << cert.reason()
              << (sweep && !fallback
                      ? " Use --algorithm sample, or --fallback sample for the components the "
                        "sweep fails on."
                      : "")
              << (output.empty() ? "" : " Nothing was written.") << "\n";
    return 1;
  }
  // The totals close the progress lines, which a run this long has printed.
  if (!so.quiet && secs(t0, t3) >= so.progress_seconds) {
    std::cerr << kTool << ": done: " << written.triangle_count() << " triangles, "
              << written.vertex_count() << " vertices in " << secs(t0, t3) << " s\n";
  }
  return 0;
}
