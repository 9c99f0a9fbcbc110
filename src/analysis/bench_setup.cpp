// Bench setup: neutral angles, rod and link length changes, pulses
// (analysis/bench_setup.hpp states the equations).
#include "swashplate/analysis/bench_setup.hpp"

#include <Eigen/Geometry>

#include <cmath>

#include "swashplate/core/geometry.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate {

namespace {

// The mixer on a command of either form; `three` receives its three-point form.
Status<double> mix_command(const Model<double>& m, const BenchOptions& o, ServoAngles<double>& phi,
                           PitchCommand<double>* three) {
  PlatePose<double> x;
  Status<double> s = o.harmonic ? mix(m, o.harmonic_command, Closure::exact, phi, &x)
                                : mix(m, o.command, Closure::exact, phi, &x);
  if (!s || !three) return s;
  if (!o.harmonic) {
    *three = o.command;
    return s;
  }
  const PoseTrig<double> t = geom::trig(x);
  BladePitch<double> b0, b90;
  double level = 0;
  s = blade_pitch(m, t, 1.0, 0.0, Closure::exact, b0);
  if (s) s = blade_pitch(m, t, 0.0, 1.0, Closure::exact, b90);
  if (s) s = level_pitch(m, x.h, level);
  if (s) *three = {level, b0[0], b90[0]};
  return s;
}

Vec4<double> pulses(const Model<double>& m, const BenchOptions& o, const ServoAngles<double>& phi) {
  Vec4<double> p = Vec4<double>::Zero();
  for (int i = 0; i < m.servo_count; ++i) p[i] = stacks::angle_to_pulse(o.calibration[std::size_t(i)], phi[i]);
  return p;
}

}  // namespace

Params adjusted_params(const Params& p, const BenchSetup& s) {
  Params q = p;
  for (int i = 0; i < p.servo_count; ++i) q.servo[i].rod = s.pushrod[i];
  q.rotor.blade.link = s.link;
  return q;
}

Status<double> bench_setup(const Params& p, const BenchOptions& o, BenchSetup& out) {
  const Model<double> m(p);
  if (!m.valid) return Status<double>::fail(Error::invalid_model);
  const double inputs[] = {o.collective,        o.command.collective,         o.command.az0,
                           o.command.az90,      o.harmonic_command.collective, o.harmonic_command.lateral,
                           o.harmonic_command.longitudinal, o.thread_pitch};
  for (int k = 0; k < 8; ++k)
    if (!std::isfinite(inputs[k])) return Status<double>::fail(Error::non_finite_input, k + 1);
  if (o.thread_pitch < 0) return Status<double>::fail(Error::invalid_argument, 1);
  for (int i = 0; i < p.servo_count; ++i)
    if (!(std::isfinite(o.calibration[std::size_t(i)].us_per_rad) && o.calibration[std::size_t(i)].us_per_rad != 0 &&
          std::isfinite(o.calibration[std::size_t(i)].centre_us)))
      return Status<double>::fail(Error::invalid_argument, 2);

  BenchSetup s;
  s.servo_count = p.servo_count;
  s.phi_ref = m.phi_ref;
  s.phi_ref_pulse = pulses(m, o, m.phi_ref);
  Status<double> st = level_pitch(m, 0.0, s.collective_at_neutral);
  if (!st) return st;

  // Pushrods: a level plate at its design height, arms at phi = 0 ({0}).
  const Vec3<double> centre(0, p.plate.height, 0);
  for (int i = 0; i < p.servo_count; ++i) {
    const ServoDescription<double>& d = p.servo[i];
    s.pushrod[i] = (centre + d.ball - (d.pivot + d.arm)).norm();
    s.pushrod_change[i] = s.pushrod[i] - d.rod;
  }
  // The pitch link of blade 1 at theta_t = 0: ring ball of the level plate,
  // horn ball turned by theta_0 about the feathering axis.
  const BladeDescription<double>& b = p.rotor.blade;
  const Vec3<double> hub(0, p.plate.height + p.rotor.hub_height, 0);
  const Vec3<double> E = hub + Eigen::AngleAxisd(o.collective, b.feathering_axis.normalized()) * b.horn;
  const Vec3<double> D = centre + b.ring_ball;
  s.link = (E - D).norm();
  s.link_change = s.link - b.link;
  if (o.thread_pitch > 0) {
    for (int i = 0; i < p.servo_count; ++i) s.pushrod_turns[i] = s.pushrod_change[i] / o.thread_pitch;
    s.link_turns = s.link_change / o.thread_pitch;
  }

  const Params q = adjusted_params(p, s);
  const Model<double> adjusted(q);
  if (!adjusted.valid) return Status<double>::fail(Error::invalid_model);
  double theta = 0;
  st = level_pitch(adjusted, 0.0, theta);
  if (!st) return st;
  if (!(std::abs(theta - o.collective) <= 1e-9)) return Status<double>::fail(Error::command_off_branch, 1, theta);

  st = mix_command(adjusted, o, s.phi_adjusted, &s.command);
  if (!st) return st;
  s.pulse_adjusted = pulses(adjusted, o, s.phi_adjusted);
  s.described_status = mix_command(m, o, s.phi_described, nullptr);
  s.described_ok = s.described_status.ok();
  if (s.described_ok) s.pulse_described = pulses(m, o, s.phi_described);
  else s.phi_described = ServoAngles<double>{};
  out = s;
  return Status<double>::success();
}

}  // namespace swashplate
