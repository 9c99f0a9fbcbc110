// NR-SM direct kinematics: servo angles -> plate pose (paper section 2.2.2).
//
// Three entry points:
//  - track_pose: Newton from a seed (the previous sample in a control loop);
//  - direct_kinematics: the working assembly mode, by continuation along the
//    straight path from the reference configuration (phi = 0 <=> x = 0);
//  - assembly_modes: every real assembly mode, by elimination to one
//    trigonometric polynomial in alpha (see docs/direct_kinematics.md).
#pragma once

#include "swashplate/core/model.hpp"
#include "swashplate/core/status.hpp"

namespace swashplate {

// Newton on the three closures |B_i(x) - C_i(phi)|^2 = l_BC^2 with the
// analytic Jacobian (rows e_i . dB_i/dx). At most `max_iterations` steps;
// not_converged (amount: final residual in m) or plate_singular otherwise.
template <class T>
Status<T> track_pose(const Model<T>& m, const ServoAngles<T>& phi, const PlatePose<T>& seed,
                     PlatePose<T>& out, int max_iterations = 20, int* iterations = nullptr) noexcept;

// Tracking from the sines and cosines of the servo angles; `trig` receives
// those of the solved pose (the dynamics' path: no trigonometry repeated).
template <class T>
Status<T> track_pose(const Model<T>& m, const Vec3<T>& cphi, const Vec3<T>& sphi, const PlatePose<T>& seed,
                     PlatePose<T>& out, PoseTrig<T>& trig, int max_iterations = 20) noexcept;

// The working assembly mode (the branch of the reference configuration).
template <class T>
Status<T> direct_kinematics(const Model<T>& m, const ServoAngles<T>& phi, PlatePose<T>& out) noexcept;

// Every real assembly mode, the working one first (when it exists).
template <class T>
struct AssemblyModes {
  static constexpr int capacity = 64;
  int count = 0;
  PlatePose<T> mode[capacity];
  bool working_first = false;  // mode[0] is the working mode
  int polynomial_degree = 0;   // degree of the trigonometric polynomial in alpha (<= 16)
};

template <class T>
Status<T> assembly_modes(const Model<T>& m, const ServoAngles<T>& phi, AssemblyModes<T>& out) noexcept;

// The closure residuals (|B_i - C_i|^2 - l^2) / (2 l) in metres: ~ how far each
// rod is from its length. Zero at an assembled state.
template <class T>
Vec3<T> closure_residual(const Model<T>& m, const PlatePose<T>& x, const ServoAngles<T>& phi) noexcept;

// Samples of the resultant Res(alpha) whose zeros are the alphas of the
// assembly modes (exposed for tests and the documentation).
double assembly_resultant(const Model<double>& m, const ServoAngles<double>& phi, double alpha) noexcept;

}  // namespace swashplate
