// SPDX-License-Identifier: MIT
// Readers of the line-based text formats (mesh_io.hpp): OFF and its C/N variants, Wavefront OBJ.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "mesh_io_read.hpp"
#include "skinmesh/mesh/mesh_io.hpp"

namespace skinmesh::mesh::detail {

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

}  // namespace skinmesh::mesh::detail
