// Running a motion: at every sample the inverse dynamics of the prescribed
// state, the plate pose tracked from the previous sample (the way a
// controller would run it; a jump to another assembly mode is detected and
// recovered, core/direct_kinematics.hpp follow_pose).
#pragma once

#include <vector>

#include "swashplate/analysis/scenario.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/plate_kinematics.hpp"

namespace swashplate {

template <class T>
struct SampleResult {
  long index = 0;
  double t = 0;
  MechanismState<T> state;
  BladeMoments<T> loads;
  InverseDynamics<T> dynamics;  // complete; .simplified(), .without_loads(), .part()
};

// The servos a motion does not drive (a 4-servo plate moved by 3 servo
// trajectories) follow the plate: their angle from the pose the driven ones
// set, their rate and acceleration from J and the bias (no binding).
// `three` is the model of the driven servos alone; `seed` tracks that pose.
template <class T>
Status<T> follow_undriven(const Model<T>& m, const Model<T>& three, int driven, MechanismState<T>& s,
                          const TrackingSeed<T>* seed) noexcept {
  if (driven >= m.servo_count) return Status<T>::success();
  DependentMotion<T> dm;
  MechanismState<T> s3 = s;
  for (int i = driven; i < kMaxServos; ++i) s3.phi[i] = s3.phi_dot[i] = s3.phi_ddot[i] = T(0);
  TrackingSeed<T> seed3;
  if (seed) {
    seed3 = *seed;
    for (int i = driven; i < kMaxServos; ++i) seed3.phi[i] = T(0);
  }
  Status<T> st = dependent_motion(three, s3, Closure::exact, dm, seed ? &seed3 : nullptr);
  if (!st) return st;
  ServoAngles<T> phi;
  st = servo_angles(m, dm.pose, phi);
  if (!st) return st;
  PlateLoops<T> L;
  evaluate_loops(m, geom::trig(dm.pose), phi, L);
  ServoJacobian<T> J;
  st = servo_jacobian(L, m, J);
  if (!st && st.error != Error::plate_singular) return st;
  ServoVector<T> xi;
  st = servo_bias(L, m, dm.x_dot, xi);
  if (!st) return st;
  for (int i = driven; i < m.servo_count; ++i) {
    s.phi[i] = phi[i];
    s.phi_dot[i] = J.row(i).dot(dm.x_dot);
    s.phi_ddot[i] = J.row(i).dot(dm.x_ddot) + xi[i];
  }
  return Status<T>::success();
}

// The motion runner: sample(k, t, state, loads) fills sample k (time t =
// t0 + k dt, or times[k] when `times` is given), its inverse dynamics is
// solved tracking the previous sample, on_sample(const SampleResult<T>&)
// receives it (return false to stop early). Stops at the first failure and
// returns it (`failed_index`, if given, receives k).
template <class T, class S, class F>
Status<T> run_motion(const Model<T>& m, Closure c, long n, double t0, double dt, int driven, S&& sample,
                     F&& on_sample, long* failed_index = nullptr, const std::vector<double>* times = nullptr) {
  SampleResult<T> r;
  TrackingSeed<T> seed;
  bool have_seed = false;
  Model<T> three = m;
  three.servo_count = driven < m.servo_count ? driven : m.servo_count;
  for (long k = 0; k < n; ++k) {
    r.index = k;
    r.t = times ? (*times)[std::size_t(k)] : t0 + double(k) * dt;
    sample(k, r.t, r.state, r.loads);
    Status<T> s = follow_undriven(m, three, driven, r.state, have_seed ? &seed : nullptr);
    if (s) s = inverse_dynamics(m, r.state, r.loads, c, r.dynamics, have_seed ? &seed : nullptr);
    if (!s) {
      if (failed_index) *failed_index = k;
      return s;
    }
    // Seed the next tracking with this sample and its pose extrapolated over
    // one step (x + x_dot dt + x_ddot dt^2 / 2): one Newton iteration fewer.
    const DependentMotion<T>& dm = r.dynamics.motion;
    const T h = T(times ? (k + 1 < n ? (*times)[std::size_t(k + 1)] - r.t : 0.0) : dt);
    const Vec3<T> next = dm.pose.vec() + h * dm.x_dot + (h * h / T(2)) * dm.x_ddot;
    seed.pose = dm.pose;
    seed.phi.phi = r.state.phi;
    seed.guess = next.allFinite() ? PlatePose<T>::from(next) : dm.pose;
    have_seed = true;
    if (!on_sample(static_cast<const SampleResult<T>&>(r))) break;
  }
  return Status<T>::success();
}

// A scenario: every sample t = t_begin, t_begin + dt, ..., t_end.
template <class T, class F>
Status<T> run_scenario(const Model<T>& m, const Scenario& sc, Closure c, F&& on_sample, long* failed_index = nullptr) {
  if (sc.check()[0] != '\0') return Status<T>::fail(Error::invalid_argument);
  const int blades = m.rotor.blades;
  return run_motion<T>(
      m, c, sc.samples(), sc.t_begin, sc.dt, sc.driven,
      [&](long, double t, MechanismState<T>& s, BladeMoments<T>& l) { sample(sc, t, blades, s, l); },
      on_sample, failed_index);
}

}  // namespace swashplate
