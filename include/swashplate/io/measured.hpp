// A mechanism described in the quantities a builder measures (docs/params.md,
// "The measured form"; docs/measuring.md): for each servo where its output
// axis is and how it lies, the arm's length and angle, where the plate's ball
// is and the rod; for the rotor the blade's azimuth and rotation, the horn,
// the ring's ball and the link. expand() turns it into the vector description
// of docs/model.md section 2 (Params), exactly and by the formulas below;
// measure() goes back where the vectors allow it.
//
// Every azimuth is counter-clockwise from the nose (+X0) seen from above
// (docs/model.md eq. 2.1): radial(psi) = (cos psi, 0, -sin psi); the
// tangent t(psi) = d radial / d psi = (-sin psi, 0, -cos psi) points
// counter-clockwise. SI units (m, rad, kg) like Params.
//
// Not real-time (double only), but no heap and no exceptions: a failure is a
// MeasuredError naming the part and the reason.
#pragma once

#include <string>

#include "swashplate/core/params.hpp"

namespace swashplate {

// How a servo's output axis lies: horizontal, along the tangent or the radial
// through the servo's azimuth (that of its plate ball), or at `axis_angle`
// from that radial, counter-clockwise seen from above (radial = 0,
// tangential = 90 deg).
enum class AxisOrientation : std::uint8_t { tangential = 0, radial = 1, angle = 2 };

// Which edge of the blade the pitch horn's ball sits on.
enum class HornSide : std::uint8_t { leading = 0, trailing = 1 };

// One servo, measured. Expansion (psi_b = ball_azimuth):
//   K   = (axis_distance cos axis_azimuth, axis_height, -axis_distance sin axis_azimuth)
//         the point of the output axis in the arm's plane (the arm's hub);
//   l   = cos g radial(psi_b) + sin g t(psi_b), g = 90 deg (tangential), 0 (radial), axis_angle;
//   B^p = (ball_radius cos psi_b, ball_height, -ball_radius sin psi_b)   (ball);
//   q   = e_y x l; p = q if (B - K) . q > 0 else -q, B = (0, H, 0) + B^p
//         (the horizontal direction across the axis toward the plate ball);
//   a   = p x e_y                                                         (axis);
//   c   = arm_length (cos arm_angle p + sin arm_angle e_y)                (arm);
//   A   = K                                                               (pivot);
//   c^m = arm_com c / arm_length                                          (com).
// So phi > 0 raises the arm's ball when it points toward the plate's ball
// (|arm_angle| < 90 deg), and arm_angle > 0 is the arm's tip above level.
struct MeasuredServo {
  double axis_azimuth = 0, axis_distance = 0, axis_height = 0;  // rad, m, m
  AxisOrientation orientation = AxisOrientation::tangential;
  double axis_angle = 0;                                         // rad, with AxisOrientation::angle
  double arm_length = 0, arm_angle = 0;                          // m, rad
  double ball_radius = 0, ball_azimuth = 0, ball_height = 0;     // m, rad, m (ball_height above O')
  double rod = 0;                                                // m
  double travel_min = 0, travel_max = 0;                         // rad
  double mass = 0, arm_com = 0, inertia = 0, rod_mass = 0;       // kg, m (along the arm from the axis), kg m^2, kg
};

// Blade 1 at theta_t = 0, measured. With s = +1 (ccw) or -1 (cw), psi = azimuth:
//   b   = radial(psi)                       (outward along the blade);
//   u   = s b                               (feathering_axis: theta > 0 leading edge up);
//   e   = s (e_y x b)                       (toward the leading edge: the way the blade moves);
//   E^0 = horn_offset b + side horn_length e + horn_height e_y,  side = +1 leading, -1 trailing;
//   D^R = (ring_ball_radius cos psi_R, ring_ball_height, -ring_ball_radius sin psi_R),
//         psi_R = ring_ball_azimuth (at theta_t = 0; ring_ball_height above O').
// The mass data of the grip and the blade keep the vector form's meaning
// (the grip frame at theta_t = 0: {0}'s axes).
struct MeasuredBlade {
  double azimuth = 0;                                                     // rad
  double horn_length = 0;                                                 // m, across the blade to the ball
  HornSide horn_side = HornSide::leading;
  double horn_offset = 0, horn_height = 0;                                // m: out along the grip, up
  double ring_ball_radius = 0, ring_ball_azimuth = 0, ring_ball_height = 0;  // m, rad, m
};

// A whole description with its servos and blade in the measured form; the
// other keys (gravity, the plate, the rotor's common keys, every mass key but
// the arm's centre of mass) are those of Params.
struct MeasuredParams {
  Params base{ParamsNoInit{}};       // everything else (its servos and blade geometry are ignored: the servos
                                     // carry their rod, travel and mass data below)
  MeasuredServo servo[kMaxServos];   // base.servo_count of them
  MeasuredBlade blade;
};

struct MeasuredError {
  std::string key;      // "servo[2].ball_azimuth", "rotor.blade.horn_length"
  std::string message;  // why
};

// The vector form of one servo / of blade 1 (into `out`, which keeps its
// other members); H the plate height, s the rotor's rotation.
// False with `err` when the servo's plate ball lies on its axis line seen from
// above (no side for the arm) or a length is not finite.
bool expand_servo(const MeasuredServo& m, double H, ServoDescription<double>& out, MeasuredError& err, int index = 1);
void expand_blade(const MeasuredBlade& m, Rotation r, BladeDescription<double>& out);
// The whole description.
bool expand(const MeasuredParams& m, Params& out, MeasuredError& err);

// Back to the measured form where the vectors allow it: a horizontal servo
// axis, phi > 0 raising an arm that points toward its plate ball, the arm's
// centre of mass on the arm; a horizontal feathering axis. Exact to
// round-off (expand(measure(p)) = p within 1e-15 of each length). False with
// `err` naming the first vector that has no measured form.
bool measure_servo(const ServoDescription<double>& s, double H, MeasuredServo& out, MeasuredError& err, int index = 1);
bool measure_blade(const BladeDescription<double>& b, Rotation r, MeasuredBlade& out, MeasuredError& err);
bool measure(const Params& p, MeasuredParams& out, MeasuredError& err);

// cos and sin of an angle, exact (0, +-1/2, +-sqrt(3)/2, +-sqrt(1/2), +-1)
// within 4 ulp of a multiple of 30 or 45 deg, so that the nose, the sides and
// the usual layouts expand to exact zeros and the same numbers as typed.
void exact_sincos(double a, double& s, double& c) noexcept;

}  // namespace swashplate
