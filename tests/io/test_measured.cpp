// The measured form (io/measured.hpp, docs/params.md "The measured form"):
// what each measured quantity means, recomputed from the expanded vectors by
// the test's own formulas; a hand-worked servo; every template's measured
// file and its vector form (`swash params --expand`) giving the same
// mechanism bit for bit and identical outputs; Table 1's measured form within
// round-off of the paper's vectors; measure() as expand()'s inverse; and the
// file's rules: one form per table, missing keys, near-unit axes.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support/random_mechanism.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/io/measured.hpp"
#include "swashplate/io/params_file.hpp"
#include "swashplate/io/templates.hpp"

namespace swashplate {
namespace {

using V = Vec3<double>;
constexpr double kPi = 3.14159265358979323846;

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }
double azimuth(const V& v) { return std::atan2(-v[2], v[0]); }
V radial(double psi) { return {std::cos(psi), 0, -std::sin(psi)}; }

// Every number of a description (the same list as test_params_file's).
std::vector<double> numbers(const Params& p) {
  std::vector<double> v;
  auto add3 = [&](const V& x) { v.insert(v.end(), {x[0], x[1], x[2]}); };
  v.push_back(p.gravity);
  v.insert(v.end(), {p.plate.height, p.plate.guide_azimuth, p.plate.mass});
  add3(p.plate.inertia);
  for (int i = 0; i < p.servo_count; ++i) {
    const ServoDescription<double>& s = p.servo[i];
    add3(s.pivot), add3(s.axis), add3(s.arm), add3(s.ball);
    v.insert(v.end(), {s.rod, s.travel_min, s.travel_max, s.mass});
    add3(s.com);
    v.insert(v.end(), {s.inertia, s.rod_mass});
  }
  const RotorDescription<double>& r = p.rotor;
  v.insert(v.end(), {double(r.blades), r.hub_height, double(int(r.ring_yaw)), r.driver_azimuth, r.ring_mass,
                     double(int(r.rotation))});
  add3(r.ring_inertia);
  const BladeDescription<double>& b = r.blade;
  add3(b.feathering_axis), add3(b.horn), add3(b.ring_ball);
  v.insert(v.end(), {b.link, b.link_mass, b.grip_mass});
  add3(b.grip_com), add3(b.grip_inertia);
  v.push_back(b.blade_mass);
  add3(b.blade_com), add3(b.blade_inertia);
  v.push_back(double(p.servo_count));
  return v;
}

Params parse_ok(const std::string& text, std::vector<ParamsFileError>* warnings = nullptr) {
  Params p{ParamsNoInit{}};
  std::vector<ParamsFileError> errors;
  EXPECT_TRUE(parse_params(text, "t.toml", p, errors, warnings)) << (errors.empty() ? "" : errors[0].what());
  return p;
}

// The meaning of every measured quantity, recomputed from the vectors with
// formulas of this test (not measured.cpp's): 1e-15 m and rad (a few ulp).
void expect_means(const MeasuredParams& m, const Params& p, const std::string& what) {
  constexpr double tol = 1e-15;
  for (int i = 0; i < p.servo_count; ++i) {
    SCOPED_TRACE(what + " servo " + std::to_string(i + 1));
    const MeasuredServo& q = m.servo[i];
    const ServoDescription<double>& s = p.servo[i];
    // The axis is a horizontal unit vector and the arm is perpendicular to it,
    // so the pivot is the arm's hub.
    EXPECT_NEAR(s.axis.norm(), 1.0, tol);
    EXPECT_EQ(s.axis[1], 0.0);
    EXPECT_NEAR(s.axis.dot(s.arm), 0.0, tol * 1e-2);
    EXPECT_NEAR(std::hypot(s.pivot[0], s.pivot[2]), q.axis_distance, tol * 1e-1);
    EXPECT_NEAR(wrap(azimuth(s.pivot) - q.axis_azimuth), 0.0, 2 * tol);
    EXPECT_EQ(s.pivot[1], q.axis_height);
    // The axis line against the ball's radial: tangential 90 deg, radial 0, or the angle (mod 180 deg).
    const double psi_b = azimuth(s.ball);
    const double g = std::atan2(s.axis.dot(V(-std::sin(psi_b), 0, -std::cos(psi_b))), s.axis.dot(radial(psi_b)));
    const double want = q.orientation == AxisOrientation::tangential ? kPi / 2
                        : q.orientation == AxisOrientation::radial   ? 0.0
                                                                      : q.axis_angle;
    EXPECT_NEAR(std::sin(g - want), 0.0, 2 * tol);
    // The arm: its length, its angle above level, pointing toward the plate ball.
    EXPECT_NEAR(s.arm.norm(), q.arm_length, tol * 1e-1);
    EXPECT_NEAR(std::asin(s.arm[1] / s.arm.norm()), q.arm_angle, tol);
    const V to_ball = V(0, p.plate.height, 0) + s.ball - s.pivot;
    const V across = to_ball - to_ball.dot(s.axis) * s.axis;
    EXPECT_GT(V(s.arm[0], 0, s.arm[2]).dot(V(across[0], 0, across[2])), 0.0);
    // phi > 0 raises the arm's ball: d C / d phi = a x c points up.
    EXPECT_GT(s.axis.cross(s.arm)[1], 0.0);
    // The plate ball.
    EXPECT_NEAR(std::hypot(s.ball[0], s.ball[2]), q.ball_radius, tol * 1e-1);
    EXPECT_NEAR(wrap(psi_b - q.ball_azimuth), 0.0, 2 * tol);
    EXPECT_EQ(s.ball[1], q.ball_height);
    EXPECT_EQ(s.rod, q.rod);
    if (p.has_mass_data) {
      EXPECT_NEAR(s.com.norm(), std::abs(q.arm_com), tol * 1e-1);
      EXPECT_NEAR(s.com.cross(s.arm).norm(), 0.0, tol * 1e-3);
    }
  }
  SCOPED_TRACE(what + " blade");
  const MeasuredBlade& b = m.blade;
  const BladeDescription<double>& d = p.rotor.blade;
  const double sgn = p.rotor.rotation == Rotation::cw ? -1 : 1;
  // Blade 1 extends along s u, horizontal, at its azimuth.
  EXPECT_NEAR(d.feathering_axis.norm(), 1.0, tol);
  EXPECT_EQ(d.feathering_axis[1], 0.0);
  EXPECT_NEAR(wrap(azimuth(sgn * d.feathering_axis) - b.azimuth), 0.0, 2 * tol);
  // The leading edge: where a point of the blade moves, e_y x (s u) times the
  // turning sense s. theta > 0 turns it up: u x lead has +y.
  const V out = sgn * d.feathering_axis;
  const V lead = sgn * V(0, 1, 0).cross(out);
  EXPECT_NEAR(d.feathering_axis.cross(lead)[1], 1.0, tol);
  EXPECT_NEAR(d.horn.dot(out), b.horn_offset, tol * 1e-1);
  EXPECT_NEAR(d.horn.dot(lead), b.horn_side == HornSide::leading ? b.horn_length : -b.horn_length, tol * 1e-1);
  EXPECT_EQ(d.horn[1], b.horn_height);
  EXPECT_NEAR(std::hypot(d.ring_ball[0], d.ring_ball[2]), b.ring_ball_radius, tol * 1e-1);
  EXPECT_NEAR(wrap(azimuth(d.ring_ball) - b.ring_ball_azimuth), 0.0, 2 * tol);
  EXPECT_EQ(d.ring_ball[1], b.ring_ball_height);
}

TEST(Measured, HandWorkedServo) {
  // A servo on the left (azimuth 90 deg): its arm's hub 40 mm out, 10 mm up,
  // a tangential output axis, a 15 mm arm level at neutral, the plate's ball
  // 30 mm out at 90 deg; H = 60 mm. By hand: K = (0, 10, -40) mm; the ball
  // at (0, 60, -30) mm is toward the shaft, so the arm points along +Z0:
  // c = (0, 0, 15) mm; a = p x e_y = (0,0,1) x (0,1,0) = (-1, 0, 0).
  MeasuredServo m;
  m.axis_azimuth = 90 * kDeg, m.axis_distance = 0.040, m.axis_height = 0.010;
  m.orientation = AxisOrientation::tangential;
  m.arm_length = 0.015, m.arm_angle = 0;
  m.ball_radius = 0.030, m.ball_azimuth = 90 * kDeg, m.ball_height = 0;
  m.rod = 0.05, m.arm_com = 0.006;
  ServoDescription<double> s;
  MeasuredError e;
  ASSERT_TRUE(expand_servo(m, 0.060, s, e));
  EXPECT_EQ(s.pivot, V(0, 0.010, -0.040));
  EXPECT_EQ(s.axis, V(-1, 0, 0));
  EXPECT_EQ(s.arm, V(0, 0, 0.015));
  EXPECT_EQ(s.ball, V(0, 0, -0.030));
  EXPECT_NEAR((s.com - V(0, 0, 0.006)).norm(), 0, 1e-18);
  // 30 deg up: c = 15 (0, sin 30, cos 30) mm (exact sines of 30 deg).
  m.arm_angle = 30 * kDeg;
  ASSERT_TRUE(expand_servo(m, 0.060, s, e));
  EXPECT_EQ(s.arm, V(0, 0.015 * 0.5, 0.015 * (std::sqrt(3.0) / 2)));
  // The ball straight across the axis from the hub: no side for the arm.
  m.orientation = AxisOrientation::radial;
  m.axis_distance = 0.030;
  EXPECT_FALSE(expand_servo(m, 0.060, s, e));
  EXPECT_EQ(e.key, "servo[1].axis_orientation");
}

TEST(Measured, HandWorkedBlade) {
  // Blade 1 at the nose (0 deg), ccw: it moves toward the left (+90 deg), so
  // its leading edge faces -Z0; a leading horn 20 mm across, 10 mm out, 2 mm
  // up: E^0 = (0.010, 0.002, -0.020). Clockwise: u = -e_x, the leading edge
  // faces +Z0.
  MeasuredBlade b;
  b.azimuth = 0, b.horn_length = 0.020, b.horn_side = HornSide::leading, b.horn_offset = 0.010;
  b.horn_height = 0.002, b.ring_ball_radius = 0.025, b.ring_ball_azimuth = 90 * kDeg, b.ring_ball_height = 0.008;
  BladeDescription<double> d;
  expand_blade(b, Rotation::ccw, d);
  EXPECT_EQ(d.feathering_axis, V(1, 0, 0));
  EXPECT_EQ(d.horn, V(0.010, 0.002, -0.020));
  EXPECT_EQ(d.ring_ball, V(0, 0.008, -0.025));
  expand_blade(b, Rotation::cw, d);
  EXPECT_EQ(d.feathering_axis, V(-1, 0, 0));
  EXPECT_EQ(d.horn, V(0.010, 0.002, 0.020));
  b.horn_side = HornSide::trailing;
  expand_blade(b, Rotation::cw, d);
  EXPECT_EQ(d.horn, V(0.010, 0.002, -0.020));
}

TEST(Measured, ExactSinesOfTheUsualAngles) {
  // Multiples of 30 and 45 deg give the numbers as typed (Table 1's sqrt(3)/2);
  // other angles std::sin/cos.
  for (int k = -24; k <= 24; ++k) {
    double s, c;
    exact_sincos(k * 15 * kDeg, s, c);
    // std::sin of the rounded angle is off by up to 2 ulp of 0.5 (4.4e-16).
    EXPECT_NEAR(s, std::sin(k * 15 * kDeg), 5e-16) << k;
    EXPECT_NEAR(c, std::cos(k * 15 * kDeg), 5e-16) << k;
    if (k % 6 == 0) {
      EXPECT_TRUE(s == 0 || c == 0) << k;
    }
    if (k % 2 == 0 && k % 6 != 0) {
      EXPECT_TRUE(std::abs(s) == 0.5 || std::abs(c) == 0.5) << k;
    }
  }
  double s, c;
  exact_sincos(0.3, s, c);
  EXPECT_EQ(s, std::sin(0.3));
  EXPECT_EQ(c, std::cos(0.3));
}

// A few outputs of a mechanism: mixer angles and pose, direct kinematics,
// blade pitches and inverse-dynamics torques.
std::vector<double> outputs(const Params& p) {
  const Model<double> m(p);
  EXPECT_TRUE(m.valid);
  std::vector<double> v;
  for (const PitchCommand<double> cmd : {PitchCommand<double>{0.05, 0.08, 0.02}, PitchCommand<double>{-0.1, -0.05, -0.15},
                                         PitchCommand<double>{0.12, 0.2, 0.1}}) {
    ServoAngles<double> phi;
    PlatePose<double> x, y;
    const Status<double> s = mix(m, cmd, Closure::exact, phi, &x);
    v.push_back(double(int(s.error)));
    if (!s) continue;
    v.insert(v.end(), {phi[0], phi[1], phi[2], phi[3], x.h, x.alpha, x.beta});
    EXPECT_TRUE(direct_kinematics(m, phi, y).ok());
    v.insert(v.end(), {y.h, y.alpha, y.beta});
    BladePitch<double> b;
    EXPECT_TRUE(blade_pitch(m, x, 0.7, Closure::exact, b).ok());
    for (int k = 0; k < m.rotor.blades; ++k) v.push_back(b[k]);
  }
  return v;
}

TEST(Measured, EveryTemplateIsItsVectorFormExactly) {
  // Every template is written in the measured form; its file, read back, is
  // exactly build(); the vector form of that file (`params --expand`, i.e.
  // params_to_toml), read back, is the same mechanism bit for bit, with
  // identical outputs; and each measured quantity means what it says.
  for (const MechanismTemplate& t : mechanism_templates()) {
    SCOPED_TRACE(std::string(t.name));
    const MeasuredParams m = t.measured();
    Params e{ParamsNoInit{}};
    MeasuredError err;
    ASSERT_TRUE(expand(m, e, err)) << err.key << ": " << err.message;
    const Params built = t.build();
    const std::string measured_text = measured_to_toml(m, true, t.name);
    const Params from_measured = parse_ok(measured_text);
    const Params from_vectors = parse_ok(params_to_toml(from_measured));
    EXPECT_EQ(numbers(from_measured), numbers(e));
    EXPECT_EQ(numbers(from_vectors), numbers(from_measured));
    EXPECT_EQ(outputs(from_vectors), outputs(from_measured));
    if (t.written_measured) {
      EXPECT_EQ(numbers(built), numbers(e));
      EXPECT_EQ(outputs(built), outputs(from_measured));
    } else {
      // Table 1: the paper's vectors, and its measured form within round-off.
      const std::vector<double> a = numbers(built), b = numbers(e);
      ASSERT_EQ(a.size(), b.size());
      // 2 ulp of a unit axis's components (measured: 1 ulp).
      for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 2.3e-16) << k;
      const std::vector<double> oa = outputs(built), ob = outputs(e);
      ASSERT_EQ(oa.size(), ob.size());
      for (std::size_t k = 0; k < oa.size(); ++k) EXPECT_NEAR(oa[k], ob[k], 1e-13) << k;
    }
    expect_means(m, e, std::string(t.name));
    // Its lengths and angles are written as a person types them.
    EXPECT_NE(measured_text.find(" mm\""), std::string::npos);
    EXPECT_NE(measured_text.find(" deg\""), std::string::npos);
  }
}

TEST(Measured, MeasureIsTheInverseOfExpand) {
  // measure(expand(m)) = m to round-off on every template; expand(measure(p))
  // = p on every mechanism whose vectors have a measured form (random
  // mechanisms with tilted axes have none, and say which vector).
  for (const MechanismTemplate& t : mechanism_templates()) {
    SCOPED_TRACE(std::string(t.name));
    const Params p = t.build();
    MeasuredParams m;
    MeasuredError err;
    ASSERT_TRUE(measure(p, m, err)) << err.key << ": " << err.message;
    Params q{ParamsNoInit{}};
    ASSERT_TRUE(expand(m, q, err));
    const std::vector<double> a = numbers(p), b = numbers(q);
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 2.3e-16) << k;
    const MeasuredParams orig = t.measured();
    for (int i = 0; i < p.servo_count; ++i) {
      EXPECT_NEAR(wrap(m.servo[i].axis_azimuth - orig.servo[i].axis_azimuth), 0, 1e-15);
      EXPECT_NEAR(m.servo[i].axis_distance, orig.servo[i].axis_distance, 1e-17);
      EXPECT_EQ(m.servo[i].orientation, orig.servo[i].orientation);
      EXPECT_NEAR(m.servo[i].arm_length, orig.servo[i].arm_length, 1e-17);
      EXPECT_NEAR(m.servo[i].arm_angle, orig.servo[i].arm_angle, 1e-15);
      EXPECT_NEAR(m.servo[i].arm_com, orig.servo[i].arm_com, 1e-17);
    }
    EXPECT_EQ(m.blade.horn_side, orig.blade.horn_side);
    EXPECT_NEAR(m.blade.horn_length, orig.blade.horn_length, 1e-17);
    EXPECT_NEAR(wrap(m.blade.azimuth - orig.blade.azimuth), 0, 1e-15);
  }
  int measured = 0, refused = 0;
  for (const test::MechanismCase& c : test::mechanism_cases()) {
    if (!c.random) continue;
    MeasuredParams m;
    MeasuredError err;
    if (!measure(c.params, m, err)) {
      ++refused;
      EXPECT_FALSE(err.key.empty());
      EXPECT_FALSE(err.message.empty());
      continue;
    }
    ++measured;
    Params q{ParamsNoInit{}};
    ASSERT_TRUE(expand(m, q, err));
    const Model<double> a(c.params), b(q);
    ASSERT_TRUE(b.valid) << c.name;
    EXPECT_NEAR((a.phi_ref.phi - b.phi_ref.phi).cwiseAbs().maxCoeff(), 0, 1e-12) << c.name;
  }
  EXPECT_GT(refused, 0);
  std::cout << "[ measured ] random mechanisms: " << measured << " with a measured form, " << refused << " without\n";
}

// measure() refuses the vectors the measured form cannot state, naming the
// vector, and accepts the same description within round-off of it: a tilted
// servo axis, an axis whose phi > 0 lowers an arm pointing toward its plate
// ball, the arm's centre of mass 1 mm off the arm (1e-17 m off: accepted),
// an arm not perpendicular to its axis that carries a centre of mass, a
// tilted feathering axis.
TEST(Measured, RefusalsNameTheVector) {
  const Params base = Params::table1();
  MeasuredParams m;
  MeasuredError err;
  ASSERT_TRUE(measure(base, m, err)) << err.key << ": " << err.message;
  auto refused = [&](const Params& p, const std::string& key) {
    MeasuredParams out;
    MeasuredError e;
    EXPECT_FALSE(measure(p, out, e)) << key;
    EXPECT_EQ(e.key, key);
    EXPECT_FALSE(e.message.empty());
  };
  Params p = base;
  p.servo[1].axis = V(p.servo[1].axis[0], 0.05, p.servo[1].axis[2]).normalized();
  refused(p, "servo[2].axis");
  p = base;
  p.servo[0].axis = -p.servo[0].axis;
  refused(p, "servo[1].axis");
  // The arm's centre of mass: 1 mm across the arm (along the axis).
  p = base;
  ASSERT_GT(p.servo[2].com.norm(), 0);
  p.servo[2].com += 1e-3 * p.servo[2].axis;
  refused(p, "servo[3].com");
  p = base;
  p.servo[2].com += 1e-17 * p.servo[2].axis;
  EXPECT_TRUE(measure(p, m, err)) << err.key << ": " << err.message;
  // An arm 10 deg out of the plane normal to its axis, with its centre of mass on it.
  p = base;
  const V a = p.servo[0].axis, c = p.servo[0].arm;
  p.servo[0].arm = std::cos(10 * kPi / 180) * c + std::sin(10 * kPi / 180) * c.norm() * a;
  p.servo[0].com = p.servo[0].arm * (base.servo[0].com.norm() / c.norm());
  refused(p, "servo[1].arm");
  p = base;
  p.rotor.blade.feathering_axis = V(p.rotor.blade.feathering_axis[0], 0.1, p.rotor.blade.feathering_axis[2]).normalized();
  refused(p, "rotor.blade.feathering_axis");
}

TEST(Measured, ClockwiseRotorExpandsWithItsAxisInward) {
  // rotation = "cw" with blade 1 on the right: u = -e_z; the leading edge is
  // aft (-X0), so a leading horn sits at -X0 and theta > 0 raises it.
  const MechanismTemplate* t = find_mechanism_template("h3-120");
  ASSERT_NE(t, nullptr);
  MeasuredParams m = t->measured();
  m.base.rotor.rotation = Rotation::cw;
  Params p{ParamsNoInit{}};
  MeasuredError err;
  ASSERT_TRUE(expand(m, p, err));
  EXPECT_EQ(p.rotor.blade.feathering_axis, V(0, 0, -1));
  EXPECT_LT(p.rotor.blade.horn[0], 0.0);
  expect_means(m, p, "h3-120 cw");
  const Params back = parse_ok(measured_to_toml(m));
  EXPECT_EQ(back.rotor.rotation, Rotation::cw);
  EXPECT_EQ(numbers(back), numbers(p));
  EXPECT_NE(measured_to_toml(m).find("rotation = \"cw\""), std::string::npos);
}

// The h3-120 template's measured file with one edit: `from` replaced by `to`.
std::string edited(const std::string& from, const std::string& to) {
  std::string s = measured_to_toml(find_mechanism_template("h3-120")->measured());
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

std::string first_error(const std::string& text) {
  Params p{ParamsNoInit{}};
  std::vector<ParamsFileError> errors;
  EXPECT_FALSE(parse_params(text, "t.toml", p, errors));
  return errors.empty() ? "" : errors[0].what();
}

TEST(Measured, FileRules) {
  // Both forms in one file: servo 1 in vectors, the others measured.
  const Params h = find_mechanism_template("h3-120")->build();
  {
    std::string text = measured_to_toml(find_mechanism_template("h3-120")->measured());
    const std::string vec = params_to_toml(h, false);
    // Servo 1's table of the vector form in place of the measured one.
    const std::size_t a = text.find("[[servo]]"), b = text.find("[[servo]]", a + 1);
    const std::size_t va = vec.find("[[servo]]"), vb = vec.find("[[servo]]", va + 1);
    text.replace(a, b - a, vec.substr(va, vb - va));
    EXPECT_EQ(numbers(parse_ok(text)), numbers(h));
  }
  // One table, one form.
  EXPECT_NE(first_error(edited("arm_length = ", "pivot = [0.01, 0, 0]\narm_length = "))
                .find("a table holds one form: 'pivot' is the vector form's and 'axis_azimuth'"),
            std::string::npos);
  // A missing measured key names itself and its meaning.
  {
    std::string text = edited("axis_height = ", "# axis_height = ");
    EXPECT_NE(first_error(text).find("servo[1].axis_height: missing key 'axis_height' in [[servo]] 1 (the measured form)"),
              std::string::npos)
        << first_error(text);
  }
  // Optional keys default to 0.
  {
    Params p = parse_ok(edited("arm_angle = \"0 deg\"", ""));
    EXPECT_EQ(numbers(p), numbers(h));
  }
  // Bad choices.
  EXPECT_NE(first_error(edited("axis_orientation = \"radial\"", "axis_orientation = \"sideways\""))
                .find("must be \"tangential\", \"radial\" or an angle"),
            std::string::npos);
  EXPECT_NE(first_error(edited("horn_side = \"leading\"", "horn_side = \"front\"")).find("\"leading\" or \"trailing\""),
            std::string::npos);
  EXPECT_NE(first_error(edited("rotation = \"ccw\"", "rotation = \"left\"")).find("\"ccw\" or \"cw\""),
            std::string::npos);
  // An angle as the orientation: 90 deg is tangential, 0 radial.
  EXPECT_EQ(numbers(parse_ok(edited("axis_orientation = \"radial\"", "axis_orientation = \"0 deg\""))), numbers(h));
  // A typo is suggested.
  EXPECT_NE(first_error(edited("axis_height = ", "axis_heigth = ")).find("did you mean 'axis_height'?"),
            std::string::npos);
  // An error of the expanded mechanism names the measured key it came from.
  EXPECT_NE(first_error(edited("rod = \"78 mm\"", "rod = \"10 mm\"")).find("servo[1].rod"), std::string::npos);
}

TEST(Measured, NearUnitAxesAreNormalisedWithAWarning) {
  // Within 1e-6 of unit length: normalised exactly, with a warning giving
  // the deviation; beyond: an error giving the deviation and the tolerance.
  const std::string base = params_to_toml(Params::table1(), false);
  auto with_axis = [&](const std::string& axis) {
    std::string s = base;
    const std::size_t at = s.find("axis = [0.0, 0.0, -1.0]");
    EXPECT_NE(at, std::string::npos);
    s.replace(at, std::string("axis = [0.0, 0.0, -1.0]").size(), "axis = " + axis);
    return s;
  };
  std::vector<ParamsFileError> warnings;
  const Params p = parse_ok(with_axis("[0.0, 0.0, -0.99999995]"), &warnings);
  EXPECT_EQ(p.servo[0].axis, V(0, 0, -1));
  ASSERT_FALSE(warnings.empty());
  EXPECT_EQ(warnings[0].key, "servo[1].axis");
  EXPECT_NE(warnings[0].message.find("differs from 1 by -5e-08: normalised (tolerance 1e-06)"), std::string::npos)
      << warnings[0].message;
  EXPECT_GT(warnings[0].line, 0);
  const std::string e = first_error(with_axis("[0.866, 0.0, -0.5]"));
  EXPECT_NE(e.find("servo[1].axis: servo 1: axis must be a unit vector: its length 0.999978"), std::string::npos) << e;
  EXPECT_NE(e.find("differs from 1 by -2.2e-05, beyond the tolerance 1e-06"), std::string::npos) << e;
  // Exactly unit, or within the rounding of a typed decimal: left as written, no warning.
  warnings.clear();
  parse_ok(with_axis("[0.0, 0.0, -1.0]"), &warnings);
  EXPECT_TRUE(warnings.empty());
}

}  // namespace
}  // namespace swashplate
