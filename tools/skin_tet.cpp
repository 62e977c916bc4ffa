// SPDX-License-Identifier: MIT
// skin-tet: a quality tetrahedral mesh of the skin body (thesis Chapter 5), and with --box of
// the solvent around it, on the epsilon-sampling mesher's surface (skin-mesh's).
//
// Exit 0 only for a certified mesh (docs/design.md §5): the surface's certificate (skin-mesh's)
// and the tetrahedra's (tet_certificate.hpp), both taken on the coordinates the file stores;
// on any other exit no file is written.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cli.hpp"
#include "skinmesh/base/huge_heap.hpp"
#include "surface_options.hpp"
#include "skinmesh/base/background.hpp"
#include "skinmesh/mesh/mesh_certificate.hpp"
#include "skinmesh/mesh/mesh_quality.hpp"
#include "skinmesh/mesh/sample_mesher.hpp"
#include "skinmesh/mesh/size_estimate.hpp"
#include "skinmesh/skin/local_frame.hpp"
#include "skinmesh/skin/skin.hpp"
#include "skinmesh/tet/tet_certificate.hpp"
#include "skinmesh/tet/tet_io.hpp"
#include "skinmesh/tet/tet_mesher.hpp"
#include "skinmesh/tet/tet_quality.hpp"
#include "sphere_input.hpp"

namespace {

constexpr const char* kTool = "skin-tet";

constexpr const char* kUsage =
    R"(usage: skin-tet INPUT [-o FILE] [--ratio C] [--sliver-angle DEG] [--box M] [options]
       skin-tet --random N [--seed S] [options]

A tetrahedral mesh of the body the skin of the spheres bounds (the thesis's Chapter 5), whose
boundary is skin-mesh's surface mesh triangle for triangle: the Delaunay tetrahedra of the
surface's samples with their circumcentre inside (sculpture), refined at the circumcentres of
tetrahedra with radius-edge ratio above C, farthest from the samples first, then freed of
slivers by weighting their vertices (sliver exudation) and by random points near what is left.
With --box M also the solvent between the skin and a box M beyond the spheres, each cavity a
region of its own. The mesh is written only when it is certified: every tetrahedron positively
oriented, the boundary exactly the surface mesh and the faces listed, the body's volume the
surface's, every facet locally (weighted) Delaunay and the report's figures those of the file.

)";

constexpr const char* kOptions =
    R"(-o FILE          write the mesh; the format follows the extension: .mesh (MEDIT), .msh
                 (Gmsh 4.1 ASCII, physical groups), .node (TetGen: .node, .ele and .face),
                 .vtu (VTK XML), .m (FETK MCSF); each with the regions and face markers.
                 -o - writes a one-file format to standard output (then --output-format
                 names it and the report goes to standard error)
--output-format F  the format of -o -, by its extension without the dot
--ratio C        the radius-edge bound, C > 1 (default 1.5): tetrahedra above it are refined
--sliver-angle D a sliver has radius-edge at most C and a dihedral angle below D degrees,
                 0 < D <= 30 (default 5)
--improve-angle D  the clean-up also works on every tetrahedron (not skinny) with a
                 dihedral angle below D degrees, 0 <= D <= 30 (default 15; beyond the thesis)
--box M          also mesh the solvent in a box M (> 0) beyond the spheres' bounding box
--no-exude       no sliver exudation (the refined mesh, Delaunay)
--no-cleanup     no random points for the slivers exudation leaves
--gamma G        the surface mesher's gamma-ball radius factor, 0 < G <= E/(1+E) (default 0.15)
--epsilon E      the surface's sampling density, 0 < E < 0.279 (default 0.18)
--termination T  cover (default) or epsilon: the surface mesher's stopping rule (skin-mesh)
--cavities C     keep (default) or remove (the voids filled: part of the body); only is
                 refused (the voids alone bound no body)
--shrink S       the skin's shrink factor; 1/2 only (the default), as for skin-mesh
--max-triangles N  refuse a run whose estimated surface exceeds N triangles (default 50000000;
                 0: no limit)
--local-frame    write and certify the vertices in the input's exact local frame (the input
                 less the offset the report gives, scaled by 2^-exponent), as skin-mesh does
--no-scaffold    the surface mesher without its scaffold (skin-mesh)
--progress S     a progress line on standard error every S seconds (default 3), and the
                 totals after a run that long
--quiet          no progress lines on standard error
--json           print one JSON object on stdout
--version        the version and commit
--help           this text

Exit status: 0 a certified mesh (written when -o is given); 1 the algorithm failed or the mesh
is not certified (the reason on standard error; nothing written); 2 bad input or usage, an
estimate above --max-triangles, or an output that cannot be written (nothing written).
)";


std::string counts_json(const std::array<std::size_t, 5>& bins) {
  std::vector<std::string> items;
  for (const std::size_t b : bins) items.push_back(skinmesh::cli::json_number(b));
  return skinmesh::cli::json_array(items);
}

std::string quality_json(const skinmesh::tet::TetQuality& q) {
  skinmesh::cli::JsonObject o;
  o.number("tets", q.tets)
      .number("radius_edge_max", q.radius_edge_max)
      .add("radius_edge_histogram", counts_json(q.radius_edge_histogram))
      .number("min_dihedral_deg", q.min_dihedral_deg)
      .number("max_dihedral_deg", q.max_dihedral_deg)
      .add("dihedral_histogram", counts_json(q.dihedral_histogram))
      .number("skinny", q.skinny)
      .number("slivers", q.slivers)
      .number("volume", q.volume);
  return o.text();
}

std::string region_name(const skinmesh::tet::RegionSummary& r) {
  using namespace skinmesh::tet;
  if (r.region == kBodyRegion) return "body";
  if (r.region == kSolventRegion) return "solvent";
  return "cavity " + std::to_string(r.region - kFirstCavityRegion);
}

}  // namespace

int main(int argc, char** argv) {
  skinmesh::base::use_huge_page_heap();  // (huge_heap.hpp: fewer page faults)
  using namespace skinmesh;
  cli::SphereInput in;
  bool json = false;
  cli::SurfaceOptions so;
  // A usage error, before any work: the cavities' skins alone bound no body.
  so.cavities_only_refused =
      "--cavities only has no body to mesh (the volume mesh needs the outer skin); use keep, or "
      "remove to fill the voids.";
  std::string output, output_format;
  mesh::SampleOptions& opt = so.sample;
  tet::TetOptions topt;
  cli::parse_options(
      argc, argv, kTool, cli::SphereInput::help_text(kUsage, kOptions),
      [&](const std::string& a, auto&& value) {
        if (so.parse(kTool, a, value)) return true;
        if (a == "--json") {
          json = true;
        } else if (a == "-o" || a == "--output") {
          output = value();
          if (output != "-" && !tet::tet_format_from_path(output)) {
            cli::usage_error(kTool, "unknown tetrahedral mesh format of " + output + " (" +
                                        tet::tet_format_names() + ")");
          }
        } else if (a == "--output-format") {
          output_format = value();
        } else if (a == "--ratio") {
          topt.ratio = cli::parse_finite(kTool, a, value());
        } else if (a == "--sliver-angle") {
          topt.sliver_angle_deg = cli::parse_finite(kTool, a, value());
        } else if (a == "--improve-angle") {
          topt.improve_angle_deg = cli::parse_finite(kTool, a, value());
        } else if (a == "--box") {
          topt.box_margin = cli::parse_finite(kTool, a, value());
          if (!(topt.box_margin > 0)) {
            cli::usage_error(kTool, "--box needs a positive margin, got " +
                                        cli::json_number(topt.box_margin) + ".");
          }
        } else if (a == "--no-exude") {
          topt.exude = false;
        } else if (a == "--no-cleanup") {
          topt.cleanup = false;
        } else {
          return in.parse(kTool, a, value);
        }
        return true;
      });
  so.check(kTool);
  if (const std::string why = tet::check_options(topt); !why.empty()) cli::usage_error(kTool, why);
  tet::TetFormat format{};
  if (output == "-") {
    if (output_format.empty()) cli::usage_error(kTool, "-o - needs --output-format.");
    const auto f = tet::tet_format_from_path("stdout." + output_format);
    if (!f) {
      cli::usage_error(kTool, "--output-format needs one of " + tet::tet_format_names() +
                                  ", got '" + output_format + "'");
    }
    format = *f;
    if (tet::tet_output_paths("stdout." + output_format, format).size() != 1) {
      cli::usage_error(kTool, "the " + output_format +
                                  " format is several files and cannot go to standard output.");
    }
  } else if (!output_format.empty()) {
    cli::usage_error(kTool, "--output-format names the format of -o - only.");
  } else if (!output.empty()) {
    format = *tet::tet_format_from_path(output);
    cli::check_writable(kTool, tet::tet_output_paths(output, format));
  }
  std::ostream& report = output == "-" ? std::cerr : std::cout;

  const std::vector<WeightedPoint> spheres = in.load(kTool);
  topt.progress_seconds = opt.progress_seconds;

  using clock = std::chrono::steady_clock;
  auto secs = [](clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  const auto t0 = clock::now();
  // The skin, the surface and the tetrahedra in the exact local frame (skin/local_frame.hpp),
  // as skin-mesh builds its surface; the vertices go back to the input's coordinates before
  // the certificates, which are taken on them.
  const skin::LocalFrame frame = skin::local_frame(spheres);
  const skin::Skin sk(frame.spheres, {so.shrink});
  if (const int status = cli::refuse_skin(kTool, sk, frame, so); status != 0) return status;
  const mesh::SizeEstimate estimate = mesh::estimate_size(sk, opt.gamma);  // for the report
  mesh::SampleResult r;
  // The samples' Delaunay triangulation (the sculpture's) is built on the second core while
  // the surface mesher makes them (tet/sample_stream.hpp).
  tet::SampleStream stream;
  try {
    r = mesh::sample_mesh(sk, opt, &stream);
  } catch (const std::exception& e) {
    std::cerr << kTool << ": the surface mesher failed: " << e.what() << "; nothing was written.\n";
    return 1;
  }
  const auto t1 = clock::now();
  // The surface's certificate, as skin-mesh takes it (on the coordinates the file stores),
  // runs on a second thread while the tetrahedra are made from the surface as built.
  const bool moved = !so.local_frame && (frame.exponent != 0 || !(frame.offset == Vec3{}));
  mesh::SurfaceMesh surface_written = r.mesh;
  if (moved) {
    for (Point3& p : surface_written.positions) p = frame.to_input(p);
    for (double& rho : surface_written.rho) rho = frame.length_to_input(rho);
  }
  const std::size_t expected = mesh::meshed_components(sk, opt.cavities);
  mesh::MeshClaims claims;
  claims.components = expected;
  if (opt.cavities == mesh::Cavities::kKeep) claims.euler = sk.euler();
  claims.angle_bound_deg = r.angle_bound_deg;
  mesh::MeshCertificate cert;
  base::Background surface_check([&] { cert = mesh::certify(surface_written, claims, &r.topology); });
  tet::TetResult tr;
  try {
    tr = tet::tet_mesh(sk, r, opt, topt, &stream);
  } catch (const std::invalid_argument& e) {  // an option this molecule cannot take: exit 2
    std::cerr << kTool << ": " << e.what() << "; nothing was written.\n";
    return 2;
  } catch (const std::exception& e) {  // a step that cannot be carried out: exit 1
    std::cerr << kTool << ": the tetrahedral mesher failed: " << e.what()
              << "; nothing was written.\n";
    return 1;
  }
  const auto t2 = clock::now();
  // The mesh as written: the built one in the input's coordinates (TetResult keeps it as
  // built, which the certificate reads too), unless --local-frame.
  tet::TetMesh moved_mesh;
  if (moved) {
    moved_mesh = tr.mesh;
    for (Point3& p : moved_mesh.positions) p = frame.to_input(p);
    for (double& w : moved_mesh.weights) w = frame.area_to_input(w);  // squared lengths
  }
  const tet::TetMesh& written = moved ? moved_mesh : tr.mesh;
  auto volume = [&](double v) { return so.local_frame ? v : frame.volume_to_input(v); };

  // The certificates: the surface's (from its thread), then the tetrahedra's.
  const std::vector<std::string> tet_failures =
      tet::certify_tets(written, surface_written, tr, topt.ratio, topt.sliver_angle_deg);
  surface_check.wait();
  std::vector<std::string> failures;
  for (const std::string& f : cert.failures) failures.push_back("the surface: " + f);
  failures.insert(failures.end(), tet_failures.begin(), tet_failures.end());
  if (topt.box_margin > 0 && tr.stats.box_vertices == 0) {
    failures.push_back("--box was asked for, and the mesh has no box");
  }
  const bool ok = failures.empty();
  const auto t3 = clock::now();

  bool wrote = false;
  if (ok && !output.empty()) {
    try {
      if (output == "-") {
        tet::write_tet_mesh(written, std::cout, format);
        std::cout.flush();
        if (!std::cout) throw std::runtime_error("standard output refused the mesh");
      } else {
        tet::write_tet_mesh(written, output, format);
      }
      wrote = true;
    } catch (const std::invalid_argument& e) {  // a mesh no format can hold: the mesher's fault
      std::cerr << kTool << ": the mesh cannot be written: " << e.what()
                << "; nothing was written.\n";
      return 1;
    } catch (const std::exception& e) {  // the file system or the stream refused it
      std::cerr << kTool << ": " << e.what() << "\n";
      return 2;
    }
  }
  const auto t4 = clock::now();
  const tet::TetStats& st = tr.stats;
  // The box's triangles as the mesh has them (the faces with a box marker).
  const auto box_faces =
      static_cast<std::size_t>(std::count_if(written.face_marker.begin(), written.face_marker.end(),
                                             [](std::uint32_t m) { return m >= tet::kBoxMarker; }));
  // The report's figures in the written mesh's units (ratios and angles do not scale).
  tet::TetQuality stage[3] = {tr.t0, tr.refined, tr.final};
  for (tet::TetQuality& s : stage) s.volume = volume(s.volume);
  const tet::TetQuality& q = stage[2];
  double surface_area = 0, surface_volume = 0;
  for (const mesh::Measures& m : cert.measures) {
    surface_area += m.area;
    surface_volume += m.volume;
  }

  if (json) {
    cli::JsonObject o;
    std::vector<std::string> regions, fails, notes;
    for (const tet::RegionSummary& s : tr.regions) {
      regions.push_back(cli::JsonObject{}
                            .number("region", s.region)
                            .string("name", region_name(s))
                            .number("tets", s.tets)
                            .number("volume", volume(s.volume))
                            .text());
    }
    for (const std::string& f : failures) fails.push_back(cli::JsonObject::str(f));
    for (const std::string& n : st.sculpture_notes) notes.push_back(cli::JsonObject::str(n));
    std::vector<std::string> angle_bins;
    for (const std::size_t b : cert.histogram.bins) angle_bins.push_back(cli::json_number(b));
    o.string("version", std::string(cli::kVersion) + " (commit " + cli::kCommit + ")");
    in.add_json(o);
    o.number("spheres", spheres.size())
        .number("vertices", tr.mesh.vertex_count())
        .number("tets", tr.mesh.tet_count())
        .number("faces", tr.mesh.faces.size())
        .number("radius_edge_max", q.radius_edge_max)
        .add("radius_edge_histogram", counts_json(q.radius_edge_histogram))
        .number("min_dihedral_deg", q.min_dihedral_deg)
        .number("max_dihedral_deg", q.max_dihedral_deg)
        .add("dihedral_histogram", counts_json(q.dihedral_histogram))
        .number("skinny", q.skinny)
        .number("slivers", q.slivers)
        .number("volume", q.volume)
        .add("t0", quality_json(stage[0]))
        .add("refined", quality_json(stage[1]))
        .add("final", quality_json(stage[2]))
        .add("regions", cli::json_array(regions))
        .number("ratio", topt.ratio)
        .number("sliver_angle_deg", topt.sliver_angle_deg)
        .number("improve_angle_deg", topt.improve_angle_deg)
        .add("box", topt.box_margin > 0 ? cli::json_number(topt.box_margin) : "null")
        .boolean("exude", topt.exude)
        .boolean("cleanup", topt.cleanup)
        .number("theorem_bound", st.theorem_bound)
        .number("steiner_points", st.steiner_points)
        .number("box_points", st.box_points)
        .number("protected_skips", st.protected_skips)
        .number("outside_skips", st.outside_skips)
        .number("veto_skips", st.veto_skips)
        .number("skinny_left", st.skinny_left)
        .number("sculpture_mismatches", st.sculpture_mismatches)
        .number("sculpture_flat_surface_mismatches", st.sculpture_flat_surface_mismatches)
        .number("sculpture_filled", st.sculpture_filled)
        .boolean("sculpture_streamed", st.streamed_triangulation)
        .add("sculpture_notes", cli::json_array(notes))
        .number("slivers_refined", st.slivers_refined)
        .number("slivers_surface", st.slivers_surface)
        .number("pumped_vertices", st.pumped_vertices)
        .number("pump_flips", st.pump_flips)
        .number("slivers_after_pumping", st.slivers_after_pumping)
        .number("cleanup_points", st.cleanup_points)
        .number("cleanup_weighted_points", st.cleanup_weighted)
        .number("cleanup_trials", st.cleanup_trials)
        .number("slivers_left", st.slivers_left)
        .number("slivers_left_surface", st.slivers_left_surface)
        .number("box_vertices", st.box_vertices)
        .number("box_triangles", box_faces)
        .boolean("certified", ok)
        .add("failures", cli::json_array(fails))
        .add("surface", cli::JsonObject{}
                            .number("vertices", r.mesh.vertex_count())
                            .number("triangles", r.mesh.triangle_count())
                            .number("components", cert.topology.components)
                            .number("euler", cert.topology.euler)
                            .number("skin_euler", sk.euler())
                            .number("min_angle_deg", cert.min_angle_deg)
                            .number("angle_bound_deg", r.angle_bound_deg)
                            .add("angle_histogram", cli::json_array(angle_bins))
                            .number("area", surface_area)
                            .number("volume", surface_volume)
                            .boolean("certified", cert.holds())
                            .number("samples", r.stats.samples)
                            .text())
        .number("estimated_triangles", estimate.triangles)
        .add("local_frame", cli::local_frame_json(frame, so.local_frame))
        .number("gamma", opt.gamma)
        .number("epsilon", opt.epsilon)
        .number("shrink", so.shrink)
        .string("termination", opt.termination == mesh::Termination::kCover ? "cover" : "epsilon")
        .string("cavities", opt.cavities == mesh::Cavities::kKeep
                                ? "keep"
                                : (opt.cavities == mesh::Cavities::kRemove ? "remove" : "only"))
        .add("output", wrote ? cli::JsonObject::str(output) : "null")
        .number("seconds_surface", secs(t0, t1))
        .number("seconds_sculpture", st.seconds_sculpture)
        .number("seconds_refinement", st.seconds_refinement)
        .number("seconds_exudation", st.seconds_exudation)
        .number("seconds_cleanup", st.seconds_cleanup)
        .number("seconds_tets", secs(t1, t2))
        .number("seconds_certificate", secs(t2, t3))
        .number("seconds_write", secs(t3, t4))
        .number("tets_per_second",
                static_cast<double>(tr.mesh.tet_count()) / std::max(secs(t0, t4), 1e-9))
        .number("seconds", secs(t0, t4));
    report << o.text() << "\n";
  } else {
    if (!in.random) {
      report << "input            " << (in.path == "-" ? "standard input" : in.path) << ": "
             << in.report.atoms_read() << " read, " << in.report.atoms_skipped() << " skipped\n";
    }
    report << "spheres          " << spheres.size() << "\n"
           << "surface          " << r.mesh.vertex_count() << " vertices, "
           << r.mesh.triangle_count() << " triangles, min angle " << cert.min_angle_deg
           << " degrees (bound " << r.angle_bound_deg << ")\n"
           << "mesh             " << tr.mesh.vertex_count() << " vertices, " << q.tets
           << " tetrahedra (" << st.steiner_points << " Steiner points, " << st.cleanup_points
           << " for slivers)\n"
           << "radius-edge      max " << q.radius_edge_max << " (c " << topt.ratio
           << ", Theorem 5.3.1's bound " << st.theorem_bound << "); " << st.skinny_left
           << " skinny left protected\n"
           << "dihedral         " << q.min_dihedral_deg << " to " << q.max_dihedral_deg
           << " degrees; " << q.slivers << " slivers (below " << topt.sliver_angle_deg << ")\n";
    for (const tet::RegionSummary& s : tr.regions) {
      report << "  region " << s.region << " (" << region_name(s) << "): " << s.tets
             << " tetrahedra, volume " << volume(s.volume) << "\n";
    }
    report << "certified        " << (ok ? "yes" : "no") << "\n";
    if (so.local_frame) {
      report << "local frame      the vertices less (" << frame.offset.x << ", " << frame.offset.y
             << ", " << frame.offset.z << "), scaled by 2^" << -frame.exponent << "\n";
    }
    if (wrote) report << "written          " << output << "\n";
    report << "seconds          " << secs(t0, t4) << " (surface " << secs(t0, t1) << ", sculpture "
           << st.seconds_sculpture << ", refinement " << st.seconds_refinement << ", exudation "
           << st.seconds_exudation << ", cleanup " << st.seconds_cleanup << ", certificate "
           << secs(t2, t3) << ", write " << secs(t3, t4) << ")\n";
  }
  if (!ok) {
    std::string why;
    for (std::size_t i = 0; i < failures.size(); ++i) why += (i ? "; " : "") + failures[i];
    std::cerr << kTool << ": the mesh is not certified: " << why << "."
              << (output.empty() ? "" : " Nothing was written.") << "\n";
    return 1;
  }
  if (!so.quiet && secs(t0, t4) >= so.progress_seconds) {
    std::cerr << kTool << ": done: " << q.tets << " tetrahedra, " << tr.mesh.vertex_count()
              << " vertices in " << secs(t0, t4) << " s\n";
  }
  return 0;
}
