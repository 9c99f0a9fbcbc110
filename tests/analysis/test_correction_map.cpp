// Correction maps (analysis/correction_map.hpp): the stated bound holds at
// random points off the proof grid (against the exact mixer), the bound is
// not vacuous, the input map is the stack's own linear law, the chosen
// degree is the cheapest that meets the target, and the header's operation
// count is what its text does. The header compiled with the C compiler is
// tests/cli/test_correction_header.py.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/test_util.hpp"
#include "swashplate/analysis/correction_map.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/stacks/registry.hpp"
#include "swashplate/io/templates.hpp"

namespace swashplate {
namespace {

Params named(const char* name) {
  Params p;
  EXPECT_TRUE(mechanism_template(name, p)) << name;
  return p;
}

// A coarser proof grid than the default, to keep the test short; the bound
// accounts for the spacing.
CorrectionOptions options() {
  CorrectionOptions o;
  o.fit.grid.collective_steps = 3;
  o.fit.grid.cyclic_steps = 3;
  o.fit.grid.directions = 8;
  o.collective_steps = 17;
  o.cyclic_steps = 9;
  o.directions = 48;
  return o;
}

// A random point of the envelope's cylinder: uniform inside it, or (when
// `surface`) on its side or its ends, where a least-squares fit errs most.
Vec3<double> random_point(test::Sweep& s, double T, double A, bool surface = false) {
  double a = A * std::sqrt(s.uniform(0, 1)), t0 = s.uniform(-T, T);
  const double psi = s.uniform(0, 2 * kPi);
  if (surface) {
    if (s.uniform(0, 1) < 0.5) a = A;
    else t0 = s.uniform(0, 1) < 0.5 ? -T : T;
  }
  return {t0, a * std::cos(psi), a * std::sin(psi)};
}

struct Case {
  const char* mechanism;
  FlightStack stack;
};

TEST(CorrectionMap, MeetsItsBoundOffTheGrid) {
  const Case cases[] = {{"table1", FlightStack::ardupilot},
                        {"h3-140", FlightStack::px4},
                        {"h3-120", FlightStack::rotorflight},
                        {"h4-90", FlightStack::ardupilot}};
  for (const Case& k : cases) {
    const Model<double> m(named(k.mechanism));
    CorrectionMap c;
    ASSERT_TRUE(fit_correction(m, k.stack, options(), c)) << k.mechanism;
    const std::string what = std::string(k.mechanism) + " " + to_string(k.stack);
    ASSERT_TRUE(c.meets_target) << what;
    EXPECT_LE(c.bound_max + c.float_allowance, 0.05 * kDeg) << what;
    const int n = c.servo_count;
    test::Sweep sweep(1234);
    Vec4<double> worst = Vec4<double>::Zero();
    double worst_linear = 0;
    for (int i = 0; i < 4000; ++i) {
      const Vec3<double> q = random_point(sweep, c.collective_max, c.cyclic_max, i % 2 == 1);
      const PitchCommand<double> cmd{q[0], q[0] + q[1], q[0] + q[2]};
      ServoAngles<double> exact, linear;
      ASSERT_TRUE(mix(m, cmd, Closure::exact, exact)) << sweep.note(i);
      stack_servo_angles(stack_before_output_cast(c.fit.best), cmd, linear);  // the map's input: before the integer cast
      double x[4], phi[4];
      for (int j = 0; j < n; ++j) x[j] = linear[c.fit.best.servo_of_output[std::size_t(j)]];
      evaluate_correction(c, x, phi);
      for (int j = 0; j < n; ++j) {
        const double e = std::abs(phi[j] - exact[c.fit.best.servo_of_output[std::size_t(j)]]);
        ASSERT_LE(e, c.bound[j]) << what << " output " << j << " " << sweep.note(i);
        worst[j] = std::fmax(worst[j], e);
        worst_linear = std::fmax(worst_linear, std::abs(x[j] - exact[c.fit.best.servo_of_output[std::size_t(j)]]));
      }
    }
    // Not vacuous: random points come close to the grid's largest error, and
    // the map removes most of the linear law's.
    for (int j = 0; j < n; ++j) EXPECT_GT(worst[j], 0.5 * c.grid_error[j]) << what << " output " << j;
    EXPECT_LT(worst.head(n).maxCoeff(), 0.1 * worst_linear) << what;
    EXPECT_LE(worst_linear, c.linear_error.head(n).maxCoeff() * 1.01) << what;
  }
}

// x = M cmd + x0 is the stack's own (linear) output, and z = W (x - x0)
// recovers the normalised command.
TEST(CorrectionMap, InputMapIsTheStacksLinearLaw) {
  const Model<double> m(named("h4-45"));
  CorrectionMap c;
  ASSERT_TRUE(fit_correction(m, FlightStack::px4, options(), c));
  EXPECT_LT(c.affine_residual, 1e-12);
  test::Sweep sweep(99);
  for (int i = 0; i < 200; ++i) {
    const Vec3<double> q = random_point(sweep, c.collective_max, c.cyclic_max);
    ServoAngles<double> phi;
    stack_servo_angles(c.fit.best, {q[0], q[0] + q[1], q[0] + q[2]}, phi);
    Vec4<double> x;
    for (int j = 0; j < 4; ++j) x[j] = phi[c.fit.best.servo_of_output[std::size_t(j)]];
    EXPECT_LT((x - c.M * q - c.x0).cwiseAbs().maxCoeff(), 1e-12) << sweep.note(i);
    const Vec3<double> z = c.W * (x - c.x0);
    EXPECT_NEAR(z[0], q[0] / c.collective_max, 1e-9) << sweep.note(i);
    EXPECT_NEAR(z[1], q[1] / c.cyclic_max, 1e-9) << sweep.note(i);
    EXPECT_NEAR(z[2], q[2] / c.cyclic_max, 1e-9) << sweep.note(i);
  }
}

// The degree is the smallest that meets the target: one less does not.
TEST(CorrectionMap, CheapestDegreeThatMeetsTheTarget) {
  const Model<double> m;
  CorrectionOptions o = options();
  CorrectionMap c, lower;
  ASSERT_TRUE(fit_correction(m, FlightStack::ardupilot, o, c));
  ASSERT_TRUE(c.meets_target);
  ASSERT_GT(c.degree, 1);
  o.max_degree = c.degree - 1;
  ASSERT_TRUE(fit_correction(m, FlightStack::ardupilot, o, lower));
  EXPECT_FALSE(lower.meets_target);
  EXPECT_EQ(lower.degree, c.degree - 1);
  EXPECT_GT(lower.bound_max, c.bound_max);
  EXPECT_EQ(c.bound_max, c.bound.head(3).maxCoeff());
  for (int j = 0; j < 3; ++j) EXPECT_DOUBLE_EQ(c.bound[j], c.grid_error[j] + c.interpolation[j]);
  // The monomials: every (a, b, c) with a + b + c <= degree once.
  const std::size_t d = std::size_t(c.degree);
  EXPECT_EQ(c.exponents.size(), (d + 1) * (d + 2) * (d + 3) / 6);
}

// The header's operation count is its text's: '*' and '+'/'-' between terms.
TEST(CorrectionMap, HeaderOperationCount) {
  const Model<double> m;
  CorrectionMap c;
  ASSERT_TRUE(fit_correction(m, FlightStack::rotorflight, options(), c));
  const std::string h = correction_header(c, "Table 1");
  const std::size_t b = h.find("static inline void swash_correction(");
  const std::size_t e = h.find("\n}\n", b);
  ASSERT_NE(b, std::string::npos);
  const std::string body = h.substr(b, e - b);
  int mul = 0, add = 0;
  for (std::size_t i = 1; i + 1 < body.size(); ++i) {
    if (body[i] == '*' && body[i - 1] == ' ' && body[i + 1] == ' ') ++mul;
    // Binary + and -: " + " and " - " (a constant's own sign is not an operation).
    if ((body[i] == '+' || body[i] == '-') && body[i - 1] == ' ' && body[i + 1] == ' ') ++add;
  }
  EXPECT_EQ(mul, c.multiplications);
  EXPECT_EQ(add, c.additions);
  EXPECT_NE(h.find("#define SWASH_CORRECTION_OUTPUTS 3"), std::string::npos);
  EXPECT_NE(h.find("set swash_type = "), std::string::npos);  // the linear settings in the comment
}

// The firmware's integer arithmetic through the map. ArduPilot on a 140 deg
// plate: the map fed the stack's pulse before rc_write's cast (as a float),
// its output truncated to whole us as the firmware writes it, stays within
// bound_at_placement; fed the firmware's integer pulses instead, within
// bound_fed_integer_pulses; and the integer pulses' share is not vacuous.
// Rotorflight's whole-degree phase: the map goes on the law the firmware
// computes, so its bound holds at that law's pulses.
TEST(CorrectionMap, FirmwareIntegerPulsesThroughTheMap) {
  const Case cases[] = {{"h3-140", FlightStack::ardupilot}, {"h3-120", FlightStack::rotorflight}};
  for (const Case& k : cases) {
    const Model<double> m(named(k.mechanism));
    CorrectionMap c;
    ASSERT_TRUE(fit_correction(m, k.stack, options(), c)) << k.mechanism;
    const std::string what = std::string(k.mechanism) + " " + to_string(k.stack);
    const int n = c.servo_count;
    const StackSetup& L = c.fit.best;
    EXPECT_NEAR(c.output_quantisation, 1.0 / L.calibration[0].us_per_rad, 1e-15) << what;
    EXPECT_GT(c.input_gain, 0.5) << what;
    EXPECT_LT(c.input_gain, 4.0) << what;
    EXPECT_EQ(c.bound_at_placement, c.bound_max + c.float_allowance + c.output_quantisation);
    test::Sweep sweep(4321);
    double worst = 0, worst_fed_int = 0;
    for (int i = 0; i < 3000; ++i) {
      const Vec3<double> q = random_point(sweep, c.collective_max, c.cyclic_max, i % 2 == 1);
      const PitchCommand<double> cmd{q[0], q[0] + q[1], q[0] + q[2]};
      ServoAngles<double> exact;
      ASSERT_TRUE(mix(m, cmd, Closure::exact, exact)) << sweep.note(i);
      const StackInputs in = stack_inputs(L, cmd);
      double before_cast[4] = {0, 0, 0, 0}, integer[4] = {0, 0, 0, 0};
      if (k.stack == FlightStack::ardupilot) {
        // AP_MotorsHeli_Swash: the float pulse, and the firmware's uint16_t of it (trim added after).
        const stacks::ardupilot::Outputs o = stacks::ardupilot::mix(L.get<stacks::ardupilot::Params>(), {in.roll, in.pitch, in.collective});
        for (int j = 0; j < n; ++j) {
          before_cast[j] = double(float(o.pulse_us[std::size_t(j)]));
          integer[j] = o.pulse_firmware_us[std::size_t(j)];
        }
      } else {
        const stacks::rotorflight::Outputs o = stacks::rotorflight::mix(L.get<stacks::rotorflight::Params>(), {in.roll, in.pitch, in.collective});
        for (int j = 0; j < n; ++j) {
          before_cast[j] = double(float(o.pulse_us[std::size_t(j)]));
          integer[j] = std::trunc(o.pulse_us[std::size_t(j)]);
        }
      }
      double x[4], xi[4], phi[4], phi_i[4];
      for (int j = 0; j < n; ++j) {
        x[j] = stacks::pulse_to_angle(L.calibration[std::size_t(j)], before_cast[j]);
        xi[j] = stacks::pulse_to_angle(L.calibration[std::size_t(j)], integer[j]);
      }
      evaluate_correction(c, x, phi);
      evaluate_correction(c, xi, phi_i);
      for (int j = 0; j < n; ++j) {
        const stacks::ServoCalibration& cal = L.calibration[std::size_t(j)];
        // The map's pulse written as the firmware writes it: truncated to whole us.
        const double written = stacks::pulse_to_angle(cal, std::trunc(stacks::angle_to_pulse(cal, phi[j])));
        const double written_i = stacks::pulse_to_angle(cal, std::trunc(stacks::angle_to_pulse(cal, phi_i[j])));
        const double want = exact[L.servo_of_output[std::size_t(j)]];
        ASSERT_LE(std::abs(written - want), c.bound_at_placement) << what << " output " << j << " " << sweep.note(i);
        ASSERT_LE(std::abs(written_i - want), c.bound_fed_integer_pulses) << what << " output " << j << " " << sweep.note(i);
        worst = std::fmax(worst, std::abs(written - want));
        worst_fed_int = std::fmax(worst_fed_int, std::abs(written_i - want));
      }
    }
    // The integer pulses are what the bound must carry: the map's own bound alone is exceeded.
    EXPECT_GT(worst, c.bound_max + c.float_allowance) << what;
    EXPECT_GT(worst_fed_int, worst) << what;
  }
}

// The proof grid is the one requested: collective_steps x cyclic_steps x
// directions nodes, spaced 2 T / (steps - 1), A / (steps - 1) and 2 pi /
// directions (both ends of the collective and cyclic ranges are nodes), and
// the header states that grid. Hand-worked for 17 x 9 x 48 on the default
// envelope: T = 12 deg, A = 10 deg: h = 1.5 deg, 1.25 deg, 7.5 deg.
TEST(CorrectionMap, ProofGridIsTheRequestedGrid) {
  const Model<double> m;
  const CorrectionOptions o = options();
  CorrectionMap c;
  ASSERT_TRUE(fit_correction(m, FlightStack::ardupilot, o, c));
  ASSERT_EQ(o.collective_steps, 17);
  ASSERT_EQ(o.cyclic_steps, 9);
  ASSERT_EQ(o.directions, 48);
  ASSERT_NEAR(c.collective_max, 12 * kDeg, 1e-15);
  ASSERT_NEAR(c.cyclic_max, 10 * kDeg, 1e-15);
  EXPECT_EQ(c.grid_points, 17L * 9 * 48);
  EXPECT_NEAR(c.step_collective, 1.5 * kDeg, 1e-16);
  EXPECT_NEAR(c.step_cyclic, 1.25 * kDeg, 1e-16);
  EXPECT_NEAR(c.step_direction, 7.5 * kDeg, 1e-16);
  const std::string h = correction_header(c, "Table 1");
  EXPECT_NE(h.find("the largest error on a 17 x 9 x 48 grid (collective x cyclic x direction)"), std::string::npos)
      << h.substr(0, 1200);
  // Another grid, another header: 5 x 3 x 12.
  CorrectionOptions o2 = o;
  o2.collective_steps = 5;
  o2.cyclic_steps = 3;
  o2.directions = 12;
  o2.max_degree = 2;  // the grid, not the fit, is what is checked here
  ASSERT_TRUE(fit_correction(m, FlightStack::ardupilot, o2, c));
  EXPECT_EQ(c.grid_points, 5L * 3 * 12);
  EXPECT_NEAR(c.step_collective, 6 * kDeg, 1e-16);
  EXPECT_NEAR(c.step_cyclic, 5 * kDeg, 1e-16);
  EXPECT_NEAR(c.step_direction, 30 * kDeg, 1e-16);
  EXPECT_NE(correction_header(c, "Table 1").find("on a 5 x 3 x 12 grid"), std::string::npos);
}

// A refusal is an invalid_argument Outcome (analysis/outcome.hpp) with the
// reason, index and amount stated in correction_map.hpp; `c` is left alone.
void expect_refused(const Outcome& r, const char* why, double amount = 0) {
  EXPECT_EQ(r.status.error, Error::invalid_argument) << why;
  EXPECT_EQ(r.why, why);
  EXPECT_EQ(r.status.index, 0) << why;
  EXPECT_EQ(r.status.amount, amount) << why;
}

TEST(CorrectionMap, BadOptionsAreRefused) {
  const Model<double> m;
  CorrectionMap c;
  c.degree = -7;  // a marker: a refusal leaves the output as it was
  CorrectionOptions o = options();
  o.directions = 3;
  expect_refused(fit_correction(m, FlightStack::px4, o, c),
                 "correction grid: at least 2 collectives, 2 cyclic magnitudes and 4 directions");
  o = options();
  o.cyclic_steps = 1;
  expect_refused(fit_correction(m, FlightStack::px4, o, c),
                 "correction grid: at least 2 collectives, 2 cyclic magnitudes and 4 directions");
  o = options();
  o.target = 0;
  expect_refused(fit_correction(m, FlightStack::px4, o, c), "correction target must be > 0", 0);
  o.target = -1e-3;
  expect_refused(fit_correction(m, FlightStack::px4, o, c), "correction target must be > 0", -1e-3);
  o = options();
  o.max_degree = 13;
  expect_refused(fit_correction(m, FlightStack::px4, o, c), "correction max_degree must be in 1..12", 13);
  o.max_degree = 0;
  expect_refused(fit_correction(m, FlightStack::px4, o, c), "correction max_degree must be in 1..12", 0);
  o = options();
  o.fit.grid.cyclic_max = 0;
  expect_refused(fit_correction(m, FlightStack::px4, o, c),
                 "correction envelope: collective_max and cyclic_max must be > 0");
  // What fit_stack refuses, refused with fit_stack's reason.
  o = options();
  o.fit.rod_stiffness = -2;
  expect_refused(fit_correction(m, FlightStack::px4, o, c), "rod stiffness must be finite and >= 0", -2);
  EXPECT_EQ(c.degree, -7);
  // An envelope beyond the workspace: the mixer's failure, with no reason of its own.
  o = options();
  o.fit.grid.cyclic_max = 40 * kDeg;
  const Outcome beyond = fit_correction(m, FlightStack::px4, o, c);
  EXPECT_FALSE(beyond.ok());
  EXPECT_NE(beyond.status.error, Error::invalid_argument);
  EXPECT_EQ(error_class(beyond.status.error), ErrorClass::mechanism);
  EXPECT_TRUE(beyond.why.empty());
  EXPECT_EQ(c.degree, -7);
}

}  // namespace
}  // namespace swashplate
