// SPDX-License-Identifier: MIT
// The .xyzr reader: exact round trip of doubles, comments and blank lines, every kind of bad
// line reported with its line number and field, and no crash or hang on random or mutated
// bytes (fuzzing: any outcome is a valid result or an InputError, nothing else).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "skinmesh/skin/sphere_io.hpp"
#include "support/test_random.hpp"

namespace skinmesh::skin {
namespace {

std::vector<WeightedPoint> read(const std::string& text) {
  std::istringstream in(text);
  return read_xyzr(in, "test.xyzr");
}

std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Xyzr, DoublesRoundTripExactly) {
  skinmesh::test::Rng rng;
  std::vector<WeightedPoint> s(500);
  std::ostringstream text;
  text.precision(17);
  for (auto& b : s) {
    b.p = {rng.uniform(-1, 1) * std::pow(10.0, rng.uniform(-300, 300)), rng.uniform(-1, 1),
           rng.uniform(-1, 1) * 1e5};
    const double r = std::fabs(rng.uniform(-1, 1)) * 1e3;
    b.w = r * r;
    text << b.p.x << ' ' << b.p.y << '\t' << b.p.z << "  " << r << "\n";
  }
  const auto back = read(text.str());
  ASSERT_EQ(back.size(), s.size());
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_EQ(back[i], s[i]) << i;
}

TEST(Xyzr, CommentsBlankLinesAndLineEndings) {
  const auto s = read("# header\n\n1 2 3 4 # trailing\r\n  \t\n5 6 7 0\n#\n");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0], (WeightedPoint{{1, 2, 3}, 16}));
  EXPECT_EQ(s[1], (WeightedPoint{{5, 6, 7}, 0}));
}

TEST(Xyzr, BadLinesNameTheLineAndField) {
  EXPECT_EQ(error_of("1 2 3 4\n1 2 y 4\n"), "test.xyzr:2: field z is not a number: 'y'");
  EXPECT_EQ(error_of("1 2 3 -4\n"), "test.xyzr:1: negative radius -4.000000");
  EXPECT_EQ(error_of("nan 2 3 4\n"), "test.xyzr:1: field x is not finite: 'nan'");
  EXPECT_EQ(error_of("1 -inf 3 4\n"), "test.xyzr:1: field y is not finite: '-inf'");
  EXPECT_EQ(error_of("1 2 3 1e400\n"), "test.xyzr:1: field r is out of range: '1e400'");
  EXPECT_EQ(error_of("1 2 3 1e300\n"), "test.xyzr:1: radius too large: its square overflows");
  EXPECT_EQ(error_of("1 2 3 1e-300\n"), "test.xyzr:1: radius too small: its square underflows");
  EXPECT_EQ(error_of("\n\n1 2 3\n"), "test.xyzr:3: expected 4 fields (x y z r), found 3");
  EXPECT_EQ(error_of("1 2 3 4 5\n"), "test.xyzr:1: expected 4 fields (x y z r), found more: '5'");
  EXPECT_EQ(error_of("1 2 3 4x\n"), "test.xyzr:1: field r is not a number: '4x'");
  EXPECT_EQ(error_of("0x10 2 3 4\n"), "test.xyzr:1: field x is not a number: '0x10'");
  EXPECT_EQ(error_of(""), "test.xyzr: no spheres");
  EXPECT_EQ(error_of("# nothing\n"), "test.xyzr: no spheres");
  EXPECT_EQ(error_of(std::string("1 2 \0 4\n", 8)), "test.xyzr:1: field z is not a number: '?'");
}

TEST(Xyzr, MissingFileIsAnInputError) {
  EXPECT_THROW(read_xyzr_file("/nonexistent/dir/spheres.xyzr"), InputError);
}

// Any byte string: either spheres with finite coordinates and radii, or an InputError.
void must_not_crash(const std::string& bytes) {
  try {
    for (const auto& s : read(bytes)) {
      ASSERT_TRUE(std::isfinite(s.p.x) && std::isfinite(s.p.y) && std::isfinite(s.p.z));
      ASSERT_TRUE(std::isfinite(s.w) && s.w >= 0);
    }
  } catch (const InputError& e) {
    ASSERT_NE(std::string(e.what()).find("test.xyzr"), std::string::npos);
  }
}

TEST(Xyzr, FuzzRandomAndMutatedBytes) {
  skinmesh::test::Rng rng;
  const std::string valid = "0.5 1.25 -3 1.7\n# c\n2 2 2 0\n1e-3 -1e3 4 2.5 # x\n";
  const std::string alphabet = "0123456789.eE+- \t\n#naifNAIF\r\x01\xff";
  for (int trial = 0; trial < 20000; ++trial) {
    const std::string s = trial % 2 == 0 ? skinmesh::test::random_bytes(rng, 200)
                                         : skinmesh::test::mutated(rng, valid, alphabet, 6);
    must_not_crash(s);
  }
}

}  // namespace
}  // namespace skinmesh::skin
