// SPDX-License-Identifier: MIT
#include "skinmesh/base/text_fields.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace skinmesh::base {
namespace {

constexpr std::size_t kShownLength = 40;

template <class T>
ParseStatus from_chars_whole(std::string_view field, T& x) {
  const char* const end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, x);
  // Out of range first: from_chars reports it for "1e309x" too, and the readers always have.
  if (ec == std::errc::result_out_of_range) return ParseStatus::kOutOfRange;
  if (ec != std::errc() || ptr != end) return ParseStatus::kMalformed;
  return ParseStatus::kOk;
}

}  // namespace

std::string shown(std::string_view field, Cut cut) {
  std::string out;
  for (const char ch : field.substr(0, kShownLength)) out += (ch >= 32 && ch < 127) ? ch : '?';
  if (cut == Cut::kMarked && field.size() > kShownLength) out += "...";
  return out;
}

const char* status_phrase(ParseStatus status) {
  switch (status) {
    case ParseStatus::kOk:
      break;
    case ParseStatus::kOutOfRange:
      return "is out of range";
    case ParseStatus::kMalformed:
      return "is not a number";
    case ParseStatus::kNotFinite:
      return "is not finite";
  }
  return "";
}

std::string_view strip_plus(std::string_view field) {
  if (field.size() > 1 && field[0] == '+' && field[1] != '+' && field[1] != '-') {
    field.remove_prefix(1);
  }
  return field;
}

ParseStatus parse_finite(std::string_view field, double& x) {
  const ParseStatus s = from_chars_whole(field, x);
  if (s == ParseStatus::kOk && !std::isfinite(x)) return ParseStatus::kNotFinite;
  return s;
}

ParseStatus parse_integer(std::string_view field, int& x) { return from_chars_whole(field, x); }
ParseStatus parse_integer(std::string_view field, long long& x) {
  return from_chars_whole(field, x);
}
ParseStatus parse_integer(std::string_view field, unsigned long long& x) {
  return from_chars_whole(field, x);
}

ParseStatus parse_c_finite(const std::string& text, double& x) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') return ParseStatus::kMalformed;
  // strtod's overflow is +-HUGE_VAL, refused here as not finite; its underflow (a tiny value
  // or zero, with ERANGE) is accepted, as the tools always have.
  if (!std::isfinite(v)) return ParseStatus::kNotFinite;
  x = v;
  return ParseStatus::kOk;
}

ParseStatus parse_c_unsigned(const std::string& text, unsigned long long& x) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || text[0] == '-') return ParseStatus::kMalformed;
  if (errno != 0) return ParseStatus::kOutOfRange;
  x = v;
  return ParseStatus::kOk;
}

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return e;
}

std::string shortest(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

}  // namespace skinmesh::base
