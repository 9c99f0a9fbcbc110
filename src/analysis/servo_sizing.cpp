// Worst servo torque over a grid of steady states, split over std::threads
// (servo_sizing.hpp).
#include "swashplate/core/constants.hpp"
#include "swashplate/analysis/servo_sizing.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <thread>
#include <vector>

#include "swashplate/core/mixer.hpp"

namespace swashplate {

namespace {


double grid(double lo, double hi, int n, int i) { return n == 1 ? lo : lo + (hi - lo) * double(i) / double(n - 1); }

struct Command {
  PitchCommand<double> cmd;
  double cyclic, direction;
  ServoAngles<double> phi;
  PlatePose<double> pose;
};

Status<double> torques(const Model<double>& m, const PlatePose<double>& pose, const SizingState& s, Variant v,
                       Vec3<double>& tau) {
  MechanismState<double> ms;
  ms.q << s.phi.phi, s.azimuth;
  ms.qd << s.servo_rate, s.rpm * 2 * kPi / 60;
  ms.qdd << s.servo_accel, 0;
  InverseDynamics<double> id;
  const Status<double> st = inverse_dynamics(m, ms, s.loads, v, id, pose);
  if (st) tau = id.total.tau;
  return st;
}

struct Partial {
  ServoWorst servo[3];
  long states = 0, failed = 0;
  Status<double> first_failure;
  long first_failure_index = -1;
};

}  // namespace

Status<double> sizing_torques(const Model<double>& m, const SizingState& s, Variant v, Vec3<double>& tau) {
  SizingState t = s;
  PlatePose<double> pose;
  const Status<double> st = mix(m, s.command, v, t.phi, &pose);
  if (!st) return st;
  return torques(m, pose, t, v, tau);
}

Status<double> size_servos(const Model<double>& m, const SizingGrid& g, ServoSizing& out) {
  if (!m.valid) return Status<double>::fail(Error::invalid_model);
  if (g.collective_steps < 1 || g.cyclic_steps < 1 || g.directions < 1 || g.rpm_steps < 1 || g.azimuths < 1 ||
      g.moment_steps < 1 || g.threads < 1)
    return Status<double>::fail(Error::invalid_argument, 1);
  const double ranges[6] = {g.collective_max, g.cyclic_max, g.rpm_min, g.blade_moment_max, g.servo_rate_max,
                            g.servo_accel_max};
  for (double r : ranges)
    if (!(std::isfinite(r) && r >= 0)) return Status<double>::fail(Error::invalid_argument, 2);
  if (!(std::isfinite(g.rpm_max) && g.rpm_max >= g.rpm_min)) return Status<double>::fail(Error::invalid_argument, 3);

  ServoSizing res;
  res.grid = g;
  // The reachable commands (the cyclic 0 row once, not once per direction).
  std::vector<Command> cmds;
  for (int i = 0; i < g.collective_steps; ++i)
    for (int j = 0; j < g.cyclic_steps; ++j)
      for (int k = 0; k < (j == 0 ? 1 : g.directions); ++k) {
        Command c;
        const double t0 = grid(-g.collective_max, g.collective_max, g.collective_steps, i);
        c.cyclic = grid(0, g.cyclic_max, g.cyclic_steps, j);
        c.direction = 2 * kPi * double(k) / double(g.directions);
        c.cmd = {t0, t0 + c.cyclic * std::cos(c.direction), t0 + c.cyclic * std::sin(c.direction)};
        ++res.commands;
        if (!command_feasible(m, c.cmd, g.variant, &c.phi) || !mix(m, c.cmd, g.variant, c.phi, &c.pose)) {
          ++res.unreachable_commands;
          continue;
        }
        cmds.push_back(c);
      }

  const int nm = g.moment_steps, nrate = g.servo_rate_max > 0 ? 27 : 1;
  const long per_cmd = long(g.rpm_steps) * g.azimuths * nm * nm * nrate;
  const long total = long(cmds.size()) * per_cmd;
  const bool accel = g.servo_accel_max > 0;

  auto work = [&](long begin, long end, Partial& p) {
    for (long f = begin; f < end; ++f) {
      long r = f;
      const int ir = int(r % nrate); r /= nrate;
      const int m2 = int(r % nm); r /= nm;
      const int m1 = int(r % nm); r /= nm;
      const int ia = int(r % g.azimuths); r /= g.azimuths;
      const int iw = int(r % g.rpm_steps); r /= g.rpm_steps;
      const Command& c = cmds[std::size_t(r)];
      SizingState s;
      s.command = c.cmd;
      s.cyclic = c.cyclic;
      s.direction = c.direction;
      s.phi = c.phi;
      s.rpm = grid(g.rpm_min, g.rpm_max, g.rpm_steps, iw);
      s.azimuth = 2 * kPi * double(ia) / double(g.azimuths);
      s.loads = {grid(-g.blade_moment_max, g.blade_moment_max, nm, m1),
                 grid(-g.blade_moment_max, g.blade_moment_max, nm, m2)};
      if (nrate > 1)
        for (int j = 0, q = ir; j < 3; ++j, q /= 3) s.servo_rate[j] = double(q % 3 - 1) * g.servo_rate_max;
      ++p.states;
      Vec3<double> tau0;
      Status<double> st = torques(m, c.pose, s, g.variant, tau0);
      Mat3<double> M = Mat3<double>::Zero();
      for (int j = 0; st && accel && j < 3; ++j) {
        SizingState sj = s;
        sj.servo_accel[j] = 1;
        Vec3<double> tj;
        st = torques(m, c.pose, sj, g.variant, tj);
        M.col(j) = tj - tau0;
      }
      if (!st) {
        ++p.failed;
        if (p.first_failure_index < 0) p.first_failure = st, p.first_failure_index = f;
        continue;
      }
      for (int i = 0; i < 3; ++i) {
        const double sg = tau0[i] < 0 ? -1.0 : 1.0;
        double mag = std::abs(tau0[i]);
        SizingState si = s;
        if (accel)
          for (int j = 0; j < 3; ++j) {
            mag += g.servo_accel_max * std::abs(M(i, j));
            si.servo_accel[j] = g.servo_accel_max * sg * (M(i, j) < 0 ? -1.0 : 1.0);
          }
        ServoWorst& w = p.servo[i];
        if (!w.found || mag > std::abs(w.torque)) {
          w.found = true;
          w.torque = sg * mag;
          w.torque_kgcm = w.torque / kNewtonMetrePerKgCm;
          w.state = si;
        }
      }
    }
  };

  const int nt = int(std::min<long>(g.threads, std::max<long>(1, total)));
  std::vector<Partial> parts(static_cast<std::size_t>(nt));
  std::vector<std::thread> pool;
  for (int t = 1; t < nt; ++t)
    pool.emplace_back(work, total * t / nt, total * (t + 1) / nt, std::ref(parts[std::size_t(t)]));
  work(0, total / nt, parts[0]);
  for (std::thread& th : pool) th.join();

  for (const Partial& p : parts) {
    res.states += p.states;
    res.failed += p.failed;
    if (res.first_failure.ok() && !p.first_failure.ok()) res.first_failure = p.first_failure;
    for (int i = 0; i < 3; ++i)
      if (p.servo[i].found && (!res.servo[i].found || std::abs(p.servo[i].torque) > std::abs(res.servo[i].torque)))
        res.servo[i] = p.servo[i];
  }
  out = res;
  return Status<double>::success();
}

}  // namespace swashplate
