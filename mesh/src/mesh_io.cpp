// SPDX-License-Identifier: MIT
// Surface mesh files (mesh_io.hpp): encoders for OFF, PLY, OBJ, STL, VTK and MSMS, the atomic
// writer, and bounds-checked readers for OFF, PLY and OBJ.
#include "skinmesh/mesh/mesh_io.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <utility>
#include <vector>

namespace skinmesh::mesh {
namespace {

// ---- names ----------------------------------------------------------------------------------

std::string lower(std::string s) {
  for (char& c : s) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return s;
}

// The extension with its dot, lower case ("" if none).
std::string extension_of(const std::string& path) {
  return lower(std::filesystem::path(path).extension().string());
}

constexpr const char* kWritable = ".off, .ply, .obj, .stl, .vtk, .vert/.face (MSMS)";
constexpr const char* kReadable = ".off, .ply, .obj";

}  // namespace

const char* to_string(MeshFormat f) {
  switch (f) {
    case MeshFormat::kOff:
      return "off";
    case MeshFormat::kPly:
      return "ply";
    case MeshFormat::kObj:
      return "obj";
    case MeshFormat::kStl:
      return "stl";
    case MeshFormat::kVtk:
      return "vtk";
    case MeshFormat::kMsms:
      return "msms";
  }
  return "?";
}

MeshFormat format_from_path(const std::string& path, bool for_reading) {
  const std::string ext = extension_of(path);
  MeshFormat f = MeshFormat::kOff;
  bool known = true;
  if (ext == ".off") {
    f = MeshFormat::kOff;
  } else if (ext == ".ply") {
    f = MeshFormat::kPly;
  } else if (ext == ".obj") {
    f = MeshFormat::kObj;
  } else if (ext == ".stl") {
    f = MeshFormat::kStl;
  } else if (ext == ".vtk") {
    f = MeshFormat::kVtk;
  } else if (ext == ".vert" || ext == ".face") {
    f = MeshFormat::kMsms;
  } else {
    known = false;
  }
  const bool readable = f == MeshFormat::kOff || f == MeshFormat::kPly || f == MeshFormat::kObj;
  if (!known || (for_reading && !readable)) {
    throw std::invalid_argument(path + ": " +
                                (known ? "cannot read mesh format '" : "unknown mesh format '") +
                                ext + "' (" +
                                (for_reading ? std::string("readable: ") + kReadable
                                             : std::string("supported: ") + kWritable) +
                                ")");
  }
  return f;
}

MeshReadError::MeshReadError(std::string file, std::string location, const std::string& what)
    : std::runtime_error(file + ": " + (location.empty() ? "" : location + ": ") + what),
      file_(std::move(file)),
      location_(std::move(location)) {}

MeshWriteError::MeshWriteError(std::string file, const std::string& what)
    : std::runtime_error(file + ": " + what), file_(std::move(file)) {}

// =============================================================================================
// Encoders
// =============================================================================================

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

std::string encode_off(const SurfaceMesh& m) {
  std::string s = "OFF\n";
  put_uint(s, m.vertex_count());
  s += ' ';
  put_uint(s, m.triangle_count());
  s += " 0\n";
  for (const Point3& p : m.positions) {
    put_point(s, p.x, p.y, p.z);
    s += '\n';
  }
  for (const auto& t : m.triangles) {
    s += "3";
    for (const std::uint32_t v : t) {
      s += ' ';
      put_uint(s, v);
    }
    s += '\n';
  }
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
  for (const Point3& p : m.positions) {
    put_point(s, p.x, p.y, p.z);
    s += '\n';
  }
  s += "POLYGONS ";
  put_uint(s, m.triangle_count());
  s += ' ';
  put_uint(s, 4 * m.triangle_count());
  s += '\n';
  for (const auto& t : m.triangles) {
    s += '3';
    for (const std::uint32_t v : t) {
      s += ' ';
      put_uint(s, v);
    }
    s += '\n';
  }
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

// =============================================================================================
// Atomic writing
// =============================================================================================

namespace {

std::atomic<unsigned long long> g_temporary_counter{0};

std::string temporary_name(const std::string& path) {
  return path + ".tmp-" + std::to_string(::getpid()) + "-" +
         std::to_string(g_temporary_counter.fetch_add(1));
}

// Writes every (path, bytes) to a temporary beside it, then renames them in order. On failure
// removes the temporaries and the targets already renamed, and throws MeshWriteError.
void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::string> temps;
  const auto remove_all = [](const std::vector<std::string>& paths, std::size_t from) {
    for (std::size_t k = from; k < paths.size(); ++k) std::remove(paths[k].c_str());
  };
  try {
    for (const auto& [path, bytes] : files) {
      const std::string tmp = temporary_name(path);
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) {
        const int err = errno;
        throw MeshWriteError(path,
                             "cannot create the temporary file " + tmp + ": " + std::strerror(err));
      }
      temps.push_back(tmp);
      out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      out.flush();
      out.close();
      if (out.fail()) throw MeshWriteError(path, "writing the temporary file " + tmp + " failed");
    }
  } catch (...) {
    remove_all(temps, 0);
    throw;
  }
  for (std::size_t k = 0; k < files.size(); ++k) {
    std::error_code ec;
    std::filesystem::rename(temps[k], files[k].first, ec);
    if (ec) {
      remove_all(temps, k);
      for (std::size_t j = 0; j < k; ++j) std::remove(files[j].first.c_str());
      throw MeshWriteError(files[k].first, "cannot rename " + temps[k] + ": " + ec.message());
    }
  }
}

}  // namespace

void write_mesh(const std::string& path, const SurfaceMesh& mesh) {
  const MeshFormat format = format_from_path(path);
  std::vector<std::pair<std::string, std::string>> files;
  if (format == MeshFormat::kMsms) {
    // The stem keeps the case of the given name; the extensions are MSMS's.
    const std::string stem = path.substr(0, path.size() - extension_of(path).size());
    files.emplace_back(stem + ".vert", encode_mesh(mesh, format));
    files.emplace_back(stem + ".face", encode_msms_face_file(mesh));
  } else {
    files.emplace_back(path, encode_mesh(mesh, format));
  }
  write_files_atomically(files);
}

// =============================================================================================
// Readers
// =============================================================================================

namespace {

// The value shown in a message: printable, and short enough to read.
std::string shown(std::string_view field) {
  std::string out;
  for (const char ch : field.substr(0, 40)) out += (ch >= 32 && ch < 127) ? ch : '?';
  if (field.size() > 40) out += "...";
  return out;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t b = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > b) out.push_back(line.substr(b, i - b));
  }
}

// Lines of a text file, numbered from 1, with '#' comments removed.
class Lines {
 public:
  explicit Lines(std::string_view data) : data_(data) {}
  // The next line (without its end of line); false at the end.
  bool next(std::string_view& line) {
    if (pos_ >= data_.size()) return false;
    const std::size_t end = std::min(data_.find('\n', pos_), data_.size());
    line = data_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++number_;
    if (const auto hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    return true;
  }
  // The next line with at least one token.
  bool next_tokens(std::vector<std::string_view>& tokens) {
    std::string_view line;
    while (next(line)) {
      split(line, tokens);
      if (!tokens.empty()) return true;
    }
    tokens.clear();
    return false;
  }
  std::size_t number() const { return number_; }
  std::size_t remaining() const { return pos_ >= data_.size() ? 0 : data_.size() - pos_; }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

std::string at_line(std::size_t line) { return "line " + std::to_string(line); }
std::string at_byte(std::size_t byte) { return "byte " + std::to_string(byte); }

// A finite double, or a description of what is wrong (empty on success).
std::string parse_double(std::string_view t, double& x) {
  std::string_view u = t;
  if (u.size() > 1 && u[0] == '+' && u[1] != '-' && u[1] != '+') u.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(u.data(), u.data() + u.size(), x);
  if (ec == std::errc::result_out_of_range) return "number out of range: '" + shown(t) + "'";
  if (ec != std::errc() || ptr != u.data() + u.size()) return "not a number: '" + shown(t) + "'";
  if (!std::isfinite(x)) return "not a finite number: '" + shown(t) + "'";
  return {};
}

std::string parse_signed(std::string_view t, long long& x) {
  std::string_view u = t;
  if (u.size() > 1 && u[0] == '+' && u[1] != '-' && u[1] != '+') u.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(u.data(), u.data() + u.size(), x);
  if (ec == std::errc::result_out_of_range) return "integer out of range: '" + shown(t) + "'";
  if (ec != std::errc() || ptr != u.data() + u.size()) return "not an integer: '" + shown(t) + "'";
  return {};
}

std::string parse_count(std::string_view t, unsigned long long& x) {
  long long v = 0;
  if (!t.empty() && t[0] == '-') {
    if (parse_signed(t, v).empty()) return "negative count " + shown(t);
    return "not a non-negative integer: '" + shown(t) + "'";
  }
  std::string_view u = t;
  if (u.size() > 1 && u[0] == '+') u.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(u.data(), u.data() + u.size(), x);
  if (ec == std::errc::result_out_of_range) return "integer out of range: '" + shown(t) + "'";
  if (ec != std::errc() || ptr != u.data() + u.size()) {
    return "not a non-negative integer: '" + shown(t) + "'";
  }
  return {};
}

constexpr unsigned long long kMaxVertices = std::numeric_limits<std::uint32_t>::max();

// Appends the fan (v0, vi, vi+1) of a polygon; the caller has checked every id. Returns the
// description of a repeated vertex (numbered from `base`, the file's convention), or empty.
std::string add_polygon(SurfaceMesh& m, const std::vector<std::uint32_t>& ids, unsigned base) {
  for (std::size_t i = 0; i < ids.size(); ++i) {
    for (std::size_t j = i + 1; j < ids.size(); ++j) {
      if (ids[i] == ids[j]) {
        return "face repeats vertex " + std::to_string(std::uint64_t{ids[i]} + base);
      }
    }
  }
  for (std::size_t i = 1; i + 1 < ids.size(); ++i)
    m.triangles.push_back({ids[0], ids[i], ids[i + 1]});
  return {};
}

// ---- OFF ------------------------------------------------------------------------------------
//
// Line based: "[C][N]OFF" (optionally followed by the counts), the counts "V F [E]", then V
// vertex lines "x y z" (+ "nx ny nz" for NOFF; colour values after them for COFF are ignored)
// and F face lines "n i1 ... in" (0-based; colour values after the indices are ignored).
// Blank lines and '#' comments are skipped; anything after the last face is an error.

SurfaceMesh read_off(std::string_view data, const std::string& name) {
  Lines lines(data);
  std::vector<std::string_view> tok;
  const auto fail = [&](const std::string& what) -> MeshReadError {
    return MeshReadError(name, at_line(lines.number()), what);
  };
  if (data.empty()) throw MeshReadError(name, "", "empty file");
  if (!lines.next_tokens(tok)) throw MeshReadError(name, "", "no OFF header (only blank lines)");
  const std::string_view magic = tok[0];
  if (magic.size() < 3 || magic.substr(magic.size() - 3) != "OFF") {
    throw fail("expected the OFF header, found '" + shown(magic) + "'");
  }
  bool colours = false, normals = false;
  for (const char c : magic.substr(0, magic.size() - 3)) {
    if (c == 'C' && !colours) {
      colours = true;
    } else if (c == 'N' && !normals) {
      normals = true;
    } else {
      throw fail("unsupported OFF variant '" + shown(magic) + "' (supported: OFF COFF NOFF CNOFF)");
    }
  }
  std::vector<std::string_view> counts(tok.begin() + 1, tok.end());
  if (!counts.empty() && counts[0] == "BINARY") throw fail("binary OFF is not supported");
  if (counts.empty()) {
    if (!lines.next_tokens(tok)) throw fail("the file ends before the counts line");
    counts = tok;
  }
  if (counts.size() < 2 || counts.size() > 3) {
    throw fail("expected the counts 'vertices faces [edges]', found " +
               std::to_string(counts.size()) + " values");
  }
  unsigned long long nv = 0, nf = 0, ne = 0;
  if (auto e = parse_count(counts[0], nv); !e.empty()) throw fail("vertex count: " + e);
  if (auto e = parse_count(counts[1], nf); !e.empty()) throw fail("face count: " + e);
  if (counts.size() == 3) {
    if (auto e = parse_count(counts[2], ne); !e.empty()) throw fail("edge count: " + e);
  }
  if (nv > kMaxVertices) throw fail("vertex count " + std::to_string(nv) + " exceeds 2^32 - 1");
  // Every vertex line takes at least 6 bytes ("0 0 0\n"), every face line 8: a larger count is
  // a lie, refused before anything is allocated for it.
  const unsigned long long room = lines.remaining();
  if (nv > room / 6 + 1 || nf > room / 8 + 1) {
    throw fail("counts " + std::to_string(nv) + " vertices, " + std::to_string(nf) +
               " faces do not fit in the " + std::to_string(room) + " bytes that follow");
  }

  SurfaceMesh m;
  m.positions.reserve(nv);
  if (normals) m.normals.reserve(nv);
  const std::size_t per_vertex = normals ? 6 : 3;
  for (unsigned long long v = 0; v < nv; ++v) {
    if (!lines.next_tokens(tok)) {
      throw fail("the file ends after " + std::to_string(v) + " of " + std::to_string(nv) +
                 " vertices");
    }
    if (tok.size() < per_vertex || (!colours && tok.size() > per_vertex)) {
      throw fail("vertex " + std::to_string(v) + ": expected " + std::to_string(per_vertex) +
                 " values, found " + std::to_string(tok.size()));
    }
    double x[6] = {0, 0, 0, 0, 0, 0};
    for (std::size_t k = 0; k < per_vertex; ++k) {
      if (auto e = parse_double(tok[k], x[k]); !e.empty()) {
        throw fail("vertex " + std::to_string(v) + ": " + e);
      }
    }
    m.positions.push_back({x[0], x[1], x[2]});
    if (normals) m.normals.push_back({x[3], x[4], x[5]});
  }
  std::vector<std::uint32_t> ids;
  for (unsigned long long f = 0; f < nf; ++f) {
    if (!lines.next_tokens(tok)) {
      throw fail("the file ends after " + std::to_string(f) + " of " + std::to_string(nf) +
                 " faces");
    }
    unsigned long long n = 0;
    if (auto e = parse_count(tok[0], n); !e.empty()) {
      throw fail("face " + std::to_string(f) + ": corner count: " + e);
    }
    if (n < 3) throw fail("face " + std::to_string(f) + " has " + std::to_string(n) + " corners");
    if (n > tok.size() - 1) {
      throw fail("face " + std::to_string(f) + " announces " + std::to_string(n) +
                 " corners but lists " + std::to_string(tok.size() - 1) + " values");
    }
    ids.clear();
    for (std::size_t k = 1; k <= n; ++k) {
      unsigned long long id = 0;
      if (auto e = parse_count(tok[k], id); !e.empty()) {
        throw fail("face " + std::to_string(f) + ": vertex index: " + e);
      }
      if (id >= nv) {
        throw fail("face " + std::to_string(f) + ": vertex index " + std::to_string(id) +
                   " out of range (" + std::to_string(nv) + " vertices)");
      }
      ids.push_back(static_cast<std::uint32_t>(id));
    }
    if (auto e = add_polygon(m, ids, 0); !e.empty()) {
      throw fail("face " + std::to_string(f) + ": " + e);
    }
  }
  if (lines.next_tokens(tok)) {
    throw fail("unexpected content after the last face: '" + shown(tok[0]) + "'");
  }
  return m;
}

// ---- PLY ------------------------------------------------------------------------------------

enum class Scalar : unsigned char { kI8, kU8, kI16, kU16, kI32, kU32, kF32, kF64 };

bool scalar_from_name(std::string_view n, Scalar& s) {
  static constexpr std::pair<const char*, Scalar> kNames[] = {
      {"char", Scalar::kI8},     {"int8", Scalar::kI8},     {"uchar", Scalar::kU8},
      {"uint8", Scalar::kU8},    {"short", Scalar::kI16},   {"int16", Scalar::kI16},
      {"ushort", Scalar::kU16},  {"uint16", Scalar::kU16},  {"int", Scalar::kI32},
      {"int32", Scalar::kI32},   {"uint", Scalar::kU32},    {"uint32", Scalar::kU32},
      {"float", Scalar::kF32},   {"float32", Scalar::kF32}, {"double", Scalar::kF64},
      {"float64", Scalar::kF64},
  };
  for (const auto& [name, scalar] : kNames) {
    if (n == name) {
      s = scalar;
      return true;
    }
  }
  return false;
}

std::size_t scalar_size(Scalar s) {
  switch (s) {
    case Scalar::kI8:
    case Scalar::kU8:
      return 1;
    case Scalar::kI16:
    case Scalar::kU16:
      return 2;
    case Scalar::kI32:
    case Scalar::kU32:
    case Scalar::kF32:
      return 4;
    case Scalar::kF64:
      return 8;
  }
  return 1;
}

bool is_integer(Scalar s) { return s != Scalar::kF32 && s != Scalar::kF64; }

struct PlyProperty {
  std::string name;
  bool list = false;
  Scalar count = Scalar::kU8;  // lists only
  Scalar type = Scalar::kF32;
};

struct PlyElement {
  std::string name;
  unsigned long long count = 0;
  std::vector<PlyProperty> props;
};

enum class PlyFormat : unsigned char { kAscii, kLittle, kBig };

// Values of a PLY body, binary or ASCII, each read with a position for messages.
class PlyBody {
 public:
  PlyBody(std::string_view data, std::size_t offset, PlyFormat format, std::size_t header_lines,
          const std::string& name)
      : data_(data), pos_(offset), format_(format), line_(header_lines + 1), name_(name) {}

  // The next value as a double (integer types exactly). `what()` names it in a message (it is
  // only called on failure).
  template <class What>
  double number(Scalar type, const What& what) {
    if (format_ == PlyFormat::kAscii) {
      const std::string_view t = token(what);
      if (is_integer(type)) {
        long long v = 0;
        if (auto e = parse_signed(t, v); !e.empty()) throw fail(what() + ": " + e);
        check_range(type, v, what);
        return static_cast<double>(v);
      }
      double x = 0;
      if (auto e = parse_double(t, x); !e.empty()) throw fail(what() + ": " + e);
      return x;
    }
    const std::size_t size = scalar_size(type);
    if (data_.size() - pos_ < size) {
      start_ = pos_;
      throw fail(what() + ": the file ends (" + std::to_string(data_.size() - pos_) +
                 " bytes left, " + std::to_string(size) + " needed)");
    }
    start_ = pos_;
    std::uint64_t bits = 0;
    for (std::size_t k = 0; k < size; ++k) {
      const auto byte = static_cast<std::uint64_t>(static_cast<unsigned char>(data_[pos_ + k]));
      const std::size_t shift = format_ == PlyFormat::kLittle ? k : size - 1 - k;
      bits |= byte << (8 * shift);
    }
    pos_ += size;
    switch (type) {
      case Scalar::kI8:
        return static_cast<std::int8_t>(static_cast<std::uint8_t>(bits));
      case Scalar::kU8:
        return static_cast<std::uint8_t>(bits);
      case Scalar::kI16:
        return static_cast<std::int16_t>(static_cast<std::uint16_t>(bits));
      case Scalar::kU16:
        return static_cast<std::uint16_t>(bits);
      case Scalar::kI32:
        return static_cast<std::int32_t>(static_cast<std::uint32_t>(bits));
      case Scalar::kU32:
        return static_cast<std::uint32_t>(bits);
      case Scalar::kF32:
        return static_cast<double>(std::bit_cast<float>(static_cast<std::uint32_t>(bits)));
      case Scalar::kF64:
        return std::bit_cast<double>(bits);
    }
    return 0;
  }

  // Position of the last value read, for messages.
  std::string where() const {
    return format_ == PlyFormat::kAscii ? at_line(token_line_) : at_byte(start_);
  }
  MeshReadError fail(const std::string& what) const { return MeshReadError(name_, where(), what); }
  // A failure at the current position (before the next value).
  MeshReadError fail_here(const std::string& what) const {
    return MeshReadError(name_, format_ == PlyFormat::kAscii ? at_line(line_) : at_byte(pos_),
                         what);
  }

  std::size_t remaining() const { return data_.size() - pos_; }
  bool ascii() const { return format_ == PlyFormat::kAscii; }

  // After the last element: nothing but white space may follow (ASCII), nothing at all (binary).
  void expect_end() {
    if (format_ == PlyFormat::kAscii) {
      skip_space();
      if (pos_ < data_.size()) {
        token_line_ = line_;
        throw fail("unexpected data after the last element");
      }
    } else if (pos_ < data_.size()) {
      start_ = pos_;
      throw fail(std::to_string(data_.size() - pos_) + " bytes after the last element");
    }
  }

 private:
  void skip_space() {
    while (pos_ < data_.size() && (is_space(data_[pos_]) || data_[pos_] == '\n')) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  template <class What>
  std::string_view token(const What& what) {
    skip_space();
    if (pos_ >= data_.size()) {
      // Reported on the line of the last value, not on the empty one after the last newline.
      if (token_line_ == 0) token_line_ = line_;
      throw fail(what() + ": the file ends");
    }
    token_line_ = line_;
    const std::size_t b = pos_;
    while (pos_ < data_.size() && !is_space(data_[pos_]) && data_[pos_] != '\n') ++pos_;
    return data_.substr(b, pos_ - b);
  }
  template <class What>
  void check_range(Scalar type, long long v, const What& what) const {
    long long lo = 0, hi = 0;
    switch (type) {
      case Scalar::kI8:
        lo = -128, hi = 127;
        break;
      case Scalar::kU8:
        lo = 0, hi = 255;
        break;
      case Scalar::kI16:
        lo = -32768, hi = 32767;
        break;
      case Scalar::kU16:
        lo = 0, hi = 65535;
        break;
      case Scalar::kI32:
        lo = std::numeric_limits<std::int32_t>::min(),
        hi = std::numeric_limits<std::int32_t>::max();
        break;
      default:
        lo = 0, hi = std::numeric_limits<std::uint32_t>::max();
        break;
    }
    if (v < lo || v > hi) {
      throw fail(what() + ": " + std::to_string(v) + " out of range of its type");
    }
  }

  std::string_view data_;
  std::size_t pos_;
  PlyFormat format_;
  std::size_t line_;
  std::size_t token_line_ = 0;
  std::size_t start_ = 0;
  const std::string& name_;
};

SurfaceMesh read_ply(std::string_view data, const std::string& name) {
  if (data.empty()) throw MeshReadError(name, "", "empty file");
  // ---- header
  std::size_t pos = 0, line_no = 0;
  std::vector<std::string_view> tok;
  const auto next_line = [&](std::string_view& line) {
    if (pos >= data.size()) return false;
    const std::size_t end = data.find('\n', pos);
    if (end == std::string_view::npos) return false;  // the header ends with a newline
    line = data.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    return true;
  };
  const auto fail = [&](const std::string& what) {
    return MeshReadError(name, at_line(line_no), what);
  };
  std::string_view line;
  if (!next_line(line) || (split(line, tok), tok.size() != 1 || tok[0] != "ply")) {
    line_no = 1;
    throw fail("not a PLY file (the first line must be 'ply')");
  }
  bool have_format = false, ended = false;
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  while (next_line(line)) {
    split(line, tok);
    if (tok.empty()) continue;
    const std::string_view key = tok[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      ended = true;
      break;
    }
    if (key == "format") {
      if (tok.size() != 3) throw fail("expected 'format <type> 1.0'");
      if (tok[1] == "ascii") {
        format = PlyFormat::kAscii;
      } else if (tok[1] == "binary_little_endian") {
        format = PlyFormat::kLittle;
      } else if (tok[1] == "binary_big_endian") {
        format = PlyFormat::kBig;
      } else {
        throw fail("unknown PLY format '" + shown(tok[1]) + "'");
      }
      have_format = true;
    } else if (key == "element") {
      if (tok.size() != 3) throw fail("expected 'element <name> <count>'");
      PlyElement el;
      el.name = std::string(tok[1]);
      if (auto e = parse_count(tok[2], el.count); !e.empty()) {
        throw fail("element '" + shown(tok[1]) + "' count: " + e);
      }
      elements.push_back(std::move(el));
    } else if (key == "property") {
      if (elements.empty()) throw fail("property before any element");
      PlyProperty p;
      if (tok.size() == 5 && tok[1] == "list") {
        p.list = true;
        if (!scalar_from_name(tok[2], p.count) || !is_integer(p.count)) {
          throw fail("list count type '" + shown(tok[2]) + "' is not an integer type");
        }
        if (!scalar_from_name(tok[3], p.type)) throw fail("unknown type '" + shown(tok[3]) + "'");
        p.name = std::string(tok[4]);
      } else if (tok.size() == 3) {
        if (!scalar_from_name(tok[1], p.type)) throw fail("unknown type '" + shown(tok[1]) + "'");
        p.name = std::string(tok[2]);
      } else {
        throw fail("expected 'property <type> <name>' or 'property list <type> <type> <name>'");
      }
      elements.back().props.push_back(std::move(p));
    } else {
      throw fail("unknown header keyword '" + shown(key) + "'");
    }
  }
  if (!ended) throw MeshReadError(name, "", "the header has no end_header line");
  if (!have_format) throw fail("the header has no format line");

  // ---- what the mesh needs from the elements
  const PlyElement* vertex = nullptr;
  const PlyElement* face = nullptr;
  for (const PlyElement& el : elements) {
    if (el.name == "vertex" && vertex == nullptr) vertex = &el;
    if (el.name == "face" && face == nullptr) face = &el;
  }
  if (vertex == nullptr) throw fail("the header declares no vertex element");
  if (vertex->count > kMaxVertices) {
    throw fail("vertex count " + std::to_string(vertex->count) + " exceeds 2^32 - 1");
  }
  // Role of each vertex property: 0..5 = x y z nx ny nz, -1 other.
  std::vector<int> role(vertex->props.size(), -1);
  bool seen[6] = {false, false, false, false, false, false};
  static constexpr const char* kRoles[6] = {"x", "y", "z", "nx", "ny", "nz"};
  for (std::size_t i = 0; i < vertex->props.size(); ++i) {
    for (int r = 0; r < 6; ++r) {
      if (vertex->props[i].name == kRoles[r] && !seen[r]) {
        if (vertex->props[i].list)
          throw fail(std::string("vertex property ") + kRoles[r] + " is a list");
        role[i] = r;
        seen[r] = true;
      }
    }
  }
  if (!seen[0] || !seen[1] || !seen[2]) throw fail("the vertex element lacks x, y or z");
  const bool normals = seen[3] && seen[4] && seen[5];
  std::size_t face_list = std::numeric_limits<std::size_t>::max();
  if (face != nullptr) {
    for (std::size_t i = 0; i < face->props.size(); ++i) {
      if (face->props[i].list &&
          (face->props[i].name == "vertex_indices" || face->props[i].name == "vertex_index")) {
        face_list = i;
        break;
      }
    }
    if (face_list == std::numeric_limits<std::size_t>::max()) {
      throw fail("the face element has no list property vertex_indices");
    }
    if (!is_integer(face->props[face_list].type)) {
      throw fail("face vertex indices are not of an integer type");
    }
  }

  // ---- body
  PlyBody body(data, pos, format, line_no, name);
  SurfaceMesh m;
  std::vector<std::uint32_t> ids;
  const unsigned long long nv = vertex->count;
  for (const PlyElement& el : elements) {
    if (el.count == 0 || el.props.empty()) continue;
    // Every instance takes at least this much: a larger count is refused before any allocation.
    std::size_t min_size = 0;
    for (const PlyProperty& p : el.props) {
      min_size += body.ascii() ? 2 : scalar_size(p.list ? p.count : p.type);
    }
    if (el.count > (body.remaining() + 1) / min_size) {
      throw body.fail_here("element '" + shown(el.name) + "' announces " +
                           std::to_string(el.count) + " items, more than the " +
                           std::to_string(body.remaining()) + " remaining bytes can hold");
    }
    const bool is_vertex = &el == vertex, is_face = &el == face;
    if (is_vertex) {
      m.positions.resize(el.count);
      if (normals) m.normals.resize(el.count);
    }
    for (unsigned long long i = 0; i < el.count; ++i) {
      double v[6] = {0, 0, 0, 0, 0, 0};
      for (std::size_t k = 0; k < el.props.size(); ++k) {
        const PlyProperty& p = el.props[k];
        const auto what = [&] { return el.name + " " + std::to_string(i) + " " + p.name; };
        if (!p.list) {
          const double x = body.number(p.type, what);
          if (is_vertex && role[k] >= 0) {
            if (!std::isfinite(x)) throw body.fail(what() + " is not finite");
            v[role[k]] = x;
          }
          continue;
        }
        const double n = body.number(p.count, [&] { return what() + " count"; });
        if (n < 0) throw body.fail(what() + ": negative count " + std::to_string(n));
        const auto count = static_cast<unsigned long long>(n);
        const bool corners = is_face && k == face_list;
        if (corners && count < 3) {
          throw body.fail(what() + ": a face with " + std::to_string(count) + " corners");
        }
        ids.clear();
        for (unsigned long long c = 0; c < count; ++c) {
          const double x = body.number(p.type, what);
          if (!corners) continue;
          if (x < 0 || x >= static_cast<double>(nv)) {
            throw body.fail(what() + ": vertex index " + std::to_string(static_cast<long long>(x)) +
                            " out of range (" + std::to_string(nv) + " vertices)");
          }
          ids.push_back(static_cast<std::uint32_t>(x));
        }
        if (corners) {
          if (auto e = add_polygon(m, ids, 0); !e.empty()) throw body.fail(what() + ": " + e);
        }
      }
      if (is_vertex) {
        m.positions[i] = {v[0], v[1], v[2]};
        if (normals) m.normals[i] = {v[3], v[4], v[5]};
      }
    }
  }
  body.expect_end();
  return m;
}

// ---- OBJ ------------------------------------------------------------------------------------
//
// "v x y z [...]", "vn x y z", "vt ..." (counted, for index checks), "f r1 r2 r3 ..." with each
// corner "v", "v/vt", "v//vn" or "v/vt/vn", 1-based, negative = relative to the end of the list
// so far; forward references are allowed and checked at the end. Other statements (o, g, s,
// usemtl, mtllib, l, p, ...) are ignored. Normals in OBJ belong to face corners; the mesh keeps
// per-vertex normals: vertex i takes the normal of its first corner that names one, or, when no
// corner does and the file has as many vn as v, the i-th vn. If some vertex is left without a
// normal the mesh has none.

SurfaceMesh read_obj(std::string_view data, const std::string& name) {
  if (data.empty()) throw MeshReadError(name, "", "empty file");
  Lines lines(data);
  const auto fail = [&](const std::string& what) {
    return MeshReadError(name, at_line(lines.number()), what);
  };
  SurfaceMesh m;
  std::vector<Vec3> vn;
  std::size_t vt = 0;
  // Largest 1-based forward reference of each kind (v, vt, vn) and its line.
  unsigned long long max_ref[3] = {0, 0, 0};
  std::size_t max_ref_line[3] = {0, 0, 0};
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::array<std::uint32_t, 2>> corner_normal;  // (vertex, normal) per corner
  std::vector<std::string_view> tok;
  std::vector<std::uint32_t> ids;
  std::string_view text;
  while (lines.next(text)) {
    split(text, tok);
    if (tok.empty()) continue;
    const std::string_view key = tok[0];
    if (key == "v" || key == "vn") {
      if (tok.size() < 4) throw fail("'" + std::string(key) + "' needs three numbers");
      double x[3];
      for (std::size_t k = 0; k < 3; ++k) {
        if (auto e = parse_double(tok[k + 1], x[k]); !e.empty()) throw fail(e);
      }
      if (key == "v") {
        if (m.positions.size() >= kMaxVertices) throw fail("more than 2^32 - 1 vertices");
        m.positions.push_back({x[0], x[1], x[2]});
      } else {
        if (key == "vn" && tok.size() != 4) throw fail("'vn' needs exactly three numbers");
        vn.push_back({x[0], x[1], x[2]});
      }
    } else if (key == "vt") {
      ++vt;
    } else if (key == "f") {
      if (tok.size() < 4) throw fail("a face needs at least three corners");
      ids.clear();
      for (std::size_t c = 1; c < tok.size(); ++c) {
        const std::string_view ref = tok[c];
        std::string_view part[3];
        std::size_t parts = 0, b = 0;
        for (std::size_t i = 0; i <= ref.size(); ++i) {
          if (i == ref.size() || ref[i] == '/') {
            if (parts == 3) throw fail("corner '" + shown(ref) + "' has more than three parts");
            part[parts++] = ref.substr(b, i - b);
            b = i + 1;
          }
        }
        std::uint32_t resolved[3] = {kNone, kNone, kNone};
        const std::size_t have[3] = {m.positions.size(), vt, vn.size()};
        for (std::size_t k = 0; k < parts; ++k) {
          if (part[k].empty()) {
            if (k == 0) throw fail("corner '" + shown(ref) + "' has no vertex index");
            continue;
          }
          long long i = 0;
          if (auto e = parse_signed(part[k], i); !e.empty()) {
            throw fail("corner '" + shown(ref) + "': " + e);
          }
          if (i == 0) throw fail("corner '" + shown(ref) + "': index 0 (OBJ indices start at 1)");
          long long zero_based = 0;
          if (i < 0) {
            zero_based = static_cast<long long>(have[k]) + i;
            if (zero_based < 0) {
              throw fail("corner '" + shown(ref) + "': relative index " + std::to_string(i) +
                         " reaches before the first (only " + std::to_string(have[k]) + " so far)");
            }
          } else {
            if (static_cast<unsigned long long>(i) > kMaxVertices) {
              throw fail("corner '" + shown(ref) + "': index " + std::to_string(i) + " too large");
            }
            zero_based = i - 1;
            if (static_cast<unsigned long long>(i) > max_ref[k]) {
              max_ref[k] = static_cast<unsigned long long>(i);
              max_ref_line[k] = lines.number();
            }
          }
          resolved[k] = static_cast<std::uint32_t>(zero_based);
        }
        ids.push_back(resolved[0]);
        corner_normal.push_back({resolved[0], resolved[2]});
      }
      if (auto e = add_polygon(m, ids, 1); !e.empty()) throw fail(e);
    }
  }
  static constexpr const char* kKinds[3] = {"vertex", "texture coordinate", "normal"};
  const std::size_t have[3] = {m.positions.size(), vt, vn.size()};
  for (std::size_t k = 0; k < 3; ++k) {
    if (max_ref[k] > have[k]) {
      throw MeshReadError(name, at_line(max_ref_line[k]),
                          std::string(kKinds[k]) + " index " + std::to_string(max_ref[k]) +
                              " out of range (the file has " + std::to_string(have[k]) + ")");
    }
  }
  if (!vn.empty() && !m.positions.empty()) {
    std::vector<std::uint32_t> normal_of(m.positions.size(), kNone);
    for (const auto& [v, n] : corner_normal) {
      if (n != kNone && normal_of[v] == kNone) normal_of[v] = n;
    }
    bool complete = true;
    for (std::size_t v = 0; v < normal_of.size(); ++v) {
      if (normal_of[v] == kNone) {
        if (vn.size() == m.positions.size()) {
          normal_of[v] = static_cast<std::uint32_t>(v);
        } else {
          complete = false;
          break;
        }
      }
    }
    if (complete) {
      m.normals.resize(m.positions.size());
      for (std::size_t v = 0; v < normal_of.size(); ++v) m.normals[v] = vn[normal_of[v]];
    }
  }
  return m;
}

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw MeshReadError(path, "", "is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw MeshReadError(path, "", std::string("cannot open file: ") + std::strerror(err));
  }
  std::string data;
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    data.append(buf, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw MeshReadError(path, "", "read error");
  return data;
}

}  // namespace

SurfaceMesh read_mesh_from_memory(std::string_view data, MeshFormat format,
                                  const std::string& name) {
  SurfaceMesh m;
  switch (format) {
    case MeshFormat::kOff:
      m = read_off(data, name);
      break;
    case MeshFormat::kPly:
      m = read_ply(data, name);
      break;
    case MeshFormat::kObj:
      m = read_obj(data, name);
      break;
    default:
      throw std::invalid_argument(name + ": cannot read mesh format '" + to_string(format) +
                                  "' (readable: " + kReadable + ")");
  }
  // The readers check as they go; this is the last line of defence for the invariant.
  try {
    m.validate();
  } catch (const std::invalid_argument& e) {
    throw MeshReadError(name, "", e.what());
  }
  return m;
}

SurfaceMesh read_mesh(const std::string& path) {
  const MeshFormat format = format_from_path(path, true);
  const std::string data = read_file(path);
  return read_mesh_from_memory(data, format, path);
}

}  // namespace skinmesh::mesh
