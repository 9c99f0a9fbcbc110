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
