// SPDX-License-Identifier: MIT
// What the mesh readers share (mesh_io_read_text.cpp, mesh_io_read_ply.cpp): printable excerpts
// for messages, white-space tokens, '#'-stripped numbered lines, bounds-checked number parsing,
// and the fan split of polygons. Internal to the mesh library.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "skinmesh/base/text_fields.hpp"
#include "skinmesh/mesh/surface_mesh.hpp"

namespace skinmesh::mesh::detail {

using base::ParseStatus;
using base::shown;

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

inline void split(std::string_view line, std::vector<std::string_view>& out) {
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

inline std::string at_line(std::size_t line) { return "line " + std::to_string(line); }
inline std::string at_byte(std::size_t byte) { return "byte " + std::to_string(byte); }

// A finite double, or a description of what is wrong (empty on success).
inline std::string parse_double(std::string_view t, double& x) {
  switch (base::parse_finite(base::strip_plus(t), x)) {
    case ParseStatus::kOk:
      return {};
    case ParseStatus::kOutOfRange:
      return "number out of range: '" + shown(t) + "'";
    case ParseStatus::kMalformed:
      return "not a number: '" + shown(t) + "'";
    case ParseStatus::kNotFinite:
      return "not a finite number: '" + shown(t) + "'";
  }
  return {};
}

// The message for an integer field that did not parse (empty when it did); `kind` names what
// was expected ("an integer", "a non-negative integer").
inline std::string integer_problem(ParseStatus status, std::string_view t, const char* kind) {
  switch (status) {
    case ParseStatus::kOk:
      return {};
    case ParseStatus::kOutOfRange:
      return "integer out of range: '" + shown(t) + "'";
    default:
      return std::string("not ") + kind + ": '" + shown(t) + "'";
  }
}

inline std::string parse_signed(std::string_view t, long long& x) {
  return integer_problem(base::parse_integer(base::strip_plus(t), x), t, "an integer");
}

inline std::string parse_count(std::string_view t, unsigned long long& x) {
  long long v = 0;
  if (!t.empty() && t[0] == '-') {
    if (parse_signed(t, v).empty()) return "negative count " + shown(t);
    return "not a non-negative integer: '" + shown(t) + "'";
  }
  return integer_problem(base::parse_integer(base::strip_plus(t), x), t, "a non-negative integer");
}

inline constexpr unsigned long long kMaxVertices = std::numeric_limits<std::uint32_t>::max();

// Appends the fan (v0, vi, vi+1) of a polygon; the caller has checked every id. Returns the
// description of a repeated vertex (numbered from `base`, the file's convention), or empty.
inline std::string add_polygon(SurfaceMesh& m, const std::vector<std::uint32_t>& ids,
                               unsigned base) {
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

// The readers; each returns what it read without the final validate() (read_mesh_from_memory
// does that), and throws MeshReadError naming `name`.
SurfaceMesh read_off(std::string_view data, const std::string& name);
SurfaceMesh read_obj(std::string_view data, const std::string& name);
SurfaceMesh read_ply(std::string_view data, const std::string& name);

}  // namespace skinmesh::mesh::detail
