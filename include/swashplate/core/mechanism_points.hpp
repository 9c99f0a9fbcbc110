// Where every part of the mechanism is at one state (q, the plate pose and
// the rotor azimuth), in {0}: the points a drawing marks and a multibody
// export places its bodies at (docs/model.md, sections 2-3). Every point is
// the kinematics' own (plate_kinematics: B_i, C_i; rotor_kinematics: D_k,
// E_k), turned from the guide frame {G} into {0} by Ry(psi_g).
//
// Heap-free and real-time safe like the rest of the core, though its callers
// (the drawing, the MJCF export) are offline.
#pragma once

#include "swashplate/core/model.hpp"

namespace swashplate {

// Servo i (docs/model.md, eq. 2.3-2.4).
template <class T>
struct ServoPoints {
  Vec3<T> pivot;       // A_i, on the output axis
  Vec3<T> axis;        // a_i (unit)
  Vec3<T> centre;      // K_i = A_i + (a_i . c_i) a_i, the centre of the arm ball's circle
  Vec3<T> arm_ball;    // C_i(phi_i) = K_i + cos(phi_i) u_i + sin(phi_i) w_i
  Vec3<T> plate_ball;  // B_i = O' + R_NR B_i^p
  T residual;          // |B_i - C_i| - l_i (m): 0 at an assembled state, the binding with 4 servos
};

// Blade k (docs/model.md, section 3).
template <class T>
struct BladePoints {
  T azimuth;           // psi_k = theta_t + 2 pi (k - 1) / n_b (rad): the hub's angle, not where the blade points
  T pitch;             // theta_k (rad), the working solution of eq. 3.4
  Vec3<T> axis;        // u_k = Ry(psi_k) u, the feathering axis through Q
  Vec3<T> span;        // s u_k: outward along the blade (s = +1 ccw, -1 cw; docs/model.md 3.9)
  Vec3<T> ring_ball;   // D_k: the ring's ball (exact closure), or the paper's planar point (eq. 3.8)
  Vec3<T> horn_ball;   // E_k = Q + Ry(psi_k) Rot(u, theta_k) E^0
  Mat3<T> grip;        // R_bk = Ry(psi_k) Rot(u, theta_k): the grip frame (blade 1's description frame) in {0}
};

// Where the guide's and the driver's pins sit, as a multiple of the plate's
// (the ring's) radius: just outside the rim, clear of the balls. Any radius
// gives the same constraint (a point of the plate's radial(psi_g) stays in a
// vertical plane through the shaft exactly when the whole radial does).
inline constexpr double kPinRadius = 1.2;

template <class T>
struct MechanismPoints {
  int servo_count = 0, blades = 0;
  PlatePose<T> pose;
  ServoAngles<T> phi;
  T azimuth = T(0);  // theta_t
  Closure closure = Closure::exact;
  RingYaw ring_yaw = RingYaw::relative;  // as the ring body is placed (relative under the paper closure)
  Vec3<T> plate_centre;   // O' = (0, H + h, 0)
  Vec3<T> plate_normal;   // n = R_NR e_y
  Vec3<T> hub_centre;     // Q = (0, H + H_R, 0)
  Mat3<T> plate_rotation; // R_NR = Ry(psi_g) Rz(alpha) Rx(beta) Ry(-psi_g) (eq. 2.2)
  Mat3<T> ring_rotation;  // R_R: R_NR Ry(theta_t) (relative, eq. 3.1) or Ry(theta_t + psi_d) Rz(a) Rx(b) Ry(-psi_d) (driver, eq. 3.2)
  // Radii of the drawn plate and ring: the largest distance of a plate ball
  // from the shaft at the design pose, the ring ball's.
  T plate_radius = T(0), ring_radius = T(0);
  // The anti-rotation guide: the plate's point G = O' + kPinRadius
  // plate_radius R_NR radial(psi_g) stays in the vertical plane through the
  // shaft spanned by e_y and guide_radial = radial(psi_g) (eq. 2.2).
  Vec3<T> guide_point, guide_radial;
  // The driver (RingYaw::driver only, else zero): the ring's point
  // P = O' + kPinRadius ring_radius R_R radial(psi_d) stays in the hub's vertical plane
  // spanned by e_y and driver_radial = radial(theta_t + psi_d) (eq. 3.2).
  Vec3<T> driver_point, driver_radial;
  ServoPoints<T> servo[kMaxServos];
  BladePoints<T> blade[kMaxBlades];
};

// The points of the mechanism at servo angles `phi`, plate pose `x`, rotor
// azimuth theta_t and closure `c`. The state is taken as given: B_i and C_i
// are placed from x and phi independently, and each servo's `residual` says
// how far its rod is from its length (a caller draws an unassembled state
// knowingly; solve phi from x by servo_angles() or x from phi by
// direct_kinematics() first). The blade pitches are solved from x (eq. 3.4).
// Fails with invalid_model, non_finite_input (index: 1-3 the pose, 4..3+n
// phi, 4+n the azimuth), closure_unsupported, upper_rod_unreachable (which
// blade, by how much) or plate_singular (a driver ring whose normal is
// horizontal); `out` is written only on success.
template <class T>
Status<T> mechanism_points(const Model<T>& m, const PlatePose<T>& x, const ServoAngles<T>& phi, T azimuth, Closure c,
                           MechanismPoints<T>& out) noexcept;

}  // namespace swashplate
