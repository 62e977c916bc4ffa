// SPDX-License-Identifier: MIT
// Volume mesh files (tet_io.hpp): formats by extension, the checks every format needs, and the
// writes through the base library's atomic writer. The encoders are in tet_io_medit_gmsh.cpp
// and tet_io_tetgen_vtu_mcsf.cpp.
#include "skinmesh/tet/tet_io.hpp"

#include <cstdint>
#include <filesystem>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "skinmesh/base/atomic_file.hpp"
#include "skinmesh/base/text_fields.hpp"
#include "tet_io_write.hpp"

namespace skinmesh::tet {
namespace {

// The extension with its dot, lower case ("" if none).
std::string extension_of(const std::string& path) { return base::lower_extension(path); }

bool is_tetgen_extension(const std::string& ext) {
  return ext == ".node" || ext == ".ele" || ext == ".face";
}

// The checks of tet_io.hpp beyond validate(): tags the formats can hold.
void check_mesh(const TetMesh& m) {
  m.validate();
  constexpr std::uint32_t kIntMax = std::numeric_limits<std::int32_t>::max();
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    if (m.face_marker[f] == 0) {
      throw std::invalid_argument("tet mesh: face " + std::to_string(f) +
                                  " has marker 0 (reserved: no marker in .vtu, interior in .m)");
    }
    if (m.face_marker[f] > kIntMax) {
      throw std::invalid_argument("tet mesh: face " + std::to_string(f) +
                                  " has a marker beyond the int range of the file formats");
    }
  }
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    if (m.tet_region[t] > kIntMax) {
      throw std::invalid_argument("tet mesh: tetrahedron " + std::to_string(t) +
                                  " has a region beyond the int range of the file formats");
    }
  }
}

std::string encode_single(const TetMesh& m, TetFormat format) {
  switch (format) {
    case TetFormat::kMedit:
      return detail::encode_medit(m);
    case TetFormat::kGmsh:
      return detail::encode_gmsh(m);
    case TetFormat::kVtu:
      return detail::encode_vtu(m);
    case TetFormat::kMcsf:
      return detail::encode_mcsf(m);
    case TetFormat::kTetgen:
      break;
  }
  throw std::invalid_argument("tet mesh: TetGen's three files cannot go to one stream");
}

}  // namespace

const char* to_string(TetFormat f) {
  switch (f) {
    case TetFormat::kMedit:
      return "medit";
    case TetFormat::kGmsh:
      return "gmsh";
    case TetFormat::kTetgen:
      return "tetgen";
    case TetFormat::kVtu:
      return "vtu";
    case TetFormat::kMcsf:
      return "mcsf";
  }
  return "?";
}

std::optional<TetFormat> tet_format_from_path(const std::string& path) {
  const std::string ext = extension_of(path);
  if (ext == ".mesh") return TetFormat::kMedit;
  if (ext == ".msh") return TetFormat::kGmsh;
  if (is_tetgen_extension(ext)) return TetFormat::kTetgen;
  if (ext == ".vtu") return TetFormat::kVtu;
  if (ext == ".m") return TetFormat::kMcsf;
  return std::nullopt;
}

std::string tet_format_names() { return ".mesh, .msh, .node/.ele/.face, .vtu, .m"; }

std::vector<std::string> tet_output_paths(const std::string& path, TetFormat format) {
  if (format != TetFormat::kTetgen) return {path};
  const std::string ext = extension_of(path);
  // The stem keeps the case of the given name; the extensions are TetGen's.
  const std::string stem =
      is_tetgen_extension(ext) ? path.substr(0, path.size() - ext.size()) : path;
  return {stem + ".node", stem + ".ele", stem + ".face"};
}

void write_tet_mesh(const TetMesh& mesh, const std::string& path, TetFormat format) {
  check_mesh(mesh);
  const std::vector<std::string> paths = tet_output_paths(path, format);
  std::vector<std::pair<std::string, std::string>> files;
  if (format == TetFormat::kTetgen) {
    files.emplace_back(paths[0], detail::encode_tetgen_node(mesh));
    files.emplace_back(paths[1], detail::encode_tetgen_ele(mesh));
    files.emplace_back(paths[2], detail::encode_tetgen_face(mesh));
  } else {
    files.emplace_back(paths[0], encode_single(mesh, format));
  }
  try {
    base::write_files_atomically(files);
  } catch (const base::AtomicWriteError& e) {
    throw TetWriteError(e.what());
  }
}

void write_tet_mesh(const TetMesh& mesh, std::ostream& out, TetFormat format) {
  if (format == TetFormat::kTetgen) {
    throw std::invalid_argument("tet mesh: TetGen's three files cannot go to one stream");
  }
  check_mesh(mesh);
  const std::string bytes = encode_single(mesh, format);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.flush();
  if (!out) throw TetWriteError("output stream: write failed");
}

}  // namespace skinmesh::tet
