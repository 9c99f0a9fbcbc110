// The non-rotating side: servo angles from a plate pose (inverse kinematics,
// closed form), the servo Jacobian J = d phi / d x and its acceleration bias,
// and the pose rates from servo rates (docs/model.md, section 2).
//
// For servo i the closure |B_i(x) - C_i(phi_i)| = l_i reads, with
// d = B_i - K_i (K_i: the centre of the arm ball's circle),
//   (d . u_i) cos(phi_i) + (d . w_i) sin(phi_i) = (|d|^2 + |u_i|^2 - l_i^2) / 2     (eq. 2.5)
// and its working solution has the sign fixed at the design pose.
#pragma once

#include "swashplate/core/model.hpp"

namespace swashplate {

// The servo loops evaluated at a pose and servo angles: every vector the
// velocity, acceleration and dynamics formulas need, computed once.
template <class T>
struct PlateLoops {
  int count = 3;          // n servos
  PoseTrig<T> pose;
  Mat3<T> R;              // the plate's orientation in {G}, Rz(alpha) Rx(beta)
  Vec3<T> normal, beta_axis;  // plate normal; the beta rotation's axis (the alpha axis is e_z)
  ServoVector<T> cphi, sphi;  // cos, sin of the servo angles
  Vec3<T> B[kMaxServos], C[kMaxServos];  // plate balls, arm balls
  Vec3<T> p[kMaxServos];                 // B_i - O'
  Vec3<T> e[kMaxServos];                 // pushrod vectors B_i - C_i
  Vec3<T> dC[kMaxServos], d2C[kMaxServos];  // dC_i/dphi_i, d2C_i/dphi_i^2
  Mat3<T> dB[kMaxServos];                // dB_i/dx, columns (h, alpha, beta)
  Eigen::Matrix<T, 4, 3> M = Eigen::Matrix<T, 4, 3>::Zero();  // row i: e_i . dB_i/dx (eq. 2.12)
  ServoVector<T> delta = ServoVector<T>::Zero();             // e_i . dC_i/dphi_i
};

// The servo Jacobian J (rows i < n used): phi_dot = J x_dot.
template <class T>
using ServoJacobian = Eigen::Matrix<T, 4, 3>;

// Fill PlateLoops (no closure check: the caller provides a consistent state).
template <class T>
void evaluate_loops(const Model<T>& m, const PoseTrig<T>& x, const ServoAngles<T>& phi, PlateLoops<T>& out) noexcept;
// Same from the sines and cosines of the servo angles.
template <class T>
void evaluate_loops(const Model<T>& m, const PoseTrig<T>& x, const ServoVector<T>& cphi, const ServoVector<T>& sphi,
                    PlateLoops<T>& out) noexcept;

// Inverse kinematics, closed form, working branch: pose -> servo angles.
// Fails with lower_rod_unreachable (which servo, by how much). Does not
// check the servos' travel (the mixer does).
template <class T>
Status<T> servo_angles(const Model<T>& m, const PlatePose<T>& x, ServoAngles<T>& out) noexcept;
// Same from a pose whose sines and cosines are known (the mixer's path).
template <class T>
Status<T> servo_angles(const Model<T>& m, const PoseTrig<T>& x, ServoAngles<T>& out) noexcept;

// J = d phi / d x, x = (h, alpha, beta): row i = (e_i . dB_i/dx) / delta_i
// (eq. 2.12). Returns rocker_singular (an arm tangent to its rod) or
// plate_singular (the constraint matrix cannot be inverted; J is still
// written); `condition` (if given) receives the scaled condition number.
template <class T>
Status<T> servo_jacobian(const Model<T>& m, const PlatePose<T>& x, const ServoAngles<T>& phi, ServoJacobian<T>& J,
                         T* condition = nullptr) noexcept;
template <class T>
Status<T> servo_jacobian(const PlateLoops<T>& loops, const Model<T>& m, ServoJacobian<T>& J,
                         T* condition = nullptr) noexcept;

// Acceleration bias: phi_ddot = J x_ddot + xi for pose rates x_dot (eq. 2.13).
template <class T>
Status<T> servo_bias(const Model<T>& m, const PlatePose<T>& x, const ServoAngles<T>& phi, const Vec3<T>& x_dot,
                     ServoVector<T>& xi) noexcept;
template <class T>
Status<T> servo_bias(const PlateLoops<T>& loops, const Model<T>& m, const Vec3<T>& x_dot, ServoVector<T>& xi) noexcept;

// The inverse velocity and acceleration problems: pose rates (and
// accelerations) from servo rates (and accelerations). With 4 servos, the
// least-squares solution (exact for consistent rates). `M_inv` (optional)
// receives the 3 x n map x_dot = M_inv diag(delta) phi_dot.
template <class T>
Status<T> pose_rates(const PlateLoops<T>& loops, const Model<T>& m, const ServoVector<T>& phi_dot,
                     Vec3<T>& x_dot) noexcept;
template <class T>
Status<T> pose_accelerations(const PlateLoops<T>& loops, const Model<T>& m, const ServoVector<T>& phi_dot,
                             const ServoVector<T>& phi_ddot, Vec3<T>& x_dot, Vec3<T>& x_ddot,
                             Eigen::Matrix<T, 3, 4>* M_inv = nullptr) noexcept;

// Acceleration of a point rigidly attached to the plate at offset p from O',
// with x_ddot = 0 (the velocity-product part).
template <class T>
Vec3<T> plate_point_bias(const PoseTrig<T>& x, const Vec3<T>& x_dot, const Vec3<T>& p) noexcept;

// Angular velocity of the plate in {G}: omega = alpha_dot e_z + beta_dot Rz(alpha) e_x,
// and its velocity-product derivative (omega_dot with x_ddot = 0).
template <class T>
Vec3<T> plate_omega(const PoseTrig<T>& x, const Vec3<T>& x_dot) noexcept;
template <class T>
Vec3<T> plate_omega_bias(const PoseTrig<T>& x, const Vec3<T>& x_dot) noexcept;

}  // namespace swashplate
