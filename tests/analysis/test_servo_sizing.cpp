// Servo sizing: the reported worst case dominates every sampled
// state, is attained at the state it names, and does not depend on threads.
#include <gtest/gtest.h>

#include <cmath>

#include "support/test_util.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/analysis/servo_sizing.hpp"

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
  // docs/model.md: at rest at phi = 0 gravity alone needs about 0.010 N m per actuator.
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
