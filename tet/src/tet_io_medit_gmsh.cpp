// SPDX-License-Identifier: MIT
// The MEDIT (.mesh) and Gmsh 4.1 (.msh) encoders (tet_io.hpp). MEDIT as its ASCII keywords
// are defined by libMeshb (Frey's Medit, Maréchal's Gamma Mesh Format); Gmsh as the MSH 4.1
// section layout of Gmsh's reference manual ("MSH file format").
#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "tet_io_write.hpp"

namespace skinmesh::tet::detail {
namespace {

// The cells of each tag (marker or region), in increasing tag order, each list in mesh order.
using Groups = std::map<std::uint32_t, std::vector<std::size_t>>;

Groups group(const std::vector<std::uint32_t>& tags) {
  Groups out;
  for (std::size_t i = 0; i < tags.size(); ++i) out[tags[i]].push_back(i);
  return out;
}

// A physical group's name: what the tag means in tet_mesh.hpp.
std::string marker_name(std::uint32_t m) {
  static constexpr const char* kBoxFaces[6] = {"-x", "+x", "-y", "+y", "-z", "+z"};
  if (m >= kBoxMarker && m < kBoxMarker + 6) return std::string("box_") + kBoxFaces[m - kBoxMarker];
  if (m >= 1 && m < kBoxMarker) return "skin_" + std::to_string(m - 1);
  return "marker_" + std::to_string(m);
}

std::string region_name(std::uint32_t r) {
  if (r == kBodyRegion) return "body";
  if (r == kSolventRegion) return "solvent";
  if (r >= kFirstCavityRegion) return "cavity_" + std::to_string(r - kFirstCavityRegion);
  return "region_" + std::to_string(r);
}

// Bounding box of the nodes of some cells: min x y z, max x y z.
template <std::size_t N>
std::array<double, 6> box_of(const TetMesh& m,
                             const std::vector<std::array<std::uint32_t, N>>& cells,
                             const std::vector<std::size_t>& which) {
  std::array<double, 6> b{};
  bool first = true;
  for (const std::size_t c : which) {
    for (const std::uint32_t v : cells[c]) {
      const Point3& p = m.positions[v];
      const double q[3] = {p.x, p.y, p.z};
      for (std::size_t k = 0; k < 3; ++k) {
        if (first || q[k] < b[k]) b[k] = q[k];
        if (first || q[k] > b[k + 3]) b[k + 3] = q[k];
      }
      first = false;
    }
  }
  return b;
}

// "tag minX minY minZ maxX maxY maxZ 1 tag 0": an entity that is its own physical group and
// names no bounding entities (optional in the format; Gmsh makes discrete entities of them).
void put_entity(std::string& s, std::uint32_t tag, const std::array<double, 6>& box) {
  put_uint(s, tag);
  for (const double x : box) {
    s += ' ';
    put_double(s, x);
  }
  s += " 1 ";
  put_uint(s, tag);
  s += " 0\n";
}

}  // namespace

std::string encode_medit(const TetMesh& m) {
  std::string s = "MeshVersionFormatted 2\nDimension 3\nVertices\n";
  put_uint(s, m.vertex_count());
  s += '\n';
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    put_point(s, m.positions[v]);
    s += ' ';
    put_uint(s, kind_code(m.kind[v]));
    s += '\n';
  }
  if (!m.faces.empty()) {
    s += "Triangles\n";
    put_uint(s, m.faces.size());
    s += '\n';
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
      put_ids(s, m.faces[f], 1);
      s += ' ';
      put_uint(s, m.face_marker[f]);
      s += '\n';
    }
  }
  if (!m.tets.empty()) {
    s += "Tetrahedra\n";
    put_uint(s, m.tets.size());
    s += '\n';
    for (std::size_t t = 0; t < m.tets.size(); ++t) {
      put_ids(s, m.tets[t], 1);
      s += ' ';
      put_uint(s, m.tet_region[t]);
      s += '\n';
    }
  }
  s += "End\n";
  return s;
}

std::string encode_gmsh(const TetMesh& m) {
  const Groups markers = group(m.face_marker);
  const Groups regions = group(m.tet_region);
  const std::size_t n = m.vertex_count();
  if (n > 0 && markers.empty() && regions.empty()) {
    throw std::invalid_argument(
        "tet mesh: without tetrahedra or faces, Gmsh has no entity "
        "to hold the vertices");
  }
  std::string s = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n";
  put_uint(s, markers.size() + regions.size());
  s += '\n';
  for (const auto& [tag, cells] : markers) {
    s += "2 ";
    put_uint(s, tag);
    s += " \"" + marker_name(tag) + "\"\n";
  }
  for (const auto& [tag, cells] : regions) {
    s += "3 ";
    put_uint(s, tag);
    s += " \"" + region_name(tag) + "\"\n";
  }
  s += "$EndPhysicalNames\n$Entities\n0 0 ";
  put_uint(s, markers.size());
  s += ' ';
  put_uint(s, regions.size());
  s += '\n';
  for (const auto& [tag, cells] : markers) put_entity(s, tag, box_of(m, m.faces, cells));
  for (const auto& [tag, cells] : regions) put_entity(s, tag, box_of(m, m.tets, cells));
  s += "$EndEntities\n";

  // All nodes in one block: a node belongs to one entity in the file, but elements name nodes
  // by tag, so a triangle's nodes may sit on a volume.
  s += "$Nodes\n";
  if (n == 0) {
    s += "0 0 0 0\n";
  } else {
    s += "1 ";
    put_uint(s, n);
    s += " 1 ";
    put_uint(s, n);
    s += regions.empty() ? "\n2 " : "\n3 ";
    put_uint(s, regions.empty() ? markers.begin()->first : regions.begin()->first);
    s += " 0 ";
    put_uint(s, n);
    s += '\n';
    for (std::size_t v = 1; v <= n; ++v) {
      put_uint(s, v);
      s += '\n';
    }
    for (const Point3& p : m.positions) {
      put_point(s, p);
      s += '\n';
    }
  }
  s += "$EndNodes\n$Elements\n";
  const std::size_t elements = m.faces.size() + m.tets.size();
  put_uint(s, markers.size() + regions.size());
  s += ' ';
  put_uint(s, elements);
  s += elements == 0 ? " 0 0\n" : " 1 ";
  if (elements > 0) {
    put_uint(s, elements);
    s += '\n';
  }
  std::size_t next = 1;
  for (const auto& [tag, cells] : markers) {
    s += "2 ";
    put_uint(s, tag);
    s += " 2 ";  // 3-node triangle
    put_uint(s, cells.size());
    s += '\n';
    for (const std::size_t f : cells) {
      put_uint(s, next++);
      put_ids(s, m.faces[f], 1);
      s += '\n';
    }
  }
  for (const auto& [tag, cells] : regions) {
    s += "3 ";
    put_uint(s, tag);
    s += " 4 ";  // 4-node tetrahedron
    put_uint(s, cells.size());
    s += '\n';
    for (const std::size_t t : cells) {
      put_uint(s, next++);
      put_ids(s, m.tets[t], 1);
      s += '\n';
    }
  }
  s += "$EndElements\n";
  if (!m.weights.empty() && n > 0) {
    // One string tag (the view's name), one real tag (the time), three integer tags (time
    // step, components, values).
    s += "$NodeData\n1\n\"weight\"\n1\n0\n3\n0\n1\n";
    put_uint(s, n);
    s += '\n';
    for (std::size_t v = 0; v < n; ++v) {
      put_uint(s, v + 1);
      s += ' ';
      put_double(s, m.weights[v]);
      s += '\n';
    }
    s += "$EndNodeData\n";
  }
  return s;
}

}  // namespace skinmesh::tet::detail
