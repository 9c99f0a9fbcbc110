// Inverse dynamics of the whole mechanism by the principle of virtual work
// (paper section 2.3, eq. 54-71; MODEL.md "Inverse dynamics").
//
// Generalized coordinates q = (phi_1, phi_2, phi_3, theta_t). Every body's
// velocity is linear in the rates of y = (phi, x, theta_t, theta_b); its
// applied-plus-inertia wrench (f = m g - m a, n = -I w_dot - w x I w) does
// virtual work Q_y . delta_y, which the kinematic Jacobians map onto q:
//   tau   = -(Q_phi + J_NR^-T (Q_x + J_Rx^T Q_b))
//   tau_t = -(Q_t + J_Rt^T Q_b)
// so each body's share of the torques comes out of the same computation.
// `paper` differs from `exact` only in the rotating closure (theta_b and its
// derivatives); the virtual work is the same exact computation in both.
#pragma once

#include "swashplate/core/model.hpp"
#include "swashplate/core/status.hpp"

namespace swashplate {

// Motion of the generalized coordinates (phi_1..3, theta_t) and their rates.
template <class T>
struct MechanismState {
  Vec4<T> q = Vec4<T>::Zero();
  Vec4<T> qd = Vec4<T>::Zero();
  Vec4<T> qdd = Vec4<T>::Zero();
};

// Blade pitching moments about +u_i (along +theta_b), N m.
template <class T>
struct BladeMoments {
  T b1 = T(0);
  T b2 = T(0);
};

// The bodies of MODEL.md (and the blade loads), in the order of Figure 11.
enum class Part : unsigned char {
  rockers = 0,
  plate,
  ring,
  grips,
  blades,
  lower_rods,
  upper_rods,
  loads,  // the blade moments M_b1, M_b2
  count
};
inline constexpr int kPartCount = static_cast<int>(Part::count);
const char* to_string(Part p) noexcept;

// Torques on the actuators (tau_1..3) and the shaft (tau_t) from one cause.
template <class T>
struct Torques {
  Vec3<T> tau = Vec3<T>::Zero();
  T tau_t = T(0);
  Torques& operator+=(const Torques& o) {
    tau += o.tau;
    tau_t += o.tau_t;
    return *this;
  }
};

// The dependent motion the dynamics solved for (and used).
template <class T>
struct DependentMotion {
  PlatePose<T> pose;
  Vec3<T> x_dot = Vec3<T>::Zero(), x_ddot = Vec3<T>::Zero();
  BladePitch<T> pitch;
  Vec2<T> pitch_dot = Vec2<T>::Zero(), pitch_ddot = Vec2<T>::Zero();
};

template <class T>
struct InverseDynamics {
  // Complete model: every body, gravity and the blade loads.
  Torques<T> total;
  // Split by cause: inertia and gravity of each body (loads: zero there).
  Torques<T> inertia[kPartCount];
  Torques<T> gravity[kPartCount];
  DependentMotion<T> motion;

  // A body's whole share (inertia + gravity; the loads for Part::loads).
  Torques<T> part(Part p) const {
    Torques<T> t = inertia[int(p)];
    t += gravity[int(p)];
    return t;
  }
  // The paper's `simplified` model: blade loads only.
  Torques<T> simplified() const { return part(Part::loads); }
  // Figure 10: inertia and gravity only (the torques with M_b = 0).
  Torques<T> without_loads() const {
    Torques<T> t = total;
    t.tau -= part(Part::loads).tau;
    t.tau_t -= part(Part::loads).tau_t;
    return t;
  }
};

// Inverse dynamics at a state. The plate pose is found by the tracking direct
// kinematics from `seed` (the previous sample; the reference pose x = 0 by
// default). Failures: those of the kinematics (unreachable, singular, not
// converged) and non_finite_input; never NaN.
template <class T>
Status<T> inverse_dynamics(const Model<T>& m, const MechanismState<T>& s, const BladeMoments<T>& loads,
                           Variant v, InverseDynamics<T>& out,
                           const PlatePose<T>& seed = PlatePose<T>{}) noexcept;

// The dependent motion alone (pose, pose rates and accelerations, blade
// pitches, rates, accelerations) at a state.
template <class T>
Status<T> dependent_motion(const Model<T>& m, const MechanismState<T>& s, Variant v,
                           DependentMotion<T>& out, const PlatePose<T>& seed = PlatePose<T>{}) noexcept;

}  // namespace swashplate
