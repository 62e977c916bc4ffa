// SPDX-License-Identifier: MIT
// skin-info: the skin surface of a set of spheres -- its mixed complex, components, Euler
// characteristic (Lemma 3.2.1) checked against the critical points of a height function
// (thesis §3.2), and its bounding box.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cli.hpp"
#include "skinmesh/base/huge_heap.hpp"
#include "skinmesh/morse/critical_points.hpp"
#include "skinmesh/morse/morse_smale.hpp"
#include "skinmesh/morse/simplify.hpp"
#include "skinmesh/skin/local_frame.hpp"
#include "skinmesh/skin/skin.hpp"
#include "sphere_input.hpp"

namespace {

constexpr const char* kTool = "skin-info";

constexpr const char* kUsage = R"(usage: skin-info INPUT [options]
       skin-info --random N [--seed S] [options]

The skin surface of the spheres for a shrink factor s: the mixed cells (one per simplex of
the weighted Delaunay triangulation), the components of the skin (the outer skin of every
component of the dual complex and the skin of every void, each with a point on it and the
outward normal there), the Euler characteristic of the skin (twice that of the dual complex,
Lemma 3.2.1), the minima, saddles and maxima of a height function on it (their alternating
sum must equal the Euler characteristic), and the skin's bounding box. With --morse-smale,
also the Morse-Smale complex of the height function (thesis §3.3: four arcs traced from each
saddle) and its check: every region a quadrangle min-saddle-max-saddle, no two arcs crossing.

)";

constexpr const char* kOptions =
    R"(--shrink S       the shrink factor s, 0 < s < 1 (default 0.5, the molecular skin)
--direction X,Y,Z   the height direction for the critical points (default 0,1,0: the
                 thesis's y); degenerate critical points are reported, and then counted
                 for a direction tilted by about 1e-6 rad
--morse-smale    trace the Morse-Smale complex of the height function and check it (exit 1
                 when it is not consistent, with the first thing wrong)
--json           print one JSON object on stdout
--help           this text

Exit status: 0 success, 1 failure of the algorithm (with the reason), 2 bad input or usage.
)";

std::string vec_json(double x, double y, double z) {
  using skinmesh::cli::json_number;
  return skinmesh::cli::json_array({json_number(x), json_number(y), json_number(z)});
}

}  // namespace

int main(int argc, char** argv) {
  skinmesh::base::use_huge_page_heap();  // (huge_heap.hpp: fewer page faults)
  using namespace skinmesh;
  cli::SphereInput in;
  bool json = false;
  bool with_complex = false;
  double shrink = 0.5;
  Vec3 direction{0, 1, 0};
  cli::parse_options(
      argc, argv, kTool, cli::SphereInput::help_text(kUsage, kOptions),
      [&](const std::string& a, auto&& value) {
        if (a == "--morse-smale") {
          with_complex = true;
        } else if (a == "--json") {
          json = true;
        } else if (a == "--shrink") {
          shrink = cli::parse_finite(kTool, a, value());
          if (!(shrink > 0 && shrink < 1)) {
            cli::usage_error(kTool, "--shrink needs a number strictly between 0 and 1, got " +
                                        cli::json_number(shrink) + ".");
          }
        } else if (a == "--direction") {
          const std::string v = value();
          std::stringstream ss(v);
          std::string part;
          double c[3];
          int k = 0;
          while (std::getline(ss, part, ',')) {
            if (k == 3)
              cli::usage_error(kTool, "--direction needs three numbers X,Y,Z, got '" + v + "'.");
            c[k++] = cli::parse_finite(kTool, "--direction", part);
          }
          if (k != 3)
            cli::usage_error(kTool, "--direction needs three numbers X,Y,Z, got '" + v + "'.");
          direction = {c[0], c[1], c[2]};
          if (!(norm(direction) > 0)) cli::usage_error(kTool, "--direction must not be zero.");
        } else {
          return in.parse(kTool, a, value);
        }
        return true;
      });
  const std::vector<WeightedPoint> spheres = in.load(kTool);
  const bool progress = spheres.size() > 100000;

  using clock = std::chrono::steady_clock;
  auto secs = [](clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  const auto t0 = clock::now();
  if (progress) std::cerr << kTool << ": mixed complex of " << spheres.size() << " spheres...\n";
  // The skin in the exact local frame (skin/local_frame.hpp): far from the origin the
  // tolerances are relative to the shape again; points are reported in the input's coordinates.
  const skin::LocalFrame frame = skin::local_frame(spheres);
  const skin::Skin sk(frame.spheres, {shrink});
  const auto t1 = clock::now();
  if (progress) std::cerr << kTool << ": critical points and bounding box...\n";
  const morse::SkinSummary summary = morse::summarize(sk, direction);
  const morse::CriticalCounts& cc = summary.counts;
  const morse::Box& box = summary.box;
  const auto t2 = clock::now();
  // The Morse-Smale complex, in the local frame (its problems' points are in that frame).
  const bool traced = with_complex && sk.singular_points().empty() && cc.euler() == sk.euler();
  if (traced && spheres.size() > 10000)
    std::cerr << kTool << ": Morse-Smale complex of " << cc.saddle << " saddles...\n";
  const morse::MorseSmaleComplex msc =
      traced ? morse::morse_smale_complex(sk, direction) : morse::MorseSmaleComplex{};
  morse::MorseSmaleRegions regions;
  const std::vector<std::string> problems =
      traced ? morse::check_morse_smale(sk, msc, &regions) : std::vector<std::string>{};
  const bool complex_consistent = traced && msc.ok && problems.empty();
  const auto t3 = clock::now();
  // The contraction of noisy pairs (thesis §3.3, simplify.hpp), on a consistent complex only.
  const morse::SimplifiedComplex simple =
      complex_consistent ? morse::simplify_morse_smale(sk, msc, morse::kProtectingFactor, &problems)
                         : morse::SimplifiedComplex{};
  const auto t4 = clock::now();

  const auto cells = sk.mixed_cells();
  const auto& topo = sk.dual_topology();
  // A singular skin (tangent balls, zero radii) is no surface: the identities are not checked.
  const bool singular = !sk.singular_points().empty();
  const bool consistent = cc.euler() == sk.euler();
  const std::size_t expected_components = static_cast<std::size_t>(topo.betti[0] + topo.betti[2]);

  if (json) {
    cli::JsonObject o;
    std::vector<std::string> comps;
    for (const skin::SkinComponent& c : sk.components()) {
      cli::JsonObject co;
      const Point3 seed = frame.to_input(c.seed);
      co.string("kind", c.kind == skin::SkinComponent::Kind::kOuter ? "outer" : "cavity")
          .number("body", c.body)
          .add("void", c.region == skin::kNone ? "null" : cli::json_number(c.region))
          .add("seed", vec_json(seed.x, seed.y, seed.z))
          .add("normal", vec_json(c.normal.x, c.normal.y, c.normal.z))
          .add("cell",
               cli::json_array({cli::json_number(c.cell.dim), cli::json_number(c.cell.index)}));
      comps.push_back(co.text());
    }
    std::vector<std::string> cell_items, k_items, betti_items;
    for (const std::size_t n : cells) cell_items.push_back(cli::json_number(n));
    for (const std::size_t n : sk.dual_complex().counts) k_items.push_back(cli::json_number(n));
    for (const long long b : topo.betti) betti_items.push_back(cli::json_number(b));
    cli::JsonObject crit;
    crit.number("min", cc.min)
        .number("saddle", cc.saddle)
        .number("max", cc.max)
        .number("degenerate", cc.degenerate)
        .number("euler", cc.euler())
        .add("direction", vec_json(cc.direction.x, cc.direction.y, cc.direction.z))
        .boolean("perturbed", cc.perturbed);
    cli::JsonObject bb;
    const Point3 lo = frame.to_input(box.lo), hi = frame.to_input(box.hi);
    bb.add("min", vec_json(lo.x, lo.y, lo.z)).add("max", vec_json(hi.x, hi.y, hi.z));
    cli::JsonObject fr;
    fr.add("offset", vec_json(frame.offset.x, frame.offset.y, frame.offset.z))
        .number("exponent", frame.exponent);
    cli::JsonObject ms;
    if (traced) {
      ms.number("vertices", msc.vertices.size())
          .number("arcs", msc.arcs.size())
          .number("joined_arcs", msc.joined_arcs)
          .number("refused_joins", msc.refused_joins)
          .number("shortened_steps", msc.shortened_steps)
          .number("failed_arcs", msc.failed_arcs)
          .number("tilts", msc.tilts)
          .number("perturbations", msc.perturbations)
          .number("steps", msc.steps)
          .number("regions_expected", regions.expected)
          .number("regions_walked", regions.walked)
          .number("quadrangles", regions.quadrangles)
          .number("problems", problems.size())
          .number("crossings", regions.crossings)
          .number("failed", regions.failed_arcs)
          .number("bad_regions", regions.region_problems)
          .boolean("consistent", complex_consistent)
          .number("seconds", secs(t2, t3));
      cli::JsonObject si;
      if (complex_consistent) {
        si.number("min", simple.after.min)
            .number("saddle", simple.after.saddle)
            .number("max", simple.after.max)
            .number("contracted_min", simple.contracted_min)
            .number("contracted_max", simple.contracted_max)
            .number("meeting_before", simple.meeting_before)
            .number("meeting_after", simple.meeting_after)
            .number("refused", simple.refused)
            .number("shrunk", simple.shrunk)
            .boolean("consistent", simple.ok)
            .number("seconds", secs(t3, t4));
      }
      ms.add("simplified", complex_consistent ? si.text() : "null");
    }
    const skin::SkinStats st = sk.stats();
    o.number("spheres", spheres.size())
        .number("redundant", sk.redundant())
        .number("dimension", sk.triangulation().dimension())
        .number("shrink", shrink)
        .add("mixed_cells", cli::json_array(cell_items))
        .number("components", sk.components().size())
        .add("component_list", cli::json_array(comps))
        .add("dual_complex_simplices", cli::json_array(k_items))
        .add("dual_complex_betti", cli::json_array(betti_items))
        .number("dual_complex_euler", sk.dual_complex().euler())
        .number("euler", sk.euler())
        .add("critical_points", crit.text())
        .add("morse_smale", traced ? ms.text() : "null")
        .add("consistent", singular ? "null" : (consistent ? "true" : "false"))
        .number("singular_points", sk.singular_points().size())
        .add("bounding_box", box.empty ? "null" : bb.text())
        .add("local_frame", fr.text())
        .number("bytes", sk.bytes())
        .number("locate_brute_force", st.brute_force)
        .number("seconds_build", secs(t0, t1))
        .number("seconds_triangulation", sk.build_times().triangulation)
        .number("seconds_dual_complex", sk.build_times().dual_complex)
        .number("seconds_mixed_complex", sk.build_times().mixed_complex)
        .number("seconds_components", sk.build_times().components)
        .number("seconds_critical", secs(t1, t2))
        .number("seconds", secs(t0, t4));
    std::cout << o.text() << "\n";
  } else {
    std::cout << "spheres          " << spheres.size() << " (" << sk.redundant()
              << " redundant), shrink " << shrink << "\n"
              << "mixed cells      " << cells[0] << " vertex, " << cells[1] << " edge, " << cells[2]
              << " triangle, " << cells[3] << " tetrahedron\n"
              << "dual complex     betti " << topo.betti[0] << " " << topo.betti[1] << " "
              << topo.betti[2] << ", euler " << sk.dual_complex().euler() << "\n"
              << "skin             " << sk.components().size() << " components, euler "
              << sk.euler() << "\n";
    for (const skin::SkinComponent& c : sk.components()) {
      const Point3 seed = frame.to_input(c.seed);
      std::cout << "  " << (c.kind == skin::SkinComponent::Kind::kOuter ? "outer " : "cavity")
                << " of body " << c.body << ": seed (" << seed.x << ", " << seed.y << ", "
                << seed.z << "), normal (" << c.normal.x << ", " << c.normal.y << ", "
                << c.normal.z << ")\n";
    }
    std::cout << "critical points  " << cc.min << " min, " << cc.saddle << " saddle, " << cc.max
              << " max (sum " << cc.euler() << ")";
    if (cc.degenerate) std::cout << "; " << cc.degenerate << " degenerate, counted tilted";
    std::cout << "\n";
    if (singular) std::cout << "singular points  " << sk.singular_points().size() << "\n";
    if (!box.empty) {
      const Point3 lo = frame.to_input(box.lo), hi = frame.to_input(box.hi);
      std::cout << "bounding box     (" << lo.x << ", " << lo.y << ", " << lo.z << ") - (" << hi.x
                << ", " << hi.y << ", " << hi.z << ")\n";
    }
    if (traced) {
      std::cout << "morse-smale      " << msc.arcs.size() << " arcs (" << msc.joined_arcs
                << " joined), regions " << regions.walked << " of " << regions.expected << " ("
                << regions.quadrangles << " quadrangles), "
                << (complex_consistent ? std::string("consistent")
                                       : std::to_string(problems.size()) + " problems")
                << "\n";
      if (complex_consistent)
        std::cout << "simplified       " << simple.after.min << " min, " << simple.after.saddle
                  << " saddle, " << simple.after.max << " max after "
                  << simple.contracted_min + simple.contracted_max
                  << " contractions of noisy pairs (protecting spheres meeting: "
                  << simple.meeting_before << " before, " << simple.meeting_after << " after; "
                  << simple.shrunk << " radii shrunk), "
                  << (simple.ok ? std::string("consistent") : simple.status) << "\n";
    }
    std::cout << "seconds          " << secs(t0, t4) << " (build " << secs(t0, t1)
              << ", critical points " << secs(t1, t2);
    if (traced) std::cout << ", Morse-Smale complex " << secs(t2, t3);
    if (complex_consistent) std::cout << ", simplification " << secs(t3, t4);
    std::cout << ")\n";
  }
  if (singular) {
    std::cerr << kTool << ": the skin has " << sk.singular_points().size()
              << " singular point(s) (tangent balls or zero radii), where it is no smooth "
                 "surface; its Euler characteristic and components are not checked\n";
    return 0;
  }
  if (!consistent) {
    std::cerr << kTool << ": the critical points sum to " << cc.euler()
              << " but the skin's Euler characteristic is " << sk.euler() << "\n";
    return 1;
  }
  if (with_complex && !complex_consistent) {
    std::cerr << kTool << ": the Morse-Smale complex is not consistent ("
              << (traced ? std::to_string(problems.size()) + " problems; the first: " +
                               (problems.empty() ? msc.status : problems.front()) +
                               " Points are in the local frame.)"
                         : std::string("not traced: the critical points are inconsistent)"))
              << "\n";
    return 1;
  }
  if (complex_consistent && !simple.ok) {
    std::cerr << kTool << ": the simplified Morse-Smale complex is not consistent: "
              << simple.status << "\n";
    return 1;
  }
  if (sk.components().size() != expected_components) {
    std::cerr << kTool << ": found " << sk.components().size() << " skin components, expected "
              << expected_components << " (b0 + b2 of the dual complex)\n";
    return 1;
  }
  return 0;
}
