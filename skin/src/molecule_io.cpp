// SPDX-License-Identifier: MIT
// PDB and PQR readers; conventions in molecule_io.hpp.
#include "skinmesh/skin/molecule_io.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <string_view>
#include <tuple>

namespace skinmesh::skin {
namespace {

struct Radius {
  const char* element;
  double bondi, rowland_taylor;  // negative: not in that table
};

// Bondi (1964) van der Waals radii, with Rowland and Taylor (1996) where they published one.
constexpr Radius kRadii[] = {
    {"H", 1.20, 1.10}, {"D", 1.20, 1.10}, {"HE", 1.40, -1},  {"LI", 1.82, -1},   {"C", 1.70, 1.77},
    {"N", 1.55, 1.64}, {"O", 1.52, 1.58}, {"F", 1.47, 1.46}, {"NE", 1.54, -1},   {"NA", 2.27, -1},
    {"MG", 1.73, -1},  {"SI", 2.10, -1},  {"P", 1.80, -1},   {"S", 1.80, 1.81},  {"CL", 1.75, 1.76},
    {"AR", 1.88, -1},  {"K", 2.75, -1},   {"NI", 1.63, -1},  {"CU", 1.40, -1},   {"ZN", 1.39, -1},
    {"GA", 1.87, -1},  {"AS", 1.85, -1},  {"SE", 1.90, -1},  {"BR", 1.85, 1.87}, {"KR", 2.02, -1},
    {"PD", 1.63, -1},  {"AG", 1.72, -1},  {"CD", 1.58, -1},  {"IN", 1.93, -1},   {"SN", 2.17, -1},
    {"TE", 2.06, -1},  {"I", 1.98, 2.03}, {"XE", 2.16, -1},  {"PT", 1.72, -1},   {"AU", 1.66, -1},
    {"HG", 1.55, -1},  {"TL", 1.96, -1},  {"PB", 2.02, -1},  {"U", 1.86, -1},
};

std::string upper(std::string_view s) {
  std::string out;
  for (const char c : s) {
    if (c != ' ') out += static_cast<char>(c >= 'a' && c <= 'z' ? c - 32 : c);
  }
  return out;
}

bool is_letter(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }

std::string shown(std::string_view field) {
  std::string out;
  for (const char ch : field.substr(0, 40)) out += (ch >= 32 && ch < 127) ? ch : '?';
  return out;
}

double parse_coordinate(std::string_view field, const std::string& file, std::size_t line,
                        const char* what) {
  const auto b = field.find_first_not_of(' ');
  const auto e = field.find_last_not_of(' ');
  if (b == std::string_view::npos) {
    throw InputError(file, line, std::string("field ") + what + " is empty");
  }
  const std::string_view t = field.substr(b, e - b + 1);
  double v = 0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || ptr != t.data() + t.size()) {
    throw InputError(file, line,
                     std::string("field ") + what + " is not a number: '" + shown(t) + "'");
  }
  if (!std::isfinite(v)) {
    throw InputError(file, line,
                     std::string("field ") + what + " is not finite: '" + shown(t) + "'");
  }
  return v;
}

bool is_water(const std::string& residue) {
  static const std::set<std::string> kWater = {"HOH", "WAT", "H2O", "DOD", "TIP", "TIP3", "SOL"};
  return kWater.count(residue) > 0;
}

bool is_two_letter_element(const std::string& e) {
  static const std::set<std::string> kTwo = {
      "HE", "LI", "BE", "NE", "NA", "MG", "AL", "SI", "CL", "AR", "CA", "SC", "TI", "CR",
      "MN", "FE", "CO", "NI", "CU", "ZN", "GA", "GE", "AS", "SE", "BR", "KR", "RB", "SR",
      "ZR", "NB", "MO", "TC", "RU", "RH", "PD", "AG", "CD", "IN", "SN", "SB", "TE", "XE",
      "CS", "BA", "LA", "CE", "PR", "ND", "SM", "EU", "GD", "TB", "DY", "HO", "ER", "TM",
      "YB", "LU", "HF", "TA", "RE", "OS", "IR", "PT", "AU", "HG", "TL", "PB", "BI"};
  return kTwo.count(e) > 0;
}

// The element of a PDB atom from its name (columns 13-16) when columns 77-78 are blank: the
// name of a one-letter element starts in column 14, of a two-letter one in column 13; a
// four-character name starting with H in column 13 is a hydrogen (HG12, HD21, ...).
std::string element_from_name(std::string_view name4) {
  if (name4.size() < 2) return upper(name4);
  if (is_letter(name4[0]) && is_letter(name4[1])) {
    const std::string two = upper(name4.substr(0, 2));
    const bool four = name4.size() >= 4 && name4[3] != ' ';
    if ((name4[0] == 'H' || name4[0] == 'h') && four) return "H";
    if (is_two_letter_element(two)) return two;
    return upper(name4.substr(0, 1));
  }
  return is_letter(name4[1]) ? upper(name4.substr(1, 1)) : upper(name4.substr(0, 1));
}

// The element of a PQR atom: names are not column-aligned, so a leading digit is skipped and
// the first letter taken, except for ions whose residue is their name (ZN, CL, CA, ...), where
// a known two-letter element is meant.
std::string pqr_element(const std::string& name, const std::string& residue) {
  std::size_t i = 0;
  while (i < name.size() && !is_letter(name[i])) ++i;
  if (i >= name.size()) return name;
  if (name == residue && is_two_letter_element(name)) return name;
  return name.substr(i, 1);
}

// Keeps exactly duplicated atoms once (same centre, same radius), in file order.
void drop_duplicates(std::vector<Atom>& atoms, MoleculeReport* report) {
  std::set<std::tuple<double, double, double, double>> seen;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    const Atom& a = atoms[i];
    if (!seen.insert({a.centre.x, a.centre.y, a.centre.z, a.radius}).second) continue;
    atoms[kept++] = atoms[i];
  }
  if (report) report->duplicates_removed += atoms.size() - kept;
  atoms.resize(kept);
}

void finish(std::vector<Atom>& atoms, const std::string& name, MoleculeReport* report) {
  drop_duplicates(atoms, report);
  if (atoms.empty()) throw InputError(name, 0, "no atoms");
  if (report) report->atoms = atoms.size();
}

void check_radius(double r, const std::string& name, std::size_t line) {
  if (r < 0) throw InputError(name, line, "negative radius " + std::to_string(r));
  if (r == 0) throw InputError(name, line, "zero radius");
}

}  // namespace

double vdw_radius(const std::string& element, RadiusTable table) {
  const std::string e = upper(element);
  for (const Radius& r : kRadii) {
    if (e == r.element) {
      return table == RadiusTable::kRowlandTaylor && r.rowland_taylor > 0 ? r.rowland_taylor
                                                                          : r.bondi;
    }
  }
  return -1;
}

std::vector<Atom> read_pdb(std::istream& in, const std::string& name,
                           const MoleculeOptions& options, MoleculeReport* report) {
  std::vector<Atom> atoms;
  std::string text;
  std::size_t line = 0;
  int model = 0;  // serial of the current MODEL (0 outside any MODEL record)
  int wanted = options.model;
  bool in_wanted = true;  // atoms outside MODEL records belong to the only model
  bool any_model = false, found = false;
  char altloc = 0;  // the first alternate location letter met
  std::set<std::string> unknown;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const std::string_view rec = std::string_view(text).substr(0, 6);
    if (rec.substr(0, 5) == "MODEL") {
      model = text.size() >= 11 ? std::atoi(text.c_str() + 10) : 0;
      if (wanted == 0) wanted = model;  // the first model met
      in_wanted = model == wanted;
      any_model = true;
      found |= in_wanted;
      continue;
    }
    if (rec.substr(0, 6) == "ENDMDL") {
      in_wanted = false;
      continue;
    }
    if (rec != "ATOM  " && rec != "HETATM") continue;
    if (!in_wanted) {
      if (report) ++report->other_models_skipped;
      continue;
    }
    if (text.size() < 54) {
      throw InputError(name, line,
                       "record too short for its coordinates (" + std::to_string(text.size()) +
                           " characters, 54 needed)");
    }
    const std::string_view t(text);
    Atom a;
    a.line = line;
    a.name = upper(t.substr(12, 4));
    a.residue = upper(t.substr(17, 3));
    const char loc = text[16];
    if (loc != ' ') {
      if (altloc == 0) altloc = loc;
      if (loc != altloc) {
        if (report) ++report->altloc_skipped;
        continue;
      }
    }
    a.centre = {parse_coordinate(t.substr(30, 8), name, line, "x"),
                parse_coordinate(t.substr(38, 8), name, line, "y"),
                parse_coordinate(t.substr(46, 8), name, line, "z")};
    a.element = text.size() >= 78 ? upper(t.substr(76, 2)) : std::string();
    if (a.element.empty() || !is_letter(a.element[0]))
      a.element = element_from_name(t.substr(12, 4));
    if (!options.hydrogens && (a.element == "H" || a.element == "D")) {
      if (report) ++report->hydrogens_skipped;
      continue;
    }
    if (!options.waters && is_water(a.residue)) {
      if (report) ++report->waters_skipped;
      continue;
    }
    a.radius = vdw_radius(a.element, options.table);
    if (a.radius < 0) {
      if (unknown.insert(a.element).second && report) {
        report->warnings.push_back(name + ":" + std::to_string(line) + ": unknown element '" +
                                   shown(a.element) + "', radius " +
                                   std::to_string(kDefaultRadius));
      }
      a.radius = kDefaultRadius;
    }
    atoms.push_back(std::move(a));
  }
  if (in.bad()) throw InputError(name, line, "read error");
  // A file without MODEL records holds model 1.
  if (options.model != 0 && (any_model ? !found : options.model != 1)) {
    throw InputError(name, 0, "no MODEL " + std::to_string(options.model));
  }
  finish(atoms, name, report);
  return atoms;
}

std::vector<Atom> read_pqr(std::istream& in, const std::string& name,
                           const MoleculeOptions& options, MoleculeReport* report) {
  std::vector<Atom> atoms;
  std::string text;
  std::size_t line = 0;
  static constexpr const char* kField[5] = {"x", "y", "z", "charge", "radius"};
  while (std::getline(in, text)) {
    ++line;
    std::vector<std::string_view> f;
    std::string_view rest(text);
    while (true) {
      const auto b = rest.find_first_not_of(" \t\r");
      if (b == std::string_view::npos) break;
      rest = rest.substr(b);
      const auto e = std::min(rest.find_first_of(" \t\r"), rest.size());
      f.push_back(rest.substr(0, e));
      rest = rest.substr(e);
    }
    if (f.empty() || (f[0] != "ATOM" && f[0] != "HETATM")) continue;
    // ATOM serial name residue [chain] resSeq x y z charge radius: at least 10 fields.
    if (f.size() < 10) {
      throw InputError(name, line,
                       "expected at least 10 fields (ATOM serial name residue resSeq x y z "
                       "charge radius), found " +
                           std::to_string(f.size()));
    }
    double v[5];
    for (int k = 0; k < 5; ++k)
      v[k] = parse_coordinate(f[f.size() - 5 + static_cast<std::size_t>(k)], name, line, kField[k]);
    Atom a;
    a.line = line;
    a.name = upper(f[2]);
    a.residue = upper(f[3]);
    a.element = pqr_element(a.name, a.residue);
    if (!options.hydrogens && a.element == "H") {
      if (report) ++report->hydrogens_skipped;
      continue;
    }
    if (!options.waters && is_water(a.residue)) {
      if (report) ++report->waters_skipped;
      continue;
    }
    check_radius(v[4], name, line);
    a.centre = {v[0], v[1], v[2]};
    a.radius = v[4];
    atoms.push_back(std::move(a));
  }
  if (in.bad()) throw InputError(name, line, "read error");
  finish(atoms, name, report);
  return atoms;
}

std::vector<WeightedPoint> molecular_spheres(const std::vector<Atom>& atoms,
                                             const MoleculeOptions& options) {
  std::vector<WeightedPoint> out;
  out.reserve(atoms.size());
  for (const Atom& a : atoms) {
    out.push_back(
        WeightedPoint::from_radius(a.centre, options.radius_scale * (a.radius + options.probe)));
  }
  return out;
}

std::vector<WeightedPoint> read_spheres_file(const std::string& path,
                                             const MoleculeOptions& options,
                                             MoleculeReport* report) {
  const auto dot = path.find_last_of('.');
  const std::string ext =
      dot == std::string::npos ? "" : upper(std::string_view(path).substr(dot + 1));
  if (ext == "XYZR") return read_xyzr_file(path);
  if (ext != "PDB" && ext != "ENT" && ext != "PQR") {
    throw InputError(path, 0,
                     "unknown format '." + shown(ext) + "' (use .xyzr, .pqr, .pdb or .ent)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  const auto atoms =
      ext == "PQR" ? read_pqr(in, path, options, report) : read_pdb(in, path, options, report);
  return molecular_spheres(atoms, options);
}

}  // namespace skinmesh::skin
