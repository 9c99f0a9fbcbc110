// Params: Table 1 of the paper in the general form (Params{}), validate()'s
// findings named by their keys, and what an invalid model does.
//
// Reference values are typed here from Table 1 (docs/model.md section 1) in
// the paper's units (mm, g, 1e-6 kg m^2) and converted in the test, so a unit
// slip in table1_params() shows up as a factor of 1000.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "support/mechanism.hpp"
#include "support/printers.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/model.hpp"
#include "swashplate/core/params.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/io/validate.hpp"

using namespace swashplate;

namespace {

constexpr double mm = 1e-3;   // m
constexpr double g = 1e-3;    // kg
constexpr double uI = 1e-6;   // kg m^2 (Table 1 lists inertia in 1e-6 kg m^2)
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Table values are decimal literals; converting 25 * 1e-3 and writing 25e-3
// can differ by one rounding, so compare to 2 ulp (relative 4.5e-16); sums
// such as L + r by 2 ulp of the larger term.
#define EXPECT_SI(actual, expected) EXPECT_NEAR(actual, expected, 4.5e-16 * std::abs(expected)) << #actual
#define EXPECT_SI3(actual, x, y, z)                                                    \
  do {                                                                                 \
    const Vec3<double> e_(x, y, z);                                                    \
    for (int j_ = 0; j_ < 3; ++j_)                                                     \
      EXPECT_NEAR((actual)[j_], e_[j_], 4.5e-16 * e_.cwiseAbs().maxCoeff()) << #actual << "[" << j_ << "]"; \
  } while (0)

bool names(const std::vector<ParamMessage>& issues, const std::string& key) {
  return std::any_of(issues.begin(), issues.end(), [&](const ParamMessage& i) { return i.key == key; });
}

std::string list(const std::vector<ParamMessage>& issues) {
  std::string s;
  for (const auto& i : issues) s += "[" + i.key + ": " + i.message + "] ";
  return s.empty() ? "(no issue)" : s;
}

// validate() must reject p and name `key` (every finding with a message), and
// both models must be invalid; so must the description rounded to float
// (`float_too`: unless the bad value does not survive the rounding, e.g.
// -1e-300 -> -0, or lies within float's own tolerance).
void expect_rejected(const Params& p, const std::string& key, const std::string& what, bool float_too = true) {
  const auto issues = validate(p);
  EXPECT_TRUE(names(issues, key)) << what << ": expected a finding on " << key << ", got " << list(issues);
  for (const auto& i : issues) EXPECT_FALSE(i.message.empty()) << what << ": " << i.key;
  EXPECT_FALSE(Model<double>(p).valid) << what;
  EXPECT_FALSE(Model<float>(p).valid) << what;
  if (!float_too) return;
  Model<float> f{ModelNoInit{}};
  EXPECT_EQ(build_model(p.cast<float>(), f).error, Error::invalid_model) << what << " (float description)";
}

void expect_accepted(const Params& p, const std::string& what) {
  const auto issues = validate(p);
  EXPECT_TRUE(issues.empty()) << what << ": " << list(issues);
  EXPECT_TRUE(Model<double>(p).valid) << what;
}

}  // namespace

TEST(Params, Table1InSI) {
  const Params p{};  // the default is Table 1
  // Lengths (mm): L = 25, r = 44.5, H = H_R = 60, L_R = 30, r_R = 30, l_BC = l_ED = 60.
  const double L = 25 * mm, r = 44.5 * mm, c30 = std::sqrt(3.0) / 2;
  EXPECT_SI(p.plate.height, 60 * mm);
  EXPECT_EQ(p.plate.guide_azimuth, 0.0);
  EXPECT_EQ(p.servo_count, 3);
  // docs/model.md section 1: B1 = (r, 0, 0), B2 = (-r sin30, 0, r cos30), B3 = (-r sin30, 0, -r cos30);
  // A_i = B_i + (L, 0, 0); the rocker turns about -Z0 and its tip is A_i - L e_x at phi = 0.
  const double bx[3] = {r, -r / 2, -r / 2}, bz[3] = {0, r * c30, -r * c30};
  const double rm[3] = {1.776, 1.702, 1.702}, rc[3] = {12.02, 11.73, 11.73};
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("servo " + std::to_string(i + 1));
    const ServoDescription<double>& s = p.servo[i];
    EXPECT_SI3(s.ball, bx[i], 0, bz[i]);
    EXPECT_SI3(s.pivot, bx[i] + L, 0, bz[i]);
    EXPECT_SI3(s.axis, 0, 0, -1);
    EXPECT_SI3(s.arm, -L, 0, 0);
    EXPECT_SI(s.rod, 60 * mm);
    EXPECT_SI(s.travel_min, -60 * kPi / 180);
    EXPECT_SI(s.travel_max, 60 * kPi / 180);
    EXPECT_SI(s.mass, rm[i] * g);
    EXPECT_SI3(s.com, -rc[i] * mm, 0, 0);
    // Not in Table 1: docs/model.md section 1's default m L^2 / 12.
    EXPECT_SI(s.inertia, rm[i] * g * L * L / 12);
    EXPECT_EQ(s.rod_mass, 0.0);  // rods neglected, as in the paper
  }
  // The template table1 (docs/params.md): servo 2's pivot is (0.0027500, 0, 0.0385381).
  EXPECT_NEAR(p.servo[1].pivot[0], 0.0027500, 5e-11);
  EXPECT_NEAR(p.servo[1].pivot[2], 0.0385381, 5e-8);
  EXPECT_SI(p.plate.mass, 58.53 * g);
  EXPECT_SI3(p.plate.inertia, 13.403 * uI, 26.591 * uI, 13.403 * uI);
  const RotorDescription<double>& q = p.rotor;
  EXPECT_EQ(q.blades, 2);
  EXPECT_SI(q.hub_height, 60 * mm);
  EXPECT_EQ(q.ring_yaw, RingYaw::relative);
  EXPECT_EQ(q.driver_azimuth, 0.0);
  EXPECT_SI(q.ring_mass, 52.32 * g);
  EXPECT_SI3(q.ring_inertia, 9.462 * uI, 19.117 * uI, 9.793 * uI);
  const BladeDescription<double>& b = q.blade;
  EXPECT_SI3(b.feathering_axis, 0, 0, 1);
  EXPECT_SI3(b.horn, 30 * mm, 0, 0);       // L_R
  EXPECT_SI3(b.ring_ball, 30 * mm, 0, 0);  // r_R
  EXPECT_SI(b.link, 60 * mm);              // l_ED
  EXPECT_EQ(b.link_mass, 0.0);
  EXPECT_SI(b.grip_mass, 85.56 * g);
  EXPECT_SI3(b.grip_com, 1.68 * mm, 0, 54.74 * mm);
  EXPECT_SI3(b.grip_inertia, 23.282 * uI, 26.780 * uI, 6.316 * uI);
  EXPECT_EQ(b.blade_mass, 0.0);  // not in Table 1, default 0
  EXPECT_TRUE(b.blade_com.isZero());
  EXPECT_SI3(b.blade_inertia, 793.943 * uI, 794.929 * uI, 1.048 * uI);
  EXPECT_SI(p.gravity, 9.81);
  EXPECT_TRUE(p.has_mass_data);
  // table1() and table1_params() are the default-constructed value, and the
  // float description is the same data rounded once.
  const Params t = Params::table1(), u = table1_params<double>();
  EXPECT_EQ(t.servo[2].pivot, p.servo[2].pivot);
  EXPECT_EQ(u.rotor.blade.grip_com, p.rotor.blade.grip_com);
  const BasicParams<float> f{};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(f.servo[i].pivot, p.servo[i].pivot.cast<float>()) << i;
    EXPECT_EQ(f.servo[i].ball, p.servo[i].ball.cast<float>()) << i;
  }
  EXPECT_EQ(f.rotor.blade.link, float(p.rotor.blade.link));
}

TEST(Params, EnumNamesAreEachOthersInverse) {
  // The names every edge spells: typed here, not taken from the tables.
  EXPECT_STREQ(to_string(Closure::exact), "exact");
  EXPECT_STREQ(to_string(Closure::paper), "paper");
  EXPECT_STREQ(to_string(RingYaw::relative), "relative");
  EXPECT_STREQ(to_string(RingYaw::driver), "driver");
  for (Closure c : {Closure::exact, Closure::paper}) {
    Closure back = c == Closure::exact ? Closure::paper : Closure::exact;
    EXPECT_TRUE(from_string(to_string(c), back));
    EXPECT_EQ(back, c);
  }
  for (RingYaw y : {RingYaw::relative, RingYaw::driver}) {
    RingYaw back = y == RingYaw::relative ? RingYaw::driver : RingYaw::relative;
    EXPECT_TRUE(from_string(to_string(y), back));
    EXPECT_EQ(back, y);
  }
  // Anything else is refused and leaves the value alone.
  for (const char* bad : {"", "Exact", "exact ", "planar", "relative"}) {
    Closure c = Closure::paper;
    EXPECT_FALSE(from_string(bad, c)) << bad;
    EXPECT_EQ(c, Closure::paper);
  }
  for (const char* bad : {"", "Driver", "fixed", "paper"}) {
    RingYaw y = RingYaw::driver;
    EXPECT_FALSE(from_string(bad, y)) << bad;
    EXPECT_EQ(y, RingYaw::driver);
  }
  // The paper closure places the ring relative whatever the description says.
  EXPECT_EQ(placed_ring_yaw(Closure::paper, RingYaw::driver), RingYaw::relative);
  EXPECT_EQ(placed_ring_yaw(Closure::exact, RingYaw::driver), RingYaw::driver);
  EXPECT_EQ(placed_ring_yaw(Closure::exact, RingYaw::relative), RingYaw::relative);
}

TEST(Params, Table1Validates) {
  const auto issues = validate(Params{});
  EXPECT_TRUE(issues.empty()) << list(issues);
  EXPECT_TRUE(Model<double>(Params{}).valid);
  EXPECT_TRUE(Model<float>(Params{}).valid);
  EXPECT_TRUE(Model<double>().valid);
  EXPECT_TRUE(Model<double>().cast<float>().valid);
  // The reference angles of Table 1 are zero (every rod vertical at phi = 0),
  // to a few ulp of the closed form.
  const Model<double> m;
  EXPECT_LE(m.phi_ref.phi.cwiseAbs().maxCoeff(), 4.5e-16);
  EXPECT_TRUE(m.rotor.paper_topology);
  EXPECT_TRUE(m.rotor.separable);
}

TEST(Params, RejectsNonPositiveOrNonFiniteLength) {
  struct F {
    const char* key;
    std::function<double&(Params&)> ref;
  };
  const F fields[] = {
      {"plate.height", [](Params& p) -> double& { return p.plate.height; }},
      {"servo[1].rod", [](Params& p) -> double& { return p.servo[0].rod; }},
      {"servo[3].rod", [](Params& p) -> double& { return p.servo[2].rod; }},
      {"rotor.hub_height", [](Params& p) -> double& { return p.rotor.hub_height; }},
      {"rotor.blade.link", [](Params& p) -> double& { return p.rotor.blade.link; }},
  };
  for (const F& f : fields)
    for (double bad : {0.0, -0.0, -25e-3, -1e-300, kNaN, kInf, -kInf}) {
      Params p;
      f.ref(p) = bad;
      expect_rejected(p, f.key, std::string(f.key) + " = " + std::to_string(bad), float(bad) != 0.0f);
    }
}

TEST(Params, RejectsNonFiniteVectorsAndAngles) {
  struct F {
    const char* key;
    std::function<Vec3<double>&(Params&)> ref;
  };
  const F fields[] = {
      {"servo[1].pivot", [](Params& p) -> Vec3<double>& { return p.servo[0].pivot; }},
      {"servo[2].axis", [](Params& p) -> Vec3<double>& { return p.servo[1].axis; }},
      {"servo[3].arm", [](Params& p) -> Vec3<double>& { return p.servo[2].arm; }},
      {"servo[2].ball", [](Params& p) -> Vec3<double>& { return p.servo[1].ball; }},
      {"servo[1].com", [](Params& p) -> Vec3<double>& { return p.servo[0].com; }},
      {"rotor.blade.feathering_axis", [](Params& p) -> Vec3<double>& { return p.rotor.blade.feathering_axis; }},
      {"rotor.blade.horn", [](Params& p) -> Vec3<double>& { return p.rotor.blade.horn; }},
      {"rotor.blade.ring_ball", [](Params& p) -> Vec3<double>& { return p.rotor.blade.ring_ball; }},
      {"rotor.blade.grip_com", [](Params& p) -> Vec3<double>& { return p.rotor.blade.grip_com; }},
      {"rotor.blade.blade_com", [](Params& p) -> Vec3<double>& { return p.rotor.blade.blade_com; }},
  };
  for (const F& f : fields)
    for (int j = 0; j < 3; ++j)
      for (double bad : {kNaN, kInf}) {
        Params p;
        f.ref(p)[j] = bad;
        // Named with the element: "servo[1].pivot[0]".
        expect_rejected(p, std::string(f.key) + "[" + std::to_string(j) + "]", std::string(f.key) + " element");
      }
  for (double bad : {kNaN, -kInf}) {
    Params p;
    p.plate.guide_azimuth = bad;
    expect_rejected(p, "plate.guide_azimuth", "guide azimuth");
    p = Params{};
    p.rotor.driver_azimuth = bad;
    expect_rejected(p, "rotor.driver_azimuth", "driver azimuth");
    p = Params{};
    p.servo[1].travel_max = bad;
    expect_rejected(p, "servo[2].travel", "travel");
    p = Params{};
    p.gravity = bad;
    expect_rejected(p, "gravity", "gravity");
  }
  Params p;
  p.gravity = -9.81;
  expect_rejected(p, "gravity", "negative gravity");
  p.gravity = 0;  // allowed (no gravity)
  expect_accepted(p, "zero gravity");
}

TEST(Params, RejectsAxesThatAreNotUnitAndLeversAlongTheirAxes) {
  {
    Params p;
    p.servo[1].axis = {0, 0, -2};
    expect_rejected(p, "servo[2].axis", "axis of length 2");
    p.servo[1].axis = {0, 0, -(1 + 1e-6)};
    expect_rejected(p, "servo[2].axis", "axis of length 1 + 1e-6", false);  // float's tolerance: 2e-6
    p.servo[1].axis = {0, 0, -(1 + 1e-11)};  // within the 1e-9 tolerance: normalised
    expect_accepted(p, "axis of length 1 + 1e-11");
  }
  {
    Params p;
    p.servo[0].arm = {0, 0, 0.025};  // along its own axis: it cannot swing
    expect_rejected(p, "servo[1].arm", "arm along the axis");
    p.servo[0].arm = {0, 0, 0};
    expect_rejected(p, "servo[1].arm", "zero arm");
  }
  {
    Params p;
    p.rotor.blade.feathering_axis = {0, 0, 0.5};
    expect_rejected(p, "rotor.blade.feathering_axis", "feathering axis of length 0.5");
    p = Params{};
    p.rotor.blade.horn = {0, 0, 0.03};  // along the feathering axis
    expect_rejected(p, "rotor.blade.horn", "horn along the feathering axis");
  }
}

TEST(Params, RejectsCountsOutOfRange) {
  for (int n : {0, 2, 5, -1, 100}) {
    Params p;
    p.servo_count = n;
    expect_rejected(p, "servo", "servo_count " + std::to_string(n));
  }
  for (int nb : {0, 9, -2}) {
    Params p;
    p.rotor.blades = nb;
    expect_rejected(p, "rotor.blades", "blades " + std::to_string(nb));
  }
  for (int nb = 1; nb <= 8; ++nb) {
    Params p;
    p.rotor.blades = nb;
    expect_accepted(p, "blades " + std::to_string(nb));
  }
  Params p;
  p.rotor.ring_yaw = RingYaw(7);
  expect_rejected(p, "rotor.ring_yaw", "ring_yaw 7");
}

TEST(Params, RodsMustReachAtTheDesignPose) {
  // A rod that cannot span the distance from its plate ball to its arm's
  // circle at the design pose is refused with the signed mismatch (> 0 too
  // long), computed here by brute force over the circle (support/mechanism.hpp).
  const test::Mechanism ref;
  for (double rod : {0.030, 0.095, 0.2}) {
    Params p;
    p.servo[1].rod = rod;
    expect_rejected(p, "servo[2].rod", "rod " + std::to_string(rod));
    const test::Range d = test::range_over_circle([&](double f) { return (ref.B(1, 0, 0, 0) - ref.C(1, f)).norm(); });
    ParamIssues issues;
    Model<double> m{ModelNoInit{}};
    const Status<double> st = build_model(p, m, &issues);
    EXPECT_EQ(st.error, Error::invalid_model);
    EXPECT_EQ(st.index, 1 + int(ParamKey::servo_rod));
    ASSERT_EQ(issues.count, 1);
    EXPECT_EQ(issues.issue[0].problem, ParamProblem::unreachable);
    EXPECT_EQ(issues.issue[0].index, 2);
    EXPECT_NEAR(issues.issue[0].amount, test::mismatch(rod, d), 1e-16) << "rod " << rod;
  }
  // The pitch link: its horn circle (radius 30 mm about the hub) is between
  // sqrt(30^2 + 60^2) -+ 30 mm from the ring ball.
  for (double link : {0.030, 0.1}) {
    Params p;
    p.rotor.blade.link = link;
    expect_rejected(p, "rotor.blade.link", "link " + std::to_string(link));
    ParamIssues issues;
    Model<double> m{ModelNoInit{}};
    build_model(p, m, &issues);
    ASSERT_EQ(issues.count, 1);
    const double c = std::hypot(30e-3, 60e-3);
    EXPECT_NEAR(issues.issue[0].amount, link > c ? link - (c + 30e-3) : link - (c - 30e-3), 1e-16);
  }
}

TEST(Params, RodsOfOtherLengthsGiveNonZeroReferenceAngles) {
  // docs/model.md section 2.7: a pushrod that is not exactly the right length tilts or
  // shifts the plate at phi = 0; the working solution at the design pose is
  // then phi_ref != 0, the one of smaller |phi| (checked against this test's
  // own root search). Same for the pitch link's design pitch.
  test::Sweep s(301);
  for (int i = 0; i < 40; ++i) {
    Params p;
    for (int k = 0; k < 3; ++k) p.servo[k].rod = 60e-3 + s.uniform(-3e-3, 3e-3);
    p.rotor.blade.link = 60e-3 + s.uniform(-2e-3, 2e-3);
    expect_accepted(p, s.note(i));
    const Model<double> m(p);
    const test::Mechanism ref(p);
    ASSERT_TRUE(ref.ok) << s.note(i);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(m.phi_ref[k], ref.phi_ref[k], 1e-13) << "servo " << k + 1 << " " << s.note(i);
      EXPECT_GT(std::abs(m.phi_ref[k]), 1e-4) << s.note(i);
    }
    double theta = 0;
    ASSERT_TRUE(level_pitch(m, 0.0, theta).ok()) << s.note(i);
    EXPECT_NEAR(theta, ref.theta_ref, 1e-13) << s.note(i);
  }
}

TEST(Params, TravelMustContainTheReferenceAngleStrictly) {
  Params p;
  p.servo[1].travel_min = 0.1;  // phi_ref = 0 lies below it
  expect_rejected(p, "servo[2].travel", "travel [0.1, 1.05]");
  p.servo[1].travel_min = 0.0;  // on its edge: not strictly inside
  expect_rejected(p, "servo[2].travel", "travel [0, 1.05]");
  p.servo[1].travel_min = 0.5;
  p.servo[1].travel_max = 0.4;  // min > max
  expect_rejected(p, "servo[2].travel", "travel [0.5, 0.4]");
  p.servo[1].travel_min = -1e-3;
  p.servo[1].travel_max = 1e-3;
  expect_accepted(p, "travel [-1e-3, 1e-3]");
  // A rod 1 mm long shifts phi_ref by about 1 mm / L = 0.04 rad: a travel of +-1e-3 no longer contains it.
  p.servo[1].rod = 61e-3;
  expect_rejected(p, "servo[2].travel", "phi_ref outside a narrow travel");
}

TEST(Params, RejectsNegativeMass) {
  struct F {
    const char* key;
    std::function<double&(Params&)> ref;
  };
  const F fields[] = {
      {"servo[1].mass", [](Params& p) -> double& { return p.servo[0].mass; }},
      {"servo[2].inertia", [](Params& p) -> double& { return p.servo[1].inertia; }},
      {"servo[3].rod_mass", [](Params& p) -> double& { return p.servo[2].rod_mass; }},
      {"plate.mass", [](Params& p) -> double& { return p.plate.mass; }},
      {"rotor.ring_mass", [](Params& p) -> double& { return p.rotor.ring_mass; }},
      {"rotor.blade.grip_mass", [](Params& p) -> double& { return p.rotor.blade.grip_mass; }},
      {"rotor.blade.blade_mass", [](Params& p) -> double& { return p.rotor.blade.blade_mass; }},
      {"rotor.blade.link_mass", [](Params& p) -> double& { return p.rotor.blade.link_mass; }},
  };
  for (const F& f : fields) {
    for (double bad : {-1e-3, -1e-300, kNaN, -kInf}) {
      Params p;
      f.ref(p) = bad;
      expect_rejected(p, f.key, std::string(f.key) + " = " + std::to_string(bad), float(bad) != 0.0f);
    }
    Params p;  // zero mass is allowed (a neglected body)
    f.ref(p) = 0.0;
    expect_accepted(p, f.key);
  }
}

TEST(Params, RejectsImpossibleInertia) {
  struct F {
    const char* key;
    std::function<Vec3<double>&(Params&)> ref;
  };
  const F bodies[] = {
      {"plate.inertia", [](Params& p) -> Vec3<double>& { return p.plate.inertia; }},
      {"rotor.ring_inertia", [](Params& p) -> Vec3<double>& { return p.rotor.ring_inertia; }},
      {"rotor.blade.grip_inertia", [](Params& p) -> Vec3<double>& { return p.rotor.blade.grip_inertia; }},
      {"rotor.blade.blade_inertia", [](Params& p) -> Vec3<double>& { return p.rotor.blade.blade_inertia; }},
  };
  for (const F& b : bodies) {
    const std::string n = b.key;
    auto with = [&](double xx, double yy, double zz) {
      Params p;
      b.ref(p) = Vec3<double>(xx, yy, zz);
      return p;
    };
    // Not positive (one moment zero or negative while the others are not all zero),
    // named with the element.
    expect_rejected(with(-1e-6, 2e-6, 2e-6), n + "[0]", n + " xx < 0");
    expect_rejected(with(1e-6, 0.0, 1e-6), n + "[1]", n + " yy = 0");
    expect_rejected(with(1e-6, 1e-6, -1e-9), n + "[2]", n + " zz < 0");
    expect_rejected(with(kNaN, 1e-6, 1e-6), n + "[0]", n + " xx NaN");
    expect_rejected(with(1e-6, kInf, 1e-6), n + "[1]", n + " yy inf");
    // Triangle inequality: I_a + I_b >= I_c for every c, with a relative
    // slack of 1e-6 for data-sheet rounding.
    expect_rejected(with(3e-6, 1e-6, 1e-6), n + "[0]", n + " xx > yy + zz");
    expect_rejected(with(1e-6, 2.1e-6, 1e-6), n + "[1]", n + " yy > xx + zz");
    expect_rejected(with(1e-6, 1e-6, 2.00001e-6), n + "[2]", n + " zz > xx + yy by 5e-6 relative");
    // Accepted: all zero (no rotational inertia), the equality (a thin lamina),
    // a moment within the slack, and an ordinary body.
    for (const Params& ok : {with(0, 0, 0), with(1e-6, 1e-6, 2e-6), with(1e-6, 1e-6, 2e-6 * (1 + 5e-7)),
                             with(5e-6, 4e-6, 3e-6)})
      expect_accepted(ok, n);
  }
}

TEST(Params, InvalidModelMakesEveryCallFail) {
  auto check = [](auto zero) {
    using T = decltype(zero);
    Params bad;
    bad.servo[0].rod = 0.2;  // does not reach
    const Model<T> m(bad);
    ASSERT_FALSE(m.valid);
    const Model<T> good;  // to build loops for the loop-taking overloads
    const PlatePose<T> x{T(1e-3), T(0.05), T(-0.02)};
    const PoseTrig<T> xt = test::trig_of(x);
    ServoAngles<T> phi;
    phi.phi << T(0.1), T(-0.05), T(0.02), T(0);
    const Vec3<T> xd(T(0.01), T(0.5), T(-0.3));
    auto expect_invalid = [](Status<T> s, const char* what) {
      EXPECT_EQ(s.error, Error::invalid_model) << what << " returned " << s;
    };
    ServoAngles<T> phi_out;
    expect_invalid(servo_angles(m, x, phi_out), "servo_angles(pose)");
    expect_invalid(servo_angles(m, xt, phi_out), "servo_angles(trig)");
    ServoJacobian<T> J;
    expect_invalid(servo_jacobian(m, x, phi, J), "servo_jacobian");
    ServoVector<T> xi;
    expect_invalid(servo_bias(m, x, phi, xd, xi), "servo_bias");
    BladePitch<T> tb;
    RotorJacobian<T> JR;
    BladeVector<T> xiR;
    for (Closure v : {Closure::exact, Closure::paper}) {
      expect_invalid(blade_pitch(m, x, T(0.3), v, tb), "blade_pitch(pose)");
      expect_invalid(blade_pitch(m, xt, std::cos(T(0.3)), std::sin(T(0.3)), v, tb), "blade_pitch(trig)");
      expect_invalid(rotor_jacobian(m, x, T(0.3), v, JR), "rotor_jacobian");
      expect_invalid(rotor_bias(m, x, T(0.3), v, xd, T(15.7), xiR), "rotor_bias");
      // The overload that takes the model and loops already evaluated (by a
      // valid model) must still refuse an invalid model.
      RotorLoops<T> L;
      ASSERT_TRUE(blade_pitch(good, xt, std::cos(T(0.3)), std::sin(T(0.3)), v, tb, &L).ok());
      expect_invalid(rotor_bias(m, L, xd, T(15.7), xiR), "rotor_bias(loops)");
      PlatePose<T> pose;
      const PitchCommand<T> cmd{T(0.05), T(0.02), T(-0.03)};
      expect_invalid(plate_pose(m, cmd, v, pose), "plate_pose");
      expect_invalid(mix(m, cmd, v, phi_out), "mix");
      const HarmonicCommand<T> hc{T(0.05), T(0.02), T(-0.03)};
      expect_invalid(plate_pose(m, hc, v, pose), "plate_pose(harmonic)");
      expect_invalid(mix(m, hc, v, phi_out), "mix(harmonic)");
      InverseDynamics<T> id;
      expect_invalid(inverse_dynamics(m, MechanismState<T>{}, BladeMoments<T>{}, v, id), "inverse_dynamics");
      DependentMotion<T> dm;
      expect_invalid(dependent_motion(m, MechanismState<T>{}, v, dm), "dependent_motion");
    }
    T theta;
    expect_invalid(level_pitch(m, T(0), theta), "level_pitch");
    PlatePose<T> out;
    expect_invalid(track_pose(m, phi, x, out), "track_pose");
    expect_invalid(direct_kinematics(m, phi, out), "direct_kinematics");
    expect_invalid(follow_pose(m, phi, x, phi, out), "follow_pose");
    AssemblyModes<T> modes;
    expect_invalid(assembly_modes(m, phi, modes), "assembly_modes");
    // cast() keeps the flag.
    EXPECT_FALSE(m.template cast<double>().valid);
  };
  {
    SCOPED_TRACE("double");
    check(0.0);
  }
  {
    SCOPED_TRACE("float");
    check(0.0f);
  }
}

TEST(Params, KinematicOnlyDescriptionRefusesTheDynamicsOnly) {
  Params p;
  p.has_mass_data = false;
  const Model<double> m(p);
  ASSERT_TRUE(m.valid);
  ServoAngles<double> phi;
  EXPECT_TRUE(mix(m, PitchCommand<double>{0.05, 0.1, 0.0}, Closure::exact, phi).ok());
  InverseDynamics<double> r;
  EXPECT_EQ(inverse_dynamics(m, MechanismState<double>{}, BladeMoments<double>{}, Closure::exact, r).error,
            Error::no_mass_data);
  DependentMotion<double> d;
  EXPECT_TRUE(dependent_motion(m, MechanismState<double>{}, Closure::exact, d).ok());
}
