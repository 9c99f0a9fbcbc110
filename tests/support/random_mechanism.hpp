// Seeded random general mechanisms (docs/model.md) for the tests, and the list
// of mechanisms every general test runs on: the templates of
// io/templates.hpp plus random ones.
//
// A random mechanism has 3 or 4 servos at random, well-spread azimuths, each
// with a radial (inward or outward) or tangential (ahead or behind) arm whose
// output axis is tilted by up to 15 deg, plate balls a few mm above or below
// the plate, pushrods of unequal lengths leaning up to 10 deg from vertical
// and then lengthened or shortened by up to 2 mm (so phi_ref != 0); a random
// guide azimuth; a relative ring or a driver at a random azimuth; 1 to 8
// blades with a feathering axis tilted up to 5 deg, a horn ahead of or behind
// the axis and offset along the blade, the pitch link leaning up to 8 deg and
// off its design length by up to 1 mm (so the design pitch != 0); and mass on
// every body. Only descriptions that build and whose design pose is well
// conditioned (servo and rotor Jacobians, condition < 200) are kept.
#pragma once

#include <string>
#include <vector>

#include "support/mechanism.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/model.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/io/templates.hpp"

namespace swashplate::test {

// A unit vector within `tilt` rad of v (uniform direction of the tilt).
inline V3 tilted(Sweep& s, const V3& v, double tilt) {
  const V3 a = v.normalized();
  V3 p = a.unitOrthogonal();
  p = Rot(a, s.uniform(-kRefPi, kRefPi)) * p;
  return Rot(p, s.uniform(0, tilt)) * a;
}

// Principal moments (kg m^2) of a plausible rigid body: I_a + I_b >= I_c.
inline Vec3<double> principal_moments(Sweep& s, double lo, double hi) {
  const double a = s.uniform(lo, hi), c = s.uniform(lo, hi);
  return {a, (a + c) * s.uniform(0.55, 0.98), c};
}

// One random description (it may not build: see random_mechanism()).
inline Params random_description(Sweep& s) {
  Params p{ParamsNoInit{}};
  p.gravity = 9.81;
  p.has_mass_data = true;
  const double H = s.uniform(0.05, 0.09);
  p.plate = {H, s.uniform(-kRefPi, kRefPi), s.uniform(0.03, 0.07), principal_moments(s, 6e-6, 16e-6)};
  const int n = s.uniform(0, 1) < 0.5 ? 3 : 4;
  p.servo_count = n;
  const double ball_radius = s.uniform(0.025, 0.045), start = s.uniform(-kRefPi, kRefPi);
  for (int i = 0; i < kMaxServos; ++i) {
    p.servo[i] = ServoDescription<double>{};
    if (i >= n) continue;
    ServoDescription<double>& d = p.servo[i];
    const double psi = start + 2 * kRefPi * i / n + s.uniform(-0.35, 0.35);
    const V3 rad = radial(psi), tan(-std::sin(psi), 0, -std::cos(psi));  // tan = d radial / d psi
    const double L = s.uniform(0.012, 0.028);
    V3 arm, axis;
    switch (int(s.uniform(0, 4))) {
      case 0: arm = -L * rad, axis = tan; break;   // radial, pointing in
      case 1: arm = L * rad, axis = -tan; break;   // radial, pointing out
      case 2: arm = L * tan, axis = rad; break;    // tangential, ahead
      default: arm = -L * tan, axis = -rad; break;  // tangential, behind
    }
    d.axis = tilted(s, axis, 15 * kRefPi / 180);
    // The arm as the builder sets it: normal to the (tilted) axis.
    d.arm = (arm - arm.dot(d.axis) * d.axis).normalized() * L;
    d.ball = ball_radius * s.uniform(0.9, 1.1) * rad + V3(0, s.uniform(-3e-3, 3e-3), 0);
    const double rod = s.uniform(0.06, 0.09);
    const V3 C0 = V3(0, H, 0) + d.ball - rod * tilted(s, V3::UnitY(), 10 * kRefPi / 180);
    d.pivot = C0 - d.arm;
    d.rod = rod + s.uniform(-2e-3, 2e-3);
    d.travel_min = -s.uniform(50, 70) * kRefPi / 180;
    d.travel_max = s.uniform(50, 70) * kRefPi / 180;
    d.mass = s.uniform(0.002, 0.006);
    d.com = 0.5 * d.arm + V3(s.uniform(-2e-3, 2e-3), s.uniform(-2e-3, 2e-3), s.uniform(-2e-3, 2e-3));
    d.inertia = d.mass * L * L / 12;
    d.rod_mass = s.uniform(0.002, 0.005);
  }
  RotorDescription<double>& r = p.rotor;
  r.blades = 1 + int(s.uniform(0, 8));
  r.hub_height = s.uniform(0.05, 0.08);
  r.ring_yaw = s.uniform(0, 1) < 0.5 ? RingYaw::relative : RingYaw::driver;
  r.driver_azimuth = s.uniform(-kRefPi, kRefPi);
  r.ring_mass = s.uniform(0.02, 0.06);
  r.ring_inertia = principal_moments(s, 5e-6, 12e-6);
  BladeDescription<double>& b = r.blade;
  b.feathering_axis = tilted(s, V3::UnitZ(), 5 * kRefPi / 180);
  const double lever = s.uniform(0.015, 0.03) * (s.uniform(0, 1) < 0.5 ? 1 : -1);
  b.horn = V3(lever, s.uniform(-3e-3, 3e-3), s.uniform(-0.015, 0.015));
  const double link = s.uniform(0.05, 0.08);
  b.ring_ball = b.horn + V3(0, r.hub_height, 0) - link * tilted(s, V3::UnitY(), 8 * kRefPi / 180);
  b.link = link + s.uniform(-1e-3, 1e-3);
  b.link_mass = s.uniform(0.002, 0.004);
  b.grip_mass = s.uniform(0.03, 0.09);
  b.grip_com = V3(s.uniform(-3e-3, 3e-3), s.uniform(-3e-3, 3e-3), s.uniform(0.01, 0.05));
  b.grip_inertia = principal_moments(s, 4e-6, 25e-6);
  b.blade_mass = s.uniform(0.05, 0.2);
  b.blade_com = V3(s.uniform(-5e-3, 5e-3), s.uniform(-2e-3, 2e-3), s.uniform(0.2, 0.35));
  b.blade_inertia = V3(1, 1, 0.004) * s.uniform(2e-3, 5e-3);
  b.blade_inertia[1] *= s.uniform(0.998, 1.0);  // I_y + I_z >= I_x
  return p;
}

// Whether a description builds and its design pose is well conditioned.
inline bool usable(const Params& p) {
  Model<double> m{ModelNoInit{}};
  if (!build_model(p, m)) return false;
  PlateLoops<double> L;
  evaluate_loops(m, PoseTrig<double>{0, 1, 0, 1, 0}, m.phi_ref, L);
  ServoJacobian<double> J;
  double cond = 0;
  if (!servo_jacobian(L, m, J, &cond) || cond > 200) return false;
  RotorJacobian<double> JR;
  for (double tt : {0.0, 1.0, 2.0, 3.0, 4.0, 5.0})
    if (!rotor_jacobian(m, PlatePose<double>{}, tt, Closure::exact, JR)) return false;
  return true;
}

// A random mechanism that builds (redrawn until one does; `draws` counts the attempts).
inline Params random_mechanism(Sweep& s, int* draws = nullptr) {
  for (int k = 1;; ++k) {
    const Params p = random_description(s);
    if (usable(p) || k == 1000) {
      if (draws) *draws = k;
      return p;
    }
  }
}

struct MechanismCase {
  std::string name;
  Params params;
  bool random = false;
};

// Every template, then `random` seeded random mechanisms.
inline std::vector<MechanismCase> mechanism_cases(int random = 12, std::uint64_t seed = 20261215) {
  std::vector<MechanismCase> out;
  for (const MechanismTemplate& t : mechanism_templates()) out.push_back({std::string(t.name), t.build(), false});
  Sweep s(seed);
  for (int i = 0; i < random; ++i)
    out.push_back({"random " + std::to_string(i) + " (seed " + std::to_string(s.seed) + ")", random_mechanism(s), true});
  return out;
}

}  // namespace swashplate::test

namespace swashplate::test {

// A box of plate poses a mechanism can mostly reach: h within half the
// shortest arm, tilts that move the farthest ball by as much. For Table 1
// (25 mm arms, 44.5 mm ball radius): |h| <= 12.5 mm, |alpha|, |beta| <= 0.28.
struct PoseBox {
  double h, tilt;
};
inline PoseBox pose_box(const Params& p, double fraction = 0.5) {
  double arm = 1, ball = 0;
  for (int i = 0; i < p.servo_count; ++i) {
    const V3 a = p.servo[i].axis.normalized();
    arm = std::min(arm, (p.servo[i].arm - p.servo[i].arm.dot(a) * a).norm());
    ball = std::max(ball, std::hypot(p.servo[i].ball[0], p.servo[i].ball[2]));
  }
  return {fraction * arm, fraction * arm / ball};
}
inline PlatePose<double> random_pose(Sweep& s, const PoseBox& b) {
  return {s.uniform(-b.h, b.h), s.uniform(-b.tilt, b.tilt), s.uniform(-b.tilt, b.tilt)};
}

}  // namespace swashplate::test

namespace swashplate::test {

// A mechanism case with its model, its independent restatement
// (support/mechanism.hpp) and its pose box.
struct Rig {
  std::string name;
  Params p;
  Model<double> m;
  Mechanism ref;
  PoseBox box;
  bool random = false;
  explicit Rig(const MechanismCase& c)
      : name(c.name), p(c.params), m(c.params), ref(c.params), box(pose_box(c.params)), random(c.random) {}
  int n() const { return m.servo_count; }
  int blades() const { return m.rotor.blades; }
  bool table1() const { return name == "table1"; }
};

// Every template, then 12 random mechanisms (built once per test binary).
inline const std::vector<Rig>& rigs() {
  static const std::vector<Rig> r = [] {
    std::vector<Rig> v;
    for (const MechanismCase& c : mechanism_cases()) v.emplace_back(c);
    return v;
  }();
  return r;
}

}  // namespace swashplate::test
