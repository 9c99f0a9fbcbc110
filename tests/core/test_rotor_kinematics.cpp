// R-SM: blade pitch (exact and paper closures), J_R, the bias, the symmetry
// of the two blades, how the two closures differ, and the paper's motion.
//
// References: support/reference.hpp restates MODEL.md's D_i, E_i (exact) and
// eq. 17/24 (paper) without geometry.hpp; J_R and the bias are checked
// against finite differences of blade_pitch().
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>

#include "support/fd.hpp"
#include "support/paper_motion.hpp"
#include "support/printers.hpp"
#include "support/reference.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

using namespace swashplate;
using swashplate::test::d1;
using swashplate::test::d2;
using swashplate::test::Sweep;

namespace {

const Model<double> kModel;
const ref::Mech kRef;
constexpr double kPi = ref::kPi;
constexpr double kDeg = kPi / 180;
const Variant kVariants[] = {Variant::exact, Variant::paper};

const char* name(Variant v) { return v == Variant::exact ? "exact" : "paper"; }

PoseTrig<double> trig_of(const PlatePose<double>& x) {
  return {x.h, std::cos(x.alpha), std::sin(x.alpha), std::cos(x.beta), std::sin(x.beta)};
}

// Blade pitches as a vector at q = (h, alpha, beta, theta_t).
Vec2<double> pitch(const Vec4<double>& q, Variant v) {
  BladePitch<double> b;
  const Status<double> s = blade_pitch(kModel, PlatePose<double>{q[0], q[1], q[2]}, q[3], v, b);
  EXPECT_TRUE(s.ok()) << s;
  if (!s) return Vec2<double>::Constant(std::numeric_limits<double>::quiet_NaN());
  return {b.b1, b.b2};
}

// Smallest horn/rod cosine of both blades (support/reference.hpp), in the
// geometry of the given variant.
double horn_cos(const PlatePose<double>& x, double az, const BladePitch<double>& b, Variant v) {
  double c = 1;
  for (int i = 0; i < 2; ++i)
    c = std::min(c, v == Variant::exact ? kRef.horn_cos(i, x.h, x.alpha, x.beta, az, b[i])
                                        : kRef.paper_horn_cos(i, x.h, x.alpha, x.beta, az, b[i]));
  return c;
}

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double floor) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), floor);
}

// Largest |exact - paper| of blade 1 over a full turn of the rotor (1 deg grid).
double worst_variant_gap(const PlatePose<double>& x) {
  double d = 0;
  for (int k = 0; k < 360; ++k) {
    BladePitch<double> e, p;
    EXPECT_TRUE(blade_pitch(kModel, x, k * kDeg, Variant::exact, e).ok());
    EXPECT_TRUE(blade_pitch(kModel, x, k * kDeg, Variant::paper, p).ok());
    d = std::max(d, std::abs(e.b1 - p.b1));
  }
  return d;
}

}  // namespace

TEST(RKinematics, PitchIsZeroAtReferenceForAnyAzimuth) {
  // x = 0: D sits at (r_R, H) in every blade plane and the horn ball at
  // (L_R, H + H_R): theta_b = 0 closes the loop (l_ED = sqrt((L_R - r_R)^2 + H_R^2)).
  // Tolerance 4.5e-16 rad: a couple of ulp of the unit-size sines and cosines.
  Sweep s(21);
  for (Variant v : kVariants)
    for (int i = 0; i < 400; ++i) {
      const double az = i < 8 ? i * kPi / 4 : s.uniform(-4 * kPi, 4 * kPi);
      BladePitch<double> b{1, 1};
      ASSERT_TRUE(blade_pitch(kModel, PlatePose<double>{}, az, v, b).ok()) << name(v) << " " << s.note(i);
      EXPECT_LE(std::abs(b.b1), 4.5e-16) << name(v) << " az " << az << " " << s.note(i);
      EXPECT_LE(std::abs(b.b2), 4.5e-16) << name(v) << " az " << az << " " << s.note(i);
    }
}

TEST(RKinematics, ExactClosureHolds) {
  // |E_i - D_i| = l_ED with E_i, D_i recomputed from MODEL.md (R_R = R_NR Ry(theta_t),
  // R_bi = Ry(theta_t + (i-1) pi) Rz(theta_bi)). Tolerance 1e-16 m (1.7e-15 l_ED):
  // rounding of |E - D| with coordinates ~0.12 m. Branch: e . dE/dtheta_b > 0,
  // the branch of the reference configuration (there e = (0, H_R, 0) and
  // dE/dtheta = (0, L_R, 0)).
  Sweep s(22);
  double worst = 0;
  for (int i = 0; i < 5000; ++i) {
    const PlatePose<double> x = test::random_pose(s);
    const double az = s.uniform(-kPi, kPi);
    BladePitch<double> b;
    const Status<double> st = blade_pitch(kModel, x, az, Variant::exact, b);
    ASSERT_TRUE(st.ok()) << st << " " << s.note(i);
    for (int k = 0; k < 2; ++k) {
      const double err = kRef.upper_rod_error(k, x.h, x.alpha, x.beta, az, b[k]);
      worst = std::max(worst, std::abs(err));
      EXPECT_LE(std::abs(err), 1e-16) << "blade " << k + 1 << " " << s.note(i);
      EXPECT_GT(kRef.horn_cos(k, x.h, x.alpha, x.beta, az, b[k]), 0.0) << "blade " << k + 1 << " " << s.note(i);
    }
    // The PoseTrig overload gives the same pitches.
    BladePitch<double> b2;
    ASSERT_TRUE(blade_pitch(kModel, trig_of(x), std::cos(az), std::sin(az), Variant::exact, b2).ok());
    EXPECT_EQ(b.b1, b2.b1) << s.note(i);
    EXPECT_EQ(b.b2, b2.b2) << s.note(i);
  }
  std::cout << "[ measured ] worst exact upper-rod closure error " << worst << " m\n";
}

TEST(RKinematics, PaperClosureSatisfiesEq24) {
  // The paper variant solves eq. 24 in each blade plane: with phi_t from
  // eq. 17 at psi = theta_t (blade 1) and theta_t + pi (blade 2),
  // (L_R cos th - r_R cos phi_t)^2 + (L_R sin th + H_R - r_R sin phi_t - h)^2 = l_ED^2.
  // Tolerance 1e-16 m.
  Sweep s(23);
  double worst = 0;
  for (int i = 0; i < 5000; ++i) {
    const PlatePose<double> x = test::random_pose(s);
    const double az = s.uniform(-kPi, kPi);
    BladePitch<double> b;
    const Status<double> st = blade_pitch(kModel, x, az, Variant::paper, b);
    ASSERT_TRUE(st.ok()) << st << " " << s.note(i);
    for (int k = 0; k < 2; ++k) {
      const double err = kRef.paper_rod_error(k, x.h, x.alpha, x.beta, az, b[k]);
      worst = std::max(worst, std::abs(err));
      EXPECT_LE(std::abs(err), 1e-16) << "blade " << k + 1 << " " << s.note(i);
      EXPECT_GT(kRef.paper_horn_cos(k, x.h, x.alpha, x.beta, az, b[k]), 0.0) << "blade " << k + 1 << " " << s.note(i);
    }
  }
  std::cout << "[ measured ] worst paper (eq. 24) closure error " << worst << " m\n";
}

TEST(RKinematics, BladeTwoIsBladeOneHalfATurnLater) {
  // theta_b2(theta_t) = theta_b1(theta_t + pi) (eq. 35), both variants.
  // Tolerance 3e-15 rad: cos(theta_t + pi) and -cos(theta_t) differ by the
  // rounding of theta_t + pi (ulp 8.9e-16 near 2 pi), plus a few ulp of
  // rounding in each pitch (measured up to 1.1e-15 over several seeds).
  Sweep s(24);
  for (Variant v : kVariants)
    for (int i = 0; i < 2000; ++i) {
      const PlatePose<double> x = test::random_pose(s);
      const double az = s.uniform(-kPi, kPi);
      BladePitch<double> b, c;
      ASSERT_TRUE(blade_pitch(kModel, x, az, v, b).ok()) << s.note(i);
      ASSERT_TRUE(blade_pitch(kModel, x, az + kPi, v, c).ok()) << s.note(i);
      EXPECT_NEAR(b.b2, c.b1, 3e-15) << name(v) << " " << s.note(i);
      EXPECT_NEAR(b.b1, c.b2, 3e-15) << name(v) << " " << s.note(i);
    }
}

TEST(RKinematics, JacobianMatchesCentralDifferences) {
  // Five-point differences of blade_pitch in (h, alpha, beta, theta_t), both
  // variants. Steps as for J_NR: 4e-4 c^2 rad and 8e-6 c^2 m, c the smallest
  // horn/rod cosine. Errors are measured relative to the gain of the whole
  // map (largest entry of J with the h column taken per r_R of travel, so all
  // columns are rad/rad): rounding alone is ~1.5 eps |theta| / step ~ 2e-13
  // rad/rad; truncation s^4 f^(5)/30. Tolerance 1e-11 (measured worst ~4e-12).
  Sweep s(25);
  for (Variant v : kVariants) {
    double worst = 0, cmin = 1;
    for (int i = 0; i < 1000; ++i) {
      const PlatePose<double> x = test::random_pose(s);
      const double az = s.uniform(-kPi, kPi);
      const Vec4<double> q(x.h, x.alpha, x.beta, az);
      Mat24<double> J;
      const Status<double> st = rotor_jacobian(kModel, x, az, v, J);
      ASSERT_TRUE(st.ok()) << st << " " << s.note(i);
      BladePitch<double> b;
      ASSERT_TRUE(blade_pitch(kModel, x, az, v, b).ok());
      const double c = horn_cos(x, az, b, v);
      cmin = std::min(cmin, c);
      const double sa = 4e-4 * c * c, step[4] = {sa / 50, sa, sa, sa};
      Mat24<double> Js = J;
      Js.col(0) *= kRef.rR;
      const double gain = Js.cwiseAbs().maxCoeff();
      for (int j = 0; j < 4; ++j) {
        const Vec2<double> col = d1([&](double t) { Vec4<double> y = q; y[j] += t; return pitch(y, v); }, 0.0, step[j]);
        const double e = (J.col(j) - col).cwiseAbs().maxCoeff() * (j == 0 ? kRef.rR : 1.0) / gain;
        worst = std::max(worst, e);
        EXPECT_LE(e, 1e-11) << name(v) << " column " << j << "\nJ:  " << J.col(j).transpose()
                            << "\nFD: " << col.transpose() << "\n" << s.note(i);
      }
      // The loops overload gives the same matrix.
      RotorLoops<double> L;
      ASSERT_TRUE(blade_pitch(kModel, trig_of(x), std::cos(az), std::sin(az), v, b, &L).ok());
      Mat24<double> J2;
      ASSERT_TRUE(rotor_jacobian(L, J2).ok());
      EXPECT_EQ(J, J2) << s.note(i);
    }
    std::cout << "[ measured ] " << name(v) << ": worst J_R vs five-point FD (relative) " << worst
              << ", smallest horn/rod cosine " << cmin << "\n";
  }
}

TEST(RKinematics, BiasMatchesSecondDifferences) {
  // Along q(t) = q0 + qd t + qdd t^2/2 in (h, alpha, beta, theta_t):
  // theta_b_ddot(0) = J_R qdd + xi(q0, qd). Rotor speed 5 pi rad/s +- 50 %,
  // rotor acceleration up to 100 rad/s^2, plate rates and accelerations as
  // for the NR-SM. Seven-point second differences with the rotor/plate
  // moving at most 5e-3 c^2 rad per step. Errors relative to
  // max(|theta_b_ddot|, 1 rad/s^2) are ~3e-9, dominated by rounding (the fast
  // rotor forces short steps): tolerance 3e-10 + 30 eps / dt^2 / scale
  // (worst error/tolerance printed); J_R qd against first
  // differences (step dt/5) to 5e-11 relative to max(|theta_b_dot|, 1 rad/s).
  Sweep s(26);
  for (Variant v : kVariants) {
    double worst = 0;
    for (int i = 0; i < 1000; ++i) {
      const PlatePose<double> x = test::random_pose(s);
      const double az = s.uniform(-kPi, kPi);
      const Vec4<double> q(x.h, x.alpha, x.beta, az);
      const Vec4<double> qd(s.uniform(-0.1, 0.1), s.uniform(-6, 6), s.uniform(-6, 6), 5 * kPi * s.uniform(0.5, 1.5));
      const Vec4<double> qdd(s.uniform(-5, 5), s.uniform(-300, 300), s.uniform(-300, 300), s.uniform(-100, 100));
      Mat24<double> J;
      Vec2<double> xi;
      ASSERT_TRUE(rotor_jacobian(kModel, x, az, v, J).ok()) << s.note(i);
      const Status<double> st = rotor_bias(kModel, x, az, v, Vec3<double>(qd.head<3>()), qd[3], xi);
      ASSERT_TRUE(st.ok()) << st << " " << s.note(i);
      BladePitch<double> b;
      ASSERT_TRUE(blade_pitch(kModel, x, az, v, b).ok());
      const double c = horn_cos(x, az, b, v);
      double speed = std::abs(qd[0]) / 0.02 + std::sqrt(std::abs(qdd[0]) / 0.02);
      for (int j = 1; j < 4; ++j) speed = std::max(speed, std::abs(qd[j]) + std::sqrt(std::abs(qdd[j])));
      const double dt = 5e-3 * c * c / speed;
      auto f = [&](double t) { return pitch(q + qd * t + qdd * (t * t / 2), v); };
      const Vec2<double> fd = d2(f, 0.0, dt), an = J * qdd + xi;
      // Budget: the stencil's rounding, 6 eps |theta_b| / dt^2 with a few ulp
      // of error in each pitch (30 eps / dt^2 in all), plus 3e-10 relative.
      const double tol = 3e-10 + 30 * std::numeric_limits<double>::epsilon() / (dt * dt) / std::max(an.cwiseAbs().maxCoeff(), 1.0);
      const double e = rel(an, fd, 1.0);
      worst = std::max(worst, e / tol);
      EXPECT_LE(e, tol) << name(v) << "\nJ qdd + xi = " << an.transpose() << "\nFD         = " << fd.transpose()
                          << "\n" << s.note(i);
      EXPECT_LE(rel(J * qd, d1(f, 0.0, dt / 5), 1.0), 5e-11) << name(v) << " " << s.note(i);
      // The loops overload agrees.
      RotorLoops<double> L;
      ASSERT_TRUE(blade_pitch(kModel, trig_of(x), std::cos(az), std::sin(az), v, b, &L).ok());
      Vec2<double> xi2;
      ASSERT_TRUE(rotor_bias(kModel, L, Vec3<double>(qd.head<3>()), qd[3], xi2).ok());
      EXPECT_EQ(xi, xi2) << s.note(i);
    }
    std::cout << "[ measured ] " << name(v) << ": worst (J_R qdd + xi) vs second differences, error/tolerance " << worst
              << "\n";
  }
}

TEST(RKinematics, ExactAndPaperAgreeNearNeutralAndDifferAtLargeTilt) {
  // The two closures differ only by the out-of-blade-plane offset of D, which
  // is second order in the tilt; the rod is perpendicular to that direction
  // at neutral (e ~ H_R e_y, offset along e_t = e_y x e_r), so the offset
  // moves the pitch only at first order in the tilt: the pitch difference is
  // THIRD order. Measured: halving the tilt divides the worst difference
  // over a rotor turn by 8.0 (not 4), at h = 0 and at h = 3 mm. Asserted:
  // ratio in [7.5, 8.5] at small tilt, so the closures agree to second order
  // (a fortiori to first order, and the difference divided by the tilt goes
  // to zero), and at large tilt they differ by more than 0.1 deg.
  Sweep s(27);
  for (int i = 0; i < 6; ++i) {
    const double h = i < 3 ? 0.0 : 3e-3;
    const double dir = s.uniform(-kPi, kPi);
    const double a = std::cos(dir), b = std::sin(dir);
    double prev = 0;
    for (int k = 0; k < 5; ++k) {
      const double tilt = 0.04 / (1 << k);  // 0.04 .. 0.0025 rad
      const double d = worst_variant_gap(PlatePose<double>{h, tilt * a, tilt * b});
      EXPECT_LE(d, 1.0 * tilt * tilt * tilt) << "tilt " << tilt << " " << s.note(i);
      if (k > 0) {
        const double ratio = prev / d;
        EXPECT_GE(ratio, 7.5) << "tilt " << tilt << " h " << h << " " << s.note(i);
        EXPECT_LE(ratio, 8.5) << "tilt " << tilt << " h " << h << " " << s.note(i);
        if (i == 0) std::cout << "[ measured ] exact-paper gap at tilt " << tilt << ": " << d << " rad (ratio " << ratio << ")\n";
      }
      prev = d;
    }
  }
  const double big = worst_variant_gap(PlatePose<double>{0.0, 0.3, 0.3});
  EXPECT_GT(big, 0.1 * kDeg);
  std::cout << "[ measured ] exact-paper gap at alpha = beta = 0.3 rad: " << big / kDeg << " deg\n";
}

TEST(RKinematics, PaperMotionExactVersusPaper) {
  // MODEL.md's numerical example: servo angles of the paper, poses by
  // track_pose from the previous sample (from x = 0 at t = 0), rotor at
  // 5 pi rad/s, t in [0, 2] s at 1 ms. MODEL.md: the plate reaches
  // |h| ~ 8.0 mm, |alpha| ~ 12.2 deg, |beta| ~ 14.5 deg, the blades ~20 deg,
  // and exact and paper pitches differ by up to about 0.36 deg.
  // Asserted: every sample assembles, the extremes within 1.5 % of MODEL.md,
  // the worst exact - paper difference in [0.30, 0.42] deg.
  PlatePose<double> x{};
  double worst = 0, t_worst = 0, hmax = 0, amax = 0, bmax = 0, pmax = 0;
  for (int k = 0; k < test::kPaperSamples; ++k) {
    const double t = k * test::kPaperStep;
    PlatePose<double> y;
    const Status<double> st = track_pose(kModel, test::paper_servo(t), x, y);
    ASSERT_TRUE(st.ok()) << st << " at t = " << t;
    x = y;
    BladePitch<double> e, p;
    ASSERT_TRUE(blade_pitch(kModel, x, test::paper_azimuth(t), Variant::exact, e).ok()) << t;
    ASSERT_TRUE(blade_pitch(kModel, x, test::paper_azimuth(t), Variant::paper, p).ok()) << t;
    const double d = std::max(std::abs(e.b1 - p.b1), std::abs(e.b2 - p.b2));
    if (d > worst) worst = d, t_worst = t;
    hmax = std::max(hmax, std::abs(x.h));
    amax = std::max(amax, std::abs(x.alpha));
    bmax = std::max(bmax, std::abs(x.beta));
    pmax = std::max({pmax, std::abs(e.b1), std::abs(e.b2)});
  }
  EXPECT_NEAR(hmax, 8.0e-3, 0.015 * 8.0e-3);
  EXPECT_NEAR(amax / kDeg, 12.2, 0.015 * 12.2);
  EXPECT_NEAR(bmax / kDeg, 14.5, 0.015 * 14.5);
  EXPECT_NEAR(pmax / kDeg, 20.0, 0.015 * 20.0);
  EXPECT_GE(worst / kDeg, 0.30);
  EXPECT_LE(worst / kDeg, 0.42);
  RecordProperty("worst_exact_minus_paper_pitch_deg", std::to_string(worst / kDeg));
  RecordProperty("worst_exact_minus_paper_pitch_t_s", std::to_string(t_worst));
  std::cout << "[ measured ] paper motion: worst |exact - paper| blade pitch " << worst / kDeg << " deg at t = "
            << t_worst << " s; |h| " << hmax * 1e3 << " mm, |alpha| " << amax / kDeg << " deg, |beta| "
            << bmax / kDeg << " deg, |theta_b| " << pmax / kDeg << " deg\n";
}

TEST(RKinematics, UnreachableUpperRodNamesBladeAndMismatch) {
  // Over a wide box the expected outcome comes from brute force: the range of
  // |E_i(theta) - D_i| over a full turn of the horn; the first blade whose
  // range misses l_ED is reported with the amount it misses by (tolerance
  // 2e-16 m). Both variants (the paper one with the planar D of eq. 24).
  Sweep s(28);
  for (Variant v : kVariants) {
    int count[3] = {0, 0, 0};
    for (int i = 0; i < 1500; ++i) {
      const PlatePose<double> x{s.uniform(-0.08, 0.08), s.uniform(-1.2, 1.2), s.uniform(-1.2, 1.2)};
      const double az = s.uniform(-kPi, kPi);
      int expect_blade = 0;
      double expect_amount = 0, margin = 1;
      for (int k = 0; k < 2 && expect_blade == 0; ++k) {
        ref::V3 D;
        if (v == Variant::exact) {
          D = kRef.D_exact(k, x.h, x.alpha, x.beta, az);
        } else {
          const double pt = ref::Mech::slope(x.alpha, x.beta, az + k * kPi);
          D = kRef.O(x.h) + kRef.rR * (ref::Ry(az + k * kPi) * ref::V3(std::cos(pt), 0, 0) +
                                       ref::V3(0, std::sin(pt), 0));
        }
        const ref::Range d = ref::range_over_circle([&](double th) { return (kRef.E(k, az, th) - D).norm(); });
        margin = std::min({margin, std::abs(kRef.lED - d.lo), std::abs(kRef.lED - d.hi)});
        const double mis = ref::mismatch(kRef.lED, d);
        if (mis != 0) expect_blade = k + 1, expect_amount = mis;
      }
      if (margin < 1e-12) continue;
      ++count[expect_blade];
      BladePitch<double> b;
      const Status<double> st = blade_pitch(kModel, x, az, v, b);
      if (expect_blade == 0) {
        EXPECT_TRUE(st.ok()) << st << " " << name(v) << " " << s.note(i);
        continue;
      }
      EXPECT_EQ(st.error, Error::upper_rod_unreachable) << name(v) << " " << s.note(i);
      EXPECT_EQ(st.index, expect_blade) << name(v) << " " << s.note(i);
      EXPECT_NEAR(st.amount, expect_amount, 2e-16) << name(v) << " " << s.note(i);
    }
    for (int k = 0; k < 3; ++k) EXPECT_GE(count[k], 20) << name(v) << " outcome " << k;
    std::cout << "[ measured ] " << name(v) << ": reachable " << count[0] << ", blade 1/2 unreachable " << count[1]
              << "/" << count[2] << "\n";
  }
}

TEST(RKinematics, NonFiniteInputs) {
  // Pose fields are inputs 1..3, the azimuth 4, the rates (x_dot, theta_t_dot)
  // the block 5..8.
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  const PlatePose<double> x0{1e-3, 0.1, -0.1};
  const Vec3<double> v0(0.01, 1, -1);
  for (Variant v : kVariants)
    for (double b : bad) {
      BladePitch<double> out;
      Mat24<double> J;
      Vec2<double> xi;
      for (int k = 0; k < 3; ++k) {
        Vec3<double> xv = x0.vec();
        xv[k] = b;
        const PlatePose<double> xb = PlatePose<double>::from(xv);
        for (const Status<double>& st : {blade_pitch(kModel, xb, 0.3, v, out), rotor_jacobian(kModel, xb, 0.3, v, J),
                                         rotor_bias(kModel, xb, 0.3, v, v0, 15.7, xi)}) {
          EXPECT_EQ(st.error, Error::non_finite_input);
          EXPECT_EQ(st.index, k + 1);
        }
        Vec3<double> vb = v0;
        vb[k] = b;
        const Status<double> st = rotor_bias(kModel, x0, 0.3, v, vb, 15.7, xi);
        EXPECT_EQ(st.error, Error::non_finite_input);
        EXPECT_GE(st.index, 5);
        EXPECT_LE(st.index, 5 + k);
      }
      for (const Status<double>& st : {blade_pitch(kModel, x0, b, v, out), rotor_jacobian(kModel, x0, b, v, J),
                                       rotor_bias(kModel, x0, b, v, v0, 15.7, xi)}) {
        EXPECT_EQ(st.error, Error::non_finite_input);
        EXPECT_EQ(st.index, 4);
      }
      const Status<double> st = rotor_bias(kModel, x0, 0.3, v, v0, b, xi);
      EXPECT_EQ(st.error, Error::non_finite_input);
      EXPECT_GE(st.index, 5);
      EXPECT_LE(st.index, 8);
    }
}

TEST(RKinematics, BladeSingularIsReported) {
  // A horn tangent to its rod (e . dE/dtheta_b = 0) is the edge of the rod's
  // reach; the flag is tested on loops with delta forced to 0 for blade 2.
  for (Variant v : kVariants) {
    RotorLoops<double> L;
    BladePitch<double> b;
    ASSERT_TRUE(blade_pitch(kModel, trig_of(PlatePose<double>{}), 1.0, 0.0, v, b, &L).ok());
    L.blade[1].delta = 0;
    Mat24<double> J;
    Status<double> st = rotor_jacobian(L, J);
    EXPECT_EQ(st.error, Error::blade_singular);
    EXPECT_EQ(st.index, 2);
    Vec2<double> xi;
    st = rotor_bias(kModel, L, Vec3<double>(0, 1, 0), 15.7, xi);
    EXPECT_EQ(st.error, Error::blade_singular);
    EXPECT_EQ(st.index, 2);
  }
}
