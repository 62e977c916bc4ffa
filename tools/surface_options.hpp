// SPDX-License-Identifier: MIT
// The surface mesher's options and the output check that skin-mesh and skin-tet share: one
// parser, so the two tools take them with the same names, values and messages (docs/tools.md).
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "cli.hpp"
#include "skinmesh/mesh/sample_mesher.hpp"
#include "skinmesh/mesh/size_estimate.hpp"
#include "skinmesh/skin/local_frame.hpp"
#include "skinmesh/skin/skin.hpp"

namespace skinmesh::cli {

struct SurfaceOptions {
  mesh::SampleOptions sample;
  double shrink = 0.5;
  double max_triangles = 5e7;  // 0: no limit
  double progress_seconds = 3;
  bool quiet = false;
  bool local_frame = false;  // --local-frame: output in the skin's local frame
  // skin-tet has no use for the cavities alone: `--cavities only` is then a usage error
  // with this reason.
  std::string cavities_only_refused;

  // One of --gamma --epsilon --shrink --max-triangles --termination --no-scaffold --cavities
  // --quiet --progress --local-frame; false for anything else. Exits 2 on a bad value.
  template <class Value>
  bool parse(const std::string& tool, const std::string& a, Value&& value) {
    if (a == "--gamma") {
      sample.gamma = parse_finite(tool, a, value());
    } else if (a == "--epsilon") {
      sample.epsilon = parse_finite(tool, a, value());
    } else if (a == "--shrink") {
      shrink = parse_finite(tool, a, value());
      if (!(shrink > 0 && shrink < 1)) {
        usage_error(tool, "--shrink needs a number strictly between 0 and 1, got " +
                              json_number(shrink) + ".");
      }
    } else if (a == "--max-triangles") {
      max_triangles = static_cast<double>(parse_count(tool, a, value()));
    } else if (a == "--termination") {
      const std::string v = value();
      if (v == "cover") {
        sample.termination = mesh::Termination::kCover;
      } else if (v == "epsilon") {
        sample.termination = mesh::Termination::kEpsilon;
      } else {
        usage_error(tool, "--termination needs cover or epsilon, got '" + v + "'.");
      }
    } else if (a == "--no-scaffold") {
      sample.scaffold = false;
    } else if (a == "--cavities") {
      const std::string v = value();
      if (v == "keep") {
        sample.cavities = mesh::Cavities::kKeep;
      } else if (v == "remove") {
        sample.cavities = mesh::Cavities::kRemove;
      } else if (v == "only" && cavities_only_refused.empty()) {
        sample.cavities = mesh::Cavities::kOnly;
      } else if (v == "only") {
        usage_error(tool, cavities_only_refused);
      } else {
        usage_error(tool, cavities_only_refused.empty()
                              ? "--cavities needs keep, remove or only, got '" + v + "'."
                              : "--cavities needs keep or remove, got '" + v + "'.");
      }
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--progress") {
      progress_seconds = parse_finite(tool, a, value());
      if (!(progress_seconds > 0)) {
        usage_error(tool, "--progress needs a positive number of seconds, got " +
                              json_number(progress_seconds) + ".");
      }
    } else if (a == "--local-frame") {
      local_frame = true;
    } else {
      return false;
    }
    return true;
  }

  // After parsing: the parameters Chapter 4's guarantees need (exit 2 otherwise), and the
  // progress interval in the sampling options.
  void check(const std::string& tool) {
    if (const std::string why = mesh::check_parameters(sample.gamma, sample.epsilon);
        !why.empty()) {
      usage_error(tool, why);
    }
    // Chapter 4's guarantees rest on rho being 1-Lipschitz and on the homeomorphism theorem
    // for skins with s = 1/2 (Theorem 4.2.1); for other s neither holds (docs/thesis.md).
    if (const std::string why = mesh::check_shrink(shrink); !why.empty()) {
      usage_error(tool, "--shrink: " + why);
    }
    sample.progress_seconds = quiet ? 0 : progress_seconds;
    sample.progress_label = tool;
  }
};

// Exit 2 for a path that cannot be written, before any work: each file's directory must exist
// and be writable (the files are written at the end, through temporaries beside them), and no
// file may be a directory.
inline void check_writable(const std::string& tool, const std::vector<std::string>& targets) {
  for (const std::string& t : targets) {
    std::filesystem::path dir = std::filesystem::path(t).parent_path();
    if (dir.empty()) dir = ".";
    std::error_code ec;
    std::string why;
    if (!std::filesystem::is_directory(dir, ec)) {
      why = "the directory " + dir.string() + " does not exist";
    } else if (::access(dir.c_str(), W_OK) != 0) {
      why = "the directory " + dir.string() + " is not writable";
    } else if (std::filesystem::is_directory(t, ec)) {
      why = "it is a directory";
    }
    if (!why.empty()) {
      std::cerr << tool << ": cannot write " << t << ": " << why << ".\n";
      std::exit(2);
    }
  }
}

// What refuses a skin before meshing, as an exit status (0: mesh it), the reason on stderr:
// a singular skin (1: tangent balls or a zero radius make it no smooth surface, so the
// mesher's theory does not apply, said before meshing rather than after); a skin component
// not found (1: each is a component or a bounded void of the dual complex, b0 + b2 of them,
// and one missing would be missing from the mesh and from its certificate); an estimated
// surface above --max-triangles (2).
inline int refuse_skin(const std::string& tool, const skin::Skin& sk,
                       const skin::LocalFrame& frame, const SurfaceOptions& so) {
  if (!sk.singular_points().empty()) {
    const skin::MixedCell c = sk.singular_points().front();
    const Point3 z = frame.to_input(sk.centre(c));
    std::cerr << tool << ": the skin is singular at " << sk.singular_points().size()
              << " point(s), the first at (" << z.x << ", " << z.y << ", " << z.z
              << ") (the centre of a mixed cell of dimension " << int{c.dim}
              << " whose weight is zero: tangent or zero-radius balls); it is no smooth "
                 "surface and cannot be meshed with the guarantees.\n";
    return 1;
  }
  const auto& betti = sk.dual_topology().betti;
  if (sk.components().size() != static_cast<std::size_t>(betti[0] + betti[2])) {
    std::cerr << tool << ": found " << sk.components().size() << " skin components where the "
              << "dual complex has " << betti[0] + betti[2] << " (b0 + b2); nothing was meshed.\n";
    return 1;
  }
  const mesh::SizeEstimate estimate = mesh::estimate_size(sk, so.sample.gamma);
  if (so.max_triangles > 0 && estimate.triangles > so.max_triangles) {
    std::ostringstream about;  // "inf" beyond the doubles, where an integer cast is undefined
    about << std::fixed << std::setprecision(0) << estimate.triangles;
    std::cerr << tool << ": the surface mesh would have about " << about.str() << " triangles ("
              << estimate.solid_angle / (4 * M_PI) << " spheres' worth of sphere patches at gamma "
              << so.sample.gamma << "), more than --max-triangles "
              << static_cast<long long>(so.max_triangles) << "; raise --gamma or --max-triangles.\n";
    return 2;
  }
  return 0;
}

// The reports' "local_frame" object: the exact frame's offset and exponent, and whether the
// output is written in it (--local-frame).
inline std::string local_frame_json(const skin::LocalFrame& frame, bool output) {
  return JsonObject{}
      .add("offset", json_array({json_number(frame.offset.x), json_number(frame.offset.y),
                                 json_number(frame.offset.z)}))
      .number("exponent", frame.exponent)
      .boolean("output", output)
      .text();
}

}  // namespace skinmesh::cli
