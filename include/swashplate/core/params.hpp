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

// How the rotating ring's yaw is set (docs/model.md, eq. 3.1 and 3.2).
enum class RingYaw : std::uint8_t {
  relative = 0,  // R_R = R_NR Ry(theta_t): the ring turns by theta_t relative to the plate (the paper's eq. 23)
  driver = 1,    // a driver pin at azimuth psi_d keeps the ring's radial(psi_d) in the shaft plane at theta_t + psi_d
};

// The ring yaw's names (the file's rotor.ring_yaw, CLI, Python; types.hpp).
inline constexpr const char* kRingYawNames[] = {"relative", "driver"};
constexpr const char* to_string(RingYaw y) noexcept { return kRingYawNames[std::size_t(y)]; }
constexpr bool from_string(std::string_view name, RingYaw& out) noexcept { return from_names(kRingYawNames, name, out); }

// The ring yaw a closure places the ring with: the paper's planar closure
// keeps eq. 3.1's frame (relative) whatever the description says (docs/model.md
// eq. 3.8); the exact closure uses the described one.
constexpr RingYaw placed_ring_yaw(Closure c, RingYaw described) noexcept {
  return c == Closure::paper ? RingYaw::relative : described;
}

// Which way the rotor turns, seen from above (docs/model.md, section 3). Both
// keep theta_b > 0 leading edge up: a ccw rotor's blade 1 extends along +u
// from the hub, a cw rotor's along -u (its feathering axis points inward).
// theta_t is the hub's angle about +Y0 either way; a cw rotor turns with
// d theta_t / dt < 0.
enum class Rotation : std::uint8_t {
  ccw = 0,  // counter-clockwise seen from above
  cw = 1,   // clockwise seen from above
};

// The rotation's names (the file's rotor.rotation, CLI, Python; types.hpp).
inline constexpr const char* kRotationNames[] = {"ccw", "cw"};
constexpr const char* to_string(Rotation r) noexcept { return kRotationNames[std::size_t(r)]; }
constexpr bool from_string(std::string_view name, Rotation& out) noexcept { return from_names(kRotationNames, name, out); }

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

  SWASHPLATE_CAST_MEMBERS(ServoDescription, pivot, axis, arm, ball, rod, travel_min, travel_max,
                          mass, com, inertia, rod_mass)
  SWASHPLATE_MEMBERWISE_EQUAL(ServoDescription)
};

template <class S>
struct PlateDescription {
  S height = S(0);         // H: plate centre O' above the origin at the design pose (m)
  S guide_azimuth = S(0);  // psi_g: azimuth of the anti-rotation guide (rad)
  S mass = S(0);           // kg, at O'
  Vec3<S> inertia = Vec3<S>::Zero();  // principal moments about O' in the plate frame (kg m^2)

  SWASHPLATE_CAST_MEMBERS(PlateDescription, height, guide_azimuth, mass, inertia)
  SWASHPLATE_MEMBERWISE_EQUAL(PlateDescription)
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

  SWASHPLATE_CAST_MEMBERS(BladeDescription, feathering_axis, horn, ring_ball, link, link_mass,
                          grip_mass, grip_com, grip_inertia, blade_mass, blade_com, blade_inertia)
  SWASHPLATE_MEMBERWISE_EQUAL(BladeDescription)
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

  SWASHPLATE_CAST_MEMBERS(RotorDescription, blades, hub_height, ring_yaw, driver_azimuth, ring_mass,
                          ring_inertia, blade, rotation)
  SWASHPLATE_MEMBERWISE_EQUAL(RotorDescription)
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

  // The same description in another scalar, each member by its own cast().
  SWASHPLATE_MEMBERS(gravity, plate, servo_count, servo, rotor, has_mass_data)
  template <class U>
  BasicParams<U> cast() const noexcept;
  SWASHPLATE_MEMBERWISE_EQUAL(BasicParams)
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
  cast_members<U>(o.members(), members());
  return o;
}

extern template BasicParams<double> table1_params<double>() noexcept;
extern template BasicParams<float> table1_params<float>() noexcept;

}  // namespace swashplate
