// The range table of angles and speeds (io/ranges.def) and what its readers
// make of it: the messages, the question "did you mean degrees?" only when
// the other unit makes sense, the parameter-file reader refusing angle keys
// beyond their range, and plausibility()'s inertia and angle warnings. (The
// command-history reader's use of the table: tests/analysis/test_commanded_motion.cpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support/test_util.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/io/params_file.hpp"
#include "swashplate/io/ranges.hpp"
#include "swashplate/io/templates.hpp"
#include "swashplate/io/validate.hpp"

namespace swashplate {
namespace {

#define EXPECT_CONTAINS(s, sub) EXPECT_NE(std::string(s).find(sub), std::string::npos) << (s)

TEST(Ranges, TheTableHoldsEveryKindWithItsLimits) {
  // Hand values: pi/2 for pitches and plate rotations, pi for a servo, 2 pi
  // for an azimuth, 10000 rpm for a rotor; the plausible range inside the limit.
  EXPECT_EQ(quantity_range(Quantity::pitch).limit, kPi / 2);
  EXPECT_EQ(quantity_range(Quantity::tilt).limit, kPi / 2);
  EXPECT_EQ(quantity_range(Quantity::servo).limit, kPi);
  EXPECT_EQ(quantity_range(Quantity::azimuth).limit, 2 * kPi);
  EXPECT_NEAR(quantity_range(Quantity::rotor_speed).limit, 10000 * 2 * kPi / 60, 1e-12);
  ASSERT_EQ(quantity_ranges().size(), 5u);
  for (const QuantityRange& r : quantity_ranges()) {
    EXPECT_EQ(&quantity_range(r.quantity), &r) << r.id;
    EXPECT_LE(r.plausible, r.limit) << r.id;
    EXPECT_GT(r.person_unit_si, 0) << r.id;
  }
  // The limit itself is in range; NaN never is.
  EXPECT_TRUE(within_limit(Quantity::pitch, kPi / 2));
  EXPECT_TRUE(within_limit(Quantity::pitch, -kPi / 2));
  EXPECT_FALSE(within_limit(Quantity::pitch, std::nextafter(kPi / 2, 2.0)));
  EXPECT_FALSE(within_limit(Quantity::pitch, std::nan("")));
}

TEST(Ranges, MessagesAskTheQuestionOnlyWhenTheOtherUnitFits) {
  EXPECT_EQ(range_error(Quantity::pitch, 0.5, false), "");
  EXPECT_EQ(range_error(Quantity::pitch, 89, true), "");
  EXPECT_EQ(range_error(Quantity::pitch, 6, false),
            "6 rad is beyond +-90 deg (+-1.5707963267948966 rad), the range of a blade pitch; did you mean degrees?");
  EXPECT_TRUE(suggests_person_unit(Quantity::pitch, 6, false));
  // 400 read as degrees is beyond too: no question.
  EXPECT_EQ(range_error(Quantity::pitch, 400, false),
            "400 rad is beyond +-90 deg (+-1.5707963267948966 rad), the range of a blade pitch");
  EXPECT_FALSE(suggests_person_unit(Quantity::pitch, 400, false));
  // Typed in degrees: no question (the value is in the person unit already).
  EXPECT_EQ(range_error(Quantity::pitch, 400, true),
            "400 deg is beyond +-90 deg (+-1.5707963267948966 rad), the range of a blade pitch");
  EXPECT_EQ(range_error(Quantity::servo, -4, false),
            "-4 rad is beyond +-180 deg (+-3.141592653589793 rad), the range of a servo angle; did you mean degrees?");
  EXPECT_EQ(range_error(Quantity::rotor_speed, 1e9, true),
            "1000000000 rpm is beyond +-10000 rpm (+-1047.1975511965977 rad/s), the range of a rotor speed");
  EXPECT_EQ(range_error(Quantity::rotor_speed, 1500, false),
            "1500 rad/s is beyond +-10000 rpm (+-1047.1975511965977 rad/s), the range of a rotor speed; did you "
            "mean rpm?");
  EXPECT_EQ(plausibility_warning(Quantity::servo, 0.5), "");
  EXPECT_EQ(plausibility_warning(Quantity::servo, 2.0),
            "2 rad (114.591559026 deg) is beyond +-90 deg, the plausible range of a servo angle");
}

std::string table1_text() { return params_to_toml(Params::table1()); }

// text with the first line starting with `key = ` replaced by `line`.
std::string with_line(const std::string& text, const std::string& key, const std::string& line) {
  const std::size_t at = text.find("\n" + key + " = ");
  EXPECT_NE(at, std::string::npos) << key;
  const std::size_t end = text.find('\n', at + 1);
  return text.substr(0, at + 1) + line + text.substr(end);
}

ParamsFileError first_error(const std::string& text) {
  Params p;
  ParamsFileError e;
  EXPECT_FALSE(parse_params(text, "t.toml", p, e)) << text;
  return e;
}

TEST(Ranges, TheParameterReaderRefusesAnglesBeyondTheirRange) {
  // guide_azimuth = 180: degrees written as radians (it would be 180 rad = 28.6 turns).
  ParamsFileError e = first_error(with_line(table1_text(), "guide_azimuth", "guide_azimuth = 180"));
  EXPECT_EQ(e.key, "plate.guide_azimuth");
  EXPECT_EQ(e.column, 17);
  EXPECT_EQ(e.message,
            "180 rad is beyond +-360 deg (+-6.283185307179586 rad), the range of an azimuth; did you mean degrees? "
            "write \"180 deg\"");
  // In degrees beyond the range: said in degrees, no question.
  e = first_error(with_line(table1_text(), "guide_azimuth", "guide_azimuth = \"400 deg\""));
  EXPECT_EQ(e.message, "400 deg is beyond +-360 deg (+-6.283185307179586 rad), the range of an azimuth");
  // A unit string in radians is said in radians.
  e = first_error(with_line(table1_text(), "guide_azimuth", "guide_azimuth = \"90 rad\""));
  EXPECT_EQ(e.message.substr(0, 20), "90 rad is beyond +-3");
  // travel = [-50, 50]: each element named.
  e = first_error(with_line(table1_text(), "travel", "travel = [-50, 50]"));
  EXPECT_EQ(e.key, "servo[1].travel");
  EXPECT_EQ(e.column, 11);
  EXPECT_EQ(e.message,
            "[0]: -50 rad is beyond +-180 deg (+-3.141592653589793 rad), the range of a servo angle; did you mean "
            "degrees? write \"-50 deg\"");
  // Within the range: read as before (the limit itself included).
  Params p;
  ParamsFileError none;
  EXPECT_TRUE(parse_params(with_line(table1_text(), "guide_azimuth", "guide_azimuth = \"-360 deg\""), "t.toml", p,
                           none))
      << none.what();
  EXPECT_EQ(p.plate.guide_azimuth, -360 * kDeg);
}

TEST(Ranges, PlausibilityWarnsOfInertiasFarAboveMassTimesSizeSquared) {
  auto has = [](const std::vector<ParamMessage>& w, const std::string& key, const std::string& sub) {
    for (const ParamMessage& m : w)
      if (m.key == key && m.message.find(sub) != std::string::npos) return true;
    return false;
  };
  Params p = mechanism_templates()[1].build();  // a template with blade masses
  ASSERT_GT(p.rotor.blade.blade_mass, 0);
  EXPECT_TRUE(plausibility(p).empty());
  // kg mm^2 typed as kg m^2 for a 160 g blade whose centre of mass is 265 mm out: m L^2 = 0.16 (0.53)^2.
  p.rotor.blade.blade_mass = 0.16;
  p.rotor.blade.blade_inertia = {6300, 6348, 48};
  std::vector<ParamMessage> w = plausibility(p);
  EXPECT_TRUE(has(w, "rotor.blade.blade_inertia[0]", "6300 kg m^2 is 140174 times m L^2 = 0.044944 kg m^2 of a 160 g blade"))
      << (w.empty() ? "" : w[0].message);
  EXPECT_TRUE(has(w, "rotor.blade.blade_inertia[2]", "48 kg m^2"));
  // The same in kg m^2 is plausible.
  p.rotor.blade.blade_inertia = {6300e-6, 6348e-6, 48e-6};
  EXPECT_TRUE(plausibility(p).empty());
  // A 0.1 kg m^2 servo arm of 3 g (15 mm arm): m L^2 = 0.003 (0.03)^2 = 2.7e-6 kg m^2.
  p.servo[1].mass = 0.003;
  p.servo[1].inertia = 0.1;
  w = plausibility(p);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].key, "servo[2].inertia");
  EXPECT_CONTAINS(w[0].message, "servo 2: inertia = 0.1 kg m^2 is 37037 times m L^2 = 2.7e-06 kg m^2 of a 3 g servo arm");
  // Just below the bound m L^2: no warning (the bound holds for any body within L).
  p.servo[1].inertia = 0.99 * 0.003 * 0.03 * 0.03;
  EXPECT_TRUE(plausibility(p).empty());
  // Massless bodies (Table 1's blades carry an inertia and no mass): nothing to compare.
  EXPECT_TRUE(plausibility(Params::table1()).empty());
}

TEST(Ranges, PlausibilityWarnsOfAnglesBeyondTheirPlausibleRange) {
  Params p = Params::table1();
  p.servo[0].travel_min = -100 * kDeg;
  p.servo[0].travel_max = 100 * kDeg;
  const std::vector<ParamMessage> w = plausibility(p);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].key, "servo[1].travel[0]");
  EXPECT_EQ(w[0].message,
            "servo 1: travel[0] = -1.74532925199 rad (-100 deg) is beyond +-90 deg, the plausible range of a servo angle");
  EXPECT_EQ(w[1].key, "servo[1].travel[1]");
}

}  // namespace
}  // namespace swashplate
