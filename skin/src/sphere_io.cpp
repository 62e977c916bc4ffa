// SPDX-License-Identifier: MIT
#include "skinmesh/skin/sphere_io.hpp"

#include <cfloat>
#include <cmath>
#include <fstream>
#include <string_view>

#include "skinmesh/base/text_fields.hpp"

namespace skinmesh::skin {
namespace {

using base::ParseStatus;
using base::shown;

std::string where(const std::string& file, std::size_t line) {
  return line == 0 ? file : file + ":" + std::to_string(line);
}

}  // namespace

InputError::InputError(std::string file, std::size_t line, const std::string& what)
    : std::runtime_error(where(file, line) + ": " + what), file_(std::move(file)), line_(line) {}

std::vector<WeightedPoint> read_xyzr(std::istream& in, const std::string& name) {
  static constexpr const char* kField[4] = {"x", "y", "z", "r"};
  std::vector<WeightedPoint> out;
  std::string text;
  std::size_t line = 0;
  while (std::getline(in, text)) {
    ++line;
    std::string_view rest(text);
    if (const auto hash = rest.find('#'); hash != std::string_view::npos)
      rest = rest.substr(0, hash);
    double v[4];
    int fields = 0;
    while (true) {
      const auto start = rest.find_first_not_of(" \t\r\v\f");
      if (start == std::string_view::npos) break;
      rest = rest.substr(start);
      const auto end = std::min(rest.find_first_of(" \t\r\v\f"), rest.size());
      const std::string_view field = rest.substr(0, end);
      rest = rest.substr(end);
      if (fields == 4) {
        throw InputError(name, line,
                         "expected 4 fields (x y z r), found more: '" + shown(field) + "'");
      }
      double x = 0;
      const ParseStatus status = base::parse_finite(field, x);
      if (status != ParseStatus::kOk) {
        throw InputError(name, line, std::string("field ") + kField[fields] + " " +
                                         base::status_phrase(status) + ": '" + shown(field) + "'");
      }
      v[fields++] = x;
    }
    if (fields == 0) continue;
    if (fields != 4) {
      throw InputError(name, line, "expected 4 fields (x y z r), found " + std::to_string(fields));
    }
    if (v[3] < 0) throw InputError(name, line, "negative radius " + std::to_string(v[3]));
    const WeightedPoint s = WeightedPoint::from_radius({v[0], v[1], v[2]}, v[3]);
    if (!std::isfinite(s.w)) throw InputError(name, line, "radius too large: its square overflows");
    // A square below the normal range would lose digits or vanish: refuse it rather than
    // triangulate a different sphere.
    if (v[3] > 0 && s.w < DBL_MIN)
      throw InputError(name, line, "radius too small: its square underflows");
    out.push_back(s);
  }
  if (in.bad()) throw InputError(name, line, "read error");
  if (out.empty()) throw InputError(name, 0, "no spheres");
  return out;
}

std::vector<WeightedPoint> read_xyzr_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  return read_xyzr(in, path);
}

}  // namespace skinmesh::skin
