// The description of a mechanism (docs/model.md, section 2): any single-rotor
// swashplate with 3 or 4 servos anywhere, pushrods of their own lengths, an
// anti-rotation guide and a ring driver at their own azimuths, and 1 to 8
// equally spaced blades. Plain data in the scalar S (double for what a user
// writes in a file; float for the C API's freestanding model), in {0}
// (origin on the shaft at the servo platform, X0 to the nose, Y0 up the
// shaft, Z0 to the right) and SI units.
//
// The real-time core works on a Model<T> built from it (core/model.hpp).
// Table 1 of the paper (docs/model.md, section 1) is typed once, in
// table1_params(); BasicParams<S>{} is that machine.
#pragma once

#include <cstdint>

#include "swashplate/core/types.hpp"

namespace swashplate {

// Capacities of the fixed-size core (no heap): every array is this long and
// the first servo_count / blades entries are used.
inline constexpr int kMaxServos = 4;
inline constexpr int kMaxBlades = 8;

// How the rotating ring's yaw is set (docs/model.md, eq. 3.1 and 3.2).
enum class RingYaw : std::uint8_t {
  relative = 0,  // R_R = R_NR Ry(theta_t): the ring turns by theta_t relative to the plate (the paper's eq. 23)
  driver = 1,    // a driver pin at azimuth psi_d keeps the ring's radial(psi_d) in the shaft plane at theta_t + psi_d
};

// Which way the rotor turns, seen from above (docs/model.md, section 3). Both
// keep theta_b > 0 leading edge up: a ccw rotor's blade 1 extends along +u
// from the hub, a cw rotor's along -u (its feathering axis points inward).
// theta_t is the hub's angle about +Y0 either way; a cw rotor turns with
// d theta_t / dt < 0.
enum class Rotation : std::uint8_t {
  ccw = 0,  // counter-clockwise seen from above
  cw = 1,   // clockwise seen from above
};

// One servo (docs/model.md, eq. 2.3). The arm's ball is
// C_i(phi_i) = pivot + Rot(axis, phi_i) arm; phi_i > 0 turns right-handed about `axis`.
template <class S>
struct ServoDescription {
  Vec3<S> pivot = Vec3<S>::Zero();  // A_i: a point on the output axis (m)
  Vec3<S> axis = Vec3<S>::Zero();   // a_i: unit vector of the output axis
  Vec3<S> arm = Vec3<S>::Zero();    // c_i: from A_i to the arm's ball at phi_i = 0 (m)
  Vec3<S> ball = Vec3<S>::Zero();   // B_i^p: the plate's ball in the plate frame, from O' (m)
  S rod = S(0);                     // l_i: pushrod length |B_i - C_i| (m)
  S travel_min = S(0), travel_max = S(0);  // [phi_min, phi_max] (rad); must contain phi_ref strictly
  // Mass data (used by the dynamics only).
  S mass = S(0);                    // arm mass (kg)
  Vec3<S> com = Vec3<S>::Zero();    // c_i^m: arm centre of mass from A_i at phi_i = 0 (m)
  S inertia = S(0);                 // arm moment of inertia about its CoM, parallel to a_i (kg m^2)
  S rod_mass = S(0);                // pushrod mass, a uniform slender bar (kg)
};

template <class S>
struct PlateDescription {
  S height = S(0);         // H: plate centre O' above the origin at the design pose (m)
  S guide_azimuth = S(0);  // psi_g: azimuth of the anti-rotation guide (rad)
  S mass = S(0);           // kg, at O'
  Vec3<S> inertia = Vec3<S>::Zero();  // principal moments about O' in the plate frame (kg m^2)
};

// Blade 1 at theta_t = 0, theta_b = 0; blade k is it turned by 2 pi (k - 1) / n_b about +Y0.
template <class S>
struct BladeDescription {
  Vec3<S> feathering_axis = Vec3<S>::Zero();  // u: unit, through the hub centre Q
  Vec3<S> horn = Vec3<S>::Zero();             // E^0 - Q: the pitch horn's ball (m)
  Vec3<S> ring_ball = Vec3<S>::Zero();        // D^R: the ring's ball in the ring frame, from O' (m)
  S link = S(0);                              // l_R: pitch link length |E_k - D_k| (m)
  // Mass data.
  S link_mass = S(0);                         // each pitch link, a uniform slender bar (kg)
  S grip_mass = S(0);
  Vec3<S> grip_com = Vec3<S>::Zero();         // in the grip frame, from Q (m)
  Vec3<S> grip_inertia = Vec3<S>::Zero();     // principal moments about the CoM, grip frame
  S blade_mass = S(0);
  Vec3<S> blade_com = Vec3<S>::Zero();
  Vec3<S> blade_inertia = Vec3<S>::Zero();
};

template <class S>
struct RotorDescription {
  int blades = 0;        // n_b, 1..8
  S hub_height = S(0);   // H_R: hub centre Q above O' at the design pose (m)
  RingYaw ring_yaw = RingYaw::relative;
  S driver_azimuth = S(0);  // psi_d (rad), with RingYaw::driver
  S ring_mass = S(0);
  Vec3<S> ring_inertia = Vec3<S>::Zero();  // principal moments about O' in the ring frame
  BladeDescription<S> blade;
  Rotation rotation = Rotation::ccw;  // which way the rotor turns (the blade's side of its axis)
};

struct ParamsNoInit {};

template <class S>
struct BasicParams {
  S gravity = S(0);  // m/s^2, along -Y0
  PlateDescription<S> plate;
  int servo_count = 0;  // n, 3 or 4
  ServoDescription<S> servo[kMaxServos];
  RotorDescription<S> rotor;
  // False when the description carries no mass data (a file with no mass
  // keys): the kinematics need none, the dynamics refuse such a model.
  bool has_mass_data = true;

  // Table 1 of the paper (docs/model.md, section 1).
  BasicParams();
  explicit BasicParams(ParamsNoInit) noexcept {}
  static BasicParams table1() { return BasicParams(); }

  template <class U>
  BasicParams<U> cast() const noexcept;
};

using Params = BasicParams<double>;

// Table 1 of the paper in SI, in the general form (the one place its values are typed).
template <class S>
BasicParams<S> table1_params() noexcept;

template <class S>
BasicParams<S>::BasicParams() : BasicParams(table1_params<S>()) {}

template <class S>
template <class U>
BasicParams<U> BasicParams<S>::cast() const noexcept {
  BasicParams<U> o{ParamsNoInit{}};
  auto v = [](const Vec3<S>& x) { return x.template cast<U>(); };
  o.gravity = U(gravity);
  o.plate = {U(plate.height), U(plate.guide_azimuth), U(plate.mass), v(plate.inertia)};
  o.servo_count = servo_count;
  for (int i = 0; i < kMaxServos; ++i) {
    const ServoDescription<S>& s = servo[i];
    o.servo[i] = {v(s.pivot), v(s.axis), v(s.arm), v(s.ball), U(s.rod), U(s.travel_min), U(s.travel_max),
                  U(s.mass), v(s.com), U(s.inertia), U(s.rod_mass)};
  }
  const BladeDescription<S>& b = rotor.blade;
  o.rotor = {rotor.blades, U(rotor.hub_height), rotor.ring_yaw, U(rotor.driver_azimuth), U(rotor.ring_mass),
             v(rotor.ring_inertia),
             {v(b.feathering_axis), v(b.horn), v(b.ring_ball), U(b.link), U(b.link_mass), U(b.grip_mass),
              v(b.grip_com), v(b.grip_inertia), U(b.blade_mass), v(b.blade_com), v(b.blade_inertia)}};
  o.rotor.rotation = rotor.rotation;
  o.has_mass_data = has_mass_data;
  return o;
}

extern template BasicParams<double> table1_params<double>() noexcept;
extern template BasicParams<float> table1_params<float>() noexcept;

}  // namespace swashplate
