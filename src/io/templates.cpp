// The mechanism templates (templates.hpp), written in the measured form
// (io/measured.hpp) from a short recipe: servo balls on a circle at the
// layout's azimuths, pushrods vertical and arms level at the design pose
// (turning up for phi > 0), each servo's output axis located as a builder
// would measure it (distance and height to 0.1 mm, azimuth to 0.01 deg, so
// phi_ref is not exactly 0), and a head whose pitch links are vertical at
// theta = 0 (the ring balls measured the same way). The vector form is the
// expansion. Table 1 is the paper's, typed once in vectors (core/params.hpp);
// its measured form is measure() of them.
// Dimensions are those of common 450-700-class machines; masses are
// plausible values, not a measured machine.
#include "swashplate/io/templates.hpp"

#include <cmath>

#include "swashplate/core/constants.hpp"

namespace swashplate {

namespace {

using V = Vec3<double>;

// Lengths and angles as a file's "x mm" and "x deg" read (x times the unit).
constexpr double mm(double x) { return x * 1e-3; }
constexpr double deg(double x) { return x * kDeg; }
// A measured length (m) to 0.1 mm, an angle (rad) to 0.01 deg.
double mm01(double v) { return mm(std::round(v * 1e4) / 10); }
double deg001(double a) { return deg(std::round(a / kDeg * 100) / 100); }

// How a servo's arm lies at phi = 0 (level), seen from its ball.
enum class Arm {
  radial_in,   // the lever points to the shaft from an axis outside the ball (Table 1's rockers)
  radial_out,  // the lever points away from the shaft
  ahead,       // tangential, pointing counter-clockwise (seen from above)
  behind,      // tangential, pointing clockwise
};

struct ServoRecipe {
  double azimuth;  // rad
  Arm arm;
  double rod;
};

struct Recipe {
  double plate_height, ball_radius, arm_length, travel, guide;
  int servos;
  ServoRecipe servo[kMaxServos];
  double arm_mass, rod_mass, plate_mass;
  V plate_inertia;
  int blades;
  double hub_height;
  RingYaw ring_yaw;
  double driver;
  V horn;  // (toward the leading edge, up, out along the grip) of blade 1 at theta_t = 0
  double link, link_mass;
  double ring_mass;
  V ring_inertia;
  double grip_mass;
  V grip_com, grip_inertia;
  double blade_mass;
  V blade_com, blade_inertia;
};

// Blade 1 of every template lies on the right (azimuth -90 deg) at theta_t = 0
// and the rotor turns counter-clockwise: its grip frame is then (leading
// edge, up, out along the blade) = (X0, Y0, Z0).
constexpr double kBladeAzimuth = -90 * kDeg;

MeasuredParams measured_of(const Recipe& r) {
  MeasuredParams m;
  Params& p = m.base;
  p.gravity = 9.81;
  p.has_mass_data = true;
  p.plate = {r.plate_height, r.guide, r.plate_mass, r.plate_inertia};
  p.servo_count = r.servos;
  for (int i = 0; i < kMaxServos; ++i) {
    p.servo[i] = ServoDescription<double>{};
    m.servo[i] = MeasuredServo{};
    if (i >= r.servos) continue;
    const ServoRecipe& s = r.servo[i];
    const V radial(std::cos(s.azimuth), 0, -std::sin(s.azimuth));
    const V tangent(-std::sin(s.azimuth), 0, -std::cos(s.azimuth));  // d radial / d psi
    // The arm from its axis to its ball at phi = 0; the ball under the plate's.
    V arm = V::Zero();
    switch (s.arm) {
      case Arm::radial_in: arm = -r.arm_length * radial; break;
      case Arm::radial_out: arm = r.arm_length * radial; break;
      case Arm::ahead: arm = r.arm_length * tangent; break;
      case Arm::behind: arm = -r.arm_length * tangent; break;
    }
    const V C0 = V(0, r.plate_height - s.rod, 0) + r.ball_radius * radial;
    const V K = C0 - arm;
    MeasuredServo& d = m.servo[i];
    d.axis_azimuth = deg001(std::atan2(-K[2], K[0]));
    d.axis_distance = mm01(std::hypot(K[0], K[2]));
    d.axis_height = mm01(K[1]);
    d.orientation = (s.arm == Arm::radial_in || s.arm == Arm::radial_out) ? AxisOrientation::tangential
                                                                          : AxisOrientation::radial;
    d.arm_length = r.arm_length;
    d.arm_angle = 0;
    d.ball_radius = r.ball_radius;
    d.ball_azimuth = s.azimuth;
    d.ball_height = 0;
    d.rod = s.rod;
    d.travel_min = -r.travel;
    d.travel_max = r.travel;
    d.mass = r.arm_mass;
    d.arm_com = 0.5 * r.arm_length;
    d.inertia = r.arm_mass * r.arm_length * r.arm_length / 12;
    d.rod_mass = r.rod_mass;
  }
  RotorDescription<double>& q = p.rotor;
  q.blades = r.blades;
  q.hub_height = r.hub_height;
  q.ring_yaw = r.ring_yaw;
  q.driver_azimuth = r.driver;
  q.rotation = Rotation::ccw;
  q.ring_mass = r.ring_mass;
  q.ring_inertia = r.ring_inertia;
  BladeDescription<double>& b = q.blade;
  b.link = r.link;
  b.link_mass = r.link_mass;
  b.grip_mass = r.grip_mass;
  b.grip_com = r.grip_com;
  b.grip_inertia = r.grip_inertia;
  b.blade_mass = r.blade_mass;
  b.blade_com = r.blade_com;
  b.blade_inertia = r.blade_inertia;
  MeasuredBlade& mb = m.blade;
  mb.azimuth = kBladeAzimuth;
  mb.horn_side = r.horn[0] < 0 ? HornSide::trailing : HornSide::leading;
  mb.horn_length = std::abs(r.horn[0]);
  mb.horn_height = r.horn[1];
  mb.horn_offset = r.horn[2];
  // The ring's ball under the horn's: blade 1 along +Z0, its leading edge +X0.
  const V D(r.horn[0], r.hub_height + r.horn[1] - r.link, r.horn[2]);
  mb.ring_ball_radius = mm01(std::hypot(D[0], D[2]));
  mb.ring_ball_azimuth = deg001(std::atan2(-D[2], D[0]));
  mb.ring_ball_height = mm01(D[1]);
  return m;
}

Params expanded(const MeasuredParams& m) {
  Params p{ParamsNoInit{}};
  MeasuredError e;
  if (!expand(m, p, e)) return Params::table1();  // not reached: every recipe expands (tests/io)
  return p;
}

// A 550-class head (2 blades of ~0.55 m) and its masses, shared by several recipes.
Recipe head_550() {
  Recipe r{};
  r.plate_height = mm(78);
  r.ball_radius = mm(27.5);
  r.arm_length = mm(15);
  r.travel = deg(55);
  r.guide = deg(180);
  r.arm_mass = 0.003;
  r.rod_mass = 0.004;
  r.plate_mass = 0.040;
  r.plate_inertia = V(8e-6, 15e-6, 8e-6);
  r.blades = 2;
  r.hub_height = mm(70);
  r.ring_yaw = RingYaw::relative;
  r.driver = 0;
  r.horn = V(mm(20.5), 0.0, mm(11.5));  // leading-edge horn, 11.5 mm out along the grip
  r.link = mm(62);
  r.link_mass = 0.003;
  r.ring_mass = 0.030;
  r.ring_inertia = V(6e-6, 11e-6, 6e-6);
  r.grip_mass = 0.045;
  r.grip_com = V(0.0, 0.0, 0.030);
  r.grip_inertia = V(1.2e-5, 1.2e-5, 4e-6);
  r.blade_mass = 0.130;
  r.blade_com = V(0.0, 0.0, 0.265);
  r.blade_inertia = V(2.6e-3, 2.6e-3, 1.0e-5);
  return r;
}

Recipe h3_120() {
  Recipe r = head_550();
  r.servos = 3;
  r.servo[0] = {deg(60), Arm::behind, mm(78)};
  r.servo[1] = {deg(-60), Arm::ahead, mm(78)};
  r.servo[2] = {deg(180), Arm::radial_in, mm(83)};  // the aft servo sits 5 mm lower: a longer pushrod
  r.ring_yaw = RingYaw::driver;
  r.driver = deg(90);
  return r;
}

Recipe h3_135() {
  // 600-class, 3 blades, radial arms, the guide on the left.
  Recipe r = head_550();
  r.plate_height = mm(80);
  r.ball_radius = mm(30);
  r.arm_length = mm(16);
  r.guide = deg(90);
  r.servos = 3;
  r.servo[0] = {deg(45), Arm::radial_in, mm(80)};
  r.servo[1] = {deg(-45), Arm::radial_in, mm(80)};
  r.servo[2] = {deg(180), Arm::radial_out, mm(80)};
  r.blades = 3;
  r.hub_height = mm(72);
  r.horn = V(mm(22), 0.0, mm(12));
  r.link = mm(64);
  r.grip_mass = 0.050;
  r.blade_mass = 0.150;
  r.blade_com = V(0.0, 0.0, 0.290);
  r.blade_inertia = V(3.4e-3, 3.4e-3, 1.2e-5);
  return r;
}

Recipe h3_140() {
  // 700-class, trailing-edge horns, front pushrods 8 mm shorter than the aft one.
  Recipe r = head_550();
  r.plate_height = mm(85);
  r.ball_radius = mm(32);
  r.arm_length = mm(18);
  r.servos = 3;
  r.servo[0] = {deg(40), Arm::behind, mm(77)};
  r.servo[1] = {deg(-40), Arm::ahead, mm(77)};
  r.servo[2] = {deg(180), Arm::radial_in, mm(85)};
  r.hub_height = mm(78);
  r.horn = V(mm(-23.5), mm(1), mm(12.5));
  r.link = mm(68);
  r.plate_mass = 0.055;
  r.plate_inertia = V(13e-6, 25e-6, 13e-6);
  r.ring_mass = 0.045;
  r.ring_inertia = V(9e-6, 17e-6, 9e-6);
  r.grip_mass = 0.065;
  r.blade_mass = 0.200;
  r.blade_com = V(0.0, 0.0, 0.330);
  r.blade_inertia = V(5.6e-3, 5.6e-3, 1.6e-5);
  return r;
}

Recipe h3_90() {
  // 700-class scale head: 5 blades, a driver pin at the nose at theta_t = 0
  // (90 deg ahead of blade 1, which lies on the right), the guide at the nose.
  Recipe r = head_550();
  r.plate_height = mm(82);
  r.ball_radius = mm(30);
  r.arm_length = mm(17);
  r.guide = 0;
  r.servos = 3;
  r.servo[0] = {deg(90), Arm::radial_in, mm(82)};
  r.servo[1] = {deg(-90), Arm::radial_in, mm(82)};
  r.servo[2] = {deg(180), Arm::radial_in, mm(82)};
  r.blades = 5;
  r.hub_height = mm(75);
  r.ring_yaw = RingYaw::driver;
  r.driver = 0;
  r.horn = V(mm(19), 0.0, mm(14));
  r.link = mm(66);
  r.grip_mass = 0.040;
  r.blade_mass = 0.110;
  r.blade_com = V(0.0, 0.0, 0.300);
  r.blade_inertia = V(3.0e-3, 3.0e-3, 8.0e-6);
  return r;
}

Recipe h4_90() {
  // 700-class, 4 servos at 90 deg, 4 blades, guide between two servos.
  Recipe r = head_550();
  r.plate_height = mm(84);
  r.ball_radius = mm(31);
  r.arm_length = mm(17);
  r.guide = deg(45);
  r.servos = 4;
  r.servo[0] = {deg(90), Arm::ahead, mm(84)};
  r.servo[1] = {deg(-90), Arm::behind, mm(84)};
  r.servo[2] = {deg(180), Arm::radial_in, mm(84)};
  r.servo[3] = {0, Arm::radial_in, mm(84)};
  r.blades = 4;
  r.hub_height = mm(76);
  r.horn = V(mm(21), 0.0, mm(13));
  r.link = mm(66);
  r.grip_mass = 0.055;
  r.blade_mass = 0.170;
  r.blade_com = V(0.0, 0.0, 0.320);
  r.blade_inertia = V(4.6e-3, 4.6e-3, 1.4e-5);
  return r;
}

Recipe h4_45() {
  // 600-class, 4 servos on the diagonals, 2 blades, a driver ring.
  Recipe r = head_550();
  r.plate_height = mm(80);
  r.ball_radius = mm(29);
  r.servos = 4;
  r.servo[0] = {deg(45), Arm::radial_in, mm(80)};
  r.servo[1] = {deg(-45), Arm::radial_in, mm(80)};
  r.servo[2] = {deg(135), Arm::radial_in, mm(80)};
  r.servo[3] = {deg(-135), Arm::radial_in, mm(80)};
  r.ring_yaw = RingYaw::driver;
  r.driver = deg(-90);
  r.hub_height = mm(72);
  return r;
}

// Each template's measured form and its expansion.
#define SWASHPLATE_TEMPLATE(fn)                                   \
  MeasuredParams fn##_measured() { return measured_of(fn()); }    \
  Params fn##_params() { return expanded(fn##_measured()); }
SWASHPLATE_TEMPLATE(h3_120)
SWASHPLATE_TEMPLATE(h3_135)
SWASHPLATE_TEMPLATE(h3_140)
SWASHPLATE_TEMPLATE(h3_90)
SWASHPLATE_TEMPLATE(h4_90)
SWASHPLATE_TEMPLATE(h4_45)
#undef SWASHPLATE_TEMPLATE

Params table1() { return Params::table1(); }
MeasuredParams table1_measured() {
  MeasuredParams m;
  MeasuredError e;
  measure(Params::table1(), m, e);  // always possible: level rockers on horizontal axes (tests/io)
  return m;
}

constexpr MechanismTemplate kTemplates[] = {
    {"table1", "the paper's machine (Liu et al., Table 1): 3 rockers at 0, 120, 240 deg, 2 blades, relative ring",
     "no flight-stack layout: servos at 0, 120, -120 deg (Rotorflight CP120's azimuths)", table1, table1_measured,
     false},
    {"h3-120", "550 class, H3-120: tangential arms in front, a radial rocker aft on a 5 mm longer pushrod, driver ring, 2 blades",
     "ArduPilot H_SW_TYPE = 3 (H3_120, servos at -60, 60, 180 deg clockwise); PX4 CA_SP0_COUNT = 3, "
     "CA_SP0_ANG0..2 = 300, 60, 180; Rotorflight swash type CP120 with the elevator servo at the rear (negative pitch rate)",
     h3_120_params, h3_120_measured, true},
    {"h3-135", "600 class, H3-135: radial arms, guide on the left, 3 blades",
     "ArduPilot H3 generic (H_SW_H3_SV1..3_POS = -45, 45, 180); PX4 CA_SP0_ANG0..2 = 315, 45, 180; "
     "Rotorflight swash type CP135 with the elevator servo at the rear",
     h3_135_params, h3_135_measured, true},
    {"h3-140", "700 class, H3-140: trailing-edge horns, front pushrods 8 mm shorter than the aft one, 2 blades",
     "ArduPilot H_SW_TYPE = 2 (H3_140; its factors are nominally +-45 deg) or H3 generic (-40, 40, 180); "
     "PX4 CA_SP0_ANG0..2 = 320, 40, 180; Rotorflight swash type CP140 with the elevator servo at the rear",
     h3_140_params, h3_140_measured, true},
    {"h3-90", "700 class scale head, H3-90: servos left, right and aft, 5 blades, driver ring, guide at the nose",
     "ArduPilot H3 generic (H_SW_H3_SV1..3_POS = -90, 90, 180); PX4 CA_SP0_ANG0..2 = 270, 90, 180",
     h3_90_params, h3_90_measured, true},
    {"h4-90", "700 class, H4-90: 4 servos at 90 deg (front, rear, left, right), 4 blades, guide at 45 deg",
     "ArduPilot H_SW_TYPE = 4 (H4_90: -90, 90, 180, 0); PX4 CA_SP0_COUNT = 4, CA_SP0_ANG0..3 = 270, 90, 180, 0",
     h4_90_params, h4_90_measured, true},
    {"h4-45", "600 class, H4-45: 4 servos on the diagonals, driver ring, 2 blades",
     "ArduPilot H_SW_TYPE = 5 (H4_45: -45, 45, -135, 135); PX4 CA_SP0_COUNT = 4, CA_SP0_ANG0..3 = 315, 45, 225, 135",
     h4_45_params, h4_45_measured, true},
};

}  // namespace

std::span<const MechanismTemplate> mechanism_templates() noexcept { return kTemplates; }

const MechanismTemplate* find_mechanism_template(std::string_view name) noexcept {
  for (const MechanismTemplate& t : kTemplates)
    if (t.name == name) return &t;
  return nullptr;
}

bool mechanism_template(std::string_view name, Params& out) {
  const MechanismTemplate* t = find_mechanism_template(name);
  if (!t) return false;
  out = t->build();
  return true;
}

double servo_azimuth(const Params& p, int servo) noexcept {
  const Vec3<double>& b = p.servo[servo].ball;
  return std::atan2(0.0 - b[2], b[0]);  // 0 - z: a ball on the -X0 axis is at 180 deg, not -180
}

}  // namespace swashplate
