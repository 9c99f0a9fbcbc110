// The rotating side: blade pitches from the plate pose and the rotor azimuth
// theta_t, their Jacobian and acceleration bias (docs/model.md, section 3).
//
// Blade k sits at azimuth psi_k = theta_t + 2 pi (k - 1) / n_b. Its closure
// |E_k - D_k| = l_R reads, with w = Q - D_k + Ry(psi_k) horn_par,
//   (w . Ry(psi_k) horn_u) cos(theta_k) + (w . Ry(psi_k) horn_w) sin(theta_k)
//       = (l_R^2 - |w|^2 - |horn_u|^2) / 2                              (eq. 3.4)
// for both closures; they differ only in the ring ball D_k:
//   exact: the ring's true ball, its yaw set by RingYaw (eq. 3.1-3.3);
//   paper: O' + r_R (cos phi_t e_r + sin phi_t e_y), the planar point of the
//          paper's eq. 24 (phi_t: the plate's slope at psi_k), for the paper's
//          rotor topology only (otherwise Error::closure_unsupported).
#pragma once

#include "swashplate/core/model.hpp"

namespace swashplate {

// One blade's closure evaluated at a pose, azimuth and (solved) pitch.
template <class T>
struct BladeLoop {
  T cpsi, spsi;                // blade azimuth psi_k in {G}
  T cth, sth;                  // pitch theta_k
  Vec3<T> d;                   // D_k - O'
  Vec3<T> D, E, e;             // ring ball, horn ball, link vector E - D
  Vec3<T> r;                   // E - Q
  Vec3<T> axis;                // the feathering axis Ry(psi_k) u
  Eigen::Matrix<T, 3, 4> dD;   // dD/d(h, alpha, beta, theta_t)
  Vec3<T> dE_pitch, dE_psi;    // dE/dtheta_k, dE/dtheta_t
  T delta;                     // e . dE/dtheta_k (the denominator of eq. 3.6)
  T cphi, sphi;                // paper closure: the slope phi_t(psi_k)
};

template <class T>
struct RotorLoops {
  Closure closure = Closure::exact;
  int blades = 2;
  PoseTrig<T> pose;
  T ct = T(1), st = T(0);      // theta_t
  Mat3<T> R;                   // the plate's orientation in {G}
  Vec3<T> normal, beta_axis;
  // The ring's orientation in {G} and the partials of its angular velocity
  // with respect to (h_dot, alpha_dot, beta_dot, theta_t_dot) (eq. 3.3).
  // Under the paper closure the ring body keeps the paper's frame (relative).
  // ring_R is set for the driver ring only (ring_rotation() for either).
  RingYaw ring_yaw = RingYaw::relative;
  Mat3<T> ring_R;
  Eigen::Matrix<T, 3, 4> ring_W;
  // Driver ring: Ry(Theta) Rz(a) Rx(b) with Theta = theta_t + psi_d - psi_g;
  // relative ring: (cT, sT) of theta_t - psi_g.
  T cT = T(1), sT = T(0), ca = T(1), sa = T(0), cb = T(1), sb = T(0);
  BladeLoop<T> blade[kMaxBlades];
};

// The rotor Jacobian J_R (rows k < n_b used): theta_dot = J_R (x_dot, theta_t_dot).
template <class T>
using RotorJacobian = Eigen::Matrix<T, 8, 4>;

// Blade pitches from a pose and the rotor azimuth, closed form. Fails with
// upper_rod_unreachable (which blade, by how much) or closure_unsupported.
// If `loops` is given it receives the evaluated closures for the Jacobian and bias.
template <class T>
Status<T> blade_pitch(const Model<T>& m, const PoseTrig<T>& x, T c_azimuth, T s_azimuth, Closure c,
                      BladePitch<T>& out, RotorLoops<T>* loops = nullptr) noexcept;
template <class T>
Status<T> blade_pitch(const Model<T>& m, const PlatePose<T>& x, T azimuth, Closure c, BladePitch<T>& out) noexcept;

// J_R (eq. 3.6). blade_singular if a horn is tangent to its link.
template <class T>
Status<T> rotor_jacobian(const RotorLoops<T>& loops, RotorJacobian<T>& J) noexcept;
template <class T>
Status<T> rotor_jacobian(const Model<T>& m, const PlatePose<T>& x, T azimuth, Closure c, RotorJacobian<T>& J) noexcept;

// Acceleration bias: theta_ddot = J_R (x_ddot, theta_t_ddot) + xi (eq. 3.7),
// for pose rates x_dot and rotor speed theta_t_dot (either sign: a rotor
// turning clockwise seen from above has theta_t_dot < 0). `pitch_rate`
// (optional): J_R (x_dot, theta_t_dot) if already known.
template <class T>
Status<T> rotor_bias(const Model<T>& m, const RotorLoops<T>& loops, const Vec3<T>& x_dot, T azimuth_rate,
                     BladeVector<T>& xi, const BladeVector<T>* pitch_rate = nullptr) noexcept;
template <class T>
Status<T> rotor_bias(const Model<T>& m, const PlatePose<T>& x, T azimuth, Closure c, const Vec3<T>& x_dot,
                     T azimuth_rate, BladeVector<T>& xi) noexcept;

// The ring's orientation in {G}.
template <class T>
Mat3<T> ring_rotation(const RotorLoops<T>& L) noexcept;

// The ring's angular velocity and its velocity-product derivative (omega_dot
// with x_ddot = 0, theta_t_ddot = 0), in {G}.
template <class T>
Vec3<T> ring_omega(const RotorLoops<T>& L, const Vec3<T>& x_dot, T azimuth_rate) noexcept;
template <class T>
Vec3<T> ring_omega_bias(const RotorLoops<T>& L, const Vec3<T>& x_dot, T azimuth_rate) noexcept;

// Velocity-product accelerations of D_k and E_k along the motion, used by
// the bias and by the dynamics of the pitch links.
template <class T>
Vec3<T> ring_ball_bias(const Model<T>& m, const RotorLoops<T>& L, int blade, const Vec3<T>& x_dot,
                       T azimuth_rate) noexcept;
template <class T>
Vec3<T> horn_ball_bias(const BladeLoop<T>& b, T pitch_rate, T azimuth_rate) noexcept;

}  // namespace swashplate
