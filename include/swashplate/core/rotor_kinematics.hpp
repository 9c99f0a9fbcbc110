// Rotating submodule (R-SM): blade pitches from the plate pose and the rotor
// azimuth, their Jacobian and acceleration bias, in both variants
// (MODEL.md "Rotating submodule"; paper eq. 23-24, 34-35, 41-53).
//
// Both variants solve the same closure |E_i - D_i| = l_ED of blade i at its
// azimuth psi_i = theta_t + (i-1) pi. They differ only in the point D_i:
//   exact: D_i = O' + r_R R_NR e_r(psi_i), the ring's true ball centre;
//   paper: D_i = O' + r_R (cos phi_t e_r + sin phi_t e_y), the planar point of
//          eq. 24, which drops the ball's offset out of the blade plane.
#pragma once

#include "swashplate/core/model.hpp"
#include "swashplate/core/status.hpp"

namespace swashplate {

// One blade's closure evaluated at a pose, azimuth and (solved) pitch.
template <class T>
struct BladeLoop {
  T cpsi, spsi;                 // blade azimuth psi_i
  T cth, sth;                   // pitch theta_bi
  Vec3<T> e_r, e_t;             // e_r(psi), e_y x e_r (d e_r / d psi)
  Vec3<T> m;                    // unit vector from O' to D_i (times r_R)
  Eigen::Matrix<T, 3, 3> dm;    // dm/d(alpha, beta, psi)
  Vec3<T> D, E, e;              // ring ball, horn ball, rod vector E - D
  Eigen::Matrix<T, 3, 4> dD;    // dD/d(h, alpha, beta, theta_t)
  Vec3<T> dE_pitch, dE_psi;     // dE/dtheta_b, dE/dtheta_t
  T delta;                      // e . dE/dtheta_b (the denominator of eq. 44)
  T cphi, sphi;                 // paper variant: slope phi_t(psi_i)
};

template <class T>
struct RotorLoops {
  Variant variant;
  PoseTrig<T> pose;
  Mat3<T> R;
  Vec3<T> n, u_beta;
  BladeLoop<T> blade[2];
};

// R-SM direct kinematics: pose + azimuth -> (theta_b1, theta_b2), closed form.
// Fails with upper_rod_unreachable (which blade, by how much). If `loops` is
// given it receives the evaluated closures for the Jacobian and bias.
template <class T>
Status<T> blade_pitch(const Model<T>& m, const PoseTrig<T>& x, T c_azimuth, T s_azimuth,
                      Variant v, BladePitch<T>& out, RotorLoops<T>* loops = nullptr) noexcept;
template <class T>
Status<T> blade_pitch(const Model<T>& m, const PlatePose<T>& x, T azimuth, Variant v,
                      BladePitch<T>& out) noexcept;

// Rotor Jacobian: (theta_b1_dot, theta_b2_dot) = J_R (h_dot, alpha_dot, beta_dot, theta_t_dot)
// (paper eq. 44-47). blade_singular if a horn is tangent to its rod.
template <class T>
Status<T> rotor_jacobian(const RotorLoops<T>& loops, Mat24<T>& J_pitch_wrt_xt) noexcept;
template <class T>
Status<T> rotor_jacobian(const Model<T>& m, const PlatePose<T>& x, T azimuth, Variant v,
                         Mat24<T>& J_pitch_wrt_xt) noexcept;

// Rotor acceleration bias: theta_b_ddot = J_R (x_ddot, theta_t_ddot) + xi (eq. 51-53),
// for pose rates x_dot and rotor speed theta_t_dot.
// `pitch_rate` (optional): the blade pitch rates J_R (x_dot, theta_t_dot) if
// already known.
template <class T>
Status<T> rotor_bias(const Model<T>& m, const RotorLoops<T>& loops, const Vec3<T>& x_dot,
                     T azimuth_rate, Vec2<T>& xi, const Vec2<T>* pitch_rate = nullptr) noexcept;
template <class T>
Status<T> rotor_bias(const Model<T>& m, const PlatePose<T>& x, T azimuth, Variant v,
                     const Vec3<T>& x_dot, T azimuth_rate, Vec2<T>& xi) noexcept;

// Second-order (velocity-product) accelerations of D_i and E_i along the
// motion, used by the bias and by the dynamics of the upper rods.
template <class T>
Vec3<T> ring_ball_bias(const Model<T>& m, const RotorLoops<T>& L, int blade, const Vec3<T>& x_dot,
                       T azimuth_rate) noexcept;
template <class T>
Vec3<T> horn_ball_bias(const Model<T>& m, const BladeLoop<T>& b, T pitch_rate, T azimuth_rate) noexcept;

}  // namespace swashplate
