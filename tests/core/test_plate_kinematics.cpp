// NR-SM inverse kinematics, J_NR, the bias xi, pose rates and accelerations.
//
// The references are independent of the core: rod closures are recomputed
// from MODEL.md's formulas in support/reference.hpp (not geometry.hpp), the
// Jacobian and the bias against five-point finite differences of
// servo_angles(), pose rates and accelerations against finite differences of
// the direct kinematics, unreachable amounts against a brute-force
// point-to-circle distance.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>

#include "support/fd.hpp"
#include "support/printers.hpp"
#include "support/reference.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/plate_kinematics.hpp"

using namespace swashplate;
using swashplate::test::d1;
using swashplate::test::d2;
using swashplate::test::Sweep;

namespace {

const Model<double> kModel;
const ref::Mech kRef;

PoseTrig<double> trig_of(const PlatePose<double>& x) {
  return {x.h, std::cos(x.alpha), std::sin(x.alpha), std::cos(x.beta), std::sin(x.beta)};
}

PlatePose<double> at(const Vec3<double>& v) { return PlatePose<double>::from(v); }

// Servo angles as a vector; fails the test (and returns NaN) if the IK fails.
Vec3<double> ik(const Vec3<double>& x) {
  ServoAngles<double> phi;
  const Status<double> s = servo_angles(kModel, at(x), phi);
  EXPECT_TRUE(s.ok()) << s << " at " << at(x);
  if (!s) return Vec3<double>::Constant(std::numeric_limits<double>::quiet_NaN());
  return phi.phi;
}

// Relative error of a against b, scaled by the larger of |b| and `floor`.
double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double floor) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), floor);
}

}  // namespace

TEST(NrKinematics, ReferenceConfiguration) {
  // x = 0 => phi = 0 (closed form: cos phi = 1, sin phi = HL - LH = 0 exactly up to rounding).
  ServoAngles<double> phi;
  ASSERT_TRUE(servo_angles(kModel, PlatePose<double>{}, phi).ok());
  EXPECT_LE(phi.phi.cwiseAbs().maxCoeff(), 4.5e-16);  // a few ulp of 1
  // phi = 0 => x = 0 (the working mode), by continuation and by tracking from 0.
  PlatePose<double> x{1, 1, 1};
  ASSERT_TRUE(direct_kinematics(kModel, ServoAngles<double>{}, x).ok());
  EXPECT_LE(std::abs(x.h), 1e-16 * kRef.l);
  EXPECT_LE(std::abs(x.alpha) + std::abs(x.beta), 1e-15);
  // ... and the equivalence is locally strict: J_NR(0) is invertible, so no
  // other pose near 0 maps to phi = 0.
  Mat3<double> J;
  double cond = 0;
  ASSERT_TRUE(nr_jacobian(kModel, PlatePose<double>{}, ServoAngles<double>{}, J, &cond).ok());
  EXPECT_GT(std::abs(J.determinant()), 0.0);
  EXPECT_LT(cond, 1e3);
  Sweep s(11);
  for (int i = 0; i < 200; ++i) {
    const PlatePose<double> y = test::random_pose(s, 1e-4, 1e-3, 1e-3);
    ServoAngles<double> p;
    ASSERT_TRUE(servo_angles(kModel, y, p).ok()) << s.note(i);
    EXPECT_GT(p.phi.cwiseAbs().maxCoeff(), 0.0) << s.note(i);
  }
}

TEST(NrKinematics, RodsCloseOnTheReferenceBranch) {
  // For every reachable pose of the working region, |B_i - C_i| = l_BC
  // recomputed from MODEL.md. Tolerance 1e-16 m (1.7e-15 l): the rounding of
  // |B - C| with coordinates ~0.1 m (ulp 1.4e-17 m) plus phi rounded to ~1 ulp
  // times L. Branch: the reference branch is the one with e_i . dC_i/dphi_i > 0
  // (at x = 0, e = (0, H, 0) and dC/dphi = (0, L, 0)); the other root of the
  // closure has the opposite sign. The box |h| <= 10 mm, |alpha|, |beta| <=
  // 0.3 rad has corners the rods cannot reach: those must be reported as
  // lower_rod_unreachable (checked in detail below) and are counted.
  Sweep s(12);
  double worst = 0;
  int unreachable = 0;
  for (int i = 0; i < 5000; ++i) {
    const PlatePose<double> x = test::random_pose(s);
    ServoAngles<double> phi;
    const Status<double> st = servo_angles(kModel, x, phi);
    if (!st) {
      EXPECT_EQ(st.error, Error::lower_rod_unreachable) << s.note(i);
      ++unreachable;
      continue;
    }
    // Also through the PoseTrig overload (the mixer's path): the same angles.
    ServoAngles<double> phi2;
    ASSERT_TRUE(servo_angles(kModel, trig_of(x), phi2).ok()) << s.note(i);
    EXPECT_EQ(phi.phi, phi2.phi) << s.note(i);
    for (int k = 0; k < 3; ++k) {
      const double err = kRef.rod_error(k, x.h, x.alpha, x.beta, phi[k]);
      worst = std::max(worst, std::abs(err));
      EXPECT_LE(std::abs(err), 1e-16) << "rod " << k + 1 << " " << s.note(i);
      EXPECT_GT(kRef.rocker_cos(k, x.h, x.alpha, x.beta, phi[k]), 0.0)
          << "rod " << k + 1 << " on the other branch, " << s.note(i);
    }
  }
  EXPECT_LT(unreachable, 500);  // ~2 % of this box lies beyond the rods' reach
  std::cout << "[ measured ] worst lower-rod closure error " << worst << " m over " << 5000 - unreachable
            << " poses (" << unreachable << " unreachable, skipped)\n";
}

namespace {

// A reachable pose of the working region, with its servo angles and the
// smallest rocker/rod cosine c (support/reference.hpp); poses closer than
// c = 0.2 to a rocker singularity (11.5 deg) are drawn again and counted:
// finite differences there need steps and tolerances that say nothing.
struct Sample {
  PlatePose<double> x;
  ServoAngles<double> phi;
  double c;
};
Sample well_conditioned_pose(Sweep& s, int& redrawn) {
  for (;;) {
    Sample o{test::random_pose(s), {}, 1.0};
    if (!servo_angles(kModel, o.x, o.phi)) {
      ++redrawn;
      continue;
    }
    for (int k = 0; k < 3; ++k) o.c = std::min(o.c, kRef.rocker_cos(k, o.x.h, o.x.alpha, o.x.beta, o.phi[k]));
    if (o.c >= 0.2) return o;
    ++redrawn;
  }
}

}  // namespace

TEST(NrKinematics, JacobianMatchesCentralDifferences) {
  // Five-point differences of servo_angles along each pose coordinate. The
  // higher derivatives of phi(x) grow like powers of 1/c (c: the smallest
  // rocker/rod cosine), so the steps shrink with c^2: 4e-4 c^2 rad in the
  // angles and 8e-6 c^2 m in h. Measured error (relative to the column's
  // largest entry): ~3e-12 at c ~ 1 growing to ~3e-11 at c = 0.2; tolerance
  // 5e-12 / c^4 (5e-12 .. 3e-9, about 3x the measured worst).
  Sweep s(13);
  double worst = 0, worst_scaled = 0;
  int redrawn = 0;
  for (int i = 0; i < 1000; ++i) {
    const Sample p = well_conditioned_pose(s, redrawn);
    const PlatePose<double>& x = p.x;
    Mat3<double> J;
    double cond = 0;
    const Status<double> st = nr_jacobian(kModel, x, p.phi, J, &cond);
    ASSERT_TRUE(st.ok()) << st << " " << s.note(i);
    EXPECT_TRUE(std::isfinite(cond) && cond >= 1.0) << s.note(i);
    const double sa = 4e-4 * p.c * p.c, step[3] = {sa / 50, sa, sa};
    const double tol = 5e-12 / std::pow(p.c, 4);
    for (int j = 0; j < 3; ++j) {
      const Vec3<double> col = d1([&](double t) { Vec3<double> y = x.vec(); y[j] += t; return ik(y); }, 0.0, step[j]);
      const double e = rel(J.col(j), col, 1e-3);
      worst = std::max(worst, e);
      worst_scaled = std::max(worst_scaled, e / tol);
      EXPECT_LE(e, tol) << "column " << j << " c " << p.c << "\nJ:  " << J.col(j).transpose()
                        << "\nFD: " << col.transpose() << "\n" << s.note(i);
    }
    // The NrLoops overload gives the same matrix.
    NrLoops<double> L;
    evaluate_loops(kModel, trig_of(x), p.phi, L);
    Mat3<double> J2;
    ASSERT_TRUE(nr_jacobian(L, J2).ok()) << s.note(i);
    EXPECT_EQ(J, J2) << s.note(i);
  }
  std::cout << "[ measured ] worst J_NR vs five-point FD (relative) " << worst << ", worst error/tolerance "
            << worst_scaled << " (" << redrawn << " poses redrawn)\n";
}

TEST(NrKinematics, BiasMatchesSecondDifferences) {
  // Along x(t) = x0 + v t + a t^2/2: phi_ddot(0) = J_NR a + xi(x0, v), with
  // phi_ddot from seven-point second differences of servo_angles(x(t)).
  // Rates up to 0.1 m/s and 6 rad/s, accelerations up to 5 m/s^2 and
  // 300 rad/s^2 (beyond the paper's motion). Time step: the plate moves by at
  // most 5e-3 c^2 rad (or h by 5e-3 c^2 * 20 mm) per step. Error budget:
  // rounding ~6 eps |phi| / dt^2, truncation dt^6 f^(8)/560; measured ~2e-10
  // (relative to max(|phi_ddot|, 1 rad/s^2)) at c ~ 1 and ~2e-8 at c = 0.2.
  // Tolerance 1e-9 / c^4 (measured up to 0.4 of it over a dozen seeds). The first derivative J v is checked on the way.
  Sweep s(14);
  double worst = 0, worst_v = 0, worst_scaled = 0;
  int redrawn = 0;
  for (int i = 0; i < 1000; ++i) {
    const Sample p = well_conditioned_pose(s, redrawn);
    const Vec3<double> x0 = p.x.vec();
    const Vec3<double> v(s.uniform(-0.1, 0.1), s.uniform(-6, 6), s.uniform(-6, 6));
    const Vec3<double> a(s.uniform(-5, 5), s.uniform(-300, 300), s.uniform(-300, 300));
    auto phi_t = [&](double t) { return ik(x0 + v * t + a * (t * t / 2)); };
    Mat3<double> J;
    Vec3<double> xi;
    ASSERT_TRUE(nr_jacobian(kModel, p.x, p.phi, J).ok()) << s.note(i);
    const Status<double> st = nr_bias(kModel, p.x, p.phi, v, xi);
    ASSERT_TRUE(st.ok()) << st << " " << s.note(i);
    const double speed = std::max({std::abs(v[0]) / 0.02, std::abs(v[1]), std::abs(v[2]), std::sqrt(std::abs(a[0]) / 0.02),
                                   std::sqrt(std::abs(a[1])), std::sqrt(std::abs(a[2]))});
    const double dt = 5e-3 * p.c * p.c / speed;
    const Vec3<double> fd2 = d2(phi_t, 0.0, dt);
    const Vec3<double> fd1 = d1(phi_t, 0.0, dt / 5);
    const Vec3<double> an = J * a + xi;
    const double e = rel(an, fd2, 1.0), tol = 1e-9 / std::pow(p.c, 4);
    const double ev = rel(J * v, fd1, 1.0);  // relative to max(|phi_dot|, 1 rad/s)
    worst = std::max(worst, e);
    worst_v = std::max(worst_v, ev);
    worst_scaled = std::max(worst_scaled, e / tol);
    EXPECT_LE(e, tol) << "c " << p.c << "\nJ a + xi = " << an.transpose() << "\nFD       = " << fd2.transpose()
                      << "\n" << s.note(i);
    EXPECT_LE(ev, 5e-11 / std::pow(p.c, 4)) << s.note(i);  // 5-point, step dt/5
    // The loops overload agrees.
    NrLoops<double> L;
    evaluate_loops(kModel, trig_of(p.x), p.phi, L);
    Vec3<double> xi2;
    ASSERT_TRUE(nr_bias(L, v, xi2).ok());
    EXPECT_EQ(xi, xi2) << s.note(i);
  }
  std::cout << "[ measured ] worst (J a + xi) vs second differences (relative) " << worst << ", error/tolerance "
            << worst_scaled << "; J v vs first differences " << worst_v << " (" << redrawn << " redrawn)\n";
}

TEST(NrKinematics, PoseRatesAndAccelerationsInvertJacobianAndBias) {
  // nr_pose_rates / nr_pose_accelerations solve phi_dot = J x_dot and
  // phi_ddot = J x_ddot + xi(x_dot) for the pose rates: feeding them J v and
  // J a + xi(v) must give back v and a. Tolerance 1e-13 relative (h scaled by
  // r so all three are comparable): a 3x3 solve with scaled condition < 1e2.
  Sweep s(15);
  double worst = 0;
  int redrawn = 0;
  for (int i = 0; i < 2000; ++i) {
    const Sample p = well_conditioned_pose(s, redrawn);
    const Vec3<double> v(s.uniform(-0.1, 0.1), s.uniform(-6, 6), s.uniform(-6, 6));
    const Vec3<double> a(s.uniform(-5, 5), s.uniform(-300, 300), s.uniform(-300, 300));
    NrLoops<double> L;
    evaluate_loops(kModel, trig_of(p.x), p.phi, L);
    Mat3<double> J;
    Vec3<double> xi;
    ASSERT_TRUE(nr_jacobian(L, J).ok()) << s.note(i);
    ASSERT_TRUE(nr_bias(L, v, xi).ok()) << s.note(i);
    Vec3<double> xd, xd2, xdd;
    const Vec3<double> phid = J * v, phidd = J * a + xi;
    ASSERT_TRUE(nr_pose_rates(L, phid, xd).ok()) << s.note(i);
    ASSERT_TRUE(nr_pose_accelerations(L, phid, phidd, xd2, xdd).ok()) << s.note(i);
    const Vec3<double> sc(1.0 / kRef.r, 1.0, 1.0);
    const double e = std::max({rel(xd.cwiseProduct(sc), v.cwiseProduct(sc), 1e-6),
                               rel(xd2.cwiseProduct(sc), v.cwiseProduct(sc), 1e-6),
                               rel(xdd.cwiseProduct(sc), a.cwiseProduct(sc), 1e-6)});
    worst = std::max(worst, e);
    EXPECT_LE(e, 1e-13) << "v " << v.transpose() << " -> " << xd.transpose() << "\na " << a.transpose() << " -> "
                        << xdd.transpose() << "\n" << s.note(i);
  }
  std::cout << "[ measured ] worst pose rate/acceleration inversion (relative) " << worst << "\n";
}

TEST(NrKinematics, PoseRatesMatchDifferencesOfDirectKinematics) {
  // Independent of J and xi: along phi(t) = phi0 + w t + b t^2/2 the pose x(t)
  // from track_pose (converged to a 6e-16 m residual), differentiated by five-
  // and seven-point differences, must equal nr_pose_accelerations(phi_dot = w,
  // phi_ddot = b). Servo rates up to 8 rad/s, accelerations up to
  // 400 rad/s^2; time step: servos move by 2e-3 c^2 rad per step (first
  // derivative) and 1e-2 c^2 (second: the pose is only known to the Newton
  // tolerance, ~1e-14 relative, so rounding ~6e-14/dt^2 favours a long
  // step). h is scaled by 1/r to compare in rad. Tolerances: 5e-11/c^4
  // (rates) and 2e-9/c^4 (accelerations), relative; measured 7e-12 and 7e-10.
  Sweep s(16);
  double worst_v = 0, worst_a = 0;
  int redrawn = 0;
  for (int i = 0; i < 300; ++i) {
    const Sample p = well_conditioned_pose(s, redrawn);
    const Vec3<double> w(s.uniform(-8, 8), s.uniform(-8, 8), s.uniform(-8, 8));
    const Vec3<double> b(s.uniform(-400, 400), s.uniform(-400, 400), s.uniform(-400, 400));
    auto x_t = [&](double t) {
      ServoAngles<double> q;
      q.phi = p.phi.phi + w * t + b * (t * t / 2);
      PlatePose<double> y;
      const Status<double> st = track_pose(kModel, q, p.x, y);
      EXPECT_TRUE(st.ok()) << st;
      return Vec3<double>(y.h / kRef.r, y.alpha, y.beta);
    };
    NrLoops<double> L;
    evaluate_loops(kModel, trig_of(p.x), p.phi, L);
    Vec3<double> xd, xdd;
    ASSERT_TRUE(nr_pose_accelerations(L, w, b, xd, xdd).ok()) << s.note(i);
    xd[0] /= kRef.r;
    xdd[0] /= kRef.r;
    const double speed = std::max(w.cwiseAbs().maxCoeff(), std::sqrt(b.cwiseAbs().maxCoeff()));
    const double c4 = std::pow(p.c, 4);
    const Vec3<double> fd1 = d1(x_t, 0.0, 2e-3 * p.c * p.c / speed);
    const Vec3<double> fd2 = d2(x_t, 0.0, 1e-2 * p.c * p.c / speed);
    const double ev = rel(xd, fd1, 1e-3), ea = rel(xdd, fd2, 1.0);
    worst_v = std::max(worst_v, ev * c4);
    worst_a = std::max(worst_a, ea * c4);
    EXPECT_LE(ev, 5e-11 / c4) << "analytic " << xd.transpose() << "\nFD       " << fd1.transpose() << "\n" << s.note(i);
    EXPECT_LE(ea, 2e-9 / c4) << "analytic " << xdd.transpose() << "\nFD       " << fd2.transpose() << "\n"
                             << s.note(i);
  }
  std::cout << "[ measured ] worst c^4-scaled error: pose rates vs FD of DK " << worst_v << ", accelerations "
            << worst_a << "\n";
}

TEST(NrKinematics, UnreachablePoseNamesRodAndMismatch) {
  // Over a wide box of poses, the expected outcome is computed by brute force:
  // for each rod the range of |B_i - C_i(phi)| over a full turn of the rocker
  // (3600 samples + golden-section refinement); the first rod whose range
  // misses l_BC must be reported with the amount by which it misses.
  // Tolerance on the amount: 2e-16 m (measured 6e-17: both sides are exact to
  // rounding; the brute-force extrema sit at a flat optimum). Poses within 1e-12 m of the reach boundary
  // are skipped as ambiguous.
  Sweep s(17);
  int count[4] = {0, 0, 0, 0};  // [0]: reachable, [i]: rod i unreachable first
  double worst = 0;
  for (int i = 0; i < 1500; ++i) {
    const PlatePose<double> x{s.uniform(-0.06, 0.06), s.uniform(-1.2, 1.2), s.uniform(-1.2, 1.2)};
    int expect_rod = 0;
    double expect_amount = 0, margin = 1;
    for (int k = 0; k < 3 && expect_rod == 0; ++k) {
      const ref::V3 B = kRef.B(k, x.h, x.alpha, x.beta);
      const ref::Range d = ref::range_over_circle([&](double p) { return (B - kRef.C(k, p)).norm(); });
      const double mis = ref::mismatch(kRef.l, d);
      margin = std::min({margin, std::abs(kRef.l - d.lo), std::abs(kRef.l - d.hi)});
      if (mis != 0) expect_rod = k + 1, expect_amount = mis;
    }
    if (margin < 1e-12) continue;
    ++count[expect_rod];
    ServoAngles<double> phi;
    const Status<double> st = servo_angles(kModel, x, phi);
    if (expect_rod == 0) {
      EXPECT_TRUE(st.ok()) << st << " " << s.note(i);
      continue;
    }
    EXPECT_EQ(st.error, Error::lower_rod_unreachable) << s.note(i);
    EXPECT_EQ(st.index, expect_rod) << s.note(i);
    EXPECT_NEAR(st.amount, expect_amount, 2e-16) << s.note(i);
    EXPECT_NE(st.amount, 0.0) << s.note(i);  // signed: > 0 too long, < 0 too short
    worst = std::max(worst, std::abs(st.amount - expect_amount));
  }
  // The box must exercise every rod (and the reachable case).
  for (int k = 0; k < 4; ++k) EXPECT_GE(count[k], 20) << "outcome " << k;
  std::cout << "[ measured ] reachable " << count[0] << ", rod 1/2/3 unreachable " << count[1] << "/" << count[2]
            << "/" << count[3] << ", worst amount error " << worst << " m\n";
  // Simple cases: plate far above (every rod too short: rod 1 reported,
  // amount = distance to the farthest rocker tip minus l).
  ServoAngles<double> phi;
  const PlatePose<double> up{0.05, 0, 0};
  const Status<double> st = servo_angles(kModel, up, phi);
  EXPECT_EQ(st.error, Error::lower_rod_unreachable);
  EXPECT_EQ(st.index, 1);
  // The circle of rocker tips is centred at A1 = (r + L, 0, 0) with radius L
  // and B1 - A1 = (-L, H + h, 0) lies in its plane: the nearest tip is at
  // |B1 - A1| - L, so the rod is too short by |B1 - A1| - L - l (a negative
  // signed amount, status.hpp).
  EXPECT_NEAR(st.amount, -(std::hypot(kRef.L, kRef.H + 0.05) - kRef.L - kRef.l), 1e-16);
}

TEST(NrKinematics, NonFiniteInputs) {
  // Every non-finite input is refused with non_finite_input; index is the
  // 1-based position of the offending input: the pose fields are 1, 2, 3; a
  // vector argument is identified by the positions of its block (phi: 4..6,
  // x_dot: 7..9).
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  const PlatePose<double> x0{1e-3, 0.1, -0.1};
  ServoAngles<double> phi0;
  ASSERT_TRUE(servo_angles(kModel, x0, phi0).ok());
  const Vec3<double> v0(0.01, 1, -1);
  for (double b : bad) {
    for (int k = 0; k < 3; ++k) {
      Vec3<double> xv = x0.vec();
      xv[k] = b;
      ServoAngles<double> phi = phi0;
      Status<double> st = servo_angles(kModel, at(xv), phi);
      EXPECT_EQ(st.error, Error::non_finite_input);
      EXPECT_EQ(st.index, k + 1);
      EXPECT_EQ(phi.phi, phi0.phi) << "output written on failure";
      Mat3<double> J;
      st = nr_jacobian(kModel, at(xv), phi0, J);
      EXPECT_EQ(st.error, Error::non_finite_input);
      EXPECT_EQ(st.index, k + 1);
      Vec3<double> xi;
      st = nr_bias(kModel, at(xv), phi0, v0, xi);
      EXPECT_EQ(st.error, Error::non_finite_input);
      EXPECT_EQ(st.index, k + 1);

      ServoAngles<double> pb = phi0;
      pb[k] = b;
      st = nr_jacobian(kModel, x0, pb, J);
      EXPECT_EQ(st.error, Error::non_finite_input);
      EXPECT_GE(st.index, 4);
      EXPECT_LE(st.index, 4 + k);
      st = nr_bias(kModel, x0, pb, v0, xi);
      EXPECT_EQ(st.error, Error::non_finite_input);
      EXPECT_GE(st.index, 4);
      EXPECT_LE(st.index, 4 + k);
      Vec3<double> vb = v0;
      vb[k] = b;
      st = nr_bias(kModel, x0, phi0, vb, xi);
      EXPECT_EQ(st.error, Error::non_finite_input);
      EXPECT_GE(st.index, 7);
      EXPECT_LE(st.index, 7 + k);
    }
  }
}

TEST(NrKinematics, RockerSingularIsReported) {
  // A rocker tangent to its rod (e_i . dC_i/dphi_i = 0) is the boundary of
  // that rod's reach, where servo_angles itself is at the edge of failing; the
  // flag is tested on loops with delta_2 forced to exactly 0.
  NrLoops<double> L;
  evaluate_loops(kModel, trig_of(PlatePose<double>{}), ServoAngles<double>{}, L);
  L.delta[1] = 0;  // rocker 2 exactly tangent
  Mat3<double> J;
  Status<double> st = nr_jacobian(L, J);
  EXPECT_EQ(st.error, Error::rocker_singular);
  EXPECT_EQ(st.index, 2);
  Vec3<double> xi, xd, xdd;
  EXPECT_EQ(nr_bias(L, Vec3<double>(0, 1, 0), xi).error, Error::rocker_singular);
  EXPECT_EQ(nr_pose_rates(L, Vec3<double>(0, 1, 0), xd).error, Error::rocker_singular);
  EXPECT_EQ(nr_pose_accelerations(L, Vec3<double>(0, 1, 0), Vec3<double>(0, 0, 0), xd, xdd).error,
            Error::rocker_singular);
}
