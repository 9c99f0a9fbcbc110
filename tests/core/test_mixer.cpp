// Mixer (R-SM inverse kinematics): pitch command -> plate pose -> servo angles,
// and the tilt-angle conversions of tilt.hpp (paper eq. 17-20).
//
// A command is reproduced when the pose it gives, fed to the forward map
// (blade_pitch, and independently the closures of support/reference.hpp),
// returns the commanded pitches.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>

#include "support/fd.hpp"
#include "support/printers.hpp"
#include "support/reference.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/core/tilt.hpp"

using namespace swashplate;
using swashplate::test::Sweep;

namespace {

const Model<double> kModel;
const ref::Mech kRef;
constexpr double kPi = ref::kPi;
constexpr double kDeg = kPi / 180;
const Variant kVariants[] = {Variant::exact, Variant::paper};
const char* name(Variant v) { return v == Variant::exact ? "exact" : "paper"; }

double blade1(const PlatePose<double>& x, double az, Variant v) {
  BladePitch<double> b;
  const Status<double> s = blade_pitch(kModel, x, az, v, b);
  EXPECT_TRUE(s.ok()) << s;
  return b.b1;
}

// Closure error of blade 1 at azimuth az with pitch th, in the variant's own geometry (m).
double closure(const PlatePose<double>& x, double az, double th, Variant v) {
  return v == Variant::exact ? kRef.upper_rod_error(0, x.h, x.alpha, x.beta, az, th)
                             : kRef.paper_rod_error(0, x.h, x.alpha, x.beta, az, th);
}

}  // namespace

TEST(Mixer, PoseReproducesTheCommands) {
  // Random commands within +-15 deg. For the pose from plate_pose:
  //  - a level plate at the same h gives theta_0 at every azimuth (both blades);
  //  - blade 1 at azimuth 0 gives theta_az0, at azimuth 90 deg theta_az90;
  // through blade_pitch of the same variant (tolerance 1e-14 rad, measured
  // worst printed) and through the independent closures of MODEL.md with the
  // commanded pitch (|E - D| - l_ED within 1e-16 m; the exact closure for
  // `exact`, eq. 24 for `paper`).
  Sweep s(31);
  for (Variant v : kVariants) {
    double worst = 0, worst_closure = 0;
    int nr_unreachable = 0;
    for (int i = 0; i < 3000; ++i) {
      const PitchCommand<double> cmd{s.uniform(-15, 15) * kDeg, s.uniform(-15, 15) * kDeg, s.uniform(-15, 15) * kDeg};
      PlatePose<double> x;
      PoseTrig<double> t;
      const Status<double> st = plate_pose(kModel, cmd, v, x, &t);
      ASSERT_TRUE(st.ok()) << st << " " << name(v) << " " << s.note(i);
      // The trig output (computed without trigonometric calls) matches the pose to 2 ulp.
      EXPECT_EQ(t.h, x.h);
      EXPECT_NEAR(t.ca, std::cos(x.alpha), 4.5e-16) << s.note(i);
      EXPECT_NEAR(t.sa, std::sin(x.alpha), 4.5e-16) << s.note(i);
      EXPECT_NEAR(t.cb, std::cos(x.beta), 4.5e-16) << s.note(i);
      EXPECT_NEAR(t.sb, std::sin(x.beta), 4.5e-16) << s.note(i);

      const PlatePose<double> level{x.h, 0, 0};
      const double az = s.uniform(-kPi, kPi);
      BladePitch<double> bl;
      ASSERT_TRUE(blade_pitch(kModel, level, az, v, bl).ok());
      const double e[4] = {bl.b1 - cmd.collective, bl.b2 - cmd.collective, blade1(x, 0, v) - cmd.az0,
                           blade1(x, kPi / 2, v) - cmd.az90};
      for (int k = 0; k < 4; ++k) {
        worst = std::max(worst, std::abs(e[k]));
        EXPECT_LE(std::abs(e[k]), 1e-14) << name(v) << " check " << k << " " << s.note(i);
      }
      const double c[3] = {closure(level, az, cmd.collective, v), closure(x, 0, cmd.az0, v),
                           closure(x, kPi / 2, cmd.az90, v)};
      for (int k = 0; k < 3; ++k) {
        worst_closure = std::max(worst_closure, std::abs(c[k]));
        EXPECT_LE(std::abs(c[k]), 1e-16) << name(v) << " closure " << k << " " << s.note(i);
      }
      // h is the smaller root of the level-plate closure (eq. 27): the other
      // root lies 2 sqrt(l^2 - (r_R - L_R cos t0)^2) ~ 2 l higher.
      EXPECT_LT(x.h, 0.2 * kRef.lED) << s.note(i);

      // mix = plate_pose then servo_angles.
      ServoAngles<double> phi, phi_ref;
      PlatePose<double> xm;
      const Status<double> sm = mix(kModel, cmd, v, phi, &xm);
      if (!sm) {
        // Large tilts can leave the lower rods' reach (mix says so, like
        // servo_angles) or the servos' travel (Params::servo, +-60 deg).
        const Status<double> si = servo_angles(kModel, t, phi_ref);
        if (sm.error == Error::servo_travel_exceeded) {
          ASSERT_TRUE(si) << s.note(i);
          const int j = sm.index - 1;
          ASSERT_GE(j, 0);
          ASSERT_LT(j, 3);
          const double lim = sm.amount > 0 ? kModel.servo_max[j] : kModel.servo_min[j];
          EXPECT_DOUBLE_EQ(phi_ref[j] - lim, sm.amount) << s.note(i);
          EXPECT_GT(std::abs(phi_ref[j]), std::abs(lim)) << s.note(i);
        } else {
          EXPECT_EQ(sm.error, Error::lower_rod_unreachable) << s.note(i);
          EXPECT_EQ(si.error, sm.error) << s.note(i);
          EXPECT_EQ(si.index, sm.index) << s.note(i);
          EXPECT_EQ(si.amount, sm.amount) << s.note(i);
        }
        ++nr_unreachable;
        continue;
      }
      // Within the travel.
      for (int j = 0; j < 3; ++j) {
        EXPECT_LE(phi[j], kModel.servo_max[j]) << s.note(i);
        EXPECT_GE(phi[j], kModel.servo_min[j]) << s.note(i);
      }
      // mix uses the pose's sines and cosines from plate_pose: identical to
      // servo_angles on that PoseTrig, and within 1e-13 rad of servo_angles on
      // the pose (the trig differs by ~2 ulp, amplified by J_NR).
      ASSERT_TRUE(servo_angles(kModel, t, phi_ref).ok()) << s.note(i);
      EXPECT_EQ(phi.phi, phi_ref.phi) << s.note(i);
      ASSERT_TRUE(servo_angles(kModel, x, phi_ref).ok()) << s.note(i);
      EXPECT_EQ(xm.h, x.h);
      EXPECT_EQ(xm.alpha, x.alpha);
      EXPECT_EQ(xm.beta, x.beta);
      EXPECT_LE((phi.phi - phi_ref.phi).cwiseAbs().maxCoeff(), 1e-13) << s.note(i);
    }
    // Beyond the lower rods' reach or the servos' +-60 deg travel: a minority
    // of this +-15 deg box (measured ~500 of 3000).
    EXPECT_LT(nr_unreachable, 700) << name(v);
    std::cout << "[ measured ] " << name(v) << ": worst commanded-pitch error " << worst
              << " rad, worst closure " << worst_closure << " m (" << nr_unreachable
              << " commands beyond the lower rods' reach)\n";
  }
}

TEST(Mixer, VariantsShareHeightAndAlpha) {
  // h comes from the collective alone and alpha from theta_az0 (at azimuth 0
  // the exact D lies in the blade plane), so both variants give the same h
  // and alpha; they differ in beta only. Tolerance 1e-15.
  Sweep s(32);
  double max_gap = 0;
  for (int i = 0; i < 1000; ++i) {
    const PitchCommand<double> cmd{s.uniform(-15, 15) * kDeg, s.uniform(-15, 15) * kDeg, s.uniform(-15, 15) * kDeg};
    PlatePose<double> xe, xp;
    ASSERT_TRUE(plate_pose(kModel, cmd, Variant::exact, xe).ok()) << s.note(i);
    ASSERT_TRUE(plate_pose(kModel, cmd, Variant::paper, xp).ok()) << s.note(i);
    EXPECT_EQ(xe.h, xp.h) << s.note(i);
    EXPECT_NEAR(xe.alpha, xp.alpha, 1e-15) << s.note(i);
    max_gap = std::max(max_gap, std::abs(xe.beta - xp.beta));
  }
  EXPECT_GT(max_gap, 1e-4);  // the variants do differ in beta at these tilts
  std::cout << "[ measured ] largest exact - paper beta over the commands: " << max_gap / kDeg << " deg\n";
}

TEST(Mixer, NeutralCommandIsReference) {
  for (Variant v : kVariants) {
    PlatePose<double> x{1, 1, 1};
    ServoAngles<double> phi;
    ASSERT_TRUE(mix(kModel, PitchCommand<double>{}, v, phi, &x).ok());
    EXPECT_LE(std::abs(x.h), 1e-17);
    EXPECT_LE(std::abs(x.alpha) + std::abs(x.beta), 1e-15);
    EXPECT_LE(phi.phi.cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(Tilt, SlopeAndConversionsAreConsistent) {
  // slope() is eq. 17 and equals the geometric slope of the plate along
  // d(psi) = Ry(psi) e_x: the in-plate vector d + t e_y has t = -n.d / n_y.
  // tilt_angles: sigma_Z = alpha, sigma_X = phi_t(90 deg); euler_from_tilt
  // inverts it (eq. 20: beta = atan(tan sigma_X cos sigma_Z)).
  // Tolerances: 4e-16 rad for slopes (one atan of a few-ulp ratio), 1e-15 for
  // the round trip.
  Sweep s(33);
  for (int i = 0; i < 5000; ++i) {
    const PlatePose<double> x{0, s.uniform(-1.2, 1.2), s.uniform(-1.2, 1.2)};
    const double psi = s.uniform(-kPi, kPi);
    const ref::V3 n = ref::Mech::R_NR(x.alpha, x.beta) * ref::V3(0, 1, 0);
    const ref::V3 d = ref::Ry(psi) * ref::V3(1, 0, 0);
    const double geometric = std::atan(-n.dot(d) / n[1]);
    EXPECT_NEAR(slope(x, psi), ref::Mech::slope(x.alpha, x.beta, psi), 4e-16) << s.note(i);
    EXPECT_NEAR(slope(x, psi), geometric, 1e-15) << s.note(i);
    const TiltAngles<double> sg = tilt_angles(x);
    EXPECT_NEAR(sg.sigma_z, x.alpha, 4e-16) << s.note(i);
    EXPECT_NEAR(sg.sigma_x, slope(x, kPi / 2), 4e-16) << s.note(i);
    EXPECT_NEAR(sg.sigma_z, slope(x, 0.0), 4e-16) << s.note(i);
    double a, b;
    euler_from_tilt(sg, a, b);
    EXPECT_NEAR(a, x.alpha, 1e-15) << s.note(i);
    EXPECT_NEAR(b, x.beta, 1e-15) << s.note(i);
    EXPECT_NEAR(std::tan(b), std::tan(sg.sigma_x) * std::cos(sg.sigma_z), 1e-15 * (1 + std::abs(std::tan(b))));
  }
}

TEST(Tilt, SlopeDerivativesMatchDifferences) {
  // slope_derivatives: phi_t with its cosine/sine and gradient in (alpha,
  // beta, psi) against five-point differences (step 1e-3 rad, truncation
  // ~1e-13); slope_second_order: v^T (d2 phi_t) v against the second
  // difference of phi_t along (alpha, beta, psi) + v t (step 2e-3, ~1e-10).
  Sweep s(34);
  for (int i = 0; i < 1000; ++i) {
    const Vec3<double> q(s.uniform(-0.5, 0.5), s.uniform(-0.5, 0.5), s.uniform(-kPi, kPi));
    const Vec3<double> v(s.uniform(-1, 1), s.uniform(-1, 1), s.uniform(-1, 1));
    auto phi = [&](const Vec3<double>& y) {
      return Eigen::Matrix<double, 1, 1>(ref::Mech::slope(y[0], y[1], y[2]));
    };
    const PoseTrig<double> t{0, std::cos(q[0]), std::sin(q[0]), std::cos(q[1]), std::sin(q[1])};
    const SlopeDerivatives<double> sd = slope_derivatives(t, std::cos(q[2]), std::sin(q[2]));
    EXPECT_NEAR(sd.phi, phi(q)[0], 4e-16) << s.note(i);
    EXPECT_NEAR(sd.cphi, std::cos(sd.phi), 2e-16) << s.note(i);
    EXPECT_NEAR(sd.sphi, std::sin(sd.phi), 2e-16) << s.note(i);
    for (int j = 0; j < 3; ++j) {
      const double fd = test::d1([&](double h) { Vec3<double> y = q; y[j] += h; return phi(y); }, 0.0, 1e-3)[0];
      EXPECT_NEAR(sd.grad[j], fd, 1e-11) << "component " << j << " " << s.note(i);
    }
    const double so = slope_second_order(t, std::cos(q[2]), std::sin(q[2]), v);
    const double fd2 = test::d2([&](double h) { return phi(q + v * h); }, 0.0, 2e-3)[0];
    EXPECT_NEAR(so, fd2, 1e-9) << s.note(i);
  }
}

TEST(Mixer, UnreachableCommandNamesInputAndMismatch) {
  // A wide box of commands (theta_0 in +-70 deg, theta_az0 and theta_az90 in
  // +-85 deg) on Table 1. The expected outcome is computed step by step by
  // brute force: with h from the collective, the range of |E - D(alpha)|
  // over a full turn of alpha (D = O' + r_R (cos a, sin a, 0)) decides
  // theta_az0; with alpha from there, the range of |E - D(beta)| over a full
  // turn of beta decides theta_az90 (exact: D = O' + r_R R_NR(alpha, beta)
  // e_r(90 deg); paper: the planar D of eq. 24 over a full turn of sigma_X).
  // Reported: the first input without a pose, with the length mismatch of
  // the upper rod; tolerance on the amount 1e-15 m.
  Sweep s(35);
  for (Variant v : kVariants) {
    int count[4] = {0, 0, 0, 0};
    for (int i = 0; i < 2000; ++i) {
      const PitchCommand<double> cmd{s.uniform(-70, 70) * kDeg, s.uniform(-85, 85) * kDeg, s.uniform(-85, 85) * kDeg};
      // theta_0: a level plate at any h has D at (r_R, h) in the blade plane;
      // it closes iff |r_R - L_R cos t0| <= l_ED (always, for Table 1).
      const double dx = kRef.rR - kRef.LR * std::cos(cmd.collective);
      ASSERT_LE(std::abs(dx), kRef.lED);
      const double h = kRef.LR * std::sin(cmd.collective) + kRef.HR - std::sqrt(kRef.lED * kRef.lED - dx * dx);
      int expect_index = 0;
      double expect_amount = 0, margin = 1;
      const ref::V3 E0 = kRef.E(0, 0.0, cmd.az0);
      const ref::Range d0 = ref::range_over_circle(
          [&](double a) { return (E0 - kRef.O(h) - kRef.rR * ref::V3(std::cos(a), std::sin(a), 0)).norm(); });
      margin = std::min({margin, std::abs(kRef.lED - d0.lo), std::abs(kRef.lED - d0.hi)});
      if (ref::mismatch(kRef.lED, d0) != 0) {
        expect_index = 2, expect_amount = ref::mismatch(kRef.lED, d0);
      } else {
        // alpha of the pose (verified by PoseReproducesTheCommands): from a
        // command with the same theta_0 and theta_az0 and a reachable az90.
        PlatePose<double> x;
        bool found = false, az0_off_branch = false;
        for (double az90 : {0.0, cmd.az0, -cmd.az0, 0.5, -0.5, 1.0, -1.0}) {
          const Status<double> st = plate_pose(kModel, PitchCommand<double>{cmd.collective, cmd.az0, az90}, v, x);
          if (st.ok()) {
            found = true;
            break;
          }
          az0_off_branch |= st.error == Error::command_off_branch && st.index <= 2;
        }
        if (az0_off_branch) {
          // Past the horn's dead point (Mixer.AcceptedCommandsAreOnTheWorkingBranch):
          // only far from neutral.
          EXPECT_GT(std::max(std::abs(cmd.collective), std::abs(cmd.az0)), 45 * kDeg) << s.note(i);
          continue;
        }
        ASSERT_TRUE(found) << s.note(i);
        const ref::V3 E90 = kRef.E(0, kPi / 2, cmd.az90);
        const ref::V3 er90 = ref::Ry(kPi / 2) * ref::V3(1, 0, 0);
        const ref::Range d90 = ref::range_over_circle([&](double b) {
          const ref::V3 D = v == Variant::exact
                                ? ref::V3(kRef.O(h) + kRef.rR * ref::Mech::R_NR(x.alpha, b) * er90)
                                : ref::V3(kRef.O(h) + kRef.rR * (std::cos(b) * er90 + std::sin(b) * ref::V3(0, 1, 0)));
          return (E90 - D).norm();
        });
        margin = std::min({margin, std::abs(kRef.lED - d90.lo), std::abs(kRef.lED - d90.hi)});
        if (ref::mismatch(kRef.lED, d90) != 0) expect_index = 3, expect_amount = ref::mismatch(kRef.lED, d90);
      }
      if (margin < 1e-12) continue;
      ++count[expect_index];
      PlatePose<double> x;
      const Status<double> st = plate_pose(kModel, cmd, v, x);
      if (st.error == Error::command_off_branch) {
        // A blade loop closes but past the horn's dead point: only far from neutral.
        const double th[3] = {cmd.collective, cmd.az0, cmd.az90};
        EXPECT_GT(std::abs(th[st.index - 1]), 45 * kDeg) << s.note(i);
        continue;
      }
      if (expect_index == 0) {
        EXPECT_TRUE(st.ok()) << st << " " << name(v) << " " << s.note(i);
        continue;
      }
      EXPECT_EQ(st.error, Error::command_unreachable) << name(v) << " " << s.note(i);
      EXPECT_EQ(st.index, expect_index) << name(v) << " " << s.note(i);
      EXPECT_NEAR(st.amount, expect_amount, 1e-15) << name(v) << " index " << expect_index << " cmd " << cmd.collective
                                                   << " " << cmd.az0 << " " << cmd.az90 << " " << s.note(i);
      ServoAngles<double> phi;
      EXPECT_EQ(mix(kModel, cmd, v, phi).error, Error::command_unreachable) << s.note(i);
    }
    EXPECT_GE(count[0], 20) << name(v);
    EXPECT_GE(count[2], 20) << name(v);
    EXPECT_GE(count[3], 20) << name(v);
    std::cout << "[ measured ] " << name(v) << ": reachable " << count[0] << ", az0 / az90 unreachable " << count[2]
              << " / " << count[3] << "\n";
  }
}

TEST(Mixer, UnreachableCollective) {
  // Table 1 can reach every collective (|r_R - L_R cos t0| <= 60 mm = l_ED).
  // With L_R = 40 mm (and l_ED = sqrt(10^2 + 60^2) mm so the reference still
  // closes) the horn ball's horizontal offset from D, |r_R - L_R cos t0|,
  // exceeds l_ED near t0 = 180 deg: no h closes the level-plate loop, and the
  // (signed) mismatch is l_ED - |r_R - L_R cos t0|: the rod is too short.
  Params p;
  p.geometry.L_R = 40e-3;
  p.geometry.l_ED = std::hypot(10e-3, 60e-3);
  const Model<double> m(p);
  ASSERT_TRUE(m.valid);
  int bad = 0;
  for (int k = 0; k <= 100; ++k) {
    const double t0 = 2.5 + k * (kPi - 2.5) / 100;
    const double gap = std::abs(p.geometry.r_R - p.geometry.L_R * std::cos(t0)) - p.geometry.l_ED;
    if (std::abs(gap) < 1e-12) continue;
    for (Variant v : kVariants) {
      PlatePose<double> x;
      const Status<double> st = plate_pose(m, PitchCommand<double>{t0, 0.0, 0.0}, v, x);
      if (gap < 0) {
        EXPECT_NE(st.index, 1) << st << " t0 " << t0;
        continue;
      }
      ++bad;
      EXPECT_EQ(st.error, Error::command_unreachable) << "t0 " << t0;
      EXPECT_EQ(st.index, 1) << "t0 " << t0;
      EXPECT_NEAR(st.amount, -gap, 1e-16) << "t0 " << t0;  // too short: negative
    }
  }
  EXPECT_GT(bad, 10);
}

TEST(Mixer, NonFiniteCommand) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (Variant v : kVariants)
    for (double b : bad)
      for (int k = 0; k < 3; ++k) {
        PitchCommand<double> cmd{0.05, 0.02, -0.01};
        (k == 0 ? cmd.collective : k == 1 ? cmd.az0 : cmd.az90) = b;
        PlatePose<double> x;
        ServoAngles<double> phi;
        Status<double> st = plate_pose(kModel, cmd, v, x);
        EXPECT_EQ(st.error, Error::non_finite_input);
        EXPECT_EQ(st.index, k + 1);
        st = mix(kModel, cmd, v, phi);
        EXPECT_EQ(st.error, Error::non_finite_input);
        EXPECT_EQ(st.index, k + 1);
      }
}

namespace swashplate {
namespace {

// Over a wide command box (+-100 deg, far past any real blade), every command
// the mixer accepts is reproduced by the direct kinematics of the same
// variant (the blade takes the commanded pitch), and every refused one says
// why. Before the branch check, theta_az0 = 2.0 rad came back as 1.426 rad.
TEST(Mixer, AcceptedCommandsAreOnTheWorkingBranch) {
  const Model<double> m;
  Sweep s(41);
  int accepted = 0, off_branch = 0;
  for (Variant v : {Variant::exact, Variant::paper}) {
    for (int i = 0; i < 4000; ++i) {
      const PitchCommand<double> cmd{s.uniform(-1.75, 1.75), s.uniform(-1.75, 1.75), s.uniform(-1.75, 1.75)};
      PlatePose<double> x;
      const Status<double> st = plate_pose(m, cmd, v, x);
      if (!st) {
        EXPECT_TRUE(st.error == Error::command_unreachable || st.error == Error::command_off_branch) << to_string(st.error);
        off_branch += st.error == Error::command_off_branch;
        continue;
      }
      ++accepted;
      BladePitch<double> b0, b90, lvl;
      if (!blade_pitch(m, x, 0.0, v, b0) || !blade_pitch(m, x, 1.5707963267948966, v, b90)) continue;  // rod limits
      ASSERT_TRUE(blade_pitch(m, PlatePose<double>{x.h, 0, 0}, 0.3, v, lvl)) << s.note(i);
      EXPECT_NEAR(lvl.b1, cmd.collective, 1e-12) << s.note(i);
      EXPECT_NEAR(b0.b1, cmd.az0, 1e-12) << s.note(i);
      EXPECT_NEAR(b90.b1, cmd.az90, 1e-12) << s.note(i);
    }
  }
  EXPECT_GT(accepted, 1000);
  EXPECT_GT(off_branch, 10);
  PlatePose<double> x;
  const Status<double> st = plate_pose(m, PitchCommand<double>{0, 2.0, 0}, Variant::exact, x);
  EXPECT_EQ(st.error, Error::command_off_branch);
  EXPECT_EQ(st.index, 2);
}

}  // namespace
}  // namespace swashplate
