// The [tolerance] table of a parameter file (io/params_file.hpp): the
// mechanism's reader ignores it (the description reads back bit for bit),
// read_tolerance_table returns its entries with dotted keys joined, numbers
// as SI text and strings as written, and refuses other values by line.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "swashplate/io/params_file.hpp"

namespace swashplate {
namespace {

TEST(ToleranceTable, IgnoredByTheReaderAndReadByItsOwn) {
  const Params p{};
  const std::string text = params_to_toml(p) +
                           "\n[tolerance]\n"
                           "rod = \"0.05 mm\"\n"
                           "\"servo[2].arm_angle\" = \"0.5 tooth\"\n"
                           "rotor.blade.link = 2e-4\n"
                           "angle = 1\n";
  Params q;
  ParamsFileError err;
  ASSERT_TRUE(parse_params(text, "t.toml", q, err)) << err.what();
  EXPECT_EQ(params_to_toml(q), params_to_toml(p));
  std::vector<ToleranceEntry> e;
  ASSERT_TRUE(read_tolerance_table(text, "t.toml", e, err)) << err.what();
  ASSERT_EQ(e.size(), 4u);
  // In key order (a TOML table's keys are unique, so the order decides nothing).
  EXPECT_EQ(e[0].key, "angle");
  EXPECT_EQ(e[0].value, "1");
  EXPECT_EQ(e[1].key, "rod");
  EXPECT_EQ(e[1].value, "0.05 mm");
  EXPECT_EQ(e[2].key, "rotor.blade.link");
  EXPECT_EQ(std::stod(e[2].value), 2e-4);
  EXPECT_EQ(e[3].key, "servo[2].arm_angle");
  EXPECT_EQ(e[3].value, "0.5 tooth");
  // A file without the table has none.
  ASSERT_TRUE(read_tolerance_table(params_to_toml(p), "t.toml", e, err));
  EXPECT_TRUE(e.empty());
}

TEST(ToleranceTable, RefusesWhatIsNotATolerance) {
  const std::string base = params_to_toml(Params{});
  const int lines = int(std::count(base.begin(), base.end(), '\n'));
  std::vector<ToleranceEntry> e;
  ParamsFileError err;
  EXPECT_FALSE(read_tolerance_table(base + "[tolerance]\nrod = [1, 2]\n", "t.toml", e, err));
  EXPECT_EQ(err.line, lines + 2);
  EXPECT_EQ(err.key, "tolerance.rod");
  EXPECT_FALSE(read_tolerance_table(base + "[tolerance\n", "t.toml", e, err));
  EXPECT_NE(err.message.find("TOML syntax error"), std::string::npos);
  // Not a table: the mechanism's reader says so.
  Params q;
  EXPECT_FALSE(parse_params("tolerance = 3\n" + base, "t.toml", q, err));
  EXPECT_EQ(err.key, "tolerance");
}

}  // namespace
}  // namespace swashplate
