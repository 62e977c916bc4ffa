// SPDX-License-Identifier: MIT
// The TetGen (.node/.ele/.face), VTK XML (.vtu) and FETK MCSF (.m) encoders (tet_io.hpp).
// TetGen as its manual's file-format pages describe the three files; VTU as VTK's XML file
// formats (UnstructuredGrid, ASCII DataArrays); MCSF as MC writes it (tet_io.hpp says what is
// uncertain there).
#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "tet_io_write.hpp"

namespace skinmesh::tet::detail {

// ---- TetGen ---------------------------------------------------------------------------------
// 1-based throughout: TetGen takes the numbering from the first index of each file.

std::string encode_tetgen_node(const TetMesh& m) {
  const bool weighted = !m.weights.empty();
  std::string s;
  put_uint(s, m.vertex_count());
  s += weighted ? " 3 1 1\n" : " 3 0 1\n";  // points, dimension, attributes, boundary markers
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    put_uint(s, v + 1);
    s += ' ';
    put_point(s, m.positions[v]);
    if (weighted) {
      s += ' ';
      put_double(s, m.weights[v]);
    }
    s += ' ';
    put_uint(s, kind_code(m.kind[v]));
    s += '\n';
  }
  return s;
}

std::string encode_tetgen_ele(const TetMesh& m) {
  std::string s;
  put_uint(s, m.tets.size());
  s += " 4 1\n";  // tetrahedra, nodes per tetrahedron, attributes (the region)
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    put_uint(s, t + 1);
    put_ids(s, m.tets[t], 1);
    s += ' ';
    put_uint(s, m.tet_region[t]);
    s += '\n';
  }
  return s;
}

std::string encode_tetgen_face(const TetMesh& m) {
  std::string s;
  put_uint(s, m.faces.size());
  s += " 1\n";  // faces, boundary markers
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    put_uint(s, f + 1);
    put_ids(s, m.faces[f], 1);
    s += ' ';
    put_uint(s, m.face_marker[f]);
    s += '\n';
  }
  return s;
}

// ---- VTU ------------------------------------------------------------------------------------

std::string encode_vtu(const TetMesh& m) {
  const std::size_t nt = m.tets.size();
  const std::size_t nf = m.faces.size();
  std::string s =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n"
      "<!-- skinmesh tetrahedral mesh -->\n"
      "<UnstructuredGrid>\n<Piece NumberOfPoints=\"";
  put_uint(s, m.vertex_count());
  s += "\" NumberOfCells=\"";
  put_uint(s, nt + nf);
  s += "\">\n";
  const auto open_array = [&s](const char* type, const char* name, int components) {
    s += "<DataArray type=\"";
    s += type;
    s += "\" Name=\"";
    s += name;
    s += '"';
    if (components != 1) s += " NumberOfComponents=\"3\"";
    s += " format=\"ascii\">\n";  // the newline: an empty array still has text
  };
  const char* close = "</DataArray>\n";

  s += "<PointData Scalars=\"kind\">\n";
  open_array("UInt8", "kind", 1);
  for (const VertexKind k : m.kind) {
    put_uint(s, kind_code(k));
    s += '\n';
  }
  s += close;
  if (!m.weights.empty()) {
    open_array("Float64", "weight", 1);
    for (const double w : m.weights) {
      put_double(s, w);
      s += '\n';
    }
    s += close;
  }
  s += "</PointData>\n<CellData Scalars=\"region\">\n";
  open_array("Int32", "region", 1);
  for (const std::uint32_t r : m.tet_region) {
    put_uint(s, r);
    s += '\n';
  }
  for (std::size_t f = 0; f < nf; ++f) s += "0\n";
  s += close;
  open_array("Int32", "marker", 1);
  for (std::size_t t = 0; t < nt; ++t) s += "0\n";
  for (const std::uint32_t k : m.face_marker) {
    put_uint(s, k);
    s += '\n';
  }
  s += close;
  s += "</CellData>\n<Points>\n";
  open_array("Float64", "Points", 3);
  for (const Point3& p : m.positions) {
    put_point(s, p);
    s += '\n';
  }
  s += close;
  s += "</Points>\n<Cells>\n";
  open_array("Int64", "connectivity", 1);
  for (const auto& t : m.tets) {
    put_ids(s, t, 0);
    s += '\n';
  }
  for (const auto& f : m.faces) {
    put_ids(s, f, 0);
    s += '\n';
  }
  s += close;
  open_array("Int64", "offsets", 1);
  for (std::size_t t = 1; t <= nt; ++t) {
    put_uint(s, 4 * t);
    s += '\n';
  }
  for (std::size_t f = 1; f <= nf; ++f) {
    put_uint(s, 4 * nt + 3 * f);
    s += '\n';
  }
  s += close;
  open_array("UInt8", "types", 1);
  for (std::size_t t = 0; t < nt; ++t) s += "10\n";  // VTK_TETRA
  for (std::size_t f = 0; f < nf; ++f) s += "5\n";   // VTK_TRIANGLE
  s += close;
  s += "</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return s;
}

// ---- MCSF -----------------------------------------------------------------------------------

namespace {

using Key = std::array<std::uint32_t, 3>;

Key sorted_key(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  Key k{a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}

}  // namespace

std::string encode_mcsf(const TetMesh& m) {
  // The marked faces by their vertex sets, for the face types (first marker of a repeat).
  std::vector<std::pair<Key, std::uint32_t>> marked;
  marked.reserve(m.faces.size());
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const auto& t = m.faces[f];
    marked.emplace_back(sorted_key(t[0], t[1], t[2]), m.face_marker[f]);
  }
  std::stable_sort(marked.begin(), marked.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  const auto type_of = [&marked](const Key& k) -> std::uint32_t {
    const auto it = std::lower_bound(marked.begin(), marked.end(), k,
                                     [](const auto& x, const Key& y) { return x.first < y; });
    return (it != marked.end() && it->first == k) ? it->second : 0;
  };

  std::string s = "% FETK MCSF tetrahedral mesh written by skinmesh\n\nmcsf_begin=1;\n\n";
  s += "      dim=3;         % intrinsic manifold dimension\n";
  s += "    dimii=3;         % imbedding manifold dimension\n";
  s += " vertices=";
  put_uint(s, m.vertex_count());
  s += ";         % number of vertices\nsimplices=";
  put_uint(s, m.tets.size());
  s += ";         % number of simplices\n\nvert=[\n% Vert-ID Chrt X-Coordinate Y-Coordinate "
       "Z-Coordinate\n";
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    put_uint(s, v);
    s += " 0 ";
    put_point(s, m.positions[v]);
    s += '\n';
  }
  s += "];\n\nsimp=[\n% Simp-ID Grp Mat Face-Types Vertex-Numbers\n";
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const auto& c = m.tets[t];
    put_uint(s, t);
    s += " 0 ";
    put_uint(s, m.tet_region[t]);
    // Face i is opposite vertex i.
    const Key opposite[4] = {sorted_key(c[1], c[2], c[3]), sorted_key(c[0], c[2], c[3]),
                             sorted_key(c[0], c[1], c[3]), sorted_key(c[0], c[1], c[2])};
    for (const Key& k : opposite) {
      s += ' ';
      put_uint(s, type_of(k));
    }
    put_ids(s, c, 0);
    s += '\n';
  }
  s += "];\n\nmcsf_end=1;\n";
  return s;
}

}  // namespace skinmesh::tet::detail
