// SPDX-License-Identifier: MIT
// Inputs shared by the skin and Morse suites: shapes whose topology is known by construction
// (cube corners, a hollow shell of balls), random unit vectors, and the real molecules on the
// machine (Debian's pymol-data, and ../shared/data/pdb beside the checkout when present).
#pragma once

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "skinmesh/kernel/types.hpp"
#include "support/test_random.hpp"

namespace skinmesh::test {

// The 8 corners of the unit cube, radius r (the thesis's Fig. 3.9 for r = 0.75).
inline std::vector<WeightedPoint> cube_corners(double r) {
  std::vector<WeightedPoint> s;
  for (int x = 0; x < 2; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 2; ++z)
        s.push_back(WeightedPoint::from_radius({1.0 * x, 1.0 * y, 1.0 * z}, r));
  return s;
}

// 12 unit balls on a circle of radius 3 in the plane z = 0: a ring whose skin is a torus.
inline std::vector<WeightedPoint> torus_ring() {
  std::vector<WeightedPoint> ring;
  for (int k = 0; k < 12; ++k) {
    const double a = 2 * M_PI * k / 12;
    ring.push_back(WeightedPoint::from_radius({3 * std::cos(a), 3 * std::sin(a), 0}, 1.0));
  }
  return ring;
}

// n balls of radius `ball` on the sphere of the given radius around c (Fibonacci points).
inline std::vector<WeightedPoint> ball_shell(double radius, double ball, int n, Point3 c = {}) {
  std::vector<WeightedPoint> s;
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int k = 0; k < n; ++k) {
    const double z = 1 - 2 * (k + 0.5) / n, r = std::sqrt(1 - z * z), a = k * golden;
    s.push_back(WeightedPoint::from_radius(
        {c.x + radius * r * std::cos(a), c.y + radius * r * std::sin(a), c.z + radius * z}, ball));
  }
  return s;
}

// Uniform on the unit sphere (rejection from the cube).
inline Vec3 random_unit(Rng& rng) {
  for (;;) {
    const Vec3 v{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const double l = norm(v);
    if (l > 0.1 && l <= 1) return v / l;
  }
}

// The pymol-data structures that exist, then every .pdb / .pqr / .cif of `shared` (a directory
// that may be absent).
inline std::vector<std::filesystem::path> molecule_files(const std::filesystem::path& shared) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const char* p :
       {"/usr/share/pymol/data/demo/pept.pdb", "/usr/share/pymol/data/tut/1hpv.pdb",
        "/usr/share/pymol/data/demo/il2.pdb", "/usr/share/pymol/data/demo/1tii.pdb"}) {
    if (std::filesystem::exists(p, ec)) files.emplace_back(p);
  }
  if (std::filesystem::is_directory(shared, ec)) {
    for (const auto& e : std::filesystem::directory_iterator(shared, ec)) {
      const auto ext = e.path().extension().string();
      if (ext == ".pdb" || ext == ".pqr" || ext == ".cif") files.push_back(e.path());
    }
  }
  return files;
}

}  // namespace skinmesh::test
