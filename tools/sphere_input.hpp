// SPDX-License-Identifier: MIT
// The sphere input every tool shares (docs/design.md §5): a file (.xyzr, .pqr, .pdb/.ent, mmCIF
// .cif/.mmcif) with the molecular options, or --random N spheres; one parser and one help text
// for all tools.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "cli.hpp"
#include "skinmesh/kernel/types.hpp"
#include "skinmesh/skin/molecule_io.hpp"

namespace skinmesh::cli {

struct SphereInput {
  // A tool's --help: its usage, these input options, then its own options.
  static std::string help_text(const char* usage, const char* options) {
    std::string h = usage;
    h += kHelp;
    h += options;
    return h;
  }
  static constexpr const char* kHelp =
      R"(INPUT            .xyzr ("x y z r" per line, # comments; the weight is r*r), .pqr (radius from
                 the file), .pdb/.ent or mmCIF .cif/.mmcif (radius from a table); molecules
                 get the thesis's molecular skin radius sqrt(2) * (r_vdw + probe)
--probe P        probe radius for molecules, default 1.4 (A); 0 for van der Waals balls
--radius-scale F default sqrt(2); 1 for van der Waals balls
--radii T        bondi (default) or rowland-taylor
--model N        the PDB model to read (default: the first)
--hydrogens      keep hydrogens; --waters  keep waters
--random N       N random spheres instead: centres uniform in the unit cube, radii uniform
                 in [0, 0.5 N^(-1/3)] (about half the mean spacing); --seed S (default 1)
)";

  std::string path;
  bool random = false;
  unsigned long long n_random = 0, seed = 1;
  skin::MoleculeOptions molecule;

  // Consumes option `a` (reading its value through `value`) when it is an input option or
  // the INPUT path; false for anything else. Exits 2 on a bad value.
  template <class Value>
  bool parse(const std::string& tool, const std::string& a, Value&& value) {
    if (a == "--random") {
      random = true;
      n_random = parse_count(tool, a, value());
      if (n_random == 0) usage_error(tool, "--random needs at least one sphere");
    } else if (a == "--seed") {
      seed = parse_count(tool, a, value());
    } else if (a == "--probe" || a == "--radius-scale") {
      const std::string v = value();
      double x = 0;
      if (base::parse_c_finite(v, x) != base::ParseStatus::kOk || x < 0) {
        usage_error(tool, a + " needs a non-negative number, got '" + v + "'");
      }
      (a == "--probe" ? molecule.probe : molecule.radius_scale) = x;
    } else if (a == "--radii") {
      const std::string v = value();
      if (v == "bondi")
        molecule.table = skin::RadiusTable::kBondi;
      else if (v == "rowland-taylor")
        molecule.table = skin::RadiusTable::kRowlandTaylor;
      else
        usage_error(tool, "--radii must be bondi or rowland-taylor, got '" + v + "'");
    } else if (a == "--model") {
      molecule.model = static_cast<int>(parse_count(tool, a, value()));
    } else if (a == "--hydrogens") {
      molecule.hydrogens = true;
    } else if (a == "--waters") {
      molecule.waters = true;
    } else if (!a.empty() && a[0] != '-') {
      if (!path.empty()) usage_error(tool, "more than one input file");
      path = a;
    } else {
      return false;
    }
    return true;
  }

  // The spheres, or exit 2 with the reader's message (file, line, field).
  std::vector<WeightedPoint> load(const std::string& tool) const {
    if (random == !path.empty()) usage_error(tool, "give either an INPUT file or --random N");
    std::vector<WeightedPoint> spheres;
    if (random) {
      std::mt19937_64 rng(seed);
      std::uniform_real_distribution<double> unit(0, 1);
      const double rmax = 0.5 / std::cbrt(static_cast<double>(n_random));
      std::uniform_real_distribution<double> radius(0, rmax);
      spheres.resize(n_random);
      for (auto& s : spheres) {
        s.p = {unit(rng), unit(rng), unit(rng)};
        const double r = radius(rng);
        s.w = r * r;
      }
      return spheres;
    }
    try {
      skin::MoleculeReport report;
      spheres = skin::read_spheres_file(path, molecule, &report);
      for (const auto& w : report.warnings) std::cerr << tool << ": warning: " << w << "\n";
      if (report.duplicates_removed > 0) {
        std::cerr << tool << ": " << report.duplicates_removed
                  << " exactly duplicated atoms kept once\n";
      }
    } catch (const skin::InputError& e) {
      std::cerr << tool << ": " << e.what() << "\n";
      std::exit(2);
    }
    return spheres;
  }
};

}  // namespace skinmesh::cli
