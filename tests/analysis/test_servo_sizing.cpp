// Servo sizing: the reported worst case dominates every sampled
// state, is attained at the state it names, and does not depend on threads.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "support/test_util.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/analysis/servo_sizing.hpp"
#include "swashplate/io/templates.hpp"

namespace swashplate {
namespace {


SizingGrid small_grid() {
  SizingGrid g;
  g.collective_steps = 3;
  g.cyclic_steps = 2;
  g.directions = 4;
  g.rpm_steps = 2;
  g.azimuths = 6;
  g.moment_steps = 2;
  return g;
}

double grid(double lo, double hi, int n, int i) { return n == 1 ? lo : lo + (hi - lo) * double(i) / double(n - 1); }

// Every state of the grid (the same enumeration, written again) with its torques.
template <class F>
void for_each_state(const SizingGrid& g, F&& f) {
  for (int i = 0; i < g.collective_steps; ++i)
    for (int j = 0; j < g.cyclic_steps; ++j)
      for (int k = 0; k < (j == 0 ? 1 : g.directions); ++k)
        for (int w = 0; w < g.rpm_steps; ++w)
          for (int a = 0; a < g.azimuths; ++a)
            for (int m1 = 0; m1 < g.moment_steps; ++m1)
              for (int m2 = 0; m2 < g.moment_steps; ++m2) {
                SizingState s;
                const double t0 = grid(-g.collective_max, g.collective_max, g.collective_steps, i);
                s.cyclic = grid(0, g.cyclic_max, g.cyclic_steps, j);
                s.direction = 2 * kPi * k / g.directions;
                s.command = {t0, t0 + s.cyclic * std::cos(s.direction), t0 + s.cyclic * std::sin(s.direction)};
                s.rpm = grid(g.rpm_min, g.rpm_max, g.rpm_steps, w);
                s.azimuth = 2 * kPi * a / g.azimuths;
                s.loads[0] = grid(-g.blade_moment_max, g.blade_moment_max, g.moment_steps, m1);
                s.loads[1] = grid(-g.blade_moment_max, g.blade_moment_max, g.moment_steps, m2);
                f(s);
              }
}

TEST(ServoSizing, WorstCaseDominatesEverySampledStateAndIsAttained) {
  const Model<double> m;
  const SizingGrid g = small_grid();
  ServoSizing r;
  ASSERT_TRUE(size_servos(m, g, r));
  EXPECT_EQ(r.unreachable_commands, 0);
  EXPECT_EQ(r.failed, 0);
  EXPECT_EQ(r.commands, 3 * (1 + 4));
  EXPECT_EQ(r.states, r.commands * 2 * 6 * 2 * 2);
  ServoVector<double> seen = ServoVector<double>::Zero();
  long n = 0;
  for_each_state(g, [&](const SizingState& s) {
    ServoVector<double> tau;
    ASSERT_TRUE(sizing_torques(m, s, g, tau));
    ++n;
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(tau[i]), std::abs(r.servo[i].torque) + 1e-15);
      seen[i] = std::max(seen[i], std::abs(tau[i]));
    }
  });
  EXPECT_EQ(n, r.states);
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(r.servo[i].found);
    EXPECT_DOUBLE_EQ(std::abs(r.servo[i].torque), seen[i]);
    EXPECT_DOUBLE_EQ(r.servo[i].torque_kgcm, r.servo[i].torque / 0.0980665);
    ServoVector<double> tau;
    ASSERT_TRUE(sizing_torques(m, r.servo[i].state, g, tau));
    EXPECT_NEAR(tau[i], r.servo[i].torque, 1e-12);
  }
}

// More than 2 blades: the moment patterns are M_bk = m for m in
// {-M, ..., +M} (moment_steps values, both ends) and the 8 first-harmonic
// patterns M_bk = M cos(2 pi k / n_b - 2 pi j / 8) (servo_sizing.hpp),
// written out again here. The worst case is the largest over exactly those
// states, and its loads lie within +-M (a grid that ran past +M would give a
// larger torque at a moment the grid does not state).
TEST(ServoSizing, MultiBladeMomentPatternsAreTheStatedOnes) {
  for (const char* name : {"h3-135", "h3-90"}) {  // 3 and 5 blades
    Params p;
    ASSERT_TRUE(mechanism_template(name, p)) << name;
    const Model<double> m(p);
    ASSERT_TRUE(m.valid && m.has_mass_data) << name;
    const int nb = m.rotor.blades;
    ASSERT_GT(nb, 2) << name;
    SizingGrid g;
    g.collective_steps = 2;
    g.cyclic_steps = 2;
    g.directions = 2;
    g.rpm_steps = 1;
    g.rpm_min = g.rpm_max = 1500;
    g.azimuths = 3;
    g.moment_steps = 3;  // -0.6, 0, +0.6 N m on every blade
    ServoSizing r;
    ASSERT_TRUE(size_servos(m, g, r)) << name;
    ASSERT_EQ(r.unreachable_commands, 0) << name;
    ASSERT_EQ(r.failed, 0) << name;
    const double M = g.blade_moment_max;
    std::vector<BladeMoments<double>> patterns;
    for (double v : {-M, 0.0, M}) {
      BladeMoments<double> l;
      for (int k = 0; k < nb; ++k) l[k] = v;
      patterns.push_back(l);
    }
    for (int j = 0; j < 8; ++j) {
      BladeMoments<double> l;
      for (int k = 0; k < nb; ++k) l[k] = M * std::cos(2 * kPi * k / nb - 2 * kPi * j / 8);
      patterns.push_back(l);
    }
    ServoVector<double> seen = ServoVector<double>::Zero();
    long n = 0;
    for (int i = 0; i < 2; ++i)
      for (int c = 0; c < 2; ++c)
        for (int d = 0; d < (c == 0 ? 1 : 2); ++d)
          for (int a = 0; a < 3; ++a)
            for (const BladeMoments<double>& l : patterns) {
              SizingState s;
              const double t0 = i == 0 ? -g.collective_max : g.collective_max;
              s.cyclic = c == 0 ? 0.0 : g.cyclic_max;
              s.direction = d * kPi;
              s.command = {t0, t0 + s.cyclic * std::cos(s.direction), t0 + s.cyclic * std::sin(s.direction)};
              s.rpm = 1500;
              s.azimuth = 2 * kPi * a / 3;
              s.loads = l;
              ServoVector<double> tau;
              ASSERT_TRUE(sizing_torques(m, s, g, tau)) << name;
              ++n;
              for (int q = 0; q < m.servo_count; ++q) seen[q] = std::max(seen[q], std::abs(tau[q]));
            }
    EXPECT_EQ(n, 6 * 3 * 11) << name;
    EXPECT_EQ(r.states, n) << name;
    for (int q = 0; q < m.servo_count; ++q) {
      ASSERT_TRUE(r.servo[q].found) << name << " servo " << q;
      // The same states by the same dynamics: equal.
      EXPECT_DOUBLE_EQ(std::abs(r.servo[q].torque), seen[q]) << name << " servo " << q;
      for (int k = 0; k < nb; ++k)
        EXPECT_LE(std::abs(r.servo[q].state.loads[k]), M * (1 + 1e-15)) << name << " servo " << q << " blade " << k;
    }
  }
}

TEST(ServoSizing, RateAndAccelerationBoundsAreExactWorstCases) {
  const Model<double> m;
  SizingGrid g = small_grid();
  g.collective_steps = 2;
  g.azimuths = 3;
  g.servo_rate_max = 8;
  g.servo_accel_max = 400;
  ServoSizing r;
  ASSERT_TRUE(size_servos(m, g, r));
  EXPECT_EQ(r.states, r.commands * 2 * 3 * 2 * 2 * 27);
  // The reported state attains the torque, with accelerations on the box corners.
  for (int i = 0; i < 3; ++i) {
    const SizingState& s = r.servo[i].state;
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(std::abs(s.servo_accel[j]), g.servo_accel_max);
      EXPECT_TRUE(s.servo_rate[j] == 0 || std::abs(s.servo_rate[j]) == g.servo_rate_max);
    }
    ServoVector<double> tau;
    ASSERT_TRUE(sizing_torques(m, s, g, tau));
    EXPECT_NEAR(tau[i], r.servo[i].torque, 1e-10);
  }
  // Random states inside the bounds never exceed it.
  test::Sweep sw(901);
  for (int n = 0; n < 400; ++n) {
    SizingState s;
    const double t0 = sw.uniform(-g.collective_max, g.collective_max), a = sw.uniform(0, g.cyclic_max),
                 psi = sw.uniform(-kPi, kPi);
    s.command = {t0, t0 + a * std::cos(psi), t0 + a * std::sin(psi)};
    s.rpm = g.rpm_max;
    s.azimuth = sw.uniform(0, 2 * kPi);
    s.loads[0] = g.blade_moment_max * (n % 2 ? 1 : -1);
    s.loads[1] = -g.blade_moment_max * (n % 3 ? 1 : -1);
    for (int j = 0; j < 3; ++j) {
      s.servo_rate[j] = g.servo_rate_max * double((n + j) % 3 - 1);
      s.servo_accel[j] = sw.uniform(-g.servo_accel_max, g.servo_accel_max);
    }
    ServoVector<double> tau;
    ASSERT_TRUE(sizing_torques(m, s, g, tau)) << sw.note(n);
    // Not on the grid's commands and azimuths: a margin of 20% for those.
    for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(tau[i]), 1.2 * std::abs(r.servo[i].torque)) << sw.note(n);
  }
}

TEST(ServoSizing, ThreadsDoNotChangeTheResult) {
  const Model<double> m;
  SizingGrid g = small_grid();
  ServoSizing one, two, three;
  g.threads = 1;
  ASSERT_TRUE(size_servos(m, g, one));
  g.threads = 2;
  ASSERT_TRUE(size_servos(m, g, two));
  g.threads = 3;
  ASSERT_TRUE(size_servos(m, g, three));
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(one.servo[i].torque, two.servo[i].torque);
    EXPECT_EQ(one.servo[i].torque, three.servo[i].torque);
    EXPECT_EQ(one.servo[i].state.azimuth, two.servo[i].state.azimuth);
    EXPECT_EQ(one.servo[i].state.command.az0, three.servo[i].state.command.az0);
  }
  EXPECT_EQ(one.states, two.states);
}

TEST(ServoSizing, StillRotorNoLoadsIsGravityAlone) {
  // docs/model.md section 5.3: at rest at phi = 0 gravity alone needs about 0.010 N m per actuator.
  const Model<double> m;
  SizingGrid g;
  g.collective_steps = g.cyclic_steps = g.rpm_steps = g.azimuths = g.moment_steps = 1;
  g.collective_max = g.cyclic_max = g.rpm_min = g.rpm_max = g.blade_moment_max = 0;
  ServoSizing r;
  ASSERT_TRUE(size_servos(m, g, r));
  EXPECT_EQ(r.states, 1);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::abs(r.servo[i].torque), 0.010, 0.002) << i;
    EXPECT_LE(r.servo[i].state.phi.phi.cwiseAbs().maxCoeff(), 1e-15);  // mix(0) = 0 to rounding
  }
}

TEST(ServoSizing, UnreachableCommandsAreSkippedAndBadGridsRejected) {
  const Model<double> m;
  SizingGrid g = small_grid();
  g.collective_max = 1.2;  // beyond the collective range (+-41..54 deg)
  ServoSizing r;
  ASSERT_TRUE(size_servos(m, g, r));
  EXPECT_GT(r.unreachable_commands, 0);
  EXPECT_LT(r.unreachable_commands, r.commands);
  g = small_grid();
  g.threads = 0;
  EXPECT_EQ(size_servos(m, g, r).error, Error::invalid_argument);
  g = small_grid();
  g.rpm_max = 10;
  EXPECT_EQ(size_servos(m, g, r).error, Error::invalid_argument);
  g = small_grid();
  g.blade_moment_max = NAN;
  EXPECT_EQ(size_servos(m, g, r).error, Error::invalid_argument);
}

}  // namespace
}  // namespace swashplate
