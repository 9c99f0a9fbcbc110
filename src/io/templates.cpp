// The mechanism templates (templates.hpp). Every one but Table 1 is built
// from a short recipe: servo balls on a circle at the layout's azimuths,
// pushrods vertical at the design pose, arms horizontal and turning up for
// phi > 0, pivots rounded to 0.1 mm as a builder would measure them (so
// phi_ref is not exactly 0), and a head whose pitch links are vertical at
// theta = 0 (ring balls rounded to 0.1 mm too).
// Dimensions are those of common 450-700-class machines; masses are
// plausible values, not a measured machine.
#include "swashplate/io/templates.hpp"

#include <cmath>

#include "swashplate/core/constants.hpp"

namespace swashplate {

namespace {

using V = Vec3<double>;

double mm01(double v) { return std::round(v * 1e4) / 1e4; }  // to 0.1 mm
V mm01(const V& v) { return {mm01(v[0]), mm01(v[1]), mm01(v[2])}; }

// How a servo's arm lies at phi = 0 (horizontal), seen from its ball.
enum class Arm {
  radial_in,   // the lever points to the shaft from a pivot outside the ball (Table 1's rockers)
  radial_out,  // the lever points away from the shaft
  ahead,       // tangential, pointing counter-clockwise (seen from above)
  behind,      // tangential, pointing clockwise
};

struct ServoRecipe {
  double azimuth_deg;
  Arm arm;
  double rod;
};

struct Recipe {
  double plate_height, ball_radius, arm_length, travel_deg, guide_deg;
  int servos;
  ServoRecipe servo[kMaxServos];
  double arm_mass, rod_mass, plate_mass;
  V plate_inertia;
  int blades;
  double hub_height;
  RingYaw ring_yaw;
  double driver_deg;
  V horn;
  double link, link_mass;
  double ring_mass;
  V ring_inertia;
  double grip_mass;
  V grip_com, grip_inertia;
  double blade_mass;
  V blade_com, blade_inertia;
};

Params build(const Recipe& r) {
  Params p{ParamsNoInit{}};
  p.gravity = 9.81;
  p.has_mass_data = true;
  p.plate = {r.plate_height, r.guide_deg * kDeg, r.plate_mass, r.plate_inertia};
  p.servo_count = r.servos;
  for (int i = 0; i < kMaxServos; ++i) {
    p.servo[i] = ServoDescription<double>{};
    if (i >= r.servos) continue;
    const ServoRecipe& s = r.servo[i];
    const double psi = s.azimuth_deg * kDeg;
    const V radial(std::cos(psi), 0, -std::sin(psi));
    const V tangent(-std::sin(psi), 0, -std::cos(psi));  // d radial / d psi
    // phi > 0 raises the ball: axis x arm points up (radial x tangent = +Y0).
    V arm, axis;
    switch (s.arm) {
      case Arm::radial_in: arm = -r.arm_length * radial, axis = tangent; break;
      case Arm::radial_out: arm = r.arm_length * radial, axis = -tangent; break;
      case Arm::ahead: arm = r.arm_length * tangent, axis = radial; break;
      case Arm::behind: arm = -r.arm_length * tangent, axis = -radial; break;
    }
    ServoDescription<double>& d = p.servo[i];
    d.ball = mm01(V(r.ball_radius * radial));
    const V C0 = V(0, r.plate_height, 0) + d.ball - V(0, s.rod, 0);
    d.pivot = mm01(V(C0 - arm));
    d.axis = axis;
    d.arm = arm;
    d.rod = s.rod;
    d.travel_min = -r.travel_deg * kDeg;
    d.travel_max = r.travel_deg * kDeg;
    d.mass = r.arm_mass;
    d.com = 0.5 * arm;
    d.inertia = r.arm_mass * r.arm_length * r.arm_length / 12;
    d.rod_mass = r.rod_mass;
  }
  RotorDescription<double>& q = p.rotor;
  q.blades = r.blades;
  q.hub_height = r.hub_height;
  q.ring_yaw = r.ring_yaw;
  q.driver_azimuth = r.driver_deg * kDeg;
  q.ring_mass = r.ring_mass;
  q.ring_inertia = r.ring_inertia;
  BladeDescription<double>& b = q.blade;
  b.feathering_axis = V(0, 0, 1);
  b.horn = r.horn;
  b.ring_ball = mm01(V(r.horn[0], r.hub_height + r.horn[1] - r.link, r.horn[2]));
  b.link = r.link;
  b.link_mass = r.link_mass;
  b.grip_mass = r.grip_mass;
  b.grip_com = r.grip_com;
  b.grip_inertia = r.grip_inertia;
  b.blade_mass = r.blade_mass;
  b.blade_com = r.blade_com;
  b.blade_inertia = r.blade_inertia;
  return p;
}

// A 550-class head (2 blades of ~0.55 m) and its masses, shared by several recipes.
Recipe head_550() {
  Recipe r{};
  r.plate_height = 0.078;
  r.ball_radius = 0.0275;
  r.arm_length = 0.0150;
  r.travel_deg = 55;
  r.guide_deg = 180;
  r.arm_mass = 0.003;
  r.rod_mass = 0.004;
  r.plate_mass = 0.040;
  r.plate_inertia = V(8e-6, 15e-6, 8e-6);
  r.blades = 2;
  r.hub_height = 0.070;
  r.ring_yaw = RingYaw::relative;
  r.driver_deg = 0;
  r.horn = V(0.0205, 0.0, 0.0115);  // leading-edge horn, 11.5 mm out along the grip
  r.link = 0.062;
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

Params h3_120() {
  Recipe r = head_550();
  r.servos = 3;
  r.servo[0] = {60, Arm::behind, 0.078};
  r.servo[1] = {-60, Arm::ahead, 0.078};
  r.servo[2] = {180, Arm::radial_in, 0.083};  // the aft servo sits 5 mm lower: a longer pushrod
  r.ring_yaw = RingYaw::driver;
  r.driver_deg = 90;
  return build(r);
}

Params h3_135() {
  // 600-class, 3 blades, radial arms, the guide on the left.
  Recipe r = head_550();
  r.plate_height = 0.080;
  r.ball_radius = 0.030;
  r.arm_length = 0.0160;
  r.guide_deg = 90;
  r.servos = 3;
  r.servo[0] = {45, Arm::radial_in, 0.080};
  r.servo[1] = {-45, Arm::radial_in, 0.080};
  r.servo[2] = {180, Arm::radial_out, 0.080};
  r.blades = 3;
  r.hub_height = 0.072;
  r.horn = V(0.0220, 0.0, 0.0120);
  r.link = 0.064;
  r.grip_mass = 0.050;
  r.blade_mass = 0.150;
  r.blade_com = V(0.0, 0.0, 0.290);
  r.blade_inertia = V(3.4e-3, 3.4e-3, 1.2e-5);
  return build(r);
}

Params h3_140() {
  // 700-class, trailing-edge horns, front pushrods 8 mm shorter than the aft one.
  Recipe r = head_550();
  r.plate_height = 0.085;
  r.ball_radius = 0.0320;
  r.arm_length = 0.0180;
  r.servos = 3;
  r.servo[0] = {40, Arm::behind, 0.077};
  r.servo[1] = {-40, Arm::ahead, 0.077};
  r.servo[2] = {180, Arm::radial_in, 0.085};
  r.hub_height = 0.078;
  r.horn = V(-0.0235, 0.0010, 0.0125);
  r.link = 0.068;
  r.plate_mass = 0.055;
  r.plate_inertia = V(13e-6, 25e-6, 13e-6);
  r.ring_mass = 0.045;
  r.ring_inertia = V(9e-6, 17e-6, 9e-6);
  r.grip_mass = 0.065;
  r.blade_mass = 0.200;
  r.blade_com = V(0.0, 0.0, 0.330);
  r.blade_inertia = V(5.6e-3, 5.6e-3, 1.6e-5);
  return build(r);
}

Params h3_90() {
  // 700-class scale head: 5 blades, a driver pin at blade 1's azimuth, the
  // guide at the nose.
  Recipe r = head_550();
  r.plate_height = 0.082;
  r.ball_radius = 0.0300;
  r.arm_length = 0.0170;
  r.guide_deg = 0;
  r.servos = 3;
  r.servo[0] = {90, Arm::radial_in, 0.082};
  r.servo[1] = {-90, Arm::radial_in, 0.082};
  r.servo[2] = {180, Arm::radial_in, 0.082};
  r.blades = 5;
  r.hub_height = 0.075;
  r.ring_yaw = RingYaw::driver;
  r.driver_deg = 0;
  r.horn = V(0.0190, 0.0, 0.0140);
  r.link = 0.066;
  r.grip_mass = 0.040;
  r.blade_mass = 0.110;
  r.blade_com = V(0.0, 0.0, 0.300);
  r.blade_inertia = V(3.0e-3, 3.0e-3, 8.0e-6);
  return build(r);
}

Params h4_90() {
  // 700-class, 4 servos at 90 deg, 4 blades, guide between two servos.
  Recipe r = head_550();
  r.plate_height = 0.084;
  r.ball_radius = 0.0310;
  r.arm_length = 0.0170;
  r.guide_deg = 45;
  r.servos = 4;
  r.servo[0] = {90, Arm::ahead, 0.084};
  r.servo[1] = {-90, Arm::behind, 0.084};
  r.servo[2] = {180, Arm::radial_in, 0.084};
  r.servo[3] = {0, Arm::radial_in, 0.084};
  r.blades = 4;
  r.hub_height = 0.076;
  r.horn = V(0.0210, 0.0, 0.0130);
  r.link = 0.066;
  r.grip_mass = 0.055;
  r.blade_mass = 0.170;
  r.blade_com = V(0.0, 0.0, 0.320);
  r.blade_inertia = V(4.6e-3, 4.6e-3, 1.4e-5);
  return build(r);
}

Params h4_45() {
  // 600-class, 4 servos on the diagonals, 2 blades, a driver ring.
  Recipe r = head_550();
  r.plate_height = 0.080;
  r.ball_radius = 0.0290;
  r.servos = 4;
  r.servo[0] = {45, Arm::radial_in, 0.080};
  r.servo[1] = {-45, Arm::radial_in, 0.080};
  r.servo[2] = {135, Arm::radial_in, 0.080};
  r.servo[3] = {-135, Arm::radial_in, 0.080};
  r.ring_yaw = RingYaw::driver;
  r.driver_deg = -90;
  r.hub_height = 0.072;
  return build(r);
}

Params table1() { return Params::table1(); }

constexpr MechanismTemplate kTemplates[] = {
    {"table1", "the paper's machine (Liu et al., Table 1): 3 rockers at 0, 120, 240 deg, 2 blades, relative ring",
     "no flight-stack layout: servos at 0, 120, -120 deg (Rotorflight CP120's azimuths)", table1},
    {"h3-120", "550 class, H3-120: tangential arms in front, a radial rocker aft on a 5 mm longer pushrod, driver ring, 2 blades",
     "ArduPilot H_SW_TYPE = 3 (H3_120, servos at -60, 60, 180 deg clockwise); PX4 CA_SP0_COUNT = 3, "
     "CA_SP0_ANG0..2 = 300, 60, 180; Rotorflight swash type CP120 with the elevator servo at the rear (negative pitch rate)",
     h3_120},
    {"h3-135", "600 class, H3-135: radial arms, guide on the left, 3 blades",
     "ArduPilot H3 generic (H_SW_H3_SV1..3_POS = -45, 45, 180); PX4 CA_SP0_ANG0..2 = 315, 45, 180; "
     "Rotorflight swash type CP135 with the elevator servo at the rear",
     h3_135},
    {"h3-140", "700 class, H3-140: trailing-edge horns, front pushrods 8 mm shorter than the aft one, 2 blades",
     "ArduPilot H_SW_TYPE = 2 (H3_140; its factors are nominally +-45 deg) or H3 generic (-40, 40, 180); "
     "PX4 CA_SP0_ANG0..2 = 320, 40, 180; Rotorflight swash type CP140 with the elevator servo at the rear",
     h3_140},
    {"h3-90", "700 class scale head, H3-90: servos left, right and aft, 5 blades, driver ring, guide at the nose",
     "ArduPilot H3 generic (H_SW_H3_SV1..3_POS = -90, 90, 180); PX4 CA_SP0_ANG0..2 = 270, 90, 180",
     h3_90},
    {"h4-90", "700 class, H4-90: 4 servos at 90 deg (front, rear, left, right), 4 blades, guide at 45 deg",
     "ArduPilot H_SW_TYPE = 4 (H4_90: -90, 90, 180, 0); PX4 CA_SP0_COUNT = 4, CA_SP0_ANG0..3 = 270, 90, 180, 0",
     h4_90},
    {"h4-45", "600 class, H4-45: 4 servos on the diagonals, driver ring, 2 blades",
     "ArduPilot H_SW_TYPE = 5 (H4_45: -45, 45, -135, 135); PX4 CA_SP0_COUNT = 4, CA_SP0_ANG0..3 = 315, 45, 225, 135",
     h4_45},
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
  return std::atan2(-b[2], b[0]);
}

}  // namespace swashplate
