// SPDX-License-Identifier: MIT
// Surface mesh files (docs/design.md §5): writers chosen by the file's extension, readers for
// the formats that can carry a whole mesh back.
//
//   extension     write                                               read
//   .off          ASCII OFF (positions, triangles)                    OFF, COFF, NOFF, CNOFF
//   .ply          binary little-endian PLY: float x y z, float nx ny  ascii, binary little and
//                 nz when there are normals, faces as a list uchar    big endian; any numeric
//                 int vertex_indices                                  property type
//   .obj          Wavefront OBJ: v, vn (with normals), f a//a ...     v, vn, f in all four forms
//   .stl          binary STL, facet normals from the triangles        -
//   .vtk          legacy ASCII VTK POLYDATA: POINTS, POLYGONS and     -
//                 POINT_DATA (normals, rho, component, atom) when any
//   .vert / .face MSMS: both files with the same stem (see below)     -
//
// Extensions are matched case-insensitively. Text formats write doubles in the shortest form
// that reads back to the same double (std::to_chars), so OFF, OBJ and VTK round-trip exactly;
// binary PLY and STL store floats (a finite coordinate beyond the float range is refused rather
// than written as infinity).
//
// MSMS (Sanner's .vert/.face pair): two '#' comment lines, a counts line, then per vertex
//   "x y z nx ny nz 0 face atom" with %9.3f columns (fixed 3 decimals, as MSMS writes them),
//   face = component + 1 (1 without components), atom = atom index + 1 (0 without atoms),
//   normals 0 0 0 without normals; the counts line is "vertices spheres density probe" with
//   spheres = largest atom index + 1 (0 without atoms) and density = probe = 0;
// and per face "v1 v2 v3 1 face" with 1-based vertex ids and face = component of v1 + 1.
//
// Atomic output (skinmesh/base/atomic_file.hpp): every file is first written to a temporary
// file in the target's directory (name: the target's name + ".tmp-<pid>-<n>") and then renamed
// over the target, so a reader never sees a partial file. When the file system refuses, the
// temporaries are removed and MeshWriteError is thrown; no target is created or changed. (For
// MSMS the two renames are not one atomic step: if the second fails, the .vert already renamed
// is removed again, so an older .vert of that name would be lost.)
//
// Readers return a mesh that passes SurfaceMesh::validate(). Polygons with more than three
// corners are split into a fan (v0, vi, vi+1). OFF is read line by line (one vertex or face per
// line, colour values after them ignored). PLY properties other than x y z nx ny nz and
// vertex_indices (or vertex_index), and elements other than vertex and face, are skipped.
// OBJ normals belong to face corners: vertex i takes the normal of its first corner naming one
// (or, if no corner does and there are as many vn as v, the i-th vn); if some vertex is left
// without one, the mesh has no normals. Forward references in OBJ faces are allowed.
//
// Anything wrong with a file -- a missing or malformed header, a count that is negative, too
// large or not a number, a non-numeric or non-finite value, an index out of range, a face
// repeating a vertex or with fewer than three corners, a truncated binary body, trailing data --
// throws MeshReadError naming the file, the line (text) or byte offset (binary) and what was
// wrong. Counts are checked against the bytes that follow before anything is allocated for
// them, so hostile input never crashes the reader, and memory stays in proportion to the file.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

#include "skinmesh/mesh/surface_mesh.hpp"

namespace skinmesh::mesh {

enum class MeshFormat : unsigned char { kOff, kPly, kObj, kStl, kVtk, kMsms };

const char* to_string(MeshFormat f);  // "off", "ply", "obj", "stl", "vtk", "msms"

// The format of a path from its extension; std::invalid_argument listing the supported
// extensions otherwise (for_reading: only the readable ones).
MeshFormat format_from_path(const std::string& path, bool for_reading = false);

class MeshReadError : public std::runtime_error {
 public:
  // location: "line N", "byte N" or empty (the file as a whole).
  MeshReadError(std::string file, std::string location, const std::string& what);
  const std::string& file() const { return file_; }
  const std::string& location() const { return location_; }

 private:
  std::string file_;
  std::string location_;
};

class MeshWriteError : public std::runtime_error {
 public:
  MeshWriteError(std::string file, const std::string& what);
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// Writes the mesh in the format of the path's extension. Throws std::invalid_argument for an
// unknown extension or a mesh that fails validate() (or, for float formats, a coordinate
// beyond the float range), MeshWriteError when the file system refuses; in every case no
// target file is created or changed and no temporary file is left.
void write_mesh(const std::string& path, const SurfaceMesh& mesh);

// The bytes write_mesh would write, for one format (MSMS: the .vert file;
// encode_msms_face_file gives the .face file). Same exceptions as write_mesh for the mesh.
std::string encode_mesh(const SurfaceMesh& mesh, MeshFormat format);
std::string encode_msms_face_file(const SurfaceMesh& mesh);

// Reads a .off, .ply or .obj file (by extension; others: std::invalid_argument).
SurfaceMesh read_mesh(const std::string& path);
// The same from bytes in memory; `name` is the file name used in error messages.
SurfaceMesh read_mesh_from_memory(std::string_view data, MeshFormat format,
                                  const std::string& name);

}  // namespace skinmesh::mesh
