// Bench setup (analysis/bench_setup.hpp): after the computed rod and link
// changes the mechanism, rebuilt from the changed description, has its servos
// at 0 for a level plate at its design height with the requested collective
// (checked through the kinematics, not the setup's own formulas); the lengths
// against a hand-worked case; the pulses through the calibration and back.
#include <gtest/gtest.h>

#include <cmath>

#include "support/test_util.hpp"
#include "swashplate/analysis/bench_setup.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/io/params_file.hpp"
#include "swashplate/io/templates.hpp"

namespace swashplate {
namespace {

// A template with rods and links as a builder leaves them: each pushrod a
// little off, the pitch link too, a ring ball 0.3 mm out of place.
Params misadjusted(const char* name) {
  Params p;
  EXPECT_TRUE(mechanism_template(name, p)) << name;
  const double off[4] = {0.7e-3, -0.4e-3, 1.1e-3, -0.9e-3};
  for (int i = 0; i < p.servo_count; ++i) p.servo[i].rod += off[i];
  p.rotor.blade.link += 0.5e-3;
  p.rotor.blade.ring_ball[2] += 0.3e-3;
  return p;
}

TEST(BenchSetup, AfterTheChangesServoNeutralGivesALevelPlateAndTheCollective) {
  for (const char* name : {"table1", "h3-120", "h3-140", "h4-90", "h4-45"}) {
    const Params p = misadjusted(name);
    const Model<double> before(p);
    ASSERT_TRUE(before.valid) << name;
    EXPECT_GT(before.phi_ref.phi.cwiseAbs().maxCoeff(), 1e-3) << name << ": the misadjustment shows at neutral";
    BenchOptions o;
    o.collective = 4.5 * kDeg;
    BenchSetup s;
    ASSERT_TRUE(bench_setup(p, o, s)) << name;
    const Model<double> after(adjusted_params(p, s));
    ASSERT_TRUE(after.valid) << name;
    EXPECT_LT(after.phi_ref.phi.cwiseAbs().maxCoeff(), 1e-12) << name;
    // Servo neutral: the working mode at phi = 0 is the level plate at the design height.
    PlatePose<double> x;
    ASSERT_TRUE(direct_kinematics(after, ServoAngles<double>{}, x)) << name;
    EXPECT_LT(std::abs(x.h), 1e-13) << name;
    EXPECT_LT(std::abs(x.alpha), 1e-12) << name;
    EXPECT_LT(std::abs(x.beta), 1e-12) << name;
    if (p.servo_count == 4) {
      EXPECT_LT(binding(after, x, ServoAngles<double>{}), 1e-13) << name;
    }
    // Every blade at every azimuth has the collective.
    for (double azimuth : {0.0, 0.7, kPi / 2, 2.9, 4.4}) {
      BladePitch<double> b;
      ASSERT_TRUE(blade_pitch(after, x, azimuth, Closure::exact, b)) << name;
      for (int k = 0; k < p.rotor.blades; ++k) EXPECT_NEAR(b[k], o.collective, 1e-12) << name << " blade " << k + 1;
    }
    // Nothing else of the description changed: with the rods and the link
    // put back, every field (written out in full, 17 digits) is the original's.
    Params q = adjusted_params(p, s);
    for (int i = 0; i < p.servo_count; ++i) {
      EXPECT_NEAR(q.servo[i].rod - p.servo[i].rod, s.pushrod_change[i], 1e-15);
      q.servo[i].rod = p.servo[i].rod;
    }
    EXPECT_NEAR(q.rotor.blade.link - p.rotor.blade.link, s.link_change, 1e-15);
    q.rotor.blade.link = p.rotor.blade.link;
    EXPECT_EQ(params_to_toml(q, false), params_to_toml(p, false)) << name;
    EXPECT_EQ(Model<double>(q).phi_ref.phi, before.phi_ref.phi) << name;
  }
}

// Table 1 with servo 1's pushrod 1 mm long: 1 mm to take off; the link for a
// collective theta on the paper's head, |E - D| with E = Q + L_R (cos t, sin t, 0)
// and D = O' + (r_R, 0, 0): sqrt((L_R cos t - r_R)^2 + (H_R + L_R sin t)^2).
TEST(BenchSetup, HandWorkedLengthsAndTurns) {
  Params p;
  p.servo[0].rod += 1e-3;
  BenchOptions o;
  o.collective = 5 * kDeg;
  o.thread_pitch = 0.5e-3;
  BenchSetup s;
  ASSERT_TRUE(bench_setup(p, o, s));
  EXPECT_NEAR(s.pushrod_change[0], -1e-3, 1e-15);
  EXPECT_NEAR(s.pushrod_change[1], 0, 1e-15);
  EXPECT_NEAR(s.pushrod_change[2], 0, 1e-15);
  EXPECT_NEAR(s.pushrod_turns[0], -2.0, 1e-11);
  const double LR = 0.03, rR = 0.03, HR = 0.06, t = o.collective;
  const double link = std::hypot(LR * std::cos(t) - rR, HR + LR * std::sin(t));
  EXPECT_NEAR(s.link, link, 1e-15);
  EXPECT_NEAR(s.link_change, link - 0.06, 1e-15);
  EXPECT_NEAR(s.link_turns, (link - 0.06) / 0.5e-3, 1e-11);
  EXPECT_NEAR(s.collective_at_neutral, 0, 1e-15);
  EXPECT_LT(s.phi_ref[0], -0.01);  // the long rod needs the arm down at the design pose
}

TEST(BenchSetup, PulsesRoundTripThroughTheCalibration) {
  const Params p = misadjusted("h3-120");
  BenchOptions o;
  o.collective = 2 * kDeg;
  o.command = {3 * kDeg, 7 * kDeg, 1 * kDeg};
  o.calibration[0] = {1520, 600, false};
  o.calibration[1] = {1480, 550, true};
  o.calibration[2] = {1500, 700, true};
  BenchSetup s;
  ASSERT_TRUE(bench_setup(p, o, s));
  const Model<double> after(adjusted_params(p, s));
  ServoAngles<double> phi;
  ASSERT_TRUE(mix(after, o.command, Closure::exact, phi));
  ServoAngles<double> phi_described;
  ASSERT_TRUE(mix(Model<double>(p), o.command, Closure::exact, phi_described));
  ASSERT_TRUE(s.described_ok);
  // The angles deliver the command, seen through the forward kinematics (not
  // the mixer bench_setup itself calls): the level pitch at the plate's
  // height and blade 1's pitch at azimuths 0 and 90 degrees.
  {
    PlatePose<double> x;
    ASSERT_TRUE(direct_kinematics(after, s.phi_adjusted, x));
    BladePitch<double> b0, b90;
    ASSERT_TRUE(blade_pitch(after, x, 0.0, Closure::exact, b0));
    ASSERT_TRUE(blade_pitch(after, x, kPi / 2, Closure::exact, b90));
    double level = 0;
    ASSERT_TRUE(level_pitch(after, x.h, level));
    EXPECT_NEAR(level, o.command.collective, 1e-12);
    EXPECT_NEAR(b0[0], o.command.az0, 1e-12);
    EXPECT_NEAR(b90[0], o.command.az90, 1e-12);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.phi_adjusted[i], phi[i], 1e-14);
    EXPECT_NEAR(stacks::pulse_to_angle(o.calibration[std::size_t(i)], s.pulse_adjusted[i]), phi[i], 1e-13);
    EXPECT_NEAR(stacks::pulse_to_angle(o.calibration[std::size_t(i)], s.pulse_described[i]), phi_described[i], 1e-13);
    EXPECT_NEAR(stacks::pulse_to_angle(o.calibration[std::size_t(i)], s.phi_ref_pulse[i]), s.phi_ref[i], 1e-13);
  }
  // By hand for servo 2 (reversed): pulse = centre - phi us_per_rad.
  EXPECT_NEAR(s.pulse_adjusted[1], 1480 - phi[1] * 550, 1e-10);
  // The harmonic command gives the same angles as ik's harmonic mixer.
  o.harmonic = true;
  o.harmonic_command = {3 * kDeg, 2 * kDeg, -1.5 * kDeg};
  ASSERT_TRUE(bench_setup(p, o, s));
  ASSERT_TRUE(mix(after, o.harmonic_command, Closure::exact, phi));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s.phi_adjusted[i], phi[i], 1e-14);
  BladePitch<double> b;
  PlatePose<double> x;
  ASSERT_TRUE(direct_kinematics(after, phi, x));
  ASSERT_TRUE(blade_pitch(after, x, 0.0, Closure::exact, b));
  EXPECT_NEAR(s.command.az0, b[0], 1e-12);
}

TEST(BenchSetup, Refusals) {
  const Params p;
  BenchSetup s;
  BenchOptions o;
  o.thread_pitch = -1e-3;
  EXPECT_EQ(bench_setup(p, o, s).error, Error::invalid_argument);
  o = BenchOptions{};
  o.collective = std::nan("");
  EXPECT_EQ(bench_setup(p, o, s).error, Error::non_finite_input);
  o = BenchOptions{};
  o.calibration[2].us_per_rad = 0;
  EXPECT_EQ(bench_setup(p, o, s).error, Error::invalid_argument);
  // Beyond the horn's dead point the working branch is another pitch.
  o = BenchOptions{};
  o.collective = 100 * kDeg;
  const Status<double> st = bench_setup(p, o, s);
  EXPECT_FALSE(st.ok());
  // The described mechanism that cannot reach the command still gets its setup.
  o = BenchOptions{};
  Params q = p;
  q.servo[0].travel_max = 0.02;
  q.servo[0].travel_min = -0.02;
  o.command = {0, 8 * kDeg, 0};
  ASSERT_TRUE(bench_setup(q, o, s).error == Error::servo_travel_exceeded);
}

}  // namespace
}  // namespace swashplate
