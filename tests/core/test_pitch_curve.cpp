// Blade pitch over a revolution and its harmonics (core/pitch_curve.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "support/alloc_counter.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/pitch_curve.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate {
namespace {


[[maybe_unused]] PitchCommand<double> cyclic_command(double t0, double a, double psi) {
  return {t0, t0 + a * std::cos(psi), t0 + a * std::sin(psi)};
}

[[maybe_unused]] Vec3<double> as_vec(const PitchCommand<double>& c) { return {c.collective, c.az0, c.az90}; }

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
