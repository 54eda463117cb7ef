#include "monosl/core/number_parsing.h"

#include <gtest/gtest.h>

#include "monosl/core/error.h"

namespace monosl {
namespace {

TEST(NumberParsing, AcceptsWholeFiniteNumbersOnly) {
  EXPECT_DOUBLE_EQ(ParseNumber(" 2.5 ", "x"), 2.5);
  EXPECT_DOUBLE_EQ(ParseNumber("-1e3", "x"), -1000.0);
  for (const char* bad : {"", "2.5mm", "nan", "inf", "-inf", "1e999", "abc", "1,2"}) {
    EXPECT_THROW(ParseNumber(bad, "--window"), Error) << bad;
  }
  try {
    ParseNumber("12q", "--window");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--window: '12q' is not a number");
  }
}

TEST(NumberParsing, Integers) {
  EXPECT_EQ(ParseInteger("42", "n"), 42);
  for (const char* bad : {"4.2", "", "99999999999", "7x"}) EXPECT_THROW(ParseInteger(bad, "n"), Error) << bad;
}

TEST(NumberParsing, Lists) {
  EXPECT_EQ(ParseNumberList("1,2,3", "p", 3), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(ParseNumberList("4", "p"), (std::vector<double>{4}));
  EXPECT_THROW(ParseNumberList("1,2", "p", 3), Error);
  EXPECT_THROW(ParseNumberList("1,,2", "p"), Error);
  EXPECT_THROW(ParseNumberList("1,2,", "p"), Error);
}

}  // namespace
}  // namespace monosl
