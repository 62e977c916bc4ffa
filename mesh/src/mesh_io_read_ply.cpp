// SPDX-License-Identifier: MIT
// The PLY reader (mesh_io.hpp): ascii, binary little and big endian, any numeric property type.
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mesh_io_read.hpp"
#include "skinmesh/mesh/mesh_io.hpp"

namespace skinmesh::mesh::detail {
namespace {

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

}  // namespace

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

}  // namespace skinmesh::mesh::detail
