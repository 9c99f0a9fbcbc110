// The non-rotating side: inverse kinematics (servo_angles), the servo
// Jacobian J = d phi / d x, its bias, pose rates and accelerations, on Table 1
// and on every template and seeded random general mechanism.
//
// The references are independent of the core: rod closures and branches are
// recomputed from docs/model.md section 2 in support/mechanism.hpp (not geometry.hpp),
// servo angles by its own root search, the Jacobian and the bias against
// five- and seven-point finite differences of servo_angles(), pose rates and
// accelerations against finite differences of the direct kinematics (or,
// with 4 servos, of the inverse kinematics), unreachable amounts against a
// brute-force point-to-circle distance.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>

#include "support/fd.hpp"
#include "support/mechanism.hpp"
#include "support/printers.hpp"
#include "support/random_mechanism.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/plate_kinematics.hpp"

using namespace swashplate;
using swashplate::test::d1;
using swashplate::test::d2;
using swashplate::test::Sweep;
using swashplate::test::trig_of;

namespace {

const std::vector<test::Rig>& general() { return test::rigs(); }
const test::Rig& table1() { return general().front(); }

PlatePose<double> at(const Vec3<double>& v) { return PlatePose<double>::from(v); }

// Servo angles as a vector; fails the test (and returns NaN) if the IK fails.
ServoVector<double> ik(const Model<double>& m, const Vec3<double>& x) {
  ServoAngles<double> phi;
  const Status<double> s = servo_angles(m, at(x), phi);
  EXPECT_TRUE(s.ok()) << s << " at " << at(x);
  if (!s) return ServoVector<double>::Constant(std::numeric_limits<double>::quiet_NaN());
  return phi.phi;
}

// Relative error of a against b, scaled by the larger of |b| and `floor`.
double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double floor) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), floor);
}

// A reachable pose of the box with its servo angles and the smallest
// |arm/rod cosine| c (support/mechanism.hpp); poses closer than c = 0.2 to a
// serial singularity (11.5 deg) are drawn again and counted: finite
// differences there need steps and tolerances that say nothing.
struct Sample {
  PlatePose<double> x;
  ServoAngles<double> phi;
  double c;
};
Sample well_conditioned_pose(const test::Rig& s, Sweep& sw, const test::PoseBox& box, int& redrawn) {
  for (;;) {
    Sample o{test::random_pose(sw, box), {}, 1.0};
    if (!servo_angles(s.m, o.x, o.phi)) {
      ++redrawn;
      continue;
    }
    for (int k = 0; k < s.n(); ++k)
      o.c = std::min(o.c, std::abs(s.ref.arm_cos(k, o.x.h, o.x.alpha, o.x.beta, o.phi[k])));
    if (o.c >= 0.2) return o;
    ++redrawn;
  }
}

}  // namespace

TEST(PlateKinematics, ReferenceConfigurationOfTable1) {
  // x = 0 => phi = 0 (closed form: cos phi = 1, sin phi = HL - LH = 0 exactly up to rounding).
  const Model<double>& m = table1().m;
  ServoAngles<double> phi;
  ASSERT_TRUE(servo_angles(m, PlatePose<double>{}, phi).ok());
  EXPECT_LE(phi.phi.cwiseAbs().maxCoeff(), 4.5e-16);  // a few ulp of 1
  EXPECT_EQ(phi[3], 0.0);                              // the unused fourth entry
  // phi = 0 => x = 0 (the working mode), by continuation.
  PlatePose<double> x{1, 1, 1};
  ASSERT_TRUE(direct_kinematics(m, ServoAngles<double>{}, x).ok());
  EXPECT_LE(std::abs(x.h), 1e-16 * 0.06);
  EXPECT_LE(std::abs(x.alpha) + std::abs(x.beta), 1e-15);
  // ... and the equivalence is locally strict: J(0) is invertible, so no
  // other pose near 0 maps to phi = 0.
  ServoJacobian<double> J;
  double cond = 0;
  ASSERT_TRUE(servo_jacobian(m, PlatePose<double>{}, ServoAngles<double>{}, J, &cond).ok());
  EXPECT_GT(std::abs(J.topRows<3>().determinant()), 0.0);
  EXPECT_TRUE(J.row(3).isZero());
  EXPECT_LT(cond, 1e3);
  Sweep s(11);
  for (int i = 0; i < 200; ++i) {
    const PlatePose<double> y = test::random_pose(s, 1e-4, 1e-3, 1e-3);
    ServoAngles<double> p;
    ASSERT_TRUE(servo_angles(m, y, p).ok()) << s.note(i);
    EXPECT_GT(p.phi.cwiseAbs().maxCoeff(), 0.0) << s.note(i);
  }
}

TEST(PlateKinematics, DesignPoseGivesTheReferenceAngles) {
  // Every mechanism: servo_angles at the design pose is phi_ref, which is the
  // independent root search's solution of smaller |phi| (1e-13 rad), and the
  // direct kinematics at phi_ref return the design pose (1e-15).
  for (const test::Rig& s : general()) {
    SCOPED_TRACE(s.name);
    ASSERT_TRUE(s.ref.ok);
    ServoAngles<double> phi;
    ASSERT_TRUE(servo_angles(s.m, PlatePose<double>{}, phi).ok());
    for (int i = 0; i < s.n(); ++i) {
      EXPECT_NEAR(phi[i], s.m.phi_ref[i], 1e-15) << i;
      EXPECT_NEAR(phi[i], s.ref.phi_ref[i], 1e-13) << i;
    }
    PlatePose<double> x{1, 1, 1};
    ASSERT_TRUE(direct_kinematics(s.m, s.m.phi_ref, x).ok());
    EXPECT_LE(std::abs(x.h) / s.p.plate.height + std::abs(x.alpha) + std::abs(x.beta), 1e-15) << x;
  }
}

namespace {

// Every reachable pose of the box closes each rod (|B_i - C_i| = l_i from
// support/mechanism.hpp) on the working branch (the sign of e . dC/dphi of
// the design pose). Returns the worst closure error and counts the poses the
// rods cannot reach (reported as lower_rod_unreachable).
double check_closures(const test::Rig& s, Sweep& sw, const test::PoseBox& box, int n, double tol, int& unreachable,
                      int compare_every) {
  double worst = 0, worst_angle = 0;
  for (int i = 0; i < n; ++i) {
    const PlatePose<double> x = test::random_pose(sw, box);
    ServoAngles<double> phi;
    const Status<double> st = servo_angles(s.m, x, phi);
    if (!st) {
      EXPECT_EQ(st.error, Error::lower_rod_unreachable) << sw.note(i);
      ++unreachable;
      continue;
    }
    // Also through the PoseTrig overload (the mixer's path): the same angles.
    ServoAngles<double> phi2;
    EXPECT_TRUE(servo_angles(s.m, trig_of(x), phi2).ok()) << sw.note(i);
    // (The PlatePose overload takes the core's fast sines and cosines, within 2 ulp of
    // libm's; the results agree to that times the problem's condition, 1e-14 rad.)
    EXPECT_LE((phi.phi - phi2.phi).cwiseAbs().maxCoeff(), 1e-14) << sw.note(i);
    for (int k = 0; k < s.n(); ++k) {
      const double err = s.ref.rod_error(k, x.h, x.alpha, x.beta, phi[k]);
      worst = std::max(worst, std::abs(err));
      EXPECT_LE(std::abs(err), tol) << "rod " << k + 1 << " " << sw.note(i);
      EXPECT_GT(s.ref.servo_branch[k] * s.ref.arm_cos(k, x.h, x.alpha, x.beta, phi[k]), 0.0)
          << "rod " << k + 1 << " on the other branch, " << sw.note(i);
      if (i % compare_every == 0) {
        // The independent root search finds the same angle.
        double r = 0;
        EXPECT_TRUE(s.ref.servo_angle(k, x.h, x.alpha, x.beta, r)) << sw.note(i);
        worst_angle = std::max(worst_angle, std::abs(test::wrap(r - phi[k])));
        EXPECT_LE(std::abs(test::wrap(r - phi[k])), 1e-12) << "servo " << k + 1 << " " << sw.note(i);
      }
    }
    for (int k = s.n(); k < kMaxServos; ++k) EXPECT_EQ(phi[k], 0.0);
  }
  std::cout << "[ measured ] " << s.name << ": worst closure " << worst << " m, worst angle vs root search "
            << worst_angle << " rad over " << n - unreachable << " poses (" << unreachable << " unreachable)\n";
  return worst;
}

}  // namespace

TEST(PlateKinematics, RodsCloseOnTheWorkingBranchTable1) {
  // Table 1 over |h| <= 10 mm, |alpha|, |beta| <= 0.3 rad. Tolerance 1e-16 m
  // (1.7e-15 l): the rounding of |B - C| with coordinates ~0.1 m (ulp
  // 1.4e-17 m) plus phi rounded to ~1 ulp times L. The box has corners the
  // rods cannot reach (~2 %), reported as lower_rod_unreachable and counted.
  Sweep s(12);
  int unreachable = 0;
  check_closures(table1(), s, {10e-3, 0.30}, 5000, 1e-16, unreachable, 50);
  EXPECT_LT(unreachable, 500);
}

TEST(PlateKinematics, RodsCloseOnTheWorkingBranchGeneral) {
  // Every template and random mechanism over its own box (support/
  // random_mechanism.hpp, pose_box): the same checks and tolerance
  // (measured worst 4.2e-17 m), the angles within 1e-12 rad of the root
  // search (measured 7.5e-15).
  for (const test::Rig& st : general()) {
    SCOPED_TRACE(st.name);
    Sweep s(112);
    int unreachable = 0;
    check_closures(st, s, st.box, 1000, 1e-16, unreachable, 25);
    EXPECT_LT(unreachable, 200);
  }
}

namespace {

// Five-point differences of servo_angles along each pose coordinate. The
// higher derivatives of phi(x) grow like powers of 1/c (c: the smallest
// |arm/rod cosine|), so the steps shrink with c^2: 4e-4 c^2 rad in the
// angles and 8e-6 c^2 m in h. Errors relative to the column's largest entry
// (floor 1e-3); tolerance 5e-12 / c^4.
double check_jacobian(const test::Rig& s, Sweep& sw, const test::PoseBox& box, int n, double& worst_scaled) {
  double worst = 0;
  int redrawn = 0;
  for (int i = 0; i < n; ++i) {
    const Sample p = well_conditioned_pose(s, sw, box, redrawn);
    const PlatePose<double>& x = p.x;
    ServoJacobian<double> J;
    double cond = 0;
    const Status<double> st = servo_jacobian(s.m, x, p.phi, J, &cond);
    EXPECT_TRUE(st.ok()) << st << " " << sw.note(i);
    if (!st) continue;
    EXPECT_TRUE(std::isfinite(cond) && cond >= 1.0) << sw.note(i);
    const double sa = 4e-4 * p.c * p.c, step[3] = {sa / 50, sa, sa};
    const double tol = 5e-12 / std::pow(p.c, 4);
    for (int j = 0; j < 3; ++j) {
      const ServoVector<double> col =
          d1([&](double t) { Vec3<double> y = x.vec(); y[j] += t; return ik(s.m, y); }, 0.0, step[j]);
      const double e = rel(J.col(j), col, 1e-3);
      worst = std::max(worst, e);
      worst_scaled = std::max(worst_scaled, e / tol);
      EXPECT_LE(e, tol) << "column " << j << " c " << p.c << "\nJ:  " << J.col(j).transpose()
                        << "\nFD: " << col.transpose() << "\n" << sw.note(i);
    }
    for (int k = s.n(); k < kMaxServos; ++k) EXPECT_TRUE(J.row(k).isZero());
    // The PlateLoops overload gives the same matrix.
    PlateLoops<double> L;
    evaluate_loops(s.m, trig_of(x), p.phi, L);
    ServoJacobian<double> J2;
    EXPECT_TRUE(servo_jacobian(L, s.m, J2).ok()) << sw.note(i);
    // (The same up to the core's fast trigonometry, 2 ulp of libm's.)
    EXPECT_LE((J - J2).cwiseAbs().maxCoeff(), 1e-13 * J.cwiseAbs().maxCoeff()) << sw.note(i);
  }
  return worst;
}

}  // namespace

TEST(PlateKinematics, JacobianMatchesCentralDifferencesTable1) {
  // Measured on Table 1: ~3e-12 at c ~ 1 growing to ~3e-11 at c = 0.2;
  // tolerance 5e-12 / c^4 (5e-12 .. 3e-9, about 3x the measured worst).
  Sweep s(13);
  double scaled = 0;
  const double worst = check_jacobian(table1(), s, {10e-3, 0.30}, 1000, scaled);
  std::cout << "[ measured ] Table 1: worst J vs five-point FD (relative) " << worst << ", error/tolerance " << scaled
            << "\n";
}

TEST(PlateKinematics, JacobianMatchesCentralDifferencesGeneral) {
  double worst = 0, scaled = 0;
  for (const test::Rig& st : general()) {
    SCOPED_TRACE(st.name);
    Sweep s(113);
    worst = std::max(worst, check_jacobian(st, s, st.box, 200, scaled));
  }
  RecordProperty("servo_jacobian_fd_worst", std::to_string(worst));
  std::cout << "[ measured ] every mechanism: worst J vs five-point FD (relative) " << worst
            << ", error/tolerance " << scaled << "\n";
}

namespace {

// Along x(t) = x0 + v t + a t^2/2: phi_ddot(0) = J a + xi(x0, v), with
// phi_ddot from seven-point second differences of servo_angles(x(t)). Rates
// up to 0.1 m/s and 6 rad/s, accelerations up to 5 m/s^2 and 300 rad/s^2.
// Time step: the plate moves by at most 5e-3 c^2 rad (or h by 5e-3 c^2 *
// 20 mm) per step. Rounding ~6 eps |phi| / dt^2, truncation dt^6 f^(8)/560.
// Tolerance 1e-9 / c^4 relative to max(|phi_ddot|, 1 rad/s^2); J v against
// five-point first differences (step dt/5) to 5e-11 / c^4.
double check_bias(const test::Rig& s, Sweep& sw, const test::PoseBox& box, int n, double& worst_scaled,
                  double& worst_v) {
  double worst = 0;
  int redrawn = 0;
  for (int i = 0; i < n; ++i) {
    const Sample p = well_conditioned_pose(s, sw, box, redrawn);
    const Vec3<double> x0 = p.x.vec();
    const Vec3<double> v(sw.uniform(-0.1, 0.1), sw.uniform(-6, 6), sw.uniform(-6, 6));
    const Vec3<double> a(sw.uniform(-5, 5), sw.uniform(-300, 300), sw.uniform(-300, 300));
    auto phi_t = [&](double t) { return ik(s.m, x0 + v * t + a * (t * t / 2)); };
    ServoJacobian<double> J;
    ServoVector<double> xi;
    EXPECT_TRUE(servo_jacobian(s.m, p.x, p.phi, J).ok()) << sw.note(i);
    const Status<double> st = servo_bias(s.m, p.x, p.phi, v, xi);
    EXPECT_TRUE(st.ok()) << st << " " << sw.note(i);
    if (!st) continue;
    const double speed = std::max({std::abs(v[0]) / 0.02, std::abs(v[1]), std::abs(v[2]),
                                   std::sqrt(std::abs(a[0]) / 0.02), std::sqrt(std::abs(a[1])),
                                   std::sqrt(std::abs(a[2]))});
    const double dt = 5e-3 * p.c * p.c / speed;
    const ServoVector<double> fd2 = d2(phi_t, 0.0, dt);
    const ServoVector<double> fd1 = d1(phi_t, 0.0, dt / 5);
    const ServoVector<double> an = J * a + xi;
    const double e = rel(an, fd2, 1.0), tol = 1e-9 / std::pow(p.c, 4);
    const double ev = rel(J * v, fd1, 1.0);  // relative to max(|phi_dot|, 1 rad/s)
    worst = std::max(worst, e);
    worst_v = std::max(worst_v, ev);
    worst_scaled = std::max(worst_scaled, e / tol);
    EXPECT_LE(e, tol) << "c " << p.c << "\nJ a + xi = " << an.transpose() << "\nFD       = " << fd2.transpose()
                      << "\n" << sw.note(i);
    EXPECT_LE(ev, 5e-11 / std::pow(p.c, 4)) << sw.note(i);
    for (int k = s.n(); k < kMaxServos; ++k) EXPECT_EQ(xi[k], 0.0);
    // The loops overload agrees.
    PlateLoops<double> L;
    evaluate_loops(s.m, trig_of(p.x), p.phi, L);
    ServoVector<double> xi2;
    EXPECT_TRUE(servo_bias(L, s.m, v, xi2).ok());
    // (Up to the core's fast trigonometry, 2 ulp of libm's.)
    EXPECT_LE((xi - xi2).cwiseAbs().maxCoeff(), 1e-13 * xi.cwiseAbs().maxCoeff()) << sw.note(i);
  }
  return worst;
}

}  // namespace

TEST(PlateKinematics, BiasMatchesSecondDifferencesTable1) {
  // Measured on Table 1: ~2e-10 at c ~ 1 and ~2e-8 at c = 0.2 (up to 0.4 of
  // the tolerance over a dozen seeds).
  Sweep s(14);
  double scaled = 0, wv = 0;
  const double worst = check_bias(table1(), s, {10e-3, 0.30}, 1000, scaled, wv);
  std::cout << "[ measured ] Table 1: worst (J a + xi) vs second differences " << worst << ", error/tolerance "
            << scaled << "; J v vs first differences " << wv << "\n";
}

TEST(PlateKinematics, BiasMatchesSecondDifferencesGeneral) {
  double worst = 0, scaled = 0, wv = 0;
  for (const test::Rig& st : general()) {
    SCOPED_TRACE(st.name);
    Sweep s(114);
    worst = std::max(worst, check_bias(st, s, st.box, 200, scaled, wv));
  }
  RecordProperty("servo_bias_fd_worst", std::to_string(worst));
  std::cout << "[ measured ] every mechanism: worst (J a + xi) vs second differences " << worst
            << ", error/tolerance " << scaled << "; J v vs first differences " << wv << "\n";
}

TEST(PlateKinematics, PoseRatesAndAccelerationsInvertJacobianAndBias) {
  // pose_rates / pose_accelerations solve phi_dot = J x_dot and
  // phi_ddot = J x_ddot + xi(x_dot) for the pose rates (with 4 servos in
  // least squares, exact for these consistent rates): feeding them J v and
  // J a + xi(v) must give back v and a. Tolerance 1e-13 relative (h scaled
  // by the plate radius so all three are comparable): a 3x3 solve of scaled
  // condition < 1e2 (Table 1: 2000 poses; every other mechanism 300).
  double worst = 0;
  for (const test::Rig& st : general()) {
    SCOPED_TRACE(st.name);
    Sweep s(15);
    int redrawn = 0;
    const bool t1 = &st == &table1();
    const test::PoseBox box = t1 ? test::PoseBox{10e-3, 0.30} : st.box;
    for (int i = 0; i < (t1 ? 2000 : 300); ++i) {
      const Sample p = well_conditioned_pose(st, s, box, redrawn);
      const Vec3<double> v(s.uniform(-0.1, 0.1), s.uniform(-6, 6), s.uniform(-6, 6));
      const Vec3<double> a(s.uniform(-5, 5), s.uniform(-300, 300), s.uniform(-300, 300));
      PlateLoops<double> L;
      evaluate_loops(st.m, trig_of(p.x), p.phi, L);
      ServoJacobian<double> J;
      ServoVector<double> xi;
      ASSERT_TRUE(servo_jacobian(L, st.m, J).ok()) << s.note(i);
      ASSERT_TRUE(servo_bias(L, st.m, v, xi).ok()) << s.note(i);
      Vec3<double> xd, xd2, xdd;
      const ServoVector<double> phid = J * v, phidd = J * a + xi;
      ASSERT_TRUE(pose_rates(L, st.m, phid, xd).ok()) << s.note(i);
      Eigen::Matrix<double, 3, 4> Minv;
      ASSERT_TRUE(pose_accelerations(L, st.m, phid, phidd, xd2, xdd, &Minv).ok()) << s.note(i);
      const Vec3<double> sc(1.0 / st.m.scale_plate, 1.0, 1.0);
      const double e = std::max({rel(xd.cwiseProduct(sc), v.cwiseProduct(sc), 1e-6),
                                 rel(xd2.cwiseProduct(sc), v.cwiseProduct(sc), 1e-6),
                                 rel(xdd.cwiseProduct(sc), a.cwiseProduct(sc), 1e-6)});
      worst = std::max(worst, e);
      EXPECT_LE(e, 1e-13) << "v " << v.transpose() << " -> " << xd.transpose() << "\na " << a.transpose() << " -> "
                          << xdd.transpose() << "\n" << s.note(i);
      // M_inv diag(delta) is a left inverse of J (exact with 3 servos, the
      // least-squares one with 4).
      Eigen::Matrix<double, 3, 4> Mi = Minv;
      for (int k = 0; k < 4; ++k) Mi.col(k) *= L.delta[k];
      const Mat3<double> D = Vec3<double>(1.0 / st.m.scale_plate, 1, 1).asDiagonal();  // dimensionless
      EXPECT_LE((D * Mi * J * D.inverse() - Mat3<double>::Identity()).cwiseAbs().maxCoeff(), 1e-12)
          << s.note(i);
    }
  }
  std::cout << "[ measured ] worst pose rate/acceleration inversion (relative) " << worst << "\n";
}

namespace {

// Pose rates and accelerations against differences of the pose itself:
//  - 3 servos: along phi(t) = phi0 + w t + b t^2/2 the pose x(t) from
//    track_pose (converged to a 6e-16 m residual), differentiated by five-
//    and seven-point differences, must equal pose_accelerations(phi_dot = w,
//    phi_ddot = b);
//  - 4 servos (the pose over-determined): along x(t) = x0 + v t + a t^2/2
//    the servo rates and accelerations are differences of servo_angles(x(t))
//    (consistent motion), and pose_accelerations must return v and a.
// Servo rates up to 8 rad/s, accelerations up to 400 rad/s^2; time step:
// servos move by 2e-3 c^2 rad per step (first derivative) and 1e-2 c^2
// (second: the pose is only known to the Newton tolerance, ~1e-14 relative,
// so rounding ~6e-14/dt^2 favours a long step). h is scaled by the plate
// radius to compare in rad. Tolerances: 5e-11/c^4 (rates) and 2e-9/c^4
// (accelerations), relative; measured 7e-12 and 7e-10 on Table 1.
void check_rates_by_differences(const test::Rig& st, Sweep& s, const test::PoseBox& box, int n, double& worst_v,
                                double& worst_a) {
  int redrawn = 0;
  const double r = st.m.scale_plate;
  for (int i = 0; i < n; ++i) {
    const Sample p = well_conditioned_pose(st, s, box, redrawn);
    const double c4 = std::pow(p.c, 4);
    PlateLoops<double> L;
    evaluate_loops(st.m, trig_of(p.x), p.phi, L);
    Vec3<double> xd, xdd, fd1, fd2;
    if (st.n() == 3) {
      ServoVector<double> w = ServoVector<double>::Zero(), b = ServoVector<double>::Zero();
      for (int k = 0; k < 3; ++k) w[k] = s.uniform(-8, 8), b[k] = s.uniform(-400, 400);
      auto x_t = [&](double t) {
        ServoAngles<double> q;
        q.phi = p.phi.phi + w * t + b * (t * t / 2);
        PlatePose<double> y;
        const Status<double> ss = track_pose(st.m, q, p.x, y);
        EXPECT_TRUE(ss.ok()) << ss;
        return Vec3<double>(y.h / r, y.alpha, y.beta);
      };
      ASSERT_TRUE(pose_accelerations(L, st.m, w, b, xd, xdd).ok()) << s.note(i);
      const double speed = std::max(w.cwiseAbs().maxCoeff(), std::sqrt(b.cwiseAbs().maxCoeff()));
      fd1 = d1(x_t, 0.0, 2e-3 * p.c * p.c / speed);
      fd2 = d2(x_t, 0.0, 1e-2 * p.c * p.c / speed);
    } else {
      const Vec3<double> v(s.uniform(-0.1, 0.1), s.uniform(-6, 6), s.uniform(-6, 6));
      const Vec3<double> a(s.uniform(-5, 5), s.uniform(-300, 300), s.uniform(-300, 300));
      auto phi_t = [&](double t) { return ik(st.m, p.x.vec() + v * t + a * (t * t / 2)); };
      const double speed = std::max({std::abs(v[0]) / 0.02, std::abs(v[1]), std::abs(v[2]),
                                     std::sqrt(std::abs(a[0]) / 0.02), std::sqrt(std::abs(a[1])),
                                     std::sqrt(std::abs(a[2]))});
      const ServoVector<double> w = d1(phi_t, 0.0, 1e-3 * p.c * p.c / speed);
      const ServoVector<double> b = d2(phi_t, 0.0, 5e-3 * p.c * p.c / speed);
      ASSERT_TRUE(pose_accelerations(L, st.m, w, b, xd, xdd).ok()) << s.note(i);
      fd1 = Vec3<double>(v[0] / r, v[1], v[2]);
      fd2 = Vec3<double>(a[0] / r, a[1], a[2]);
    }
    xd[0] /= r;
    xdd[0] /= r;
    const double ev = rel(xd, fd1, 1e-3), ea = rel(xdd, fd2, 1.0);
    worst_v = std::max(worst_v, ev * c4);
    worst_a = std::max(worst_a, ea * c4);
    EXPECT_LE(ev, 5e-11 / c4) << "analytic " << xd.transpose() << "\nFD       " << fd1.transpose() << "\n" << s.note(i);
    EXPECT_LE(ea, 2e-9 / c4) << "analytic " << xdd.transpose() << "\nFD       " << fd2.transpose() << "\n"
                             << s.note(i);
  }
}

}  // namespace

TEST(PlateKinematics, PoseRatesMatchDifferencesOfTheKinematics) {
  double wv = 0, wa = 0;
  for (const test::Rig& st : general()) {
    SCOPED_TRACE(st.name);
    Sweep s(16);
    const bool t1 = &st == &table1();
    check_rates_by_differences(st, s, t1 ? test::PoseBox{10e-3, 0.30} : st.box, t1 ? 300 : 60, wv, wa);
  }
  std::cout << "[ measured ] worst c^4-scaled error: pose rates vs FD " << wv << ", accelerations " << wa << "\n";
}

namespace {

// Over a wide box of poses the expected outcome is computed by brute force:
// for each rod the range of |B_i - C_i(phi)| over a full turn of the arm
// (3600 samples + golden-section refinement); the first rod whose range
// misses l_i must be reported with the amount by which it misses. Tolerance
// on the amount: 2e-16 m (both sides exact to rounding; the brute-force
// extrema sit at a flat optimum). Poses within 1e-12 m of the reach boundary
// are skipped as ambiguous.
void check_unreachable(const test::Rig& st, Sweep& s, const test::PoseBox& box, int n, int min_per_outcome) {
  int count[kMaxServos + 1] = {0, 0, 0, 0, 0};  // [0]: reachable, [i]: rod i unreachable first
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    const PlatePose<double> x = test::random_pose(s, box);
    int expect_rod = 0;
    double expect_amount = 0, margin = 1;
    for (int k = 0; k < st.n() && expect_rod == 0; ++k) {
      const test::V3 B = st.ref.B(k, x.h, x.alpha, x.beta);
      const test::Range d = test::range_over_circle([&](double f) { return (B - st.ref.C(k, f)).norm(); });
      const double l = st.p.servo[k].rod, mis = test::mismatch(l, d);
      margin = std::min({margin, std::abs(l - d.lo), std::abs(l - d.hi)});
      if (mis != 0) expect_rod = k + 1, expect_amount = mis;
    }
    if (margin < 1e-12) continue;
    ++count[expect_rod];
    ServoAngles<double> phi;
    const Status<double> r = servo_angles(st.m, x, phi);
    if (expect_rod == 0) {
      EXPECT_TRUE(r.ok()) << r << " " << s.note(i);
      continue;
    }
    EXPECT_EQ(r.error, Error::lower_rod_unreachable) << s.note(i);
    EXPECT_EQ(r.index, expect_rod) << s.note(i);
    EXPECT_NEAR(r.amount, expect_amount, 2e-16) << s.note(i);
    EXPECT_NE(r.amount, 0.0) << s.note(i);  // signed: > 0 too long, < 0 too short
    worst = std::max(worst, std::abs(r.amount - expect_amount));
  }
  // The box must exercise the reachable case and every rod.
  for (int k = 0; k <= st.n(); ++k) EXPECT_GE(count[k], min_per_outcome) << "outcome " << k;
  std::cout << "[ measured ] " << st.name << ": reachable " << count[0] << ", rod 1/2/3/4 unreachable first "
            << count[1] << "/" << count[2] << "/" << count[3] << "/" << count[4] << ", worst amount error " << worst
            << " m\n";
}

}  // namespace

TEST(PlateKinematics, UnreachablePoseNamesRodAndMismatchTable1) {
  Sweep s(17);
  check_unreachable(table1(), s, {0.06, 1.2}, 1500, 20);
  // Simple case: plate far above (every rod too short: rod 1 reported). The
  // circle of rocker tips is centred at A1 = (r + L, 0, 0) with radius L and
  // B1 - A1 = (-L, H + h, 0) lies in its plane: the nearest tip is at
  // |B1 - A1| - L, so the rod is too short by |B1 - A1| - L - l (a negative
  // signed amount, status.hpp).
  ServoAngles<double> phi;
  const Status<double> st = servo_angles(table1().m, PlatePose<double>{0.05, 0, 0}, phi);
  EXPECT_EQ(st.error, Error::lower_rod_unreachable);
  EXPECT_EQ(st.index, 1);
  EXPECT_NEAR(st.amount, -(std::hypot(25e-3, 60e-3 + 0.05) - 25e-3 - 60e-3), 1e-16);
}

TEST(PlateKinematics, UnreachablePoseNamesRodAndMismatchGeneral) {
  for (const test::Rig& st : general()) {
    if (&st == &table1()) continue;
    SCOPED_TRACE(st.name);
    Sweep s(117);
    check_unreachable(st, s, test::PoseBox{4 * st.box.h, 4 * st.box.tilt}, 400, 3);
  }
}

TEST(PlateKinematics, NonFiniteInputs) {
  // Every non-finite input is refused with non_finite_input; index is the
  // 1-based position of the offending input: the pose fields are 1, 2, 3; a
  // vector argument is identified by the position of its block (phi: 4..3+n,
  // x_dot: 4+n). With 4 servos x_dot is input 8.
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  Params h4;
  ASSERT_TRUE(mechanism_template("h4-90", h4));
  for (const Model<double>& m : {table1().m, Model<double>(h4)}) {
    const int n = m.servo_count;
    const PlatePose<double> x0{1e-3, 0.1, -0.1};
    ServoAngles<double> phi0;
    ASSERT_TRUE(servo_angles(m, x0, phi0).ok());
    const Vec3<double> v0(0.01, 1, -1);
    for (double b : bad) {
      for (int k = 0; k < 3; ++k) {
        Vec3<double> xv = x0.vec();
        xv[k] = b;
        ServoAngles<double> phi = phi0;
        Status<double> st = servo_angles(m, at(xv), phi);
        EXPECT_EQ(st.error, Error::non_finite_input);
        EXPECT_EQ(st.index, k + 1);
        EXPECT_EQ(phi.phi, phi0.phi) << "output written on failure";
        ServoJacobian<double> J;
        st = servo_jacobian(m, at(xv), phi0, J);
        EXPECT_EQ(st.error, Error::non_finite_input);
        EXPECT_EQ(st.index, k + 1);
        ServoVector<double> xi;
        st = servo_bias(m, at(xv), phi0, v0, xi);
        EXPECT_EQ(st.error, Error::non_finite_input);
        EXPECT_EQ(st.index, k + 1);

        Vec3<double> vb = v0;
        vb[k] = b;
        st = servo_bias(m, x0, phi0, vb, xi);
        EXPECT_EQ(st.error, Error::non_finite_input);
        EXPECT_EQ(st.index, 4 + n);
        PlateLoops<double> L;
        evaluate_loops(m, trig_of(x0), phi0, L);
        EXPECT_EQ(servo_bias(L, m, vb, xi).error, Error::non_finite_input);
      }
      for (int k = 0; k < n; ++k) {
        ServoAngles<double> pb = phi0;
        pb[k] = b;
        ServoJacobian<double> J;
        Status<double> st = servo_jacobian(m, x0, pb, J);
        EXPECT_EQ(st.error, Error::non_finite_input);
        EXPECT_EQ(st.index, 4 + k);
        ServoVector<double> xi;
        st = servo_bias(m, x0, pb, v0, xi);
        EXPECT_EQ(st.error, Error::non_finite_input);
        EXPECT_EQ(st.index, 4 + k);
        PlateLoops<double> L;
        evaluate_loops(m, trig_of(x0), phi0, L);
        Vec3<double> xd, xdd;
        EXPECT_EQ(pose_rates(L, m, pb.phi, xd).error, Error::non_finite_input);
        EXPECT_EQ(pose_accelerations(L, m, phi0.phi, pb.phi, xd, xdd).error, Error::non_finite_input);
      }
    }
  }
}

TEST(PlateKinematics, ArmTangentToItsRodIsReported) {
  // An arm tangent to its rod (e_i . dC_i/dphi_i = 0) is the boundary of that
  // rod's reach, where servo_angles itself is at the edge of failing; the
  // flag is tested on loops with delta forced to exactly 0.
  for (const test::Rig& st : general()) {
    SCOPED_TRACE(st.name);
    PlateLoops<double> L;
    evaluate_loops(st.m, trig_of(PlatePose<double>{}), st.m.phi_ref, L);
    const int k = st.n() - 1;
    L.delta[k] = 0;  // the last servo's arm exactly tangent
    ServoJacobian<double> J;
    Status<double> s = servo_jacobian(L, st.m, J);
    EXPECT_EQ(s.error, Error::rocker_singular);
    EXPECT_EQ(s.index, k + 1);
    ServoVector<double> xi, w = ServoVector<double>::Zero();
    Vec3<double> xd, xdd;
    w[0] = 1;
    EXPECT_EQ(servo_bias(L, st.m, Vec3<double>(0, 1, 0), xi).error, Error::rocker_singular);
    EXPECT_EQ(pose_rates(L, st.m, w, xd).error, Error::rocker_singular);
    const ServoVector<double> zero = ServoVector<double>::Zero();
    EXPECT_EQ(pose_accelerations(L, st.m, w, zero, xd, xdd).error, Error::rocker_singular);
  }
}
