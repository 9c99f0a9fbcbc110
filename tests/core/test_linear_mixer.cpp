// The linear mixing law (core/linear_mixer.hpp): its coefficients against
// finite differences of the exact mixer, the lever ratios of Table 1, and the
// arm corrections; on Table 1 and every template and random mechanism.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "support/alloc_counter.hpp"
#include "support/printers.hpp"
#include "support/random_mechanism.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/linear_mixer.hpp"
#include "swashplate/core/mixer.hpp"

namespace swashplate {
namespace {

Vec3<double> as_vec(const PitchCommand<double>& c) { return {c.collective, c.az0, c.az90}; }

// d phi / d cmd by 4th-order central differences of the exact mixer.
Eigen::Matrix<double, 4, 3> mixer_jacobian_fd(const Model<double>& m, Closure v, const PitchCommand<double>& about,
                                               double h) {
  Eigen::Matrix<double, 4, 3> J;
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
  // Step 1e-3 rad: truncation h^4 f^(5)/30 ~ 1e-13, rounding ~ eps/h; the
  // tolerance 1e-9 rad/rad (Table 1, both closures, at the design command
  // and two offsets; every other mechanism, exact, at the design command and
  // one offset, 2e-9 of its largest coefficient). phi* = mix(cmd*) to 1e-15.
  double worst = 0;
  for (const test::Rig& r : test::rigs()) {
    SCOPED_TRACE(r.name);
    const PitchCommand<double> d = design_command(r.m);
    std::vector<PitchCommand<double>> points = {d, {d.collective + 0.1, d.az0 + 0.18, d.az90 + 0.03}};
    if (r.table1()) points.push_back({-0.15, -0.2, -0.05});
    for (Closure v : {Closure::exact, Closure::paper}) {
      if (v == Closure::paper && !r.m.rotor.paper_topology) continue;
      for (const auto& about : points) {
        LinearMixer<double> law;
        ServoAngles<double> phi;
        if (!mix(r.m, about, v, phi)) continue;  // an offset beyond this mechanism's travel
        ASSERT_TRUE(linearize(r.m, v, law, about));
        const Eigen::Matrix<double, 4, 3> fd = mixer_jacobian_fd(r.m, v, about, 1e-3);
        // Relative to the largest coefficient for the other mechanisms (up
        // to 5 rad/rad): 2e-9 of it.
        const double e = (law.k - fd).cwiseAbs().maxCoeff();
        const double tol = r.table1() ? 1e-9 : 2e-9 * std::max(1.0, law.k.cwiseAbs().maxCoeff());
        worst = std::max(worst, e / tol);
        EXPECT_LE(e, tol) << closure_name(v) << "\n" << law.k << "\n" << fd;
        EXPECT_LE((law.phi_about.phi - phi.phi).cwiseAbs().maxCoeff(), 1e-15);
        EXPECT_EQ(law.servo_count, r.n());
        EXPECT_TRUE(law.k.bottomRows(4 - r.n()).isZero());
      }
    }
    // The default linearisation point is the design command, where phi* = phi_ref.
    LinearMixer<double> law;
    ASSERT_TRUE(linearize(r.m, Closure::exact, law));
    EXPECT_EQ(as_vec(law.about), as_vec(d));
    EXPECT_LE((law.phi_about.phi - r.m.phi_ref.phi).cwiseAbs().maxCoeff(), 1e-14);
  }
  std::cout << "[ measured ] worst linear-law coefficient vs FD of the mixer: " << worst << " of the tolerance\n";
}

TEST(LinearMixer, NeutralCoefficientsFollowTheLeverRatios) {
  // Table 1 at neutral, every rod vertical: the collective raises the plate
  // by L_R dtheta and each rocker tip by L dphi, so k_coll = L_R / L for every
  // servo; cyclic at azimuth 0 tilts the plate by alpha = (L_R / r_R) dtheta,
  // raising B_1 by r alpha: k_0,1 = (r / L)(L_R / r_R), and servos 2, 3 see
  // -1/2 of it; cyclic at 90 deg moves B_2, B_3 by -+cos 30 r beta.
  const Model<double> m;
  LinearMixer<double> law;
  ASSERT_TRUE(linearize(m, Closure::exact, law));
  const Eigen::Matrix<double, 4, 3> f = law.flight_coefficients();
  const double L = 25e-3, r = 44.5e-3, LR = 30e-3, rR = 30e-3;
  const double kc = LR / L, k0 = r / L * LR / rR, c30 = std::sqrt(3.0) / 2;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(f(i, 0), kc, 1e-12);
  EXPECT_NEAR(f(0, 1), k0, 1e-12);
  EXPECT_NEAR(f(1, 1), -k0 / 2, 1e-12);
  EXPECT_NEAR(f(2, 1), -k0 / 2, 1e-12);
  EXPECT_NEAR(f(0, 2), 0, 1e-12);
  EXPECT_NEAR(f(1, 2), -k0 * c30, 1e-12);
  EXPECT_NEAR(f(2, 2), k0 * c30, 1e-12);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(law.arm[i], L, 1e-17);
  // Both forms are the same law.
  const PitchCommand<double> c{0.05, 0.09, -0.02};
  ServoAngles<double> a;
  ASSERT_TRUE(linear_mix(law, c, ArmCorrection::none, a));
  const Vec3<double> flight(c.collective, c.az0 - c.collective, c.az90 - c.collective);
  EXPECT_LE((a.phi - f * flight).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(LinearMixer, ArmCorrections) {
  // The corrections of linear_mixer.hpp, evaluated here from their formulas
  // with the law's own coefficients: phi = asin(sin phi* + cos phi* (k d)) for
  // `asin`, with d the pitch increments, and for `asin_sin` with the horn
  // heights (sin c - sin c*) / cos c*. At Table 1's neutral phi* = 0 (the old
  // forms asin(phi_lin) and asin(k sin c)); elsewhere phi* = phi_ref != 0.
  for (const test::Rig& r : test::rigs()) {
    SCOPED_TRACE(r.name);
    LinearMixer<double> law;
    ASSERT_TRUE(linearize(r.m, Closure::exact, law));
    const PitchCommand<double> d = law.about;
    const PitchCommand<double> c{d.collective + 0.1, d.az0 + 0.2, d.az90 - 0.05};
    ServoAngles<double> lin, arm, horn;
    ASSERT_TRUE(linear_mix(law, c, ArmCorrection::none, lin));
    ASSERT_TRUE(linear_mix(law, c, ArmCorrection::asin, arm));
    ASSERT_TRUE(linear_mix(law, c, ArmCorrection::asin_sin, horn));
    const Vec3<double> dc = as_vec(c) - as_vec(d);
    Vec3<double> ds;
    for (int j = 0; j < 3; ++j) ds[j] = (std::sin(as_vec(c)[j]) - std::sin(as_vec(d)[j])) / std::cos(as_vec(d)[j]);
    const ServoVector<double> kd = law.k * dc, ks = law.k * ds;
    for (int i = 0; i < r.n(); ++i) {
      const double p0 = law.phi_about[i];
      EXPECT_NEAR(lin[i], p0 + kd[i], 1e-15);
      EXPECT_NEAR(arm[i], std::asin(std::sin(p0) + std::cos(p0) * kd[i]), 1e-15);
      EXPECT_NEAR(horn[i], std::asin(std::sin(p0) + std::cos(p0) * ks[i]), 1e-15);
      if (r.table1()) {
        EXPECT_NEAR(arm[i], std::asin(lin[i]), 1e-15);
        EXPECT_NEAR(horn[i], std::asin(ks[i]), 1e-15);
      }
    }
    // Beyond the arm: a failure naming the servo, the output untouched. The
    // input of the largest coefficient k_ij moved by 2.5 / k_ij puts servo
    // i's linearised ball 2.5 arm radii from neutral.
    ServoAngles<double> out;
    out.phi.setConstant(7);
    Eigen::Index bi, bj;
    law.k.cwiseAbs().maxCoeff(&bi, &bj);
    Vec3<double> far = as_vec(d);
    far[bj] += 2.5 / law.k(bi, bj);
    const Status<double> st = linear_mix(law, PitchCommand<double>{far[0], far[1], far[2]}, ArmCorrection::asin, out);
    EXPECT_EQ(st.error, Error::lower_rod_unreachable);
    EXPECT_GE(st.index, 1);
    EXPECT_LE(st.index, r.n());
    EXPECT_GT(st.amount, 0);
    EXPECT_EQ(out.phi, ServoVector<double>::Constant(7));
    EXPECT_EQ(linear_mix(law, PitchCommand<double>{0, NAN, 0}, ArmCorrection::none, out).error,
              Error::non_finite_input);
  }
}

TEST(LinearMixer, FloatCoefficientsAgreeWithDouble) {
  for (const test::Rig& r : test::rigs()) {
    SCOPED_TRACE(r.name);
    const Model<float> mf = r.m.cast<float>();
    LinearMixer<double> ld;
    LinearMixer<float> lf;
    ASSERT_TRUE(linearize(r.m, Closure::exact, ld));
    ASSERT_TRUE(linearize(mf, Closure::exact, lf));
    EXPECT_LE((lf.k.cast<double>() - ld.k).cwiseAbs().maxCoeff(), 1e-5);
  }
}

}  // namespace
}  // namespace swashplate
