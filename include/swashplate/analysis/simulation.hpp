// Running a scenario: at every sample t = t_begin, t_begin + dt, ..., t_end the
// inverse dynamics of the prescribed state, the plate pose tracked from the
// previous sample (the way a controller would run it).
#pragma once

#include "swashplate/core/dynamics.hpp"
#include "swashplate/analysis/scenario.hpp"

namespace swashplate {

template <class T>
struct SampleResult {
  long index = 0;
  double t = 0;
  MechanismState<T> state;
  BladeMoments<T> loads;
  InverseDynamics<T> dynamics;  // complete; .simplified(), .without_loads(), .part()
};

// Calls on_sample(const SampleResult<T>&) for every sample, in order; stops at
// the first failure and returns it (`failed_index`, if given, receives the
// sample index). on_sample may return false to stop early (then ok).
template <class T, class F>
Status<T> run_scenario(const Model<T>& m, const Scenario& sc, Variant v, F&& on_sample,
                       long* failed_index = nullptr) {
  if (sc.check()[0] != '\0') return Status<T>::fail(Error::invalid_argument);
  const long n = sc.samples();
  SampleResult<T> r;
  PlatePose<T> seed{};
  for (long k = 0; k < n; ++k) {
    r.index = k;
    r.t = sc.time(k);
    sample(sc, r.t, r.state, r.loads);
    const Status<T> s = inverse_dynamics(m, r.state, r.loads, v, r.dynamics, seed);
    if (!s) {
      if (failed_index) *failed_index = k;
      return s;
    }
    // Seed the next tracking with the pose extrapolated over one step
    // (x + x_dot dt + x_ddot dt^2 / 2): one Newton iteration fewer.
    const DependentMotion<T>& dm = r.dynamics.motion;
    const T dt = T(sc.dt);
    const Vec3<T> next = dm.pose.vec() + dt * dm.x_dot + (dt * dt / T(2)) * dm.x_ddot;
    seed = next.allFinite() ? PlatePose<T>::from(next) : dm.pose;
    if (!on_sample(static_cast<const SampleResult<T>&>(r))) break;
  }
  return Status<T>::success();
}

}  // namespace swashplate
