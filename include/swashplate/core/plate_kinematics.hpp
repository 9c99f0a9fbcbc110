// Non-rotating submodule (NR-SM): inverse kinematics, the manipulator Jacobian
// and the acceleration bias (paper sections 2.2.1, 2.2.3, 2.2.4; MODEL.md).
#pragma once

#include "swashplate/core/model.hpp"
#include "swashplate/core/status.hpp"

namespace swashplate {

// The three loops A_i C_i B_i O' evaluated at a pose and servo angles: every
// vector the velocity, acceleration and dynamics formulas need, computed once.
template <class T>
struct NrLoops {
  PoseTrig<T> pose;
  Mat3<T> R;            // R_NR
  Vec3<T> n, u_beta;    // plate normal, axis of beta in {0}
  Vec3<T> cphi, sphi;   // cos, sin of the servo angles
  Vec3<T> B[3], C[3];   // lower balls, rocker tips
  Vec3<T> p[3];         // B_i - O'
  Vec3<T> e[3];         // rod vectors B_i - C_i
  Vec3<T> dC[3];        // dC_i/dphi_i
  Vec3<T> d2C[3];       // d2C_i/dphi_i^2
  Mat3<T> dB[3];        // dB_i/dx, columns (h, alpha, beta)
  Mat3<T> M;            // row i: e_i . dB_i/dx (the paper's right-hand matrix, eq. 39)
  Vec3<T> delta;        // e_i . dC_i/dphi_i (the paper's diagonal, eq. 39)
  T r, l, L;            // plate radius, rod length, rocker length (scales of the checks)
};

// Fill NrLoops (no closure check: the caller provides a consistent state).
template <class T>
void evaluate_loops(const Model<T>& m, const PoseTrig<T>& x, const ServoAngles<T>& phi,
                    NrLoops<T>& out) noexcept;
// Same from the sines and cosines of the servo angles.
template <class T>
void evaluate_loops(const Model<T>& m, const PoseTrig<T>& x, const Vec3<T>& cphi, const Vec3<T>& sphi,
                    NrLoops<T>& out) noexcept;

// NR-SM inverse kinematics (paper eq. 7, 12), closed form, reference branch:
// pose -> servo angles. Fails with lower_rod_unreachable (which rod, by how much).
template <class T>
Status<T> servo_angles(const Model<T>& m, const PlatePose<T>& x, ServoAngles<T>& out) noexcept;
// Same from a pose whose sines and cosines are known (the mixer's path).
template <class T>
Status<T> servo_angles(const Model<T>& m, const PoseTrig<T>& x, ServoAngles<T>& out) noexcept;

// The manipulator Jacobian J_NR: phi_dot = J_NR x_dot, x = (h, alpha, beta)
// (paper eq. 40). Returns rocker_singular or plate_singular instead of a
// meaningless matrix; `condition` (if given) receives the scaled condition number.
template <class T>
Status<T> nr_jacobian(const Model<T>& m, const PlatePose<T>& x, const ServoAngles<T>& phi,
                      Mat3<T>& J_phi_wrt_x, T* condition = nullptr) noexcept;

// From loops already evaluated.
template <class T>
Status<T> nr_jacobian(const NrLoops<T>& loops, Mat3<T>& J_phi_wrt_x, T* condition = nullptr) noexcept;

// Acceleration bias: phi_ddot = J_NR x_ddot + xi (paper eq. 49-53), for pose
// rates x_dot (the servo rates follow from J_NR x_dot).
template <class T>
Status<T> nr_bias(const Model<T>& m, const PlatePose<T>& x, const ServoAngles<T>& phi,
                  const Vec3<T>& x_dot, Vec3<T>& xi) noexcept;
template <class T>
Status<T> nr_bias(const NrLoops<T>& loops, const Vec3<T>& x_dot, Vec3<T>& xi) noexcept;

// Inverse velocity and acceleration problems: given servo rates (and
// accelerations), the pose rates (and accelerations).
template <class T>
Status<T> nr_pose_rates(const NrLoops<T>& loops, const Vec3<T>& phi_dot, Vec3<T>& x_dot) noexcept;
// `M_inv` (optional) receives the inverse of the constraint matrix M.
template <class T>
Status<T> nr_pose_accelerations(const NrLoops<T>& loops, const Vec3<T>& phi_dot,
                                const Vec3<T>& phi_ddot, Vec3<T>& x_dot, Vec3<T>& x_ddot,
                                Mat3<T>* M_inv = nullptr) noexcept;

// Acceleration of a point rigidly attached to the plate at offset p from O',
// with x_ddot = 0 (the velocity-product part of B_ddot): used by eq. 48 and 51.
template <class T>
Vec3<T> plate_point_bias(const PoseTrig<T>& x, const Vec3<T>& x_dot, const Vec3<T>& p) noexcept;

// Angular velocity of the plate: omega_NR = alpha_dot e_z + beta_dot Rz(alpha) e_x,
// and its velocity-product derivative (omega_dot with x_ddot = 0).
template <class T>
Vec3<T> plate_omega(const PoseTrig<T>& x, const Vec3<T>& x_dot) noexcept;
template <class T>
Vec3<T> plate_omega_bias(const PoseTrig<T>& x, const Vec3<T>& x_dot) noexcept;

}  // namespace swashplate
