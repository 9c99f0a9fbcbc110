// The operations we measure, each as one inline call over prepared inputs,
// shared by the Google Benchmark suite (bench_core.cpp) and the instruction
// counter (icount.cpp), so both measure exactly the same work.
#pragma once

#include <array>
#include <cmath>
#include <string_view>
#include <vector>

#include "swashplate/core/dynamics.hpp"
#include "swashplate/analysis/mixer_comparison.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/analysis/scenario.hpp"
#include "swashplate/analysis/simulation.hpp"

namespace swashplate::bench {

// A ring of inputs cycled through, so the branch predictor and the caches
// see realistic variety rather than one repeated value.
constexpr int kRing = 256;

template <class T>
struct Inputs {
  Model<T> model;
  std::array<PitchCommand<T>, kRing> cmd;
  std::array<PlatePose<T>, kRing> pose;
  std::array<ServoAngles<T>, kRing> phi;  // servo angles of `pose`
  std::array<T, kRing> azimuth;
  std::array<MechanismState<T>, kRing> state;  // consecutive samples of the paper motion
  std::array<BladeMoments<T>, kRing> loads;
  std::array<PlatePose<T>, kRing> prev_pose;  // pose of the previous sample (tracking seed)
  LinearMixer<T> linear;                      // baseline (a): the flight stacks' linear law

  Inputs() {
    linearize(model, Variant::exact, linear);
    const Scenario sc = Scenario::paper();
    PlatePose<double> prev{};
    const Model<double> md;
    for (int k = 0; k < kRing; ++k) {
      const double s = double(k) / kRing;
      cmd[k] = {T(0.12 * std::sin(6.283 * s)), T(0.15 * std::cos(3 * 6.283 * s)), T(-0.1 * std::sin(5 * 6.283 * s))};
      MechanismState<double> st;
      BladeMoments<double> ld;
      sample(sc, 2.0 * k / kRing, st, ld);
      ServoAngles<double> ph;
      ph.phi = st.q.head<3>();
      PlatePose<double> x;
      direct_kinematics(md, ph, x);
      pose[k] = {T(x.h), T(x.alpha), T(x.beta)};
      phi[k].phi = ph.phi.cast<T>();
      azimuth[k] = T(st.q[3]);
      state[k].q = st.q.cast<T>();
      state[k].qd = st.qd.cast<T>();
      state[k].qdd = st.qdd.cast<T>();
      loads[k] = {T(ld.b1), T(ld.b2)};
      // the pose one millisecond earlier: what a 1 kHz loop tracks from
      MechanismState<double> sp;
      sample(sc, 2.0 * k / kRing - 1e-3, sp, ld);
      ServoAngles<double> pp;
      pp.phi = sp.q.head<3>();
      direct_kinematics(md, pp, prev);
      prev_pose[k] = {T(prev.h), T(prev.alpha), T(prev.beta)};
    }
  }
};

// Each op returns a value that depends on the result, so nothing is optimised away.
template <class T>
struct Ops {
  const Inputs<T>& in;

  T servo_angles_op(int k) const {
    ServoAngles<T> out;
    swashplate::servo_angles(in.model, in.pose[k], out);
    return out.phi[0];
  }
  T mix_op(int k, Variant v) const {
    ServoAngles<T> out;
    swashplate::mix(in.model, in.cmd[k], v, out);
    return out.phi[1];
  }
  // Baseline (a) of issue 6: collective plus cyclic times per-servo factors,
  // optionally with the per-servo arcsine arm correction (linear_mixer.hpp).
  T linear_mix_op(int k, ArmCorrection arm) const {
    ServoAngles<T> out;
    swashplate::linear_mix(in.linear, in.cmd[k], arm, out);
    return out.phi[1];
  }
  T blade_pitch_op(int k, Variant v) const {
    BladePitch<T> b;
    swashplate::blade_pitch(in.model, in.pose[k], in.azimuth[k], v, b);
    return b.b1;
  }
  T track_op(int k) const {
    PlatePose<T> x;
    swashplate::track_pose(in.model, in.phi[k], in.prev_pose[k], x);
    return x.h;
  }
  T assembly_modes_op(int k) const {
    AssemblyModes<T> modes;
    swashplate::assembly_modes(in.model, in.phi[k], modes);
    return T(modes.count);
  }
  T nr_jacobian_op(int k) const {
    Mat3<T> J;
    swashplate::nr_jacobian(in.model, in.pose[k], in.phi[k], J);
    return J(0, 0);
  }
  T nr_bias_op(int k) const {
    Vec3<T> xi;
    const Vec3<T> xd(T(0.01), T(0.5), T(-0.4));
    swashplate::nr_bias(in.model, in.pose[k], in.phi[k], xd, xi);
    return xi[0];
  }
  T inverse_dynamics_op(int k, Variant v) const {
    InverseDynamics<T> r;
    swashplate::inverse_dynamics(in.model, in.state[k], in.loads[k], v, r, in.prev_pose[k]);
    return r.total.tau[0];
  }
  // The whole paper example: 2001 samples, tracking + inverse dynamics each.
  T paper_example_op(Variant v) const {
    T acc = T(0);
    run_scenario(in.model, Scenario::paper(), v, [&](const SampleResult<T>& r) {
      acc += r.dynamics.total.tau[0];
      return true;
    });
    return acc;
  }
};

}  // namespace swashplate::bench
