// General mechanisms for tests, built from plain geometry (docs/model.md's
// description, nothing of the core's): servos placed by the azimuth of their
// plate ball, arms radial or tangential, pushrods of their own lengths, the
// guide and the ring driver anywhere, 1 to 8 blades, mass on every body.
//
// test_mechanisms() is the list every cross-check loops over; the named
// templates of io/templates.hpp join it when they exist.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "swashplate/core/params.hpp"
#include "swashplate/io/templates.hpp"

namespace swashplate::test {

inline constexpr double kTestPi = 3.14159265358979323846;
inline double deg(double d) { return d * kTestPi / 180; }

// radial(psi) = Ry(psi) e_x = (cos psi, 0, -sin psi) and the horizontal
// tangent t(psi) = d radial / d psi = (-sin psi, 0, -cos psi).
inline Vec3<double> radial_dir(double psi) { return {std::cos(psi), 0, -std::sin(psi)}; }
inline Vec3<double> tangent_dir(double psi) { return {-std::sin(psi), 0, -std::cos(psi)}; }

enum class ArmKind {
  radial_out,  // pivot outside the ball's radius, arm pointing in (Table 1's rockers); axis tangential
  radial_in,   // pivot inside, arm pointing out; axis tangential
  tangential,  // arm along the tangent, axis radial
};

// Servo i: its plate ball at azimuth psi on radius r (plate frame, height 0);
// its rod vertical at the design pose with phi = 0, the arm horizontal, of
// length L, turning so that phi > 0 raises the ball (the ball moves along
// +Y0 at phi = 0). Mass data: arm mass m, CoM 45 % along the arm and 2 mm
// along the axis, moment m L^2 / 12 + 2e-8; rod mass rod_mass.
inline void place_servo(Params& p, int i, double psi, double r, double rod, double L, ArmKind kind, double m = 2e-3,
                        double rod_mass = 0) {
  ServoDescription<double>& s = p.servo[i];
  s.ball = r * radial_dir(psi);
  const Vec3<double> B(s.ball[0], p.plate.height, s.ball[2]);
  const Vec3<double> C = B - Vec3<double>(0, rod, 0);
  // dC/dphi = axis x arm must be +L e_y: t x radial = -e_y, radial x t = +e_y.
  switch (kind) {
    case ArmKind::radial_out:
      s.arm = -L * radial_dir(psi), s.axis = tangent_dir(psi);
      break;
    case ArmKind::radial_in:
      s.arm = L * radial_dir(psi), s.axis = -tangent_dir(psi);
      break;
    case ArmKind::tangential:
      s.arm = L * tangent_dir(psi), s.axis = radial_dir(psi);
      break;
  }
  s.pivot = C - s.arm;
  s.rod = rod;
  s.travel_min = -1.2, s.travel_max = 1.2;
  s.mass = m;
  s.com = 0.45 * s.arm + 2e-3 * s.axis;
  s.inertia = m * L * L / 12 + 2e-8;
  s.rod_mass = rod_mass;
}

// Blade 1 (at theta_t = 0): feathering axis u, horn E^0 - Q, and the ring's
// ball D^R = the horn's point shifted by `offset` and dropped to the ring's
// plane (y = ring_y); the link is the ball distance at the design pose plus
// `link_extra` (0: the design pitch is zero).
inline void place_rotor(Params& p, int blades, const Vec3<double>& u, const Vec3<double>& horn,
                        const Vec3<double>& offset, double ring_y = 0, double link_extra = 0) {
  RotorDescription<double>& q = p.rotor;
  q.blades = blades;
  q.blade.feathering_axis = u.normalized();
  q.blade.horn = horn;
  q.blade.ring_ball = Vec3<double>(horn[0] + offset[0], ring_y, horn[2] + offset[2]);
  const Vec3<double> E = Vec3<double>(0, p.plate.height + q.hub_height, 0) + horn;
  const Vec3<double> D = Vec3<double>(0, p.plate.height, 0) + q.blade.ring_ball;
  q.blade.link = (E - D).norm() + link_extra;
}

// Mass on every body (plate and ring anisotropic, grip and blade CoMs off
// the feathering axis, rods and links heavy).
inline void heavy(Params& p, double rod_mass = 3e-3, double link_mass = 2.5e-3) {
  p.plate.mass = 0.06;
  p.plate.inertia = {14e-6, 26e-6, 13e-6};
  for (int i = 0; i < p.servo_count; ++i) p.servo[i].rod_mass = rod_mass;
  RotorDescription<double>& q = p.rotor;
  q.ring_mass = 0.05;
  q.ring_inertia = {9.5e-6, 18e-6, 10e-6};
  q.blade.link_mass = link_mass;
  q.blade.grip_mass = 0.08;
  q.blade.grip_com = {2e-3, 1e-3, 50e-3};
  q.blade.grip_inertia = {23e-6, 27e-6, 6e-6};
  q.blade.blade_mass = 0.12;
  q.blade.blade_com = {3e-3, -1e-3, 0.25};
  q.blade.blade_inertia = {800e-6, 790e-6, 12e-6};
  p.has_mass_data = true;
}

struct TestMechanism {
  std::string name;
  Params params;
};

// Table 1 with every optional mass switched on (rods, links, blade).
inline Params table1_heavy() {
  Params p = Params::table1();
  for (int i = 0; i < 3; ++i) p.servo[i].rod_mass = 4e-3;
  p.rotor.blade.link_mass = 3e-3;
  p.rotor.blade.blade_mass = 0.12;
  p.rotor.blade.blade_com = {0, 0, 0.25};
  return p;
}

// H3-140-like: balls at 0, 140, 220 deg, radial arms (pivots outside),
// unequal rods (rod 2 0.8 mm longer than its vertical distance: phi_ref != 0),
// guide at 90 deg, a driver ring at 30 deg, 3 blades with a link longer than
// the design distance (theta_ref != 0), mass everywhere.
inline Params h3_140_radial() {
  Params p = Params::table1();
  p.plate.guide_azimuth = deg(90);
  const double psi[3] = {0, 140, 220}, rod[3] = {0.058, 0.060, 0.062};
  for (int i = 0; i < 3; ++i) place_servo(p, i, deg(psi[i]), 0.045, rod[i], 0.024, ArmKind::radial_out);
  p.servo[1].rod += 0.8e-3;
  p.rotor.ring_yaw = RingYaw::driver;
  p.rotor.driver_azimuth = deg(30);
  p.rotor.hub_height = 0.065;
  place_rotor(p, 3, {0, 0, 1}, {0.028, 0.002, 0.004}, {0.003, 0, -0.002}, -0.003, 0.4e-3);
  heavy(p);
  return p;
}

// H3-120 with tangential arms (axes radial), balls at 90, 210, 330 deg, guide
// at 210 deg, the relative ring, one blade with a coned feathering axis.
inline Params h3_120_tangential() {
  Params p = Params::table1();
  p.plate.guide_azimuth = deg(210);
  const double psi[3] = {90, 210, 330};
  for (int i = 0; i < 3; ++i) place_servo(p, i, deg(psi[i]), 0.04, 0.055 + 0.003 * i, 0.02, ArmKind::tangential);
  p.rotor.ring_yaw = RingYaw::relative;
  place_rotor(p, 1, {0, 0.06, 1}, {0.025, 0.003, 0.01}, {0.002, 0, 0.001});
  heavy(p);
  return p;
}

// H4 at 0, 90, 180, 270 deg, arms alternately radial (in and out) and
// tangential, guide at 90 deg, a driver ring at 0, 4 blades.
inline Params h4_90_mixed() {
  Params p = Params::table1();
  p.servo_count = 4;
  p.plate.guide_azimuth = deg(90);
  const ArmKind kind[4] = {ArmKind::radial_out, ArmKind::tangential, ArmKind::radial_in, ArmKind::tangential};
  for (int i = 0; i < 4; ++i) place_servo(p, i, deg(90.0 * i), 0.042, 0.057 + 0.002 * i, 0.022, kind[i]);
  p.rotor.ring_yaw = RingYaw::driver;
  p.rotor.driver_azimuth = 0;
  place_rotor(p, 4, {0, 0, 1}, {0.026, 0, 0}, {0, 0, 0});
  heavy(p);
  return p;
}

// H4 at 45, 135, 225, 315 deg, tangential arms, guide at 0, a driver ring at
// -60 deg, 5 blades, one rod 0.5 mm short.
inline Params h4_45_tangential() {
  Params p = Params::table1();
  p.servo_count = 4;
  p.plate.guide_azimuth = 0;
  for (int i = 0; i < 4; ++i) place_servo(p, i, deg(45 + 90.0 * i), 0.044, 0.06, 0.021, ArmKind::tangential);
  p.servo[2].rod -= 0.5e-3;
  p.rotor.ring_yaw = RingYaw::driver;
  p.rotor.driver_azimuth = deg(-60);
  place_rotor(p, 5, {0.02, 0, 1}, {0.027, -0.002, 0.006}, {-0.002, 0, 0.002}, 0.002);
  heavy(p);
  return p;
}

// Every mechanism the cross-checks loop over: the hand-made ones above and
// every named template of io/templates.hpp but table1 (h3-120, h3-135,
// h3-140, h3-90, h4-90, h4-45, ...), by mechanism_template(name, params).
inline std::vector<TestMechanism> test_mechanisms() {
  std::vector<TestMechanism> out = {
      {"table1", Params::table1()},
      {"table1-heavy", table1_heavy()},
      {"h3-140-radial", h3_140_radial()},
      {"h3-120-tangential", h3_120_tangential()},
      {"h4-90-mixed", h4_90_mixed()},
      {"h4-45-tangential", h4_45_tangential()},
  };
  for (const MechanismTemplate& t : mechanism_templates())
    if (std::string(t.name) != "table1") out.push_back({"template " + std::string(t.name), t.build()});
  return out;
}

}  // namespace swashplate::test
