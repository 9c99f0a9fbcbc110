// Blade pitch over a revolution and its harmonics (core/pitch_curve.hpp), on
// Table 1 and every template and random mechanism.
#include <gtest/gtest.h>

#include <cmath>

#include "support/printers.hpp"
#include "support/random_mechanism.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/linear_mixer.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/pitch_curve.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate {
namespace {

constexpr double kPi = test::kRefPi;

PitchCommand<double> cyclic_command(double t0, double a, double psi) {
  return {t0, t0 + a * std::cos(psi), t0 + a * std::sin(psi)};
}

TEST(PitchCurve, SamplesAreTheBladePitchAndHitTheCommandAtZeroAndNinety) {
  // Every sample of every blade is blade_pitch at psi_k = 2 pi k / N
  // (1e-14), blade 1 hits theta_az0 and theta_az90 at 0 and 90 deg (1e-13,
  // the mixer's accuracy), and with a relative ring blade j is blade 1 a
  // 1/n_b turn later (1e-13) wherever N is a multiple of n_b.
  for (const test::Rig& r : test::rigs()) {
    SCOPED_TRACE(r.name);
    const PitchCommand<double> d = design_command(r.m);
    const PitchCommand<double> c{d.collective + 0.08, d.az0 + 0.2, d.az90 - 0.04};
    const int nb = r.blades(), N = 48;
    double th[48 * kMaxBlades];
    PitchHarmonics<double> h;
    ASSERT_TRUE(pitch_curve(r.m, c, N, th, h));
    PlatePose<double> x;
    ASSERT_TRUE(plate_pose(r.m, c, Closure::exact, x));
    for (int k = 0; k < N; ++k) {
      BladePitch<double> b;
      ASSERT_TRUE(blade_pitch(r.m, x, 2 * kPi * k / N, Closure::exact, b));
      for (int j = 0; j < nb; ++j) EXPECT_NEAR(th[k * nb + j], b[j], 1e-14) << "sample " << k << " blade " << j + 1;
      if (r.p.rotor.ring_yaw == RingYaw::relative && N % nb == 0)
        for (int j = 1; j < nb; ++j) EXPECT_NEAR(th[k * nb + j], th[((k + j * N / nb) % N) * nb], 1e-13);
    }
    EXPECT_NEAR(th[0], c.az0, 1e-13);
    EXPECT_NEAR(th[12 * nb], c.az90, 1e-13);
    EXPECT_EQ(h.samples, 48);
    EXPECT_EQ(h.harmonics, 16);
    EXPECT_LE(h.min, std::min(c.az0, c.az90));
    EXPECT_GE(h.max, std::max(c.az0, c.az90));
  }
}

TEST(PitchCurve, ALevelPlateGivesAConstantPitch) {
  for (const test::Rig& r : test::rigs()) {
    SCOPED_TRACE(r.name);
    const double t = design_command(r.m).collective + 0.15;
    PitchHarmonics<double> h;
    ASSERT_TRUE(pitch_curve(r.m, PitchCommand<double>{t, t, t}, 32, nullptr, h));
    EXPECT_NEAR(h.collective, t, 1e-14);
    EXPECT_LE(h.cyclic_amplitude, 1e-14);
    EXPECT_LE(h.higher_rms, 1e-14);
    EXPECT_NEAR(h.max - h.min, 0.0, 1e-14);
  }
}

TEST(PitchCurve, HarmonicsOfAPureCommandMatchItToFirstOrder) {
  // Collective e/2, cyclic e at 30 deg about the design command: the mean
  // and first harmonic match the command to O(e^2), and the error falls at
  // least quadratically with e (on Table 1 even cubically). Table 1 with both closures,
  // every other mechanism exact.
  for (const test::Rig& r : test::rigs()) {
    SCOPED_TRACE(r.name);
    const double t0d = design_command(r.m).collective;
    for (Closure v : {Closure::exact, Closure::paper}) {
      if (v == Closure::paper && !r.m.rotor.paper_topology) continue;
      double prev = 0;
      for (double e = 0.16; e > 0.004; e /= 2) {
        const double t0 = t0d + 0.5 * e, a = e, psi = kPi / 6;
        PitchHarmonics<double> h;
        ASSERT_TRUE(pitch_curve(r.m, cyclic_command(t0, a, psi), 64, nullptr, h, v, v));
        const double err = std::max({std::abs(h.collective - t0), std::abs(h.cyclic_cos - a * std::cos(psi)),
                                     std::abs(h.cyclic_sin - a * std::sin(psi))});
        // O(e^2): first-order agreement (the constant 0.5 on Table 1, 1.5 on
        // the other mechanisms, measured up to 0.72 on a random one).
        const double C = r.table1() ? 0.5 : 1.5;
        EXPECT_LT(err, C * e * e) << "e = " << e;
        // Table 1's errors are third order (no second harmonic on its
        // symmetric rotor), so its phase is within e^2; elsewhere the second
        // order of the cyclic allows asin(C e^2 / e) ~ C e.
        EXPECT_NEAR(h.cyclic_phase, psi, r.table1() ? e * e : 1.1 * C * e);
        EXPECT_LT(h.higher_rms, 0.1 * e * e);
        // The order, where the expansion has settled (every halving on Table
        // 1; below 0.04 rad elsewhere: a random mechanism's third-order term
        // still competes at 0.16 rad).
        if (prev > 0 && (r.table1() || e < 0.03))
          EXPECT_GE(std::log2(prev / err), 1.8) << "e = " << e << " " << closure_name(v);
        prev = err;
      }
    }
  }
}

TEST(PitchCurve, FloatAgreesAndArgumentsAreChecked) {
  const Model<double> md;
  const Model<float> mf = md.cast<float>();
  PitchHarmonics<double> hd;
  PitchHarmonics<float> hf;
  ASSERT_TRUE(pitch_curve(md, PitchCommand<double>{0.1, 0.25, 0.0}, 36, nullptr, hd));
  ASSERT_TRUE(pitch_curve(mf, PitchCommand<float>{0.1f, 0.25f, 0.0f}, 36, nullptr, hf));
  EXPECT_NEAR(hf.collective, hd.collective, 1e-6);
  EXPECT_NEAR(hf.cyclic_amplitude, hd.cyclic_amplitude, 1e-6);
  EXPECT_NEAR(hf.amplitude[2], hd.amplitude[2], 1e-6);
  hd.samples = -5;
  EXPECT_EQ(pitch_curve(md, PitchCommand<double>{}, 3, nullptr, hd).error, Error::invalid_argument);
  EXPECT_EQ(hd.samples, -5);
  EXPECT_EQ(pitch_curve(md, PlatePose<double>{0, NAN, 0}, 8, nullptr, hd).error, Error::non_finite_input);
  EXPECT_EQ(pitch_curve(md, PitchCommand<double>{1.5707963, -1.5707963, 0}, 8, nullptr, hd).error,
            Error::command_unreachable);
  Params h3;
  ASSERT_TRUE(mechanism_template("h3-135", h3));
  EXPECT_EQ(pitch_curve(Model<double>(h3), PlatePose<double>{}, 8, nullptr, hd, Closure::paper).error,
            Error::closure_unsupported);
}

}  // namespace
}  // namespace swashplate
