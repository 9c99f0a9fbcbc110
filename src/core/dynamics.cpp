// Inverse dynamics by virtual work (docs/model.md, section 5).
//
// Intermediate coordinates y = (phi_1..4, h, alpha, beta, theta_t, theta_1..8)
// (the model's n servos and n_b blades used). Every body's CoM velocity and
// angular velocity are linear in y_dot with simple partial velocities
// (cross products below), so its wrench
//   f = m g - m a_cm,   n = -I w_dot - w x (I w)                      (eq. 5.1)
// contributes the generalised force Q_y = (dv/dy_dot)^T f + (dw/dy_dot)^T n.
// The constraints are eliminated with the kinematic Jacobians (eq. 5.2):
// phi_dot = J x_dot, theta_dot = J_Rx x_dot + J_Rt theta_t_dot.
#include "swashplate/core/dynamics.hpp"

#include <cmath>

#include "fast_math.hpp"

#include "linalg.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate {

const char* to_string(Part p) noexcept {
  switch (p) {
    case Part::arms: return "arms";
    case Part::plate: return "plate";
    case Part::ring: return "ring";
    case Part::grips: return "grips";
    case Part::blades: return "blades";
    case Part::lower_rods: return "lower_rods";
    case Part::upper_rods: return "upper_rods";
    case Part::loads: return "loads";
    case Part::count: break;
  }
  return "unknown";
}

namespace {

using Index = int;
// Positions of the coordinates in y.
constexpr Index kPhi = 0, kX = 4, kT = 7, kB = 8, kY = 16;

template <class T>
using VecY = Eigen::Matrix<T, kY, 1>;

// Everything the dynamics needs at one state, evaluated once.
template <class T>
struct StateEvaluation {
  PlateLoops<T> plate;
  RotorLoops<T> rotor;
  RotorJacobian<T> JR;
  Eigen::Matrix<T, 3, 4> Minv;  // x_dot = Minv diag(delta) phi_dot
  ServoVector<T> phid, phidd;
  T td, tdd;  // theta_t rates
};

// The linear maps from generalised forces on y to the actuators, the shaft
// and the pose (eq. 5.2-5.4), one column per coordinate of y: rows 0-3 tau
// (tau = -A Q_x(total), A = J (J^T J)^-1: the least-norm torques with
// J^T tau = -Q_x; for 3 servos A = J^-T = diag(delta) Minv^T and A J^T = I,
// so the phi columns are exactly -I), row 4 tau_t
// (-(Q_t + J_Rt^T Q_b)), rows 5-7 Q_x(total) = J^T Q_phi + Q_x + J_Rx^T Q_b.
// Built once per state; every body's generalised force on one coordinate is
// one column times a scalar, so the split by body and cause costs a few
// multiplications per coordinate a body moves, and nothing is zeroed but the
// output.
template <class T>
using ActuatorMap = Eigen::Matrix<T, 8, kY>;

// Adds the generalised forces of one cause of one body to its torques.
template <class T>
struct Sink {
  const ActuatorMap<T>& G;
  Torques<T>& out;
  void add(Index k, T q) const {
    if (q == T(0)) return;
    out.tau += G.col(k).template head<4>() * q;
    out.tau_t += G(4, k) * q;
    out.pose_force += G.col(k).template tail<3>() * q;
  }
};

// The inertia and gravity sinks of one part.
template <class T>
struct PartSinks {
  Sink<T> inertia, gravity;
};

// The torques alone: every body's generalised force on coordinate k is
// summed into Q_y[k], and Q_y is mapped once (torques_of).
template <class T>
struct TotalSink {
  VecY<T>& Q;
  void add(Index k, T q) const { Q[k] += q; }
};
template <class T>
struct TotalSinks {
  TotalSink<T> inertia, gravity;
};

// Adds the virtual work of a rigid body whose CoM velocity is sum_k Jv_k y_dot_k
// and angular velocity sum_k Jw_k y_dot_k over the listed coordinates k.
template <class T, class P, int N>
void add_rigid(P out, const Index (&k)[N], const Vec3<T> (&Jv)[N], const Vec3<T> (&Jw)[N], T mass,
               const Vec3<T>& g, const Vec3<T>& a, const Vec3<T>& n) {
  const Vec3<T> fi = -mass * a, fg = mass * g;
  for (int j = 0; j < N; ++j) {
    out.inertia.add(k[j], Jv[j].dot(fi) + Jw[j].dot(n));
    out.gravity.add(k[j], Jv[j].dot(fg));
  }
}

// Inertia torque -I w_dot - w x (I w) of a body whose tensor `Ib` (about its
// CoM, body frame) is turned into {G} by R.
template <class T>
Vec3<T> inertia_torque(const Mat3<T>& R, const BodyInertia<T>& body, const Vec3<T>& w, const Vec3<T>& wd) {
  const Vec3<T> wb = R.transpose() * w, wdb = R.transpose() * wd;
  if (body.diagonal()) {
    const Vec3<T> I = body.tensor.diagonal();
    return R * (-I.cwiseProduct(wdb) - wb.cross(I.cwiseProduct(wb)));
  }
  const Mat3<T>& Ib = body.tensor;
  return R * (-(Ib * wdb) - wb.cross(Ib * wb));
}

// Motion of the grip frame R_bk = Ry(psi_k) Rot(u, theta_k) about the hub
// centre Q: w = theta_t_dot e_y + theta_dot u_k. Shared by grip and blade.
template <class T>
struct GripFrame {
  Mat3<T> R;
  Vec3<T> u, w, wd;
  int k;
};

template <class T>
GripFrame<T> grip_frame(const RotorModel<T>& r, const BladeLoop<T>& b, int k, T td, T tdd, T thd, T thdd) {
  GripFrame<T> f;
  f.k = k;
  f.R = geom::grip_rotation(r, b.cpsi, b.spsi, b.cth, b.sth);
  f.u = b.axis;
  const Vec3<T> ey = geom::ey<T>();
  f.w = td * ey + thd * f.u;
  f.wd = tdd * ey + thdd * f.u + thd * td * ey.cross(f.u);
  return f;
}

// Grip or blade: CoM at Q + R_bk com, turning with the grip frame.
template <class T, class P>
void add_blade_body(P out, const BodyInertia<T>& body, const GripFrame<T>& f, const Vec3<T>& g) {
  if (body.empty()) return;
  const Vec3<T> rho = f.R * body.com;
  const Vec3<T> ey = geom::ey<T>();
  const Vec3<T> a = f.wd.cross(rho) + f.w.cross(f.w.cross(rho));
  const Vec3<T> n = inertia_torque(f.R, body, f.w, f.wd);
  const Index k[2] = {kT, Index(kB + f.k)};
  const Vec3<T> Jv[2] = {ey.cross(rho), f.u.cross(rho)};
  const Vec3<T> Jw[2] = {ey, f.u};
  add_rigid(out, k, Jv, Jw, body.mass, g, a, n);
}

// A uniform slender rod between points P and S: its kinetic energy is
// m/6 (|v_P|^2 + v_P.v_S + |v_S|^2), so the inertia force on delta P is
// -m/3 a_P - m/6 a_S (and symmetrically), gravity m g / 2 at each end.
template <class T>
void rod_end_forces(T mass, const Vec3<T>& g, const Vec3<T>& aP, const Vec3<T>& aS, Vec3<T>& fiP, Vec3<T>& fiS,
                    Vec3<T>& fg) {
  fiP = -mass * (aP / T(3) + aS / T(6));
  fiS = -mass * (aP / T(6) + aS / T(3));
  fg = mass * g / T(2);
}

// Every body's and the loads' generalised forces, into the sinks part(p)
// gives for each part p (PartSinks: split by part and cause; TotalSinks: summed).
template <class T, class Parts>
void accumulate(const Model<T>& m, const StateEvaluation<T>& w, const DependentMotion<T>& dm,
                const BladeMoments<T>& loads, Parts part, const BodyInertia<T>* grip_and_blade = nullptr) {
  const PlateLoops<T>& pl = w.plate;
  const RotorLoops<T>& rl = w.rotor;
  const Vec3<T> g(T(0), -m.gravity, T(0));
  const Vec3<T> ez = geom::ez<T>(), ey = geom::ey<T>();
  const Vec3<T>& xd = dm.x_dot;
  const Vec3<T>& xdd = dm.x_ddot;
  const int n = m.servo_count, nb = m.rotor.blades;

  // Servo arms: w = phi_dot a_i, CoM at K_m + cos(phi) u_m + sin(phi) w_m.
  for (int i = 0; i < n; ++i) {
    const ServoModel<T>& s = m.servo[i];
    if (s.mass == T(0) && s.inertia == T(0)) continue;
    const Vec3<T> rho = pl.cphi[i] * s.u_m + pl.sphi[i] * s.w_m;
    const Vec3<T> t = s.axis.cross(rho);
    const Vec3<T> a = w.phidd[i] * t - w.phid[i] * w.phid[i] * rho;
    const Vec3<T> nt = -s.inertia * w.phidd[i] * s.axis;  // -I w_dot, w_dot = phi_ddot a
    const Index k[1] = {Index(kPhi + i)};
    const Vec3<T> Jv[1] = {t};
    const Vec3<T> Jw[1] = {s.axis};
    add_rigid(part(Part::arms), k, Jv, Jw, s.mass, g, a, nt);
  }

  // Plate: CoM O' (velocity h_dot e_y), w_NR = alpha_dot e_z + beta_dot u_beta.
  const Vec3<T> wn = plate_omega(pl.pose, xd);
  const Vec3<T> wnd = plate_omega(pl.pose, xdd) + plate_omega_bias(pl.pose, xd);
  if (!m.plate.empty()) {
    const Vec3<T> a = xdd[0] * ey;
    const Vec3<T> nt = inertia_torque(pl.R, m.plate, wn, wnd);
    const Index k[3] = {kX, kX + 1, kX + 2};
    const Vec3<T> Jv[3] = {ey, Vec3<T>::Zero(), Vec3<T>::Zero()};
    const Vec3<T> Jw[3] = {Vec3<T>::Zero(), ez, pl.beta_axis};
    add_rigid(part(Part::plate), k, Jv, Jw, m.plate.mass, g, a, nt);
  }

  // Ring: same centre, its own spin (eq. 3.3).
  if (!m.rotor.ring.empty()) {
    const Vec3<T> wr = ring_omega(rl, xd, w.td);
    const Vec3<T> wrd = ring_omega(rl, xdd, w.tdd) + ring_omega_bias(rl, xd, w.td);
    const Vec3<T> a = xdd[0] * ey;
    const Vec3<T> nt = inertia_torque(ring_rotation(rl), m.rotor.ring, wr, wrd);
    const Index k[4] = {kX, kX + 1, kX + 2, kT};
    const Vec3<T> Jv[4] = {ey, Vec3<T>::Zero(), Vec3<T>::Zero(), Vec3<T>::Zero()};
    const Vec3<T> Jw[4] = {Vec3<T>::Zero(), rl.ring_W.col(1), rl.ring_W.col(2), rl.ring_W.col(3)};
    add_rigid(part(Part::ring), k, Jv, Jw, m.rotor.ring.mass, g, a, nt);
  }

  // Blade grips and blades (or both as one body, grip_and_blade).
  if (!m.rotor.grip.empty() || !m.rotor.blade.empty()) {
    for (int k = 0; k < nb; ++k) {
      const GripFrame<T> f = grip_frame(m.rotor, rl.blade[k], k, w.td, w.tdd, dm.pitch_dot[k], dm.pitch_ddot[k]);
      if (grip_and_blade) {
        add_blade_body(part(Part::grips), *grip_and_blade, f, g);
        continue;
      }
      add_blade_body(part(Part::grips), m.rotor.grip, f, g);
      add_blade_body(part(Part::blades), m.rotor.blade, f, g);
    }
  }

  // Pushrods B_i C_i: ends on the plate and the arm ball.
  for (int i = 0; i < n; ++i) {
    const T mass = m.servo[i].rod_mass;
    if (!(mass > T(0))) continue;
    const auto P = part(Part::lower_rods);
    const Vec3<T> aB = pl.dB[i] * xdd + plate_point_bias(pl.pose, xd, pl.p[i]);
    const Vec3<T> aC = pl.dC[i] * w.phidd[i] + pl.d2C[i] * w.phid[i] * w.phid[i];
    Vec3<T> fB, fC, fg;
    rod_end_forces(mass, g, aB, aC, fB, fC, fg);
    const Vec3<T> qi = pl.dB[i].transpose() * fB, qg = pl.dB[i].transpose() * fg;
    for (int j = 0; j < 3; ++j) P.inertia.add(kX + j, qi[j]), P.gravity.add(kX + j, qg[j]);
    P.inertia.add(kPhi + i, pl.dC[i].dot(fC));
    P.gravity.add(kPhi + i, pl.dC[i].dot(fg));
  }

  // Pitch links D_k E_k: ends on the ring ball (of the closure) and the horn.
  if (m.rotor.link_mass > T(0)) {
    const auto P = part(Part::upper_rods);
    Vec4<T> qdd;
    qdd << xdd, w.tdd;
    for (int k = 0; k < nb; ++k) {
      const BladeLoop<T>& b = rl.blade[k];
      const Vec3<T> aD = b.dD * qdd + ring_ball_bias(m, rl, k, xd, w.td);
      const Vec3<T> aE = b.dE_pitch * dm.pitch_ddot[k] + b.dE_psi * w.tdd + horn_ball_bias(b, dm.pitch_dot[k], w.td);
      Vec3<T> fD, fE, fg;
      rod_end_forces(m.rotor.link_mass, g, aD, aE, fD, fE, fg);
      const Vec4<T> qD = b.dD.transpose() * fD, qDg = b.dD.transpose() * fg;
      for (int j = 0; j < 3; ++j) P.inertia.add(kX + j, qD[j]), P.gravity.add(kX + j, qDg[j]);
      P.inertia.add(kT, qD[3] + b.dE_psi.dot(fE));
      P.gravity.add(kT, qDg[3] + b.dE_psi.dot(fg));
      P.inertia.add(kB + k, b.dE_pitch.dot(fE));
      P.gravity.add(kB + k, b.dE_pitch.dot(fg));
    }
  }

  // The blade moments are external torques M_bk u_k on the blades (the air's):
  // with the blade's rotation delta theta_t e_y + delta theta_k u_k their
  // virtual work is M_bk (delta theta_k + (u_k . e_y) delta theta_t); the
  // second term is zero for a feathering axis in the hub's plane (Table 1).
  const auto load = part(Part::loads).inertia;
  for (int k = 0; k < nb; ++k) {
    load.add(kB + k, loads[k]);
    load.add(kT, loads[k] * m.rotor.axis[1]);
  }
}

// The plate pose at a state: tracking from the seed (with the mode-jump
// check), else continuation from the design pose.
template <class T>
Status<T> solve_pose(const Model<T>& m, const MechanismState<T>& s, const ServoVector<T>& cphi,
                     const ServoVector<T>& sphi, const TrackingSeed<T>* seed, PlatePose<T>& x, PoseTrig<T>& t) noexcept {
  ServoAngles<T> phi;
  phi.phi = s.phi;
  if (seed) {
    // Fast path: one Newton from the guess, kept when the servos moved by
    // less than a continuation step and the pose did not jump.
    T dphi = 0;
    for (int i = 0; i < m.servo_count; ++i) dphi = std::max(dphi, std::abs(s.phi[i] - seed->phi[i]));
    if (dphi <= kContinuationStep<T> && track_pose(m, cphi, sphi, seed->guess, x, t)) {
      const T jump = std::max(std::abs(x.h - seed->pose.h) / m.scale_rod,
                              std::max(std::abs(x.alpha - seed->pose.alpha), std::abs(x.beta - seed->pose.beta)));
      if (jump <= T(0.3)) return Status<T>::success();
    }
    const Status<T> st = follow_pose(m, seed->phi, seed->pose, phi, x, &seed->guess);
    if (!st) return st;
  } else {
    const Status<T> st = direct_kinematics(m, phi, x);
    if (!st) return st;
  }
  t = fast::trig(x);
  return Status<T>::success();
}

// Solve the dependent motion at a state and keep the evaluated loops.
template <class T>
Status<T> solve_motion(const Model<T>& m, const MechanismState<T>& s, Closure c, const TrackingSeed<T>* seed,
                       StateEvaluation<T>& w, DependentMotion<T>& out, bool with_binding = true) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  const int n = m.servo_count;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(s.phi[i])) return Status<T>::fail(Error::non_finite_input, 1 + i);
    if (!std::isfinite(s.phi_dot[i])) return Status<T>::fail(Error::non_finite_input, 1 + (n + 1) + i);
    if (!std::isfinite(s.phi_ddot[i])) return Status<T>::fail(Error::non_finite_input, 1 + 2 * (n + 1) + i);
  }
  if (!std::isfinite(s.azimuth)) return Status<T>::fail(Error::non_finite_input, 1 + n);
  if (!std::isfinite(s.azimuth_rate)) return Status<T>::fail(Error::non_finite_input, 1 + (n + 1) + n);
  if (!std::isfinite(s.azimuth_accel)) return Status<T>::fail(Error::non_finite_input, 1 + 2 * (n + 1) + n);
  if (seed && (!all_finite(seed->pose) || !all_finite(seed->guess) || !seed->phi.phi.allFinite()))
    return Status<T>::fail(Error::non_finite_input, 1 + 3 * (n + 1));
  w.phid = s.phi_dot;
  w.phidd = s.phi_ddot;
  w.td = s.azimuth_rate;
  w.tdd = s.azimuth_accel;

  // Every sine and cosine once: servo angles, rotor azimuth, then the pose's.
  ServoVector<T> cphi = ServoVector<T>::Zero(), sphi = ServoVector<T>::Zero();
  for (int i = 0; i < n; ++i) fast::sincos(s.phi[i], sphi[i], cphi[i]);
  T ct, st;
  fast::sincos(s.azimuth, st, ct);

  DependentMotion<T> dm;
  PoseTrig<T> x;
  Status<T> r = solve_pose(m, s, cphi, sphi, seed, dm.pose, x);
  if (!r) return r;
  evaluate_loops(m, x, cphi, sphi, w.plate);
  r = pose_accelerations(w.plate, m, w.phid, w.phidd, dm.x_dot, dm.x_ddot, &w.Minv);
  if (!r) return r;
  if (n == 4 && with_binding) {
    ServoAngles<T> phi;
    phi.phi = s.phi;
    dm.binding = binding(m, dm.pose, phi);
  }

  // Blade pitches, rates and accelerations (eq. 3.6-3.7).
  r = blade_pitch(m, x, ct, st, c, dm.pitch, &w.rotor);
  if (!r) return r;
  r = rotor_jacobian(w.rotor, w.JR);
  if (!r) return r;
  Vec4<T> qd, qdd;
  qd << dm.x_dot, w.td;
  qdd << dm.x_ddot, w.tdd;
  // The model's blades only (the rest stay zero).
  const int nb = m.rotor.blades;
  for (int k = 0; k < nb; ++k) dm.pitch_dot[k] = w.JR.row(k).dot(qd);
  BladeVector<T> xi;
  r = rotor_bias(m, w.rotor, dm.x_dot, w.td, xi, &dm.pitch_dot);
  if (!r) return r;
  bool finite = true;
  for (int k = 0; k < nb; ++k) {
    dm.pitch_ddot[k] = w.JR.row(k).dot(qdd) + xi[k];
    finite = finite && std::isfinite(dm.pitch_dot[k]) && std::isfinite(dm.pitch_ddot[k]);
  }
  // Finite inputs far beyond any physical range can still overflow.
  if (!finite) return Status<T>::fail(Error::non_finite_result);
  out = dm;
  return Status<T>::success();
}

template <class T>
void actuator_map(const Model<T>& m, const StateEvaluation<T>& w, ActuatorMap<T>& G) noexcept {
  // Only the columns of the model's coordinates are written (and read).
  const int n = m.servo_count, nb = m.rotor.blades;
  Eigen::Matrix<T, 4, 3> A = Eigen::Matrix<T, 4, 3>::Zero();
  if (n == 3) {
    // A = J^-T = diag(delta) Minv^T.
    for (int i = 0; i < 3; ++i) A.row(i) = w.plate.delta[i] * w.Minv.col(i).transpose();
  } else {
    // The least-norm torques: A = J (J^T J)^-1 (rows of J: M_i / delta_i).
    Eigen::Matrix<T, 4, 3> J;
    for (int i = 0; i < 4; ++i) J.row(i) = w.plate.M.row(i) / w.plate.delta[i];
    const Mat3<T> N = J.transpose() * J;
    A = J * N.inverse();
  }
  auto column = [&](Index k, const Vec3<T>& pose, T tau_t) {
    G.template block<3, 1>(5, k) = pose;
    G.template block<4, 1>(0, k) = -A * pose;
    G(4, k) = tau_t;
  };
  for (int i = 0; i < n; ++i) {
    // Q_x(total) column of phi_i: row i of J; tau: -I exactly for 3 servos.
    column(kPhi + i, (w.plate.M.row(i) / w.plate.delta[i]).transpose(), T(0));
    if (n == 3) G.template block<4, 1>(0, kPhi + i) = -ServoVector<T>::Unit(i);
  }
  for (int j = 0; j < 3; ++j) column(kX + j, Vec3<T>::Unit(j), T(0));
  column(kT, Vec3<T>::Zero(), T(-1));
  for (int k = 0; k < nb; ++k) column(kB + k, w.JR.row(k).template head<3>().transpose(), -w.JR(k, 3));
}

// The total torques from the summed generalised forces Q_y, the columns of
// actuator_map applied without forming it:
//   q_x = Q_x + J_Rx^T Q_b,  Q_x(total) = J^T Q_phi + q_x,
//   tau = -Q_phi - J^-T q_x (3 servos: A J^T = I), -A Q_x(total) (4),
//   tau_t = -(Q_t + J_Rt^T Q_b).
template <class T>
Torques<T> torques_of(const Model<T>& m, const StateEvaluation<T>& w, const VecY<T>& Q) noexcept {
  const int n = m.servo_count, nb = m.rotor.blades;
  Vec3<T> qx = Q.template segment<3>(kX);
  T tau_t = -Q[kT];
  for (int k = 0; k < nb; ++k) {
    qx += w.JR.row(k).template head<3>().transpose() * Q[kB + k];
    tau_t -= w.JR(k, 3) * Q[kB + k];
  }
  Torques<T> t;
  t.tau_t = tau_t;
  Vec3<T> qt = qx;
  for (int i = 0; i < n; ++i) qt += (w.plate.M.row(i) / w.plate.delta[i]).transpose() * Q[kPhi + i];
  t.pose_force = qt;
  if (n == 3) {
    // A = J^-T = diag(delta) Minv^T.
    for (int i = 0; i < 3; ++i) t.tau[i] = -Q[kPhi + i] - w.plate.delta[i] * w.Minv.col(i).dot(qx);
  } else {
    Eigen::Matrix<T, 4, 3> J;
    for (int i = 0; i < 4; ++i) J.row(i) = w.plate.M.row(i) / w.plate.delta[i];
    const Mat3<T> N = J.transpose() * J;
    t.tau = -(J * (N.inverse() * qt));
  }
  return t;
}

// Two bodies turning with one frame as one: mass m_1 + m_2, CoM
// c = (m_1 c_1 + m_2 c_2) / m, tensor about c by the parallel-axis theorem,
// I = sum I_i + m_i (|d_i|^2 1 - d_i d_i^T), d_i = c_i - c. Their inertia
// wrenches' virtual work is the sum of theirs (the moment about any point of
// a rigid set's inertia and weight is the sum of its parts').
template <class T>
BodyInertia<T> combined_body(const BodyInertia<T>& a, const BodyInertia<T>& b) noexcept {
  BodyInertia<T> c;
  c.mass = a.mass + b.mass;
  c.com = c.mass > T(0) ? Vec3<T>((a.mass * a.com + b.mass * b.com) / c.mass) : Vec3<T>::Zero();
  c.tensor = a.tensor + b.tensor;
  for (const BodyInertia<T>* p : {&a, &b}) {
    const Vec3<T> d = p->com - c.com;
    c.tensor += p->mass * (d.squaredNorm() * Mat3<T>::Identity() - d * d.transpose());
  }
  return c;
}

// The preconditions both entry points check first.
template <class T>
Status<T> check_dynamics_input(const Model<T>& m, const BladeMoments<T>& loads) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!m.has_mass_data) return Status<T>::fail(Error::no_mass_data);
  for (int k = 0; k < m.rotor.blades; ++k)
    if (!std::isfinite(loads[k])) return Status<T>::fail(Error::non_finite_input, 2 + 3 * (m.servo_count + 1) + k);
  return Status<T>::success();
}

template <class T>
bool all_finite(const Torques<T>& t) noexcept {
  return t.tau.allFinite() && std::isfinite(t.tau_t) && t.pose_force.allFinite();
}

}  // namespace

template <class T>
Status<T> dependent_motion(const Model<T>& m, const MechanismState<T>& s, Closure c, DependentMotion<T>& out,
                           const TrackingSeed<T>* seed) noexcept {
  StateEvaluation<T> w;
  return solve_motion(m, s, c, seed, w, out);
}

template <class T>
Status<T> inverse_dynamics(const Model<T>& m, const MechanismState<T>& s, const BladeMoments<T>& loads, Closure c,
                           InverseDynamics<T>& out, const TrackingSeed<T>* seed) noexcept {
  Status<T> st = check_dynamics_input(m, loads);
  if (!st) return st;
  StateEvaluation<T> w;
  DependentMotion<T> dm;
  st = solve_motion(m, s, c, seed, w, dm);
  if (!st) return st;

  ActuatorMap<T> G;
  actuator_map(m, w, G);
  // The output is the only thing written; parts first, then their sum.
  for (int p = 0; p < kPartCount; ++p) out.inertia[p] = Torques<T>{}, out.gravity[p] = Torques<T>{};
  accumulate(m, w, dm, loads, [&](Part p) {
    return PartSinks<T>{Sink<T>{G, out.inertia[int(p)]}, Sink<T>{G, out.gravity[int(p)]}};
  });
  Torques<T> total;
  for (int p = 0; p < kPartCount; ++p) total += out.inertia[p], total += out.gravity[p];
  // Finite inputs far beyond any physical range can overflow.
  if (!all_finite(total)) return Status<T>::fail(Error::non_finite_result);
  out.total = total;
  out.motion = dm;
  return Status<T>::success();
}

template <class T>
Status<T> inverse_torques(const Model<T>& m, const MechanismState<T>& s, const BladeMoments<T>& loads, Closure c,
                          Torques<T>& out, const TrackingSeed<T>* seed) noexcept {
  Status<T> st = check_dynamics_input(m, loads);
  if (!st) return st;
  StateEvaluation<T> w;
  DependentMotion<T> dm;
  st = solve_motion(m, s, c, seed, w, dm, false);
  if (!st) return st;
  VecY<T> Q = VecY<T>::Zero();
  const TotalSink<T> sink{Q};
  const BodyInertia<T> grip_and_blade = combined_body(m.rotor.grip, m.rotor.blade);
  accumulate(m, w, dm, loads, [&](Part) { return TotalSinks<T>{sink, sink}; }, &grip_and_blade);
  const Torques<T> total = torques_of(m, w, Q);
  if (!all_finite(total)) return Status<T>::fail(Error::non_finite_result);
  out = total;
  return Status<T>::success();
}

#define SWASHPLATE_INSTANTIATE(T)                                                                              \
  template Status<T> dependent_motion(const Model<T>&, const MechanismState<T>&, Closure, DependentMotion<T>&,  \
                                      const TrackingSeed<T>*) noexcept;                                        \
  template Status<T> inverse_dynamics(const Model<T>&, const MechanismState<T>&, const BladeMoments<T>&, Closure, \
                                      InverseDynamics<T>&, const TrackingSeed<T>*) noexcept;             \
  template Status<T> inverse_torques(const Model<T>&, const MechanismState<T>&, const BladeMoments<T>&, Closure,  \
                                     Torques<T>&, const TrackingSeed<T>*) noexcept;

SWASHPLATE_INSTANTIATE(double)
SWASHPLATE_INSTANTIATE(float)

}  // namespace swashplate
