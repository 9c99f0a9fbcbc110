// The Simbody reference (swashplate_reference, issue 4) against itself and
// against the project:
//  (a) the static gravity case fixes the torque signs (MODEL.md "Inverse
//      dynamics": about +0.010 N m per actuator at phi = 0);
//  (b) its plate pose, blade pitches and their rates and accelerations match
//      our direct kinematics (nr_direct.hpp), blade_pitch (exact) and
//      dependent_motion at random states and along the paper's motion;
//  (c) its static torques are the gradient of its own potential energy
//      (CoM heights of the Simbody bodies, fourth-order differences), and its
//      torques satisfy the power balance d(T + V)/dt = tau . qd + M_b . theta_b_dot;
//  (d) its torques match inverse_dynamics() (dynamics.hpp), exact variant,
//      with and without rod masses and blade moments; the paper variant's
//      difference is measured and printed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "support/test_util.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/reference/simbody_model.hpp"
#include "swashplate/analysis/scenario.hpp"

namespace swashplate {
namespace {

using reference::Guess;
using reference::Result;
using reference::SimbodyMechanism;

// Table 1 with every optional mass switched on, so each body is exercised.
Params heavy_params() {
  Params p = Params::table1();
  p.mass.lower_rod_mass = 4e-3;
  p.mass.upper_rod_mass = 3e-3;
  p.mass.blade_mass = 0.12;
  p.mass.blade_com_z = 0.25;
  return p;
}

// Angle difference folded into (-pi, pi].
double angle_diff(double a, double b) { return std::remainder(a - b, 2 * kPi); }

// A random state of the working region: a random pose turned into servo
// angles by our inverse kinematics (the reference only sees q), random rates
// of the size of the paper's motion, random blade moments.
reference::State random_state(test::Sweep& sw, const Model<double>& m, bool moments) {
  reference::State s;
  ServoAngles<double> phi;
  for (;;) {
    if (servo_angles(m, test::random_pose(sw), phi)) break;
  }
  for (int i = 0; i < 3; ++i) {
    s.q[i] = phi[i];
    s.qd[i] = sw.uniform(-10, 10);
    s.qdd[i] = sw.uniform(-250, 250);
  }
  s.q[3] = sw.uniform(-kPi, kPi);
  s.qd[3] = sw.uniform(-25, 25);
  s.qdd[3] = sw.uniform(-50, 50);
  if (moments) s.Mb1 = sw.uniform(-0.6, 0.6), s.Mb2 = sw.uniform(-0.6, 0.6);
  return s;
}

MechanismState<double> ours(const reference::State& s) {
  MechanismState<double> o;
  for (int k = 0; k < 4; ++k) o.q[k] = s.q[k], o.qd[k] = s.qd[k], o.qdd[k] = s.qdd[k];
  return o;
}

ServoAngles<double> servo_of(const reference::State& s) {
  ServoAngles<double> phi;
  phi.phi = Vec3<double>(s.q[0], s.q[1], s.q[2]);
  return phi;
}

// Largest differences found by a sweep (printed, and asserted by the caller).
struct Diff {
  double pose = 0, pitch = 0, rate = 0, accel = 0;
  void print(const char* what) const {
    std::printf("[ reference ] %s: max |d pose| %.2e, |d pitch| %.2e rad, |d rates| %.2e, |d accel| %.2e\n", what,
                pose, pitch, rate, accel);
  }
};

// (b) for one state: our kinematics vs the reference's result. `seed` is the
// previous pose for track_pose (nullptr: direct_kinematics, working mode).
void compare_kinematics(const Model<double>& m, const reference::State& s, const Result& r,
                        const PlatePose<double>* seed, Diff& d, const std::string& note) {
  PlatePose<double> x;
  const auto st = seed ? track_pose(m, servo_of(s), *seed, x) : direct_kinematics(m, servo_of(s), x);
  ASSERT_TRUE(st.ok()) << note;
  d.pose = std::max({d.pose, std::abs(r.h - x.h), std::abs(r.alpha - x.alpha), std::abs(r.beta - x.beta)});
  BladePitch<double> bp;
  ASSERT_TRUE(blade_pitch(m, x, s.q[3], Variant::exact, bp).ok()) << note;
  d.pitch = std::max({d.pitch, std::abs(angle_diff(r.theta_b1, bp.b1)), std::abs(angle_diff(r.theta_b2, bp.b2))});

  DependentMotion<double> dm;
  ASSERT_TRUE(dependent_motion(m, ours(s), Variant::exact, dm, x).ok()) << note;
  for (int k = 0; k < 3; ++k) {
    d.rate = std::max(d.rate, std::abs(r.x_dot[k] - dm.x_dot[k]));
    d.accel = std::max(d.accel, std::abs(r.x_ddot[k] - dm.x_ddot[k]));
  }
  for (int i = 0; i < 2; ++i) {
    d.rate = std::max(d.rate, std::abs(r.pitch_dot[i] - dm.pitch_dot[i]));
    d.accel = std::max(d.accel, std::abs(r.pitch_ddot[i] - dm.pitch_ddot[i]));
  }
}

// ------------------------------------------------------------------ (a) signs

TEST(Reference, StaticGravityTorqueSignAndSize) {
  SimbodyMechanism ref(Params::table1());
  Result r;
  std::string why;
  ASSERT_TRUE(ref.evaluate(reference::State{}, r, &why)) << why;
  // At rest at phi = 0 gravity alone needs about +0.010 N m per actuator
  // (plate, ring and grips push the rods down, the rockers must hold them up).
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(r.tau[i], 0.0095) << "rocker " << i + 1;
    EXPECT_LT(r.tau[i], 0.0105) << "rocker " << i + 1;
  }
  // The level reference configuration: pose and pitches zero; no shaft torque.
  EXPECT_EQ(r.h, 0.0);
  EXPECT_EQ(r.alpha, 0.0);
  EXPECT_EQ(r.beta, 0.0);
  EXPECT_NEAR(r.tau_t, 0.0, 1e-15);
  std::printf("[ reference ] static gravity at phi = 0: tau = %.9f %.9f %.9f N m\n", r.tau[0], r.tau[1], r.tau[2]);

  // Reversed gravity reverses every torque (linear in g at rest).
  Params up = Params::table1();
  up.gravity = -up.gravity;
  SimbodyMechanism ref_up(up);
  Result ru;
  ASSERT_TRUE(ref_up.evaluate(reference::State{}, ru, &why)) << why;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(ru.tau[i], -r.tau[i], 1e-14);
}

// Sign of the blade moments: M_b1 > 0 (along +theta_b1) at rest, no gravity,
// rotor at theta_t = 0 (D_1 above B_1 on the +x side).
TEST(Reference, BladeMomentSign) {
  Params p = Params::table1();
  p.gravity = 0;
  SimbodyMechanism ref(p);
  reference::State s;
  s.Mb1 = 0.1;
  Result r;
  std::string why;
  ASSERT_TRUE(ref.evaluate(s, r, &why)) << why;
  // M_b1 > 0 raises the horn E_1, which pulls the upper rod up: the ring and
  // the plate are pulled up at D_1 = +x side, so the actuators must pull down
  // (tau < 0) on the rocker under the +x side (rocker 1) the most.
  EXPECT_LT(r.tau[0], 0.0);
  EXPECT_NEAR(r.tau_t, 0.0, 1e-15);
}

// ------------------------------------------------------------------ (b) kinematics

TEST(Reference, KinematicsMatchOursAtRandomStates) {
  const Params P = heavy_params();
  const Model<double> m(P);
  SimbodyMechanism ref(P);
  test::Sweep sw(20240401);
  Diff d;
  for (int k = 0; k < 60; ++k) {
    const reference::State s = random_state(sw, m, k % 2 == 1);
    Result r;
    std::string why;
    ASSERT_TRUE(ref.evaluate(s, r, &why, Guess::reference)) << why << " " << sw.note(k);
    EXPECT_LT(r.position_error, 1e-14) << sw.note(k);
    compare_kinematics(m, s, r, nullptr, d, sw.note(k));
    ASSERT_LT(d.pose, 1e-12) << sw.note(k);
    ASSERT_LT(d.pitch, 1e-12) << sw.note(k);
    ASSERT_LT(d.rate, 1e-10) << sw.note(k);
    ASSERT_LT(d.accel, 1e-8) << sw.note(k);
  }
  d.print("random states vs direct_kinematics/blade_pitch/dependent_motion");
}

TEST(Reference, KinematicsMatchOursAlongPaperMotion) {
  const Params P = Params::table1();
  const Model<double> m(P);
  SimbodyMechanism ref(P);
  reference::ScenarioOptions o;
  o.dt = 2e-3;
  std::vector<reference::Sample> run;
  std::string why;
  ASSERT_TRUE(reference::run_paper_scenario(ref, o, run, &why)) << why;
  ASSERT_EQ(run.size(), 1001u);
  Diff d;
  PlatePose<double> seed{};
  double hmax = 0, amax = 0, bmax = 0, tbmax = 0;
  for (const reference::Sample& smp : run) {
    const std::string note = "t = " + std::to_string(smp.t);
    compare_kinematics(m, smp.state, smp.result, &seed, d, note);
    seed = {smp.result.h, smp.result.alpha, smp.result.beta};
    ASSERT_LT(d.pose, 1e-12) << note;
    ASSERT_LT(d.pitch, 1e-12) << note;
    ASSERT_LT(d.rate, 1e-10) << note;
    ASSERT_LT(d.accel, 1e-8) << note;
    hmax = std::max(hmax, std::abs(smp.result.h));
    amax = std::max(amax, std::abs(smp.result.alpha));
    bmax = std::max(bmax, std::abs(smp.result.beta));
    tbmax = std::max({tbmax, std::abs(smp.result.theta_b1), std::abs(smp.result.theta_b2)});
  }
  d.print("paper motion vs track_pose/blade_pitch/dependent_motion");
  // MODEL.md: |h| ~ 8.0 mm, |alpha| ~ 12.2 deg, |beta| ~ 14.5 deg, |theta_b| ~ 20 deg.
  EXPECT_NEAR(hmax * 1e3, 8.0, 0.1);
  EXPECT_NEAR(amax * 180 / kPi, 12.2, 0.1);
  EXPECT_NEAR(bmax * 180 / kPi, 14.5, 0.1);
  EXPECT_NEAR(tbmax * 180 / kPi, 20.0, 1.0);
}

// The reference's paper motion is the project's Scenario::paper().
TEST(Reference, PaperMotionIsTheProjectsScenario) {
  const Scenario sc = Scenario::paper();
  const reference::PaperMotion pm;
  for (double t : {0.0, 0.123, 0.5, 1.37, 2.0}) {
    MechanismState<double> s;
    BladeMoments<double> L;
    sample(sc, t, s, L);
    const reference::State r = pm.at(t);
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(r.q[k], s.q[k], 1e-13) << t;
      EXPECT_NEAR(r.qd[k], s.qd[k], 1e-12) << t;
      EXPECT_NEAR(r.qdd[k], s.qdd[k], 1e-10) << t;
    }
    EXPECT_NEAR(r.Mb1, L.b1, 1e-15) << t;
    EXPECT_NEAR(r.Mb2, L.b2, 1e-15) << t;
  }
}

// ------------------------------------------------------------------ (c) energy

// Fourth-order central difference of f at 0 with step h.
template <class F>
double d4(F&& f, double h) {
  return (-f(2 * h) + 8 * f(h) - 8 * f(-h) + f(-2 * h)) / (12 * h);
}

TEST(Reference, StaticTorquesArePotentialGradient) {
  for (const Params& P : {Params::table1(), heavy_params()}) {
    const Model<double> m(P);
    SimbodyMechanism ref(P), probe(P);
    test::Sweep sw(777);
    double worst = 0;
    for (int k = 0; k < 8; ++k) {
      reference::State s = random_state(sw, m, false);
      for (int j = 0; j < 4; ++j) s.qd[j] = s.qdd[j] = 0;
      Result r;
      std::string why;
      ASSERT_TRUE(ref.evaluate(s, r, &why, Guess::reference)) << why << " " << sw.note(k);
      ASSERT_TRUE(probe.evaluate(s, r, &why, Guess::reference)) << why << " " << sw.note(k);
      // The potential of the reference's own assembled bodies (sum m g y_cm).
      double grad[4];
      const double h = 1e-3;
      for (int j = 0; j < 4; ++j) {
        grad[j] = d4(
            [&](double e) {
              reference::State q = s;
              q.q[j] += e;
              Result rr;
              std::string w;
              EXPECT_TRUE(probe.evaluate(q, rr, &w)) << w;
              return probe.potential_energy();
            },
            h);
      }
      // At rest: tau . dq = dV, i.e. tau = grad V (servos and shaft alike).
      const double scale = std::max({std::abs(r.tau[0]), std::abs(r.tau[1]), std::abs(r.tau[2])});
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(r.tau[i], grad[i], 1e-9 * scale) << "servo " << i + 1 << " " << sw.note(k);
        worst = std::max(worst, std::abs(r.tau[i] - grad[i]) / scale);
      }
      EXPECT_NEAR(r.tau_t, grad[3], 1e-9 * scale) << "shaft " << sw.note(k);
      worst = std::max(worst, std::abs(r.tau_t - grad[3]) / scale);
    }
    std::printf("[ reference ] statics vs grad V (%s): max relative difference %.2e\n",
                P.mass.lower_rod_mass > 0 ? "heavy" : "Table 1", worst);
  }
}

// d(T + V)/dt = tau . qd + M_b1 theta_b1_dot + M_b2 theta_b2_dot along the
// paper's motion: every torque, the shaft's (hub + ring) included, does the
// work it should.
TEST(Reference, PowerBalanceAlongPaperMotion) {
  const Params P = heavy_params();
  SimbodyMechanism ref(P), probe(P);
  const reference::PaperMotion pm;
  double worst = 0;
  for (double t : {0.05, 0.31, 0.77, 1.13, 1.58, 1.94}) {
    Result r, r0;
    std::string why;
    const reference::State s = pm.at(t);
    ASSERT_TRUE(ref.evaluate(s, r, &why, Guess::reference)) << why;
    // The probe walks t +- 2 dt from this sample.
    ASSERT_TRUE(probe.evaluate(s, r0, &why, Guess::reference)) << why;
    const double dt = 2e-4;
    const double dE = d4(
        [&](double e) {
          Result rr;
          std::string w;
          EXPECT_TRUE(probe.evaluate(pm.at(t + e), rr, &w)) << w;
          return probe.kinetic_energy() + probe.potential_energy();
        },
        dt);
    const double P_in = r.tau[0] * s.qd[0] + r.tau[1] * s.qd[1] + r.tau[2] * s.qd[2] + r.tau_t * s.qd[3] +
                        s.Mb1 * r.pitch_dot[0] + s.Mb2 * r.pitch_dot[1];
    const double scale = std::abs(r.tau_t * s.qd[3]) + std::abs(r.tau[0] * s.qd[0]) +
                         std::abs(r.tau[1] * s.qd[1]) + std::abs(r.tau[2] * s.qd[2]);
    EXPECT_NEAR(P_in, dE, 1e-8 * scale) << "t = " << t;
    worst = std::max(worst, std::abs(P_in - dE) / scale);
  }
  std::printf("[ reference ] power balance: max relative difference %.2e\n", worst);
}

// ------------------------------------------------------------------ (d) dynamics

// Relative differences: servo torques against the largest of the three at
// that state, the shaft torque against its own size (both floored at 1e-6 N m
// so that a torque crossing zero is measured absolutely); plus the absolute ones.
struct TorqueDiff {
  double max_rel = 0;
  double servo = 0, shaft = 0;          // relative
  double servo_abs = 0, shaft_abs = 0;  // N m
};

void compare_torques(const Result& r, const Torques<double>& t, TorqueDiff& d) {
  const double ss = std::max({std::abs(t.tau[0]), std::abs(t.tau[1]), std::abs(t.tau[2]), 1e-6});
  for (int i = 0; i < 3; ++i) {
    d.servo = std::max(d.servo, std::abs(r.tau[i] - t.tau[i]) / ss);
    d.servo_abs = std::max(d.servo_abs, std::abs(r.tau[i] - t.tau[i]));
  }
  const double st = std::max(std::abs(t.tau_t), 1e-6);
  d.shaft = std::max(d.shaft, std::abs(r.tau_t - t.tau_t) / st);
  d.shaft_abs = std::max(d.shaft_abs, std::abs(r.tau_t - t.tau_t));
  d.max_rel = std::max(d.servo, d.shaft);
}

void dynamics_at_random_states(const Params& P, bool moments, const char* label) {
  const Model<double> m(P);
  SimbodyMechanism ref(P);
  test::Sweep sw(99 + (moments ? 1 : 0) + (P.mass.lower_rod_mass > 0 ? 2 : 0));
  TorqueDiff exact, paper;
  for (int k = 0; k < 40; ++k) {
    const reference::State s = random_state(sw, m, moments);
    Result r;
    std::string why;
    ASSERT_TRUE(ref.evaluate(s, r, &why, Guess::reference)) << why << " " << sw.note(k);
    const BladeMoments<double> L{s.Mb1, s.Mb2};
    InverseDynamics<double> id;
    ASSERT_TRUE(inverse_dynamics(m, ours(s), L, Variant::exact, id).ok()) << sw.note(k);
    compare_torques(r, id.total, exact);
    ASSERT_LT(exact.max_rel, 1e-9) << label << " " << sw.note(k);
    InverseDynamics<double> ip;
    ASSERT_TRUE(inverse_dynamics(m, ours(s), L, Variant::paper, ip).ok()) << sw.note(k);
    compare_torques(r, ip.total, paper);
  }
  std::printf("[ reference ] %s, random states: exact max rel servo %.2e shaft %.2e (abs %.1e, %.1e N m); "
              "paper variant max rel servo %.2e shaft %.2e (abs %.2e, %.2e N m)\n",
              label, exact.servo, exact.shaft, exact.servo_abs, exact.shaft_abs, paper.servo, paper.shaft,
              paper.servo_abs, paper.shaft_abs);
}

TEST(Reference, TorquesMatchInverseDynamicsTable1) { dynamics_at_random_states(Params::table1(), false, "Table 1"); }
TEST(Reference, TorquesMatchInverseDynamicsTable1WithMoments) {
  dynamics_at_random_states(Params::table1(), true, "Table 1 + M_b");
}
TEST(Reference, TorquesMatchInverseDynamicsHeavy) { dynamics_at_random_states(heavy_params(), false, "heavy"); }
TEST(Reference, TorquesMatchInverseDynamicsHeavyWithMoments) {
  dynamics_at_random_states(heavy_params(), true, "heavy + M_b");
}

void dynamics_along_paper_motion(const Params& P, double amplitude, const char* label) {
  const Model<double> m(P);
  SimbodyMechanism ref(P);
  reference::ScenarioOptions o;
  o.motion.amplitude = amplitude;
  std::vector<reference::Sample> run;
  std::string why;
  ASSERT_TRUE(reference::run_paper_scenario(ref, o, run, &why)) << why;
  TorqueDiff exact, paper;
  double paper_abs_servo = 0, paper_abs_shaft = 0, peak_servo = 0, peak_shaft = 0;
  PlatePose<double> seed{};
  for (const reference::Sample& smp : run) {
    const BladeMoments<double> L{smp.state.Mb1, smp.state.Mb2};
    InverseDynamics<double> id, ip;
    ASSERT_TRUE(inverse_dynamics(m, ours(smp.state), L, Variant::exact, id, seed).ok()) << smp.t;
    ASSERT_TRUE(inverse_dynamics(m, ours(smp.state), L, Variant::paper, ip, seed).ok()) << smp.t;
    seed = id.motion.pose;
    compare_torques(smp.result, id.total, exact);
    ASSERT_LT(exact.max_rel, 1e-9) << label << " t = " << smp.t;
    compare_torques(smp.result, ip.total, paper);
    for (int i = 0; i < 3; ++i) {
      paper_abs_servo = std::max(paper_abs_servo, std::abs(smp.result.tau[i] - ip.total.tau[i]));
      peak_servo = std::max(peak_servo, std::abs(smp.result.tau[i]));
    }
    paper_abs_shaft = std::max(paper_abs_shaft, std::abs(smp.result.tau_t - ip.total.tau_t));
    peak_shaft = std::max(peak_shaft, std::abs(smp.result.tau_t));
  }
  std::printf("[ reference ] %s, paper motion (%zu samples): exact max rel servo %.2e shaft %.2e (abs %.1e, %.1e "
              "N m); paper variant max |d tau| %.3e N m (peak |tau| %.3e), max |d tau_t| %.3e N m (peak %.3e)\n",
              label, run.size(), exact.servo, exact.shaft, exact.servo_abs, exact.shaft_abs, paper_abs_servo,
              peak_servo, paper_abs_shaft, peak_shaft);
}

TEST(Reference, TorquesMatchInverseDynamicsAlongPaperMotion) {
  dynamics_along_paper_motion(Params::table1(), 0.6, "Table 1, A_m = 0.6");
}
TEST(Reference, TorquesMatchInverseDynamicsAlongPaperMotionInertiaOnly) {
  dynamics_along_paper_motion(Params::table1(), 0.0, "Table 1, A_m = 0");
}
TEST(Reference, TorquesMatchInverseDynamicsAlongPaperMotionHeavy) {
  dynamics_along_paper_motion(heavy_params(), 0.6, "heavy, A_m = 0.6");
}

// ------------------------------------------------------------------ guesses

// Starting from the previous sample or from the reference configuration gives
// the same answer (regression: a reused Simbody State once gave stale
// accelerations, see simbody_mechanism.cpp).
TEST(Reference, PreviousGuessGivesTheSameAnswer) {
  for (const Params& P : {Params::table1(), heavy_params()}) {
    SimbodyMechanism a(P), b(P);
    const reference::PaperMotion pm;
    Result ra, rb;
    std::string why;
    ASSERT_TRUE(a.evaluate(pm.at(0.5), ra, &why, Guess::reference)) << why;
    ASSERT_TRUE(a.evaluate(pm.at(0.51), ra, &why, Guess::previous)) << why;
    ASSERT_TRUE(b.evaluate(pm.at(0.51), rb, &why, Guess::reference)) << why;
    EXPECT_NEAR(ra.h, rb.h, 1e-15);
    EXPECT_NEAR(ra.alpha, rb.alpha, 1e-14);
    EXPECT_NEAR(ra.beta, rb.beta, 1e-14);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(ra.x_ddot[k], rb.x_ddot[k], 1e-10) << k;
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(ra.pitch_ddot[i], rb.pitch_ddot[i], 1e-10) << i;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(ra.tau[i], rb.tau[i], 1e-14) << i;
    EXPECT_NEAR(ra.tau_t, rb.tau_t, 1e-14);
  }
}

// ------------------------------------------------------------------ failures

TEST(Reference, UnreachableStateFailsCleanly) {
  SimbodyMechanism ref(Params::table1());
  reference::State s;
  s.q[0] = 3, s.q[1] = -3, s.q[2] = 3, s.q[3] = 0.3;
  // Our kinematics: the plate assembles, but upper rod 1 cannot reach its horn.
  const Model<double> m(Params::table1());
  PlatePose<double> x;
  ASSERT_TRUE(direct_kinematics(m, servo_of(s), x).ok());
  BladePitch<double> bp;
  EXPECT_FALSE(blade_pitch(m, x, s.q[3], Variant::exact, bp).ok());
  Result r;
  std::string why;
  EXPECT_FALSE(ref.evaluate(s, r, &why, Guess::reference));
  EXPECT_FALSE(why.empty());
  std::printf("[ reference ] unreachable state: %s\n", why.c_str());
  s.q[0] = NAN;
  EXPECT_FALSE(ref.evaluate(s, r, &why));
  // Still usable afterwards.
  EXPECT_TRUE(ref.evaluate(reference::State{}, r, &why, Guess::reference)) << why;
}

}  // namespace
}  // namespace swashplate
