// The linear mixing law (core/linear_mixer.hpp): its coefficients against finite differences of the exact mixer, the arm corrections.
#include <gtest/gtest.h>

#include <cmath>

#include "support/alloc_counter.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/linear_mixer.hpp"
#include "swashplate/core/mixer.hpp"

namespace swashplate {
namespace {


[[maybe_unused]] PitchCommand<double> cyclic_command(double t0, double a, double psi) {
  return {t0, t0 + a * std::cos(psi), t0 + a * std::sin(psi)};
}

[[maybe_unused]] Vec3<double> as_vec(const PitchCommand<double>& c) { return {c.collective, c.az0, c.az90}; }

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
}  // namespace
}  // namespace swashplate
