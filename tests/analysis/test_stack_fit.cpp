// The stack fit (analysis/stack_fit.hpp): the interpretation of a stack's
// inputs against hand-worked values, the wiring, the evaluation against an
// independent route through the mechanism (direct kinematics from the design
// pose, the binding torque from the geometry of docs/model.md
// section 2 in {0}), the fitted
// settings never worse than the defaults on every template, the cyclic
// limits inside the workspace, and the settings' text round trip.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>
#include <utility>
#include <variant>

#include "support/test_util.hpp"
#include "swashplate/analysis/command_grid.hpp"
#include "swashplate/analysis/stack_fit.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/limiter.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/core/tilt.hpp"
#include "swashplate/io/templates.hpp"

namespace swashplate {
namespace {

namespace ap = stacks::ardupilot;
namespace px = stacks::px4;
namespace rf = stacks::rotorflight;

Params named(const char* name) {
  Params p;
  EXPECT_TRUE(mechanism_template(name, p)) << name;
  return p;
}

// A small grid: the tests fit 13 stack-mechanism pairs.
StackFitOptions small_options() {
  StackFitOptions o;
  o.grid.collective_steps = 3;
  o.grid.cyclic_steps = 3;
  o.grid.directions = 8;
  o.max_iterations = 40;
  return o;
}

// ---------------------------------------------------------------- interpretation

// (pitch, roll) = R^T c / k; ArduPilot's collective c = (theta_0 - ANG_MIN) /
// (ANG_MAX - ANG_MIN); PX4's thrust over [lo, hi]; Rotorflight 12 deg per 1.0
// with SP nose-down.
TEST(StackFitInterpretation, HandWorkedInputs) {
  const double a = 30 * kDeg;
  StackSetup s;
  s.cyclic_axes << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  s.cyclic_gain = 0.5;
  // theta_0 = 5 deg, c = (0.1, 0) rad: R^T c = 0.1 (cos 30, -sin 30).
  const PitchCommand<double> cmd{5 * kDeg, 5 * kDeg + 0.1, 5 * kDeg};

  s.params = ap::Params{};
  s.get<ap::Params>().collective_min_deg = -10;
  s.get<ap::Params>().collective_max_deg = 10;
  StackInputs in = stack_inputs(s, cmd);
  EXPECT_NEAR(in.pitch, 0.1 * std::cos(a) / 0.5, 1e-15);
  EXPECT_NEAR(in.roll, -0.1 * std::sin(a) / 0.5, 1e-15);
  EXPECT_NEAR(in.collective, 0.75, 1e-15);  // (5 + 10) / 20

  s.params = px::Params{};
  s.collective_low = -12 * kDeg;
  s.collective_high = 8 * kDeg;
  in = stack_inputs(s, cmd);
  EXPECT_NEAR(in.pitch, 0.1 * std::cos(a) / 0.5, 1e-15);
  EXPECT_NEAR(in.collective, 17.0 / 20.0, 1e-15);

  s.params = rf::Params{};
  in = stack_inputs(s, cmd);
  const double unit = 12 * kDeg;
  EXPECT_NEAR(in.pitch, -0.1 * std::cos(a) / unit, 1e-15);  // nose-down positive
  EXPECT_NEAR(in.roll, -0.1 * std::sin(a) / unit, 1e-15);
  EXPECT_NEAR(in.collective, 5.0 / 12.0, 1e-15);
}

// Output j's angle goes to servo servo_of_output[j], through output j's calibration.
TEST(StackFitInterpretation, WiringAndCalibrationPerOutput) {
  StackSetup s;
  s.params = px::Params{};
  s.servo_count = 3;
  s.get<px::Params>().trim = {0.1, -0.2, 0.3, 0.0};  // u_j = 0.2 + trim_j at the centre of the curve
  s.get<px::Params>().pitch_curve = {0.2, 0.2, 0.2, 0.2, 0.2};
  s.servo_of_output = {2, 0, 1, 3};
  s.calibration[1].reversed = true;
  s.calibration[2].us_per_rad = 1000;
  ServoAngles<double> phi;
  bool limited = true;
  stack_servo_angles(s, PitchCommand<double>{}, phi, &limited);
  EXPECT_FALSE(limited);
  const double k = 572.9577951308232;
  // pulse_j = 1500 + 500 u_j.
  EXPECT_NEAR(phi[2], 500 * 0.3 / k, 1e-12);      // output 0 -> servo 3
  EXPECT_NEAR(phi[0], -500 * 0.0 / k, 1e-12);     // output 1 -> servo 1, reversed, u = 0
  EXPECT_NEAR(phi[1], 500 * 0.5 / 1000.0, 1e-12); // output 2 -> servo 2, 1000 us/rad
}

// ArduPilot H3_120 with its outputs on servos 3, 1, 2 and output 3 reversed.
// k = 0.5, R = I, H_COL_ANG -10..10; theta_0 = 0, c = (0.1, 0): pitch 0.2,
// roll 0, collective 0.5 -> cs = 0.5:
//   output 1 (-60 deg): 0.45 cos(-60) 0.2 = 0.045 -> n = 2 (0.545) - 1 = 0.09 -> 1545 us
//   output 2 (60 deg):  the same, 1545 us
//   output 3 (180 deg): -0.09 -> n = -0.18 -> 1410 us, reversed: 1500 - 1410 + 1500 = 1590 us
// and the angles (pulse - 1500)/572.958 on servos 3, 1, 2.
TEST(StackFitInterpretation, ArduPilotWiringHandWorked) {
  StackSetup s;
  s.params = ap::Params{};
  ap::Params& p = s.get<ap::Params>();
  p.collective_min_deg = -10;
  p.collective_max_deg = 10;
  p.servo[2].reversed = true;
  s.cyclic_gain = 0.5;
  s.servo_of_output = {2, 0, 1, 3};
  const PitchCommand<double> cmd{0.0, 0.1, 0.0};
  ServoAngles<double> phi;
  bool limited = true;
  stack_servo_angles(s, cmd, phi, &limited);
  EXPECT_FALSE(limited);
  const double k = 572.9577951308232;
  EXPECT_NEAR(phi[2], 45 / k, 1e-12);  // output 1 -> servo 3
  EXPECT_NEAR(phi[0], 45 / k, 1e-12);  // output 2 -> servo 1
  EXPECT_NEAR(phi[1], 90 / k, 1e-12);  // output 3 -> servo 2 (reversed)
}

// Rotorflight CP120 (rates 250, ring 100) with its outputs on servos 2, 3, 1:
// theta_0 = 6 deg, c = (-0.6 deg, 0) -> SP = 0.6/12 = 0.05, SR = 0, SC = 0.5;
// after the rates SP = 0.0125, SC = 0.125, then the default tilt correction
// (neg 10 %) does not act (SC > 0, pos 0):
//   S1 = 0.0625 - 0.0125 = 0.05 -> 1525 us; S2 = S3 = 0.0625 + 0.00625 = 0.06875 -> 1534.375 us.
// With c = (0, 1.2 deg) (SR = 0.1 -> 0.025) instead: S1 = 0.0625,
// S2,3 = 0.0625 +- 0.8660254 0.025 (1531.25 +- 10.825 us).
TEST(StackFitInterpretation, RotorflightWiringHandWorked) {
  StackSetup s;
  s.params = rf::Params{};
  s.cyclic_gain = 12 * kDeg;
  s.servo_of_output = {1, 2, 0, 3};
  const double k = 572.9577951308232;
  ServoAngles<double> phi;
  stack_servo_angles(s, PitchCommand<double>{6 * kDeg, 5.4 * kDeg, 6 * kDeg}, phi);
  EXPECT_NEAR(phi[1], 25 / k, 1e-12);      // output 1 -> servo 2
  EXPECT_NEAR(phi[2], 34.375 / k, 1e-12);  // output 2 -> servo 3
  EXPECT_NEAR(phi[0], 34.375 / k, 1e-12);  // output 3 -> servo 1
  stack_servo_angles(s, PitchCommand<double>{6 * kDeg, 6 * kDeg, 7.2 * kDeg}, phi);
  EXPECT_NEAR(phi[1], 31.25 / k, 1e-12);
  EXPECT_NEAR(phi[2], (31.25 + 500 * 0.86602540 * 0.025) / k, 1e-12);
  EXPECT_NEAR(phi[0], (31.25 - 500 * 0.86602540 * 0.025) / k, 1e-12);
}

// The cyclic axes are the pilots' (docs/model.md eq. 4.6), whatever the
// head's phase: with blade 1 at psi_1 = atan2(-s u_z, s u_x) at theta_t = 0
// (u its feathering axis, s = +1 ccw, -1 cw), the cyclic vector of a unit
// pitch (roll) input is the three-point content of theta_0 - s sin psi
// (theta_0 + s cos psi) at psi = psi_1 and psi_1 + 90 deg:
//   R = s [-sin psi_1  cos psi_1; -cos psi_1  -sin psi_1].
// Table 1 (blade 1 on the right, psi_1 = -90 deg): R = I. The templates'
// horns, 11.5-14 mm out along the grip, turn the plate's phase by about 30
// deg: that turn is the stack's phase setting to fit, not R.
TEST(StackFitInterpretation, CyclicAxesAreThePilots) {
  StackFitOptions o = small_options();
  o.max_iterations = 0;
  StackFit f;
  ASSERT_TRUE(fit_stack(Model<double>(Params{}), FlightStack::ardupilot, o, f));
  EXPECT_NEAR((f.defaults.cyclic_axes - Eigen::Matrix2d::Identity()).norm(), 0, 1e-15);
  for (const bool cw : {false, true}) {
    Params p = named("h3-120");
    if (cw) {
      p.rotor.rotation = Rotation::cw;
      p.rotor.blade.feathering_axis = -p.rotor.blade.feathering_axis;
    }
    const double sign = cw ? -1 : 1;
    const Vec3<double> u = p.rotor.blade.feathering_axis.normalized();
    const double psi1 = std::atan2(-sign * u[2], sign * u[0]);
    Eigen::Matrix2d want;
    want << -std::sin(psi1), std::cos(psi1), -std::cos(psi1), -std::sin(psi1);
    want *= sign;
    ASSERT_TRUE(fit_stack(Model<double>(p), FlightStack::px4, o, f));
    EXPECT_NEAR((f.defaults.cyclic_axes - want).norm(), 0, 1e-15) << (cw ? "cw" : "ccw");
    EXPECT_NEAR((f.best.cyclic_axes - want).norm(), 0, 1e-15) << (cw ? "cw" : "ccw");
  }
}

// The pilots' axes (docs/model.md eq. 3.9 and 4.6): a lateral cyclic a is
// blade 1's pitch theta_0 + s a cos psi in its own azimuth psi = theta_t +
// psi_1 (right roll), a longitudinal one theta_0 - s a sin psi (nose up).
// For every template and its clockwise twin (feathering axis reversed, so
// that positive pitch stays leading edge up), on each stack's fitted
// settings:
//  1. the fit reads the command the exact mixer delivers for `--cyclic-lat
//     a` (`--cyclic-lon a`) as a pure roll (pitch) input of a / k, with the
//     firmware's signs: roll > 0 is right roll in all three stacks, pitch > 0
//     nose up in ArduPilot and PX4, nose down in Rotorflight's SP (1.0 = 12 deg);
//  2. that stick input alone, through the stack's law, wiring and
//     calibration, tilts the plate as the exact mixer does for the harmonic
//     command (direct kinematics, plate tilt angles).
// A swapped axis turns the tilt by 90 deg, a swapped sign by 180 deg.
TEST(StackFitInterpretation, RollAndPitchInputsAreThePilotsAxes) {
  StackFitOptions o = small_options();
  const double a = 3 * kDeg;
  double worst_input = 0, worst_tilt = 0, worst_turn = 0;
  for (const MechanismTemplate& t : mechanism_templates()) {
    for (const bool cw : {false, true}) {
      Params p = t.build();
      if (cw) {
        p.rotor.rotation = Rotation::cw;
        p.rotor.blade.feathering_axis = -p.rotor.blade.feathering_axis;
      }
      const Model<double> m(p);
      for (FlightStack st : {FlightStack::ardupilot, FlightStack::px4, FlightStack::rotorflight}) {
        if (!stack_supports(st, m)) continue;
        const std::string what = std::string(t.name) + (cw ? " cw " : " ccw ") + to_string(st);
        StackFit f;
        ASSERT_TRUE(fit_stack(m, st, o, f)) << what;
        const StackSetup& s = f.best;
        const bool rf = st == FlightStack::rotorflight;
        const double unit = rf ? 12 * kDeg : s.cyclic_gain, pitch_sign = rf ? -1 : 1;
        for (int axis = 0; axis < 2; ++axis) {
          SCOPED_TRACE(what + (axis == 0 ? " lateral" : " longitudinal"));
          const HarmonicCommand<double> h{0.0, axis == 0 ? a : 0.0, axis == 1 ? a : 0.0};
          ServoAngles<double> phi_h;
          PlatePose<double> x_h;
          ASSERT_TRUE(mix(m, h, Closure::exact, phi_h, &x_h));
          // 1. The three-point command that plate delivers, as the fit reads it.
          BladePitch<double> b0, b90;
          double level = 0;
          ASSERT_TRUE(blade_pitch(m, x_h, 0.0, Closure::exact, b0));
          ASSERT_TRUE(blade_pitch(m, x_h, kPi / 2, Closure::exact, b90));
          ASSERT_TRUE(level_pitch(m, x_h.h, level));
          const StackInputs in = stack_inputs(s, PitchCommand<double>{level, b0[0], b90[0]});
          const double roll = axis == 0 ? a / unit : 0.0, pitch = axis == 1 ? pitch_sign * a / unit : 0.0;
          // Measured at most 0.012 of a / unit (the three-point command of a
          // first harmonic at 3 deg); a swapped axis or sign is off by 1.
          EXPECT_NEAR(in.roll, roll, 0.05 * a / unit);
          EXPECT_NEAR(in.pitch, pitch, 0.05 * a / unit);
          worst_input = std::fmax(worst_input, std::fmax(std::abs(in.roll - roll), std::abs(in.pitch - pitch)) / (a / unit));
          // 2. The stick alone through the stack's law.
          ServoAngles<double> phi;
          stack_input_angles(s, StackInputs{roll, pitch, in.collective}, phi);
          PlatePose<double> x;
          ASSERT_TRUE(follow_pose(m, phi_h, x_h, phi, x));
          const TiltAngles<double> want = tilt_angles(m, x_h), got = tilt_angles(m, x);
          const double size = std::hypot(want.sigma_z, want.sigma_x);
          const double off = std::hypot(got.sigma_z - want.sigma_z, got.sigma_x - want.sigma_x) / size;
          const double turn = std::abs(std::remainder(std::atan2(got.sigma_x, got.sigma_z) - std::atan2(want.sigma_x, want.sigma_z), 2 * kPi));
          // Measured: the tilt within 0.18 of its size and 6.1 deg of its
          // direction but on h3-90 with Rotorflight (0.31 and 14.8 deg: its CP
          // types have no 90 deg layout, best error 2.6 deg); a swapped axis
          // is off by 1.41 and 90 deg, a swapped sign by 2 and 180 deg.
          EXPECT_LT(turn, 20 * kDeg);
          EXPECT_LT(off, 0.5) << "tilt (" << got.sigma_z / kDeg << ", " << got.sigma_x / kDeg << ") deg, exact ("
                              << want.sigma_z / kDeg << ", " << want.sigma_x / kDeg << ")";
          worst_tilt = std::fmax(worst_tilt, off);
          worst_turn = std::fmax(worst_turn, turn);
        }
      }
    }
  }
  std::printf("worst: input %.3g of a / k, tilt %.3g of its size, %.3g deg of its direction\n", worst_input, worst_tilt,
              worst_turn / kDeg);
}

// ---------------------------------------------------------------- the evaluation

struct Independent {
  double error_max = 0, error_rms = 0, binding_max = 0, torque_max = 0;
};

// Each grid row again: the stack's angles, the working mode by continuation
// from the design pose, the delivered command; the 4-servo binding and its
// torque from the description in {0} (docs/model.md section 2), not the model's loops.
// The stack's angles for a command written out here, not through the
// fit's own interpretation and wiring: (pitch, roll) = R^T c / k, the
// stack's mix(), output j's pulse (ArduPilot's integer one) through output
// j's calibration onto servo servo_of_output[j].
ServoAngles<double> stack_angles_by_hand(const StackSetup& s, const PitchCommand<double>& cmd) {
  const double cz = cmd.az0 - cmd.collective, cx = cmd.az90 - cmd.collective;
  const Eigen::Matrix2d& R = s.cyclic_axes;
  const double up = (R(0, 0) * cz + R(1, 0) * cx), ur = (R(0, 1) * cz + R(1, 1) * cx);
  stacks::PerServo<double> pulse{};
  int n = 0;
  if (const auto* a = std::get_if<ap::Params>(&s.params)) {
    const double lo = a->collective_min_deg * kDeg, hi = a->collective_max_deg * kDeg;
    const ap::Outputs o = ap::mix(*a, {ur / s.cyclic_gain, up / s.cyclic_gain, (cmd.collective - lo) / (hi - lo)});
    n = o.count;
    for (int j = 0; j < n; ++j) pulse[std::size_t(j)] = o.pulse_firmware_us[std::size_t(j)];  // the integer pulse it writes
  } else if (const auto* x = std::get_if<px::Params>(&s.params)) {
    const double t = (cmd.collective - s.collective_low) / (s.collective_high - s.collective_low);
    const px::Outputs o = px::mix(*x, {ur / s.cyclic_gain, up / s.cyclic_gain, t});
    n = o.count, pulse = o.pulse_us;
  } else {
    const double unit = 12 * kDeg;
    const rf::Outputs o = rf::mix(s.get<rf::Params>(), {ur / unit, -up / unit, cmd.collective / unit});
    n = o.count, pulse = o.pulse_us;
  }
  ServoAngles<double> phi;
  for (int j = 0; j < n; ++j) {
    const stacks::ServoCalibration& c = s.calibration[std::size_t(j)];
    phi[s.servo_of_output[std::size_t(j)]] = (c.reversed ? -1 : 1) * (pulse[std::size_t(j)] - c.centre_us) / c.us_per_rad;
  }
  return phi;
}

Independent recompute(const Params& p, const StackFit& f, const StackSetup& s, double stiffness) {
  const Model<double> m(p);
  Independent r;
  double sum = 0;
  long n = 0;
  for (const PitchCommand<double>& cmd : f.commands) {
    const ServoAngles<double> phi = stack_angles_by_hand(s, cmd);
    PlatePose<double> x;
    EXPECT_TRUE(direct_kinematics(m, phi, x));
    BladePitch<double> b0, b90;
    double level = 0;
    EXPECT_TRUE(blade_pitch(m, x, 0.0, Closure::exact, b0));
    EXPECT_TRUE(blade_pitch(m, x, kPi / 2, Closure::exact, b90));
    EXPECT_TRUE(level_pitch(m, x.h, level));
    const double e[3] = {level - cmd.collective, b0[0] - cmd.az0, b90[0] - cmd.az90};
    for (double v : e) {
      r.error_max = std::fmax(r.error_max, std::abs(v));
      sum += v * v;
      ++n;
    }
    if (p.servo_count != 4) continue;
    const double g = p.plate.guide_azimuth;
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(g, Vec3<double>::UnitY()) * Eigen::AngleAxisd(x.alpha, Vec3<double>::UnitZ()) *
                               Eigen::AngleAxisd(x.beta, Vec3<double>::UnitX()) * Eigen::AngleAxisd(-g, Vec3<double>::UnitY()))
                                  .toRotationMatrix();
    for (int i = 0; i < 4; ++i) {
      const ServoDescription<double>& d = p.servo[i];
      const Vec3<double> B = Vec3<double>(0, p.plate.height + x.h, 0) + R * d.ball;
      const Vec3<double> arm = Eigen::AngleAxisd(phi[i], d.axis) * d.arm;
      const Vec3<double> C = d.pivot + arm;
      const double delta = (B - C).norm() - d.rod;
      const Vec3<double> dC = d.axis.cross(arm);
      r.binding_max = std::fmax(r.binding_max, std::abs(delta));
      r.torque_max = std::fmax(r.torque_max, std::abs(stiffness * delta * (B - C).normalized().dot(dC)));
    }
  }
  r.error_rms = std::sqrt(sum / double(n));
  return r;
}

TEST(StackFitEvaluation, AgreesWithAnIndependentRouteThroughTheMechanism) {
  const std::pair<const char*, FlightStack> cases[] = {{"h3-140", FlightStack::ardupilot},
                                                       {"h4-90", FlightStack::ardupilot},
                                                       {"h3-120", FlightStack::px4},
                                                       {"h3-140", FlightStack::rotorflight}};
  for (const auto& [name, stack] : cases) {
    const Params p = named(name);
    StackFitOptions o = small_options();
    o.rod_stiffness = 5e6;
    StackFit f;
    ASSERT_TRUE(fit_stack(Model<double>(p), stack, o, f));
    for (const auto& [setup, eval] : {std::pair{&f.defaults, &f.at_defaults}, std::pair{&f.best, &f.at_best}}) {
      const Independent r = recompute(p, f, *setup, o.rod_stiffness);
      EXPECT_EQ(eval->rows, long(f.commands.size()));
      EXPECT_EQ(eval->failed, 0);
      EXPECT_NEAR(eval->error_max, r.error_max, 1e-11) << name << " " << to_string(stack);
      EXPECT_NEAR(eval->error_rms, r.error_rms, 1e-11) << name << " " << to_string(stack);
      if (p.servo_count == 4) {
        EXPECT_GT(r.binding_max, 1e-6) << name << ": a linear law binds a 4-servo plate";
        EXPECT_NEAR(eval->binding_max, r.binding_max, 1e-13) << name;
        EXPECT_NEAR(eval->binding_torque_max, r.torque_max, 1e-9 * r.torque_max) << name;
      }
    }
  }
}

// The swash drop is the heave the stack's cyclic causes: for a law whose
// cyclic is a rigid tilt about the centre (PX4's equal arms, no arcsine) on a
// plate whose balls lie on one circle it is second order in the cyclic, and
// ArduPilot's H3_140 convention on a real 140 deg plate heaves at first order.
TEST(StackFitEvaluation, SwashDrop) {
  StackFitOptions o = small_options();
  o.max_iterations = 0;
  StackFit f;
  ASSERT_TRUE(fit_stack(Model<double>(named("h3-140")), FlightStack::ardupilot, o, f));
  EXPECT_EQ(f.defaults.get<ap::Params>().swash_type, ap::SwashType::h3_140);
  EXPECT_GT(f.at_defaults.drop_max, 2e-4);  // ~0.5 mm at 10 deg of cyclic
  EXPECT_LT(f.at_defaults.drop_min, -2e-4);
  EXPECT_NEAR(f.at_defaults.drop_cyclic, o.grid.cyclic_max, 1e-15);
  EXPECT_EQ(f.at_defaults.drop_samples, o.grid.directions);
  ASSERT_TRUE(fit_stack(Model<double>(named("h3-140")), FlightStack::px4, o, f));
  EXPECT_LT(std::fmax(-f.at_defaults.drop_min, f.at_defaults.drop_max), 1e-4);
}

// ---------------------------------------------------------------- the fit

// Never worse than the defaults, and much better, on every template the
// stack can drive; the cyclic limits are inside the workspace.
TEST(StackFitSettings, NeverWorseThanTheDefaults) {
  for (const char* name : {"table1", "h3-120", "h3-140", "h4-90", "h4-45"}) {
    const Params p = named(name);
    const Model<double> m(p);
    for (FlightStack s : {FlightStack::ardupilot, FlightStack::px4, FlightStack::rotorflight}) {
      if (!stack_supports(s, m)) {
        EXPECT_EQ(s, FlightStack::rotorflight);
        EXPECT_EQ(p.servo_count, 4);
        continue;
      }
      const StackFitOptions o = small_options();
      StackFit f;
      ASSERT_TRUE(fit_stack(m, s, o, f)) << name << " " << to_string(s);
      const std::string what = std::string(name) + " " + to_string(s) + " (" + f.variant + ")";
      EXPECT_EQ(f.unreachable, 0) << what;
      // The best settings are a fitted variant's (the defaults are only a
      // fallback), and evaluating them again gives the stored summary.
      EXPECT_NE(f.variant, "the defaults (no variant did better)") << what;
      EXPECT_GT(f.iterations, 0) << what;
      StackEvaluation again;
      ASSERT_TRUE(evaluate_stack(m, f.best, o, again)) << what;
      EXPECT_EQ(again.error_max, f.at_best.error_max) << what;
      EXPECT_EQ(again.error_rms, f.at_best.error_rms) << what;
      EXPECT_LT(f.at_best.error_rms, 0.25 * f.at_defaults.error_rms) << what;
      EXPECT_LT(f.at_best.error_max, 1.5 * kDeg) << what;
      EXPECT_EQ(f.at_best.failed, 0) << what;
      EXPECT_EQ(f.at_best.limited, 0) << what;
      if (p.servo_count == 4) {
        EXPECT_LT(f.at_best.binding_max, f.at_defaults.binding_max) << what;
      }
      // The cyclic limit: inside the workspace circle, within one setting step of it.
      if (s == FlightStack::ardupilot) {
        EXPECT_LE(f.at_best.cyclic_limit, f.workspace_cyclic) << what;
        EXPECT_GT(f.at_best.cyclic_limit, f.workspace_cyclic - f.best.cyclic_gain / 4500) << what;
      } else if (s == FlightStack::rotorflight) {
        EXPECT_LE(f.at_best.cyclic_limit, f.workspace_cyclic * (1 + 1e-9)) << what;
        EXPECT_GT(f.at_best.cyclic_limit, f.workspace_cyclic - 12 * kDeg / 1000 * 1.001) << what;
      }
    }
  }
}

// The progress hook: called on the calling thread, stage by stage (each
// starts at iteration 0, counts up by one to its end, which comes once and
// last), without changing the fit; the best stage's end is the result: its
// name, iterations, stop reason and RMS (3 servos, no failed row: the RMS
// pitch error), and the last report's evaluations are the fit's.
TEST(StackFitSettings, ProgressHookReportsTheFitItDoesNotChange) {
  const Model<double> m(named("h3-120"));
  for (FlightStack s : {FlightStack::px4, FlightStack::rotorflight}) {
    StackFitOptions o = small_options();
    StackFit quiet, loud;
    ASSERT_TRUE(fit_stack(m, s, o, quiet));
    struct Seen {
      int stage, stages, iteration;
      bool done;
      std::string name, stop;
      double rms;
      long evaluations;
    };
    std::vector<Seen> seen;
    const std::thread::id caller = std::this_thread::get_id();
    o.on_progress = [&](const StackFitProgress& p) {
      EXPECT_EQ(std::this_thread::get_id(), caller);
      EXPECT_EQ(p.max_iterations, o.max_iterations);
      seen.push_back({p.stage, p.stages, p.iteration, p.done, std::string(p.name), std::string(p.stop), p.rms,
                      p.evaluations});
    };
    ASSERT_TRUE(fit_stack(m, s, o, loud));
    const std::string what = to_string(s);
    // the same fit, bit for bit
    EXPECT_EQ(loud.variant, quiet.variant) << what;
    EXPECT_EQ(loud.iterations, quiet.iterations) << what;
    EXPECT_EQ(loud.evaluations, quiet.evaluations) << what;
    EXPECT_EQ(loud.at_best.error_rms, quiet.at_best.error_rms) << what;
    EXPECT_EQ(stack_settings_text(loud.best), stack_settings_text(quiet.best)) << what;
    ASSERT_FALSE(seen.empty());
    const int stages = seen.front().stages;
    EXPECT_EQ(stages, s == FlightStack::px4 ? 3 : 6) << what;  // PX4: its gain, then CA_MAX_SVO_THROW off, on; Rotorflight: 6 variants
    int stage = 0, iteration = -1;
    long evaluations = 0;
    const Seen* best = nullptr;
    for (const Seen& x : seen) {
      EXPECT_EQ(x.stages, stages);
      EXPECT_GE(x.evaluations, evaluations) << what;
      evaluations = x.evaluations;
      if (x.done) {
        EXPECT_EQ(x.stage, stage) << what;
        EXPECT_EQ(x.iteration, iteration) << what;
        EXPECT_FALSE(x.stop.empty()) << what;
        if (x.name == loud.variant) best = &x;
        iteration = -1;  // the next report starts a stage
        continue;
      }
      if (iteration < 0) {
        EXPECT_EQ(x.stage, stage + 1) << what;
        EXPECT_EQ(x.iteration, 0) << what;
        stage = x.stage;
      } else {
        EXPECT_EQ(x.stage, stage) << what;
        EXPECT_EQ(x.iteration, iteration + 1) << what;
      }
      iteration = x.iteration;
      EXPECT_TRUE(std::isfinite(x.rms) && x.rms > 0) << what;
    }
    EXPECT_EQ(stage, stages) << what;
    EXPECT_TRUE(seen.back().done) << what;
    EXPECT_EQ(seen.back().evaluations, loud.evaluations) << what;
    ASSERT_NE(best, nullptr) << what << ": no stage named " << loud.variant;
    EXPECT_EQ(best->iteration, loud.iterations) << what;
    EXPECT_EQ(best->stop, loud.stop_reason) << what;
    ASSERT_EQ(loud.at_best.failed, 0) << what;
    EXPECT_NEAR(best->rms, loud.at_best.error_rms, 1e-15) << what;  // the same mean square, one sqrt
  }
}

// The servos' numbering is the file's, not the mechanism's: renumbering
// them in Params (servo 1 <- 3, 2 <- 1, 3 <- 2) moves each stack output to
// the renumbered servo and leaves every error of the defaults and of the
// best settings as it was.
TEST(StackFitSettings, RenumberingTheServosChangesNoError) {
  const Params p = named("h3-120");
  Params q = p;
  q.servo[0] = p.servo[2];
  q.servo[1] = p.servo[0];
  q.servo[2] = p.servo[1];
  for (FlightStack s : {FlightStack::ardupilot, FlightStack::px4, FlightStack::rotorflight}) {
    StackFit a, b;
    ASSERT_TRUE(fit_stack(Model<double>(p), s, small_options(), a));
    ASSERT_TRUE(fit_stack(Model<double>(q), s, small_options(), b));
    const std::string what = to_string(s);
    // Defaults: the same law on the same balls (the wiring follows the
    // servos); their gain k is fitted in another order of arithmetic, which
    // leaves up to 1e-9 of the error (measured): 1e-8 relative.
    EXPECT_NEAR(b.at_defaults.error_max, a.at_defaults.error_max, 1e-8 * a.at_defaults.error_max) << what;
    EXPECT_NEAR(b.at_defaults.error_rms, a.at_defaults.error_rms, 1e-8 * a.at_defaults.error_rms) << what;
    // Best: the same fit up to the optimiser's arithmetic in another order.
    EXPECT_NEAR(b.at_best.error_max, a.at_best.error_max, 1e-6 * a.at_best.error_max) << what;
    EXPECT_NEAR(b.at_best.error_rms, a.at_best.error_rms, 1e-6 * a.at_best.error_rms) << what;
    for (int j = 0; j < 3; ++j) {
      const std::size_t k = std::size_t(j);
      if (s == FlightStack::px4) {
        // PX4's outputs are our servos in order: servo j's angle moves to output j + 1.
        EXPECT_NEAR(b.defaults.get<px::Params>().angle_deg[(k + 1) % 3], a.defaults.get<px::Params>().angle_deg[k], 1e-12)
            << what << ": output " << j;
      } else {
        EXPECT_EQ(b.defaults.servo_of_output[k], (a.defaults.servo_of_output[k] + 1) % 3)
            << what << ": output " << j << " follows its servo";
      }
    }
  }
}

// The workspace circle is reachable at every grid collective and direction,
// and just beyond it some command is not.
TEST(StackFitSettings, WorkspaceCircleIsTheReachableOne) {
  const Model<double> m(named("h3-120"));
  StackFitOptions o = small_options();
  o.max_iterations = 0;
  StackFit f;
  ASSERT_TRUE(fit_stack(m, FlightStack::ardupilot, o, f));
  bool beyond_infeasible = false;
  for (int i = 0; i < o.grid.collective_steps; ++i) {
    const double t0 = grid_value(-o.grid.collective_max, o.grid.collective_max, o.grid.collective_steps, i);
    for (int k = 0; k < 72; ++k) {
      const double psi = grid_direction(72, k);
      EXPECT_TRUE(command_feasible(m, cyclic_command(t0, f.workspace_cyclic, psi), Closure::exact));
      if (!command_feasible(m, cyclic_command(t0, f.workspace_cyclic + 1e-5, psi), Closure::exact))
        beyond_infeasible = true;
    }
  }
  EXPECT_TRUE(beyond_infeasible);
}

TEST(StackFitSettings, RotorflightCannotDriveFourServos) {
  const Model<double> m(named("h4-90"));
  std::string why;
  EXPECT_FALSE(stack_supports(FlightStack::rotorflight, m, &why));
  EXPECT_NE(why.find("4 servos"), std::string::npos);
  StackFit f;
  const Outcome r = fit_stack(m, FlightStack::rotorflight, small_options(), f);
  EXPECT_EQ(r.status.error, Error::invalid_argument);
  EXPECT_EQ(r.why, why);  // stack_supports's reason, as it is
  EXPECT_EQ(r.status.amount, 4);
  EXPECT_TRUE(f.commands.empty());
}

// A refusal is an invalid_argument Outcome (analysis/outcome.hpp) with the
// reason, index and amount stated in stack_fit.hpp.
void expect_refused(const Outcome& r, const char* why, int index = 0, double amount = 0) {
  EXPECT_EQ(r.status.error, Error::invalid_argument) << why;
  EXPECT_EQ(r.why, why);
  EXPECT_EQ(r.status.index, index) << why;
  EXPECT_EQ(r.status.amount, amount) << why;
}

TEST(StackFitSettings, BadOptionsAreRefused) {
  const Model<double> m;
  StackFit f;
  StackEvaluation e;
  e.rows = -3;  // a marker: a refusal leaves the output as it was
  StackFitOptions o = small_options();
  o.grid.directions = 0;
  expect_refused(fit_stack(m, FlightStack::px4, o, f), "stack grid: every count must be at least 1");
  expect_refused(evaluate_stack(m, StackSetup{stacks::default_params(FlightStack::px4)}, o, e),
                 "stack grid: every count must be at least 1");
  EXPECT_EQ(e.rows, -3);
  o = small_options();
  o.calibration[1].us_per_rad = 0;
  expect_refused(fit_stack(m, FlightStack::px4, o, f),
                 "servo 2 calibration: us_per_rad must be finite and non-zero, centre_us finite", 2);
  o = small_options();
  o.calibration[2].centre_us = std::nan("");
  expect_refused(fit_stack(m, FlightStack::px4, o, f),
                 "servo 3 calibration: us_per_rad must be finite and non-zero, centre_us finite", 3);
  o = small_options();
  o.rod_stiffness = -1;
  expect_refused(fit_stack(m, FlightStack::px4, o, f), "rod stiffness must be finite and >= 0", 0, -1);
  o = small_options();
  o.grid.cyclic_max = std::nan("");
  expect_refused(fit_stack(m, FlightStack::px4, o, f), "stack grid: the ranges must be finite and >= 0");
  o = small_options();
  o.max_iterations = -1;
  expect_refused(fit_stack(m, FlightStack::px4, o, f), "max_iterations must be >= 0", 0, -1);
  o = small_options();
  o.regularisation = -0.5;
  expect_refused(fit_stack(m, FlightStack::px4, o, f), "regularisation must be finite and >= 0", 0, -0.5);
  EXPECT_TRUE(f.commands.empty());
}

// The fitted settings printed in the stack's syntax parse back to the same values.
TEST(StackFitSettings, PrintedSettingsParseBack) {
  for (FlightStack s : {FlightStack::ardupilot, FlightStack::px4, FlightStack::rotorflight}) {
    StackFit f;
    ASSERT_TRUE(fit_stack(Model<double>(named("h3-140")), s, small_options(), f));
    const std::string text = stack_settings_text(f.best);
    const stacks::Settings original = stack_settings(f.best);
    stacks::Settings parsed;
    switch (s) {
      case FlightStack::ardupilot: {
        parsed = ap::parse_param_file(text);
        EXPECT_EQ(ap::from_settings(parsed), f.best.get<ap::Params>());
        break;
      }
      case FlightStack::px4: {
        parsed = px::parse_param_set(text);
        px::Params back = px::from_settings(parsed);
        back.output = f.best.get<px::Params>().output;  // the PWM outputs are not CA_ parameters
        EXPECT_EQ(back, f.best.get<px::Params>());
        break;
      }
      case FlightStack::rotorflight: {
        parsed = rf::parse_cli(text);
        EXPECT_EQ(rf::from_settings(parsed), f.best.get<rf::Params>());
        break;
      }
    }
    ASSERT_EQ(parsed.size(), original.size()) << to_string(s);
    for (std::size_t i = 0; i < parsed.size(); ++i) {
      EXPECT_EQ(parsed[i].name, original[i].name);
      EXPECT_EQ(parsed[i].value, original[i].value) << parsed[i].name;
    }
  }
}

// ---------------------------------------------------------------- as pasted into the firmware

// The firmware's arithmetic, transcribed here from the stacks' sources in
// their own types (float, int16_t settings, integer pulses), on settings
// parsed back from the printed text; our laws must give the same pulses.
namespace firmware {

float clampf(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }

// AP_MotorsHeli_Single::move_actuators, AP_MotorsHeli_Swash::calculate and
// rc_write, SRV_Channels::set_output_pwm_trimmed: the pulse of each output.
std::array<int, 4> ardupilot(const ap::Params& q, float roll, float pitch, float coll) {
  const int16_t type = int16_t(q.swash_type), cyc_max = int16_t(q.cyclic_max), col_min = int16_t(q.collective_min_us),
                col_max = int16_t(q.collective_max_us), phang = int16_t(q.phase_angle_deg);
  float a[4] = {0, 0, 0, 0}, s[4] = {1, 1, 1, 1};
  int n = 3;
  if (type == 0) a[0] = float(q.h3_servo1_pos_deg), a[1] = float(q.h3_servo2_pos_deg), a[2] = float(q.h3_servo3_pos_deg);
  if (type == 3) a[0] = -60, a[1] = 60, a[2] = 180;
  if (type == 2) a[0] = -45, a[1] = 45, a[2] = 180, s[0] = s[1] = std::sqrt(2.0f);
  if (type == 4) a[0] = -90, a[1] = 90, a[2] = 180, a[3] = 0, n = 4;
  if (type == 5) a[0] = -45, a[1] = 45, a[2] = -135, a[3] = 135, n = 4;
  const float radius = float(cyc_max) / 4500.0f, total = std::sqrt(roll * roll + pitch * pitch);
  if (total > radius) roll *= radius / total, pitch *= radius / total;
  float cs = clampf(coll, 0, 1) * float(col_max - col_min) * 0.001f + float(col_min - 1000) * 0.001f;
  if (q.collective_reversed) cs = 1.0f - cs;
  const float phase = clampf(float(phang), -30, 30), rad = 3.14159265358979f / 180.0f;
  std::array<int, 4> out{};
  for (int i = 0; i < n; ++i) {
    const float rf = 0.45f * s[i] * std::cos((a[i] + 90.0f - phase) * rad), pf = 0.45f * s[i] * std::cos((a[i] - phase) * rad);
    float u = 2.0f * (rf * roll + pf * pitch + cs) - 1.0f;
    if (q.linear_servo) u = std::asin(0.766044f * clampf(u, -1, 1)) * 1.145916f;
    const uint16_t pwm = uint16_t(1500.0f + 500.0f * u);
    const int16_t trim = int16_t(q.servo[std::size_t(i)].trim_us);
    int v = q.servo[std::size_t(i)].reversed ? 1500 - int(pwm) + trim : int(pwm) - 1500 + trim;
    out[std::size_t(i)] = v < 1000 ? 1000 : (v > 2000 ? 2000 : v);
  }
  return out;
}

// ActuatorEffectivenessHelicopter::updateSetpoint (interpolateN, the
// throw's arcsine, the clip) and a 1000..2000 us output.
std::array<float, 4> px4(const px::Params& q, float roll, float pitch, float thrust) {
  const int n = int(q.servo_count);
  const float pos = thrust * 4.0f;
  const int k = int(clampf(std::trunc(pos), 0, 3));
  const float xl = float(k) / 4.0f, xh = float(k + 1) / 4.0f;
  float c;
  if (thrust <= xl) c = float(q.pitch_curve[std::size_t(k)]);
  else if (thrust > xh) c = float(q.pitch_curve[std::size_t(k + 1)]);
  else c = float(q.pitch_curve[std::size_t(k)]) + (float(q.pitch_curve[std::size_t(k + 1)]) - float(q.pitch_curve[std::size_t(k)])) / 0.25f * (thrust - xl);
  const float theta = float(q.max_servo_throw_deg) * 3.14159265358979f / 180.0f;
  std::array<float, 4> out{};
  for (int i = 0; i < n; ++i) {
    const float a = float(q.angle_deg[std::size_t(i)]) * 3.14159265358979f / 180.0f, L = float(q.arm_length[std::size_t(i)]);
    float u = c + pitch * L * std::cos(a) - roll * L * std::sin(a) + float(q.trim[std::size_t(i)]);
    if (theta > 0) u = std::asin(std::sin(theta) * clampf(u, -1, 1)) / theta;
    u = clampf(u, -1, 1);
    out[std::size_t(i)] = 1500.0f + (q.output[std::size_t(i)].reversed ? -1.0f : 1.0f) * 500.0f * u;
  }
  return out;
}

// mixer.c (input limits, ring, pitch limit, the int16_t phase / 10 in
// whole degrees, rates, geometry and tilt corrections, trims, the swash
// matrix) and servos.c (GEO, REV, scale and limits).
std::array<float, 4> rotorflight(const rf::Params& q, float SR, float SP, float SC) {
  const auto lim = [](float x, const rf::MixerInput& m) { return clampf(x, float(m.min) / 1000.0f, float(m.max) / 1000.0f); };
  SR = lim(SR, q.roll), SP = lim(SP, q.pitch), SC = lim(SC, q.collective);
  float f = 1.0f;
  if (q.swash_ring > 0) {
    const float R = 1.4142135623f - float(int16_t(q.swash_ring)) * 0.004142135623f;
    const float mr = std::max(std::fabs(float(SR < 0 ? q.roll.min : q.roll.max)), 10.0f) / 1000.0f;
    const float mp = std::max(std::fabs(float(SP < 0 ? q.pitch.min : q.pitch.max)), 10.0f) / 1000.0f;
    const float d = std::sqrt((SR / (mr * R)) * (SR / (mr * R)) + (SP / (mp * R)) * (SP / (mp * R)));
    if (d > 1) f = 1 / d;
  }
  if (q.swash_pitch_limit > 0) {
    const float L = std::max({float(q.swash_pitch_limit), std::fabs(float(q.collective.max)) + 500.0f,
                              std::fabs(float(q.collective.min)) + 500.0f}) / 1000.0f;
    const float cl = std::max(L - std::fabs(SC), 0.0f), cyc = std::sqrt(SR * SR + SP * SP) * f;
    if (cyc > cl) f *= cl / cyc;
  }
  SR *= f, SP *= f;
  const int16_t phase = int16_t(q.swash_phase);
  if (phase) {
    const float ang = float(phase / 10) * 3.14159265358979f / 180.0f;  // DECIDEGREES_TO_RADIANS on an int16_t
    const float P = SP, R = SR;
    SP = P * std::cos(ang) - R * std::sin(ang);
    SR = P * std::sin(ang) + R * std::cos(ang);
  }
  SR *= float(q.roll.rate) / 1000.0f, SP *= float(q.pitch.rate) / 1000.0f, SC *= float(q.collective.rate) / 1000.0f;
  const float g = float(q.swash_geo_correction) / 1000.0f;
  SC = SC > 0 ? SC + SC * g : SC - SC * g;
  const float b = SC > 0 ? float(q.collective_tilt_correction_pos) / 100.0f : -float(q.collective_tilt_correction_neg) / 100.0f;
  SC *= clampf(1 + b * (SR * SR + SP * SP), 0, 2);
  SR += float(q.swash_roll_trim) / 1000.0f, SP += float(q.swash_pitch_trim) / 1000.0f, SC += float(q.swash_collective_trim) / 1000.0f;
  const float k = q.swash_type == rf::SwashType::cp120 ? 0.8660254f : q.swash_type == rf::SwashType::cp135 ? 1.0f : 0.866025f;
  const float pk = q.swash_type == rf::SwashType::cp120 ? 0.5f : 1.0f;
  const float s[3] = {0.5f * SC - SP, 0.5f * SC + k * SR + pk * SP, 0.5f * SC - k * SR + pk * SP};
  std::array<float, 4> out{};
  for (int i = 0; i < 3; ++i) {
    const rf::Servo& v = q.servo[std::size_t(i)];
    float x = s[i];
    if (v.geometry_correction) x = std::asin(clampf(x * 0.7660444431f, -1, 1)) * 1.14591559026f;
    if (v.reversed) x = -x;
    out[std::size_t(i)] = float(v.mid_us) + clampf((x > 0 ? float(v.rpos_us) : float(v.rneg_us)) * x, float(v.min_us), float(v.max_us));
  }
  return out;
}

}  // namespace firmware

TEST(StackFitSettings, PastedSettingsTakeInTheFirmwaresArithmetic) {
  const Params p = named("h3-140");
  const Model<double> m(p);
  for (FlightStack s : {FlightStack::ardupilot, FlightStack::px4, FlightStack::rotorflight}) {
    StackFit f;
    ASSERT_TRUE(fit_stack(m, s, small_options(), f)) << to_string(s);
    const std::string text = stack_settings_text(f.best), what = to_string(s);
    test::Sweep sweep(7);
    int samples = 0, off_by_one = 0;
    double worst = 0;
    for (int i = 0; i < 500; ++i) {
      const PitchCommand<double> cmd = cyclic_command(sweep.uniform(-12 * kDeg, 12 * kDeg), sweep.uniform(0, 10 * kDeg),
                                                      sweep.uniform(0, 2 * kPi));
      const StackInputs in = stack_inputs(f.best, cmd);
      ++samples;
      if (s == FlightStack::ardupilot) {
        const ap::Params q = ap::from_settings(ap::parse_param_file(text));
        const std::array<int, 4> fw = firmware::ardupilot(q, float(in.roll), float(in.pitch), float(in.collective));
        const ap::Outputs o = ap::mix(f.best.get<ap::Params>(), {in.roll, in.pitch, in.collective});
        for (int j = 0; j < o.count; ++j) {
          const int d = std::abs(fw[std::size_t(j)] - o.pulse_firmware_us[std::size_t(j)]);
          ASSERT_LE(d, 1) << what << " " << sweep.note(i);  // float against double at a whole us
          off_by_one += d;
        }
      } else if (s == FlightStack::px4) {
        for (const stacks::Settings& parsed : {px::parse_param_set(text), px::parse_qgc_params(stack_qgc_text(f.best))}) {
          px::Params q = px::from_settings(parsed);
          q.output = f.best.get<px::Params>().output;  // the PWM outputs' reversal: not a CA_ parameter
          const std::array<float, 4> fw = firmware::px4(q, float(in.roll), float(in.pitch), float(in.collective));
          const px::Outputs o = px::mix(f.best.get<px::Params>(), {in.roll, in.pitch, in.collective});
          for (int j = 0; j < o.count; ++j) worst = std::fmax(worst, std::abs(fw[std::size_t(j)] - o.pulse_us[std::size_t(j)]));
        }
      } else {
        const rf::Params q = rf::from_settings(rf::parse_cli(text));
        const std::array<float, 4> fw = firmware::rotorflight(q, float(in.roll), float(in.pitch), float(in.collective));
        const rf::Outputs o = rf::mix(f.best.get<rf::Params>(), {in.roll, in.pitch, in.collective});
        for (int j = 0; j < o.count; ++j) worst = std::fmax(worst, std::abs(fw[std::size_t(j)] - o.pulse_us[std::size_t(j)]));
      }
    }
    // Float against double: within 0.02 us (3e-6 of 1500 us plus the
    // arcsine's conditioning); ArduPilot's integer pulses on whole us,
    // off by one in under 2 % of the outputs (where float and double
    // truncate on either side of an integer).
    EXPECT_LT(worst, 0.02) << what;
    EXPECT_LT(off_by_one, samples * 3 / 50) << what;
  }
}

}  // namespace
}  // namespace swashplate
