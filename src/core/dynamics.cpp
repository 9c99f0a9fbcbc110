// Inverse dynamics by virtual work (paper section 2.3; MODEL.md "Inverse dynamics").
//
// Intermediate coordinates y = (phi_1..3, h, alpha, beta, theta_t, theta_b1, theta_b2).
// Every body's CoM velocity and angular velocity are linear in y_dot with simple
// partial velocities (cross products below), so its wrench
//   f = m g - m a_cm,   n = -I w_dot - w x (I w)                         (eq. 54)
// contributes the generalized force Q_y = (dv/dy_dot)^T f + (dw/dy_dot)^T n.
// The constraints are eliminated by mapping y onto q = (phi, theta_t) with the
// kinematic Jacobians (eq. 55-58): x_dot = J_NR^-1 phi_dot,
// theta_b_dot = J_Rx x_dot + J_Rt theta_t_dot.
#include "swashplate/core/dynamics.hpp"

#include <cmath>

#include "linalg.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate {

const char* to_string(Part p) noexcept {
  switch (p) {
    case Part::rockers: return "rockers";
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
constexpr Index kPhi = 0, kX = 3, kT = 6, kB = 7, kY = 9;

template <class T>
using VecY = Eigen::Matrix<T, kY, 1>;

// Everything the dynamics needs at one state, evaluated once.
template <class T>
struct Workspace {
  NrLoops<T> nr;
  RotorLoops<T> rl;
  Mat24<T> JR;
  Mat3<T> Minv;                   // M^-1 of the NR-SM constraint rows
  Vec3<T> phi, phid, phidd;
  T theta, td, tdd;  // theta_t and its rates
  T ct, st;          // cos, sin theta_t
};

// Generalized forces of one body, split into inertia and gravity.
template <class T>
struct BodyForces {
  VecY<T> inertia = VecY<T>::Zero();
  VecY<T> gravity = VecY<T>::Zero();
};

// Adds the virtual work of a rigid body whose CoM velocity is sum_k Jv_k y_dot_k
// and angular velocity sum_k Jw_k y_dot_k over the listed coordinates k.
template <class T, int N>
void add_rigid(BodyForces<T>& out, const Index (&k)[N], const Vec3<T> (&Jv)[N], const Vec3<T> (&Jw)[N],
               T mass, const Vec3<T>& g, const Vec3<T>& a, const Vec3<T>& n) {
  const Vec3<T> fi = -mass * a, fg = mass * g;
  for (int j = 0; j < N; ++j) {
    out.inertia[k[j]] += Jv[j].dot(fi) + Jw[j].dot(n);
    out.gravity[k[j]] += Jv[j].dot(fg);
  }
}

// Inertia torque -I w_dot - w x (I w) of a body with principal moments `I` in frame R.
template <class T>
Vec3<T> inertia_torque(const Mat3<T>& R, const Vec3<T>& I, const Vec3<T>& w, const Vec3<T>& wd) {
  const Vec3<T> wb = R.transpose() * w, wdb = R.transpose() * wd;
  const Vec3<T> Iw = I.cwiseProduct(wb);
  return R * (-I.cwiseProduct(wdb) - wb.cross(Iw));
}

// Motion of the blade frame R_bi = Ry(psi_i) Rz(theta_bi) about the hub
// centre Q (MODEL.md): w = theta_t_dot e_y + theta_b_dot u_i. Shared by the
// grip and the blade of that side.
template <class T>
struct BladeFrame {
  Mat3<T> R;
  Vec3<T> u, w, wd;
  int i;
};

template <class T>
BladeFrame<T> blade_frame(const BladeLoop<T>& b, int i, T td, T tdd, T thd, T thdd) {
  BladeFrame<T> f;
  f.i = i;
  // Ry(psi) Rz(theta) written out.
  f.R << b.cpsi * b.cth, -b.cpsi * b.sth, b.spsi,  //
      b.sth, b.cth, T(0),                           //
      -b.spsi * b.cth, b.spsi * b.sth, b.cpsi;
  f.u = geom::feathering_axis(b.cpsi, b.spsi);
  const Vec3<T> ey = geom::ey<T>();
  f.w = td * ey + thd * f.u;
  f.wd = tdd * ey + thdd * f.u + thd * td * ey.cross(f.u);
  return f;
}

// Grip or blade: CoM at Q + R_bi com, turning with the blade frame (eq. 64-70).
template <class T>
void add_blade_body(BodyForces<T>& out, const BodyMass<T>& body, const BladeFrame<T>& f, const Vec3<T>& g) {
  if (body.mass == T(0) && body.inertia.isZero()) return;
  const Vec3<T> rho = f.R * body.com;
  const Vec3<T> ey = geom::ey<T>();
  const Vec3<T> a = f.wd.cross(rho) + f.w.cross(f.w.cross(rho));
  const Vec3<T> n = inertia_torque(f.R, body.inertia, f.w, f.wd);
  const Index k[2] = {kT, Index(kB + f.i)};
  const Vec3<T> Jv[2] = {ey.cross(rho), f.u.cross(rho)};
  const Vec3<T> Jw[2] = {ey, f.u};
  add_rigid(out, k, Jv, Jw, body.mass, g, a, n);
}

// A uniform slender rod between points P and S: its kinetic energy is
// m/6 (|v_P|^2 + v_P.v_S + |v_S|^2), so the inertia force on delta P is
// -m/3 a_P - m/6 a_S (and symmetrically), gravity m g / 2 at each end.
template <class T>
void rod_end_forces(T mass, const Vec3<T>& g, const Vec3<T>& aP, const Vec3<T>& aS, Vec3<T>& fiP,
                    Vec3<T>& fiS, Vec3<T>& fg) {
  fiP = -mass * (aP / T(3) + aS / T(6));
  fiS = -mass * (aP / T(6) + aS / T(3));
  fg = mass * g / T(2);
}

template <class T>
void accumulate(const Model<T>& m, const Workspace<T>& w, const DependentMotion<T>& dm, const BladeMoments<T>& loads,
                BodyForces<T> (&parts)[kPartCount]) {
  const NrLoops<T>& nr = w.nr;
  const Vec3<T> g(T(0), -m.gravity, T(0));
  const Vec3<T> ez = geom::ez<T>(), ey = geom::ey<T>();
  const Vec3<T>& xd = dm.x_dot;
  const Vec3<T>& xdd = dm.x_ddot;

  // Rockers: w = -phi_dot e_z (the rocker axis is -Z0, MODEL.md), CoM at
  // A_i + c_i (-cos phi, sin phi, 0). eq. 59-62.
  for (int i = 0; i < 3; ++i) {
    const Vec3<T> rho = m.rocker_com[i] * Vec3<T>(-nr.cphi[i], nr.sphi[i], T(0));
    const Vec3<T> t = -ez.cross(rho);
    const Vec3<T> a = w.phidd[i] * t - w.phid[i] * w.phid[i] * rho;
    const Vec3<T> n = m.rocker_Iz[i] * w.phidd[i] * ez;  // -I w_dot with w_dot = -phi_ddot e_z
    const Index k[1] = {Index(kPhi + i)};
    const Vec3<T> Jv[1] = {t};
    const Vec3<T> Jw[1] = {-ez};
    add_rigid(parts[int(Part::rockers)], k, Jv, Jw, m.rocker_mass[i], g, a, n);
  }

  // Plate: CoM O' (velocity h_dot e_y), w_NR = alpha_dot e_z + beta_dot u_beta.
  const Vec3<T> wn = plate_omega(nr.pose, xd);
  const Vec3<T> wnd = plate_omega(nr.pose, xdd) + plate_omega_bias(nr.pose, xd);
  {
    const Vec3<T> a = xdd[0] * ey;
    const Vec3<T> n = inertia_torque(nr.R, m.plate.inertia, wn, wnd);
    const Index k[3] = {kX, kX + 1, kX + 2};
    const Vec3<T> Jv[3] = {ey, Vec3<T>::Zero(), Vec3<T>::Zero()};
    const Vec3<T> Jw[3] = {Vec3<T>::Zero(), ez, nr.u_beta};
    add_rigid(parts[int(Part::plate)], k, Jv, Jw, m.plate.mass, g, a, n);
  }

  // Ring: R_R = R_NR Ry(theta_t), w_R = w_NR + theta_t_dot n (MODEL.md, eq. 23).
  {
    Mat3<T> Ry;
    Ry << w.ct, T(0), w.st, T(0), T(1), T(0), -w.st, T(0), w.ct;
    const Mat3<T> RR = nr.R * Ry;
    const Vec3<T> wr = wn + w.td * nr.n;
    const Vec3<T> wrd = wnd + w.tdd * nr.n + w.td * wn.cross(nr.n);
    const Vec3<T> a = xdd[0] * ey;
    const Vec3<T> n = inertia_torque(RR, m.ring.inertia, wr, wrd);
    const Index k[4] = {kX, kX + 1, kX + 2, kT};
    const Vec3<T> Jv[4] = {ey, Vec3<T>::Zero(), Vec3<T>::Zero(), Vec3<T>::Zero()};
    const Vec3<T> Jw[4] = {Vec3<T>::Zero(), ez, nr.u_beta, nr.n};
    add_rigid(parts[int(Part::ring)], k, Jv, Jw, m.ring.mass, g, a, n);
  }

  // Blade grips and blades (eq. 64-70).
  for (int i = 0; i < 2; ++i) {
    const BladeFrame<T> f = blade_frame(w.rl.blade[i], i, w.td, w.tdd, dm.pitch_dot[i], dm.pitch_ddot[i]);
    add_blade_body(parts[int(Part::grips)], m.grip, f, g);
    add_blade_body(parts[int(Part::blades)], m.blade, f, g);
  }

  // Lower rods B_i C_i (beyond the paper): ends on the plate and the rocker tip.
  if (m.lower_rod_mass > T(0)) {
    BodyForces<T>& P = parts[int(Part::lower_rods)];
    for (int i = 0; i < 3; ++i) {
      const Vec3<T> aB = nr.dB[i] * xdd + plate_point_bias(nr.pose, xd, nr.p[i]);
      const Vec3<T> aC = nr.dC[i] * w.phidd[i] + nr.d2C[i] * w.phid[i] * w.phid[i];
      Vec3<T> fB, fC, fg;
      rod_end_forces(m.lower_rod_mass, g, aB, aC, fB, fC, fg);
      P.inertia.template segment<3>(kX) += nr.dB[i].transpose() * fB;
      P.gravity.template segment<3>(kX) += nr.dB[i].transpose() * fg;
      P.inertia[kPhi + i] += nr.dC[i].dot(fC);
      P.gravity[kPhi + i] += nr.dC[i].dot(fg);
    }
  }

  // Upper rods D_i E_i: ends on the ring ball (of the variant's closure) and the horn.
  if (m.upper_rod_mass > T(0)) {
    BodyForces<T>& P = parts[int(Part::upper_rods)];
    Vec4<T> qdd;
    qdd << xdd, w.tdd;
    for (int i = 0; i < 2; ++i) {
      const BladeLoop<T>& b = w.rl.blade[i];
      const Vec3<T> aD = b.dD * qdd + ring_ball_bias(m, w.rl, i, xd, w.td);
      const Vec3<T> aE = b.dE_pitch * dm.pitch_ddot[i] + b.dE_psi * w.tdd +
                         horn_ball_bias(m, b, dm.pitch_dot[i], w.td);
      Vec3<T> fD, fE, fg;
      rod_end_forces(m.upper_rod_mass, g, aD, aE, fD, fE, fg);
      const Eigen::Matrix<T, 4, 1> qD = b.dD.transpose() * fD, qDg = b.dD.transpose() * fg;
      P.inertia.template segment<3>(kX) += qD.template head<3>();
      P.gravity.template segment<3>(kX) += qDg.template head<3>();
      P.inertia[kT] += qD[3] + b.dE_psi.dot(fE);
      P.gravity[kT] += qDg[3] + b.dE_psi.dot(fg);
      P.inertia[kB + i] += b.dE_pitch.dot(fE);
      P.gravity[kB + i] += b.dE_pitch.dot(fg);
    }
  }

  // Blade hinge moments about +u_i do virtual work M_bi delta theta_bi.
  parts[int(Part::loads)].inertia[kB] += loads.b1;
  parts[int(Part::loads)].inertia[kB + 1] += loads.b2;
}

// Solve the dependent motion at a state and keep the evaluated loops.
template <class T>
Status<T> solve_motion(const Model<T>& m, const MechanismState<T>& s, Variant v, const PlatePose<T>& seed,
                       Workspace<T>& w, DependentMotion<T>& out) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  for (int k = 0; k < 4; ++k) {
    if (!std::isfinite(s.q[k])) return Status<T>::fail(Error::non_finite_input, 1 + k);
    if (!std::isfinite(s.qd[k])) return Status<T>::fail(Error::non_finite_input, 5 + k);
    if (!std::isfinite(s.qdd[k])) return Status<T>::fail(Error::non_finite_input, 9 + k);
  }
  if (!all_finite(seed)) return Status<T>::fail(Error::non_finite_input, 13);
  w.phi = s.q.template head<3>();
  w.phid = s.qd.template head<3>();
  w.phidd = s.qdd.template head<3>();
  w.theta = s.q[3];
  w.td = s.qd[3];
  w.tdd = s.qdd[3];

  // Every sine and cosine once: servo angles, rotor azimuth, then the pose's
  // come out of the tracking.
  Vec3<T> cphi, sphi;
  for (int i = 0; i < 3; ++i) cphi[i] = std::cos(w.phi[i]), sphi[i] = std::sin(w.phi[i]);
  w.ct = std::cos(w.theta);
  w.st = std::sin(w.theta);

  // Plate pose: tracking from the seed, else continuation from the reference.
  DependentMotion<T> dm;
  PoseTrig<T> x;
  if (!track_pose(m, cphi, sphi, seed, dm.pose, x)) {
    ServoAngles<T> phi;
    phi.phi = w.phi;
    const Status<T> st = direct_kinematics(m, phi, dm.pose);
    if (!st) return st;
    x = geom::trig(dm.pose);
  }
  evaluate_loops(m, x, cphi, sphi, w.nr);
  Status<T> st = nr_pose_accelerations(w.nr, w.phid, w.phidd, dm.x_dot, dm.x_ddot, &w.Minv);
  if (!st) return st;

  // Blade pitches, rates (eq. 44-47) and accelerations (eq. 52).
  st = blade_pitch(m, x, w.ct, w.st, v, dm.pitch, &w.rl);
  if (!st) return st;
  st = rotor_jacobian(w.rl, w.JR);
  if (!st) return st;
  Vec4<T> qd, qdd;
  qd << dm.x_dot, w.td;
  qdd << dm.x_ddot, w.tdd;
  dm.pitch_dot = w.JR * qd;
  Vec2<T> xi;
  st = rotor_bias(m, w.rl, dm.x_dot, w.td, xi, &dm.pitch_dot);
  if (!st) return st;
  dm.pitch_ddot = w.JR * qdd + xi;
  // Finite inputs far beyond any physical range can still overflow.
  if (!dm.pitch_dot.allFinite() || !dm.pitch_ddot.allFinite()) return Status<T>::fail(Error::non_finite_result);
  out = dm;
  return Status<T>::success();
}

// The linear map from generalized forces on y to the actuators and the shaft
// (eq. 58, 63, 71): tau = -(Q_phi + A (Q_x + J_Rx^T Q_b)) with A = K^T,
// K = J_NR^-1 = M^-1 diag(delta); tau_t = -(Q_t + J_Rt^T Q_b). Built once,
// applied to every body's forces.
template <class T>
Eigen::Matrix<T, 4, kY> actuator_map(const Workspace<T>& w) noexcept {
  const Mat3<T> A = w.nr.delta.asDiagonal() * w.Minv.transpose();
  Eigen::Matrix<T, 4, kY> G = Eigen::Matrix<T, 4, kY>::Zero();
  G.template block<3, 3>(0, kPhi) = -Mat3<T>::Identity();
  G.template block<3, 3>(0, kX) = -A;
  G.template block<3, 2>(0, kB) = -A * w.JR.template leftCols<3>().transpose();
  G(3, kT) = T(-1);
  G.template block<1, 2>(3, kB) = -w.JR.col(3).transpose();
  return G;
}

template <class T>
Torques<T> to_actuators(const Eigen::Matrix<T, 4, kY>& G, const VecY<T>& Q) noexcept {
  // Massless parts (rods by default) and the loads' gravity are exactly zero.
  if ((Q.array() == T(0)).all()) return Torques<T>{};
  const Vec4<T> t = G * Q;
  Torques<T> r;
  r.tau = t.template head<3>();
  r.tau_t = t[3];
  return r;
}

}  // namespace

template <class T>
Status<T> dependent_motion(const Model<T>& m, const MechanismState<T>& s, Variant v, DependentMotion<T>& out,
                           const PlatePose<T>& seed) noexcept {
  Workspace<T> w;
  return solve_motion(m, s, v, seed, w, out);
}

template <class T>
Status<T> inverse_dynamics(const Model<T>& m, const MechanismState<T>& s, const BladeMoments<T>& loads,
                           Variant v, InverseDynamics<T>& out, const PlatePose<T>& seed) noexcept {
  if (!std::isfinite(loads.b1)) return Status<T>::fail(Error::non_finite_input, 14);
  if (!std::isfinite(loads.b2)) return Status<T>::fail(Error::non_finite_input, 15);
  Workspace<T> w;
  DependentMotion<T> dm;
  const Status<T> st = solve_motion(m, s, v, seed, w, dm);
  if (!st) return st;

  BodyForces<T> parts[kPartCount];
  accumulate(m, w, dm, loads, parts);

  const Eigen::Matrix<T, 4, kY> G = actuator_map(w);
  InverseDynamics<T> r;
  VecY<T> sum = VecY<T>::Zero();
  for (int p = 0; p < kPartCount; ++p) {
    r.inertia[p] = to_actuators(G, parts[p].inertia);
    r.gravity[p] = to_actuators(G, parts[p].gravity);
    sum += parts[p].inertia + parts[p].gravity;
  }
  r.total = to_actuators(G, sum);
  r.motion = dm;
  if (!r.total.tau.allFinite() || !std::isfinite(r.total.tau_t)) return Status<T>::fail(Error::plate_singular);
  out = r;
  return Status<T>::success();
}

#define SWASHPLATE_INSTANTIATE(T)                                                                   \
  template Status<T> dependent_motion(const Model<T>&, const MechanismState<T>&, Variant,            \
                                      DependentMotion<T>&, const PlatePose<T>&) noexcept;            \
  template Status<T> inverse_dynamics(const Model<T>&, const MechanismState<T>&, const BladeMoments<T>&, \
                                      Variant, InverseDynamics<T>&, const PlatePose<T>&) noexcept;

SWASHPLATE_INSTANTIATE(double)
SWASHPLATE_INSTANTIATE(float)

}  // namespace swashplate
