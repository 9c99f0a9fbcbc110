// Direct kinematics of the non-rotating side: servo angles -> plate pose
// (docs/model.md, section 2.4).
//
//  - track_pose: Newton from a seed (the previous sample in a control loop);
//  - follow_pose: the working mode from the previous sample's (phi, x), by
//    continuation in sub-steps, with a check that the tracking did not jump
//    to another assembly mode (the control loop's and the simulation's call);
//  - direct_kinematics: the working assembly mode, by continuation along the
//    straight path from (phi_ref, the design pose);
//  - assembly_modes: every real assembly mode (3 servos), by elimination to
//    one trigonometric polynomial in alpha (docs/direct_kinematics.md).
//
// With 3 servos the three closures |B_i - C_i| = l_i fix the pose. With 4 the
// pose is over-determined: the solvers return the least-squares pose, the one
// minimising sum_i (|B_i - C_i| - l_i)^2, and binding() says how far the
// rods are from closing there.
#pragma once

#include "swashplate/core/model.hpp"

namespace swashplate {

// Newton (3 servos) or Gauss-Newton (4) on the closures, at most
// `max_iterations` steps; not_converged (amount: final residual in m) or
// plate_singular otherwise.
template <class T>
Status<T> track_pose(const Model<T>& m, const ServoAngles<T>& phi, const PlatePose<T>& seed, PlatePose<T>& out,
                     int max_iterations = 20, int* iterations = nullptr) noexcept;

// Tracking from the sines and cosines of the servo angles; `trig` receives
// those of the solved pose (the dynamics' path: no trigonometry repeated).
template <class T>
Status<T> track_pose(const Model<T>& m, const ServoVector<T>& cphi, const ServoVector<T>& sphi,
                     const PlatePose<T>& seed, PlatePose<T>& out, PoseTrig<T>& trig, int max_iterations = 20) noexcept;

// The working mode at `phi` from the previous sample (phi_prev, x_prev),
// which must be on the working mode: continuation in sub-steps of at most
// kContinuationStep per servo, the first from `guess` when one is given
// (e.g. x_prev extrapolated by its rates). A converged pose farther from
// x_prev than continuity allows is a jump to another assembly mode: the
// step is redone from x_prev, then by direct_kinematics; if that fails too,
// mode_lost (amount: the jump) or that failure. Never blames a rod for a jump.
template <class T>
Status<T> follow_pose(const Model<T>& m, const ServoAngles<T>& phi_prev, const PlatePose<T>& x_prev,
                      const ServoAngles<T>& phi, PlatePose<T>& out, const PlatePose<T>* guess = nullptr) noexcept;

// Largest servo change of one continuation step (rad): steps this small keep
// every Newton start inside its basin on every template (tests).
template <class T>
inline constexpr T kContinuationStep = T(0.05);

// The working assembly mode: continuation from (phi_ref, design pose).
template <class T>
Status<T> direct_kinematics(const Model<T>& m, const ServoAngles<T>& phi, PlatePose<T>& out) noexcept;

// Every real assembly mode, the working one first (when it exists). With 4
// servos: the modes of servos 1-3 at which servo 4's rod closes too.
template <class T>
struct AssemblyModes {
  static constexpr int capacity = 64;
  int count = 0;
  PlatePose<T> mode[capacity];
  bool working_first = false;  // mode[0] is the working mode
  int polynomial_degree = 0;   // degree of the trigonometric polynomial in alpha
};

template <class T>
Status<T> assembly_modes(const Model<T>& m, const ServoAngles<T>& phi, AssemblyModes<T>& out) noexcept;

// The closure residuals |B_i - C_i| - l_i (m): how far each rod is from its
// length. Zero at an assembled state; with 4 servos at the least-squares
// pose, the binding.
template <class T>
ServoVector<T> closure_residual(const Model<T>& m, const PlatePose<T>& x, const ServoAngles<T>& phi) noexcept;

// The largest |closure residual| (m): 0 for 3 servos at a solved pose; with
// 4, how much the plate binds at these servo angles.
template <class T>
T binding(const Model<T>& m, const PlatePose<T>& x, const ServoAngles<T>& phi) noexcept;

// Samples of the resultant Res(alpha) whose zeros contain the alphas of the
// assembly modes (exposed for tests and the documentation). 3 servos.
double assembly_resultant(const Model<double>& m, const ServoAngles<double>& phi, double alpha) noexcept;

}  // namespace swashplate
