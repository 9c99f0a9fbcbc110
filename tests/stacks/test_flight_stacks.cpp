// The flight stacks' mixing laws (stacks/*.hpp) against values
// worked by hand from the stacks' formulas (docs/flight_stacks.md), their
// linearisations against the closed forms, the limits at and beyond their
// boundaries, and the parameter printers and parsers by exact round trips.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "support/alloc_counter.hpp"
#include "swashplate/stacks/registry.hpp"

namespace swashplate::stacks {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kTight = 1e-12;  // exact arithmetic on O(1) values
constexpr double kUs = 1e-9;      // pulses (O(1500) us)

// The plate tilt a set of servo commands makes, if each command is a ball
// height: least squares of d_i = h + alpha cos psi_i + beta sin psi_i
// (docs/model.md section 2.2: the height at azimuth psi of a plate tilted by (alpha, beta)).
struct Tilt {
  double heave, alpha, beta, residual;
};
Tilt fit_tilt(const ServoLayout& l, const PerServo<double>& d) {
  Eigen::MatrixXd A(l.count, 3);
  Eigen::VectorXd b(l.count);
  for (int i = 0; i < l.count; ++i) {
    A(i, 0) = 1.0;
    A(i, 1) = std::cos(l.azimuth[i]);
    A(i, 2) = std::sin(l.azimuth[i]);
    b(i) = d[i];
  }
  const Eigen::Vector3d x = A.colPivHouseholderQr().solve(b);
  return {x(0), x(1), x(2), (A * x - b).norm()};
}

bool throws_with(const std::function<void()>& f, const std::string& text) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return std::string(e.what()).find(text) != std::string::npos;
  }
  return false;
}

// ====================================================================== calibration

TEST(FlightStackCalibration, HandValuesAndRoundTrip) {
  // centre 1520 us, 600 us/rad: 0.1 rad -> 1520 + 60 = 1580 us; reversed -> 1460 us.
  ServoCalibration c{1520.0, 600.0, false};
  EXPECT_NEAR(angle_to_pulse(c, 0.1), 1580.0, kUs);
  EXPECT_NEAR(pulse_to_angle(c, 1580.0), 0.1, kTight);
  c.reversed = true;
  EXPECT_NEAR(angle_to_pulse(c, 0.1), 1460.0, kUs);
  EXPECT_NEAR(pulse_to_angle(c, 1460.0), 0.1, kTight);
  // Both directions, both senses, over the travel.
  for (bool rev : {false, true})
    for (double a = -1.0; a <= 1.0; a += 0.125) {
      const ServoCalibration k{1488.0, 731.5, rev};
      EXPECT_NEAR(pulse_to_angle(k, angle_to_pulse(k, a)), a, kTight);
      const double pulse = 1000.0 + 1000.0 * (a + 1.0) / 2.0;
      EXPECT_NEAR(angle_to_pulse(k, pulse_to_angle(k, pulse)), pulse, kUs);
    }
  // The default: 500 us per 50 deg.
  EXPECT_NEAR(pulse_to_angle(ServoCalibration{}, 2000.0), 50.0 * kDeg, kTight);
}

// ====================================================================== linearisations

// Angles folded into [0, 360): a value a rounding below 0 is 0, not 360.
TEST(FlightStackAngles, WrapTo360) {
  EXPECT_EQ(wrap_360(0.0), 0.0);
  EXPECT_EQ(wrap_360(-90.0), 270.0);
  EXPECT_EQ(wrap_360(725.0), 5.0);
  EXPECT_EQ(wrap_360(-360.0), 0.0);
  EXPECT_EQ(wrap_360(-1e-14), 0.0);  // fmod gives -1e-14, + 360 rounds to 360
  EXPECT_EQ(wrap_360(360.0), 0.0);
  EXPECT_LT(wrap_360(-1e-12), 360.0);
}

TEST(FlightStackLinearisation, ClosedFormAndInverse) {
  // out = asin(sin(theta) u)/theta: sin(theta out) = sin(theta) u exactly.
  for (double theta_deg : {30.0, 50.0, 60.0})
    for (double u = -1.0; u <= 1.0; u += 0.0625) {
      const double t = theta_deg * kDeg;
      const double out = arm_linearisation(u, t);
      EXPECT_NEAR(std::sin(t * out), std::sin(t) * u, kTight);
      EXPECT_LE(std::fabs(out), 1.0 + kTight);
    }
  // Hand: theta = 50 deg, u = 0.5: asin(0.76604444 0.5)/0.87266463 = 0.4504202424.
  EXPECT_NEAR(arm_linearisation(0.5, 50.0 * kDeg), 0.45042024236222, 1e-12);
  // Ends and clamping: u = +-1 -> +-1; |u| > 1 is clamped; theta <= 0 is off.
  EXPECT_NEAR(arm_linearisation(1.0, 50.0 * kDeg), 1.0, kTight);
  EXPECT_NEAR(arm_linearisation(-1.7, 50.0 * kDeg), -1.0, kTight);
  EXPECT_EQ(arm_linearisation(0.3, 0.0), 0.3);
}

TEST(FlightStackLinearisation, ArduPilotLinearServoIsTheFiftyDegreeLaw) {
  // H_SW_LIN_SVO: asin(0.766044 n) 1.145916 with the firmware's rounded
  // constants; against the exact 50 deg law the difference is below 1e-6.
  ardupilot::Params p;
  p.linear_servo = true;
  for (double c = 0.0; c <= 1.0; c += 0.125) {
    const auto lin = ardupilot::mix(p, {0.0, 0.0, c});
    ardupilot::Params q = p;
    q.linear_servo = false;
    const auto raw = ardupilot::mix(q, {0.0, 0.0, c});
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(lin.normalised[i], std::asin(0.766044 * raw.normalised[i]) * 1.145916, kTight);
      EXPECT_NEAR(lin.normalised[i], arm_linearisation(raw.normalised[i], 50.0 * kDeg), 1e-6);
    }
  }
  // Hand: c = 1 -> cs = 0.75 -> n = 0.5 -> asin(0.383022) 1.145916 = 0.450420129.
  EXPECT_NEAR(ardupilot::mix(p, {0.0, 0.0, 1.0}).normalised[0], 0.4504201285676, 1e-12);
}

TEST(FlightStackLinearisation, RotorflightGeometryCorrection) {
  // asin(clamp(0.7660444431 x, -1, 1)) 1.14591559026: x = 0.5 -> 0.4504202423.
  EXPECT_NEAR(rotorflight::geometry_correction(0.5), 0.4504202423498, 1e-12);
  for (double x = -1.0; x <= 1.0; x += 0.0625)
    EXPECT_NEAR(rotorflight::geometry_correction(x), arm_linearisation(x, 50.0 * kDeg), 2e-10);
  // The clamp is on the height, not on x: x = 1.5 -> asin(1) 1.1459 = 1.8.
  EXPECT_NEAR(rotorflight::geometry_correction(1.5), 0.5 * kPi * 1.14591559026, kTight);
  EXPECT_NEAR(rotorflight::geometry_correction(1.2), std::asin(0.7660444431 * 1.2) * 1.14591559026, kTight);
  // The firmware's polynomial arcsine stays within A&S 4.4.45's 6.8e-5 rad.
  for (double x = -1.0; x <= 1.0; x += 1.0 / 64)
    EXPECT_NEAR(rotorflight::asin_approx(x), std::asin(x), 6.8e-5) << x;
}

// ====================================================================== ArduPilot

// Defaults: H3_120, H_COL_MIN 1250, H_COL_MAX 1750, H_CYC_MAX 2500, trims 1500.
TEST(FlightStackArduPilot, H3_120PureCollective) {
  // cs = c 0.5 + 0.25; n = 2 cs - 1; pulse = 1500 + 500 n:
  // c = 0 -> 1250, c = 0.5 -> 1500, c = 1 -> 1750, on every servo.
  const ardupilot::Params p;
  const double expected[] = {1250.0, 1500.0, 1750.0};
  int k = 0;
  for (double c : {0.0, 0.5, 1.0}) {
    const auto o = ardupilot::mix(p, {0.0, 0.0, c});
    ASSERT_EQ(o.count, 3);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(o.pulse_us[i], expected[k], kUs);
      EXPECT_EQ(o.pulse_firmware_us[i], static_cast<int>(expected[k]));
    }
    ++k;
  }
  // The input collective is clamped to [0, 1].
  EXPECT_NEAR(ardupilot::mix(p, {0.0, 0.0, 1.4}).pulse_us[0], 1750.0, kUs);
  EXPECT_NEAR(ardupilot::mix(p, {0.0, 0.0, -0.2}).pulse_us[0], 1250.0, kUs);
}

TEST(FlightStackArduPilot, H3_120PurePitchAndPureRoll) {
  const ardupilot::Params p;
  // Pitch 0.5 (|.| < 2500/4500): servo 1 at -60 deg: 0.45 cos(-60) 0.5 = 0.1125,
  // n = 2 (0.1125 + 0.5) - 1 = 0.225 -> 1612.5 us; servo 2 (60 deg) the same;
  // servo 3 (180 deg): -0.225 -> n = -0.45 -> 1275 us.
  auto o = ardupilot::mix(p, {0.0, 0.5, 0.5});
  EXPECT_NEAR(o.pulse_us[0], 1612.5, kUs);
  EXPECT_NEAR(o.pulse_us[1], 1612.5, kUs);
  EXPECT_NEAR(o.pulse_us[2], 1275.0, kUs);
  EXPECT_FALSE(o.cyclic_limited);
  // Roll 0.5: servo 1: 0.45 cos(-60 + 90) 0.5 = 0.19486, n = 0.38971 -> 1694.856 us;
  // servo 2: cos(150) -> 1305.144 us; servo 3: cos(270) = 0 -> 1500 us.
  o = ardupilot::mix(p, {0.5, 0.0, 0.5});
  EXPECT_NEAR(o.pulse_us[0], 1500.0 + 450.0 * 0.5 * std::cos(30.0 * kDeg), kUs);
  EXPECT_NEAR(o.pulse_us[0], 1694.8557158515, 1e-9);
  EXPECT_NEAR(o.pulse_us[1], 1305.1442841485, 1e-9);
  EXPECT_NEAR(o.pulse_us[2], 1500.0, kUs);
  // The firmware truncates 1694.8557 to 1694.
  EXPECT_EQ(o.pulse_firmware_us[0], 1694);
  EXPECT_EQ(o.pulse_firmware_us[1], 1305);
}

TEST(FlightStackArduPilot, PhaseAngleTurnsTheTiltClockwise) {
  // H_SW_PHANG 30, pitch 0.5: servo 1: 0.45 cos(-60 - 30) = 0 -> 1500 us;
  // servo 2: 0.45 cos(60 - 30) 0.5 = 0.19486 -> 1694.856 us; servo 3:
  // cos(150) -> 1305.144 us.
  ardupilot::Params p;
  p.phase_angle_deg = 30.0;
  const auto o = ardupilot::mix(p, {0.0, 0.5, 0.5});
  EXPECT_NEAR(o.pulse_us[0], 1500.0, kUs);
  EXPECT_NEAR(o.pulse_us[1], 1694.8557158515, 1e-9);
  EXPECT_NEAR(o.pulse_us[2], 1305.1442841485, 1e-9);
  // As a tilt: the nose-up command's high point moves from psi = 0 to
  // psi = -30 deg (clockwise seen from above, toward the right).
  const Tilt t = fit_tilt(ardupilot::layout(p), o.mixed);
  EXPECT_NEAR(std::atan2(t.beta, t.alpha), -30.0 * kDeg, kTight);
  // Used clamped to +-30: 45 acts as 30.
  p.phase_angle_deg = 45.0;
  EXPECT_NEAR(ardupilot::mix(p, {0.0, 0.5, 0.5}).pulse_us[1], 1694.8557158515, 1e-9);
  // Roll turns the same way: roll 0.5 with H_SW_PHANG 30: servo 1:
  // 0.45 cos(-60 + 90 - 30) 0.5 = 0.225 -> 1725 us; servos 2 and 3:
  // 0.45 cos(120) 0.5 = 0.45 cos(240) 0.5 = -0.1125 -> 1387.5 us.
  p.phase_angle_deg = 30.0;
  const auto r = ardupilot::mix(p, {0.5, 0.0, 0.5});
  EXPECT_NEAR(r.pulse_us[0], 1725.0, kUs);
  EXPECT_NEAR(r.pulse_us[1], 1387.5, kUs);
  EXPECT_NEAR(r.pulse_us[2], 1387.5, kUs);
  ardupilot::Params q;
  const Tilt r0 = fit_tilt(ardupilot::layout(q), ardupilot::mix(q, {0.5, 0.0, 0.5}).mixed);
  const Tilt r30 = fit_tilt(ardupilot::layout(p), r.mixed);
  EXPECT_NEAR(std::remainder(std::atan2(r30.beta, r30.alpha) - std::atan2(r0.beta, r0.alpha), 2 * kPi), -30.0 * kDeg,
              kTight);
}

TEST(FlightStackArduPilot, CyclicCircleAtAndBeyondItsEdge) {
  const ardupilot::Params p;  // radius 2500/4500 = 0.5556
  const double R = 2500.0 / 4500.0;
  // On the circle: untouched.
  auto o = ardupilot::mix(p, {R * 0.6, R * 0.8, 0.5});
  EXPECT_FALSE(o.cyclic_limited);
  EXPECT_NEAR(o.roll, R * 0.6, kTight);
  EXPECT_NEAR(o.pitch, R * 0.8, kTight);
  // Beyond: r = p = 0.5, |.| = 0.7071 -> both scaled to R/sqrt(2) = 0.392837.
  o = ardupilot::mix(p, {0.5, 0.5, 0.5});
  EXPECT_TRUE(o.cyclic_limited);
  EXPECT_NEAR(o.roll, 0.3928371006592, 1e-12);
  EXPECT_NEAR(o.pitch, 0.3928371006592, 1e-12);
  EXPECT_NEAR(std::hypot(o.roll, o.pitch), R, kTight);
  // H_CYC_MAX 4500 lets |(r, p)| = 1 through.
  ardupilot::Params q;
  q.cyclic_max = 4500.0;
  o = ardupilot::mix(q, {0.0, 1.0, 0.5});
  EXPECT_FALSE(o.cyclic_limited);
  EXPECT_NEAR(o.pulse_us[2], 1050.0, kUs);  // 0.45 * -1 -> n = -0.9 -> 1050 us
}

TEST(FlightStackArduPilot, FactorsOfEveryType) {
  const double s = 0.45;
  ardupilot::Params p;
  // H3_140: sqrt(2) at +-45 deg = the 1:1 mix (roll, pitch) = 0.45 (1, 1), (-1, 1), (0, -1).
  p.swash_type = ardupilot::SwashType::h3_140;
  auto f = ardupilot::factors(p);
  ASSERT_EQ(f.count, 3);
  const double r140[] = {1, -1, 0}, p140[] = {1, 1, -1};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(f.roll[i], s * r140[i], kTight);
    EXPECT_NEAR(f.pitch[i], s * p140[i], kTight);
    EXPECT_EQ(f.collective[i], 1.0);
  }
  // H4_90: left (-90), right (90), rear (180), front (0).
  p.swash_type = ardupilot::SwashType::h4_90;
  f = ardupilot::factors(p);
  ASSERT_EQ(f.count, 4);
  const double r90[] = {1, -1, 0, 0}, p90[] = {0, 0, -1, 1};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(f.roll[i], s * r90[i], kTight);
    EXPECT_NEAR(f.pitch[i], s * p90[i], kTight);
  }
  // H4_45: LF, RF, LR, RR: roll 0.45 (c, -c, c, -c), pitch 0.45 (c, c, -c, -c), c = 1/sqrt(2).
  p.swash_type = ardupilot::SwashType::h4_45;
  f = ardupilot::factors(p);
  const double c = std::sqrt(0.5);
  const double r45[] = {c, -c, c, -c}, p45[] = {c, c, -c, -c};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(f.roll[i], s * r45[i], kTight);
    EXPECT_NEAR(f.pitch[i], s * p45[i], kTight);
  }
  // H3 generic at the default positions equals H3_120.
  p.swash_type = ardupilot::SwashType::h3;
  const auto g = ardupilot::factors(p);
  p.swash_type = ardupilot::SwashType::h3_120;
  const auto h = ardupilot::factors(p);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(g.roll[i], h.roll[i], kTight);
    EXPECT_NEAR(g.pitch[i], h.pitch[i], kTight);
  }
  // H1: servo 1 roll only, servo 2 pitch only, both centred at 0.5; servo 3 collective.
  // roll 0.5 -> servo 1: 2 (0.225 + 0.5) - 1 = 0.45 -> 1725 us, whatever the collective.
  p.swash_type = ardupilot::SwashType::h1;
  const auto o = ardupilot::mix(p, {0.5, 0.0, 1.0});
  EXPECT_NEAR(o.pulse_us[0], 1725.0, kUs);
  EXPECT_NEAR(o.pulse_us[1], 1500.0, kUs);
  EXPECT_NEAR(o.pulse_us[2], 1750.0, kUs);
}

TEST(FlightStackArduPilot, TrimReversalTruncationAndEndpoints) {
  ardupilot::Params p;
  p.servo[0].trim_us = 1520.0;
  p.servo[0].reversed = true;
  p.servo[1].trim_us = 1480.0;
  // Roll 0.5: raw_1 = 1694.8557 -> reversed: 1500 - 1694.8557 + 1520 = 1325.1443 us;
  // firmware: 1500 - 1694 + 1520 = 1326. raw_2 = 1305.1443 -> + (1480 - 1500) = 1285.1443;
  // firmware 1305 - 20 = 1285.
  const auto o = ardupilot::mix(p, {0.5, 0.0, 0.5});
  EXPECT_NEAR(o.pulse_us[0], 1325.1442841485, 1e-9);
  EXPECT_EQ(o.pulse_firmware_us[0], 1326);
  EXPECT_NEAR(o.pulse_us[1], 1285.1442841485, 1e-9);
  EXPECT_EQ(o.pulse_firmware_us[1], 1285);
  // Endpoints 1000..2000: H_COL_MAX 2000, trim +100 -> raw 2000 + 100 clamps to 2000.
  ardupilot::Params q;
  q.collective_max_us = 2000.0;
  q.servo[2].trim_us = 1600.0;
  EXPECT_NEAR(ardupilot::mix(q, {0.0, 0.0, 1.0}).pulse_us[2], 2000.0, kUs);
  EXPECT_EQ(ardupilot::mix(q, {0.0, 0.0, 1.0}).pulse_firmware_us[2], 2000);
}

TEST(FlightStackArduPilot, CollectiveDirectionAndBladeAngle) {
  ardupilot::Params p;
  p.collective_reversed = true;
  p.collective_min_deg = -2.0;
  p.collective_max_deg = 12.0;
  // c = 0.2: cs = 0.2 0.5 + 0.25 = 0.35 -> reversed 0.65 -> n = 0.3 -> 1650 us;
  // blade angle -2 + 0.2 14 = 0.8 deg.
  const auto o = ardupilot::mix(p, {0.0, 0.0, 0.2});
  EXPECT_NEAR(o.collective_scaled, 0.65, kTight);
  EXPECT_NEAR(o.pulse_us[0], 1650.0, kUs);
  EXPECT_NEAR(o.blade_collective_rad, 0.8 * kDeg, kTight);
}

TEST(FlightStackArduPilot, LayoutMatchesTheSigns) {
  // Every geometric type: nose-up pitch is a pure alpha > 0 tilt of the
  // layout, right roll a pure beta > 0 tilt, with no heave and no residual.
  using T = ardupilot::SwashType;
  for (T t : {T::h3, T::h3_120, T::h4_90, T::h4_45}) {
    ardupilot::Params p;
    p.swash_type = t;
    const auto l = ardupilot::layout(p);
    ASSERT_TRUE(l.geometric);
    const auto base = ardupilot::mix(p, {0.0, 0.0, 0.5});
    const auto pitch = ardupilot::mix(p, {0.0, 0.3, 0.5});
    const auto roll = ardupilot::mix(p, {0.3, 0.0, 0.5});
    PerServo<double> dp{}, dr{};
    for (int i = 0; i < l.count; ++i) {
      dp[i] = pitch.mixed[i] - base.mixed[i];
      dr[i] = roll.mixed[i] - base.mixed[i];
    }
    const Tilt tp = fit_tilt(l, dp), tr = fit_tilt(l, dr);
    EXPECT_NEAR(tp.alpha, 0.45 * 0.3, kTight) << static_cast<int>(t);
    EXPECT_NEAR(tp.beta, 0.0, kTight);
    EXPECT_NEAR(tp.heave, 0.0, kTight);
    EXPECT_NEAR(tp.residual, 0.0, kTight);
    EXPECT_NEAR(tr.beta, 0.45 * 0.3, kTight);
    EXPECT_NEAR(tr.alpha, 0.0, kTight);
    EXPECT_NEAR(tr.residual, 0.0, kTight);
  }
  // H3_120 in our azimuths: servo 1 front-left (60), 2 front-right (-60), 3 rear.
  const auto l = ardupilot::layout(ardupilot::Params{});
  EXPECT_NEAR(l.azimuth[0], 60.0 * kDeg, kTight);
  EXPECT_NEAR(l.azimuth[1], -60.0 * kDeg, kTight);
  EXPECT_NEAR(l.azimuth[2], -180.0 * kDeg, kTight);
  // H3_140 is a convention: pitch at (45, -45, 180) heaves the plate.
  ardupilot::Params p;
  p.swash_type = T::h3_140;
  EXPECT_FALSE(ardupilot::layout(p).geometric);
}

TEST(FlightStackArduPilot, AnglesThroughTheCalibrationAndNoAllocation) {
  const ardupilot::Params p;
  const auto f = ardupilot::factors(p);
  Calibrations cal{};
  cal[2] = ServoCalibration{1500.0, 500.0, true};
  ardupilot::Outputs o;
  test::NoAllocScope guard;
  ardupilot::mix(p, f, {0.0, 0.5, 0.5}, cal, o);
  EXPECT_EQ(guard.count(), 0u);
  // servo 3: 1275 us, reversed, 500 us/rad -> -(1275 - 1500)/500 = +0.45 rad.
  EXPECT_NEAR(o.angle_rad[2], 0.45, kTight);
  EXPECT_NEAR(o.angle_rad[0], 112.5 / 572.9577951308232, kTight);
}

// ====================================================================== PX4

TEST(FlightStackPX4, PitchCurve) {
  const std::array<double, 5> y = {-0.05, 0.0725, 0.2, 0.325, 0.45};  // the defaults
  EXPECT_NEAR(px4::pitch_curve(y, 0.0), -0.05, kTight);
  EXPECT_NEAR(px4::pitch_curve(y, 0.5), 0.2, kTight);
  EXPECT_NEAR(px4::pitch_curve(y, 1.0), 0.45, kTight);
  // 0.6: segment 2 (0.5..0.75): 0.2 + (0.1/0.25) 0.125 = 0.25.
  EXPECT_NEAR(px4::pitch_curve(y, 0.6), 0.25, kTight);
  // 0.1: segment 0: -0.05 + 0.4 0.1225 = -0.001.
  EXPECT_NEAR(px4::pitch_curve(y, 0.1), -0.001, kTight);
  // Constant outside [0, 1].
  EXPECT_NEAR(px4::pitch_curve(y, -0.3), -0.05, kTight);
  EXPECT_NEAR(px4::pitch_curve(y, 1.7), 0.45, kTight);
  EXPECT_NEAR(px4::pitch_curve({0, 0.1, 0.3, 0.6, 1.0}, 0.875), 0.8, kTight);
}

TEST(FlightStackPX4, FourServosWithUnequalArms) {
  // Angles 0, 90, 180, 270 (clockwise: front, right, rear, left), arms 1, 0.8,
  // 1.2, 1; roll 0.2, pitch 0.1, thrust 0.5 -> collective = C2 = 0.2:
  //   s0 = 0.2 + 0.1 1 cos 0   - 0.2 1 sin 0     = 0.3
  //   s1 = 0.2 + 0.1 0.8 cos 90 - 0.2 0.8 sin 90  = 0.04
  //   s2 = 0.2 + 0.1 1.2 cos 180 - 0.2 1.2 sin 180 = 0.08
  //   s3 = 0.2 + 0.1 1 cos 270 - 0.2 1 sin 270    = 0.4
  px4::Params p;
  p.servo_count = 4;
  p.angle_deg = {0, 90, 180, 270};
  p.arm_length = {1.0, 0.8, 1.2, 1.0};
  const auto o = px4::mix(p, {0.2, 0.1, 0.5});
  ASSERT_EQ(o.count, 4);
  EXPECT_NEAR(o.collective, 0.2, kTight);
  const double expected[] = {0.3, 0.04, 0.08, 0.4};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(o.normalised[i], expected[i], kTight) << i;
    EXPECT_NEAR(o.pulse_us[i], 1500.0 + 500.0 * expected[i], kUs);
    EXPECT_FALSE(o.saturated[i]);
  }
  // Unequal arms: not a rigid tilt of the layout.
  EXPECT_FALSE(px4::layout(p).geometric);
}

TEST(FlightStackPX4, TrimThenLinearisationThenClip) {
  // CA_SV_CS0_TRIM 0.1 and CA_MAX_SVO_THROW 50: s0 = 0.3 + 0.1 = 0.4 ->
  // asin(sin 50 deg 0.4)/(50 deg) = 0.35687...; the trim comes first.
  px4::Params p;
  p.servo_count = 4;
  p.angle_deg = {0, 90, 180, 270};
  p.arm_length = {1.0, 0.8, 1.2, 1.0};
  p.trim[0] = 0.1;
  p.max_servo_throw_deg = 50.0;
  auto o = px4::mix(p, {0.2, 0.1, 0.5});
  EXPECT_NEAR(o.mixed[0], 0.4, kTight);
  EXPECT_NEAR(o.linearised[0], std::asin(std::sin(50.0 * kDeg) * 0.4) / (50.0 * kDeg), kTight);
  EXPECT_NEAR(o.linearised[0], 0.3568696225654, 1e-12);
  // Beyond the servo range: pitch 2 -> s2 = 0.2 - 2.4 = -2.2: linearised at
  // the clamp to -1, and clipped without the linearisation.
  o = px4::mix(p, {0.0, 2.0, 0.5});
  EXPECT_NEAR(o.normalised[2], -1.0, kTight);
  p.max_servo_throw_deg = 0.0;
  o = px4::mix(p, {0.0, 2.0, 0.5});
  EXPECT_NEAR(o.mixed[2], -2.2, kTight);
  EXPECT_NEAR(o.normalised[2], -1.0, kTight);
  EXPECT_TRUE(o.saturated[2]);
  EXPECT_NEAR(o.pulse_us[2], 1000.0, kUs);
}

TEST(FlightStackPX4, DefaultLayoutSignsAndCount) {
  // Defaults 0, 140, 220 (clockwise) -> psi = 0, -140, -220 = 140 deg.
  const px4::Params p;
  const auto l = px4::layout(p);
  ASSERT_EQ(l.count, 3);
  EXPECT_TRUE(l.geometric);
  EXPECT_NEAR(l.azimuth[1], -140.0 * kDeg, kTight);
  const auto base = px4::mix(p, {0.0, 0.0, 0.5});
  const auto pitch = px4::mix(p, {0.0, 0.25, 0.5});
  const auto roll = px4::mix(p, {0.25, 0.0, 0.5});
  PerServo<double> dp{}, dr{};
  for (int i = 0; i < 3; ++i) {
    dp[i] = pitch.mixed[i] - base.mixed[i];
    dr[i] = roll.mixed[i] - base.mixed[i];
  }
  const Tilt tp = fit_tilt(l, dp), tr = fit_tilt(l, dr);
  EXPECT_NEAR(tp.alpha, 0.25, kTight);  // nose up
  EXPECT_NEAR(tp.beta, 0.0, kTight);
  EXPECT_NEAR(tr.beta, 0.25, kTight);  // right roll
  EXPECT_NEAR(tr.alpha, 0.0, kTight);
  // CA_SP0_COUNT is used clamped to [3, 4].
  px4::Params q;
  q.servo_count = 7;
  EXPECT_EQ(px4::mix(q, {}).count, 4);
  q.servo_count = 1;
  EXPECT_EQ(px4::mix(q, {}).count, 3);
}

TEST(FlightStackPX4, OutputChannelAndNoAllocation) {
  px4::Params p;
  p.output[1] = {1100.0, 1900.0, true};
  px4::Outputs o;
  test::NoAllocScope guard;
  px4::mix(p, {0.0, 0.0, 1.0}, Calibrations{}, o);
  EXPECT_EQ(guard.count(), 0u);
  // collective 0.45 -> servo 2 reversed on 1100..1900: 1500 - 0.45 400 = 1320 us.
  EXPECT_NEAR(o.pulse_us[1], 1320.0, kUs);
  EXPECT_NEAR(o.pulse_us[0], 1725.0, kUs);
}

// ====================================================================== Rotorflight

TEST(FlightStackRotorflight, CP120PureCollectivePitchRoll) {
  // Defaults: rates 250, limits +-1250, ring 100 (radius 1), servos 1500 +- 500/unit.
  const rotorflight::Params p;
  // SC = 0.8 -> 0.2 after rate -> every servo 0.1 -> 1550 us.
  auto o = rotorflight::mix(p, {0.0, 0.0, 0.8});
  ASSERT_EQ(o.count, 3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(o.pulse_us[i], 1550.0, kUs);
  // SP = 0.4 -> 0.1: S1 = -0.1 -> 1450; S2 = S3 = 0.05 -> 1525.
  o = rotorflight::mix(p, {0.0, 0.4, 0.0});
  EXPECT_NEAR(o.pulse_us[0], 1450.0, kUs);
  EXPECT_NEAR(o.pulse_us[1], 1525.0, kUs);
  EXPECT_NEAR(o.pulse_us[2], 1525.0, kUs);
  // SR = 0.4 -> 0.1: S1 = 0, S2 = +0.0866 -> 1543.30, S3 = -0.0866 -> 1456.70.
  o = rotorflight::mix(p, {0.4, 0.0, 0.0});
  EXPECT_NEAR(o.pulse_us[0], 1500.0, kUs);
  EXPECT_NEAR(o.pulse_us[1], 1500.0 + 500.0 * 0.086602540, kUs);
  EXPECT_NEAR(o.pulse_us[2], 1500.0 - 500.0 * 0.086602540, kUs);
}

TEST(FlightStackRotorflight, CP120RingLimitAndGeoCorrection) {
  // SR = SP = 1.0, ring 100 (radius 1), limits 1.25: |(0.8, 0.8)| = 1.1314 > 1
  // -> f = 0.88388 -> SR = SP = 0.88388 -> x 0.25 = 0.22097.
  // SC = 0.4 -> 0.1 -> geo 100 (g = 0.1, SC > 0) -> 0.11.
  //   S1 = 0.055 - 0.22097 = -0.16597 -> 1417.0146 us
  //   S2 = 0.055 + 0.19137 + 0.11049 = 0.35685 -> 1678.4259 us
  //   S3 = 0.055 - 0.19137 + 0.11049 = -0.02588 -> 1487.0595 us
  rotorflight::Params p;
  p.swash_geo_correction = 100;
  const auto o = rotorflight::mix(p, {1.0, 1.0, 0.4});
  EXPECT_NEAR(o.ring_radius, 1.0, 1e-10);
  EXPECT_NEAR(o.limit_factor, 1.0 / std::hypot(0.8, 0.8), 1e-10);
  EXPECT_NEAR(o.collective, 0.11, kTight);
  EXPECT_NEAR(o.pulse_us[0], 1417.014565439602, 1e-7);
  EXPECT_NEAR(o.pulse_us[1], 1678.425909939542, 1e-7);
  EXPECT_NEAR(o.pulse_us[2], 1487.059524620857, 1e-7);
  // Negative collective: SC -0.4 -> -0.1 -> -0.1 (1 - 0.1) = -0.09, then the
  // default tilt correction (neg 10 %): b = -0.1, x (1 - 0.1 (2 0.22097^2)) = 0.99023.
  const auto n = rotorflight::mix(p, {1.0, 1.0, -0.4});
  EXPECT_NEAR(n.collective, -0.09 * (1.0 - 0.1 * 2.0 * 0.2209708691207961 * 0.2209708691207961), 1e-12);
}

TEST(FlightStackRotorflight, RingAtAndBeyondItsEdgeAndAsymmetricLimits) {
  rotorflight::Params p;
  p.swash_ring = 50;  // radius sqrt(2) - 0.5 (sqrt(2) - 1) = 1.2071
  const double R = 1.4142135623 - 50 * 0.004142135623;
  // On the edge: SR = SP = 1.25 R/sqrt(2) -> |(SR, SP)|/(1.25 R) = 1, untouched.
  const double e = 1.25 * R / std::sqrt(2.0);
  auto o = rotorflight::mix(p, {e, e, 0.0});
  EXPECT_NEAR(o.limit_factor, 1.0, 1e-15);  // to rounding of d = 1
  EXPECT_NEAR(o.roll, e, kTight);
  // Beyond: SR = SP = 1.25 -> d = sqrt(2)/R = 1.17157 -> f = 0.85355.
  o = rotorflight::mix(p, {1.25, 1.25, 0.0});
  EXPECT_NEAR(o.limit_factor, R / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(std::hypot(o.roll, o.pitch), 1.25 * R, 1e-12);
  // The input limit comes first: SR = 3 is 1.25.
  EXPECT_NEAR(rotorflight::mix(p, {3.0, 0.0, 0.0}).roll_limited, 1.25, kTight);
  // Each axis by its own limit on its own side: SR min -1000, SR = -1.0, SP = 0,
  // ring 100 -> |-1.0/1.0| = 1: on the edge; SR = -1.0 with the default -1250: inside.
  p.swash_ring = 100;
  p.roll.min = -1000;
  o = rotorflight::mix(p, {-1.0, 0.5, 0.0});
  EXPECT_NEAR(o.limit_factor, 1.0 / std::hypot(1.0, 0.4), 1e-12);
  // Ring 0 is off (not radius sqrt(2)).
  p.swash_ring = 0;
  EXPECT_EQ(rotorflight::mix(p, {-1.0, 1.25, 0.0}).limit_factor, 1.0);
}

TEST(FlightStackRotorflight, TotalPitchLimit) {
  rotorflight::Params p;
  p.swash_ring = 0;
  p.swash_pitch_limit = 2000;  // 2.0 (= 24 deg)
  // SC = 1.0 -> cyclic limit 1.0. On it: (0.6, 0.8) untouched; beyond: (1, 1) -> 0.70711 each.
  auto o = rotorflight::mix(p, {0.6, 0.8, 1.0});
  EXPECT_NEAR(o.cyclic_limit, 1.0, kTight);
  EXPECT_NEAR(o.limit_factor, 1.0, 1e-15);  // to rounding of |(0.6, 0.8)| = 1
  o = rotorflight::mix(p, {1.0, 1.0, 1.0});
  EXPECT_NEAR(o.roll, std::sqrt(0.5), kTight);
  EXPECT_NEAR(o.pitch, std::sqrt(0.5), kTight);
  // The firmware raises a limit below |SC limit| + 500 (6 deg of cyclic):
  // 1500 -> 1750 with the default SC max 1250; at SC = 1.25 the cyclic limit is 0.5.
  p.swash_pitch_limit = 1500;
  o = rotorflight::mix(p, {1.0, 0.0, 1.25});
  EXPECT_NEAR(o.total_pitch_limit, 1.75, kTight);
  EXPECT_NEAR(o.roll, 0.5, kTight);
  // The floor comes from each end of the collective: an asymmetric range
  // (max 1400, min -1000) raises 1500 to 1400 + 500 = 1900 by its top alone.
  p.collective.max = 1400;
  p.collective.min = -1000;
  EXPECT_NEAR(rotorflight::mix(p, {0.0, 0.0, 0.0}).total_pitch_limit, 1.9, kTight);
  p.collective.max = 1000;
  p.collective.min = -1450;  // and by its bottom alone: 1950
  EXPECT_NEAR(rotorflight::mix(p, {0.0, 0.0, 0.0}).total_pitch_limit, 1.95, kTight);
  p.collective = rotorflight::Params().collective;
  // With the ring as well, the pitch limit applies to the ring-limited cyclic.
  p.swash_ring = 100;
  p.swash_pitch_limit = 2000;
  o = rotorflight::mix(p, {1.25, 1.25, 1.25});  // ring: 1/sqrt(2); |.| = 1.25 -> limit 0.75
  EXPECT_NEAR(std::hypot(o.roll, o.pitch), 0.75, kTight);
}

TEST(FlightStackRotorflight, PhaseTrimsAndTiltCorrection) {
  rotorflight::Params p;
  p.swash_phase = 900;  // 90 deg: (P, R) = (0.2, 0) -> (0, 0.2)
  auto o = rotorflight::mix(p, {0.0, 0.2, 0.0});
  EXPECT_NEAR(o.pitch, 0.0, kTight);
  EXPECT_NEAR(o.roll, 0.2, kTight);
  // As a tilt: nose-down (alpha < 0, high point at psi = 180) moves to psi = 90
  // (left high: right roll): clockwise by 90 deg seen from above.
  // Trims are added after the rate: swash_pitch_trim 20 -> SP + 0.02.
  rotorflight::Params q;
  q.swash_pitch_trim = 20;
  o = rotorflight::mix(q, {0.0, 0.0, 0.0});
  EXPECT_NEAR(o.pulse_us[0], 1500.0 - 500.0 * 0.02, kUs);
  // Positive tilt correction: pos 20 % with SR = SP = 0.8 (0.2 after rate), SC = 0.4 (0.1):
  // 0.1 (1 + 0.2 0.08) = 0.1016.
  rotorflight::Params t;
  t.collective_tilt_correction_pos = 20;
  EXPECT_NEAR(rotorflight::mix(t, {0.8, 0.8, 0.4}).collective, 0.1016, kTight);
  // The scale is clamped to [0, 2]: pos 100 % at |cyclic|^2 = 2 (rate 1000, SR = SP = 1) -> 2.
  t.collective_tilt_correction_pos = 100;
  t.roll.rate = t.pitch.rate = 1000;
  t.swash_ring = 0;
  EXPECT_NEAR(rotorflight::mix(t, {1.0, 1.0, 0.4}).collective, 2.0 * 0.4 * 0.25, kTight);
}

TEST(FlightStackRotorflight, ServoScaleLimitsReversalGeometry) {
  rotorflight::Params p;
  p.servo[0].rneg_us = 400;
  p.servo[0].rpos_us = 600;
  p.servo[1].reversed = true;
  p.servo[2].max_us = 100;
  p.servo[2].geometry_correction = true;
  // SC = 0.8 -> 0.1 on every servo: S1 600 0.1 -> 1560; S2 reversed: -0.1 x rneg 500 -> 1450;
  // S3: geo(0.1) = asin(0.0766044) 1.1459 = 0.087900 -> 1543.950.
  auto o = rotorflight::mix(p, {0.0, 0.0, 0.8});
  EXPECT_NEAR(o.pulse_us[0], 1560.0, kUs);
  EXPECT_NEAR(o.pulse_us[1], 1450.0, kUs);
  EXPECT_NEAR(o.pulse_us[2], 1500.0 + 500.0 * std::asin(0.07660444431) * 1.14591559026, kUs);
  // SC = -0.8 -> S1: 400 -0.1 -> 1460.
  EXPECT_NEAR(rotorflight::mix(p, {0.0, 0.0, -0.8}).pulse_us[0], 1460.0, kUs);
  // Travel limit: S3 at SC = 1.25 (rate 1000): output 0.625 -> geo 0.57211 -> 286.06 us > 100 -> 1600.
  p.collective.rate = 1000;
  o = rotorflight::mix(p, {0.0, 0.0, 1.25});
  EXPECT_NEAR(o.pulse_us[2], 1600.0, kUs);
}

TEST(FlightStackRotorflight, OtherTypes) {
  rotorflight::Params p;
  p.roll.rate = p.pitch.rate = p.collective.rate = 1000;
  p.swash_ring = 0;
  // CP135: S1 = C/2 - P, S2 = C/2 + R + P, S3 = C/2 - R + P.
  p.swash_type = rotorflight::SwashType::cp135;
  auto o = rotorflight::mix(p, {0.1, 0.2, 0.4});
  EXPECT_NEAR(o.mixer_output[0], 0.0, kTight);
  EXPECT_NEAR(o.mixer_output[1], 0.5, kTight);
  EXPECT_NEAR(o.mixer_output[2], 0.3, kTight);
  // CP140: S2,3 = C/2 +- 0.866025 R + P.
  p.swash_type = rotorflight::SwashType::cp140;
  o = rotorflight::mix(p, {0.1, 0.2, 0.4});
  EXPECT_NEAR(o.mixer_output[1], 0.2 + 0.0866025 + 0.2, kTight);
  // FP90L: S1 = P, S2 = R; FP90V: S1,2 = 0.70710678 (P +- R). Two servos.
  p.swash_type = rotorflight::SwashType::fp90l;
  o = rotorflight::mix(p, {0.1, 0.2, 0.4});
  ASSERT_EQ(o.count, 2);
  EXPECT_NEAR(o.mixer_output[0], 0.2, kTight);
  EXPECT_NEAR(o.mixer_output[1], 0.1, kTight);
  p.swash_type = rotorflight::SwashType::fp90v;
  o = rotorflight::mix(p, {0.1, 0.2, 0.4});
  EXPECT_NEAR(o.mixer_output[0], 0.70710678 * 0.3, kTight);
  EXPECT_NEAR(o.mixer_output[1], 0.70710678 * 0.1, kTight);
  // PASSTHROUGH: S1 = P, S2 = R, S3 = C.
  p.swash_type = rotorflight::SwashType::passthrough;
  o = rotorflight::mix(p, {0.1, 0.2, 0.4});
  EXPECT_NEAR(o.mixer_output[2], 0.4, kTight);
}

TEST(FlightStackRotorflight, LayoutMatchesTheSigns) {
  // CP120 with equal rates: SP > 0 is a pure nose-down tilt (alpha < 0), SR > 0
  // a pure right roll (beta > 0) of the layout; so is every rate-sign flip of
  // the layout (the configurator's control directions).
  for (double sp : {1.0, -1.0})
    for (double sr : {1.0, -1.0}) {
      rotorflight::Params p;
      p.swash_ring = 0;
      p.pitch.rate = 250 * sp;
      p.roll.rate = 250 * sr;
      const auto l = rotorflight::layout(p);
      ASSERT_TRUE(l.geometric);
      const auto pitch = rotorflight::mix(p, {0.0, 0.4, 0.0});
      const auto roll = rotorflight::mix(p, {0.4, 0.0, 0.0});
      const Tilt tp = fit_tilt(l, pitch.mixer_output), tr = fit_tilt(l, roll.mixer_output);
      EXPECT_NEAR(tp.alpha, -0.1, kTight);
      EXPECT_NEAR(tp.beta, 0.0, 1e-9);
      EXPECT_NEAR(tp.heave, 0.0, 1e-9);
      EXPECT_NEAR(tr.beta, 0.1, 1e-9);
      EXPECT_NEAR(tr.alpha, 0.0, 1e-9);
      EXPECT_NEAR(tr.residual, 0.0, 1e-9);
    }
  // CP140 is not a rigid tilt at its azimuths: pure pitch heaves the plate.
  rotorflight::Params p;
  p.swash_type = rotorflight::SwashType::cp140;
  p.swash_ring = 0;
  const auto l = rotorflight::layout(p);
  EXPECT_FALSE(l.geometric);
  EXPECT_GT(std::fabs(fit_tilt(l, rotorflight::mix(p, {0.0, 0.4, 0.0}).mixer_output).heave), 1e-3);
  // Phase 90: the nose-down tilt becomes a right roll (clockwise from above).
  rotorflight::Params q;
  q.swash_ring = 0;
  q.swash_phase = 900;
  const Tilt t = fit_tilt(rotorflight::layout(q), rotorflight::mix(q, {0.0, 0.4, 0.0}).mixer_output);
  EXPECT_NEAR(t.alpha, 0.0, 1e-9);
  EXPECT_NEAR(t.beta, 0.1, 1e-9);
}

TEST(FlightStackRotorflight, NoAllocation) {
  rotorflight::Params p;
  p.servo[0].geometry_correction = true;
  p.swash_pitch_limit = 2000;
  p.swash_phase = 150;
  rotorflight::Outputs o;
  test::NoAllocScope guard;
  rotorflight::mix(p, {0.3, -0.4, 0.5}, Calibrations{}, o);
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_EQ(o.count, 3);
}

// ====================================================================== settings

ardupilot::Params ardupilot_sample() {
  ardupilot::Params p;
  p.swash_type = ardupilot::SwashType::h4_45;
  p.collective_reversed = true;
  p.linear_servo = true;
  p.h3_servo1_pos_deg = -50;
  p.phase_angle_deg = -12;
  p.cyclic_max = 3100;
  p.collective_min_us = 1210;
  p.collective_max_us = 1790;
  p.collective_min_deg = -2.5;
  p.collective_max_deg = 12.3;  // not a short binary fraction: the round trip must be exact
  p.servo[0].trim_us = 1512;
  p.servo[3].reversed = true;
  return p;
}

TEST(FlightStackSettings, ArduPilotRoundTrip) {
  const ardupilot::Params p = ardupilot_sample();
  const std::string text = ardupilot::print_param_file(ardupilot::settings(p));
  EXPECT_NE(text.find("H_SW_TYPE,5\n"), std::string::npos);
  EXPECT_NE(text.find("H_COL_ANG_MAX,12.3\n"), std::string::npos);
  EXPECT_NE(text.find("SERVO5_REVERSED,1\n"), std::string::npos);
  const auto parsed = ardupilot::parse_param_file(text);
  const auto original = ardupilot::settings(p);
  ASSERT_EQ(parsed.size(), original.size());
  for (std::size_t i = 0; i < parsed.size(); ++i) {
    EXPECT_EQ(parsed[i].name, original[i].name);
    EXPECT_EQ(parsed[i].value, original[i].value);  // bit-exact
  }
  EXPECT_EQ(ardupilot::from_settings(parsed), p);
  // A MAVProxy-style dump (space separated, comments) reads the same.
  const auto dump = ardupilot::parse_param_file("# saved\nH_SW_TYPE 5\n\nH_COL_MIN\t1210 # bottom\n");
  ASSERT_EQ(dump.size(), 2u);
  EXPECT_EQ(dump[1].value, 1210.0);
}

TEST(FlightStackSettings, ArduPilotRejects) {
  using ardupilot::parse_param_file;
  EXPECT_TRUE(throws_with([] { parse_param_file("H_SW_TYPE,3\nH_COL_MIN\n"); }, "line 2"));
  EXPECT_TRUE(throws_with([] { parse_param_file("H_SW_TYPE,abc"); }, "finite number"));
  EXPECT_TRUE(throws_with([] { parse_param_file("H_SW_TYPE,1,2"); }, "line 1"));
  EXPECT_TRUE(throws_with([] { parse_param_file(",1"); }, "parameter name"));
  EXPECT_TRUE(throws_with([] { parse_param_file("h_sw_type,1"); }, "parameter name"));
  EXPECT_TRUE(throws_with([] { parse_param_file("H_SW_TYPE,nan"); }, "finite number"));
  EXPECT_TRUE(throws_with([] { parse_param_file("A_VERY_LONG_PARAM_NAME,1"); }, "at most 16"));
  // Known names with bad values; unknown names unless ignored.
  const auto from = [](const char* text) { return ardupilot::from_settings(parse_param_file(text)); };
  EXPECT_TRUE(throws_with([&] { from("H_SW_TYPE,7"); }, "outside"));
  EXPECT_TRUE(throws_with([&] { from("H_SW_H3_SV1_POS,-60.5"); }, "integer"));
  EXPECT_TRUE(throws_with([&] { from("H_SW_LIN_SVO,2"); }, "outside"));
  EXPECT_TRUE(throws_with([&] { from("ATC_RAT_RLL_P,0.1"); }, "unknown ArduPilot parameter ATC_RAT_RLL_P"));
  EXPECT_NO_THROW(ardupilot::from_settings(parse_param_file("ATC_RAT_RLL_P,0.1"), {}, true));
  // The printer refuses to let the stack truncate an integer parameter.
  ardupilot::Params p;
  p.cyclic_max = 2500.5;
  EXPECT_TRUE(throws_with([&] { ardupilot::print_param_file(ardupilot::settings(p)); }, "H_CYC_MAX is an integer"));
}

px4::Params px4_sample() {
  px4::Params p;
  p.servo_count = 4;
  p.angle_deg = {0, 90, 180, 270};
  p.arm_length = {1.0, 0.8, 1.3054, 1.0};
  p.trim = {0.1 + 0.2, -0.05, 0.0, 1.0 / 3.0};  // 0.30000000000000004 and 1/3 must survive
  p.pitch_curve = {-0.1, 0.0, 0.15, 0.3, 0.42};
  p.max_servo_throw_deg = 48.5;
  return p;
}

TEST(FlightStackSettings, PX4RoundTrip) {
  const px4::Params p = px4_sample();
  const std::string text = px4::print_param_set(px4::settings(p));
  EXPECT_NE(text.find("param set CA_SP0_COUNT 4\n"), std::string::npos);
  EXPECT_NE(text.find("param set CA_SV_CS0_TRIM 0.30000000000000004\n"), std::string::npos);
  const auto parsed = px4::parse_param_set(text);
  const auto original = px4::settings(p);
  ASSERT_EQ(parsed.size(), original.size());
  for (std::size_t i = 0; i < parsed.size(); ++i) {
    EXPECT_EQ(parsed[i].name, original[i].name);
    EXPECT_EQ(parsed[i].value, original[i].value);
  }
  EXPECT_EQ(px4::from_settings(parsed), p);
}

TEST(FlightStackSettings, PX4Rejects) {
  using px4::parse_param_set;
  EXPECT_TRUE(throws_with([] { parse_param_set("param set CA_SP0_COUNT"); }, "expected param set NAME VALUE"));
  EXPECT_TRUE(throws_with([] { parse_param_set("param get CA_SP0_COUNT 3"); }, "line 1"));
  EXPECT_TRUE(throws_with([] { parse_param_set("\n\nparam set CA_SP0_ANG1 1e"); }, "line 3"));
  EXPECT_TRUE(throws_with([] { parse_param_set("param set CA_SP0_ANG1 140 deg"); }, "expected param set"));
  const auto from = [](const char* text) { return px4::from_settings(parse_param_set(text)); };
  EXPECT_TRUE(throws_with([&] { from("param set CA_SP0_COUNT 5"); }, "outside"));
  EXPECT_TRUE(throws_with([&] { from("param set CA_SP0_COUNT 3.5"); }, "integer"));
  EXPECT_TRUE(throws_with([&] { from("param set CA_SP0_ANG2 400"); }, "outside"));
  EXPECT_TRUE(throws_with([&] { from("param set MC_ROLL_P 6.5"); }, "unknown PX4 parameter"));
}

rotorflight::Params rotorflight_sample() {
  rotorflight::Params p;
  p.swash_type = rotorflight::SwashType::cp140;
  p.swash_ring = 80;
  p.swash_phase = -250;
  p.swash_roll_trim = 12;
  p.swash_pitch_trim = -7;
  p.swash_collective_trim = 30;
  p.swash_pitch_limit = 2000;
  p.swash_geo_correction = -35;
  p.collective_tilt_correction_pos = 5;
  p.collective_tilt_correction_neg = 15;
  p.roll = {-1100, 1100, -240};
  p.pitch = {-1100, 1100, 260};
  p.collective = {-1200, 1250, 225};
  p.servo[0] = {1520, -650, 700, 480, 510, 333, 0, false, true};
  p.servo[2] = {760, -300, 300, 500, 500, 560, 120, true, true};
  return p;
}

TEST(FlightStackSettings, RotorflightRoundTrip) {
  const rotorflight::Params p = rotorflight_sample();
  const std::string text = rotorflight::print_cli(rotorflight::settings(p));
  EXPECT_NE(text.find("set swash_type = CP140\n"), std::string::npos);
  EXPECT_NE(text.find("set swash_phase = -250\n"), std::string::npos);
  EXPECT_NE(text.find("mixer input SR -1100 1100 -240\n"), std::string::npos);
  EXPECT_NE(text.find("servo 3 760 -300 300 500 500 560 120 3\n"), std::string::npos);
  const auto parsed = rotorflight::parse_cli(text);
  EXPECT_EQ(parsed, rotorflight::settings(p));
  EXPECT_EQ(rotorflight::from_settings(parsed), p);
  // The CLI's forms: '=' without spaces, lower-case names, comments.
  const auto s = rotorflight::parse_cli("set swash_type=cp120 # heli\nmixer input sc -1000 1000 200\n");
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0].value, 2.0);
  EXPECT_EQ(s[1].name, "mixer.SC.min");
}

TEST(FlightStackSettings, RotorflightRejects) {
  using rotorflight::parse_cli;
  EXPECT_TRUE(throws_with([] { parse_cli("set swash_type = CP999"); }, "one of NONE"));
  EXPECT_TRUE(throws_with([] { parse_cli("set swash_ring 100"); }, "set name = value"));
  EXPECT_TRUE(throws_with([] { parse_cli("set swash_ring ="); }, "missing value"));
  EXPECT_TRUE(throws_with([] { parse_cli("set swash_phase = 12.5"); }, "integer"));
  EXPECT_TRUE(throws_with([] { parse_cli("mixer input SR 1 2"); }, "mixer input NAME min max rate"));
  EXPECT_TRUE(throws_with([] { parse_cli("set swash_ring = 10\nservo 1 1500 -700 700"); }, "line 2"));
  EXPECT_TRUE(throws_with([] { parse_cli("feature GPS"); }, "expected a set, mixer input or servo line"));
  const auto from = [](const char* text) { return rotorflight::from_settings(parse_cli(text)); };
  EXPECT_TRUE(throws_with([&] { from("set swash_ring = 101"); }, "outside"));
  EXPECT_TRUE(throws_with([&] { from("mixer input SR 1000 -1000 250"); }, "min 1000 > max -1000"));
  EXPECT_TRUE(throws_with([&] { from("servo 1 1500 -700 700 500 500 333 0 4"); }, "outside"));
  EXPECT_TRUE(throws_with([&] { from("set gov_mode = 2"); }, "unknown Rotorflight parameter gov_mode"));
  EXPECT_TRUE(throws_with([&] { from("mixer input SY -1000 1000 250"); }, "unknown Rotorflight parameter mixer.SY.min"));
  // The printer refuses non-integers and incomplete groups.
  rotorflight::Params p;
  p.swash_phase = 12.5;
  EXPECT_TRUE(throws_with([&] { rotorflight::print_cli(rotorflight::settings(p)); }, "swash_phase is an integer"));
  EXPECT_TRUE(throws_with([] { rotorflight::print_cli({{"mixer.SR.min", -1000, true}}); }, "lacks its max"));
}

}  // namespace
}  // namespace swashplate::stacks

namespace swashplate::stacks {
namespace {

// ====================================================================== the tables

// Every row of every stack's table, through from_settings: its bounds are
// accepted, one step beyond each is refused as outside, a fractional value
// is refused where the row is an integer, and the value lands in the member
// the row names (read back through settings()).
template <class P>
void check_table(std::string_view stack) {
  const auto table = parameters(P{});
  ASSERT_FALSE(table.empty()) << stack;
  for (const Param<P>& row : table)
    for (int i = 0; i < row.instances; ++i) {
      const P base;
      const std::string name = param_name(row, base, i);
      const std::string what = std::string(stack) + " " + name;
      EXPECT_EQ(row.get(base, i), row.fallback(i)) << what << ": Params() holds the table's default";
      for (double v : {row.lo, row.hi}) {
        Settings s = {{name, v, row.kind != Kind::real}};
        // Rotorflight's mixer inputs also need min <= max: the partner at its far end.
        const std::size_t m = name.rfind(".min");
        if (name.rfind("mixer.", 0) == 0 && m != std::string::npos) s.push_back({name.substr(0, m) + ".max", 2500, true});
        const std::size_t x = name.rfind(".max");
        if (name.rfind("mixer.", 0) == 0 && x != std::string::npos) s.push_back({name.substr(0, x) + ".min", -2500, true});
        const P p = from_settings(s, base);
        EXPECT_EQ(row.get(p, i), v) << what;
      }
      const double below = row.lo - 1, above = row.hi + 1;
      EXPECT_TRUE(throws_with([&] { from_settings({{name, below, true}}, base); }, name + " = ")) << what;
      EXPECT_TRUE(throws_with([&] { from_settings({{name, above, true}}, base); }, "outside")) << what;
      if (row.kind != Kind::real) {
        const double frac = row.lo + 0.5;
        EXPECT_TRUE(throws_with([&] { from_settings({{name, frac, false}}, base); }, "must be an integer")) << what;
      }
      // Written by settings() when active, under that name, with that value.
      if (i < row.active(base)) {
        bool found = false;
        for (const Setting& s : settings(base))
          if (s.name == name) found = s.value == row.fallback(i) && s.integer == (row.kind != Kind::real);
        EXPECT_TRUE(found) << what;
      }
    }
}

TEST(FlightStackTable, EveryRowsRangeKindAndDefault) {
  check_table<ardupilot::Params>("ArduPilot");
  check_table<px4::Params>("PX4");
  check_table<rotorflight::Params>("Rotorflight");
}

// The registry: names, labels and default parameters follow one list.
TEST(FlightStackTable, Registry) {
  EXPECT_EQ(kStackCount, 3);
  EXPECT_EQ(name(FlightStack::px4), "px4");
  EXPECT_EQ(label(FlightStack::rotorflight), "Rotorflight");
  EXPECT_EQ(stack_named("ardupilot"), FlightStack::ardupilot);
  EXPECT_FALSE(stack_named("betaflight").has_value());
  EXPECT_EQ(stack_names(), "ardupilot, px4 or rotorflight");
  EXPECT_EQ(stack_of(default_params(FlightStack::rotorflight)), FlightStack::rotorflight);
  EXPECT_TRUE(std::holds_alternative<px4::Params>(default_params(FlightStack::px4)));
  // The list for people: SERVO#_TRIM has 4 instances of default 1500.
  const ParamList l = parameter_list(FlightStack::ardupilot);
  bool trims = false;
  for (const ParamInfo& x : l)
    if (x.name == "SERVO#_TRIM") trims = x.instances == 4 && x.defaults == std::vector<double>(4, 1500.0);
  EXPECT_TRUE(trims);
}

}  // namespace
}  // namespace swashplate::stacks

namespace swashplate::stacks {
namespace {

// ====================================================================== as the firmware computes

// Rotorflight's phase acts in whole degrees (an integer division of the
// int16_t decidegrees): 125 acts as 120, -29 as -20, -9..9 as 0; the exact
// decidegrees only with exact_phase (the fit's relaxation).
TEST(FlightStackRotorflight, PhaseInWholeDegrees) {
  const auto pulses = [](double phase, bool exact) {
    rotorflight::Params p;
    p.swash_phase = phase;
    p.exact_phase = exact;
    return rotorflight::mix(p, {0.3, -0.4, 0.2}).pulse_us;
  };
  EXPECT_EQ(pulses(125, false), pulses(120, false));
  EXPECT_EQ(pulses(-29, false), pulses(-20, false));
  for (double ph = -9; ph <= 9; ++ph) EXPECT_EQ(pulses(ph, false), pulses(0, false)) << ph;
  EXPECT_NE(pulses(125, true), pulses(120, true));
  EXPECT_EQ(pulses(120, true), pulses(120, false));
  // Hand: phase 905 acts as 90 deg: (P, R) = (0.2, 0) -> (0, 0.2), as 900 does.
  rotorflight::Params q;
  q.swash_phase = 905;
  const auto o = rotorflight::mix(q, {0.0, 0.2, 0.0});
  EXPECT_NEAR(o.pitch, 0.0, kTight);
  EXPECT_NEAR(o.roll, 0.2, kTight);
}

// ArduPilot's drive() reads the integer pulse the firmware writes.
TEST(FlightStackArduPilot, DriveReadsTheIntegerPulse) {
  ardupilot::Params p;
  StackInputs in{0.5, 0.0, 0.5};  // roll 0.5: 1694.8557, 1305.1443, 1500 us
  PerServo<double> angle{};
  bool limited = true;
  ASSERT_EQ(ardupilot::drive(p, ardupilot::prepare(p), in, Calibrations{}, angle, limited), 3);
  EXPECT_FALSE(limited);
  const double k = 572.9577951308232;
  EXPECT_NEAR(angle[0], 194.0 / k, kTight);  // 1694
  EXPECT_NEAR(angle[1], -195.0 / k, kTight);  // 1305
  ardupilot::relax(p);
  ardupilot::drive(p, ardupilot::prepare(p), in, Calibrations{}, angle, limited);
  EXPECT_NEAR(angle[0], 194.8557158515 / k, 1e-12);
}

TEST(FlightStackSettings, TextSaysWhatItWasCheckedAgainst) {
  EXPECT_EQ(ardupilot::settings_text(ardupilot::Params{}).rfind("# checked against ArduPilot", 0), 0u);
  EXPECT_EQ(px4::settings_text(px4::Params{}).rfind("# checked against PX4", 0), 0u);
  EXPECT_EQ(rotorflight::settings_text(rotorflight::Params{}).rfind("# checked against rotorflight", 0), 0u);
  EXPECT_NE(px4::qgc_text(px4::Params{}).find("# checked against PX4"), std::string::npos);
}

// ArduPilot: H_SW_TYPE first; for H3 generic, a comment that its positions
// appear only once H_SW_TYPE = 0 is written and the parameters refreshed.
TEST(FlightStackSettings, ArduPilotTypeBeforeWhatItReveals) {
  ardupilot::Params p;
  p.swash_type = ardupilot::SwashType::h3;
  const std::string text = ardupilot::print_param_file(ardupilot::settings(p));
  const std::size_t type = text.find("H_SW_TYPE,0\n"), note = text.find("# H_SW_TYPE = 0 must be written"),
                    pos = text.find("H_SW_H3_SV1_POS,-60\n");
  ASSERT_NE(type, std::string::npos);
  ASSERT_NE(note, std::string::npos);
  EXPECT_LT(type, note);
  EXPECT_LT(note, pos);
  EXPECT_EQ(ardupilot::from_settings(ardupilot::parse_param_file(text)), p);
  EXPECT_EQ(ardupilot::print_param_file(ardupilot::settings(ardupilot::Params{})).find('#'), std::string::npos);
}

TEST(FlightStackSettings, RotorflightSaves) {
  const std::string text = rotorflight::print_cli(rotorflight::settings(rotorflight_sample()));
  ASSERT_GE(text.size(), 5u);
  EXPECT_EQ(text.substr(text.size() - 5), "save\n");
  EXPECT_EQ(text.find("save"), text.size() - 5);  // once, last
  EXPECT_EQ(rotorflight::parse_cli(text), rotorflight::settings(rotorflight_sample()));
  EXPECT_TRUE(throws_with([] { rotorflight::parse_cli("save all"); }, "expected a set"));
}

TEST(FlightStackSettings, PX4ThrowAtMost75) {
  const auto from = [](const char* text) { return px4::from_settings(px4::parse_param_set(text)); };
  EXPECT_EQ(from("param set CA_MAX_SVO_THROW 75").max_servo_throw_deg, 75.0);
  EXPECT_TRUE(throws_with([&] { from("param set CA_MAX_SVO_THROW 75.5"); }, "outside [0, 75]"));
  EXPECT_TRUE(throws_with([&] { from("param set CA_MAX_SVO_THROW -1"); }, "outside"));
}

// Calls f(line) for each line of text.
template <class F>
void for_each_line_of(const std::string& text, F&& f) {
  std::size_t b = 0;
  while (b < text.size()) {
    const std::size_t e = text.find('\n', b);
    f(text.substr(b, e - b));
    if (e == std::string::npos) break;
    b = e + 1;
  }
}

// QGroundControl's .params: tab-separated vehicle, component, name, value,
// type (6 INT32, 9 REAL32), read back bit for bit.
TEST(FlightStackSettings, PX4QGroundControlFile) {
  const px4::Params p = px4_sample();
  const std::string text = px4::print_qgc_params(px4::settings(p));
  EXPECT_NE(text.find("\n1\t1\tCA_SP0_COUNT\t4\t6\n"), std::string::npos);
  EXPECT_NE(text.find("\n1\t1\tCA_SV_CS0_TRIM\t0.30000000000000004\t9\n"), std::string::npos);
  int lines = 0;
  for_each_line_of(text, [&](const std::string& l) {
    if (l.empty() || l[0] == '#') return;
    ++lines;
    EXPECT_EQ(std::count(l.begin(), l.end(), '\t'), 4) << l;
  });
  EXPECT_EQ(lines, int(px4::settings(p).size()));
  const Settings back = px4::parse_qgc_params(text);
  EXPECT_EQ(back, px4::settings(p));
  EXPECT_EQ(px4::from_settings(back), p);
  EXPECT_TRUE(throws_with([] { px4::parse_qgc_params("1\t1\tCA_SP0_COUNT\t3\n"); }, "line 1"));
  EXPECT_TRUE(throws_with([] { px4::parse_qgc_params("1\t1\tCA_SP0_COUNT\t3\t4\n"); }, "type must be"));
}

}  // namespace
}  // namespace swashplate::stacks
