// SPDX-License-Identifier: MIT
// The shared field parsers: what each syntax accepts and refuses (the readers' from_chars, the
// tools' C library), and how a field is shown in a message.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "skinmesh/base/text_fields.hpp"

namespace {

using skinmesh::base::Cut;
using skinmesh::base::parse_c_finite;
using skinmesh::base::parse_c_unsigned;
using skinmesh::base::parse_finite;
using skinmesh::base::parse_integer;
using skinmesh::base::ParseStatus;
using skinmesh::base::shown;
using skinmesh::base::strip_plus;

ParseStatus finite(std::string_view t) {
  double x = 0;
  return parse_finite(t, x);
}
ParseStatus c_finite(const std::string& t) {
  double x = 0;
  return parse_c_finite(t, x);
}

// A number in a message reads back as itself, in its shortest form (issue 16: to_string printed
// "gamma must lie in (0, 0.000000]" for a small epsilon).
TEST(TextFields, ShortestReadsBackAsItself) {
  using skinmesh::base::shortest;
  EXPECT_EQ(shortest(0.001), "0.001");
  EXPECT_EQ(shortest(1e-300), "1e-300");
  EXPECT_EQ(shortest(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(shortest(-2.5), "-2.5");
  for (const double x : {0.0009990009990009992, 1.7976931348623157e308, 5e-324, 0.15}) {
    double back = 0;
    ASSERT_EQ(parse_finite(shortest(x), back), skinmesh::base::ParseStatus::kOk);
    EXPECT_EQ(back, x);
  }
}

TEST(TextFields, ReadersDoubleSyntax) {
  double x = 0;
  EXPECT_EQ(parse_finite("1e308", x), ParseStatus::kOk);
  EXPECT_EQ(x, 1e308);
  EXPECT_EQ(parse_finite("-0", x), ParseStatus::kOk);
  EXPECT_EQ(x, 0.0);
  EXPECT_TRUE(std::signbit(x));
  EXPECT_EQ(parse_finite("1.", x), ParseStatus::kOk);
  EXPECT_EQ(x, 1.0);
  EXPECT_EQ(parse_finite("1e-310", x), ParseStatus::kOk);  // subnormal, exact enough to keep
  EXPECT_EQ(x, 1e-310);

  EXPECT_EQ(finite("1e309"), ParseStatus::kOutOfRange);
  EXPECT_EQ(finite("-1e309"), ParseStatus::kOutOfRange);
  EXPECT_EQ(finite("1e-400"), ParseStatus::kOutOfRange);  // from_chars: underflow to zero
  EXPECT_EQ(finite("1e309x"), ParseStatus::kOutOfRange);  // range is reported before the tail

  EXPECT_EQ(finite("nan"), ParseStatus::kNotFinite);
  EXPECT_EQ(finite("inf"), ParseStatus::kNotFinite);
  EXPECT_EQ(finite("-inf"), ParseStatus::kNotFinite);
  EXPECT_EQ(finite("infinity"), ParseStatus::kNotFinite);

  for (const char* bad : {"", " 1", "1 ", "1x", "0x10", "+1", ".", "e5", "1e", "--1", "1,5"}) {
    EXPECT_EQ(finite(bad), ParseStatus::kMalformed) << "'" << bad << "'";
  }
}

TEST(TextFields, StripPlusRemovesOnlyALonePlus) {
  EXPECT_EQ(strip_plus("+1"), "1");
  EXPECT_EQ(strip_plus("+-1"), "+-1");
  EXPECT_EQ(strip_plus("++1"), "++1");
  EXPECT_EQ(strip_plus("+"), "+");
  EXPECT_EQ(strip_plus("-1"), "-1");
  EXPECT_EQ(strip_plus(""), "");
  EXPECT_EQ(finite(strip_plus("+2.5")), ParseStatus::kOk);
  EXPECT_EQ(finite(strip_plus("+-2.5")), ParseStatus::kMalformed);
}

TEST(TextFields, ReadersIntegerSyntax) {
  int i = 0;
  EXPECT_EQ(parse_integer("2147483647", i), ParseStatus::kOk);
  EXPECT_EQ(i, 2147483647);
  EXPECT_EQ(parse_integer("-2147483648", i), ParseStatus::kOk);
  EXPECT_EQ(parse_integer("2147483648", i), ParseStatus::kOutOfRange);
  EXPECT_EQ(parse_integer("-2147483649", i), ParseStatus::kOutOfRange);

  long long ll = 0;
  EXPECT_EQ(parse_integer("-9223372036854775808", ll), ParseStatus::kOk);
  EXPECT_EQ(parse_integer("9223372036854775808", ll), ParseStatus::kOutOfRange);

  unsigned long long u = 0;
  EXPECT_EQ(parse_integer("18446744073709551615", u), ParseStatus::kOk);
  EXPECT_EQ(u, 18446744073709551615ull);
  EXPECT_EQ(parse_integer("18446744073709551616", u), ParseStatus::kOutOfRange);
  EXPECT_EQ(parse_integer("-1", u), ParseStatus::kMalformed);
  EXPECT_EQ(parse_integer("-0", u), ParseStatus::kMalformed);

  for (const char* bad : {"", " 1", "1 ", "1x", "0x10", "+1", "1.5", "1e3", "-"}) {
    EXPECT_EQ(parse_integer(bad, i), ParseStatus::kMalformed) << "'" << bad << "'";
    EXPECT_EQ(parse_integer(bad, ll), ParseStatus::kMalformed) << "'" << bad << "'";
  }
}

TEST(TextFields, ToolsDoubleSyntaxIsTheCLibrarys) {
  double x = 0;
  EXPECT_EQ(parse_c_finite("1e308", x), ParseStatus::kOk);
  EXPECT_EQ(x, 1e308);
  EXPECT_EQ(parse_c_finite(" 1", x), ParseStatus::kOk);
  EXPECT_EQ(x, 1.0);
  EXPECT_EQ(parse_c_finite("+1", x), ParseStatus::kOk);
  EXPECT_EQ(parse_c_finite("0x10", x), ParseStatus::kOk);
  EXPECT_EQ(x, 16.0);
  EXPECT_EQ(parse_c_finite("-0", x), ParseStatus::kOk);
  EXPECT_TRUE(std::signbit(x));
  EXPECT_EQ(parse_c_finite("1e-400", x), ParseStatus::kOk);  // underflow: accepted
  EXPECT_EQ(x, 0.0);

  EXPECT_EQ(c_finite("1e309"), ParseStatus::kNotFinite);  // strtod's HUGE_VAL
  EXPECT_EQ(c_finite("nan"), ParseStatus::kNotFinite);
  EXPECT_EQ(c_finite("inf"), ParseStatus::kNotFinite);
  for (const char* bad : {"", "1 ", "1x", "abc", "+-1", "."}) {
    EXPECT_EQ(c_finite(bad), ParseStatus::kMalformed) << "'" << bad << "'";
  }
}

TEST(TextFields, ToolsUnsignedSyntaxIsTheCLibrarys) {
  unsigned long long u = 0;
  EXPECT_EQ(parse_c_unsigned("18446744073709551615", u), ParseStatus::kOk);
  EXPECT_EQ(u, 18446744073709551615ull);
  EXPECT_EQ(parse_c_unsigned(" 5", u), ParseStatus::kOk);
  EXPECT_EQ(u, 5u);
  EXPECT_EQ(parse_c_unsigned("+5", u), ParseStatus::kOk);
  EXPECT_EQ(parse_c_unsigned("18446744073709551616", u), ParseStatus::kOutOfRange);
  for (const char* bad : {"", "-5", "-0", "5x", "0x10", "1.5", "1e3"}) {
    EXPECT_EQ(parse_c_unsigned(bad, u), ParseStatus::kMalformed) << "'" << bad << "'";
  }
}

TEST(TextFields, ShownIsPrintableAndShort) {
  EXPECT_EQ(shown("1x"), "1x");
  EXPECT_EQ(shown(std::string_view("a\0b\tc\x7f\xff", 7)), "a?b?c??");
  const std::string forty(40, 'x');
  EXPECT_EQ(shown(forty), forty);
  EXPECT_EQ(shown(forty + "yz"), forty + "...");
  EXPECT_EQ(shown(forty + "yz", Cut::kSilent), forty);
  EXPECT_EQ(shown(""), "");
}

}  // namespace

// The format of a file is chosen by its extension whatever the case: only ASCII letters are
// folded, the dot is kept, and a name without an extension (or a hidden file) has none.
TEST(TextFields, LowerExtensionFoldsTheCaseOfTheLastExtensionOnly) {
  EXPECT_EQ(skinmesh::base::lower_extension("a/B.MeSh"), ".mesh");
  EXPECT_EQ(skinmesh::base::lower_extension("x.tar.GZ"), ".gz");
  EXPECT_EQ(skinmesh::base::lower_extension("DIR.D/noext"), "");
  EXPECT_EQ(skinmesh::base::lower_extension(".hidden"), "");
  EXPECT_EQ(skinmesh::base::lower_extension("n.\xc3\x89"), ".\xc3\x89");  // UTF-8 left alone
}
