// The motion runner (analysis/simulation.hpp) at coarse steps: the pose it
// tracks from sample to sample is, at every sample, the direct kinematics'
// working mode at that sample's servo angles, whatever the step. A step of
// 0.1-0.7 s moves the servos far between samples, so the seed extrapolated
// from the previous sample lies in the basin of another assembly mode; the
// runner must detect that and recover, and fail only where the working mode
// itself cannot be solved (with that cause, never a rod blamed for a jump).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "support/printers.hpp"
#include "swashplate/analysis/scenario.hpp"
#include "swashplate/analysis/simulation.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/io/templates.hpp"

namespace swashplate {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool reduced(double a) { return a > -kPi && a <= kPi; }

// The sample's state solved without tracking: the undriven servos from the
// driven ones' working mode, then the inverse dynamics from the design pose.
Status<double> untracked(const Model<double>& m, const Scenario& sc, double t, Closure c, InverseDynamics<double>& out) {
  MechanismState<double> s;
  BladeMoments<double> l;
  sample(sc, t, m.rotor.blades, s, l);
  Model<double> three = m;
  three.servo_count = sc.driven < m.servo_count ? sc.driven : m.servo_count;
  const Status<double> st = follow_undriven<double>(m, three, sc.driven, s, nullptr);
  if (!st) return st;
  return inverse_dynamics<double>(m, s, l, c, out, nullptr);
}

TEST(Simulation, CoarseStepsStayOnTheWorkingMode) {
  int runs = 0, complete = 0;
  long samples = 0;
  for (const MechanismTemplate& tpl : mechanism_templates()) {
    const Model<double> m(tpl.build());
    ASSERT_TRUE(m.valid) << tpl.name;
    const int nb = m.rotor.blades;
    for (const double dt : {0.12, 0.25, 0.58, 0.69}) {
      SCOPED_TRACE(std::string(tpl.name) + " dt = " + std::to_string(dt));
      Scenario sc = Scenario::paper();
      sc.dt = dt;
      long next = 0, failed = -1;
      const Status<double> st = run_scenario<double>(
          m, sc, Closure::exact,
          [&](const SampleResult<double>& r) {
            EXPECT_EQ(r.index, next);
            ++next;
            // The working mode at these servo angles, by continuation from
            // the design pose (no tracking).
            ServoAngles<double> phi;
            phi.phi = r.state.phi;
            PlatePose<double> dk;
            const Status<double> d = direct_kinematics(m, phi, dk);
            EXPECT_TRUE(d.ok()) << "t = " << r.t << ": " << d;
            const PlatePose<double>& x = r.dynamics.motion.pose;
            if (d) {
              EXPECT_NEAR(x.h, dk.h, 1e-9) << "t = " << r.t;
              EXPECT_NEAR(x.alpha, dk.alpha, 1e-9) << "t = " << r.t;
              EXPECT_NEAR(x.beta, dk.beta, 1e-9) << "t = " << r.t;
            }
            // Every output angle reduced to (-pi, pi].
            EXPECT_TRUE(reduced(x.alpha)) << "t = " << r.t << ": alpha " << x.alpha;
            EXPECT_TRUE(reduced(x.beta)) << "t = " << r.t << ": beta " << x.beta;
            for (int k = 0; k < nb; ++k)
              EXPECT_TRUE(reduced(r.dynamics.motion.pitch[k]))
                  << "t = " << r.t << ": theta_b" << k + 1 << " " << r.dynamics.motion.pitch[k];
            return true;
          },
          &failed);
      ++runs;
      samples += next;
      if (st) {
        ++complete;
        EXPECT_EQ(next, sc.samples());
        continue;
      }
      // A failure only where the state itself cannot be solved: the same
      // status without tracking, at the sample that failed; never mode_lost.
      EXPECT_EQ(failed, next);
      EXPECT_NE(st.error, Error::mode_lost) << st;
      InverseDynamics<double> ref;
      const Status<double> u = untracked(m, sc, sc.time(failed), Closure::exact, ref);
      EXPECT_FALSE(u.ok()) << "sample " << failed << " fails tracked (" << st << ") but solves untracked";
      EXPECT_EQ(u.error, st.error) << "tracked " << st << ", untracked " << u;
      EXPECT_EQ(u.index, st.index) << "tracked " << st << ", untracked " << u;
    }
  }
  // Every template x 4 steps (28 runs with the 7 templates), and every run
  // completes: none of these coarse motions reaches a state that cannot be
  // solved, so the failure branch above is only the guard of a regression.
  EXPECT_EQ(runs, 4 * int(mechanism_templates().size()));
  EXPECT_EQ(complete, runs);
  std::cout << "[ measured ] " << runs << " coarse runs (" << samples << " samples), " << complete
            << " complete, the rest stopped where the state itself cannot be solved\n";
}

// The paper's blade moments (docs/model.md, section 6): M_b1 = A_m sin(nu t)
// cos(nu t), M_b2 = A_m sin(nu t - pi) cos(nu t), with A_m = 0.6 N m and
// nu = pi rad/s; for n_b blades M_bk = A_m sin(nu t - 2 pi (k - 1) / n_b)
// cos(nu t). Written here as (A_m / 2) (sin(2 nu t - 2 pi (k - 1) / n_b) -
// sin(2 pi (k - 1) / n_b)) (the product formula), so on 2 blades
// M_b1 = 0.3 sin(2 pi t) = -M_b2: +0.3 N m at t = 0.25 s, -0.3 at 0.75 s.
// The runner's samples carry these loads, and its torques are the inverse
// dynamics under them.
TEST(Simulation, BladeMomentsFollowThePapersLaw) {
  // Hand-worked values on Table 1.
  const Scenario sc = Scenario::paper();
  MechanismState<double> s;
  BladeMoments<double> l;
  sample(sc, 0.25, 2, s, l);
  EXPECT_NEAR(l[0], 0.3, 1e-15);
  EXPECT_NEAR(l[1], -0.3, 1e-15);
  sample(sc, 0.75, 2, s, l);
  EXPECT_NEAR(l[0], -0.3, 1e-15);
  EXPECT_NEAR(l[1], 0.3, 1e-15);
  sample(sc, 0.125, 2, s, l);
  EXPECT_NEAR(l[0], 0.3 * std::sqrt(0.5), 1e-15);
  for (const char* name : {"table1", "h3-135", "h3-90"}) {  // 2, 3 and 5 blades
    Params p;
    ASSERT_TRUE(mechanism_template(name, p)) << name;
    const Model<double> m(p);
    const int nb = m.rotor.blades;
    Scenario run = Scenario::paper();
    run.dt = 0.05;
    long count = 0;
    double worst_tau = 0;
    const Status<double> st = run_scenario<double>(m, run, Closure::exact, [&](const SampleResult<double>& r) {
      ++count;
      for (int k = 0; k < nb; ++k) {
        const double phase = 2 * kPi * k / nb;
        const double want = 0.3 * (std::sin(2 * kPi * r.t - phase) - std::sin(phase));
        EXPECT_NEAR(r.loads[k], want, 1e-15) << name << " t = " << r.t << " blade " << k + 1;
      }
      // The torques under these loads: the complete dynamics less the load-free one is
      // the loads' share, which an unloaded inverse dynamics at the same state lacks.
      BladeMoments<double> none{};
      InverseDynamics<double> unloaded;
      EXPECT_TRUE(inverse_dynamics<double>(m, r.state, none, Closure::exact, unloaded, nullptr));
      const ServoVector<double> share = r.dynamics.total.tau - unloaded.total.tau;
      InverseDynamics<double> loaded;
      EXPECT_TRUE(inverse_dynamics<double>(m, r.state, r.loads, Closure::exact, loaded, nullptr));
      worst_tau = std::fmax(worst_tau, (r.dynamics.total.tau - loaded.total.tau).cwiseAbs().maxCoeff());
      if (std::abs(r.loads[0]) > 0.1) {
        EXPECT_GT(share.cwiseAbs().maxCoeff(), 1e-3) << name << " t = " << r.t;
      }
      return true;
    });
    EXPECT_TRUE(st.ok()) << name << ": " << st;
    EXPECT_EQ(count, 41) << name;
    // The tracked run and the untracked dynamics agree to round-off: measured
    // 1.4e-16, 2.2e-16, 5.6e-16 N m (table1, h3-135, h3-90).
    EXPECT_LE(worst_tau, 3e-14) << name;
    std::cout << "[ measured ] " << name << ": runner's torques vs inverse_dynamics under the law's loads "
              << worst_tau << " N m\n";
  }
}

TEST(Simulation, CoarseStepOnTable1Completes) {
  // The run that failed at t = 1 s ("upper rod of blade 1 ... too short"):
  // Table 1 at dt = 0.25 s, 9 samples, all solved.
  const Model<double> m;
  Scenario sc = Scenario::paper();
  sc.dt = 0.25;
  long count = 0;
  const Status<double> st = run_scenario<double>(m, sc, Closure::exact, [&](const SampleResult<double>&) {
    ++count;
    return true;
  });
  EXPECT_TRUE(st.ok()) << st;
  EXPECT_EQ(count, 9);
}

}  // namespace
}  // namespace swashplate
