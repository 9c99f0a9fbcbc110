// The measured form and its exact expansion into vectors (measured.hpp).
#include "swashplate/io/measured.hpp"

#include "swashplate/core/constants.hpp"

#include <cmath>
#include <limits>

namespace swashplate {

namespace {

using V = Vec3<double>;


V radial(double s, double c) { return {c, 0.0, -s}; }
V tangent(double s, double c) { return {-s, 0.0, -c}; }
// e_y x v = (v_z, 0, -v_x).
V up_cross(const V& v) { return {v[2], 0.0, -v[0]}; }
// v x e_y = (-v_z, 0, v_x).
V cross_up(const V& v) { return {-v[2], 0.0, v[0]}; }

std::string servo_key(int index, const char* name) {
  return "servo[" + std::to_string(index) + "]." + name;
}

bool finite_all(std::initializer_list<double> v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

// Without negative zeros (a file should not show "-0.0").
V clean(const V& v) { return {v[0] + 0.0, v[1] + 0.0, v[2] + 0.0}; }

// atan2 that maps -0 to 0 (a file should not show "-0 deg").
double azimuth_of(double z, double x) { return std::atan2(0.0 - z, x) + 0.0; }

}  // namespace

void exact_sincos(double a, double& s, double& c) noexcept {
  s = std::sin(a);
  c = std::cos(a);
  if (!std::isfinite(a)) return;
  const double tol = 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(a));
  const double c30 = std::sqrt(3.0) / 2.0, h = std::sqrt(0.5);
  // Multiples of 30 deg: (sin, cos) of n 30 deg, n mod 12.
  {
    const double n = std::round(a / (kPi / 6));
    if (std::abs(a - n * (kPi / 6)) <= tol) {
      const int k = int(((long long)n % 12 + 12) % 12);
      const double sv[12] = {0, 0.5, c30, 1, c30, 0.5, 0, -0.5, -c30, -1, -c30, -0.5};
      const double cv[12] = {1, c30, 0.5, 0, -0.5, -c30, -1, -c30, -0.5, 0, 0.5, c30};
      s = sv[k] + 0.0;
      c = cv[k] + 0.0;
      return;
    }
  }
  {
    const double n = std::round(a / (kPi / 4));
    if (std::abs(a - n * (kPi / 4)) <= tol) {
      const int k = int(((long long)n % 8 + 8) % 8);  // odd: the diagonals (even ones are multiples of 90 deg)
      const double sv[8] = {0, h, 1, h, 0, -h, -1, -h};
      const double cv[8] = {1, h, 0, -h, -1, -h, 0, h};
      s = sv[k] + 0.0;
      c = cv[k] + 0.0;
    }
  }
}

bool expand_servo(const MeasuredServo& m, double H, ServoDescription<double>& out, MeasuredError& err, int index) {
  if (!finite_all({m.axis_azimuth, m.axis_distance, m.axis_height, m.axis_angle, m.arm_length, m.arm_angle,
                   m.ball_radius, m.ball_azimuth, m.ball_height, m.arm_com, H})) {
    err = {servo_key(index, "axis_azimuth"), "a measured quantity is not a finite number"};
    return false;
  }
  double sa, ca, sb, cb;
  exact_sincos(m.axis_azimuth, sa, ca);
  exact_sincos(m.ball_azimuth, sb, cb);
  const V K(m.axis_distance * ca, m.axis_height, -m.axis_distance * sa);
  const V rb = radial(sb, cb), tb = tangent(sb, cb);
  V line;
  switch (m.orientation) {
    case AxisOrientation::tangential: line = tb; break;
    case AxisOrientation::radial: line = rb; break;
    case AxisOrientation::angle: {
      double sg, cg;
      exact_sincos(m.axis_angle, sg, cg);
      line = cg * rb + sg * tb;
      break;
    }
    default:
      err = {servo_key(index, "axis_orientation"), "must be \"tangential\", \"radial\" or an angle"};
      return false;
  }
  const V ball(m.ball_radius * cb, m.ball_height, -m.ball_radius * sb);
  const V B = V(0, H, 0) + ball;
  const V q = up_cross(line);
  const double side = (B - K).dot(q);
  const double scale = std::max({std::abs(m.axis_distance), std::abs(m.ball_radius), std::abs(m.arm_length), 1e-3});
  if (!(std::abs(side) > 1e-9 * scale)) {
    err = {servo_key(index, "axis_orientation"),
           "the plate's ball lies on the output axis's line seen from above (" +
               std::to_string(side * 1e3) + " mm across it): which way the arm points is undefined"};
    return false;
  }
  const V p = side > 0 ? q : V(-q);
  double sg, cg;
  exact_sincos(m.arm_angle, sg, cg);
  out.pivot = clean(K);
  out.axis = clean(cross_up(p));
  out.arm = clean(m.arm_length * V(cg * p[0], sg, cg * p[2]));
  out.ball = clean(ball);
  out.rod = m.rod;
  out.travel_min = m.travel_min;
  out.travel_max = m.travel_max;
  out.mass = m.mass;
  out.com = m.arm_length != 0 ? clean(out.arm * (m.arm_com / m.arm_length)) : V::Zero();
  out.inertia = m.inertia;
  out.rod_mass = m.rod_mass;
  return true;
}

void expand_blade(const MeasuredBlade& m, Rotation r, BladeDescription<double>& out) {
  const double s = r == Rotation::cw ? -1.0 : 1.0;
  double sp, cp;
  exact_sincos(m.azimuth, sp, cp);
  const V b = radial(sp, cp);
  const V lead = s * up_cross(b);
  const double side = m.horn_side == HornSide::trailing ? -1.0 : 1.0;
  out.feathering_axis = clean(s * b);
  out.horn = clean(m.horn_offset * b + (side * m.horn_length) * lead + V(0, m.horn_height, 0));
  double sr, cr;
  exact_sincos(m.ring_ball_azimuth, sr, cr);
  out.ring_ball = clean(V(m.ring_ball_radius * cr, m.ring_ball_height, -m.ring_ball_radius * sr));
}

bool expand(const MeasuredParams& m, Params& out, MeasuredError& err) {
  Params p = m.base;
  for (int i = 0; i < p.servo_count && i < kMaxServos; ++i)
    if (!expand_servo(m.servo[i], p.plate.height, p.servo[i], err, i + 1)) return false;
  expand_blade(m.blade, p.rotor.rotation, p.rotor.blade);
  out = p;
  return true;
}

bool measure_servo(const ServoDescription<double>& s, double H, MeasuredServo& out, MeasuredError& err, int index) {
  const V& a = s.axis;
  const double n = a.norm();
  if (!(n > 0) || !(std::abs(a[1]) <= 1e-12 * n)) {
    err = {servo_key(index, "axis"), "the output axis is not horizontal: the measured form has no tilted servo"};
    return false;
  }
  const V an = a / n;
  // The arm's hub: the axis point in the arm's plane, K = A + (a . c) a.
  const V K = s.pivot + an.dot(s.arm) * an;
  const V c = s.arm - an.dot(s.arm) * an;
  MeasuredServo m;
  m.axis_distance = std::hypot(K[0], K[2]);
  m.axis_azimuth = m.axis_distance > 0 ? azimuth_of(K[2], K[0]) : 0.0;
  m.axis_height = K[1];
  m.ball_radius = std::hypot(s.ball[0], s.ball[2]);
  m.ball_azimuth = m.ball_radius > 0 ? azimuth_of(s.ball[2], s.ball[0]) : 0.0;
  m.ball_height = s.ball[1];
  const V rb = radial(std::sin(m.ball_azimuth), std::cos(m.ball_azimuth));
  const V tb = tangent(std::sin(m.ball_azimuth), std::cos(m.ball_azimuth));
  // The axis line's angle from the ball's radial, in (-90, 90] deg.
  const double ar = an.dot(rb), at = an.dot(tb);
  double g = std::atan2(at, ar);
  if (g <= -kPi / 2) g += kPi;
  if (g > kPi / 2) g -= kPi;
  constexpr double tiny = 1e-12;
  if (std::abs(ar) <= tiny) {
    m.orientation = AxisOrientation::tangential;
  } else if (std::abs(at) <= tiny) {
    m.orientation = AxisOrientation::radial;
  } else {
    m.orientation = AxisOrientation::angle;
    m.axis_angle = g;
  }
  // p = e_y x a must point toward the plate's ball.
  const V p = up_cross(an);
  if (!((V(0, H, 0) + s.ball - K).dot(p) > 0)) {
    err = {servo_key(index, "axis"),
           "phi > 0 turns an arm pointing toward the plate's ball downward: the measured form has phi > 0 raise it "
           "(reverse the axis and negate the travel)"};
    return false;
  }
  m.arm_length = c.norm();
  m.arm_angle = std::atan2(c[1], c.dot(p));
  m.rod = s.rod;
  m.travel_min = s.travel_min;
  m.travel_max = s.travel_max;
  m.mass = s.mass;
  m.inertia = s.inertia;
  m.rod_mass = s.rod_mass;
  if (m.arm_length > 0) {
    const V dir = s.arm / s.arm.norm();
    m.arm_com = s.com.dot(dir);
    if ((s.com - m.arm_com * dir).norm() > 1e-12 * std::max(1e-3, s.com.norm())) {
      err = {servo_key(index, "com"), "the arm's centre of mass is off the arm: the measured form has it on the arm"};
      return false;
    }
    if (std::abs(an.dot(s.arm)) > 1e-12 * s.arm.norm() && s.com.norm() > 0) {
      err = {servo_key(index, "arm"), "the arm is not perpendicular to its axis and carries a centre of mass"};
      return false;
    }
  }
  out = m;
  return true;
}

bool measure_blade(const BladeDescription<double>& bd, Rotation r, MeasuredBlade& out, MeasuredError& err) {
  const double s = r == Rotation::cw ? -1.0 : 1.0;
  const V& u = bd.feathering_axis;
  const double n = u.norm();
  if (!(n > 0) || !(std::abs(u[1]) <= 1e-12 * n)) {
    err = {"rotor.blade.feathering_axis", "the feathering axis is not horizontal: the measured form has no precone"};
    return false;
  }
  MeasuredBlade m;
  const V b = s * u / n;
  m.azimuth = azimuth_of(b[2], b[0]);
  const V lead = s * up_cross(b);
  const double chord = bd.horn.dot(lead);
  m.horn_side = chord < 0 ? HornSide::trailing : HornSide::leading;
  m.horn_length = std::abs(chord);
  m.horn_offset = bd.horn.dot(b);
  m.horn_height = bd.horn[1];
  m.ring_ball_radius = std::hypot(bd.ring_ball[0], bd.ring_ball[2]);
  m.ring_ball_azimuth = m.ring_ball_radius > 0 ? azimuth_of(bd.ring_ball[2], bd.ring_ball[0]) : 0.0;
  m.ring_ball_height = bd.ring_ball[1];
  out = m;
  return true;
}

bool measure(const Params& p, MeasuredParams& out, MeasuredError& err) {
  MeasuredParams m;
  m.base = p;
  for (int i = 0; i < p.servo_count && i < kMaxServos; ++i)
    if (!measure_servo(p.servo[i], p.plate.height, m.servo[i], err, i + 1)) return false;
  if (!measure_blade(p.rotor.blade, p.rotor.rotation, m.blade, err)) return false;
  out = m;
  return true;
}

}  // namespace swashplate
