// SPDX-License-Identifier: MIT
// What the mesh encoders share (mesh_io_write.cpp, mesh_io_write_vtk.cpp,
// mesh_io_write_msms.cpp): numbers as text and as little-endian bytes, the float range check,
// and the encoders of the formats kept in their own files. Internal to the mesh library.
#pragma once

#include <bit>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "skinmesh/base/text_fields.hpp"

#include "skinmesh/mesh/mesh_io.hpp"

namespace skinmesh::mesh::detail {

// Numbers as text: the shortest digits that read back as the same double (base).
using base::put_double;
using base::put_uint;

inline void put_point(std::string& s, double x, double y, double z) {
  put_double(s, x);
  s += ' ';
  put_double(s, y);
  s += ' ';
  put_double(s, z);
}

inline void put_le32(std::string& s, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) s += static_cast<char>(static_cast<unsigned char>(v >> (8 * k)));
}
inline void put_le16(std::string& s, std::uint16_t v) {
  s += static_cast<char>(static_cast<unsigned char>(v & 0xffu));
  s += static_cast<char>(static_cast<unsigned char>(v >> 8));
}
inline void put_le64(std::string& s, std::uint64_t v) {
  for (int k = 0; k < 8; ++k) s += static_cast<char>(static_cast<unsigned char>(v >> (8 * k)));
}

// x as a float; a finite x beyond the float range is refused (it would be written as infinity).
// "3 a b c" per triangle, a line each (OFF, ASCII PLY and the legacy VTK's POLYGONS).
inline void put_triangle_lines(std::string& s, const SurfaceMesh& m) {
  for (const auto& t : m.triangles) {
    s += '3';
    for (const std::uint32_t v : t) {
      s += ' ';
      put_uint(s, v);
    }
    s += '\n';
  }
}

inline float to_float(double x, const char* what, std::size_t index) {
  if (std::abs(x) > static_cast<double>(FLT_MAX)) {
    throw std::invalid_argument("surface mesh: " + std::string(what) + " of vertex " +
                                std::to_string(index) + " (" + std::to_string(x) +
                                ") is beyond the range of float");
  }
  return static_cast<float>(x);
}

// The encoders of mesh_io_write_vtk.cpp and mesh_io_write_msms.cpp (the mesh is valid).
std::string encode_vtk(const SurfaceMesh& m);
std::string encode_vtu(const SurfaceMesh& m);
std::string encode_msms_vert(const SurfaceMesh& m, const WriteOptions& options);
std::string encode_msms_face(const SurfaceMesh& m, const WriteOptions& options);
// x as an MSMS file holds it (%9.3f), read back as the nearest double.
double msms_rounded(double x);

}  // namespace skinmesh::mesh::detail
