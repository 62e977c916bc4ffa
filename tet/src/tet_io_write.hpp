// SPDX-License-Identifier: MIT
// What the volume-mesh encoders share (tet_io.cpp, tet_io_medit_gmsh.cpp,
// tet_io_tetgen_vtu_mcsf.cpp): numbers as text and the encoders themselves. Internal to tet/.
#pragma once

#include <array>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <string>

#include "skinmesh/base/text_fields.hpp"

#include "skinmesh/tet/tet_mesh.hpp"

namespace skinmesh::tet::detail {

// Numbers as text: the shortest digits that read back as the same double (base).
using base::put_double;
using base::put_uint;

inline void put_point(std::string& s, const Point3& p) {
  put_double(s, p.x);
  s += ' ';
  put_double(s, p.y);
  s += ' ';
  put_double(s, p.z);
}

// Indices shifted by `base` (0 or 1), blank-separated, after a blank.
template <std::size_t N>
void put_ids(std::string& s, const std::array<std::uint32_t, N>& ids, unsigned base) {
  for (const std::uint32_t v : ids) {
    s += ' ';
    put_uint(s, std::uint64_t{v} + base);
  }
}

inline unsigned kind_code(VertexKind k) { return static_cast<unsigned>(k); }

// The encoders (the mesh has passed the checks of tet_io.hpp).
std::string encode_medit(const TetMesh& m);
std::string encode_gmsh(const TetMesh& m);
std::string encode_tetgen_node(const TetMesh& m);
std::string encode_tetgen_ele(const TetMesh& m);
std::string encode_tetgen_face(const TetMesh& m);
std::string encode_vtu(const TetMesh& m);
std::string encode_mcsf(const TetMesh& m);

}  // namespace skinmesh::tet::detail
