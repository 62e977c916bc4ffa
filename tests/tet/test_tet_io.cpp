// SPDX-License-Identifier: MIT
// Volume mesh files: every format of tet_io.hpp written and parsed back by small parsers
// written here from the formats' descriptions (MEDIT's keywords, Gmsh's MSH 4.1 sections,
// TetGen's .node/.ele/.face, VTK's XML DataArrays, MC's vert/simp rows), nothing of the
// writers' code: every coordinate and weight bit for bit, every tetrahedron, region, face and
// marker; the atomic-write contract (nothing created, an existing file untouched); the
// extension table; and, where Debian's python3-meshio is installed, meshio reading every file
// back (tests/tools/tet_meshio_read.py: counts, orientation, the region and marker sets).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "skinmesh/tet/tet_io.hpp"
#include "skinmesh/tet/tet_mesh.hpp"
#include "support/temp_dir.hpp"

namespace skinmesh {
namespace {

namespace fs = std::filesystem;
using test::TempDir;
using tet::TetFormat;
using tet::TetMesh;
using tet::VertexKind;
using Tet = std::array<std::uint32_t, 4>;
using Tri = std::array<std::uint32_t, 3>;

// ---- fixtures -------------------------------------------------------------------------------

// The sign of det(b - a, c - a, d - a) for integer corners (exact in double).
double det3(const std::array<int, 3>& a, const std::array<int, 3>& b, const std::array<int, 3>& c,
            const std::array<int, 3>& d) {
  const auto diff = [](const std::array<int, 3>& p, const std::array<int, 3>& q, std::size_t k) {
    return static_cast<double>(p[k] - q[k]);
  };
  const double u[3] = {diff(b, a, 0), diff(b, a, 1), diff(b, a, 2)};
  const double v[3] = {diff(c, a, 0), diff(c, a, 1), diff(c, a, 2)};
  const double w[3] = {diff(d, a, 0), diff(d, a, 1), diff(d, a, 2)};
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
         u[2] * (v[0] * w[1] - v[1] * w[0]);
}

// The unit cube's corners (bit 0: x, bit 1: y, bit 2: z) mapped to coordinates no short
// decimal holds, split into the six Kuhn tetrahedra around the diagonal 0-7 (each made
// positive on the integer corners; the map scales by a positive factor, so it stays so),
// three in region 1 and three in region 3 (a cavity's). Faces: the twelve boundary
// triangles, marked by cube face (kBoxMarker + 0..5) and turned to face outward, and the
// interface triangles between the two regions, marked skin_marker(0). Kinds and the lack of
// weights vary the rest.
TetMesh cube_mesh() {
  TetMesh m;
  std::array<std::array<int, 3>, 8> corner;
  for (int i = 0; i < 8; ++i) {
    corner[static_cast<std::size_t>(i)] = {i & 1, (i >> 1) & 1, (i >> 2) & 1};
    const auto& c = corner[static_cast<std::size_t>(i)];
    m.positions.push_back({1e3 / 7 + c[0] / 3.0, -2.0 / 3 + c[1] * 0.1, 1e-5 + c[2] * 1e-7 / 3});
    m.kind.push_back(static_cast<VertexKind>(i % 3));
  }
  // The six paths 0 -> e_i -> e_i + e_j -> 7, in cyclic order around the diagonal.
  const int axes[6][3] = {{0, 1, 2}, {1, 0, 2}, {1, 2, 0}, {2, 1, 0}, {2, 0, 1}, {0, 2, 1}};
  for (int k = 0; k < 6; ++k) {
    const std::uint32_t b = 1u << axes[k][0];
    const std::uint32_t c = b | (1u << axes[k][1]);
    Tet t{0, b, c, 7};
    if (det3(corner[t[0]], corner[t[1]], corner[t[2]], corner[t[3]]) < 0) std::swap(t[1], t[2]);
    m.tets.push_back(t);
    m.tet_region.push_back(k < 3 ? tet::kBodyRegion : tet::kFirstCavityRegion);
  }
  // Faces of the tetrahedra, each seen from its tetrahedron (normal inward for (a, b, c)
  // opposite d in a positive tetrahedron); count the sorted triples.
  std::map<Tri, std::vector<std::pair<std::size_t, Tri>>> seen;
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const Tet& c = m.tets[t];
    // Outward: the face opposite vertex i, ordered so that its normal points away from c[i].
    const Tri out[4] = {
        {c[1], c[2], c[3]}, {c[0], c[3], c[2]}, {c[0], c[1], c[3]}, {c[0], c[2], c[1]}};
    for (const Tri& f : out) {
      Tri key = f;
      std::sort(key.begin(), key.end());
      seen[key].push_back({t, f});
    }
  }
  for (const auto& [key, uses] : seen) {
    if (uses.size() == 1) {
      const Tri& f = uses[0].second;
      // The cube face: the axis on which the three corners agree, and the side.
      for (int axis = 0; axis < 3; ++axis) {
        const int side = corner[f[0]][static_cast<std::size_t>(axis)];
        if (corner[f[1]][static_cast<std::size_t>(axis)] == side &&
            corner[f[2]][static_cast<std::size_t>(axis)] == side) {
          m.faces.push_back(f);
          m.face_marker.push_back(tet::kBoxMarker + static_cast<std::uint32_t>(2 * axis + side));
        }
      }
    } else if (m.tet_region[uses[0].first] != m.tet_region[uses[1].first]) {
      const auto& in_body = m.tet_region[uses[0].first] == tet::kBodyRegion ? uses[0] : uses[1];
      m.faces.push_back(in_body.second);  // seen from outside the body
      m.face_marker.push_back(tet::skin_marker(0));
    }
  }
  m.validate();
  return m;
}

// One tetrahedron with weights, all four faces on the skin's component 2, at coordinates
// whose shortest forms need 17 digits and exponents.
TetMesh single_tet() {
  TetMesh m;
  m.positions = {
      {0.1, 0.2, 0.3}, {1e300 / 3, 0.2, 0.3}, {0.1, 1e-300 / 3, 0.3}, {0.1, 0.2, 2.0 / 3}};
  // Orientation: b - a = (+, 0, 0), c - a = (0, -, 0), d - a = (0, 0, +): negative; swap b, c.
  m.kind = {VertexKind::kSkin, VertexKind::kSkin, VertexKind::kInterior, VertexKind::kBox};
  m.weights = {0.0, 1.0 / 3, 5e-324, 2.5};
  m.tets = {{0, 2, 1, 3}};
  m.tet_region = {tet::kBodyRegion};
  m.faces = {{2, 1, 3}, {0, 3, 1}, {0, 2, 3}, {0, 1, 2}};
  m.face_marker = {3, 3, 3, 3};
  m.validate();
  return m;
}

// ---- the independent parsers ----------------------------------------------------------------

struct Parsed {
  std::vector<Point3> positions;
  std::vector<int> kinds;                            // empty if the format has none
  std::vector<double> weights;                       // empty if none
  std::vector<std::pair<Tet, std::uint32_t>> tets;   // with the region
  std::vector<std::pair<Tri, std::uint32_t>> faces;  // with the marker
};

// Whitespace-separated tokens, each with its line; comment lines (starting with `comment`
// after blanks) and the rest of a line after `comment` are dropped when comment != 0.
class Tokens {
 public:
  Tokens(const std::string& text, char comment) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      if (comment != 0) {
        if (const auto at = line.find(comment); at != std::string::npos) line.resize(at);
      }
      std::istringstream ls(line);
      std::string w;
      while (ls >> w) words_.push_back(w);
    }
  }
  bool done() const { return i_ >= words_.size(); }
  std::string next() {
    if (done()) {
      ADD_FAILURE() << "unexpected end of file";
      return "";
    }
    return words_[i_++];
  }
  void expect(const std::string& w) { EXPECT_EQ(next(), w); }
  double real() {
    const std::string w = next();
    double x = 0;
    const auto r = std::from_chars(w.data(), w.data() + w.size(), x);
    EXPECT_TRUE(r.ec == std::errc() && r.ptr == w.data() + w.size()) << "not a number: " << w;
    return x;
  }
  long long integer() {
    const std::string w = next();
    long long x = 0;
    const auto r = std::from_chars(w.data(), w.data() + w.size(), x);
    EXPECT_TRUE(r.ec == std::errc() && r.ptr == w.data() + w.size()) << "not an integer: " << w;
    return x;
  }
  std::uint32_t index(long long base) { return static_cast<std::uint32_t>(integer() - base); }

 private:
  std::vector<std::string> words_;
  std::size_t i_ = 0;
};

Point3 read_point(Tokens& t) {
  const double x = t.real();
  const double y = t.real();
  const double z = t.real();
  return {x, y, z};
}

Parsed parse_medit(const std::string& text) {
  Parsed p;
  Tokens t(text, '#');
  t.expect("MeshVersionFormatted");
  t.expect("2");
  t.expect("Dimension");
  t.expect("3");
  while (!t.done()) {
    const std::string key = t.next();
    if (key == "End") break;
    const long long n = t.integer();
    for (long long i = 0; i < n; ++i) {
      if (key == "Vertices") {
        p.positions.push_back(read_point(t));
        p.kinds.push_back(static_cast<int>(t.integer()));
      } else if (key == "Triangles") {
        Tri f{t.index(1), t.index(1), t.index(1)};
        p.faces.push_back({f, static_cast<std::uint32_t>(t.integer())});
      } else if (key == "Tetrahedra") {
        Tet c{t.index(1), t.index(1), t.index(1), t.index(1)};
        p.tets.push_back({c, static_cast<std::uint32_t>(t.integer())});
      } else {
        ADD_FAILURE() << "unknown MEDIT keyword " << key;
        return p;
      }
    }
  }
  EXPECT_TRUE(t.done()) << "data after End";
  return p;
}

// Gmsh 4.1: also checks the physical names, the entities' physical tags and bounding boxes.
Parsed parse_gmsh(const std::string& text,
                  const std::map<std::pair<int, int>, std::string>& names) {
  Parsed p;
  Tokens t(text, 0);
  std::map<std::pair<int, int>, int> physical;                 // (dim, entity) -> physical
  std::map<std::pair<int, int>, std::array<double, 6>> boxes;  // (dim, entity) -> bbox
  std::map<long long, std::size_t> node_of_tag;
  std::map<std::pair<int, int>, std::string> got_names;
  std::vector<std::pair<std::pair<int, int>, std::vector<std::uint32_t>>> elements;
  while (!t.done()) {
    const std::string section = t.next();
    if (section == "$MeshFormat") {
      t.expect("4.1");
      t.expect("0");
      t.expect("8");
      t.expect("$EndMeshFormat");
    } else if (section == "$PhysicalNames") {
      const long long n = t.integer();
      for (long long i = 0; i < n; ++i) {
        const int dim = static_cast<int>(t.integer());
        const int tag = static_cast<int>(t.integer());
        got_names[{dim, tag}] = t.next();
      }
      t.expect("$EndPhysicalNames");
    } else if (section == "$Entities") {
      long long count[4];
      for (long long& c : count) c = t.integer();
      EXPECT_EQ(count[0], 0);
      EXPECT_EQ(count[1], 0);
      for (int dim = 2; dim <= 3; ++dim) {
        for (long long e = 0; e < count[dim]; ++e) {
          const int tag = static_cast<int>(t.integer());
          std::array<double, 6> box;
          for (double& x : box) x = t.real();
          boxes[{dim, tag}] = box;
          EXPECT_EQ(t.integer(), 1) << "one physical tag per entity";
          physical[{dim, tag}] = static_cast<int>(t.integer());
          const long long bounds = t.integer();
          for (long long b = 0; b < bounds; ++b) t.integer();
        }
      }
      t.expect("$EndEntities");
    } else if (section == "$Nodes") {
      const long long blocks = t.integer();
      const long long total = t.integer();
      const long long min_tag = t.integer();
      const long long max_tag = t.integer();
      p.positions.resize(static_cast<std::size_t>(total));
      for (long long b = 0; b < blocks; ++b) {
        t.integer();  // entity dim
        t.integer();  // entity tag
        EXPECT_EQ(t.integer(), 0) << "parametric";
        const long long n = t.integer();
        std::vector<long long> tags;
        for (long long i = 0; i < n; ++i) tags.push_back(t.integer());
        for (const long long tag : tags) {
          EXPECT_TRUE(tag >= min_tag && tag <= max_tag && tag >= 1 && tag <= total);
          node_of_tag[tag] = static_cast<std::size_t>(tag - 1);
          p.positions[static_cast<std::size_t>(tag - 1)] = read_point(t);
        }
      }
      EXPECT_EQ(node_of_tag.size(), static_cast<std::size_t>(total));
      t.expect("$EndNodes");
    } else if (section == "$Elements") {
      const long long blocks = t.integer();
      const long long total = t.integer();
      t.integer();
      t.integer();
      long long next_tag = 1;
      for (long long b = 0; b < blocks; ++b) {
        const int dim = static_cast<int>(t.integer());
        const int tag = static_cast<int>(t.integer());
        const long long type = t.integer();
        EXPECT_EQ(type, dim == 2 ? 2 : 4);
        const long long n = t.integer();
        for (long long i = 0; i < n; ++i) {
          EXPECT_EQ(t.integer(), next_tag++);
          std::vector<std::uint32_t> nodes;
          for (int k = 0; k < (dim == 2 ? 3 : 4); ++k) {
            nodes.push_back(static_cast<std::uint32_t>(node_of_tag.at(t.integer())));
          }
          elements.push_back({{dim, tag}, nodes});
        }
      }
      EXPECT_EQ(next_tag - 1, total);
      t.expect("$EndElements");
    } else if (section == "$NodeData") {
      EXPECT_EQ(t.integer(), 1);
      t.expect("\"weight\"");
      EXPECT_EQ(t.integer(), 1);
      t.real();
      EXPECT_EQ(t.integer(), 3);
      t.integer();
      EXPECT_EQ(t.integer(), 1);
      const long long n = t.integer();
      p.weights.resize(static_cast<std::size_t>(n));
      for (long long i = 0; i < n; ++i) {
        const std::size_t v = node_of_tag.at(t.integer());
        p.weights[v] = t.real();
      }
      t.expect("$EndNodeData");
    } else {
      ADD_FAILURE() << "unknown Gmsh section " << section;
      return p;
    }
  }
  EXPECT_EQ(got_names, names);
  // The entities' boxes: those of their elements' nodes.
  std::map<std::pair<int, int>, std::array<double, 6>> want;
  for (const auto& [entity, nodes] : elements) {
    auto [it, fresh] = want.try_emplace(entity);
    for (const std::uint32_t v : nodes) {
      const Point3& q = p.positions[v];
      const double c[3] = {q.x, q.y, q.z};
      for (std::size_t k = 0; k < 3; ++k) {
        if (fresh || c[k] < it->second[k]) it->second[k] = c[k];
        if (fresh || c[k] > it->second[k + 3]) it->second[k + 3] = c[k];
      }
      fresh = false;
    }
  }
  EXPECT_EQ(boxes, want);
  for (const auto& [entity, nodes] : elements) {
    EXPECT_EQ(physical.at(entity), entity.second) << "entity tag = physical tag";
    const auto tag = static_cast<std::uint32_t>(physical.at(entity));
    if (entity.first == 2) {
      p.faces.push_back({{nodes[0], nodes[1], nodes[2]}, tag});
    } else {
      p.tets.push_back({{nodes[0], nodes[1], nodes[2], nodes[3]}, tag});
    }
  }
  return p;
}

Parsed parse_tetgen(const std::string& node, const std::string& ele, const std::string& face) {
  Parsed p;
  Tokens n(node, '#');
  const long long count = n.integer();
  n.expect("3");
  const long long attributes = n.integer();
  n.expect("1");
  for (long long i = 0; i < count; ++i) {
    EXPECT_EQ(n.integer(), i + 1);
    p.positions.push_back(read_point(n));
    if (attributes == 1) p.weights.push_back(n.real());
    p.kinds.push_back(static_cast<int>(n.integer()));
  }
  EXPECT_TRUE(n.done());
  Tokens e(ele, '#');
  const long long tets = e.integer();
  e.expect("4");
  e.expect("1");
  for (long long i = 0; i < tets; ++i) {
    EXPECT_EQ(e.integer(), i + 1);
    Tet c{e.index(1), e.index(1), e.index(1), e.index(1)};
    p.tets.push_back({c, static_cast<std::uint32_t>(e.integer())});
  }
  EXPECT_TRUE(e.done());
  Tokens f(face, '#');
  const long long faces = f.integer();
  f.expect("1");
  for (long long i = 0; i < faces; ++i) {
    EXPECT_EQ(f.integer(), i + 1);
    Tri c{f.index(1), f.index(1), f.index(1)};
    p.faces.push_back({c, static_cast<std::uint32_t>(f.integer())});
  }
  EXPECT_TRUE(f.done());
  return p;
}

// The text of the DataArray named `name` ("" and a failure when there is none), its type.
std::pair<std::string, std::string> vtu_array(const std::string& text, const std::string& name) {
  const std::string key = "Name=\"" + name + "\"";
  const std::size_t at = text.find(key);
  if (at == std::string::npos) return {"", ""};
  const std::size_t open = text.rfind("<DataArray", at);
  const std::size_t type_at = text.find("type=\"", open) + 6;
  const std::string type = text.substr(type_at, text.find('"', type_at) - type_at);
  EXPECT_NE(text.find("format=\"ascii\"", open), std::string::npos);
  const std::size_t body = text.find('>', at) + 1;
  const std::size_t end = text.find("</DataArray>", body);
  return {text.substr(body, end - body), type};
}

Parsed parse_vtu(const std::string& text) {
  Parsed p;
  EXPECT_NE(text.find("<VTKFile type=\"UnstructuredGrid\""), std::string::npos);
  const auto number_after = [&](const std::string& attr) {
    const std::size_t at = text.find(attr + "=\"") + attr.size() + 2;
    return std::stoll(text.substr(at, text.find('"', at) - at));
  };
  const long long points = number_after("NumberOfPoints");
  const long long cells = number_after("NumberOfCells");
  const auto [pts, pts_type] = vtu_array(text, "Points");
  EXPECT_EQ(pts_type, "Float64");
  Tokens pt(pts, 0);
  for (long long i = 0; i < points; ++i) p.positions.push_back(read_point(pt));
  EXPECT_TRUE(pt.done());
  const auto [kinds, kinds_type] = vtu_array(text, "kind");
  EXPECT_EQ(kinds_type, "UInt8");
  Tokens kt(kinds, 0);
  while (!kt.done()) p.kinds.push_back(static_cast<int>(kt.integer()));
  const auto [weights, weights_type] = vtu_array(text, "weight");
  if (!weights_type.empty()) {
    EXPECT_EQ(weights_type, "Float64");
    Tokens wt(weights, 0);
    while (!wt.done()) p.weights.push_back(wt.real());
  }
  Tokens conn(vtu_array(text, "connectivity").first, 0);
  Tokens offs(vtu_array(text, "offsets").first, 0);
  Tokens types(vtu_array(text, "types").first, 0);
  const auto [regions, regions_type] = vtu_array(text, "region");
  const auto [markers, markers_type] = vtu_array(text, "marker");
  EXPECT_EQ(regions_type, "Int32");
  EXPECT_EQ(markers_type, "Int32");
  Tokens rt(regions, 0);
  Tokens mt(markers, 0);
  long long previous = 0;
  for (long long i = 0; i < cells; ++i) {
    const long long type = types.integer();
    const long long offset = offs.integer();
    const long long region = rt.integer();
    const long long marker = mt.integer();
    if (type == 10) {
      EXPECT_EQ(offset - previous, 4);
      EXPECT_EQ(marker, 0);
      Tet c{conn.index(0), conn.index(0), conn.index(0), conn.index(0)};
      p.tets.push_back({c, static_cast<std::uint32_t>(region)});
    } else {
      EXPECT_EQ(type, 5);
      EXPECT_EQ(offset - previous, 3);
      EXPECT_EQ(region, 0);
      Tri c{conn.index(0), conn.index(0), conn.index(0)};
      p.faces.push_back({c, static_cast<std::uint32_t>(marker)});
    }
    previous = offset;
  }
  EXPECT_TRUE(conn.done() && offs.done() && types.done() && rt.done() && mt.done());
  return p;
}

// MCSF: the faces come back as the face types, per tetrahedron and position; `types` gets
// them ("t0 t1 t2 t3" per tetrahedron).
Parsed parse_mcsf(const std::string& text, std::vector<std::array<std::uint32_t, 4>>& types) {
  Parsed p;
  // '%' starts a comment; "key=value;" statements; the blocks "vert=[" ... "];".
  std::string flat;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (const auto at = line.find('%'); at != std::string::npos) line.resize(at);
    for (char& c : line) {
      if (c == '=' || c == ';' || c == '[' || c == ']') c = ' ';
    }
    flat += line + '\n';
  }
  Tokens t(flat, 0);
  t.expect("mcsf_begin");
  t.expect("1");
  t.expect("dim");
  t.expect("3");
  t.expect("dimii");
  t.expect("3");
  t.expect("vertices");
  const long long n = t.integer();
  t.expect("simplices");
  const long long s = t.integer();
  t.expect("vert");
  for (long long i = 0; i < n; ++i) {
    EXPECT_EQ(t.integer(), i);
    EXPECT_EQ(t.integer(), 0);  // chart
    p.positions.push_back(read_point(t));
  }
  t.expect("simp");
  for (long long i = 0; i < s; ++i) {
    EXPECT_EQ(t.integer(), i);
    EXPECT_EQ(t.integer(), 0);  // group
    const auto region = static_cast<std::uint32_t>(t.integer());
    std::array<std::uint32_t, 4> ty;
    for (auto& x : ty) x = static_cast<std::uint32_t>(t.integer());
    Tet c{t.index(0), t.index(0), t.index(0), t.index(0)};
    p.tets.push_back({c, region});
    types.push_back(ty);
  }
  t.expect("mcsf_end");
  t.expect("1");
  EXPECT_TRUE(t.done());
  return p;
}

// ---- comparisons ----------------------------------------------------------------------------

void expect_same_points(const std::vector<Point3>& got, const std::vector<Point3>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t v = 0; v < want.size(); ++v) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(got[v].x), std::bit_cast<std::uint64_t>(want[v].x)) << v;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(got[v].y), std::bit_cast<std::uint64_t>(want[v].y)) << v;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(got[v].z), std::bit_cast<std::uint64_t>(want[v].z)) << v;
  }
}

void expect_same_weights(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t v = 0; v < want.size(); ++v) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(got[v]), std::bit_cast<std::uint64_t>(want[v])) << v;
  }
}

std::vector<int> kinds_of(const TetMesh& m) {
  std::vector<int> out;
  for (const VertexKind k : m.kind) out.push_back(static_cast<int>(k));
  return out;
}

template <typename Cell>
std::vector<std::pair<Cell, std::uint32_t>> tagged(const std::vector<Cell>& cells,
                                                   const std::vector<std::uint32_t>& tags) {
  std::vector<std::pair<Cell, std::uint32_t>> out;
  for (std::size_t i = 0; i < cells.size(); ++i) out.push_back({cells[i], tags[i]});
  return out;
}

template <typename T>
std::vector<T> sorted(std::vector<T> v) {
  std::sort(v.begin(), v.end());
  return v;
}

// Every vertex bit for bit and every cell with its tag, in the mesh's order unless `any_order`
// (Gmsh groups the cells by tag). Vertex order within a cell is kept in every format.
void expect_same_mesh(const Parsed& p, const TetMesh& m, bool kinds, bool weights, bool any_order) {
  expect_same_points(p.positions, m.positions);
  if (kinds) {
    EXPECT_EQ(p.kinds, kinds_of(m));
  }
  if (weights) expect_same_weights(p.weights, m.weights);
  const auto tets = tagged(m.tets, m.tet_region);
  const auto faces = tagged(m.faces, m.face_marker);
  if (any_order) {
    EXPECT_EQ(sorted(p.tets), sorted(tets));
    EXPECT_EQ(sorted(p.faces), sorted(faces));
  } else {
    EXPECT_EQ(p.tets, tets);
    EXPECT_EQ(p.faces, faces);
  }
}

// The face types MCSF must hold: per tetrahedron and vertex i, the marker of the face of
// `faces` with the vertices other than i, or 0.
std::vector<std::array<std::uint32_t, 4>> expected_types(const TetMesh& m) {
  std::map<std::set<std::uint32_t>, std::uint32_t> marker;
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    marker[{m.faces[f][0], m.faces[f][1], m.faces[f][2]}] = m.face_marker[f];
  }
  std::vector<std::array<std::uint32_t, 4>> out;
  for (const Tet& t : m.tets) {
    std::array<std::uint32_t, 4> ty{};
    for (std::size_t i = 0; i < 4; ++i) {
      std::set<std::uint32_t> face(t.begin(), t.end());
      face.erase(t[i]);
      const auto it = marker.find(face);
      ty[i] = it == marker.end() ? 0 : it->second;
    }
    out.push_back(ty);
  }
  return out;
}

std::map<std::pair<int, int>, std::string> cube_names() {
  return {{{2, 1}, "\"skin_0\""},   {{2, 101}, "\"box_-x\""}, {{2, 102}, "\"box_+x\""},
          {{2, 103}, "\"box_-y\""}, {{2, 104}, "\"box_+y\""}, {{2, 105}, "\"box_-z\""},
          {{2, 106}, "\"box_+z\""}, {{3, 1}, "\"body\""},     {{3, 3}, "\"cavity_0\""}};
}

std::string slurp(const std::string& path) { return test::file_bytes(path); }

// ---- tests ----------------------------------------------------------------------------------

TEST(TetIo, CubeFixtureIsWhatItClaims) {
  const TetMesh m = cube_mesh();
  EXPECT_EQ(m.tet_count(), 6u);
  std::map<std::uint32_t, int> per_marker;
  for (const std::uint32_t k : m.face_marker) ++per_marker[k];
  EXPECT_EQ(per_marker, (std::map<std::uint32_t, int>{
                            {1, 2}, {101, 2}, {102, 2}, {103, 2}, {104, 2}, {105, 2}, {106, 2}}));
}

TEST(TetIo, MeditHoldsEverything) {
  TempDir dir;
  for (const TetMesh& m : {cube_mesh(), single_tet()}) {
    tet::write_tet_mesh(m, dir.file("a.mesh"), TetFormat::kMedit);
    expect_same_mesh(parse_medit(slurp(dir.file("a.mesh"))), m, true, false, false);
  }
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"a.mesh"}));
}

TEST(TetIo, GmshHoldsEverything) {
  TempDir dir;
  const TetMesh cube = cube_mesh();
  tet::write_tet_mesh(cube, dir.file("a.msh"), TetFormat::kGmsh);
  const Parsed p = parse_gmsh(slurp(dir.file("a.msh")), cube_names());
  expect_same_mesh(p, cube, false, false, true);
  EXPECT_TRUE(p.weights.empty());
  // Cells of one tag keep the mesh's order.
  std::vector<std::pair<Tri, std::uint32_t>> body_faces;
  for (const auto& f : p.faces) {
    if (f.second == 1) body_faces.push_back(f);
  }
  std::vector<std::pair<Tri, std::uint32_t>> want;
  for (std::size_t f = 0; f < cube.faces.size(); ++f) {
    if (cube.face_marker[f] == 1) want.push_back({cube.faces[f], 1});
  }
  EXPECT_EQ(body_faces, want);

  const TetMesh one = single_tet();
  tet::write_tet_mesh(one, dir.file("b.MSH"), TetFormat::kGmsh);
  expect_same_mesh(
      parse_gmsh(slurp(dir.file("b.MSH")), {{{2, 3}, "\"skin_2\""}, {{3, 1}, "\"body\""}}), one,
      false, true, true);
}

TEST(TetIo, TetgenWritesThreeFiles) {
  TempDir dir;
  for (const TetMesh& m : {cube_mesh(), single_tet()}) {
    tet::write_tet_mesh(m, dir.file("a.ele"), TetFormat::kTetgen);
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"a.ele", "a.face", "a.node"}));
    const Parsed p = parse_tetgen(slurp(dir.file("a.node")), slurp(dir.file("a.ele")),
                                  slurp(dir.file("a.face")));
    expect_same_mesh(p, m, true, true, false);
  }
  // The header: 3 dimensions, no attribute without weights, one boundary marker.
  EXPECT_EQ(slurp(dir.file("a.node")).substr(0, 8), "4 3 1 1\n");
  tet::write_tet_mesh(cube_mesh(), dir.file("b.Node"), TetFormat::kTetgen);
  EXPECT_EQ(slurp(dir.file("b.node")).substr(0, 8), "8 3 0 1\n");
  EXPECT_EQ(dir.entries(),
            (std::vector<std::string>{"a.ele", "a.face", "a.node", "b.ele", "b.face", "b.node"}));
}

TEST(TetIo, VtuHoldsEverything) {
  TempDir dir;
  for (const TetMesh& m : {cube_mesh(), single_tet()}) {
    tet::write_tet_mesh(m, dir.file("a.vtu"), TetFormat::kVtu);
    const Parsed p = parse_vtu(slurp(dir.file("a.vtu")));
    expect_same_mesh(p, m, true, true, false);
  }
}

TEST(TetIo, McsfHoldsTheFaceTypes) {
  TempDir dir;
  for (const TetMesh& m : {cube_mesh(), single_tet()}) {
    tet::write_tet_mesh(m, dir.file("a.m"), TetFormat::kMcsf);
    std::vector<std::array<std::uint32_t, 4>> types;
    const Parsed p = parse_mcsf(slurp(dir.file("a.m")), types);
    expect_same_points(p.positions, m.positions);
    EXPECT_EQ(p.tets, tagged(m.tets, m.tet_region));
    EXPECT_EQ(types, expected_types(m));
  }
  // The cube's two interface triangles have their marker in both tetrahedra: 12 + 2 * 2.
  tet::write_tet_mesh(cube_mesh(), dir.file("a.m"), TetFormat::kMcsf);
  std::vector<std::array<std::uint32_t, 4>> types;
  parse_mcsf(slurp(dir.file("a.m")), types);
  int marked = 0;
  for (const auto& ty : types) {
    marked += static_cast<int>(
        std::count_if(ty.begin(), ty.end(), [](std::uint32_t x) { return x != 0; }));
  }
  EXPECT_EQ(marked, 16);
}

TEST(TetIo, StreamHoldsTheFileBytes) {
  TempDir dir;
  const TetMesh m = cube_mesh();
  for (const TetFormat f :
       {TetFormat::kMedit, TetFormat::kGmsh, TetFormat::kVtu, TetFormat::kMcsf}) {
    tet::write_tet_mesh(m, dir.file("x"), f);
    std::ostringstream out;
    tet::write_tet_mesh(m, out, f);
    EXPECT_EQ(out.str(), slurp(dir.file("x"))) << tet::to_string(f);
  }
  std::ostringstream out;
  EXPECT_THROW(tet::write_tet_mesh(m, out, TetFormat::kTetgen), std::invalid_argument);
  EXPECT_TRUE(out.str().empty());
  std::ostream broken(nullptr);  // no buffer: every write fails
  EXPECT_THROW(tet::write_tet_mesh(m, broken, TetFormat::kMedit), tet::TetWriteError);
}

TEST(TetIo, ExtensionTable) {
  using tet::tet_format_from_path;
  EXPECT_EQ(tet_format_from_path("a/b.mesh"), TetFormat::kMedit);
  EXPECT_EQ(tet_format_from_path("B.MESH"), TetFormat::kMedit);
  EXPECT_EQ(tet_format_from_path("b.msh"), TetFormat::kGmsh);
  EXPECT_EQ(tet_format_from_path("b.Msh"), TetFormat::kGmsh);
  for (const char* p : {"b.node", "b.ele", "b.face", "b.NODE", "b.Ele", "x.y.FACE"}) {
    EXPECT_EQ(tet_format_from_path(p), TetFormat::kTetgen) << p;
  }
  EXPECT_EQ(tet_format_from_path("b.vtu"), TetFormat::kVtu);
  EXPECT_EQ(tet_format_from_path("b.VTU"), TetFormat::kVtu);
  EXPECT_EQ(tet_format_from_path("b.m"), TetFormat::kMcsf);
  EXPECT_EQ(tet_format_from_path("b.M"), TetFormat::kMcsf);
  for (const char* p : {"b", "b.vtk", "b.off", "b.mesh.bak", "b.m.gz", "mesh", ".", "-", "b.mm"}) {
    EXPECT_EQ(tet_format_from_path(p), std::nullopt) << p;
  }
  EXPECT_EQ(tet::tet_format_names(), ".mesh, .msh, .node/.ele/.face, .vtu, .m");
  using tet::tet_output_paths;
  EXPECT_EQ(tet_output_paths("d/a.Mesh", TetFormat::kMedit),
            (std::vector<std::string>{"d/a.Mesh"}));
  EXPECT_EQ(tet_output_paths("d/A.Ele", TetFormat::kTetgen),
            (std::vector<std::string>{"d/A.node", "d/A.ele", "d/A.face"}));
  EXPECT_EQ(tet_output_paths("d/a.face", TetFormat::kTetgen),
            (std::vector<std::string>{"d/a.node", "d/a.ele", "d/a.face"}));
  EXPECT_EQ(tet_output_paths("d/a.x", TetFormat::kTetgen),
            (std::vector<std::string>{"d/a.x.node", "d/a.x.ele", "d/a.x.face"}));
  EXPECT_STREQ(tet::to_string(TetFormat::kMcsf), "mcsf");
}

const TetFormat kAll[] = {TetFormat::kMedit, TetFormat::kGmsh, TetFormat::kTetgen, TetFormat::kVtu,
                          TetFormat::kMcsf};
const char* extension(TetFormat f) {
  switch (f) {
    case TetFormat::kMedit:
      return ".mesh";
    case TetFormat::kGmsh:
      return ".msh";
    case TetFormat::kTetgen:
      return ".node";
    case TetFormat::kVtu:
      return ".vtu";
    case TetFormat::kMcsf:
      return ".m";
  }
  return "";
}

TEST(TetIo, WriteIntoMissingDirectoryLeavesNothing) {
  TempDir dir;
  for (const TetFormat f : kAll) {
    EXPECT_THROW(
        tet::write_tet_mesh(cube_mesh(), dir.file(std::string("missing/a") + extension(f)), f),
        tet::TetWriteError);
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(TetIo, FailedWriteLeavesExistingFilesAlone) {
  TempDir dir;
  const TetMesh one = single_tet();
  for (const TetFormat f : kAll)
    tet::write_tet_mesh(one, dir.file(std::string("a") + extension(f)), f);
  std::vector<std::string> before_names = dir.entries();
  std::map<std::string, std::string> before;
  for (const std::string& e : before_names) before[e] = slurp(dir.file(e));
  // TetGen's last file cannot be renamed (its target is a directory): the first two are put
  // back as they were.
  fs::remove(dir.file("a.face"));
  fs::create_directory(dir.file("a.face"));
  EXPECT_THROW(tet::write_tet_mesh(cube_mesh(), dir.file("a.node"), TetFormat::kTetgen),
               tet::TetWriteError);
  EXPECT_EQ(slurp(dir.file("a.node")), before["a.node"]);
  EXPECT_EQ(slurp(dir.file("a.ele")), before["a.ele"]);
  EXPECT_TRUE(fs::is_directory(dir.file("a.face")));
  // And none of a fresh stem is created.
  fs::create_directory(dir.file("b.face"));
  EXPECT_THROW(tet::write_tet_mesh(cube_mesh(), dir.file("b.ele"), TetFormat::kTetgen),
               tet::TetWriteError);
  EXPECT_FALSE(fs::exists(dir.file("b.node")));
  EXPECT_FALSE(fs::exists(dir.file("b.ele")));
  // A mesh the formats refuse changes nothing either.
  TetMesh bad = cube_mesh();
  bad.face_marker[0] = 0;
  TetMesh big = cube_mesh();
  big.tet_region[2] = std::uint32_t{INT_MAX} + 1;
  TetMesh broken = cube_mesh();
  broken.tets[1][3] = 99;
  for (const TetMesh* m : {&bad, &big, &broken}) {
    for (const TetFormat f : kAll) {
      EXPECT_THROW(tet::write_tet_mesh(*m, dir.file(std::string("a") + extension(f)), f),
                   std::invalid_argument);
      std::ostringstream out;
      if (f != TetFormat::kTetgen) {
        EXPECT_THROW(tet::write_tet_mesh(*m, out, f), std::invalid_argument);
      }
      EXPECT_TRUE(out.str().empty());
    }
  }
  for (const auto& [name, bytes] : before) {
    if (name != "a.face") {
      EXPECT_EQ(slurp(dir.file(name)), bytes) << name;
    }
  }
  std::vector<std::string> names = before_names;
  names.push_back("b.face");
  std::sort(names.begin(), names.end());
  EXPECT_EQ(dir.entries(), names);  // no temporary left
}

TEST(TetIo, ReadOnlyDirectoryLeavesExistingFileAlone) {
  TempDir dir;
  fs::create_directory(dir.file("ro"));
  tet::write_tet_mesh(single_tet(), dir.file("ro/a.mesh"), TetFormat::kMedit);
  const std::string before = slurp(dir.file("ro/a.mesh"));
  fs::permissions(dir.file("ro"), fs::perms::owner_read | fs::perms::owner_exec);
  if (::access(dir.file("ro").c_str(), W_OK) == 0) {
    fs::permissions(dir.file("ro"), fs::perms::owner_all);
    GTEST_SKIP() << "the directory stays writable (running as root)";
  }
  for (const TetFormat f : kAll) {
    EXPECT_THROW(tet::write_tet_mesh(cube_mesh(), dir.file(std::string("ro/a") + extension(f)), f),
                 tet::TetWriteError);
  }
  fs::permissions(dir.file("ro"), fs::perms::owner_all);
  EXPECT_EQ(slurp(dir.file("ro/a.mesh")), before);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir.file("ro")))
    left.push_back(e.path().filename().string());
  EXPECT_EQ(left, (std::vector<std::string>{"a.mesh"}));
}

TEST(TetIo, GmshRefusesVerticesWithoutElements) {
  TetMesh m;
  m.positions = {{0, 0, 0}};
  m.kind = {VertexKind::kInterior};
  std::ostringstream out;
  EXPECT_THROW(tet::write_tet_mesh(m, out, TetFormat::kGmsh), std::invalid_argument);
  // The other formats hold a bare vertex set.
  tet::write_tet_mesh(m, out, TetFormat::kMedit);
  expect_same_mesh(parse_medit(out.str()), m, true, false, false);
}

// ---- meshio ---------------------------------------------------------------------------------

bool have_meshio() {
  return std::system("/usr/bin/python3 -c 'import meshio, numpy' >/dev/null 2>&1") == 0;
}

// The exit status of tet_meshio_read.py on `file` with `args` (its output shown on failure).
int meshio_read(const std::string& file, const std::string& args) {
  const std::string cmd = std::string("/usr/bin/python3 '") + SKINMESH_SOURCE_DIR +
                          "/tests/tools/tet_meshio_read.py' '" + file + "' " + args;
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string join(const std::set<unsigned>& values) {
  std::string s;
  for (const unsigned v : values) {
    if (!s.empty()) s += ',';
    s += std::to_string(v);
  }
  return s;
}

// The arguments of tet_meshio_read.py that state what the file of `m` holds.
std::string meshio_expect(const TetMesh& m, TetFormat f) {
  const std::set<unsigned> regions(m.tet_region.begin(), m.tet_region.end());
  const std::set<unsigned> markers(m.face_marker.begin(), m.face_marker.end());
  std::set<unsigned> kinds;
  for (const VertexKind k : m.kind) kinds.insert(static_cast<unsigned>(k));
  std::string args = "--vertices " + std::to_string(m.vertex_count()) + " --tets " +
                     std::to_string(m.tet_count()) + " --faces " + std::to_string(m.faces.size()) +
                     " --regions " + join(regions) + " --markers " + join(markers);
  if (f != TetFormat::kGmsh && f != TetFormat::kMcsf) args += " --kinds " + join(kinds);
  return args;
}

TEST(TetIo, MeshioReadsEveryFormat) {
  if (!have_meshio()) GTEST_SKIP() << "/usr/bin/python3 has no meshio (Debian's python3-meshio)";
  TempDir dir;
  const TetMesh m = cube_mesh();
  const TetMesh one = single_tet();
  for (const TetFormat f : kAll) {
    for (const auto& [name, mesh] : {std::pair{"cube", &m}, std::pair{"one", &one}}) {
      const std::string file = dir.file(name + std::string(extension(f)));
      tet::write_tet_mesh(*mesh, file, f);
      EXPECT_EQ(meshio_read(file, meshio_expect(*mesh, f)), 0) << tet::to_string(f) << ' ' << name;
    }
  }
  const std::string counts = meshio_expect(m, TetFormat::kTetgen);
  // TetGen by its .ele name too.
  EXPECT_EQ(meshio_read(dir.file("cube.ele"), counts), 0);
  // The reader can fail: a wrong count, a wrong set, a negatively oriented tetrahedron.
  EXPECT_EQ(meshio_read(dir.file("cube.msh"), "--tets 7"), 1);
  EXPECT_EQ(meshio_read(dir.file("cube.vtu"), "--markers 1,2"), 1);
  TetMesh flipped = m;
  std::swap(flipped.tets[4][0], flipped.tets[4][1]);
  for (const TetFormat f : kAll) {
    const std::string file = dir.file(std::string("flipped") + extension(f));
    tet::write_tet_mesh(flipped, file, f);
    EXPECT_EQ(meshio_read(file, ""), 1) << tet::to_string(f);
  }
}

// Gmsh itself, where it is installed (Debian's gmsh; not a requirement): it reads the file,
// checks it ("-check": coherence, duplicate and isolated nodes; a warning for each tetrahedron
// of negative or zero volume) and must say nothing but Info,
// with the element count of the file. (Not on single_tet's 1e300: Gmsh's duplicate-node
// tolerance, relative to the bounding box, becomes infinite there.)
TEST(TetIo, GmshReadsTheMsh) {
  if (std::system("command -v gmsh >/dev/null 2>&1") != 0) GTEST_SKIP() << "no gmsh on the PATH";
  TempDir dir;
  TetMesh plain = single_tet();
  plain.positions = {
      {0.1, 0.2, 0.3}, {1.1 / 3, 0.2, 0.3}, {0.1, -0.2 / 3, 0.3}, {0.1, 0.2, 2.0 / 3}};
  for (const TetMesh& m : {cube_mesh(), plain}) {
    tet::write_tet_mesh(m, dir.file("a.msh"), TetFormat::kGmsh);
    const std::string cmd = "cd '" + dir.path().string() + "' && HOME='" + dir.path().string() +
                            "' gmsh a.msh -check -nt 1 >log 2>&1";
    const int status = std::system(cmd.c_str());
    const std::string log = slurp(dir.file("log"));
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << log;
    EXPECT_EQ(log.find("Error"), std::string::npos) << log;
    EXPECT_EQ(log.find("Warning"), std::string::npos) << log;
    const std::string count =
        "Info    : " + std::to_string(m.tets.size() + m.faces.size()) + " elements\n";
    EXPECT_NE(log.find(count), std::string::npos) << log;
  }
}

}  // namespace
}  // namespace skinmesh
