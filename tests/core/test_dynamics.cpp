// Inverse dynamics against references that do not share its formulas:
// statics vs the potential-energy gradient, an independent Lagrangian inverse
// dynamics from finite differences of the bodies' positions, and the power
// balance along a motion, on Table 1 and on every template and random
// mechanism (3 and 4 servos, both ring yaws, 1-8 blades, the rotor turning
// either way). Body positions come from tests/support/bodies.hpp (docs/model.md
// section 5.5 written again, no library Jacobians).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>

#include <Eigen/LU>

#include "support/alloc_counter.hpp"
#include "support/bodies.hpp"
#include "support/paper_motion.hpp"
#include "support/printers.hpp"
#include "support/random_mechanism.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/plate_kinematics.hpp"

namespace swashplate {
namespace {

using test::BodyPose;
using test::Configuration;
using test::Coords;
using test::M3;
using test::M4;
using test::Rig;
using test::V3;
using test::V4;

constexpr double kPi = test::kRefPi;

const std::vector<Rig>& rigs() { return test::rigs(); }

// Table 1 with every optional mass switched on, so each term is exercised.
Params heavy_params() {
  Params p;
  for (int i = 0; i < 3; ++i) p.servo[i].rod_mass = 4e-3;
  p.rotor.blade.link_mass = 3e-3;
  p.rotor.blade.blade_mass = 0.12;
  p.rotor.blade.blade_com = {0, 0, 0.25};
  return p;
}

// Step of the nested fourth-order differences: truncation (~h^4) and rounding
// (~eps_position / h^2) balance near 1.5e-3 rad (measured: the error falls by
// 16 per halving above 2e-3 and grows by 4 per halving below 1e-3); h moves
// by the same angle times the plate radius.
constexpr double kStep = 1.5e-3;

struct Lagrangian {
  Params P;
  Model<double> m;
  test::Mechanism M;
  Closure v;
  Coords coords;
  double step[4];
  Lagrangian(const Params& p, Closure var, Coords c) : P(p), m(p), M(p), v(var), coords(c) {
    step[0] = c == Coords::pose ? kStep * m.scale_plate : kStep;
    step[1] = step[2] = step[3] = kStep;
  }

  bool config(const V4& q, const PlatePose<double>& seed, Configuration& c) const {
    return test::configure(M, m, v, coords, q, seed, c);
  }
  double potential(const Configuration& c) const { return test::potential(P, c); }

  // Body Jacobians by fourth-order differences of positions and orientations.
  struct Jac {
    Eigen::Matrix<double, 3, 4> Jp = Eigen::Matrix<double, 3, 4>::Zero();  // CoM (or end p)
    Eigen::Matrix<double, 3, 4> Js = Eigen::Matrix<double, 3, 4>::Zero();  // end s (rods)
    Eigen::Matrix<double, 3, 4> Jw = Eigen::Matrix<double, 3, 4>::Zero();  // angular velocity
  };
  bool jacobians(const V4& q, const PlatePose<double>& seed, std::vector<Jac>& J, Configuration& c0) const {
    if (!config(q, seed, c0)) return false;
    J.assign(c0.bodies.size(), Jac{});
    for (int k = 0; k < 4; ++k) {
      const double h = step[k];
      Configuration cs[4];
      const double steps[4] = {2 * h, h, -h, -2 * h};
      for (int j = 0; j < 4; ++j) {
        V4 qq = q;
        qq[k] += steps[j];
        if (!config(qq, c0.pose, cs[j])) return false;
      }
      for (size_t b = 0; b < c0.bodies.size(); ++b) {
        auto dp = [&](auto get) {
          return ((-get(cs[0]) + 8 * get(cs[1]) - 8 * get(cs[2]) + get(cs[3])) / (12 * h)).eval();
        };
        J[b].Jp.col(k) = dp([&](const Configuration& c) { return V3(c.bodies[b].p); });
        J[b].Js.col(k) = dp([&](const Configuration& c) { return V3(c.bodies[b].s); });
        const M3 Rd = dp([&](const Configuration& c) { return M3(c.bodies[b].R); });
        J[b].Jw.col(k) = test::vee(Rd * c0.bodies[b].R.transpose());
      }
    }
    return true;
  }

  M4 mass_matrix(const V4& q, const PlatePose<double>& seed) const {
    std::vector<Jac> J;
    Configuration c;
    if (!jacobians(q, seed, J, c)) return M4::Constant(NAN);
    M4 Mm = M4::Zero();
    for (size_t b = 0; b < c.bodies.size(); ++b) {
      const BodyPose& B = c.bodies[b];
      if (B.rod) {
        // T = m/2 |v_mid|^2 + m/24 |v_p - v_s|^2 (uniform slender bar).
        const auto Jm = ((J[b].Jp + J[b].Js) / 2).eval();
        const auto Jd = (J[b].Jp - J[b].Js).eval();
        Mm += B.mass * (Jm.transpose() * Jm + Jd.transpose() * Jd / 12);
      } else {
        const M3 I = B.R * B.inertia * B.R.transpose();
        Mm += B.mass * J[b].Jp.transpose() * J[b].Jp + J[b].Jw.transpose() * I * J[b].Jw;
      }
    }
    return Mm;
  }

  // Generalized forces needed: M qdd + M_dot qd - 1/2 grad(qd^T M qd) + grad V - Q_loads.
  bool forces(const V4& q, const V4& qd, const V4& qdd, const BladeMoments<double>& L, V4& tau,
              PlatePose<double>& pose) const {
    Configuration c0;
    if (!config(q, pose, c0)) return false;
    pose = c0.pose;
    const M4 Mm = mass_matrix(q, pose);
    const M4 Md = test::d4([&](double e) { return mass_matrix(q + e * qd, pose); }, kStep);
    V4 grad_T, grad_V, Qb;
    for (int i = 0; i < 4; ++i) {
      const V4 ei = V4::Unit(i);
      const double h = step[i];
      grad_T[i] = test::d4(
          [&](double e) { return Eigen::Matrix<double, 1, 1>(qd.dot(mass_matrix(q + e * ei, pose) * qd)); }, h)(0);
      auto cfg = [&](double e) {
        Configuration c;
        config(q + e * ei, pose, c);
        return c;
      };
      grad_V[i] = test::d4([&](double e) { return Eigen::Matrix<double, 1, 1>(potential(cfg(e))); }, h)(0);
      const BladeVector<double> dth = test::d4([&](double e) { return BladeVector<double>(cfg(e).pitch.theta); }, h);
      Qb[i] = L.moment.dot(dth);
    }
    // The moments are torques M_k u_k on the grips, which turn at
    // theta_t_dot e_y + theta_b_dot u_k: they also work on theta_t, through
    // the feathering axis's vertical component (a coned axis).
    Qb[3] += P.rotor.blade.feathering_axis.normalized()[1] * L.moment.sum();
    tau = Mm * qdd + Md * qd - grad_T / 2 + grad_V - Qb;
    return tau.allFinite();
  }
};

// A random state in the coordinates of `lag`: servo coordinates as the
// paper's motion (angles to 0.3 rad, 6 rad/s, 80 rad/s^2), pose coordinates
// over the mechanism's box; the rotor at 10-20 rad/s, turning clockwise
// (negative rate) when `clockwise`. Fills the MechanismState the core takes:
// with pose coordinates its servo rates come from the core's J and bias
// (checked against finite differences in test_plate_kinematics.cpp).
struct RandomState {
  V4 q, qd, qdd;
  MechanismState<double> s;
};
bool random_state(const Lagrangian& lag, test::Sweep& sw, bool clockwise, RandomState& out) {
  const double w = (clockwise ? -1 : 1) * sw.uniform(10, 20);
  if (lag.coords == Coords::servos) {
    for (int i = 0; i < 3; ++i) {
      out.q[i] = lag.m.phi_ref[i] + sw.uniform(-0.3, 0.3);
      out.qd[i] = sw.uniform(-6, 6);
      out.qdd[i] = sw.uniform(-80, 80);
    }
  } else {
    const test::PoseBox b = test::pose_box(lag.P, 0.4);
    out.q.head<3>() << sw.uniform(-b.h, b.h), sw.uniform(-b.tilt, b.tilt), sw.uniform(-b.tilt, b.tilt);
    out.qd.head<3>() << sw.uniform(-0.05, 0.05), sw.uniform(-3, 3), sw.uniform(-3, 3);
    out.qdd.head<3>() << sw.uniform(-3, 3), sw.uniform(-100, 100), sw.uniform(-100, 100);
  }
  out.q[3] = sw.uniform(0, 2 * kPi);
  out.qd[3] = w;
  out.qdd[3] = sw.uniform(-20, 20);
  MechanismState<double>& s = out.s;
  s = MechanismState<double>{};
  if (lag.coords == Coords::servos) {
    s.phi.head<3>() = out.q.head<3>();
    s.phi_dot.head<3>() = out.qd.head<3>();
    s.phi_ddot.head<3>() = out.qdd.head<3>();
  } else {
    const PlatePose<double> x{out.q[0], out.q[1], out.q[2]};
    ServoAngles<double> phi;
    if (!servo_angles(lag.m, x, phi)) return false;
    ServoJacobian<double> J;
    ServoVector<double> xi;
    const Vec3<double> v = out.qd.head<3>();
    if (!servo_jacobian(lag.m, x, phi, J) || !servo_bias(lag.m, x, phi, v, xi)) return false;
    s.phi = phi.phi;
    s.phi_dot = J * v;
    s.phi_ddot = J * Vec3<double>(out.qdd.head<3>()) + xi;
  }
  s.azimuth = out.q[3];
  s.azimuth_rate = out.qd[3];
  s.azimuth_accel = out.qdd[3];
  return true;
}

// The core's answer in the coordinates of `lag`: (tau_1..3, tau_t), or in pose
// coordinates the generalised force the actuators apply to the pose,
// J^T tau = -Q_x (pose_force), with tau_t.
V4 ours(const Lagrangian& lag, const Torques<double>& t) {
  if (lag.coords == Coords::servos) return V4(t.tau[0], t.tau[1], t.tau[2], t.tau_t);
  return V4(-t.pose_force[0], -t.pose_force[1], -t.pose_force[2], t.tau_t);
}

// Relative difference, h entries scaled by the plate radius (a force per
// metre becomes a torque per radian).
double rel_error(const Lagrangian& lag, const V4& a, const V4& b) {
  V4 sc = V4::Ones();
  if (lag.coords == Coords::pose) sc[0] = lag.m.scale_plate;
  const V4 x = a.cwiseProduct(sc), y = b.cwiseProduct(sc);
  return (x - y).cwiseAbs().maxCoeff() / (y.cwiseAbs().maxCoeff() + 1e-3);
}

}  // namespace

// -------------------------------------------------------------------- statics

namespace {

// At rest without blade moments the actuators hold the potential:
// tau = dV/dphi (servo coordinates), J^T tau = -Q_x = dV/dx (pose
// coordinates), tau_t = dV/dtheta_t, V from the bodies' CoM heights alone.
// 4th-order differences with h = 1e-3 rad (h: 1e-3 r): truncation ~1e-13 N m.
double check_statics(const Lagrangian& lag, std::uint64_t seed, int n, double tol) {
  test::Sweep sw(seed);
  double worst = 0;
  int used = 0;
  for (int k = 0; k < 4 * n && used < n; ++k) {
    RandomState st;
    if (!random_state(lag, sw, k % 2 == 1, st)) continue;
    st.s.phi_dot.setZero();
    st.s.phi_ddot.setZero();
    st.s.azimuth_rate = st.s.azimuth_accel = 0;
    InverseDynamics<double> r;
    const Status<double> s = inverse_dynamics(lag.m, st.s, BladeMoments<double>{}, lag.v, r);
    if (!s) continue;  // an unreachable link at this state
    ++used;
    V4 grad;
    for (int i = 0; i < 4; ++i) {
      const double h = i == 0 && lag.coords == Coords::pose ? 1e-3 * lag.m.scale_plate : 1e-3;
      grad[i] = test::d4(
          [&](double e) {
            Configuration c;
            EXPECT_TRUE(lag.config(st.q + e * V4::Unit(i), r.motion.pose, c));
            return Eigen::Matrix<double, 1, 1>(lag.potential(c));
          },
          h)(0);
    }
    const V4 o = ours(lag, r.total);
    V4 sc = V4::Ones();
    if (lag.coords == Coords::pose) sc[0] = lag.m.scale_plate;
    const double e = (o - grad).cwiseProduct(sc).cwiseAbs().maxCoeff();
    worst = std::max(worst, e);
    EXPECT_LT(e, tol) << sw.note(k) << "\nours " << o.transpose() << "\ngrad " << grad.transpose();
  }
  EXPECT_GE(used, n / 2);
  return worst;
}

}  // namespace

TEST(Dynamics, StaticsEqualPotentialGradientTable1) {
  for (const Params& P : {Params{}, heavy_params()}) {
    const Lagrangian lag(P, Closure::exact, Coords::servos);
    const double w = check_statics(lag, 20261212, 40, 1e-11);
    std::cout << "[ measured ] Table 1 statics vs potential gradient: worst " << w << " N m\n";
  }
}

TEST(Dynamics, StaticsEqualPotentialGradientGeneral) {
  // Every mechanism, in pose coordinates (4 servos: the only ones), and for 3
  // servos in servo coordinates too; both closures where the mechanism has
  // them. Tolerance 1e-11 N m (the bodies weigh up to ~0.2 kg at 0.35 m).
  double worst = 0;
  for (const Rig& r : rigs()) {
    SCOPED_TRACE(r.name);
    for (Closure v : {Closure::exact, Closure::paper}) {
      if (v == Closure::paper && !r.m.rotor.paper_topology) continue;
      worst = std::max(worst, check_statics(Lagrangian(r.p, v, Coords::pose), 51, 8, 1e-11));
      if (r.n() == 3) worst = std::max(worst, check_statics(Lagrangian(r.p, v, Coords::servos), 52, 8, 1e-11));
    }
  }
  RecordProperty("statics_worst_Nm", std::to_string(worst));
  std::cout << "[ measured ] every mechanism: statics vs potential gradient, worst " << worst << " N m\n";
}

// The check of docs/model.md section 5.3: gravity alone needs about 0.010 N m per actuator at phi = 0.
TEST(Dynamics, ReferenceGravityTorque) {
  const Model<double> m;
  InverseDynamics<double> r;
  ASSERT_TRUE(inverse_dynamics(m, MechanismState<double>{}, BladeMoments<double>{}, Closure::exact, r));
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(r.total.tau[i], 0.0095);
    EXPECT_LT(r.total.tau[i], 0.0105);
  }
  EXPECT_EQ(r.total.tau[3], 0.0);
  EXPECT_NEAR(r.total.tau_t, 0.0, 1e-15);
}

// ------------------------------------------------------------- Lagrangian

namespace {

// Independent inverse dynamics: mass matrix and Coriolis terms from nested
// fourth-order differences of body positions, gravity from the potential,
// loads from d theta_b / dq. The bound is the differences' floor (relative to
// the largest generalised force).
double check_lagrangian(const Lagrangian& lag, std::uint64_t seed, int count, double tol) {
  test::Sweep sw(seed);
  double worst = 0;
  int used = 0;
  for (int n = 0; n < 4 * count && used < count; ++n) {
    RandomState st;
    if (!random_state(lag, sw, n % 2 == 1, st)) continue;
    BladeMoments<double> L;
    for (int k = 0; k < lag.m.rotor.blades; ++k) L[k] = sw.uniform(-0.6, 0.6);
    InverseDynamics<double> r;
    if (!inverse_dynamics(lag.m, st.s, L, lag.v, r)) continue;
    PlatePose<double> pose = r.motion.pose;
    V4 ref;
    if (!lag.forces(st.q, st.qd, st.qdd, L, ref, pose)) continue;  // a finite difference left the reach
    ++used;
    const V4 o = ours(lag, r.total);
    const double err = rel_error(lag, o, ref);
    worst = std::max(worst, err);
    EXPECT_LT(err, tol) << sw.note(n) << "\nours " << o.transpose() << "\nlagr " << ref.transpose();
  }
  EXPECT_GE(used, count / 2);
  return worst;
}

}  // namespace

// Measured 6e-9 with Table 1 data and 1.1e-8 with a heavy blade far out
// (0.12 kg at 0.25 m), where grad(qd^T M qd) at 20 rad/s is a small
// difference of large terms.
TEST(Dynamics, MatchesIndependentLagrangianTable1) {
  std::cout << "[lagrangian] worst relative difference "
            << check_lagrangian(Lagrangian(Params{}, Closure::exact, Coords::servos), 7, 12, 1e-8) << "\n";
}
TEST(Dynamics, MatchesIndependentLagrangianWithRodsAndBlades) {
  std::cout << "[lagrangian] worst relative difference "
            << check_lagrangian(Lagrangian(heavy_params(), Closure::exact, Coords::servos), 8, 12, 5e-8) << "\n";
}
TEST(Dynamics, MatchesIndependentLagrangianPaperClosure) {
  // The paper closure's links end on the planar point of eq. 24 (the driver-0
  // ring's ball, support/bodies.hpp) and its ring keeps eq. 23's frame.
  std::cout << "[lagrangian] worst relative difference "
            << check_lagrangian(Lagrangian(heavy_params(), Closure::paper, Coords::servos), 9, 12, 5e-8) << "\n";
}
TEST(Dynamics, PaperClosureLinksRunToThePlanarBall) {
  // Table 1 with the pitch links the only bodies with mass. Under the paper
  // closure, in the independent description, each link runs from E_k to the
  // planar D_k (support/mechanism.hpp RingModel::paper, the driver-0 ring's
  // ball) and has length l_R there; the links' part of the torques, the shaft
  // torque included, matches the Lagrangian of those bars (fourth-order
  // differences). The exact closure is run the same way as a control. With
  // 3 g the forces are ~1e-3 N m and the differences' floor is relatively
  // larger than in the other Lagrangian checks (measured 3.3e-7 paper,
  // 1.3e-7 exact): tolerance 1e-6; the links' shaft torque is checked to be
  // far above it.
  Params p;
  for (int i = 0; i < kMaxServos; ++i) {
    p.servo[i].mass = p.servo[i].inertia = p.servo[i].rod_mass = 0;
    p.servo[i].com.setZero();
  }
  p.plate.mass = 0, p.plate.inertia.setZero();
  p.rotor.ring_mass = 0, p.rotor.ring_inertia.setZero();
  BladeDescription<double>& b = p.rotor.blade;
  b.grip_mass = b.blade_mass = 0;
  b.grip_inertia.setZero(), b.blade_inertia.setZero();
  b.link_mass = 3e-3;
  for (const Closure cl : {Closure::paper, Closure::exact}) {
  SCOPED_TRACE(to_string(cl));
  const Lagrangian lag(p, cl, Coords::servos);
  ASSERT_TRUE(lag.m.valid);
  test::Sweep sw(91);
  int used = 0;
  double worst_length = 0, worst = 0, smallest_tau_t = 1e300;
  for (int n = 0; n < 40 && used < 12; ++n) {
    RandomState st;
    if (!random_state(lag, sw, n % 2 == 1, st)) continue;
    InverseDynamics<double> r;
    if (!inverse_dynamics(lag.m, st.s, BladeMoments<double>{}, cl, r)) continue;
    Configuration c;
    ASSERT_TRUE(lag.config(st.q, r.motion.pose, c)) << sw.note(n);
    int links = 0;
    for (const BodyPose& B : c.bodies) {
      if (B.part != int(Part::upper_rods)) continue;
      ++links;
      ASSERT_TRUE(B.rod);
      const double err = (B.p - B.s).norm() - b.link;
      worst_length = std::max(worst_length, std::abs(err));
      EXPECT_LE(std::abs(err), 1e-15) << sw.note(n);
    }
    EXPECT_EQ(links, 2);
    PlatePose<double> pose = r.motion.pose;
    V4 ref;
    if (!lag.forces(st.q, st.qd, st.qdd, BladeMoments<double>{}, ref, pose)) continue;
    ++used;
    const Torques<double> t = r.part(Part::upper_rods);
    // The links are the only masses: their part is the whole answer.
    EXPECT_LT((t.tau - r.total.tau).cwiseAbs().maxCoeff(), 1e-15) << sw.note(n);
    EXPECT_NEAR(t.tau_t, r.total.tau_t, 1e-15) << sw.note(n);
    const V4 o = ours(lag, t);
    const double err = rel_error(lag, o, ref);
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-6) << sw.note(n) << "\nours " << o.transpose() << "\nlagr " << ref.transpose();
    const double scale = ref.cwiseAbs().maxCoeff() + 1e-3;
    EXPECT_LT(std::abs(t.tau_t - ref[3]), 1e-6 * scale) << sw.note(n);
    smallest_tau_t = std::min(smallest_tau_t, std::abs(ref[3]) / scale);
  }
  EXPECT_GE(used, 8);
  EXPECT_GT(smallest_tau_t, 1e-4);  // the shaft torque is well above the tolerance
  std::cout << "[lagrangian] " << to_string(cl) << " links: worst |E - D| - l_R " << worst_length << " m, relative difference "
            << worst << ", smallest |tau_t| / scale " << smallest_tau_t << "\n";
  }
}
TEST(Dynamics, MatchesIndependentLagrangianGeneral) {
  // Every template and random mechanism (masses on every body), both ring
  // yaws as described, either rotor sense: 4 states each in pose
  // coordinates (the 4-servo generalised force J^T tau = -Q_x), and for 3
  // servos 4 more in servo coordinates. Tolerance 1e-7: the heavier blades
  // (to 0.2 kg at 0.35 m) make the Coriolis differences larger.
  double worst = 0;
  for (const Rig& r : rigs()) {
    if (r.table1()) continue;
    SCOPED_TRACE(r.name);
    worst = std::max(worst, check_lagrangian(Lagrangian(r.p, Closure::exact, Coords::pose), 61, 4, 1e-7));
    if (r.n() == 3) worst = std::max(worst, check_lagrangian(Lagrangian(r.p, Closure::exact, Coords::servos), 62, 4, 1e-7));
  }
  RecordProperty("lagrangian_worst_relative", std::to_string(worst));
  std::cout << "[lagrangian] every mechanism: worst relative difference " << worst << "\n";
}

// ---------------------------------------------------------- power balance

namespace {

// tau . phi_dot + tau_t theta_t_dot + M_b . theta_b_dot = dE/dt along a
// motion q(t), E = kinetic + potential from the bodies' velocities
// (fourth-order differences in time of their positions, h = 1e-4 s), dE/dt
// by differences of E (h = 1e-3 s).
struct Motion {
  std::function<void(double, V4&, V4&, V4&)> q;          // q, q_dot, q_ddot at t
  std::function<BladeMoments<double>(double)> loads;
};

double power_balance(const Lagrangian& lag, const Motion& mo, int samples, double span, double tol_abs,
                     double tol_rel, double* largest = nullptr) {
  auto energy = [&](double t, const PlatePose<double>& seed, double& E) {
    const double h = 1e-4;
    Configuration c[5];
    const double dts[5] = {2 * h, h, 0, -h, -2 * h};
    for (int j = 0; j < 5; ++j) {
      V4 q, qd, qdd;
      mo.q(t + dts[j], q, qd, qdd);
      if (!lag.config(q, seed, c[j])) return false;
    }
    E = lag.potential(c[2]);
    for (size_t b = 0; b < c[2].bodies.size(); ++b) {
      auto d = [&](auto get) { return ((-get(c[0]) + 8 * get(c[1]) - 8 * get(c[3]) + get(c[4])) / (12 * h)).eval(); };
      const BodyPose& B = c[2].bodies[b];
      const V3 vp = d([&](const Configuration& x) { return V3(x.bodies[b].p); });
      const V3 vs = d([&](const Configuration& x) { return V3(x.bodies[b].s); });
      const V3 w = test::vee(d([&](const Configuration& x) { return M3(x.bodies[b].R); }) * B.R.transpose());
      E += test::kinetic(B, vp, vs, w);
    }
    return true;
  };
  PlatePose<double> pose;
  ServoAngles<double> phi_prev;
  bool have_prev = false;
  double worst = 0, scale = 0;
  for (int n = 0; n <= samples; ++n) {
    const double t = span * n / samples;
    V4 q, qd, qdd;
    mo.q(t, q, qd, qdd);
    const BladeMoments<double> L = mo.loads(t);
    MechanismState<double> st;
    if (lag.coords == Coords::servos) {
      st.phi.head<3>() = q.head<3>();
      st.phi_dot.head<3>() = qd.head<3>();
      st.phi_ddot.head<3>() = qdd.head<3>();
    } else {
      const PlatePose<double> x{q[0], q[1], q[2]};
      ServoAngles<double> phi;
      ServoJacobian<double> J;
      ServoVector<double> xi;
      EXPECT_TRUE(servo_angles(lag.m, x, phi) && servo_jacobian(lag.m, x, phi, J) &&
                  servo_bias(lag.m, x, phi, Vec3<double>(qd.head<3>()), xi))
          << "t = " << t;
      st.phi = phi.phi;
      st.phi_dot = J * Vec3<double>(qd.head<3>());
      st.phi_ddot = J * Vec3<double>(qdd.head<3>()) + xi;
    }
    st.azimuth = q[3];
    st.azimuth_rate = qd[3];
    st.azimuth_accel = qdd[3];
    // Along a time series: tracking from the previous sample.
    TrackingSeed<double> seed{pose, phi_prev, pose};
    InverseDynamics<double> r;
    const Status<double> s = inverse_dynamics(lag.m, st, L, lag.v, r, have_prev ? &seed : nullptr);
    EXPECT_TRUE(s.ok()) << s << " t = " << t;
    if (!s) return 1e300;
    pose = r.motion.pose;
    phi_prev.phi = st.phi;
    have_prev = true;
    // The loads' power: M_k u_k . (theta_t_dot e_y + theta_b_dot u_k).
    const double uy = lag.P.rotor.blade.feathering_axis.normalized()[1];
    const double power = r.total.tau.dot(st.phi_dot) + r.total.tau_t * st.azimuth_rate +
                         L.moment.dot(r.motion.pitch_dot) + uy * L.moment.sum() * st.azimuth_rate;
    const double h = 1e-3;
    double E[4];
    const double dts[4] = {2 * h, h, -h, -2 * h};
    for (int j = 0; j < 4; ++j) EXPECT_TRUE(energy(t + dts[j], pose, E[j])) << "t = " << t;
    const double dEdt = (-E[0] + 8 * E[1] - 8 * E[2] + E[3]) / (12 * h);
    worst = std::max(worst, std::abs(power - dEdt));
    scale = std::max(scale, std::abs(power));
    EXPECT_NEAR(power, dEdt, tol_abs + tol_rel * std::abs(power)) << "t = " << t;
  }
  if (largest) *largest = scale;
  return worst;
}

// f = a sin(b t) cos(c t) and its first two derivatives.
V3 sin_cos(double a, double b, double c, double t) {
  const double sb = std::sin(b * t), cb = std::cos(b * t), sc = std::sin(c * t), cc = std::cos(c * t);
  return {a * sb * cc, a * (b * cb * cc - c * sb * sc), a * (-(b * b + c * c) * sb * cc - 2 * b * c * cb * sc)};
}

// The paper's example (docs/model.md section 6): servo angles, 150 rpm, blade moments
// M_b1 = A sin(pi t) cos(pi t), M_b2 = A sin(pi t - pi) cos(pi t), A = 0.6 N m.
Motion paper_motion() {
  Motion m;
  m.q = [](double t, V4& q, V4& qd, V4& qdd) {
    const V3 a = sin_cos(0.4, 13, 12, t), b = sin_cos(0.5, 15, 11, t), c = sin_cos(0.3, 7, 0, t);
    q << a[0], b[0], c[0], 5 * kPi * t;
    qd << a[1], b[1], c[1], 5 * kPi;
    qdd << a[2], b[2], c[2], 0;
  };
  m.loads = [](double t) {
    BladeMoments<double> L;
    L[0] = 0.6 * std::sin(kPi * t) * std::cos(kPi * t);
    L[1] = 0.6 * std::sin(kPi * t - kPi) * std::cos(kPi * t);
    return L;
  };
  return m;
}

}  // namespace

TEST(Dynamics, PowerBalanceAlongPaperMotion) {
  // Measured worst 7.5e-9 W (differences in time with h = 1e-4 s and 1e-3 s).
  // The motion's servo angles agree with test::paper_servo (support/paper_motion.hpp).
  const Motion mo = paper_motion();
  V4 q, qd, qdd;
  mo.q(0.37, q, qd, qdd);
  const ServoAngles<double> ps = test::paper_servo(0.37);
  EXPECT_LE((q.head<3>() - ps.phi.head<3>()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(q[3], test::paper_azimuth(0.37), 1e-15);
  double largest = 0;
  const double worst = power_balance(Lagrangian(heavy_params(), Closure::exact, Coords::servos), mo, 40, 2.0, 3e-8,
                                     1e-7, &largest);
  std::cout << "[power] worst |P - dE/dt| " << worst << " W, largest |P| " << largest << " W\n";
}

TEST(Dynamics, PowerBalanceOnEveryMechanismEitherSense) {
  // Every template and random mechanism: the plate swings over 30 % of its
  // box (each pose coordinate a sine of its own frequency), the rotor turns
  // at 8 rad/s (clockwise on every other mechanism) with a 3 rad/s^2
  // sinusoidal acceleration, and every blade carries its own moment. 20
  // samples over 1 s. Tolerance 3e-8 W + 1e-7 relative (measured worst printed).
  double worst = 0;
  int k = 0;
  for (const Rig& r : rigs()) {
    SCOPED_TRACE(r.name);
    const test::PoseBox b = test::pose_box(r.p, 0.3);
    const double sense = (k++ % 2) ? -1.0 : 1.0;
    Motion mo;
    mo.q = [&](double t, V4& q, V4& qd, V4& qdd) {
      const double A[3] = {b.h, b.tilt, b.tilt}, w[3] = {7.0, 11.0, 13.0}, p0[3] = {0.3, 1.1, 2.0};
      for (int i = 0; i < 3; ++i) {
        q[i] = A[i] * std::sin(w[i] * t + p0[i]);
        qd[i] = A[i] * w[i] * std::cos(w[i] * t + p0[i]);
        qdd[i] = -A[i] * w[i] * w[i] * std::sin(w[i] * t + p0[i]);
      }
      q[3] = sense * (8 * t + 0.3 * (1 - std::cos(std::sqrt(10.0) * t)));
      qd[3] = sense * (8 + 0.3 * std::sqrt(10.0) * std::sin(std::sqrt(10.0) * t));
      qdd[3] = sense * 3 * std::cos(std::sqrt(10.0) * t);
    };
    mo.loads = [&](double t) {
      BladeMoments<double> L;
      for (int j = 0; j < r.blades(); ++j) L[j] = 0.3 * std::sin(2 * kPi * t + j);
      return L;
    };
    worst = std::max(worst, power_balance(Lagrangian(r.p, Closure::exact, Coords::pose), mo, 20, 1.0, 3e-8, 1e-7));
  }
  RecordProperty("power_balance_worst_W", std::to_string(worst));
  std::cout << "[power] every mechanism: worst |P - dE/dt| " << worst << " W\n";
}

// ---------------------------------------------------------- structure

TEST(Dynamics, FourServosBalanceThePoseWithTheLeastNorm) {
  // docs/model.md section 5.4: with 4 servos every tau with J^T tau = -Q_x balances; the one
  // reported is the least-norm, which lies in the range of J, i.e. is
  // orthogonal to the null space of J^T (a 1-D space here). Checked for the
  // total and for every part, with J from servo_jacobian at the solved pose:
  // |J^T tau + Q_x| <= 1e-12 of |Q_x| and |tau . z| <= 1e-12 |tau| (z the unit
  // null vector of J^T). And any other balancing tau (tau + s z) has a larger norm.
  int mechanisms = 0;
  for (const Rig& r : rigs()) {
    if (r.n() != 4) continue;
    ++mechanisms;
    SCOPED_TRACE(r.name);
    const Lagrangian lag(r.p, Closure::exact, Coords::pose);
    test::Sweep sw(71);
    for (int n = 0; n < 30; ++n) {
      RandomState st;
      if (!random_state(lag, sw, n % 2 == 1, st)) continue;
      BladeMoments<double> L;
      for (int k = 0; k < r.blades(); ++k) L[k] = sw.uniform(-0.6, 0.6);
      InverseDynamics<double> res;
      ASSERT_TRUE(inverse_dynamics(r.m, st.s, L, Closure::exact, res).ok()) << sw.note(n);
      ServoAngles<double> phi;
      phi.phi = st.s.phi;
      ServoJacobian<double> J;
      ASSERT_TRUE(servo_jacobian(r.m, res.motion.pose, phi, J).ok());
      const Eigen::Matrix<double, 3, 4> Jt = J.transpose();
      Eigen::FullPivLU<Eigen::Matrix<double, 3, 4>> lu(Jt);
      ASSERT_EQ(lu.kernel().cols(), 1);
      const Eigen::Vector4d z = lu.kernel().col(0).normalized();
      EXPECT_LE((Jt * z).norm(), 1e-12 * Jt.norm());
      auto check = [&](const Torques<double>& t, const char* what) {
        const double qn = t.pose_force.norm(), tn = t.tau.norm();
        if (qn == 0) {
          EXPECT_EQ(tn, 0.0) << what;
          return;
        }
        EXPECT_LE((Jt * t.tau + t.pose_force).norm(), 1e-12 * qn) << what << " " << sw.note(n);
        EXPECT_LE(std::abs(t.tau.dot(z)), 1e-12 * tn) << what << " " << sw.note(n);
        EXPECT_GT((t.tau + 1e-3 * tn * z).norm(), tn) << what;
        EXPECT_GT((t.tau - 1e-3 * tn * z).norm(), tn) << what;
      };
      check(res.total, "total");
      for (int p = 0; p < kPartCount; ++p) check(res.part(Part(p)), to_string(Part(p)));
      // The motion is consistent: the servo angles bind by rounding only.
      EXPECT_LE(res.motion.binding, 1e-13);
    }
  }
  EXPECT_GE(mechanisms, 3);
}

TEST(Dynamics, FourServoTorquesAreTheLeastNormOnesAtRest) {
  // The minimal case of FourServosBalanceThePoseWithTheLeastNorm's failure:
  // h4-90 at rest at the pose (2 mm, 0.1, -0.05), gravity alone. docs/model.md
  // eq. 5.4 and dynamics.hpp: tau = -J (J^T J)^-1 Q_x, the least sum of squares. The
  // core's tau balances (J^T tau = -Q_x to 2e-18) but is not that one: it is
  // (4.249, 4.343, 4.364, 4.069) mN m against the least-norm (4.171, 4.264,
  // 4.443, 4.145) mN m, 1.8 % apart. (dynamics.cpp, actuator_map, takes
  // A = diag(delta) Minv^T with Minv the least-squares map of
  // pose_accelerations, whose rows are weighted by 1 / l_i, where J's are
  // weighted by 1 / delta_i.)
  Params p;
  ASSERT_TRUE(mechanism_template("h4-90", p));
  const Model<double> m(p);
  const PlatePose<double> x{0.002, 0.1, -0.05};
  ServoAngles<double> phi;
  ASSERT_TRUE(servo_angles(m, x, phi).ok());
  MechanismState<double> s;
  s.phi = phi.phi;
  InverseDynamics<double> r;
  ASSERT_TRUE(inverse_dynamics(m, s, BladeMoments<double>{}, Closure::exact, r).ok());
  ServoJacobian<double> J;
  ASSERT_TRUE(servo_jacobian(m, r.motion.pose, phi, J).ok());
  const Eigen::Matrix<double, 3, 4> Jt = J.transpose();
  EXPECT_LE((Jt * r.total.tau + r.total.pose_force).norm(), 1e-12 * r.total.pose_force.norm());
  const Eigen::Vector4d least = -J * (Jt * J).inverse() * r.total.pose_force;
  EXPECT_LE((r.total.tau - least).norm(), 1e-12 * least.norm())
      << "tau " << r.total.tau.transpose() << "\nleast-norm " << least.transpose();
}

TEST(Dynamics, PartsSumToTotal) {
  for (const Rig& r : rigs()) {
    SCOPED_TRACE(r.name);
    const Params P = r.table1() ? heavy_params() : r.p;
    const Lagrangian lag(P, Closure::exact, Coords::pose);
    test::Sweep sw(11);
    for (int n = 0; n < (r.table1() ? 200 : 20); ++n) {
      RandomState st;
      if (!random_state(lag, sw, n % 2 == 1, st)) continue;
      BladeMoments<double> L;
      for (int k = 0; k < r.blades(); ++k) L[k] = sw.uniform(-0.3, 0.3);
      InverseDynamics<double> res;
      ASSERT_TRUE(inverse_dynamics(lag.m, st.s, L, Closure::exact, res)) << sw.note(n);
      Torques<double> sum;
      for (int p = 0; p < kPartCount; ++p) sum += res.part(Part(p));
      const double sc = res.total.tau.cwiseAbs().maxCoeff() + std::abs(res.total.tau_t);
      EXPECT_LT((sum.tau - res.total.tau).cwiseAbs().maxCoeff(), 1e-14 + 1e-13 * sc) << sw.note(n);
      EXPECT_NEAR(sum.tau_t, res.total.tau_t, 1e-14 + 1e-13 * sc) << sw.note(n);
      EXPECT_LT((sum.pose_force - res.total.pose_force).cwiseAbs().maxCoeff(),
                1e-13 * (1 + res.total.pose_force.cwiseAbs().maxCoeff()))
          << sw.note(n);
      // Fig. 10 = complete minus simplified; simplified = blade loads only.
      EXPECT_LT((res.without_loads().tau + res.simplified().tau - res.total.tau).cwiseAbs().maxCoeff(), 1e-14 + 1e-13 * sc);
      // The blade loads have no gravity part; unused servos carry nothing.
      EXPECT_TRUE(res.gravity[int(Part::loads)].tau.isZero());
      for (int i = r.n(); i < kMaxServos; ++i) EXPECT_EQ(res.total.tau[i], 0.0);
    }
  }
}

TEST(Dynamics, InverseTorquesAreTheTotal) {
  // inverse_torques sums every part's generalised forces per coordinate and
  // maps them once; inverse_dynamics maps each part and sums the parts (its
  // total is checked against the independent Lagrangian above). Both orders
  // of summation give the same torques to rounding: 1e-13 of the torque
  // scale in double (measured worst printed), 1e-5 in float against the
  // float split (both round the same sums differently). Every rig, both
  // senses, with and without a tracking seed, the paper closure where the
  // mechanism has it.
  double worst = 0, worst_f = 0;
  int compared = 0;
  for (const Rig& r : rigs()) {
    SCOPED_TRACE(r.name);
    const Params P = r.table1() ? heavy_params() : r.p;
    const Lagrangian lag(P, Closure::exact, Coords::pose);
    const Model<float> mf(P);
    test::Sweep sw(23);
    for (int n = 0; n < (r.table1() ? 60 : 12); ++n) {
      RandomState st;
      if (!random_state(lag, sw, n % 2 == 1, st)) continue;
      BladeMoments<double> L;
      for (int k = 0; k < r.blades(); ++k) L[k] = sw.uniform(-0.3, 0.3);
      for (const Closure c : {Closure::exact, Closure::paper}) {
        if (c == Closure::paper && !lag.m.rotor.paper_topology) continue;
        // The seed: the solved pose itself, a millisecond's worth away.
        TrackingSeed<double> seed;
        InverseDynamics<double> full;
        const Status<double> sf = inverse_dynamics(lag.m, st.s, L, c, full);
        ASSERT_TRUE(sf) << sw.note(n);
        seed.pose = full.motion.pose;
        seed.pose.alpha += 1e-3;
        seed.guess = seed.pose;
        seed.phi.phi = st.s.phi;
        for (const TrackingSeed<double>* sd : {(const TrackingSeed<double>*)nullptr, (const TrackingSeed<double>*)&seed}) {
          InverseDynamics<double> split;
          Torques<double> t;
          const Status<double> a = inverse_dynamics(lag.m, st.s, L, c, split, sd);
          const Status<double> b = inverse_torques(lag.m, st.s, L, c, t, sd);
          ASSERT_EQ(a.error, b.error) << sw.note(n);
          ASSERT_TRUE(b) << sw.note(n);
          const double sc = split.total.tau.cwiseAbs().maxCoeff() + std::abs(split.total.tau_t);
          const double e = std::max({(t.tau - split.total.tau).cwiseAbs().maxCoeff(),
                                     std::abs(t.tau_t - split.total.tau_t)}) / sc;
          worst = std::max(worst, e);
          EXPECT_LT(e, 1e-13) << sw.note(n);
          EXPECT_LT((t.pose_force - split.total.pose_force).cwiseAbs().maxCoeff(),
                    1e-13 * split.total.pose_force.cwiseAbs().maxCoeff()) << sw.note(n);
          for (int i = r.n(); i < kMaxServos; ++i) EXPECT_EQ(t.tau[i], 0.0);
          ++compared;
        }
        // Float: the torques-only path against the float split.
        MechanismState<float> s32;
        s32.phi = st.s.phi.cast<float>(), s32.phi_dot = st.s.phi_dot.cast<float>();
        s32.phi_ddot = st.s.phi_ddot.cast<float>();
        s32.azimuth = float(st.s.azimuth), s32.azimuth_rate = float(st.s.azimuth_rate);
        s32.azimuth_accel = float(st.s.azimuth_accel);
        const BladeMoments<float> Lf{L.moment.cast<float>()};
        InverseDynamics<float> split_f;
        Torques<float> tf;
        const Status<float> af = inverse_dynamics(mf, s32, Lf, c, split_f);
        const Status<float> bf = inverse_torques(mf, s32, Lf, c, tf);
        ASSERT_EQ(af.error, bf.error) << sw.note(n);
        if (!bf) continue;
        const double scf = split_f.total.tau.cwiseAbs().maxCoeff() + std::abs(split_f.total.tau_t);
        const double ef = std::max((tf.tau - split_f.total.tau).cast<double>().cwiseAbs().maxCoeff(),
                                   double(std::abs(tf.tau_t - split_f.total.tau_t))) / scf;
        worst_f = std::max(worst_f, ef);
        EXPECT_LT(ef, 1e-5) << sw.note(n);
      }
    }
  }
  std::cout << "[ measured ] inverse_torques vs inverse_dynamics' total: worst " << worst << " (double), " << worst_f
            << " (float) of the torque scale, " << compared << " double comparisons\n";
  EXPECT_GE(compared, 200);
}

TEST(Dynamics, InverseTorquesFailAsInverseDynamics) {
  // The same statuses (cause, index, amount) on failing inputs of
  // ErrorsAreStatusesNotNaN, an overflowing rate and a model without masses.
  Params h4;
  ASSERT_TRUE(mechanism_template("h4-90", h4));
  Params nomass;
  nomass.has_mass_data = false;
  int cases = 0;
  for (const Model<double>& m : {Model<double>(), Model<double>(h4), Model<double>(nomass)}) {
    const int n = m.servo_count;
    MechanismState<double> st;
    st.phi = m.phi_ref.phi;
    auto same = [&](const MechanismState<double>& s, const BladeMoments<double>& L, const TrackingSeed<double>* seed) {
      SCOPED_TRACE(cases);
      InverseDynamics<double> r;
      Torques<double> t;
      t.tau_t = 7;  // untouched on failure
      const Status<double> a = inverse_dynamics(m, s, L, Closure::exact, r, seed);
      const Status<double> b = inverse_torques(m, s, L, Closure::exact, t, seed);
      EXPECT_FALSE(b) << int(b.error);
      EXPECT_EQ(a.error, b.error);
      EXPECT_EQ(a.index, b.index);
      EXPECT_EQ(a.amount, b.amount);
      EXPECT_EQ(t.tau_t, 7.0);
      ++cases;
    };
    MechanismState<double> s = st;
    s.phi_dot[2] = NAN;
    same(s, {}, nullptr);
    s = st, s.phi[n - 1] = INFINITY;
    same(s, {}, nullptr);
    s = st, s.azimuth_accel = NAN;
    same(s, {}, nullptr);
    BladeMoments<double> L;
    L[1] = INFINITY;
    same(st, L, nullptr);
    TrackingSeed<double> seed{PlatePose<double>{NAN, 0, 0}, ServoAngles<double>{}, PlatePose<double>{}};
    same(st, {}, &seed);
    // Finite rates whose motion overflows.
    s = st, s.phi_dot[0] = 1e200;
    same(s, {}, nullptr);
  }
  Params bad;
  bad.servo[0].rod = 0.2;
  Torques<double> t;
  EXPECT_EQ(inverse_torques(Model<double>(bad), MechanismState<double>{}, BladeMoments<double>{}, Closure::exact, t).error,
            Error::invalid_model);
  EXPECT_EQ(cases, 18);
}

TEST(Dynamics, BladeMassMovesOnlyTheShaftTorque) {
  // The blade's CoM on the feathering axis moves only the shaft torque: Table 1
  // (u = e_z, CoM at (0, 0, c_b)), as docs/model.md section 5.5 implies; and on any mechanism
  // whose blade CoM lies on its feathering axis.
  for (const Rig& r : rigs()) {
    SCOPED_TRACE(r.name);
    Params a = r.p, b = r.p;
    const Vec3<double> u = r.p.rotor.blade.feathering_axis.normalized();
    a.rotor.blade.blade_com = 0.3 * u;
    b.rotor.blade.blade_com = 0.3 * u;
    a.rotor.blade.blade_mass = 0;
    b.rotor.blade.blade_mass = 0.2;
    const Lagrangian la(a, Closure::exact, Coords::pose), lb(b, Closure::exact, Coords::pose);
    test::Sweep sw(12);
    for (int n = 0; n < (r.table1() ? 100 : 10); ++n) {
      RandomState st;
      if (!random_state(la, sw, n % 2 == 1, st)) continue;
      InverseDynamics<double> ra, rb;
      ASSERT_TRUE(inverse_dynamics(la.m, st.s, BladeMoments<double>{}, Closure::exact, ra));
      ASSERT_TRUE(inverse_dynamics(lb.m, st.s, BladeMoments<double>{}, Closure::exact, rb));
      EXPECT_LT((ra.total.tau - rb.total.tau).cwiseAbs().maxCoeff(), 1e-13 * (1 + ra.total.tau.cwiseAbs().maxCoeff()))
          << sw.note(n);
      if (st.s.azimuth_accel != 0) {
        EXPECT_GT(std::abs(ra.total.tau_t - rb.total.tau_t), 1e-6) << sw.note(n);
      }
    }
  }
}

TEST(Dynamics, WithoutMassesOnlyLoadsRemain) {
  for (const Rig& r : rigs()) {
    SCOPED_TRACE(r.name);
    Params p = r.p;
    for (int i = 0; i < kMaxServos; ++i) {
      p.servo[i].mass = p.servo[i].inertia = p.servo[i].rod_mass = 0;
      p.servo[i].com.setZero();
    }
    p.plate.mass = 0, p.plate.inertia.setZero();
    p.rotor.ring_mass = 0, p.rotor.ring_inertia.setZero();
    BladeDescription<double>& b = p.rotor.blade;
    b.link_mass = b.grip_mass = b.blade_mass = 0;
    b.grip_inertia.setZero(), b.blade_inertia.setZero();
    const Lagrangian lag(p, Closure::exact, Coords::pose);
    ASSERT_TRUE(lag.m.valid);
    test::Sweep sw(13);
    for (int n = 0; n < (r.table1() ? 50 : 8); ++n) {
      RandomState st;
      if (!random_state(lag, sw, n % 2 == 1, st)) continue;
      BladeMoments<double> L;
      for (int k = 0; k < r.blades(); ++k) L[k] = sw.uniform(-0.3, 0.3);
      InverseDynamics<double> res;
      ASSERT_TRUE(inverse_dynamics(lag.m, st.s, L, Closure::exact, res));
      EXPECT_LT((res.total.tau - res.simplified().tau).cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_TRUE(res.without_loads().tau.isZero(1e-15));
    }
  }
}

// Along the paper's example: exact vs paper torques (reported, bounded loosely).
TEST(Dynamics, PaperVsExactAlongPaperExample) {
  const Model<double> m;
  const Motion mo = paper_motion();
  PlatePose<double> pe, pp;
  ServoAngles<double> prev;
  double worst = 0, largest = 0;
  for (int k = 0; k < test::kPaperSamples; k += 5) {
    const double t = k * test::kPaperStep;
    V4 q, qd, qdd;
    mo.q(t, q, qd, qdd);
    MechanismState<double> st;
    st.phi.head<3>() = q.head<3>();
    st.phi_dot.head<3>() = qd.head<3>();
    st.phi_ddot.head<3>() = qdd.head<3>();
    st.azimuth = q[3], st.azimuth_rate = qd[3], st.azimuth_accel = qdd[3];
    InverseDynamics<double> re, rp;
    const TrackingSeed<double> se{pe, prev, pe}, sp{pp, prev, pp};
    ASSERT_TRUE(inverse_dynamics(m, st, mo.loads(t), Closure::exact, re, k ? &se : nullptr));
    ASSERT_TRUE(inverse_dynamics(m, st, mo.loads(t), Closure::paper, rp, k ? &sp : nullptr));
    pe = re.motion.pose;
    pp = rp.motion.pose;
    prev.phi = st.phi;
    worst = std::max(worst, (re.total.tau - rp.total.tau).cwiseAbs().maxCoeff());
    largest = std::max(largest, re.total.tau.cwiseAbs().maxCoeff());
  }
  std::cout << "[paper-vs-exact] worst |tau_exact - tau_paper| " << worst << " N m of largest |tau| " << largest
            << " N m\n";
  EXPECT_GT(worst, 0.0);
  EXPECT_LT(worst, 0.1 * largest);
}

TEST(Dynamics, TrackingSeedGivesTheSameAnswerAsContinuation) {
  // With a seed (the previous sample of a time series) or without (the
  // continuation from the design pose), the same state gives the same
  // torques (1e-12 relative); a guess in another assembly mode is caught.
  for (const Rig& r : rigs()) {
    if (r.n() != 3) continue;
    SCOPED_TRACE(r.name);
    const Lagrangian lag(r.p, Closure::exact, Coords::servos);
    test::Sweep sw(14);
    for (int n = 0; n < 10; ++n) {
      RandomState st;
      if (!random_state(lag, sw, n % 2 == 1, st)) continue;
      InverseDynamics<double> a, b;
      if (!inverse_dynamics(r.m, st.s, BladeMoments<double>{}, Closure::exact, a)) continue;
      // The previous sample 1 ms earlier, and a guess from another mode.
      ServoAngles<double> prev;
      prev.phi = st.s.phi - 1e-3 * st.s.phi_dot;
      PlatePose<double> xp;
      ASSERT_TRUE(direct_kinematics(r.m, prev, xp).ok());
      AssemblyModes<double> am;
      ASSERT_TRUE(assembly_modes(r.m, prev, am).ok());
      const PlatePose<double> wrong = am.count > 1 ? am.mode[1] : xp;
      const TrackingSeed<double> seed{xp, prev, wrong};
      ASSERT_TRUE(inverse_dynamics(r.m, st.s, BladeMoments<double>{}, Closure::exact, b, &seed).ok()) << sw.note(n);
      const double sc = a.total.tau.cwiseAbs().maxCoeff();
      EXPECT_LE((a.total.tau - b.total.tau).cwiseAbs().maxCoeff(), 1e-12 * sc) << sw.note(n);
      EXPECT_NEAR(a.motion.pose.alpha, b.motion.pose.alpha, 1e-12);
    }
  }
}

// ---------------------------------------------------------- real-time rules

TEST(Dynamics, NoHeapAllocation) {
  // inverse_dynamics and dependent_motion in double and float on every
  // mechanism, with and without a tracking seed, both closures where they apply.
  for (const Rig& r : rigs()) {
    SCOPED_TRACE(r.name);
    const Params P = r.table1() ? heavy_params() : r.p;
    const Lagrangian lag(P, Closure::exact, Coords::pose);
    const Model<float> mf(P);
    test::Sweep sw(14);
    RandomState st;
    while (!random_state(lag, sw, true, st)) {
    }
    MechanismState<float> sf;
    sf.phi = st.s.phi.cast<float>();
    sf.phi_dot = st.s.phi_dot.cast<float>();
    sf.phi_ddot = st.s.phi_ddot.cast<float>();
    sf.azimuth = float(st.s.azimuth), sf.azimuth_rate = float(st.s.azimuth_rate), sf.azimuth_accel = float(st.s.azimuth_accel);
    BladeMoments<double> L;
    L.moment.setConstant(0.1);
    BladeMoments<float> Lf;
    Lf.moment.setConstant(0.1f);
    InverseDynamics<double> rd;
    InverseDynamics<float> rf;
    DependentMotion<double> dd;
    DependentMotion<float> df;
    ASSERT_TRUE(inverse_dynamics(lag.m, st.s, L, Closure::exact, rd));
    const TrackingSeed<double> seed{rd.motion.pose, ServoAngles<double>{st.s.phi}, rd.motion.pose};
    const TrackingSeed<float> seedf{PlatePose<float>{float(rd.motion.pose.h), float(rd.motion.pose.alpha),
                                                     float(rd.motion.pose.beta)},
                                    ServoAngles<float>{sf.phi}, PlatePose<float>{}};
    bool ok = true;
    std::size_t count;
    {
      test::NoAllocScope guard;
      for (Closure v : {Closure::exact, Closure::paper}) {
        if (v == Closure::paper && !lag.m.rotor.paper_topology) continue;
        ok &= bool(inverse_dynamics(lag.m, st.s, L, v, rd));
        ok &= bool(inverse_dynamics(lag.m, st.s, L, v, rd, &seed));
        ok &= bool(inverse_dynamics(mf, sf, Lf, v, rf));
        ok &= bool(inverse_dynamics(mf, sf, Lf, v, rf, &seedf));
        ok &= bool(dependent_motion(lag.m, st.s, v, dd));
        ok &= bool(dependent_motion(mf, sf, v, df));
      }
      count = guard.count();
    }
    EXPECT_TRUE(ok);
    EXPECT_EQ(count, 0u);
  }
}

TEST(Dynamics, FloatAgreesWithDouble) {
  // Float carries ~7 digits; the dependent motion amplifies input rounding
  // through J^-1 and the bias terms: 1e-5 of the torque scale on Table 1
  // (200 states; measured 4.6e-7), 3e-4 on the other mechanisms (20 states
  // each; measured up to 4.8e-5 on the random ones, 1.2e-5 on h4-90).
  for (const Rig& r : rigs()) {
    SCOPED_TRACE(r.name);
    const Lagrangian lag(r.p, Closure::exact, r.n() == 3 ? Coords::servos : Coords::pose);
    const Model<float> mf(r.p);
    test::Sweep sw(15);
    double worst = 0;
    int used = 0;
    const int tries = r.table1() ? 200 : 20;
    for (int n = 0; n < tries; ++n) {
      RandomState st;
      if (!random_state(lag, sw, n % 2 == 1, st)) continue;
      MechanismState<float> sf;
      sf.phi = st.s.phi.cast<float>();
      sf.phi_dot = st.s.phi_dot.cast<float>();
      sf.phi_ddot = st.s.phi_ddot.cast<float>();
      sf.azimuth = float(st.s.azimuth), sf.azimuth_rate = float(st.s.azimuth_rate);
      sf.azimuth_accel = float(st.s.azimuth_accel);
      BladeMoments<double> L;
      for (int k = 0; k < r.blades(); ++k) L[k] = k % 2 ? -0.3 : 0.3;
      const BladeMoments<float> Lf{L.moment.cast<float>()};
      InverseDynamics<double> rd;
      InverseDynamics<float> rf;
      if (!inverse_dynamics(lag.m, st.s, L, Closure::exact, rd)) continue;
      ASSERT_TRUE(inverse_dynamics(mf, sf, Lf, Closure::exact, rf)) << sw.note(n);
      const double scale = rd.total.tau.cwiseAbs().maxCoeff();
      const double e = (rd.total.tau - rf.total.tau.cast<double>()).cwiseAbs().maxCoeff() / scale;
      worst = std::max(worst, e);
      ++used;
      EXPECT_LT(e, r.table1() ? 1e-5 : 3e-4) << sw.note(n);
    }
    std::cout << "[ measured ] " << r.name << ": float vs double torques, worst " << worst << " of the scale ("
              << used << " of " << tries << " states)\n";
    // Every state drawn is compared: none is dropped by random_state or by the
    // double inverse dynamics (measured: 200 of 200 on Table 1, 20 of 20 on
    // each other mechanism), so the sweep cannot pass by comparing nothing.
    EXPECT_EQ(used, tries) << "states compared";
  }
}

TEST(Dynamics, ErrorsAreStatusesNotNaN) {
  // Inputs: phi 1..n, azimuth n+1, phi_dot n+2.., azimuth rate 2n+2, phi_ddot
  // 2n+3.., azimuth acceleration 3n+3, the seed 3n+4, the loads 3n+5 + k.
  Params h4;
  ASSERT_TRUE(mechanism_template("h4-90", h4));
  for (const Model<double>& m : {Model<double>(), Model<double>(h4)}) {
    const int n = m.servo_count;
    MechanismState<double> st;
    st.phi = m.phi_ref.phi;
    InverseDynamics<double> r;
    auto index = [&](const MechanismState<double>& s, const BladeMoments<double>& L) {
      const Status<double> x = inverse_dynamics(m, s, L, Closure::exact, r);
      EXPECT_EQ(x.error, Error::non_finite_input);
      return int(x.index);
    };
    MechanismState<double> s = st;
    s.phi_dot[2] = NAN;
    EXPECT_EQ(index(s, {}), 1 + (n + 1) + 2);
    s = st, s.phi[n - 1] = INFINITY;
    EXPECT_EQ(index(s, {}), n);
    s = st, s.azimuth = NAN;
    EXPECT_EQ(index(s, {}), n + 1);
    s = st, s.azimuth_rate = -INFINITY;
    EXPECT_EQ(index(s, {}), 2 * n + 2);
    s = st, s.phi_ddot[0] = NAN;
    EXPECT_EQ(index(s, {}), 2 * n + 3);
    s = st, s.azimuth_accel = NAN;
    EXPECT_EQ(index(s, {}), 3 * n + 3);
    BladeMoments<double> L;
    L[1] = INFINITY;
    EXPECT_EQ(index(st, L), 3 * n + 5 + 1);
    // A non-finite seed is refused, not iterated on.
    TrackingSeed<double> seed{PlatePose<double>{NAN, 0, 0}, ServoAngles<double>{}, PlatePose<double>{}};
    const Status<double> x = inverse_dynamics(m, st, BladeMoments<double>{}, Closure::exact, r, &seed);
    EXPECT_EQ(x.error, Error::non_finite_input);
    EXPECT_EQ(x.index, 3 * n + 4);
  }
  Params bad;
  bad.servo[0].rod = 0.2;
  InverseDynamics<double> r;
  EXPECT_EQ(inverse_dynamics(Model<double>(bad), MechanismState<double>{}, BladeMoments<double>{}, Closure::exact, r).error,
            Error::invalid_model);
}

}  // namespace swashplate
