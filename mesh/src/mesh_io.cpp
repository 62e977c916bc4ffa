// SPDX-License-Identifier: MIT
// Surface mesh files (mesh_io.hpp): formats by extension, the error types, write_mesh through
// the base library's atomic writer, and read_mesh's dispatch to the readers
// (mesh_io_read_text.cpp, mesh_io_read_ply.cpp). The encoders are in mesh_io_write.cpp.
#include "skinmesh/mesh/mesh_io.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

#include "mesh_io_read.hpp"
#include "skinmesh/base/atomic_file.hpp"
#include "skinmesh/base/text_fields.hpp"

namespace skinmesh::mesh {
namespace {

// ---- names ----------------------------------------------------------------------------------

// The extension with its dot, lower case ("" if none).
std::string extension_of(const std::string& path) { return base::lower_extension(path); }

constexpr const char* kWritable = ".off, .ply, .obj, .stl, .vtk, .vtu, .vert/.face (MSMS)";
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
    case MeshFormat::kVtu:
      return "vtu";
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
  } else if (ext == ".vtu") {
    f = MeshFormat::kVtu;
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
// Writing
// =============================================================================================

void write_mesh(const std::string& path, const SurfaceMesh& mesh, const WriteOptions& options) {
  const MeshFormat format = format_from_path(path);
  std::vector<std::pair<std::string, std::string>> files;
  if (format == MeshFormat::kMsms) {
    // The stem keeps the case of the given name; the extensions are MSMS's.
    const std::string stem = path.substr(0, path.size() - extension_of(path).size());
    files.emplace_back(stem + ".vert", encode_mesh(mesh, format, options));
    files.emplace_back(stem + ".face", encode_msms_face_file(mesh, options));
  } else {
    files.emplace_back(path, encode_mesh(mesh, format, options));
  }
  try {
    base::write_files_atomically(files);
  } catch (const base::AtomicWriteError& e) {
    throw MeshWriteError(e.file(), e.reason());
  }
}

// =============================================================================================
// Reading
// =============================================================================================

namespace {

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
      m = detail::read_off(data, name);
      break;
    case MeshFormat::kPly:
      m = detail::read_ply(data, name);
      break;
    case MeshFormat::kObj:
      m = detail::read_obj(data, name);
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
