// SPDX-License-Identifier: MIT
// Where the benchmarks find molecules: Debian's pymol-data (installed by the README's set-up)
// and, when the environment variable SKINMESH_MOLECULES names a directory, the structures in
// it (for instance a folder of PDB files kept beside the checkout). Nothing else is read.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace skinmesh::bench {

// The directory SKINMESH_MOLECULES names, or empty.
inline std::filesystem::path molecule_dir() {
  const char* d = std::getenv("SKINMESH_MOLECULES");
  return d && *d ? std::filesystem::path(d) : std::filesystem::path();
}

// The named structures of that directory that exist (none without it).
inline std::vector<std::filesystem::path> extra_molecules(const std::vector<std::string>& names) {
  std::vector<std::filesystem::path> out;
  const std::filesystem::path dir = molecule_dir();
  std::error_code ec;
  if (dir.empty()) return out;
  for (const std::string& n : names) {
    if (std::filesystem::exists(dir / n, ec)) out.push_back(dir / n);
  }
  return out;
}

}  // namespace skinmesh::bench
