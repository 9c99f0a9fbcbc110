// Worst servo torque over a grid of steady states, over the thread pool
// (servo_sizing.hpp).
#include "swashplate/analysis/servo_sizing.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "swashplate/analysis/command_grid.hpp"
#include "swashplate/analysis/thread_pool.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/plate_kinematics.hpp"

namespace swashplate {

namespace {

struct Command {
  PitchCommand<double> cmd;
  double cyclic, direction;
  ServoAngles<double> phi;
  PlatePose<double> pose;
};

// tau with servo 4 unloaded: J_3^T tau_3 = -Q_x.
Status<double> first_three(const Model<double>& m, const PlatePose<double>& pose, const ServoAngles<double>& phi,
                           const Vec3<double>& Qx, ServoVector<double>& tau) {
  ServoJacobian<double> J;
  const Status<double> st = servo_jacobian(m, pose, phi, J);
  if (!st) return st;
  const Mat3<double> J3 = J.topRows<3>();
  const Vec3<double> t3 = -J3.transpose().fullPivLu().solve(Qx);
  if (!t3.allFinite()) return Status<double>::fail(Error::plate_singular);
  tau.setZero();
  tau.head<3>() = t3;
  return Status<double>::success();
}

Status<double> torques(const Model<double>& m, const PlatePose<double>& pose, const SizingState& s,
                       const SizingGrid& g, ServoVector<double>& tau) {
  MechanismState<double> ms;
  ms.phi = s.phi.phi;
  ms.phi_dot = s.servo_rate;
  ms.phi_ddot = s.servo_accel;
  ms.azimuth = s.azimuth;
  // The rotor turns the file's way (docs/model.md 3.9): theta_t decreases on a cw rotor.
  ms.azimuth_rate = m.rotor.rotation_sign * s.rpm * Constants<double>::two_pi / 60;
  InverseDynamics<double> id;
  TrackingSeed<double> seed{pose, s.phi, pose};
  const Status<double> st = inverse_dynamics(m, ms, s.loads, g.closure, id, &seed);
  if (!st) return st;
  if (m.servo_count == 4 && g.distribution == SizingGrid::Distribution::first_three)
    return first_three(m, id.motion.pose, s.phi, id.total.pose_force, tau);
  tau = id.total.tau;
  return st;
}

struct Partial {
  ServoWorst servo[kMaxServos];
  long index[kMaxServos] = {-1, -1, -1, -1};
  long states = 0, failed = 0;
  Status<double> first_failure;
  long first_failure_index = -1;
};

// The blade-moment patterns of the grid (servo_sizing.hpp).
std::vector<BladeMoments<double>> moment_patterns(const SizingGrid& g, int blades) {
  std::vector<BladeMoments<double>> out;
  const int nm = g.moment_steps;
  const double M = g.blade_moment_max;
  if (blades <= 2) {
    for (int a = 0; a < nm; ++a)
      for (int b = 0; b < (blades == 2 ? nm : 1); ++b) {
        BladeMoments<double> l;
        l[0] = grid_value(-M, M, nm, a);
        if (blades == 2) l[1] = grid_value(-M, M, nm, b);
        out.push_back(l);
      }
    return out;
  }
  for (int a = 0; a < nm; ++a) {
    BladeMoments<double> l;
    for (int k = 0; k < blades; ++k) l[k] = grid_value(-M, M, nm, a);
    out.push_back(l);
  }
  if (M > 0)
    for (int j = 0; j < 8; ++j) {
      BladeMoments<double> l;
      for (int k = 0; k < blades; ++k) l[k] = M * std::cos(grid_direction(blades, k) - grid_direction(8, j));
      out.push_back(l);
    }
  return out;
}

}  // namespace

Status<double> sizing_torques(const Model<double>& m, const SizingState& s, const SizingGrid& g,
                              ServoVector<double>& tau) {
  SizingState t = s;
  PlatePose<double> pose;
  const Status<double> st = mix(m, s.command, g.closure, t.phi, &pose);
  if (!st) return st;
  return torques(m, pose, t, g, tau);
}

namespace {

// The grid's own checks (size_servos' invalid_argument cases).
Status<double> check_sizing(const Model<double>& m, const SizingGrid& g) {
  if (!m.valid) return Status<double>::fail(Error::invalid_model);
  if (!m.has_mass_data) return Status<double>::fail(Error::no_mass_data);
  if (g.collective_steps < 1 || g.cyclic_steps < 1 || g.directions < 1 || g.rpm_steps < 1 || g.azimuths < 1 ||
      g.moment_steps < 1 || g.threads < 1)
    return Status<double>::fail(Error::invalid_argument, 1);
  const double ranges[5] = {g.collective_max, g.cyclic_max, g.blade_moment_max, g.servo_rate_max, g.servo_accel_max};
  for (double r : ranges)
    if (!(std::isfinite(r) && r >= 0)) return Status<double>::fail(Error::invalid_argument, 2);
  if (!(std::isfinite(g.rpm_min) && std::isfinite(g.rpm_max) && g.rpm_max >= g.rpm_min))
    return Status<double>::fail(Error::invalid_argument, 3);
  return Status<double>::success();
}

// The reachable commands of the grid (the cyclic 0 row once, not once per
// direction), counting every command and the unreachable ones into `res`.
std::vector<Command> reachable_commands(const Model<double>& m, const SizingGrid& g, ServoSizing& res) {
  std::vector<Command> cmds;
  for (int i = 0; i < g.collective_steps; ++i)
    for (int j = 0; j < g.cyclic_steps; ++j)
      for (int k = 0; k < (j == 0 ? 1 : g.directions); ++k) {
        Command c;
        c.cyclic = grid_value(0, g.cyclic_max, g.cyclic_steps, j);
        c.direction = grid_direction(g.directions, k);
        c.cmd = cyclic_command(grid_value(-g.collective_max, g.collective_max, g.collective_steps, i), c.cyclic,
                               c.direction);
        ++res.commands;
        if (!command_feasible(m, c.cmd, g.closure, &c.phi) || !mix(m, c.cmd, g.closure, c.phi, &c.pose)) {
          ++res.unreachable_commands;
          continue;
        }
        cmds.push_back(c);
      }
  return cmds;
}

// The states of size_servos, indexed by one flat number: command, rotor
// speed, azimuth, blade-moment pattern and servo-rate pattern.
struct StateSpace {
  std::vector<Command> cmds;
  std::vector<BladeMoments<double>> moments;
  long nmom = 1;
  int nrate = 1;
  bool accel = false;
};

// State `flat` of the space: its torques (and, with accelerations, the worst
// acceleration for each servo), into the worker's partial result.
void size_state(const Model<double>& m, const SizingGrid& g, const StateSpace& sp, std::size_t flat, Partial& p) {
  const int n = m.servo_count;
  const std::vector<Command>& cmds = sp.cmds;
  const std::vector<BladeMoments<double>>& moments = sp.moments;
  const long nmom = sp.nmom;
  const int nrate = sp.nrate;
  const bool accel = sp.accel;
  long r = long(flat);
  const int ir = int(r % nrate);
  r /= nrate;
  const int im = int(r % nmom);
  r /= nmom;
  const int ia = int(r % g.azimuths);
  r /= g.azimuths;
  const int iw = int(r % g.rpm_steps);
  r /= g.rpm_steps;
  const Command& c = cmds[std::size_t(r)];
  SizingState s;
  s.command = c.cmd;
  s.cyclic = c.cyclic;
  s.direction = c.direction;
  s.phi = c.phi;
  s.rpm = grid_value(g.rpm_min, g.rpm_max, g.rpm_steps, iw);
  s.azimuth = grid_direction(g.azimuths, ia);
  s.loads = moments[std::size_t(im)];
  if (nrate > 1)
    for (int j = 0, q = ir; j < n; ++j, q /= 3) s.servo_rate[j] = double(q % 3 - 1) * g.servo_rate_max;
  ++p.states;
  ServoVector<double> tau0;
  Status<double> st = torques(m, c.pose, s, g, tau0);
  Eigen::Matrix<double, 4, 4> M = Eigen::Matrix<double, 4, 4>::Zero();
  for (int j = 0; st && accel && j < n; ++j) {
    SizingState sj = s;
    sj.servo_accel[j] = 1;
    ServoVector<double> tj;
    st = torques(m, c.pose, sj, g, tj);
    M.col(j) = tj - tau0;
  }
  if (!st) {
    ++p.failed;
    if (p.first_failure_index < 0 || long(flat) < p.first_failure_index)
      p.first_failure = st, p.first_failure_index = long(flat);
    return;
  }
  for (int i = 0; i < n; ++i) {
    const double sg = tau0[i] < 0 ? -1.0 : 1.0;
    double mag = std::abs(tau0[i]);
    SizingState si = s;
    if (accel)
      for (int j = 0; j < n; ++j) {
        mag += g.servo_accel_max * std::abs(M(i, j));
        si.servo_accel[j] = g.servo_accel_max * sg * (M(i, j) < 0 ? -1.0 : 1.0);
      }
    ServoWorst& w = p.servo[i];
    if (!w.found || mag > std::abs(w.torque) || (mag == std::abs(w.torque) && long(flat) < p.index[i])) {
      w.found = true;
      w.torque = sg * mag;
      w.torque_kgcm = w.torque / kNewtonMetrePerKgCm;
      w.state = si;
      p.index[i] = long(flat);
    }
  }
}

// The workers' partial results merged: counts, the first failure and each
// servo's worst state (ties to the lowest flat index, as a serial run).
void merge_partials(const std::vector<Partial>& parts, int n, ServoSizing& res) {
  long best_fail = -1;
  long best_index[kMaxServos] = {-1, -1, -1, -1};
  for (const Partial& p : parts) {
    res.states += p.states;
    res.failed += p.failed;
    if (p.first_failure_index >= 0 && (best_fail < 0 || p.first_failure_index < best_fail))
      res.first_failure = p.first_failure, best_fail = p.first_failure_index;
    for (int i = 0; i < n; ++i) {
      if (!p.servo[i].found) continue;
      const double a = std::abs(p.servo[i].torque), b = std::abs(res.servo[i].torque);
      if (!res.servo[i].found || a > b || (a == b && p.index[i] < best_index[i]))
        res.servo[i] = p.servo[i], best_index[i] = p.index[i];
    }
  }
}

}  // namespace

Status<double> size_servos(const Model<double>& m, const SizingGrid& g, ServoSizing& out) {
  if (const Status<double> st = check_sizing(m, g); !st) return st;
  const int n = m.servo_count;
  ServoSizing res;
  res.grid = g;
  res.servo_count = n;
  StateSpace sp;
  sp.cmds = reachable_commands(m, g, res);
  sp.moments = moment_patterns(g, m.rotor.blades);
  sp.nmom = long(sp.moments.size());
  if (g.servo_rate_max > 0)
    for (int i = 0; i < n; ++i) sp.nrate *= 3;
  sp.accel = g.servo_accel_max > 0;
  const long per_cmd = long(g.rpm_steps) * g.azimuths * sp.nmom * sp.nrate;
  const long total = long(sp.cmds.size()) * per_cmd;
  ThreadOptions pool;
  pool.threads = unsigned(g.threads);
  pool.on_progress = g.on_progress;
  std::vector<Partial> parts(pool_threads(pool, std::size_t(total)));
  parallel_for_worker(std::size_t(total), pool,
                      [&](std::size_t flat, unsigned worker) { size_state(m, g, sp, flat, parts[worker]); });
  merge_partials(parts, n, res);
  out = res;
  return Status<double>::success();
}

}  // namespace swashplate
