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
  std::array<MechanismState<T>, kRing> state;  // consecutive samples of a motion
  std::array<BladeMoments<T>, kRing> loads;
  std::array<TrackingSeed<T>, kRing> seed;    // the previous sample (1 ms earlier)
  LinearMixer<T> linear;                      // baseline (a): the flight stacks' linear law

  // Table 1: the paper's motion. Another mechanism (`params`): the states of
  // the exact mixer along a smooth command history (the paper's servo motion
  // may not fit it), the same commands in both cases.
  explicit Inputs(const Params& params = Params{}, bool table1 = true) {
    const Model<double> md(params);
    model = md.template cast<T>();
    linearize(model, Closure::exact, linear);
    const Scenario sc = Scenario::paper();
    auto command = [](double s) {
      return PitchCommand<double>{0.12 * std::sin(6.283 * s), 0.15 * std::cos(3 * 6.283 * s),
                                  -0.1 * std::sin(5 * 6.283 * s)};
    };
    auto state_at = [&](double t, MechanismState<double>& st, BladeMoments<double>& ld) {
      if (table1) {
        sample(sc, t, md.rotor.blades, st, ld);
        return;
      }
      // phi(t) = mix(command(t / 2)); rates by central differences of the mixer (bench inputs only).
      const double h = 1e-5;
      ServoAngles<double> a, b, c;
      mix(md, command(t / 2), Closure::exact, b);
      mix(md, command((t - h) / 2), Closure::exact, a);
      mix(md, command((t + h) / 2), Closure::exact, c);
      st = MechanismState<double>{};
      st.phi = b.phi;
      st.phi_dot = (c.phi - a.phi) / (2 * h);
      st.phi_ddot = (c.phi - 2 * b.phi + a.phi) / (h * h);
      st.azimuth = sc.rotor_speed * t;
      st.azimuth_rate = sc.rotor_speed;
      ld = BladeMoments<double>{};
      for (int k = 0; k < md.rotor.blades; ++k) ld[k] = 0.3 * std::sin(3 * t + k);
    };
    for (int k = 0; k < kRing; ++k) {
      const double s = double(k) / kRing;
      const PitchCommand<double> c = command(s);
      cmd[k] = {T(c.collective), T(c.az0), T(c.az90)};
      MechanismState<double> st;
      BladeMoments<double> ld;
      state_at(2.0 * k / kRing, st, ld);
      ServoAngles<double> ph;
      ph.phi = st.phi;
      PlatePose<double> x;
      direct_kinematics(md, ph, x);
      pose[k] = {T(x.h), T(x.alpha), T(x.beta)};
      phi[k].phi = ph.phi.cast<T>();
      azimuth[k] = T(st.azimuth);
      state[k].phi = st.phi.cast<T>();
      state[k].phi_dot = st.phi_dot.cast<T>();
      state[k].phi_ddot = st.phi_ddot.cast<T>();
      state[k].azimuth = T(st.azimuth);
      state[k].azimuth_rate = T(st.azimuth_rate);
      state[k].azimuth_accel = T(st.azimuth_accel);
      loads[k].moment = ld.moment.cast<T>();
      // The previous sample one millisecond earlier: what a 1 kHz loop tracks from.
      MechanismState<double> sp;
      state_at(2.0 * k / kRing - 1e-3, sp, ld);
      ServoAngles<double> pp;
      pp.phi = sp.phi;
      PlatePose<double> prev;
      direct_kinematics(md, pp, prev);
      seed[k].pose = {T(prev.h), T(prev.alpha), T(prev.beta)};
      seed[k].phi.phi = pp.phi.cast<T>();
      seed[k].guess = seed[k].pose;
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
  T mix_op(int k, Closure v) const {
    ServoAngles<T> out;
    swashplate::mix(in.model, in.cmd[k], v, out);
    return out.phi[1];
  }
  // The first-harmonic command with the three-point command's content:
  // (theta_0, theta_az0 - theta_0, theta_az90 - theta_0).
  T mix_harmonic_op(int k) const {
    ServoAngles<T> out;
    const PitchCommand<T>& c = in.cmd[k];
    swashplate::mix(in.model, HarmonicCommand<T>{c.collective, c.az0 - c.collective, c.az90 - c.collective},
                    Closure::exact, out);
    return out.phi[1];
  }
  // Baseline (a): collective plus cyclic times per-servo factors,
  // optionally with the per-servo arcsine arm correction (linear_mixer.hpp).
  T linear_mix_op(int k, ArmCorrection arm) const {
    ServoAngles<T> out;
    swashplate::linear_mix(in.linear, in.cmd[k], arm, out);
    return out.phi[1];
  }
  T blade_pitch_op(int k, Closure v) const {
    BladePitch<T> b;
    swashplate::blade_pitch(in.model, in.pose[k], in.azimuth[k], v, b);
    return b[0];
  }
  T track_op(int k) const {
    PlatePose<T> x;
    swashplate::track_pose(in.model, in.phi[k], in.seed[k].pose, x);
    return x.h;
  }
  T assembly_modes_op(int k) const {
    AssemblyModes<T> modes;
    swashplate::assembly_modes(in.model, in.phi[k], modes);
    return T(modes.count);
  }
  T servo_jacobian_op(int k) const {
    ServoJacobian<T> J;
    swashplate::servo_jacobian(in.model, in.pose[k], in.phi[k], J);
    return J(0, 0);
  }
  T servo_bias_op(int k) const {
    ServoVector<T> xi;
    const Vec3<T> xd(T(0.01), T(0.5), T(-0.4));
    swashplate::servo_bias(in.model, in.pose[k], in.phi[k], xd, xi);
    return xi[0];
  }
  T inverse_dynamics_op(int k, Closure v) const {
    InverseDynamics<T> r;
    swashplate::inverse_dynamics(in.model, in.state[k], in.loads[k], v, r, &in.seed[k]);
    return r.total.tau[0];
  }
  // The torques alone (the firmware's inverse dynamics).
  T inverse_torques_op(int k) const {
    Torques<T> r;
    swashplate::inverse_torques(in.model, in.state[k], in.loads[k], Closure::exact, r, &in.seed[k]);
    return r.tau[0];
  }
  // The whole paper example: 2001 samples, tracking + inverse dynamics each.
  T paper_example_op(Closure v) const {
    T acc = T(0);
    run_scenario(in.model, Scenario::paper(), v, [&](const SampleResult<T>& r) {
      acc += r.dynamics.total.tau[0];
      return true;
    });
    return acc;
  }
};

}  // namespace swashplate::bench
