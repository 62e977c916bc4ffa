// SPDX-License-Identifier: MIT
// One field of a text input: how a message shows it, and the number parsers that the readers
// (skin's .xyzr, PDB, mmCIF and PQR; mesh's OFF, PLY and OBJ) and the tools' options share.
// The parsers say what is wrong and leave the wording to the caller, since each reader's
// messages name its own fields.
//
// Two syntaxes, because the callers accept different things and must keep doing so:
// - the readers': std::from_chars on the whole field (decimal, optional exponent, "inf" and
//   "nan" read but refused as not finite; no blanks, no '+', no hexadecimal, no locale). A
//   format that allows a leading '+' strips it first with strip_plus.
// - the tools' options: the C library's (std::strtod, std::strtoull base 10), which also takes
//   leading blanks, '+', hexadecimal floats ("0x10" is 16) and a value that underflows to zero.
#pragma once

#include <charconv>
#include <string>
#include <string_view>

namespace skinmesh::base {

enum class ParseStatus {
  kOk,
  kOutOfRange,  // a number, but not representable (1e309, an integer beyond the type)
  kMalformed,   // not a number of the syntax, or something after it
  kNotFinite,   // read, but infinite or NaN
};

enum class Cut {
  kMarked,  // a cut field ends in "..."
  kSilent,  // no mark (the molecule readers' messages)
};

// The field as a message shows it: bytes outside printable ASCII as '?', and at most 40
// characters, so that a binary or endless field still gives a readable line.
std::string shown(std::string_view field, Cut cut = Cut::kMarked);

// The shortest text that reads back as x (std::to_chars): a number in a message as the
// program has it ("0.001", not std::to_string's "0.001000"; "1e-300", not "0.000000").
std::string shortest(double x);
// The same appended to s (the writers' text formats: exact round trips), and an unsigned
// integer's decimal digits.
inline void put_double(std::string& s, double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  s.append(buf, r.ptr);
}
inline void put_uint(std::string& s, unsigned long long x) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  s.append(buf, r.ptr);
}

// A path's extension with its dot, ASCII letters in lower case ("" for none): the writers and
// readers choose a format by it, whatever its case.
std::string lower_extension(const std::string& path);

// What is wrong with a field, as a message says it after the field's name: "is out of range",
// "is not a number", "is not finite" (empty for kOk).
const char* status_phrase(ParseStatus status);

// The field without a leading '+', unless nothing or another sign follows it ("+-1" stays as it
// is, and fails as malformed).
std::string_view strip_plus(std::string_view field);

// The readers' syntax (the whole field, from_chars). x is set only on kOk and kNotFinite.
ParseStatus parse_finite(std::string_view field, double& x);
ParseStatus parse_integer(std::string_view field, int& x);
ParseStatus parse_integer(std::string_view field, long long& x);
ParseStatus parse_integer(std::string_view field, unsigned long long& x);

// The tools' syntax (the C library's, see above): a finite double; an unsigned integer that
// does not start with '-' (kMalformed) and fits (kOutOfRange).
ParseStatus parse_c_finite(const std::string& text, double& x);
ParseStatus parse_c_unsigned(const std::string& text, unsigned long long& x);

}  // namespace skinmesh::base
