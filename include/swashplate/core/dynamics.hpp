// Inverse dynamics of the whole mechanism by the principle of virtual work
// (docs/model.md, section 5).
//
// Generalised coordinates q = (phi_1..phi_n, theta_t). Every body's velocity
// is linear in the rates of y = (phi, x, theta_t, theta_1..theta_nb); its
// applied-plus-inertia wrench (f = m g - m a, n = -I w_dot - w x I w) does
// virtual work Q_y . delta_y, which the kinematic Jacobians map onto q:
//   Q_x(total) = J^T Q_phi + Q_x + J_Rx^T Q_b   (the generalised force on the pose)
//   tau        = -J (J^T J)^-1 Q_x(total)       (= -(Q_phi + J^-T (Q_x + J_Rx^T Q_b)) for 3 servos)
//   tau_t      = -(Q_t + J_Rt^T Q_b)
// so each body's share of the torques comes out of the same computation.
// With 4 servos the actuation is redundant: every tau with J^T tau = -Q_x
// balances, and the one reported is the minimum-norm one (least sum tau_i^2);
// Q_x is reported too, so a caller can apply another distribution.
// The paper closure differs only in the rotating closure; the ring body keeps
// the paper's frame and the pitch links run from E_k to the planar D_k.
#pragma once

#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/model.hpp"

namespace swashplate {

// The motion of the generalised coordinates.
template <class T>
struct MechanismState {
  ServoVector<T> phi = ServoVector<T>::Zero();       // servo angles (rad)
  ServoVector<T> phi_dot = ServoVector<T>::Zero();   // rad/s
  ServoVector<T> phi_ddot = ServoVector<T>::Zero();  // rad/s^2
  T azimuth = T(0);        // theta_t (rad)
  T azimuth_rate = T(0);   // theta_t_dot (rad/s; < 0 for a rotor turning clockwise seen from above)
  T azimuth_accel = T(0);  // rad/s^2
};

// Blade pitching moments about +u_k (along +theta_k), N m.
template <class T>
struct BladeMoments {
  BladeVector<T> moment = BladeVector<T>::Zero();
  T& operator[](int k) { return moment[k]; }
  const T& operator[](int k) const { return moment[k]; }
};

// The bodies (and the blade loads), in the order of the paper's Figure 11.
enum class Part : unsigned char {
  arms = 0,    // the servo arms
  plate,
  ring,
  grips,
  blades,
  lower_rods,  // the pushrods B_i C_i
  upper_rods,  // the pitch links D_k E_k
  loads,       // the blade moments M_b1..M_bn_b
  count
};
inline constexpr int kPartCount = static_cast<int>(Part::count);
const char* to_string(Part p) noexcept;

// Torques on the servos (tau_1..n) and the shaft (tau_t) from one cause, and
// that cause's generalised force on the pose Q_x (so J^T tau = -Q_x).
template <class T>
struct Torques {
  ServoVector<T> tau = ServoVector<T>::Zero();
  T tau_t = T(0);
  Vec3<T> pose_force = Vec3<T>::Zero();
  Torques& operator+=(const Torques& o) {
    tau += o.tau;
    tau_t += o.tau_t;
    pose_force += o.pose_force;
    return *this;
  }
  Torques& operator-=(const Torques& o) {
    tau -= o.tau;
    tau_t -= o.tau_t;
    pose_force -= o.pose_force;
    return *this;
  }
};

// The dependent motion the dynamics solved for (and used).
template <class T>
struct DependentMotion {
  PlatePose<T> pose;
  Vec3<T> x_dot = Vec3<T>::Zero(), x_ddot = Vec3<T>::Zero();
  BladePitch<T> pitch;
  BladeVector<T> pitch_dot = BladeVector<T>::Zero(), pitch_ddot = BladeVector<T>::Zero();
  T binding = T(0);  // with 4 servos: the largest rod mismatch at the pose (m)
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
  // The paper's Figure 10: inertia and gravity only (the torques with M_b = 0).
  Torques<T> without_loads() const {
    Torques<T> t = total;
    t -= part(Part::loads);
    return t;
  }
};

// Where the plate's direct kinematics starts: the previous sample of a time
// series (its pose and servo angles, on the working mode) and a first guess
// for Newton (e.g. the pose extrapolated by its rates).
template <class T>
struct TrackingSeed {
  PlatePose<T> pose;
  ServoAngles<T> phi;
  PlatePose<T> guess;
};

// Inverse dynamics at a state. The plate pose: with `seed`, by tracking from
// it (follow_pose: a jump to another assembly mode is detected and
// recovered); without, by continuation from the design pose
// (direct_kinematics). Failures: those of the kinematics (unreachable,
// singular, not converged, mode_lost), non_finite_input, no_mass_data;
// never NaN.
template <class T>
Status<T> inverse_dynamics(const Model<T>& m, const MechanismState<T>& s, const BladeMoments<T>& loads, Closure c,
                           InverseDynamics<T>& out, const TrackingSeed<T>* seed = nullptr) noexcept;

// The total torques alone (the firmware's inverse dynamics): inverse_dynamics's
// `total`, to rounding, without the split by part and cause, the dependent
// motion or (4 servos) the binding; the same statuses. Every part's
// generalised forces are summed per coordinate first and mapped onto the
// actuators once (docs/model.md, section 5).
template <class T>
Status<T> inverse_torques(const Model<T>& m, const MechanismState<T>& s, const BladeMoments<T>& loads, Closure c,
                          Torques<T>& out, const TrackingSeed<T>* seed = nullptr) noexcept;

// The dependent motion alone (pose, pose rates and accelerations, blade
// pitches, rates, accelerations) at a state.
template <class T>
Status<T> dependent_motion(const Model<T>& m, const MechanismState<T>& s, Closure c, DependentMotion<T>& out,
                           const TrackingSeed<T>* seed = nullptr) noexcept;

}  // namespace swashplate
