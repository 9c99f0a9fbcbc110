// The real-time limiter (core/limiter.hpp): reachable outputs, boundaries along rays, float against double, bounded work, no heap.
#include <gtest/gtest.h>

#include <cmath>

#include "support/alloc_counter.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/kinematic_model.hpp"
#include "swashplate/core/limiter.hpp"
#include "swashplate/analysis/cyclic_workspace.hpp"
#include "swashplate/core/linear_mixer.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/pitch_curve.hpp"

namespace swashplate {
namespace {


[[maybe_unused]] PitchCommand<double> cyclic_command(double t0, double a, double psi) {
  return {t0, t0 + a * std::cos(psi), t0 + a * std::sin(psi)};
}

[[maybe_unused]] Vec3<double> as_vec(const PitchCommand<double>& c) { return {c.collective, c.az0, c.az90}; }

TEST(Limiter, InsideTheReachableSetTheCommandIsUnchanged) {
  const Model<double> m;
  test::Sweep s(801);
  for (int n = 0; n < 300; ++n) {
    const PitchCommand<double> c = cyclic_command(s.uniform(-0.3, 0.3), s.uniform(0, 0.2), s.uniform(-M_PI, M_PI));
    ASSERT_TRUE(command_feasible(m, c, Variant::exact)) << s.note(n);
    LimitedCommand<double> r;
    ASSERT_TRUE(limit_command(m, c, Variant::exact, r)) << s.note(n);
    EXPECT_FALSE(r.limited);
    EXPECT_EQ(r.active.kind, Constraint::none);
    EXPECT_EQ(as_vec(r.command), as_vec(c));
    ServoAngles<double> phi;
    ASSERT_TRUE(mix(m, c, Variant::exact, phi));
    EXPECT_EQ(r.servo.phi, phi.phi);
  }
}

TEST(Limiter, OutsideTheCyclicIsScaledToTheBoundaryAlongItsRay) {
  const Model<double> m;
  const WorkspaceOptions o;
  test::Sweep s(802);
  for (int n = 0; n < 200; ++n) {
    const double t0 = s.uniform(-0.35, 0.35), psi = s.uniform(-M_PI, M_PI);
    const PitchCommand<double> c = cyclic_command(t0, s.uniform(0.5, 2.0), psi);
    if (command_feasible(m, c, Variant::exact)) continue;  // covered by the previous test
    LimitedCommand<double> r;
    ASSERT_TRUE(limit_command(m, c, Variant::exact, r)) << s.note(n);
    EXPECT_TRUE(r.limited);
    EXPECT_FALSE(r.collective_clamped);
    EXPECT_EQ(r.command.collective, c.collective);  // collective kept exactly
    EXPECT_TRUE(command_feasible(m, r.command, Variant::exact)) << s.note(n);
    // Along the ray: the cyclic vector keeps its direction.
    const Vec2<double> ci(c.az0 - c.collective, c.az90 - c.collective);
    const Vec2<double> co(r.command.az0 - r.command.collective, r.command.az90 - r.command.collective);
    EXPECT_NEAR(ci.x() * co.y() - ci.y() * co.x(), 0.0, 1e-15);
    EXPECT_GT(ci.dot(co), 0.0);
    // On the boundary: the true cyclic limit of the ray, to the bisection width.
    CyclicLimit lim;
    ASSERT_TRUE(cyclic_limit(m, t0, std::atan2(ci.y(), ci.x()), o, lim));
    EXPECT_NEAR(co.norm(), lim.max_cyclic, 2e-12 * ci.norm() + 1e-10) << s.note(n);
    EXPECT_EQ(r.active.kind, lim.active.kind) << s.note(n);
    EXPECT_EQ(r.active.index, lim.active.index) << s.note(n);
    EXPECT_NEAR(r.cyclic_scale, co.norm() / ci.norm(), 1e-12);
    ServoAngles<double> phi;
    ASSERT_TRUE(mix(m, r.command, Variant::exact, phi));
    EXPECT_EQ(r.servo.phi, phi.phi);
  }
}

TEST(Limiter, AnInfeasibleCollectiveIsClampedFirst) {
  const Model<double> m;
  WorkspaceOptions o;
  o.tolerance = 1e-14;
  CollectiveRange range;
  ASSERT_TRUE(collective_range(m, o, range));
  for (double t0 : {1.2, -1.4}) {
    const PitchCommand<double> c = cyclic_command(t0, 0.3, 0.7);
    LimitedCommand<double> r;
    ASSERT_TRUE(limit_command(m, c, Variant::exact, r));
    EXPECT_TRUE(r.collective_clamped);
    EXPECT_NEAR(r.command.collective, t0 > 0 ? range.max : range.min, 1e-12);
    EXPECT_EQ(r.collective_active.kind, t0 > 0 ? range.at_max.kind : range.at_min.kind);
    EXPECT_TRUE(command_feasible(m, r.command, Variant::exact));
    EXPECT_LT(r.cyclic_scale, 1e-6);  // at the collective's edge there is no cyclic room left
  }
}

TEST(Limiter, NeverNaNAndAlwaysReachable) {
  const Model<double> md;
  const Model<float> mf = md.cast<float>();
  const double wild[] = {0.0, 1e-30, 0.5, -2.0, 3.14159, 10.0, -1e3, 1e6, 1e30};
  for (double a : wild)
    for (double b : wild)
      for (double c : {0.0, -0.7, 1e5}) {
        LimitedCommand<double> rd;
        ASSERT_TRUE(limit_command(md, PitchCommand<double>{a, b, c}, Variant::exact, rd));
        EXPECT_TRUE(as_vec(rd.command).allFinite() && rd.servo.phi.allFinite());
        EXPECT_TRUE(command_feasible(md, rd.command, Variant::exact)) << a << " " << b << " " << c;
        LimitedCommand<float> rf;
        ASSERT_TRUE(limit_command(mf, PitchCommand<float>{float(a), float(b), float(c)}, Variant::paper, rf));
        EXPECT_TRUE(std::isfinite(rf.command.az0) && rf.servo.phi.allFinite());
        EXPECT_TRUE(command_feasible(mf, rf.command, Variant::paper)) << a << " " << b << " " << c;
      }
  LimitedCommand<double> r;
  r.cyclic_scale = 42;
  EXPECT_EQ(limit_command(md, PitchCommand<double>{0, NAN, 0}, Variant::exact, r).error, Error::non_finite_input);
  EXPECT_EQ(limit_command(md, PitchCommand<double>{INFINITY, 0, 0}, Variant::exact, r).index, 1);
  EXPECT_EQ(r.cyclic_scale, 42);  // untouched
  Model<double> bad{ModelNoInit{}};
  KinematicParams<double> kp;
  kp.l_BC = 1;
  build_kinematic_model(kp, bad);
  EXPECT_EQ(limit_command(bad, PitchCommand<double>{}, Variant::exact, r).error, Error::invalid_model);
}

TEST(Limiter, FloatAgreesWithDouble) {
  const Model<double> md;
  const Model<float> mf = md.cast<float>();
  test::Sweep s(803);
  for (int n = 0; n < 100; ++n) {
    const PitchCommand<double> c = cyclic_command(s.uniform(-0.3, 0.3), s.uniform(0.7, 1.5), s.uniform(-M_PI, M_PI));
    LimitedCommand<double> rd;
    LimitedCommand<float> rf;
    ASSERT_TRUE(limit_command(md, c, Variant::exact, rd));
    ASSERT_TRUE(limit_command(mf, PitchCommand<float>{float(c.collective), float(c.az0), float(c.az90)},
                              Variant::exact, rf));
    EXPECT_NEAR(rf.command.az0, rd.command.az0, 2e-5) << s.note(n);
    EXPECT_NEAR(rf.command.az90, rd.command.az90, 2e-5) << s.note(n);
    EXPECT_TRUE(command_feasible(mf, rf.command, Variant::exact)) << s.note(n);
  }
}

TEST(Limiter, IterationsBoundTheWork) {
  const Model<double> m;
  const PitchCommand<double> c = cyclic_command(0.1, 1.0, 0.3);
  LimitedCommand<double> a, b;
  ASSERT_TRUE(limit_command(m, c, Variant::exact, a, 4));
  ASSERT_TRUE(limit_command(m, c, Variant::exact, b, 1000));  // clamped to 64
  EXPECT_TRUE(command_feasible(m, a.command, Variant::exact));
  EXPECT_LE(b.cyclic_scale - a.cyclic_scale, 1.0 / 16 + 1e-15);
  EXPECT_GE(b.cyclic_scale, a.cyclic_scale);
}

TEST(RealTime, FlightCallsDoNotAllocate) {
  const Model<double> md;
  const Model<float> mf = md.cast<float>();
  LinearMixer<double> ld;
  LinearMixer<float> lf;
  ASSERT_TRUE(linearize(md, Variant::exact, ld));
  ASSERT_TRUE(linearize(mf, Variant::exact, lf));
  double buf[64];
  float buff[64];
  std::size_t count = 0;
  {
    test::NoAllocScope scope;
    LimitedCommand<double> rd;
    LimitedCommand<float> rf;
    ServoAngles<double> pd;
    ServoAngles<float> pf;
    PitchHarmonics<double> hd;
    PitchHarmonics<float> hf;
    Model<float> k{ModelNoInit{}};
    bool ok = true;
    ok &= bool(limit_command(md, PitchCommand<double>{0.2, 1.5, 0.2}, Variant::exact, rd));
    ok &= bool(limit_command(mf, PitchCommand<float>{2.f, 1.5f, 0.2f}, Variant::paper, rf));
    ok &= bool(linearize(md, Variant::exact, ld));
    ok &= bool(linear_mix(ld, PitchCommand<double>{0.1, 0.2, 0.1}, ArmCorrection::asin_sin, pd));
    ok &= bool(linear_mix(lf, PitchCommand<float>{0.1f, 0.2f, 0.1f}, ArmCorrection::asin, pf));
    ok &= bool(pitch_curve(md, PitchCommand<double>{0.1, 0.2, 0.1}, 64, buf, nullptr, hd));
    ok &= bool(pitch_curve(mf, PitchCommand<float>{0.1f, 0.2f, 0.1f}, 64, nullptr, buff, hf));
    ok &= bool(build_kinematic_model(KinematicParams<float>{}, k));
    count = scope.count();
    EXPECT_TRUE(ok);
  }
  EXPECT_EQ(count, 0u);
}
}  // namespace
}  // namespace swashplate
