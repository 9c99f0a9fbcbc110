// Issue 8, for flight controllers: the freestanding model, the linear mixing
// law and its comparison, the cyclic workspace, the real-time limiter and the
// pitch curve.
#include <gtest/gtest.h>

#include <cmath>

#include "support/alloc_counter.hpp"
#include "support/test_util.hpp"
#include "swashplate/kinematic_model.hpp"
#include "swashplate/limiter.hpp"
#include "swashplate/linear_mixer.hpp"
#include "swashplate/mixer.hpp"
#include "swashplate/pitch_curve.hpp"
#include "swashplate/r_kinematics.hpp"
#include "swashplate/workspace.hpp"

namespace swashplate {
namespace {

constexpr double kDeg = 0.017453292519943295;

PitchCommand<double> cyclic_command(double t0, double a, double psi) {
  return {t0, t0 + a * std::cos(psi), t0 + a * std::sin(psi)};
}

Vec3<double> as_vec(const PitchCommand<double>& c) { return {c.collective, c.az0, c.az90}; }

// ---------------------------------------------------------------- freestanding model

TEST(KinematicModel, DoubleEqualsTheParamsModel) {
  Model<double> k{ModelNoInit{}};
  ASSERT_TRUE(build_kinematic_model(KinematicParams<double>{}, k));
  const Model<double> p(Params::table1());
  EXPECT_TRUE(k.valid);
  EXPECT_EQ(k.L, p.L);
  EXPECT_EQ(k.r, p.r);
  EXPECT_EQ(k.H, p.H);
  EXPECT_EQ(k.l_BC, p.l_BC);
  EXPECT_EQ(k.H_R, p.H_R);
  EXPECT_EQ(k.L_R, p.L_R);
  EXPECT_EQ(k.r_R, p.r_R);
  EXPECT_EQ(k.l_ED, p.l_ED);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(k.B_plate[i], p.B_plate[i]) << i;
    EXPECT_EQ(k.A[i], p.A[i]) << i;
    EXPECT_EQ(k.servo_min[i], p.servo_min[i]);
    EXPECT_EQ(k.servo_max[i], p.servo_max[i]);
  }
}

TEST(KinematicModel, FloatAgreesWithTheCastParamsModel) {
  Model<float> k{ModelNoInit{}};
  ASSERT_TRUE(build_kinematic_model(KinematicParams<float>{}, k));
  const Model<float> p = Model<double>(Params::table1()).cast<float>();
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE((k.B_plate[i] - p.B_plate[i]).cwiseAbs().maxCoeff(), 1e-8f);
    EXPECT_LE((k.A[i] - p.A[i]).cwiseAbs().maxCoeff(), 1e-8f);
  }
}

TEST(KinematicModel, RejectsImpossibleParametersAndMarksTheModelInvalid) {
  auto fails = [](KinematicParams<double> p, int index) {
    Model<double> m{ModelNoInit{}};
    const Status<double> s = build_kinematic_model(p, m);
    EXPECT_EQ(s.error, Error::invalid_model);
    EXPECT_EQ(s.index, index);
    EXPECT_TRUE(std::isfinite(s.amount));
    EXPECT_FALSE(m.valid);
    ServoAngles<double> phi;
    EXPECT_EQ(mix(m, PitchCommand<double>{}, Variant::exact, phi).error, Error::invalid_model);
  };
  KinematicParams<double> p;
  p.L = -1;
  fails(p, 1);
  p = {};
  p.l_ED = NAN;
  fails(p, 8);
  p = {};
  p.l_BC = 0.061;
  fails(p, 9);
  p = {};
  p.r_R = 0.031;
  fails(p, 10);
  p = {};
  p.servo_max[1] = -0.1;
  fails(p, 12);
  p = {};
  p.gravity = NAN;
  fails(p, 14);
}

// ---------------------------------------------------------------- linear mixer

// d phi / d cmd by 4th-order central differences of the exact mixer.
Mat3<double> mixer_jacobian_fd(const Model<double>& m, Variant v, const PitchCommand<double>& about, double h) {
  Mat3<double> J;
  for (int j = 0; j < 3; ++j) {
    auto phi = [&](double d) {
      Vec3<double> c = as_vec(about);
      c[j] += d;
      ServoAngles<double> out;
      EXPECT_TRUE(mix(m, PitchCommand<double>{c[0], c[1], c[2]}, v, out));
      return out.phi;
    };
    J.col(j) = (-phi(2 * h) + 8 * phi(h) - 8 * phi(-h) + phi(-2 * h)) / (12 * h);
  }
  return J;
}

TEST(LinearMixer, CoefficientsEqualFiniteDifferencesOfTheExactMixer) {
  const Model<double> m;
  const PitchCommand<double> points[] = {{}, {0.1, 0.18, 0.03}, {-0.15, -0.2, -0.05}};
  for (Variant v : {Variant::exact, Variant::paper})
    for (const auto& about : points) {
      LinearMixer<double> law;
      ASSERT_TRUE(linearize(m, v, law, about));
      const Mat3<double> fd = mixer_jacobian_fd(m, v, about, 1e-3);
      EXPECT_LE((law.k - fd).cwiseAbs().maxCoeff(), 1e-9) << "variant " << int(v) << "\n" << law.k << "\n" << fd;
      ServoAngles<double> phi;
      ASSERT_TRUE(mix(m, about, v, phi));
      EXPECT_LE((law.phi_about.phi - phi.phi).cwiseAbs().maxCoeff(), 1e-15);
    }
}

TEST(LinearMixer, NeutralCoefficientsFollowTheLeverRatios) {
  // At neutral every rod is vertical: the collective raises the plate by
  // L_R dtheta and each rocker tip by L dphi, so k_coll = L_R / L for every
  // servo; cyclic at azimuth 0 tilts the plate by alpha = (L_R / r_R) dtheta,
  // raising B_1 by r alpha: k_0,1 = (r / L)(L_R / r_R), and servos 2, 3 see
  // -1/2 of it; cyclic at 90 deg moves B_2, B_3 by -+cos 30 r beta.
  const Model<double> m;
  LinearMixer<double> law;
  ASSERT_TRUE(linearize(m, Variant::exact, law));
  const Mat3<double> f = law.flight_coefficients();
  const double kc = m.L_R / m.L, k0 = m.r / m.L * m.L_R / m.r_R, c30 = std::sqrt(3.0) / 2;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(f(i, 0), kc, 1e-12);
  EXPECT_NEAR(f(0, 1), k0, 1e-12);
  EXPECT_NEAR(f(1, 1), -k0 / 2, 1e-12);
  EXPECT_NEAR(f(2, 1), -k0 / 2, 1e-12);
  EXPECT_NEAR(f(0, 2), 0, 1e-12);
  EXPECT_NEAR(f(1, 2), -k0 * c30, 1e-12);
  EXPECT_NEAR(f(2, 2), k0 * c30, 1e-12);
  // Both forms are the same law.
  const PitchCommand<double> c{0.05, 0.09, -0.02};
  ServoAngles<double> a;
  ASSERT_TRUE(linear_mix(law, c, ArmCorrection::none, a));
  const Vec3<double> flight(c.collective, c.az0 - c.collective, c.az90 - c.collective);
  EXPECT_LE((a.phi - f * flight).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(LinearMixer, ArmCorrectionsAtNeutral) {
  const Model<double> m;
  LinearMixer<double> law;
  ASSERT_TRUE(linearize(m, Variant::exact, law));
  const PitchCommand<double> c{0.1, 0.2, -0.05};
  ServoAngles<double> lin, arm, horn;
  ASSERT_TRUE(linear_mix(law, c, ArmCorrection::none, lin));
  ASSERT_TRUE(linear_mix(law, c, ArmCorrection::asin, arm));
  ASSERT_TRUE(linear_mix(law, c, ArmCorrection::asin_sin, horn));
  const Vec3<double> s = as_vec(c).array().sin().matrix();
  const Vec3<double> ks = law.k * s;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(arm[i], std::asin(lin[i]), 1e-15);
    EXPECT_NEAR(horn[i], std::asin(ks[i]), 1e-15);
  }
  // Beyond the rocker: a failure, the output untouched.
  ServoAngles<double> out;
  out.phi.setConstant(7);
  const Status<double> st = linear_mix(law, PitchCommand<double>{0.9, 0.9, 0.9}, ArmCorrection::asin, out);
  EXPECT_EQ(st.error, Error::lower_rod_unreachable);
  EXPECT_GT(st.amount, 0);
  EXPECT_EQ(out.phi, Vec3<double>::Constant(7));
  EXPECT_EQ(linear_mix(law, PitchCommand<double>{0, NAN, 0}, ArmCorrection::none, out).error,
            Error::non_finite_input);
}

TEST(LinearMixer, FloatCoefficientsAgreeWithDouble) {
  const Model<double> md;
  const Model<float> mf = md.cast<float>();
  LinearMixer<double> ld;
  LinearMixer<float> lf;
  ASSERT_TRUE(linearize(md, Variant::exact, ld));
  ASSERT_TRUE(linearize(mf, Variant::exact, lf));
  EXPECT_LE((lf.k.cast<double>() - ld.k).cwiseAbs().maxCoeff(), 1e-5);
}

// The worst delivered-pitch error of each law on a grid of size e.
struct Errors {
  double linear, arm, horn, exact;
};
Errors errors_at(const Model<double>& m, double e) {
  CompareOptions o;
  o.collective_max = e;
  o.cyclic_max = e;
  o.collective_steps = 3;
  o.cyclic_steps = 2;
  o.directions = 8;
  MixerComparison c;
  EXPECT_TRUE(compare_mixers(m, o, c));
  return {c.linear.error_max, c.linear_arm.error_max, c.linear_arm_horn.error_max, c.exact.error_max};
}

// Halving the command divides the error by 2^order, for e = 0.04 ... 0.005.
void expect_error_order(const Model<double>& m, double order_linear, double order_horn, double slack) {
  Errors prev = errors_at(m, 0.08);
  for (double e = 0.04; e > 0.004; e /= 2) {
    const Errors cur = errors_at(m, e);
    EXPECT_NEAR(std::log2(prev.linear / cur.linear), order_linear, slack) << "e = " << e;
    EXPECT_NEAR(std::log2(prev.arm / cur.arm), order_linear, slack) << "e = " << e;
    EXPECT_NEAR(std::log2(prev.horn / cur.horn), order_horn, slack) << "e = " << e;
    EXPECT_LE(cur.exact, 1e-12);
    prev = cur;
  }
}

TEST(LinearMixer, PitchErrorVanishesQuadraticallyWithTheCommand) {
  // A generic geometry (ring radius r_R != horn radius L_R): the error of
  // every linear law is O(e^2), as the Jacobian's definition promises.
  Params p;
  p.geometry.r_R = 22e-3;
  p.geometry.l_ED = std::hypot(p.geometry.L_R - p.geometry.r_R, p.geometry.H_R);
  const Model<double> m(p);
  ASSERT_TRUE(m.valid);
  expect_error_order(m, 2.0, 2.0, 0.4);  // observed (linear): 2.38, 2.28, 2.18, 2.11 -> 2
}

TEST(LinearMixer, OnTable1TheErrorIsEvenCubic) {
  // Table 1 has r_R = L_R and vertical rods at neutral: every ball height is
  // h + x sin(alpha) - z cos(alpha) sin(beta) (no quadratic term), the rods
  // tilt only at second order (a fourth-order height change), and rockers and
  // horns are sines, so the mixer has no quadratic term at neutral and the
  // linear law errs at O(e^3); the arm-and-horn correction removes both sines'
  // cubic terms too, O(e^4).
  expect_error_order(Model<double>(), 3.0, 4.0, 0.25);
}

TEST(CompareMixers, DefaultGrid) {
  const Model<double> m;
  MixerComparison c;
  ASSERT_TRUE(compare_mixers(m, CompareOptions{}, c));
  const CompareOptions& o = c.options;
  ASSERT_EQ(c.rows.size(), std::size_t(o.collective_steps * o.cyclic_steps * o.directions));
  // The exact mixer is exact: every reachable row, to rounding.
  EXPECT_EQ(c.exact.rows, long(c.rows.size()));
  EXPECT_LE(c.exact.error_max, 1e-12);
  for (const MixerComparisonRow& r : c.rows) {
    EXPECT_TRUE(r.reachable);
    EXPECT_TRUE(r.exact.status);
    EXPECT_LE((as_vec(r.exact.delivered) - as_vec(r.command)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(r.command.az0 - r.command.collective, r.cyclic * std::cos(r.direction), 1e-15);
  }
  // The linear laws are evaluated everywhere and err by a bounded amount.
  for (const LawSummary* s : {&c.linear, &c.linear_arm, &c.linear_arm_horn}) {
    EXPECT_EQ(s->rows, long(c.rows.size()));
    EXPECT_GT(s->error_max, 0.05 * kDeg);
    EXPECT_LT(s->error_max, 2.0 * kDeg);
    ASSERT_GE(s->row, 0);
  }
  // Worst rows: on the edge of the grid.
  const MixerComparisonRow& w = c.rows[std::size_t(c.linear.row)];
  EXPECT_NEAR(w.cyclic, o.cyclic_max, 1e-15);
  EXPECT_DOUBLE_EQ(w.linear.error_max, c.linear.error_max);
  // Plate drop: the exact mixer keeps h(theta_0 = 0) = 0, the linear law does not.
  ASSERT_EQ(c.plate_drop.size(), std::size_t(o.cyclic_steps));
  EXPECT_EQ(c.plate_drop[0].h_exact, 0.0);
  EXPECT_NEAR(c.plate_drop[0].h_linear_min, 0.0, 1e-15);
  EXPECT_LT(c.plate_drop.back().h_linear_min, -1e-6);
  for (std::size_t j = 1; j < c.plate_drop.size(); ++j)
    EXPECT_LE(c.plate_drop[j].h_linear_min, c.plate_drop[j - 1].h_linear_min + 1e-15);
  // Coupling is zero for the exact mixer.
  EXPECT_LE(c.exact.collective_from_cyclic, 1e-12);
  EXPECT_LE(c.exact.cyclic_from_collective, 1e-12);
  EXPECT_GT(c.linear.collective_from_cyclic, 0.0);
  RecordProperty("linear_worst_deg", std::to_string(c.linear.error_max / kDeg));
  RecordProperty("linear_arm_worst_deg", std::to_string(c.linear_arm.error_max / kDeg));
  RecordProperty("linear_arm_horn_worst_deg", std::to_string(c.linear_arm_horn.error_max / kDeg));
}

TEST(CompareMixers, RejectsBadGrids) {
  const Model<double> m;
  MixerComparison c;
  CompareOptions o;
  o.directions = 0;
  EXPECT_EQ(compare_mixers(m, o, c).error, Error::invalid_argument);
  o = {};
  o.cyclic_max = NAN;
  EXPECT_EQ(compare_mixers(m, o, c).error, Error::invalid_argument);
}

// ---------------------------------------------------------------- workspace

TEST(Workspace, CyclicLimitAgreesWithABruteForceScan) {
  const Model<double> m;
  WorkspaceOptions o;
  const double step = 0.01 * kDeg;
  for (Variant v : {Variant::exact, Variant::paper}) {
    o.variant = v;
    for (double t0 : {-12 * kDeg, 0.0, 7 * kDeg})
      for (int k = 0; k < 12; ++k) {
        const double psi = 2 * M_PI * k / 12 + 0.1;
        CyclicLimit lim;
        ASSERT_TRUE(cyclic_limit(m, t0, psi, o, lim));
        ASSERT_TRUE(lim.collective_feasible);
        ASSERT_FALSE(lim.unbounded);
        double a = 0;
        while (command_feasible(m, cyclic_command(t0, a + step, psi), v)) a += step;
        // The first infeasible sample of the fine scan lies in (a, a + step].
        EXPECT_GE(lim.max_cyclic, a - 1e-9) << t0 << " " << psi;
        EXPECT_LE(lim.max_cyclic, a + step + 1e-9) << t0 << " " << psi;
        // Tight: feasible at the limit, infeasible just beyond, and the named
        // constraint is the one violated there.
        EXPECT_TRUE(command_feasible(m, cyclic_command(t0, lim.max_cyclic, psi), v));
        ActiveConstraint why;
        EXPECT_FALSE(command_feasible(m, cyclic_command(t0, lim.max_cyclic + 1e-9, psi), v, nullptr, &why));
        EXPECT_EQ(why.kind, lim.active.kind);
        EXPECT_EQ(why.index, lim.active.index);
      }
  }
}

TEST(Workspace, TableAndCollectiveRange) {
  const Model<double> m;
  WorkspaceOptions o;
  o.directions = 36;
  CyclicWorkspace w;
  ASSERT_TRUE(cyclic_workspace(m, o, w));
  ASSERT_EQ(w.rows.size(), std::size_t(o.collective_steps * o.directions));
  ASSERT_EQ(w.zero.size(), std::size_t(o.directions));
  EXPECT_LT(w.collective.min, -12 * kDeg);
  EXPECT_GT(w.collective.max, 12 * kDeg);
  auto level = [](double t) { return PitchCommand<double>{t, t, t}; };
  EXPECT_TRUE(command_feasible(m, level(w.collective.max), o.variant));
  EXPECT_FALSE(command_feasible(m, level(w.collective.max + 1e-9), o.variant));
  EXPECT_TRUE(command_feasible(m, level(w.collective.min), o.variant));
  EXPECT_FALSE(command_feasible(m, level(w.collective.min - 1e-9), o.variant));
  EXPECT_NE(w.collective.at_max.kind, Constraint::none);
  double lo = 1e9, hi = 0;
  for (const CyclicLimit& z : w.zero) {
    EXPECT_EQ(z.collective, 0.0);
    EXPECT_NE(z.active.kind, Constraint::none);
    lo = std::min(lo, z.max_cyclic), hi = std::max(hi, z.max_cyclic);
  }
  EXPECT_EQ(w.zero_min.max_cyclic, lo);
  EXPECT_EQ(w.zero_max.max_cyclic, hi);
  EXPECT_GT(lo, 10 * kDeg);  // the default grids' 10 deg of cyclic are reachable everywhere
  // An infeasible collective has no cyclic room.
  CyclicLimit lim;
  ASSERT_TRUE(cyclic_limit(m, w.collective.max + 0.01, 0.0, o, lim));
  EXPECT_FALSE(lim.collective_feasible);
  EXPECT_EQ(lim.max_cyclic, 0.0);
  WorkspaceOptions bad;
  bad.scan_step = 0;
  EXPECT_EQ(cyclic_limit(m, 0, 0, bad, lim).error, Error::invalid_argument);
  EXPECT_EQ(cyclic_limit(m, NAN, 0, o, lim).error, Error::invalid_argument);
}

// ---------------------------------------------------------------- limiter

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

// ---------------------------------------------------------------- pitch curve

TEST(PitchCurve, SamplesAreTheBladePitchAndHitTheCommandAtZeroAndNinety) {
  const Model<double> m;
  const PitchCommand<double> c{0.08, 0.2, -0.04};
  double th[48], th2[48];
  PitchHarmonics<double> h;
  ASSERT_TRUE(pitch_curve(m, c, 48, th, th2, h));
  PlatePose<double> x;
  ASSERT_TRUE(plate_pose(m, c, Variant::exact, x));
  for (int k = 0; k < 48; ++k) {
    BladePitch<double> b;
    ASSERT_TRUE(blade_pitch(m, x, 2 * M_PI * k / 48, Variant::exact, b));
    EXPECT_NEAR(th[k], b.b1, 1e-14);
    EXPECT_NEAR(th2[k], b.b2, 1e-14);
    EXPECT_NEAR(th2[k], th[(k + 24) % 48], 1e-13);  // theta_b2(psi) = theta_b1(psi + pi)
  }
  EXPECT_NEAR(th[0], c.az0, 1e-13);
  EXPECT_NEAR(th[12], c.az90, 1e-13);
  EXPECT_EQ(h.samples, 48);
  EXPECT_EQ(h.harmonics, 16);
  EXPECT_LE(h.min, c.az90);
  EXPECT_GE(h.max, c.az0);
}

TEST(PitchCurve, ALevelPlateGivesAConstantPitch) {
  const Model<double> m;
  PitchHarmonics<double> h;
  ASSERT_TRUE(pitch_curve(m, PitchCommand<double>{0.15, 0.15, 0.15}, 32, nullptr, nullptr, h));
  EXPECT_NEAR(h.collective, 0.15, 1e-14);
  EXPECT_LE(h.cyclic_amplitude, 1e-14);
  EXPECT_LE(h.higher_rms, 1e-14);
  EXPECT_NEAR(h.max - h.min, 0.0, 1e-14);
}

TEST(PitchCurve, HarmonicsOfAPureCommandMatchItToFirstOrder) {
  const Model<double> m;
  for (Variant v : {Variant::exact, Variant::paper}) {
    double prev = 0;
    for (double e = 0.16; e > 0.004; e /= 2) {
      // Collective e/2, cyclic e at 30 deg.
      const double t0 = 0.5 * e, a = e, psi = M_PI / 6;
      PitchHarmonics<double> h;
      ASSERT_TRUE(pitch_curve(m, cyclic_command(t0, a, psi), 64, nullptr, nullptr, h, v, v));
      const double err = std::max({std::abs(h.collective - t0), std::abs(h.cyclic_cos - a * std::cos(psi)),
                                   std::abs(h.cyclic_sin - a * std::sin(psi))});
      EXPECT_LT(err, 0.5 * e * e);  // O(e^2): first-order agreement
      EXPECT_NEAR(h.cyclic_phase, psi, e * e);
      EXPECT_LT(h.higher_rms, 0.1 * e * e);
      // At least quadratic (on Table 1 even cubic, for the reason given in
      // LinearMixer.OnTable1TheErrorIsEvenCubic).
      if (prev > 0) {
        EXPECT_GE(std::log2(prev / err), 1.8) << "e = " << e << " variant " << int(v);
      }
      prev = err;
    }
  }
}

TEST(PitchCurve, FloatAgreesAndArgumentsAreChecked) {
  const Model<double> md;
  const Model<float> mf = md.cast<float>();
  PitchHarmonics<double> hd;
  PitchHarmonics<float> hf;
  ASSERT_TRUE(pitch_curve(md, PitchCommand<double>{0.1, 0.25, 0.0}, 36, nullptr, nullptr, hd));
  ASSERT_TRUE(pitch_curve(mf, PitchCommand<float>{0.1f, 0.25f, 0.0f}, 36, nullptr, nullptr, hf));
  EXPECT_NEAR(hf.collective, hd.collective, 1e-6);
  EXPECT_NEAR(hf.cyclic_amplitude, hd.cyclic_amplitude, 1e-6);
  EXPECT_NEAR(hf.amplitude[2], hd.amplitude[2], 1e-6);
  hd.samples = -5;
  EXPECT_EQ(pitch_curve(md, PitchCommand<double>{}, 3, nullptr, nullptr, hd).error, Error::invalid_argument);
  EXPECT_EQ(hd.samples, -5);
  EXPECT_EQ(pitch_curve(md, PlatePose<double>{0, NAN, 0}, 8, nullptr, nullptr, hd).error, Error::non_finite_input);
  EXPECT_EQ(pitch_curve(md, PitchCommand<double>{1.5707963, -1.5707963, 0}, 8, nullptr, nullptr, hd).error,
            Error::command_unreachable);
}

}  // namespace
}  // namespace swashplate

namespace swashplate {
namespace {

// A tolerance below the double spacing must not hang the bisection.
TEST(Workspace, TinyToleranceTerminates) {
  const Model<double> m;
  WorkspaceOptions o;
  o.tolerance = 1e-300;
  CyclicLimit lim;
  ASSERT_TRUE(cyclic_limit(m, 0.0, 0.0, o, lim));
  WorkspaceOptions ref;
  CyclicLimit lim_ref;
  ASSERT_TRUE(cyclic_limit(m, 0.0, 0.0, ref, lim_ref));
  EXPECT_NEAR(lim.max_cyclic, lim_ref.max_cyclic, 2 * ref.tolerance);
}

}  // namespace
}  // namespace swashplate
