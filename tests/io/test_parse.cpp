// Strict command-line numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "swashplate/io/parse.hpp"

namespace swashplate {
namespace {

TEST(ParseNumber, AcceptsDecimalNumbers) {
  struct Case {
    const char* text;
    double value;
  } cases[] = {
      {"0", 0.0},        {"1e-3", 1e-3},  {"-0.5", -0.5},     {"+2", 2.0},        {".5", 0.5},
      {"5.", 5.0},       {"1E5", 1e5},    {"-1.25e+2", -125}, {"0.1", 0.1},       {"007", 7.0},
      {"1e-310", 1e-310}, {"1.7976931348623157e308", 1.7976931348623157e308},
  };
  for (const Case& c : cases) {
    double v = -99;
    EXPECT_TRUE(parse_number(c.text, v)) << c.text;
    EXPECT_EQ(v, c.value) << c.text;
  }
  double z = 1;
  ASSERT_TRUE(parse_number("-0", z));
  EXPECT_TRUE(std::signbit(z));
}

TEST(ParseNumber, RejectsAnythingElseAndLeavesTheOutputAlone) {
  const char* bad[] = {"",     " ",    " 1",    "1 ",    "1.5x", "x1",    "1,5",   "1e",     "1e+",   "e5",
                       ".",    "-",    "+",     "+-1",   "++1",  "--1",   "nan",   "NaN",    "-nan",  "inf",
                       "-inf", "+inf", "infinity", "0x10", "0x1p3", "1e400", "-1e400", "1e-400", "1_000", "1.2.3",
                       "\t1",  "1\n",  "１"};
  for (const char* b : bad) {
    double v = 42;
    EXPECT_FALSE(parse_number(b, v)) << "'" << b << "'";
    EXPECT_EQ(v, 42) << b;
  }
  // Embedded NUL: the whole view counts, not the C string.
  double v = 42;
  EXPECT_FALSE(parse_number(std::string_view("1\0" "2", 3), v));
  EXPECT_EQ(v, 42);
}

TEST(ParseNumber, SaysWhy) {
  struct Case {
    const char* text;
    NumberError why;
  } cases[] = {
      {"1.5", NumberError::none},          {"", NumberError::malformed},
      {"1.5x", NumberError::malformed},    {"0x10", NumberError::malformed},
      {"+inf", NumberError::malformed},    {" 1", NumberError::malformed},
      {"1e400", NumberError::out_of_range}, {"-1e400", NumberError::out_of_range},
      {"1e-400", NumberError::out_of_range}, {"nan", NumberError::not_finite},
      {"-inf", NumberError::not_finite},   {"Infinity", NumberError::not_finite},
  };
  for (const Case& c : cases) {
    double v = 42;
    NumberError why = NumberError::none;
    const bool ok = parse_number(c.text, v, why);
    EXPECT_EQ(ok, c.why == NumberError::none) << c.text;
    EXPECT_EQ(int(why), int(c.why)) << c.text;
    double w = 42;
    EXPECT_EQ(parse_number(c.text, w), ok) << "the two overloads agree: " << c.text;
    if (!ok) {
      EXPECT_EQ(v, 42) << c.text;
    }
  }
  EXPECT_STREQ(to_string(NumberError::none), "");
  EXPECT_STREQ(to_string(NumberError::malformed), "not a number");
}

TEST(ParseList, ThreeNumbers) {
  double out[3] = {};
  std::string why;
  ASSERT_TRUE(parse_list("0.1,-0.2,3e-3", 3, out, why)) << why;
  EXPECT_EQ(out[0], 0.1);
  EXPECT_EQ(out[1], -0.2);
  EXPECT_EQ(out[2], 3e-3);
  ASSERT_TRUE(parse_list(" 1 ,\t2, 3 ", 3, out, why)) << why;
  EXPECT_EQ(out[2], 3.0);
  double one = 0;
  ASSERT_TRUE(parse_list("7", 1, &one, why));
  EXPECT_EQ(one, 7.0);
}

TEST(ParseList, SaysWhatIsWrong) {
  struct Case {
    const char* text;
    const char* why;
  } cases[] = {
      {"1,2", "expected 3 comma-separated numbers, got 2 items"},
      {"1,2,3,4", "expected 3 comma-separated numbers, got 4 items"},
      {"1,2,3,", "expected 3 comma-separated numbers, got 4 items"},
      {"", "item 1 of 3 is empty"},  // counted as 1 item first
      {"1,,3", "item 2 of 3 is empty"},
      {"1,1.5x,3", "item 2 of 3 ('1.5x') is not a number"},
      {"1,2,nan", "item 3 of 3 ('nan') is not finite"},
      {"1,-inf,3", "item 2 of 3 ('-inf') is not finite"},
      {"1e400,2,3", "item 1 of 3 ('1e400') is out of the range of a double"},
      {"a,b,c", "item 1 of 3 ('a') is not a number"},
      {"1,\x1b[31m,3", "item 2 of 3 ('?[31m') is not a number"},
      {"1,2,xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx",
       "item 3 of 3 ('xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx...') is not a number"},
  };
  for (const Case& c : cases) {
    double out[3] = {9, 9, 9};
    std::string why;
    EXPECT_FALSE(parse_list(c.text, 3, out, why)) << c.text;
    if (std::string(c.text).empty())
      EXPECT_EQ(why, "expected 3 comma-separated numbers, got 1 item");
    else
      EXPECT_EQ(why, c.why) << c.text;
    EXPECT_EQ(out[0], 9) << "unchanged on failure: " << c.text;
    EXPECT_EQ(out[1], 9) << c.text;
  }
  double x;
  std::string why;
  EXPECT_FALSE(parse_list("1", 0, &x, why));
  EXPECT_FALSE(why.empty());
}

}  // namespace
}  // namespace swashplate
