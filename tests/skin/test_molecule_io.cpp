// SPDX-License-Identifier: MIT
// PDB and PQR readers: fixed columns, elements, alternate locations, models, hydrogens and
// waters, radii tables, the molecular radius convention, every error with its line and field,
// real structures (../shared/data/pdb and Debian's pymol-data when present), and fuzzing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "skinmesh/skin/molecule_io.hpp"
#include "support/temp_dir.hpp"
#include "support/test_random.hpp"

namespace skinmesh::skin {
namespace {

// A PDB ATOM/HETATM record built column by column (wwPDB v3.3).
std::string pdb(const char* rec, int serial, const char* name4, char alt, const char* res, double x,
                double y, double z, const char* element) {
  char buf[96];
  std::snprintf(buf, sizeof buf,
                "%-6s%5d %-4s%c%-3s A%4d    %8.3f%8.3f%8.3f%6.2f%6.2f          %2s", rec, serial,
                name4, alt, res, 1, x, y, z, 1.0, 0.0, element);
  return buf;
}

std::vector<Atom> read_pdb_text(const std::string& text, MoleculeOptions o = {},
                                MoleculeReport* r = nullptr) {
  std::istringstream in(text);
  return read_pdb(in, "t.pdb", o, r);
}

std::string pdb_error(const std::string& text, MoleculeOptions o = {}) {
  try {
    read_pdb_text(text, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Pdb, ColumnsElementsAndFilters) {
  std::string t;
  t += pdb("ATOM", 1, " N  ", ' ', "ALA", 1, 2, 3, " N") + "\n";
  t += pdb("ATOM", 2, " CA ", ' ', "ALA", -1.5, 22.25, 1000.125, "  ") +
       "\n";                                                        // element from name: C
  t += pdb("HETATM", 3, "CA  ", ' ', "CA", 5, 5, 5, "  ") + "\n";   // calcium
  t += pdb("ATOM", 4, " H  ", ' ', "ALA", 1, 1, 1, " H") + "\n";    // hydrogen
  t += pdb("HETATM", 5, " O  ", ' ', "HOH", 9, 9, 9, " O") + "\n";  // water
  t += pdb("ATOM", 6, " CB ", 'B', "ALA", 2, 2, 2, " C") + "\n";    // first altloc met: B
  t += pdb("ATOM", 7, " CB ", 'A', "ALA", 2.1, 2, 2, " C") + "\n";  // other altloc
  t += pdb("ATOM", 8, " XX ", ' ', "UNK", 3, 3, 3, "XX") + "\n";    // unknown element
  t += pdb("ATOM", 9, " N  ", ' ', "ALA", 1, 2, 3, " N") + "\n";    // duplicate of 1
  MoleculeReport r;
  const auto atoms = read_pdb_text(t, {}, &r);
  ASSERT_EQ(atoms.size(), 5u);
  EXPECT_EQ(atoms[0].element, "N");
  EXPECT_EQ(atoms[1].element, "C");
  EXPECT_EQ(atoms[1].centre, (Point3{-1.5, 22.25, 1000.125}));
  EXPECT_EQ(atoms[2].element, "CA");
  EXPECT_DOUBLE_EQ(atoms[2].radius, vdw_radius("Ca", RadiusTable::kBondi) > 0
                                        ? vdw_radius("Ca", RadiusTable::kBondi)
                                        : kDefaultRadius);
  EXPECT_EQ(atoms[3].centre, (Point3{2, 2, 2}));  // altloc B kept, A skipped
  EXPECT_DOUBLE_EQ(atoms[4].radius, kDefaultRadius);
  EXPECT_EQ(r.hydrogens_skipped, 1u);
  EXPECT_EQ(r.waters_skipped, 1u);
  EXPECT_EQ(r.altloc_skipped, 1u);
  EXPECT_EQ(r.duplicates_removed, 1u);
  EXPECT_GE(r.warnings.size(), 1u);  // the unknown element (and calcium, absent from Bondi)
  MoleculeOptions all;
  all.hydrogens = all.waters = true;
  EXPECT_EQ(read_pdb_text(t, all).size(), 7u);
  EXPECT_DOUBLE_EQ(atoms[0].radius, 1.55);  // Bondi N
  all.table = RadiusTable::kRowlandTaylor;
  EXPECT_DOUBLE_EQ(read_pdb_text(t, all)[0].radius, 1.64);
}

TEST(Pdb, ModelsAndConversion) {
  std::string t = "MODEL        1\n" + pdb("ATOM", 1, " C  ", ' ', "ALA", 0, 0, 0, " C") +
                  "\nENDMDL\nMODEL        2\n" + pdb("ATOM", 1, " C  ", ' ', "ALA", 7, 0, 0, " C") +
                  "\n" + pdb("ATOM", 2, " O  ", ' ', "ALA", 8, 0, 0, " O") + "\nENDMDL\n";
  EXPECT_EQ(read_pdb_text(t).size(), 1u);
  MoleculeOptions two;
  two.model = 2;
  const auto atoms = read_pdb_text(t, two);
  ASSERT_EQ(atoms.size(), 2u);
  EXPECT_EQ(atoms[0].centre.x, 7);
  two.model = 3;
  EXPECT_EQ(pdb_error(t, two), "t.pdb: no MODEL 3");
  // The molecular convention: r = sqrt(2) (r_vdw + 1.4); --probe 0 --radius-scale 1: vdW balls.
  const auto s = molecular_spheres(atoms, {});
  EXPECT_DOUBLE_EQ(s[0].w, std::pow(std::sqrt(2.0) * (1.70 + 1.4), 2));
  MoleculeOptions vdw;
  vdw.probe = 0;
  vdw.radius_scale = 1;
  EXPECT_DOUBLE_EQ(molecular_spheres(atoms, vdw)[1].w, 1.52 * 1.52);
}

TEST(Pdb, ErrorsNameLineAndField) {
  const std::string ok = pdb("ATOM", 1, " C  ", ' ', "ALA", 0, 0, 0, " C");
  EXPECT_EQ(pdb_error(ok + "\n" + ok.substr(0, 40) + "\n"),
            "t.pdb:2: record too short for its coordinates (40 characters, 54 needed)");
  std::string bad = ok;
  bad.replace(38, 8, "   1.2.3");
  EXPECT_EQ(pdb_error(bad + "\n"), "t.pdb:1: field y is not a number: '1.2.3'");
  bad = ok;
  bad.replace(46, 8, "     nan");
  EXPECT_EQ(pdb_error(bad + "\n"), "t.pdb:1: field z is not finite: 'nan'");
  bad = ok;
  bad.replace(30, 8, "        ");
  EXPECT_EQ(pdb_error(bad + "\n"), "t.pdb:1: field x is empty");
  EXPECT_EQ(pdb_error("HEADER    nothing\nEND\n"), "t.pdb: no atoms");
  EXPECT_EQ(pdb_error(""), "t.pdb: no atoms");
}

std::vector<Atom> read_pqr_text(const std::string& text, MoleculeOptions o = {}) {
  std::istringstream in(text);
  return read_pqr(in, "t.pqr", o);
}
std::string pqr_error(const std::string& text) {
  try {
    read_pqr_text(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// Regression (issue 16): --probe 1e200 made every weight infinite; skin-mesh and skin-info
// then aborted on the skin's exception and skin-delaunay triangulated the infinite weights.
// The reader refuses a molecular radius whose square overflows, naming the file and line.
TEST(Pdb, ProbeWhoseSquareOverflowsIsRefused) {
  test::TempDir dir;
  const std::string path = dir.file("huge_probe.pdb");
  {
    std::ofstream out(path);
    out << pdb("ATOM", 1, " N  ", ' ', "ALA", 1, 2, 3, " N") << "\n"
        << pdb("ATOM", 2, " CA ", ' ', "ALA", 2, 2, 3, " C") << "\n";
  }
  MoleculeOptions o;
  o.probe = 1e200;
  try {
    read_spheres_file(path, o);
    ADD_FAILURE() << "an infinite weight was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1u);
    EXPECT_NE(std::string(e.what()).find("its square overflows"), std::string::npos) << e.what();
  }
  o.probe = 1e100;  // (sqrt(2) (1.55 + 1e100))^2 = 2e200: finite, accepted
  const auto s = read_spheres_file(path, o);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_TRUE(std::isfinite(s[0].w));
}

TEST(Pqr, LastFiveFieldsAndErrors) {
  const std::string t =
      "REMARK   1 PQR file\n"
      "ATOM      1  N   ILE    16       5.007   -9.234   18.432 -0.3000 1.8500\n"
      "ATOM      2  CA  ILE A  16   12345.678 -9.234 18.432  0.2100 2.2750\n"  // chain, wide x
      "ATOM      3  HA  ILE    16       4.405   -8.908   19.756  0.0000 0.0000\n"
      "ATOM      4 ZN    ZN    17       0.000    0.000    0.000  2.0000 1.3900\n";
  const auto atoms = read_pqr_text(t);
  ASSERT_EQ(atoms.size(), 3u);
  EXPECT_EQ(atoms[1].centre, (Point3{12345.678, -9.234, 18.432}));
  EXPECT_DOUBLE_EQ(atoms[1].radius, 2.275);
  EXPECT_EQ(atoms[2].element, "ZN");
  MoleculeOptions h;
  h.hydrogens = true;
  EXPECT_THROW(read_pqr_text(t, h), InputError);  // the kept hydrogen has radius 0
  EXPECT_EQ(pqr_error("ATOM 1 N ILE 16 1 2 3 0.1 -1.5\n"), "t.pqr:1: negative radius -1.500000");
  EXPECT_EQ(pqr_error("ATOM 1 N ILE 16 1 2 3 0.1 0\n"), "t.pqr:1: zero radius");
  EXPECT_EQ(pqr_error("ATOM 1 N ILE 16 1 2 3\n"),
            "t.pqr:1: expected at least 10 fields (ATOM serial name residue resSeq x y z charge "
            "radius), found 8");
  EXPECT_EQ(pqr_error("ATOM 1 N ILE 16 1 zz 3 0.1 1.5\n"),
            "t.pqr:1: field y is not a number: 'zz'");
  EXPECT_EQ(pqr_error("ATOM 1 N ILE 16 1 2 inf 0.1 1.5\n"),
            "t.pqr:1: field z is not finite: 'inf'");
  EXPECT_EQ(pqr_error("REMARK only\n"), "t.pqr: no atoms");
}

// Real structures: the shared test set and Debian's pymol-data, each read whole; skipped
// cleanly when a directory is absent.
TEST(RealMolecules, ReadWhereverPresent) {
  int files = 0;
  for (const char* dir : {"../shared/data/pdb", "../../shared/data/pdb", "../../../shared/data/pdb",
                          "/usr/share/pymol/data/demo", "/usr/share/pymol/data/tut"}) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      const std::string p = entry.path().string();
      const std::string ext = entry.path().extension().string();
      if (ext != ".pdb" && ext != ".pqr") continue;
      MoleculeReport r;
      try {
        const auto s = read_spheres_file(p, {}, &r);
        EXPECT_EQ(s.size(), r.atoms) << p;
        for (const auto& b : s) ASSERT_TRUE(std::isfinite(b.w) && b.w > 0) << p;
        ++files;
      } catch (const InputError& e) {
        // A structure file with no atoms at all is the only acceptable failure.
        EXPECT_NE(std::string(e.what()).find("no atoms"), std::string::npos) << e.what();
      }
    }
  }
  std::cerr << files << " real structure files read\n";
  if (files == 0) GTEST_SKIP() << "no structure directory present";
}

TEST(MoleculeReaders, FuzzRandomAndMutatedBytes) {
  skinmesh::test::Rng rng;
  std::string pdb_text;
  for (int i = 0; i < 6; ++i)
    pdb_text += pdb("ATOM", i, " CA ", ' ', "GLY", i, 2 * i, 3, " C") + "\n";
  const std::string pqr_text = "ATOM 1 N ILE 16 1 2 3 0.1 1.5\nATOM 2 C ILE 16 2 2 3 0.1 1.7\n";
  const std::string alphabet = "0123456789.eE+- \n#ATOMHETAnaifMODEL\r\x01\xff";
  for (int trial = 0; trial < 6000; ++trial) {
    std::string s;
    if (trial % 3 == 0) {
      s = skinmesh::test::random_bytes(rng, 300);
      if (rng.bits() & 1) s = "ATOM  " + s;
    } else {
      s = skinmesh::test::mutated(rng, trial % 3 == 1 ? pdb_text : pqr_text, alphabet, 8);
    }
    for (const bool as_pqr : {false, true}) {
      std::istringstream in(s);
      try {
        const auto atoms = as_pqr ? read_pqr(in, "f", {}) : read_pdb(in, "f", {});
        for (const auto& a : atoms) {
          ASSERT_TRUE(std::isfinite(a.centre.x) && std::isfinite(a.centre.y) &&
                      std::isfinite(a.centre.z));
          ASSERT_GT(a.radius, 0);
        }
      } catch (const InputError&) {
      }
    }
  }
}

}  // namespace
}  // namespace skinmesh::skin
