// The real-time limiter (core/limiter.hpp): reachable outputs, boundaries
// along rays (against a dense scan of the ray, not the bisection), float
// against double, bounded work, no heap; on Table 1 and every template.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "support/alloc_counter.hpp"
#include "support/doc_text.hpp"
#include "support/printers.hpp"
#include "support/random_mechanism.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/limiter.hpp"
#include "swashplate/core/linear_mixer.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/pitch_curve.hpp"

namespace swashplate {
namespace {

constexpr double kPi = test::kRefPi;

PitchCommand<double> cyclic_command(double t0, double a, double psi) {
  return {t0, t0 + a * std::cos(psi), t0 + a * std::sin(psi)};
}

Vec3<double> as_vec(const PitchCommand<double>& c) { return {c.collective, c.az0, c.az90}; }

// Where the ray s -> f(s), s in [0, 1], first becomes infeasible: a dense
// scan (4000 steps) for the first infeasible sample, then bisection of that
// step to 1e-15 (an independent search: the limiter bisects [0, 1] itself).
// Returns 1 if the whole ray is feasible; `crossings` counts the sign changes
// of feasibility along the scan.
template <class F>
double first_exit(F&& feasible, int& crossings) {
  const int n = 4000;
  double exit = 1;
  bool prev = feasible(0.0);
  crossings = 0;
  for (int k = 1; k <= n; ++k) {
    const double s = double(k) / n;
    const bool f = feasible(s);
    if (f != prev) {
      ++crossings;
      if (!f && exit == 1) {
        double lo = double(k - 1) / n, hi = s;
        while (hi - lo > 1e-15) {
          const double mid = 0.5 * (lo + hi);
          (feasible(mid) ? lo : hi) = mid;
        }
        exit = lo;
      }
    }
    prev = f;
  }
  return exit;
}

TEST(Limiter, InsideTheReachableSetTheCommandIsUnchanged) {
  for (const test::Rig& r : test::rigs()) {
    if (r.random) continue;
    SCOPED_TRACE(r.name);
    const Model<double>& m = r.m;
    const PitchCommand<double> d = design_command(m);
    test::Sweep s(801);
    int inside = 0;
    for (int n = 0; n < 300; ++n) {
      const PitchCommand<double> c =
          cyclic_command(d.collective + s.uniform(-0.3, 0.3), s.uniform(0, 0.2), s.uniform(-kPi, kPi));
      if (!command_feasible(m, c, Closure::exact)) {
        ASSERT_FALSE(r.table1()) << s.note(n);  // Table 1 reaches all of these
        continue;
      }
      ++inside;
      LimitedCommand<double> res;
      ASSERT_TRUE(limit_command(m, c, Closure::exact, res)) << s.note(n);
      EXPECT_FALSE(res.limited);
      EXPECT_EQ(res.active.kind, Constraint::none);
      EXPECT_EQ(as_vec(res.command), as_vec(c));
      ServoAngles<double> phi;
      ASSERT_TRUE(mix(m, c, Closure::exact, phi));
      EXPECT_EQ(res.servo.phi, phi.phi);
    }
    EXPECT_GT(inside, 150);
  }
}

TEST(Limiter, OutsideTheCyclicIsScaledToTheBoundaryAlongItsRay) {
  // The cyclic vector keeps its direction and is cut where its ray leaves
  // the reachable set: against the dense scan of the ray (first_exit) to
  // 2e-12 of the cyclic; the active constraint is the one just past it.
  for (const test::Rig& r : test::rigs()) {
    if (r.random) continue;
    SCOPED_TRACE(r.name);
    const Model<double>& m = r.m;
    const PitchCommand<double> d = design_command(m);
    test::Sweep s(802);
    int tested = 0, multiple = 0, edge_band = 0;
    for (int n = 0; n < (r.table1() ? 200 : 40); ++n) {
      const double t0 = d.collective + s.uniform(-0.35, 0.35), psi = s.uniform(-kPi, kPi);
      const PitchCommand<double> c = cyclic_command(t0, s.uniform(0.5, 2.0), psi);
      if (command_feasible(m, c, Closure::exact)) continue;  // covered by the previous test
      const PitchCommand<double> level{t0, t0, t0};
      if (!command_feasible(m, level, Closure::exact)) continue;  // the collective is clamped first (below)
      LimitedCommand<double> res;
      ASSERT_TRUE(limit_command(m, c, Closure::exact, res)) << s.note(n);
      EXPECT_TRUE(res.limited);
      EXPECT_FALSE(res.collective_clamped);
      EXPECT_EQ(res.command.collective, c.collective);  // collective kept exactly
      EXPECT_TRUE(command_feasible(m, res.command, Closure::exact)) << s.note(n);
      // Along the ray: the cyclic vector keeps its direction.
      const Vec2<double> ci(c.az0 - c.collective, c.az90 - c.collective);
      const Vec2<double> co(res.command.az0 - res.command.collective, res.command.az90 - res.command.collective);
      EXPECT_NEAR(ci.x() * co.y() - ci.y() * co.x(), 0.0, 1e-15);
      EXPECT_GT(ci.dot(co), 0.0);
      int crossings = 0;
      const double exit =
          first_exit([&](double k) { return command_feasible(m, scale_cyclic(c, k), Closure::exact); }, crossings);
      ++tested;
      if (crossings > 1) {
        // A ray that leaves and re-enters: the limiter may stop at any exit.
        ++multiple;
        continue;
      }
      ActiveConstraint just_past;
      EXPECT_FALSE(command_feasible(m, scale_cyclic(c, exit + 1e-12), Closure::exact, nullptr, &just_past));
      if (just_past.kind == Constraint::other) {
        // The general mixer's Newton gives up (not_converged) in a thin band
        // just inside the reach of a link, where the pitch's gradient
        // vanishes: the limiter's bisection may stop on either side of it
        // (measured up to 4.4e-9 of the cyclic on h3-90).
        ++edge_band;
        EXPECT_FALSE(r.m.rotor.separable);
        EXPECT_NEAR(res.cyclic_scale, exit, 1e-7) << s.note(n);
        continue;
      }
      EXPECT_NEAR(res.cyclic_scale, exit, 2e-12) << s.note(n);
      EXPECT_NEAR(co.norm(), exit * ci.norm(), 2e-12 * ci.norm()) << s.note(n);
      EXPECT_EQ(res.active.kind, just_past.kind) << s.note(n);
      EXPECT_EQ(res.active.index, just_past.index) << s.note(n);
      ServoAngles<double> phi;
      ASSERT_TRUE(mix(m, res.command, Closure::exact, phi));
      EXPECT_EQ(res.servo.phi, phi.phi);
    }
    if (r.table1()) {  // every ray of Table 1 crosses the boundary once
      EXPECT_EQ(multiple, 0);
    }
    EXPECT_GT(tested, r.table1() ? 100 : 10);
    std::cout << "[ measured ] " << r.name << ": " << tested << " rays cut at their exit, " << multiple
              << " rays leave the reachable set more than once, " << edge_band
              << " end in the mixer's not-converged band\n";
  }
}

TEST(Limiter, AnInfeasibleCollectiveIsClampedFirst) {
  // The largest and smallest feasible collective (a level command) by the
  // dense scan, then the clamped collective must be it (1e-12) and no cyclic
  // room is left there.
  const Model<double> m;
  for (double t0 : {1.2, -1.4}) {
    int crossings = 0;
    const double edge = t0 * first_exit(
                                 [&](double k) {
                                   return command_feasible(m, PitchCommand<double>{t0 * k, t0 * k, t0 * k},
                                                           Closure::exact);
                                 },
                                 crossings);
    EXPECT_EQ(crossings, 1);
    const PitchCommand<double> c = cyclic_command(t0, 0.3, 0.7);
    LimitedCommand<double> r;
    ASSERT_TRUE(limit_command(m, c, Closure::exact, r));
    EXPECT_TRUE(r.collective_clamped);
    EXPECT_NEAR(r.command.collective, edge, 1e-12);
    ActiveConstraint past;
    EXPECT_FALSE(command_feasible(m, PitchCommand<double>{edge * (1 + 1e-10), edge * (1 + 1e-10), edge * (1 + 1e-10)},
                                  Closure::exact, nullptr, &past));
    EXPECT_EQ(r.collective_active.kind, past.kind);
    EXPECT_TRUE(command_feasible(m, r.command, Closure::exact));
    EXPECT_LT(r.cyclic_scale, 1e-6);  // at the collective's edge there is no cyclic room left
  }
}

TEST(Limiter, NeverNaNAndAlwaysReachable) {
  for (const test::Rig& rig : test::rigs()) {
    if (rig.random) continue;
    SCOPED_TRACE(rig.name);
    const Model<double>& md = rig.m;
    const Model<float> mf = md.cast<float>();
    const double wild[] = {0.0, 1e-30, 0.5, -2.0, 3.14159, 10.0, -1e3, 1e6, 1e30};
    const Closure vf = mf.rotor.paper_topology ? Closure::paper : Closure::exact;
    for (double a : wild)
      for (double b : wild)
        for (double c : {0.0, -0.7, 1e5}) {
          LimitedCommand<double> rd;
          ASSERT_TRUE(limit_command(md, PitchCommand<double>{a, b, c}, Closure::exact, rd));
          EXPECT_TRUE(as_vec(rd.command).allFinite() && rd.servo.phi.allFinite());
          EXPECT_TRUE(command_feasible(md, rd.command, Closure::exact)) << a << " " << b << " " << c;
          LimitedCommand<float> rf;
          ASSERT_TRUE(limit_command(mf, PitchCommand<float>{float(a), float(b), float(c)}, vf, rf));
          EXPECT_TRUE(std::isfinite(rf.command.az0) && rf.servo.phi.allFinite());
          EXPECT_TRUE(command_feasible(mf, rf.command, vf)) << a << " " << b << " " << c;
        }
  }
  const Model<double> md;
  LimitedCommand<double> r;
  r.cyclic_scale = 42;
  EXPECT_EQ(limit_command(md, PitchCommand<double>{0, NAN, 0}, Closure::exact, r).error, Error::non_finite_input);
  EXPECT_EQ(limit_command(md, PitchCommand<double>{INFINITY, 0, 0}, Closure::exact, r).index, 1);
  EXPECT_EQ(r.cyclic_scale, 42);  // untouched
  Params p;
  p.servo[1].rod = 1;
  Model<double> bad{ModelNoInit{}};
  EXPECT_FALSE(build_model(p, bad));
  EXPECT_EQ(limit_command(bad, PitchCommand<double>{}, Closure::exact, r).error, Error::invalid_model);
}

TEST(Limiter, FloatAgreesWithDouble) {
  const Model<double> md;
  const Model<float> mf = md.cast<float>();
  test::Sweep s(803);
  for (int n = 0; n < 100; ++n) {
    const PitchCommand<double> c = cyclic_command(s.uniform(-0.3, 0.3), s.uniform(0.7, 1.5), s.uniform(-kPi, kPi));
    LimitedCommand<double> rd;
    LimitedCommand<float> rf;
    ASSERT_TRUE(limit_command(md, c, Closure::exact, rd));
    ASSERT_TRUE(limit_command(mf, PitchCommand<float>{float(c.collective), float(c.az0), float(c.az90)},
                              Closure::exact, rf));
    EXPECT_NEAR(rf.command.az0, rd.command.az0, 2e-5) << s.note(n);
    EXPECT_NEAR(rf.command.az90, rd.command.az90, 2e-5) << s.note(n);
    EXPECT_TRUE(command_feasible(mf, rf.command, Closure::exact)) << s.note(n);
  }
}

TEST(Limiter, IterationsBoundTheWork) {
  const Model<double> m;
  const PitchCommand<double> c = cyclic_command(0.1, 1.0, 0.3);
  LimitedCommand<double> a, b;
  ASSERT_TRUE(limit_command(m, c, Closure::exact, a, 4));
  ASSERT_TRUE(limit_command(m, c, Closure::exact, b, 1000));  // clamped to 64
  EXPECT_TRUE(command_feasible(m, a.command, Closure::exact));
  EXPECT_LE(b.cyclic_scale - a.cyclic_scale, 1.0 / 16 + 1e-15);
  EXPECT_GE(b.cyclic_scale, a.cyclic_scale);
}

// Each bisection runs exactly `iterations` steps from [0, 1]: the returned
// cyclic scale is k / 2^n (k odd for at least one of these commands, so one
// step more or less shows), feasible, and the bracket's other end
// k / 2^n + 2^-n is not (or lies beyond 1). Hence the cost stated in
// core/limiter.hpp and README.md: 1 + 1 + 1 + n + 1 + n = 4 + 2 n mixer calls,
// 104 in double and 52 in float at the default iterations.
TEST(Limiter, EachBisectionRunsExactlyItsIterations) {
  const Model<double> m;
  test::Sweep s(805);
  for (const int n : {1, 3, 8, 20, 50}) {
    int odd = 0;
    for (int k = 0; k < 20; ++k) {
      const PitchCommand<double> c = cyclic_command(s.uniform(-0.2, 0.2), s.uniform(0.8, 1.5), s.uniform(-kPi, kPi));
      LimitedCommand<double> r;
      ASSERT_TRUE(limit_command(m, c, Closure::exact, r, n));
      ASSERT_TRUE(r.limited && !r.collective_clamped) << s.note(k);
      const double units = std::ldexp(r.cyclic_scale, n);
      EXPECT_EQ(units, std::round(units)) << "n = " << n << ": scale " << r.cyclic_scale << " " << s.note(k);
      odd += std::fmod(units, 2.0) == 1.0;
      EXPECT_TRUE(command_feasible(m, scale_cyclic(c, r.cyclic_scale), Closure::exact)) << s.note(k);
      const double hi = r.cyclic_scale + std::ldexp(1.0, -n);
      if (hi <= 1) {
        EXPECT_FALSE(command_feasible(m, scale_cyclic(c, hi), Closure::exact)) << "n = " << n << " " << s.note(k);
      }
    }
    EXPECT_GT(odd, 0) << "n = " << n;
  }
  EXPECT_EQ(4 + 2 * kLimiterIterations<double>, 104);
  EXPECT_EQ(4 + 2 * kLimiterIterations<float>, 52);
  EXPECT_NE(test::read_doc("README.md").find("in at most 104 mixer calls (52 in float)"), std::string::npos)
      << "README.md states another call count";
}

TEST(RealTime, FlightCallsDoNotAllocate) {
  for (const test::Rig& rig : test::rigs()) {
    SCOPED_TRACE(rig.name);
    const Model<double>& md = rig.m;
    const Model<float> mf = md.cast<float>();
    const PitchCommand<double> d = design_command(md);
    const PitchCommand<float> df = design_command(mf);
    LinearMixer<double> ld;
    LinearMixer<float> lf;
    ASSERT_TRUE(linearize(md, Closure::exact, ld));
    ASSERT_TRUE(linearize(mf, Closure::exact, lf));
    const BasicParams<float> pf = rig.p.cast<float>();
    double buf[64 * kMaxBlades];
    float buff[64 * kMaxBlades];
    std::size_t count = 0;
    bool ok = true;
    {
      test::NoAllocScope scope;
      LimitedCommand<double> rd;
      LimitedCommand<float> rf;
      ServoAngles<double> pd;
      ServoAngles<float> pfl;
      PitchHarmonics<double> hd;
      PitchHarmonics<float> hf;
      Model<float> k{ModelNoInit{}};
      const PitchCommand<double> c{d.collective + 0.05, d.az0 + 0.1, d.az90 + 0.05};
      const PitchCommand<float> cf{df.collective + 0.05f, df.az0 + 0.1f, df.az90 + 0.05f};
      ok &= bool(limit_command(md, PitchCommand<double>{0.2, 1.5, 0.2}, Closure::exact, rd));
      ok &= bool(limit_command(mf, PitchCommand<float>{2.f, 1.5f, 0.2f}, Closure::exact, rf));
      ok &= bool(linearize(md, Closure::exact, ld));
      ok &= bool(linear_mix(ld, c, ArmCorrection::asin_sin, pd));
      ok &= bool(linear_mix(lf, cf, ArmCorrection::asin, pfl));
      ok &= bool(pitch_curve(md, c, 64, buf, hd));
      ok &= bool(pitch_curve(mf, cf, 64, buff, hf));
      ok &= bool(build_model(pf, k));
      count = scope.count();
    }
    EXPECT_TRUE(ok);
    EXPECT_EQ(count, 0u);
  }
}

}  // namespace
}  // namespace swashplate
