// SPDX-License-Identifier: MIT
// The mesh encoders (mesh_io.hpp): the bytes of OFF, PLY, OBJ, STL, VTK and MSMS files.
#include <algorithm>
#include <bit>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "skinmesh/mesh/mesh_io.hpp"

namespace skinmesh::mesh {
namespace {

void put_double(std::string& s, double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  s.append(buf, r.ptr);
}

void put_uint(std::string& s, unsigned long long x) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  s.append(buf, r.ptr);
}

void put_point(std::string& s, double x, double y, double z) {
  put_double(s, x);
  s += ' ';
  put_double(s, y);
  s += ' ';
  put_double(s, z);
}

void put_le32(std::string& s, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) s += static_cast<char>(static_cast<unsigned char>(v >> (8 * k)));
}
void put_le16(std::string& s, std::uint16_t v) {
  s += static_cast<char>(static_cast<unsigned char>(v & 0xffu));
  s += static_cast<char>(static_cast<unsigned char>(v >> 8));
}

float to_float(double x, const char* what, std::size_t index) {
  if (std::abs(x) > static_cast<double>(FLT_MAX)) {
    throw std::invalid_argument("surface mesh: " + std::string(what) + " of vertex " +
                                std::to_string(index) + " (" + std::to_string(x) +
                                ") is beyond the range of float");
  }
  return static_cast<float>(x);
}
void put_float(std::string& s, float f) { put_le32(s, std::bit_cast<std::uint32_t>(f)); }

// "x y z" per vertex and "3 a b c" per triangle, a line each (OFF and legacy VTK).
void put_point_lines(std::string& s, const SurfaceMesh& m) {
  for (const Point3& p : m.positions) {
    put_point(s, p.x, p.y, p.z);
    s += '\n';
  }
}
void put_triangle_lines(std::string& s, const SurfaceMesh& m) {
  for (const auto& t : m.triangles) {
    s += '3';
    for (const std::uint32_t v : t) {
      s += ' ';
      put_uint(s, v);
    }
    s += '\n';
  }
}

std::string encode_off(const SurfaceMesh& m) {
  std::string s = "OFF\n";
  put_uint(s, m.vertex_count());
  s += ' ';
  put_uint(s, m.triangle_count());
  s += " 0\n";
  put_point_lines(s, m);
  put_triangle_lines(s, m);
  return s;
}

std::string encode_ply(const SurfaceMesh& m) {
  if (m.vertex_count() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    throw std::invalid_argument("surface mesh: too many vertices for PLY int vertex indices");
  }
  std::string s =
      "ply\nformat binary_little_endian 1.0\ncomment written by skinmesh\nelement vertex ";
  put_uint(s, m.vertex_count());
  s += "\nproperty float x\nproperty float y\nproperty float z\n";
  if (m.has_normals()) s += "property float nx\nproperty float ny\nproperty float nz\n";
  s += "element face ";
  put_uint(s, m.triangle_count());
  s += "\nproperty list uchar int vertex_indices\nend_header\n";
  s.reserve(s.size() + m.vertex_count() * (m.has_normals() ? 24 : 12) + m.triangle_count() * 13);
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const Point3& p = m.positions[v];
    put_float(s, to_float(p.x, "x", v));
    put_float(s, to_float(p.y, "y", v));
    put_float(s, to_float(p.z, "z", v));
    if (m.has_normals()) {
      const Vec3& n = m.normals[v];
      put_float(s, to_float(n.x, "nx", v));
      put_float(s, to_float(n.y, "ny", v));
      put_float(s, to_float(n.z, "nz", v));
    }
  }
  for (const auto& t : m.triangles) {
    s += static_cast<char>(3);
    for (const std::uint32_t v : t) put_le32(s, v);  // < 2^31: the same bits as an int
  }
  return s;
}

std::string encode_obj(const SurfaceMesh& m) {
  std::string s = "# written by skinmesh: ";
  put_uint(s, m.vertex_count());
  s += " vertices, ";
  put_uint(s, m.triangle_count());
  s += " triangles\n";
  for (const Point3& p : m.positions) {
    s += "v ";
    put_point(s, p.x, p.y, p.z);
    s += '\n';
  }
  for (const Vec3& n : m.normals) {
    s += "vn ";
    put_point(s, n.x, n.y, n.z);
    s += '\n';
  }
  for (const auto& t : m.triangles) {
    s += 'f';
    for (const std::uint32_t v : t) {
      s += ' ';
      put_uint(s, std::uint64_t{v} + 1);
      if (m.has_normals()) {
        s += "//";
        put_uint(s, std::uint64_t{v} + 1);
      }
    }
    s += '\n';
  }
  return s;
}

std::string encode_stl(const SurfaceMesh& m) {
  if (m.triangle_count() > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("surface mesh: too many triangles for binary STL");
  }
  // The header must not start with "solid", which would mark an ASCII STL.
  std::string s = "binary STL written by skinmesh";
  s.resize(80, ' ');
  put_le32(s, static_cast<std::uint32_t>(m.triangle_count()));
  s.reserve(84 + 50 * m.triangle_count());
  for (const auto& t : m.triangles) {
    const Point3& a = m.positions[t[0]];
    const Point3& b = m.positions[t[1]];
    const Point3& c = m.positions[t[2]];
    Vec3 n = cross(b - a, c - a);
    const double len = norm(n);
    n = (len > 0 && std::isfinite(len)) ? n / len : Vec3{};
    put_float(s, static_cast<float>(n.x));
    put_float(s, static_cast<float>(n.y));
    put_float(s, static_cast<float>(n.z));
    for (const std::uint32_t v : t) {
      const Point3& p = m.positions[v];
      put_float(s, to_float(p.x, "x", v));
      put_float(s, to_float(p.y, "y", v));
      put_float(s, to_float(p.z, "z", v));
    }
    put_le16(s, 0);
  }
  return s;
}

std::string encode_vtk(const SurfaceMesh& m) {
  std::string s = "# vtk DataFile Version 3.0\nskinmesh surface mesh\nASCII\nDATASET POLYDATA\n";
  s += "POINTS ";
  put_uint(s, m.vertex_count());
  s += " double\n";
  put_point_lines(s, m);
  s += "POLYGONS ";
  put_uint(s, m.triangle_count());
  s += ' ';
  put_uint(s, 4 * m.triangle_count());
  s += '\n';
  put_triangle_lines(s, m);
  if (!(m.has_normals() || m.has_rho() || m.has_component() || m.has_atom())) return s;
  s += "POINT_DATA ";
  put_uint(s, m.vertex_count());
  s += '\n';
  if (m.has_normals()) {
    s += "NORMALS normals double\n";
    for (const Vec3& n : m.normals) {
      put_point(s, n.x, n.y, n.z);
      s += '\n';
    }
  }
  if (m.has_rho()) {
    s += "SCALARS rho double 1\nLOOKUP_TABLE default\n";
    for (const double r : m.rho) {
      put_double(s, r);
      s += '\n';
    }
  }
  const auto ints = [&s](const char* name, const std::vector<std::uint32_t>& values) {
    s += "SCALARS ";
    s += name;
    s += " unsigned_int 1\nLOOKUP_TABLE default\n";
    for (const std::uint32_t x : values) {
      put_uint(s, x);
      s += '\n';
    }
  };
  if (m.has_component()) ints("component", m.component);
  if (m.has_atom()) ints("atom", m.atom);
  return s;
}

// printf-style append; the buffer holds any %9.3f of a finite double (at most 309 digits).
template <class... Args>
void put_format(std::string& s, const char* format, Args... args) {
  char buf[400];
  const int n = std::snprintf(buf, sizeof buf, format, args...);
  if (n > 0) s.append(buf, std::min(static_cast<std::size_t>(n), sizeof buf - 1));
}

unsigned long long msms_spheres(const SurfaceMesh& m) {
  unsigned long long most = 0;
  for (const std::uint32_t a : m.atom)
    most = std::max(most, static_cast<unsigned long long>(a) + 1);
  return most;
}

std::string encode_msms_vert(const SurfaceMesh& m) {
  std::string s =
      "# MSMS solvent excluded surface vertices, written by skinmesh\n"
      "#vertex #sphere density probe_r\n";
  put_format(s, "%7zu %7llu %7.2f %7.2f\n", m.vertex_count(), msms_spheres(m), 0.0, 0.0);
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const Point3& p = m.positions[v];
    const Vec3 n = m.has_normals() ? m.normals[v] : Vec3{};
    const unsigned long long face = m.has_component() ? m.component[v] + 1ULL : 1ULL;
    const unsigned long long atom = m.has_atom() ? m.atom[v] + 1ULL : 0ULL;
    for (const double x : {p.x, p.y, p.z, n.x, n.y, n.z}) put_format(s, "%9.3f ", x);
    put_format(s, "%7d %7llu %7llu\n", 0, face, atom);
  }
  return s;
}

}  // namespace

std::string encode_msms_face_file(const SurfaceMesh& m) {
  m.validate();
  std::string s =
      "# MSMS solvent excluded surface faces, written by skinmesh\n"
      "#faces  #sphere density probe_r\n";
  put_format(s, "%7zu %7llu %7.2f %7.2f\n", m.triangle_count(), msms_spheres(m), 0.0, 0.0);
  for (const auto& t : m.triangles) {
    const unsigned long long face = m.has_component() ? m.component[t[0]] + 1ULL : 1ULL;
    put_format(s, "%7llu %7llu %7llu %2d %7llu\n", t[0] + 1ULL, t[1] + 1ULL, t[2] + 1ULL, 1, face);
  }
  return s;
}

std::string encode_mesh(const SurfaceMesh& mesh, MeshFormat format) {
  mesh.validate();
  switch (format) {
    case MeshFormat::kOff:
      return encode_off(mesh);
    case MeshFormat::kPly:
      return encode_ply(mesh);
    case MeshFormat::kObj:
      return encode_obj(mesh);
    case MeshFormat::kStl:
      return encode_stl(mesh);
    case MeshFormat::kVtk:
      return encode_vtk(mesh);
    case MeshFormat::kMsms:
      return encode_msms_vert(mesh);
  }
  throw std::invalid_argument("unknown mesh format");
}

}  // namespace skinmesh::mesh
