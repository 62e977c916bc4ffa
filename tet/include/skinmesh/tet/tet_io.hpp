// SPDX-License-Identifier: MIT
// Volume mesh files (docs/design.md §5): the writers of tet/'s meshes, chosen by extension,
// each carrying the regions and face markers of tet_mesh.hpp, for the finite-element tools
// that read them (issue 17: FEniCS via meshio, Gmsh, TetGen users, ParaView, FETK/APBS-FEM).
//
//   extension            content (indices 1-based unless said otherwise)
//   .mesh   MEDIT        MeshVersionFormatted 2, Dimension 3; Vertices "x y z ref" with ref the
//                        VertexKind (0 interior, 1 skin, 2 box); Triangles "a b c marker";
//                        Tetrahedra "a b c d region"; End.
//   .msh    Gmsh 4.1     ASCII, data size 8. $PhysicalNames: one dim-2 group per face marker
//                        (physical tag = marker; "skin_K" for 1 + K below kBoxMarker, "box_-x",
//                        "box_+x", ... for kBoxMarker + 0..5, "marker_M" otherwise) and one
//                        dim-3 group per region ("body", "solvent", "cavity_K" for
//                        kFirstCavityRegion + K, "region_R" otherwise). $Entities: no points
//                        or curves, one surface per marker (tag = physical tag = marker), one
//                        volume per region (tag = physical tag = region), each with the
//                        bounding box of its elements' nodes and no bounding entities.
//                        $Nodes: one block, all nodes on the volume of the least region (or,
//                        without tetrahedra, the surface of the least marker; vertices with
//                        neither are refused: std::invalid_argument). $Elements: a
//                        block of triangles (type 2) per marker, then one of tetrahedra
//                        (type 4) per region, in increasing tag order, element tags 1..N in
//                        file order. With weights, a $NodeData "weight" (one real per node).
//   .node/.ele/.face     TetGen: all three files with the path's stem. .node "n 3 A 1" then
//           TetGen       "i x y z [w] kind" (A = 1 with weights: the weight as the point's
//                        attribute, TetGen's -w takes it); .ele "m 4 1" then "i a b c d region";
//                        .face "f 1" then "i a b c marker".
//   .vtu    VTK XML      UnstructuredGrid, ASCII: the tetrahedra (cell type 10), then the faces
//                        (type 5), 0-based; CellData Int32 "region" (0 on faces) and "marker"
//                        (0 on tetrahedra); PointData UInt8 "kind" and, with weights, Float64
//                        "weight".
//   .m      FETK MCSF    MC's simplex format (what APBS-FEM reads), 0-based: "vert" rows
//                        "id chart x y z" (chart 0), "simp" rows "id grp mat t0 t1 t2 t3 a b c
//                        d" with grp 0, mat = region, and t_i the type of the face opposite
//                        vertex i: the marker of the face when it is one of `faces` (an
//                        interface face gets it in both of its tetrahedra), else 0 (interior).
//
// Doubles are written in the shortest form that reads back as the same double
// (std::to_chars), so every format holds the coordinates (and weights) exactly. Every
// tetrahedron keeps its vertex order: positively oriented as TetMesh requires, which is the
// orientation each of these formats expects (MEDIT's, Gmsh's and VTK's reference tetrahedra
// have d on the side into which (b - a) x (c - a) points).
//
// The tests read every file back with parsers of their own, with meshio (all but MCSF and the
// .face, which meshio does not read) and, where it is installed, with Gmsh.
//
// Before anything is written the mesh must pass TetMesh::validate(), have no face marker 0
// (0 is "no marker" in .vtu and "interior" in .m) and no region or marker above 2^31 - 1 (Gmsh
// tags and the .vtu arrays are int): std::invalid_argument otherwise. Files are written
// atomically (skinmesh/base/atomic_file.hpp): every file of a write or none; on failure
// TetWriteError, and no target is created or changed.
//
// MCSF follows the layout MC itself writes (the "mcsf_begin=1;" header with dim, dimii,
// vertices and simplices, then vert=[...]; and simp=[...];) and the sample meshes shipped with
// FETK and APBS, whose face types sit opposite the vertex of the same position. What is
// uncertain: MC reads a face type as a boundary condition (non-zero: boundary; odd: Dirichlet,
// even: Neumann, as MC's headers define them), so the markers, written as they are, may need
// renumbering for APBS-FEM; and what MC makes of a non-zero type on an interface face, shared
// by two tetrahedra, is not checked here (no MC reader is at hand).
#pragma once

#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "skinmesh/tet/tet_mesh.hpp"

namespace skinmesh::tet {

enum class TetFormat : unsigned char { kMedit, kGmsh, kTetgen, kVtu, kMcsf };

const char* to_string(TetFormat f);  // "medit", "gmsh", "tetgen", "vtu", "mcsf"

// By extension, case-insensitive: .mesh, .msh, .node/.ele/.face, .vtu, .m; nullopt otherwise.
std::optional<TetFormat> tet_format_from_path(const std::string& path);

// The extensions, for usage and error messages: ".mesh, .msh, .node/.ele/.face, .vtu, .m".
std::string tet_format_names();

// The files a write of `path` in `format` makes: the path itself, or for TetGen the stem's
// .node, .ele and .face (the stem: the path without a .node, .ele or .face extension, any case;
// the whole path when it has none of them).
std::vector<std::string> tet_output_paths(const std::string& path, TetFormat format);

struct TetWriteError : std::runtime_error {
  using std::runtime_error::runtime_error;  // what(): "<file>: <reason>"
};

// Writes every file of tet_output_paths(path, format), all or none.
void write_tet_mesh(const TetMesh& mesh, const std::string& path, TetFormat format);

// The single-file formats to a stream (for "-o -"); std::invalid_argument for TetGen, and
// TetWriteError when the stream fails. The bytes are those write_tet_mesh puts in the file.
void write_tet_mesh(const TetMesh& mesh, std::ostream& out, TetFormat format);

}  // namespace skinmesh::tet
