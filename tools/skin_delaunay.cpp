// SPDX-License-Identifier: MIT
// skin-delaunay: the regular (weighted Delaunay) triangulation of a set of spheres.
#include <chrono>
#include <cmath>
#include <iostream>
#include <string>

#include "cli.hpp"
#include "skinmesh/base/huge_heap.hpp"
#include "skinmesh/base/atomic_file.hpp"
#include "skinmesh/delaunay/regular_triangulation.hpp"
#include "sphere_input.hpp"

namespace {

constexpr const char* kTool = "skin-delaunay";

constexpr const char* kUsage = R"(usage: skin-delaunay INPUT [options]
       skin-delaunay --random N [--seed S] [options]

The regular (weighted Delaunay) triangulation of spheres, exact and unique for any input
(ties broken by a symbolic perturbation keyed by the input index).

)";

constexpr const char* kOptions =
    R"(--unweighted     ignore the radii (Delaunay triangulation of the centres)
--locate L       walk (default) or dag (the insertion-history DAG)
--order O        brio (default: BRIO rounds sorted along a Hilbert curve), hilbert, random,
                 input
--insert M       cavity (default: the conflict region re-coned at once) or flips
                 (Edelsbrunner-Shah: split, then 2-3, 3-2 and 4-1 flips; same result)
--check          run the exact validity check ("valid" in the report; exit 1 if invalid)
--write-cells F  write every finite cell as its four 0-based input indices, one per line
--json           print one JSON object on stdout
--help           this text

Centres spanning fewer than 3 dimensions (1-3 spheres, collinear or coplanar input) give
the triangulation of their line or plane ("dimension" in the report; no cells).

Exit status: 0 success, 1 failure of the algorithm (with the reason), 2 bad input or usage.
)";

}  // namespace

int main(int argc, char** argv) {
  skinmesh::base::use_huge_page_heap();  // (huge_heap.hpp: fewer page faults)
  using namespace skinmesh;
  namespace d = skinmesh::delaunay;
  std::string cells_path;
  bool unweighted = false, check = false, json = false;
  cli::SphereInput in;
  d::TriangulationOptions options;
  cli::parse_options(
      argc, argv, kTool, cli::SphereInput::help_text(kUsage, kOptions),
      [&](const std::string& a, auto&& value) {
        if (a == "--unweighted") {
          unweighted = true;
        } else if (a == "--check") {
          check = true;
        } else if (a == "--json") {
          json = true;
        } else if (a == "--locate") {
          const std::string v = value();
          if (v == "walk")
            options.locator = d::Locator::kWalk;
          else if (v == "dag")
            options.locator = d::Locator::kDag;
          else
            cli::usage_error(kTool, "--locate must be walk or dag, got '" + v + "'.");
        } else if (a == "--order") {
          const std::string v = value();
          if (v == "input")
            options.order = d::InsertionOrder::kInput;
          else if (v == "random")
            options.order = d::InsertionOrder::kRandom;
          else if (v == "hilbert")
            options.order = d::InsertionOrder::kHilbert;
          else if (v == "brio")
            options.order = d::InsertionOrder::kBrioHilbert;
          else
            cli::usage_error(kTool,
                             "--order must be input, random, hilbert or brio, got '" + v + "'.");
        } else if (a == "--insert") {
          const std::string v = value();
          if (v == "cavity")
            options.insertion = d::Insertion::kCavity;
          else if (v == "flips")
            options.insertion = d::Insertion::kFlips;
          else
            cli::usage_error(kTool, "--insert must be cavity or flips, got '" + v + "'.");
        } else if (a == "--write-cells") {
          cells_path = value();
        } else {
          return in.parse(kTool, a, value);
        }
        return true;
      });
  options.seed = in.seed;
  std::vector<WeightedPoint> spheres = in.load(kTool);
  if (unweighted) {
    for (auto& s : spheres) s.w = 0;
  }
  if (spheres.size() > 200000)
    std::cerr << kTool << ": triangulating " << spheres.size() << " spheres...\n";

  const auto start = std::chrono::steady_clock::now();
  d::RegularTriangulation t(options);
  t.insert_all(spheres);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  bool valid = true;
  std::string why;
  if (check) valid = t.is_valid(&why);

  const auto cells = t.finite_cells();
  const std::size_t vertices = t.size() - t.redundant_count();
  // Counts of the triangulated ball (or disk, segment, point) of the centres' affine hull.
  std::size_t facets = 0, edges = 0;
  if (t.dimension() == 3) {
    // Each cell has 4 facets, interior ones shared by two; V - E + F - C = 1.
    const std::size_t hull = t.tds().live_cell_count() - cells.size();
    facets = (4 * cells.size() + hull) / 2;
    edges = vertices + facets - cells.size() - 1;
  } else if (t.dimension() == 2) {
    facets = t.finite_simplices().size();  // V - E + F = 1 for a disk
    edges = vertices + facets - 1;
  } else if (t.dimension() == 1) {
    edges = vertices - 1;
  }
  if (!cells_path.empty()) {
    try {
      base::write_file_atomically(cells_path, [&](std::ostream& out) {
        for (const auto& c : cells) {
          out << c[0] << ' ' << c[1] << ' ' << c[2] << ' ' << c[3] << '\n';
        }
      });
    } catch (const base::AtomicWriteError&) {
      std::cerr << kTool << ": cannot write " << cells_path << "\n";
      return 2;
    }
  }
  const auto& st = t.stats();
  if (json) {
    cli::JsonObject flips;
    flips.number("1-4", st.flip14)
        .number("2-3", st.flip23)
        .number("3-2", st.flip32)
        .number("4-1", st.flip41)
        .number("2-6", st.split_facet)
        .number("n-2n", st.split_edge)
        .number("cavity", st.cavities)
        .number("raise_dimension", st.raises)
        .number("cells_created", st.cells_created)
        .number("cells_destroyed", st.cells_destroyed);
    cli::JsonObject o;
    o.number("spheres", t.size())
        .number("dimension", t.dimension())
        .number("vertices", vertices)
        .number("redundant", t.redundant_count())
        .number("finite_cells", cells.size())
        .number("finite_facets", facets)
        .number("finite_edges", edges)
        .add("flips", flips.text())
        .string("locate", options.locator == d::Locator::kDag ? "dag" : "walk")
        .string("insert", options.insertion == d::Insertion::kFlips ? "flips" : "cavity")
        .number("walk_steps_per_insertion",
                static_cast<double>(st.walk_steps) / static_cast<double>(t.size()))
        .number("bytes_per_vertex", static_cast<double>(t.bytes()) / static_cast<double>(t.size()))
        .number("seconds", seconds);
    if (check) {
      o.boolean("valid", valid);
    } else {
      o.add("valid", "null");
    }
    std::cout << o.text() << "\n";
  } else {
    std::cout << "spheres        " << t.size() << "\n"
              << "dimension      " << t.dimension() << "\n"
              << "vertices       " << vertices << "\n"
              << "redundant      " << t.redundant_count() << "\n"
              << "finite cells   " << cells.size() << "\n"
              << "finite facets  " << facets << "\n"
              << "finite edges   " << edges << "\n"
              << "seconds        " << seconds << "\n";
    if (check) std::cout << "valid          " << (valid ? "yes" : "NO: " + why) << "\n";
  }
  if (!valid) {
    std::cerr << kTool << ": validity check failed: " << why << "\n";
    return 1;
  }
  return 0;
}
