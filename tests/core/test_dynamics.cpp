// Inverse dynamics against references that do not share its formulas:
// statics vs the potential-energy gradient, an independent Lagrangian inverse
// dynamics from finite differences of the bodies' positions, and the power
// balance along the paper's motion. Body positions come from
// tests/support/bodies.hpp (MODEL.md written again, no library Jacobians).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "support/alloc_counter.hpp"
#include "support/bodies.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/analysis/scenario.hpp"

namespace swashplate {
namespace {

using test::BodyPose;
using test::Configuration;
using test::M3;
using test::M4;
using test::V3;
using test::V4;

// Table 1 with every optional mass switched on, so each term is exercised.
Params heavy_params() {
  Params p = Params::table1();
  p.mass.lower_rod_mass = 4e-3;
  p.mass.upper_rod_mass = 3e-3;
  p.mass.blade_mass = 0.12;
  p.mass.blade_com_z = 0.25;
  return p;
}


// Step of the nested fourth-order differences: truncation (~h^4) and rounding
// (~eps_position / h^2) balance near 1.5e-3 rad (measured: the error falls by
// 16 per halving above 2e-3 and grows by 4 per halving below 1e-3).
constexpr double kStep = 1.5e-3;

struct Lagrangian {
  Params P;
  Model<double> m;
  Variant v;
  explicit Lagrangian(const Params& p, Variant var = Variant::exact) : P(p), m(p), v(var) {}

  bool config(const V4& q, const PlatePose<double>& seed, Configuration& c) const {
    return test::configure(P, m, v, q, seed, c);
  }

  // Potential energy V = sum m g y_cm (rods: midpoint).
  double potential(const Configuration& c) const {
    double V = 0;
    for (const BodyPose& b : c.bodies) V += b.mass * P.gravity * (b.rod ? (b.p[1] + b.s[1]) / 2 : b.p[1]);
    return V;
  }

  // Body Jacobians by fourth-order differences of positions and orientations.
  struct Jac {
    Eigen::Matrix<double, 3, 4> Jp = Eigen::Matrix<double, 3, 4>::Zero();  // CoM (or end p)
    Eigen::Matrix<double, 3, 4> Js = Eigen::Matrix<double, 3, 4>::Zero();  // end s (rods)
    Eigen::Matrix<double, 3, 4> Jw = Eigen::Matrix<double, 3, 4>::Zero();  // angular velocity
  };
  bool jacobians(const V4& q, const PlatePose<double>& seed, std::vector<Jac>& J, Configuration& c0) const {
    if (!config(q, seed, c0)) return false;
    const double h = kStep;
    J.assign(c0.bodies.size(), Jac{});
    for (int k = 0; k < 4; ++k) {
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
    M4 M = M4::Zero();
    for (size_t b = 0; b < c.bodies.size(); ++b) {
      const BodyPose& B = c.bodies[b];
      if (B.rod) {
        // T = m/2 |v_mid|^2 + m/24 |v_p - v_s|^2 (uniform slender bar).
        const auto Jm = ((J[b].Jp + J[b].Js) / 2).eval();
        const auto Jd = (J[b].Jp - J[b].Js).eval();
        M += B.mass * (Jm.transpose() * Jm + Jd.transpose() * Jd / 12);
      } else {
        const M3 I = B.R * B.inertia.asDiagonal() * B.R.transpose();
        M += B.mass * J[b].Jp.transpose() * J[b].Jp + J[b].Jw.transpose() * I * J[b].Jw;
      }
    }
    return M;
  }

  // Generalized forces needed: M qdd + M_dot qd - 1/2 grad(qd^T M qd) + grad V - Q_loads.
  bool torques(const MechanismState<double>& s, const BladeMoments<double>& L, V4& tau,
               PlatePose<double>& pose) const {
    Configuration c0;
    if (!config(s.q, pose, c0)) return false;
    pose = c0.pose;
    const double h = kStep;
    const M4 M = mass_matrix(s.q, pose);
    const M4 Md = test::d4([&](double e) { return mass_matrix(s.q + e * s.qd, pose); }, h);
    V4 grad_T, grad_V, Qb;
    for (int i = 0; i < 4; ++i) {
      const V4 ei = V4::Unit(i);
      grad_T[i] = test::d4(
          [&](double e) {
            return Eigen::Matrix<double, 1, 1>(s.qd.dot(mass_matrix(s.q + e * ei, pose) * s.qd));
          },
          h)(0);
      auto cfg = [&](double e) {
        Configuration c;
        config(s.q + e * ei, pose, c);
        return c;
      };
      grad_V[i] = test::d4([&](double e) { return Eigen::Matrix<double, 1, 1>(potential(cfg(e))); }, h)(0);
      const Eigen::Vector2d dth = test::d4(
          [&](double e) {
            const Configuration c = cfg(e);
            return Eigen::Vector2d(c.pitch.b1, c.pitch.b2);
          },
          h);
      Qb[i] = L.b1 * dth[0] + L.b2 * dth[1];
    }
    tau = M * s.qdd + Md * s.qd - grad_T / 2 + grad_V - Qb;
    return tau.allFinite();
  }
};

MechanismState<double> random_state(test::Sweep& s) {
  MechanismState<double> st;
  for (int i = 0; i < 3; ++i) {
    st.q[i] = s.uniform(-0.3, 0.3);
    st.qd[i] = s.uniform(-6, 6);
    st.qdd[i] = s.uniform(-80, 80);
  }
  st.q[3] = s.uniform(0, 2 * M_PI);
  st.qd[3] = s.uniform(10, 20);
  st.qdd[3] = s.uniform(-20, 20);
  return st;
}

V4 ours(const InverseDynamics<double>& r) { return V4(r.total.tau[0], r.total.tau[1], r.total.tau[2], r.total.tau_t); }

// -------------------------------------------------------------------- statics
// At rest without blade moments, tau = dV/dphi and tau_t = dV/dtheta_t, V from
// body CoM heights alone (virtual work of gravity).
TEST(Dynamics, StaticsEqualPotentialGradient) {
  for (const Params& P : {Params::table1(), heavy_params()}) {
    const Lagrangian lag(P);
    test::Sweep sw(20261212);
    for (int n = 0; n < 40; ++n) {
      MechanismState<double> st = random_state(sw);
      st.qd.setZero();
      st.qdd.setZero();
      InverseDynamics<double> r;
      ASSERT_TRUE(inverse_dynamics(lag.m, st, BladeMoments<double>{}, Variant::exact, r)) << sw.note(n);
      V4 grad;
      for (int i = 0; i < 4; ++i) {
        grad[i] = test::d4(
            [&](double e) {
              Configuration c;
              EXPECT_TRUE(lag.config(st.q + e * V4::Unit(i), r.motion.pose, c));
              return Eigen::Matrix<double, 1, 1>(lag.potential(c));
            },
            1e-3)(0);
      }
      // 4th-order differences with h = 1e-3 rad: truncation ~1e-13 N m.
      EXPECT_LT((ours(r) - grad).cwiseAbs().maxCoeff(), 1e-11) << sw.note(n) << "\nours " << ours(r).transpose()
                                                                << "\ngrad " << grad.transpose();
    }
  }
}

// The MODEL.md check: gravity alone needs about 0.010 N m per actuator at phi = 0.
TEST(Dynamics, ReferenceGravityTorque) {
  const Model<double> m;
  InverseDynamics<double> r;
  ASSERT_TRUE(inverse_dynamics(m, MechanismState<double>{}, BladeMoments<double>{}, Variant::exact, r));
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(r.total.tau[i], 0.0095);
    EXPECT_LT(r.total.tau[i], 0.0105);
  }
  EXPECT_NEAR(r.total.tau_t, 0.0, 1e-15);
}

// ------------------------------------------------------------- Lagrangian
// Independent inverse dynamics: mass matrix and Coriolis terms from nested
// fourth-order differences of body positions, gravity from the potential,
// loads from d theta_b / dq. The bound is the differences' floor (relative to
// the largest torque): measured 6e-9 with Table 1 data and 1.1e-8 with a
// heavy blade far out (0.12 kg at 0.25 m), where grad(qd^T M qd) at 20 rad/s
// is a small difference of large terms.
void check_lagrangian(const Params& P, Variant v, std::uint64_t seed, int count, double tol) {
  const Lagrangian lag(P, v);
  test::Sweep sw(seed);
  double worst = 0;
  for (int n = 0; n < count; ++n) {
    const MechanismState<double> st = random_state(sw);
    const BladeMoments<double> L{sw.uniform(-0.6, 0.6), sw.uniform(-0.6, 0.6)};
    InverseDynamics<double> r;
    ASSERT_TRUE(inverse_dynamics(lag.m, st, L, v, r)) << sw.note(n);
    PlatePose<double> pose = r.motion.pose;
    V4 ref;
    ASSERT_TRUE(lag.torques(st, L, ref, pose)) << sw.note(n);
    const double scale = ref.cwiseAbs().maxCoeff() + 1e-3;
    const double err = (ours(r) - ref).cwiseAbs().maxCoeff() / scale;
    worst = std::max(worst, err);
    EXPECT_LT(err, tol) << sw.note(n) << "\nours " << ours(r).transpose() << "\nlagr " << ref.transpose();
  }
  std::cout << "[lagrangian] worst relative difference " << worst << "\n";
}

TEST(Dynamics, MatchesIndependentLagrangianTable1) { check_lagrangian(Params::table1(), Variant::exact, 7, 12, 1e-8); }
TEST(Dynamics, MatchesIndependentLagrangianWithRodsAndBlades) {
  check_lagrangian(heavy_params(), Variant::exact, 8, 12, 5e-8);
}
TEST(Dynamics, MatchesIndependentLagrangianPaperVariant) {
  // The paper variant's upper rods end on the planar point D of eq. 24, which
  // bodies.hpp does not model: compare with massless upper rods.
  Params p = heavy_params();
  p.mass.upper_rod_mass = 0;
  check_lagrangian(p, Variant::paper, 9, 12, 1e-8);
}

// ---------------------------------------------------------- power balance
// tau . phi_dot + tau_t theta_t_dot + M_b . theta_b_dot = dE/dt along the
// paper's motion, E = kinetic + potential from body velocities (fourth-order
// differences in time of body positions), dE/dt by differences of E.
TEST(Dynamics, PowerBalanceAlongPaperMotion) {
  const Params P = heavy_params();
  const Lagrangian lag(P);
  const Scenario sc = Scenario::paper();
  auto energy = [&](double t, const PlatePose<double>& seed, double& E) {
    const double h = 1e-4;
    Configuration c[5];
    const double dts[5] = {2 * h, h, 0, -h, -2 * h};
    for (int j = 0; j < 5; ++j) {
      MechanismState<double> st;
      BladeMoments<double> L;
      sample(sc, t + dts[j], st, L);
      if (!lag.config(st.q, seed, c[j])) return false;
    }
    E = lag.potential(c[2]);
    for (size_t b = 0; b < c[2].bodies.size(); ++b) {
      auto d = [&](auto get) { return ((-get(c[0]) + 8 * get(c[1]) - 8 * get(c[3]) + get(c[4])) / (12 * h)).eval(); };
      const BodyPose& B = c[2].bodies[b];
      const V3 vp = d([&](const Configuration& x) { return V3(x.bodies[b].p); });
      if (B.rod) {
        const V3 vs = d([&](const Configuration& x) { return V3(x.bodies[b].s); });
        E += B.mass / 6 * (vp.squaredNorm() + vp.dot(vs) + vs.squaredNorm());
      } else {
        const V3 w = test::vee(d([&](const Configuration& x) { return M3(x.bodies[b].R); }) * B.R.transpose());
        const V3 wb = B.R.transpose() * w;
        E += B.mass / 2 * vp.squaredNorm() + wb.dot(B.inertia.cwiseProduct(wb)) / 2;
      }
    }
    return true;
  };
  PlatePose<double> pose;
  double worst = 0, scale = 0;
  for (int n = 0; n <= 40; ++n) {
    const double t = 0.05 * n;
    MechanismState<double> st;
    BladeMoments<double> L;
    sample(sc, t, st, L);
    InverseDynamics<double> r;
    ASSERT_TRUE(inverse_dynamics(lag.m, st, L, Variant::exact, r, pose)) << "t = " << t;
    pose = r.motion.pose;
    const double power = r.total.tau.dot(st.qd.head<3>()) + r.total.tau_t * st.qd[3] +
                         L.b1 * r.motion.pitch_dot[0] + L.b2 * r.motion.pitch_dot[1];
    const double h = 1e-3;
    double E[4];
    const double dts[4] = {2 * h, h, -h, -2 * h};
    for (int j = 0; j < 4; ++j) ASSERT_TRUE(energy(t + dts[j], pose, E[j]));
    const double dEdt = (-E[0] + 8 * E[1] - 8 * E[2] + E[3]) / (12 * h);
    worst = std::max(worst, std::abs(power - dEdt));
    scale = std::max(scale, std::abs(power));
    // Measured worst 7.5e-9 W (differences in time with h = 1e-4 s and 1e-3 s).
    EXPECT_NEAR(power, dEdt, 3e-8 + 1e-7 * std::abs(power)) << "t = " << t;
  }
  std::cout << "[power] worst |P - dE/dt| " << worst << " W, largest |P| " << scale << " W\n";
}

// ---------------------------------------------------------- structure
TEST(Dynamics, PartsSumToTotal) {
  const Model<double> m(heavy_params());
  test::Sweep sw(11);
  for (int n = 0; n < 200; ++n) {
    const MechanismState<double> st = random_state(sw);
    InverseDynamics<double> r;
    ASSERT_TRUE(inverse_dynamics(m, st, BladeMoments<double>{0.2, -0.1}, Variant::exact, r)) << sw.note(n);
    Torques<double> sum;
    for (int p = 0; p < kPartCount; ++p) sum += r.part(Part(p));
    EXPECT_LT((sum.tau - r.total.tau).cwiseAbs().maxCoeff(), 1e-14) << sw.note(n);
    EXPECT_NEAR(sum.tau_t, r.total.tau_t, 1e-14) << sw.note(n);
    // Fig. 10 = complete minus simplified; simplified = blade loads only.
    EXPECT_LT((r.without_loads().tau + r.simplified().tau - r.total.tau).cwiseAbs().maxCoeff(), 1e-14);
    // The blade loads have no gravity part.
    EXPECT_TRUE(r.gravity[int(Part::loads)].tau.isZero());
  }
}

TEST(Dynamics, BladeMassMovesOnlyTheShaftTorque) {
  Params a = Params::table1(), b = a;
  b.mass.blade_mass = 0.2;
  b.mass.blade_com_z = 0.3;
  const Model<double> ma(a), mb(b);
  test::Sweep sw(12);
  for (int n = 0; n < 100; ++n) {
    const MechanismState<double> st = random_state(sw);
    InverseDynamics<double> ra, rb;
    ASSERT_TRUE(inverse_dynamics(ma, st, BladeMoments<double>{}, Variant::exact, ra));
    ASSERT_TRUE(inverse_dynamics(mb, st, BladeMoments<double>{}, Variant::exact, rb));
    EXPECT_LT((ra.total.tau - rb.total.tau).cwiseAbs().maxCoeff(), 1e-13) << sw.note(n);
    if (st.qdd[3] != 0) {
      EXPECT_GT(std::abs(ra.total.tau_t - rb.total.tau_t), 1e-6) << sw.note(n);
    }
  }
}

TEST(Dynamics, WithoutMassesOnlyLoadsRemain) {
  Params p = Params::table1();
  MassData zero;
  for (auto& r : zero.rocker) r = {0, 0, 0};
  zero.plate_mass = zero.ring_mass = zero.grip_mass = zero.blade_mass = 0;
  zero.plate_inertia = zero.ring_inertia = zero.grip_inertia = zero.blade_inertia = Inertia{};
  p.mass = zero;
  const Model<double> m(p);
  ASSERT_TRUE(m.valid);
  test::Sweep sw(13);
  for (int n = 0; n < 50; ++n) {
    const MechanismState<double> st = random_state(sw);
    InverseDynamics<double> r;
    ASSERT_TRUE(inverse_dynamics(m, st, BladeMoments<double>{0.3, 0.1}, Variant::exact, r));
    EXPECT_LT((r.total.tau - r.simplified().tau).cwiseAbs().maxCoeff(), 1e-15);
  }
}

// Along the paper's example: exact vs paper torques (reported, bounded loosely).
TEST(Dynamics, PaperVsExactAlongPaperExample) {
  const Model<double> m;
  const Scenario sc = Scenario::paper();
  PlatePose<double> pe, pp;
  double worst = 0, largest = 0;
  for (long k = 0; k < sc.samples(); k += 5) {
    MechanismState<double> st;
    BladeMoments<double> L;
    sample(sc, sc.time(k), st, L);
    InverseDynamics<double> re, rp;
    ASSERT_TRUE(inverse_dynamics(m, st, L, Variant::exact, re, pe));
    ASSERT_TRUE(inverse_dynamics(m, st, L, Variant::paper, rp, pp));
    pe = re.motion.pose;
    pp = rp.motion.pose;
    worst = std::max(worst, (re.total.tau - rp.total.tau).cwiseAbs().maxCoeff());
    largest = std::max(largest, re.total.tau.cwiseAbs().maxCoeff());
  }
  std::cout << "[paper-vs-exact] worst |tau_exact - tau_paper| " << worst << " N m of largest |tau| " << largest
            << " N m\n";
  EXPECT_GT(worst, 0.0);
  EXPECT_LT(worst, 0.1 * largest);
}

// ---------------------------------------------------------- real-time rules
TEST(Dynamics, NoHeapAllocation) {
  const Model<double> md(heavy_params());
  const Model<float> mf(heavy_params());
  test::Sweep sw(14);
  const MechanismState<double> st = random_state(sw);
  MechanismState<float> sf;
  sf.q = st.q.cast<float>();
  sf.qd = st.qd.cast<float>();
  sf.qdd = st.qdd.cast<float>();
  InverseDynamics<double> rd;
  InverseDynamics<float> rf;
  test::NoAllocScope guard;
  for (Variant v : {Variant::exact, Variant::paper}) {
    (void)inverse_dynamics(md, st, BladeMoments<double>{0.1, 0.2}, v, rd);
    (void)inverse_dynamics(mf, sf, BladeMoments<float>{0.1f, 0.2f}, v, rf);
  }
  EXPECT_EQ(guard.count(), 0u);
}

TEST(Dynamics, FloatAgreesWithDouble) {
  const Model<double> md;
  const Model<float> mf;
  test::Sweep sw(15);
  for (int n = 0; n < 200; ++n) {
    const MechanismState<double> st = random_state(sw);
    MechanismState<float> sf;
    sf.q = st.q.cast<float>();
    sf.qd = st.qd.cast<float>();
    sf.qdd = st.qdd.cast<float>();
    InverseDynamics<double> rd;
    InverseDynamics<float> rf;
    ASSERT_TRUE(inverse_dynamics(md, st, BladeMoments<double>{0.3, -0.3}, Variant::exact, rd));
    ASSERT_TRUE(inverse_dynamics(mf, sf, BladeMoments<float>{0.3f, -0.3f}, Variant::exact, rf));
    const double scale = rd.total.tau.cwiseAbs().maxCoeff();
    // Float carries ~7 digits; the dependent motion amplifies input rounding
    // through J_NR^-1 and the bias terms: 1e-4 of the torque scale.
    EXPECT_LT((rd.total.tau - rf.total.tau.cast<double>()).cwiseAbs().maxCoeff(), 1e-4 * scale) << sw.note(n);
  }
}

TEST(Dynamics, ErrorsAreStatusesNotNaN) {
  const Model<double> m;
  MechanismState<double> st;
  InverseDynamics<double> r;
  st.qd[2] = NAN;
  Status<double> s = inverse_dynamics(m, st, BladeMoments<double>{}, Variant::exact, r);
  EXPECT_EQ(s.error, Error::non_finite_input);
  EXPECT_EQ(s.index, 7);
  st.qd[2] = 0;
  s = inverse_dynamics(m, st, BladeMoments<double>{INFINITY, 0}, Variant::exact, r);
  EXPECT_EQ(s.error, Error::non_finite_input);
  // A seed the tracking cannot leave and servo angles no continuation reaches:
  // with a non-finite seed the call must refuse, not iterate.
  s = inverse_dynamics(m, st, BladeMoments<double>{}, Variant::exact, r, PlatePose<double>{NAN, 0, 0});
  EXPECT_EQ(s.error, Error::non_finite_input);
  Params bad = Params::table1();
  bad.geometry.l_BC = 0.05;
  s = inverse_dynamics(Model<double>(bad), MechanismState<double>{}, BladeMoments<double>{}, Variant::exact, r);
  EXPECT_EQ(s.error, Error::invalid_model);
}

}  // namespace
}  // namespace swashplate
