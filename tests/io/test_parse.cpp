// Numbers as text, both ways: strict parsing, and the three written forms
// checked against hand-worked strings and by reading them back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "swashplate/io/numbers.hpp"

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

TEST(FormatNumber, HandWorkedForms) {
  // Shortest round trip: to_chars' own digits.
  EXPECT_EQ(format_shortest(0.1), "0.1");
  EXPECT_EQ(format_shortest(1e-5), "1e-05");
  EXPECT_EQ(format_shortest(-0.0), "-0");
  EXPECT_EQ(format_shortest(1.5707963267948966), "1.5707963267948966");
  EXPECT_EQ(format_shortest(60), "60");
  EXPECT_EQ(format_shortest(std::numeric_limits<double>::infinity()), "inf");
  // Machine output: 17 significant digits, -0 as 0.
  EXPECT_EQ(format_machine(0.1), "0.10000000000000001");
  EXPECT_EQ(format_machine(-0.0), "0");
  EXPECT_EQ(format_machine(-2.5), "-2.5");
  EXPECT_EQ(format_machine(1.0 / 3.0), "0.33333333333333331");
  EXPECT_EQ(format_machine(1e-300), "1e-300");
  // printf's %g with the digits asked; -0 kept (the caller decides).
  EXPECT_EQ(format_g(0.5, 6), "0.5");
  EXPECT_EQ(format_g(-0.0, 6), "-0");
  EXPECT_EQ(format_g(1.0 / 3.0, 4), "0.3333");
  EXPECT_EQ(format_g(123456789.0, 6), "1.23457e+08");
  EXPECT_EQ(format_g(0.1f, 9), "0.100000001");
}

TEST(FormatNumber, ShortestAndMachineReadBackExactly) {
  // Random doubles over the whole exponent range (bit patterns), and their
  // float roundings: both forms read back to the same bits by strtod and by
  // parse_number; the shortest is never longer than the machine form.
  std::mt19937_64 rng(20261225);
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    if (i % 2) v = double(float(v));
    if (!std::isfinite(v)) continue;
    for (const std::string& t : {format_shortest(v), format_machine(v)}) {
      EXPECT_EQ(std::strtod(t.c_str(), nullptr), v + 0.0) << t;
      double back = 0;
      ASSERT_TRUE(parse_number(t, back)) << t;
      EXPECT_EQ(back, v + 0.0) << t;
    }
    EXPECT_LE(format_shortest(v).size(), format_machine(v).size() + 1) << v;  // + 1: "-0" against "0"
    ++checked;
  }
  EXPECT_GT(checked, 15000);
}

}  // namespace
}  // namespace swashplate
