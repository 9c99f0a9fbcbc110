// The rotating side: blade pitch (exact and paper closures, relative and
// driver rings), the rotor Jacobian J_R and its bias, the ring's angular
// velocity, the symmetry of the blades, how the closures differ, and the
// paper's motion; on Table 1 and on every template and random mechanism.
//
// References: support/mechanism.hpp restates docs/model.md section 3's D_k, E_k, ring
// frames and the paper's planar closure without geometry.hpp (and finds the
// pitch by its own root search); J_R and the bias are checked against finite
// differences of blade_pitch(), the ring's angular velocity against finite
// differences of the restated ring frame.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>

#include "support/fd.hpp"
#include "support/mechanism.hpp"
#include "support/paper_motion.hpp"
#include "support/printers.hpp"
#include "support/random_mechanism.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

using namespace swashplate;
using swashplate::test::d1;
using swashplate::test::d2;
using swashplate::test::Rig;
using swashplate::test::RingModel;
using swashplate::test::Sweep;
using swashplate::test::trig_of;

namespace {

constexpr double kPi = test::kRefPi;
constexpr double kDeg = kPi / 180;
const Closure kClosures[] = {Closure::exact, Closure::paper};

const std::vector<Rig>& rigs() { return test::rigs(); }
const Rig& table1() { return rigs().front(); }

// A mechanism with one ring yaw, its model and its restatement.
struct Rotor {
  std::string name;
  Params p;
  Model<double> m;
  test::Mechanism ref;
  test::PoseBox box;
  static Params with_yaw(Params p, RingYaw yaw) {
    p.rotor.ring_yaw = yaw;
    return p;
  }
  Rotor(const Rig& r, RingYaw yaw)
      : name(r.name + (yaw == RingYaw::driver ? " (driver ring)" : " (relative ring)")),
        p(with_yaw(r.p, yaw)),
        m(p),
        ref(p),
        box(r.box) {}
  int blades() const { return m.rotor.blades; }
  RingModel ring(Closure c) const { return c == Closure::paper ? RingModel::paper : ref.exact_ring(); }
  // The ring ball's radius about the shaft, to put the h column in rad.
  double ring_radius() const { return std::hypot(p.rotor.blade.ring_ball[0], p.rotor.blade.ring_ball[2]); }
};

// Every mechanism with its own ring yaw and with the other one.
const std::vector<Rotor>& rotors() {
  static const std::vector<Rotor> v = [] {
    std::vector<Rotor> o;
    for (const Rig& r : rigs()) {
      o.emplace_back(r, r.p.rotor.ring_yaw);
      o.emplace_back(r, r.p.rotor.ring_yaw == RingYaw::driver ? RingYaw::relative : RingYaw::driver);
    }
    return o;
  }();
  return v;
}

// Blade pitches as a vector at q = (h, alpha, beta, theta_t).
BladeVector<double> pitch(const Model<double>& m, const Vec4<double>& q, Closure c) {
  BladePitch<double> b;
  const Status<double> s = blade_pitch(m, PlatePose<double>{q[0], q[1], q[2]}, q[3], c, b);
  EXPECT_TRUE(s.ok()) << s;
  if (!s) return BladeVector<double>::Constant(std::numeric_limits<double>::quiet_NaN());
  return b.theta;
}

// Smallest |horn/link cosine| of every blade (support/mechanism.hpp), in the
// geometry of the given closure.
double horn_cos(const Rotor& r, const PlatePose<double>& x, double az, const BladePitch<double>& b, Closure c) {
  double v = 1;
  for (int k = 0; k < r.blades(); ++k)
    v = std::min(v, std::abs(r.ref.horn_cos(k, x.h, x.alpha, x.beta, az, b[k], r.ring(c))));
  return v;
}

// A pose of the box and an azimuth at which every link reaches and no horn
// is closer than `min_c` (|cosine| with its link) to its dead point: finite
// differences there need steps and tolerances that say nothing. Redrawn
// otherwise (the box of the servos can reach beyond a short horn's links).
struct RotorSample {
  PlatePose<double> x;
  double az, c;
};
RotorSample rotor_sample(const Rotor& r, Closure v, Sweep& s, const test::PoseBox& box, double min_c, int& redrawn) {
  for (;;) {
    RotorSample o{test::random_pose(s, box), s.uniform(-kPi, kPi), 0};
    BladePitch<double> b;
    if (blade_pitch(r.m, o.x, o.az, v, b)) {
      o.c = horn_cos(r, o.x, o.az, b, v);
      if (o.c >= min_c) return o;
    }
    ++redrawn;
  }
}

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double floor) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), floor);
}

// Largest |exact - paper| of blade 1 over a full turn of the rotor (1 deg grid).
double worst_closure_gap(const Model<double>& m, const PlatePose<double>& x) {
  double d = 0;
  for (int k = 0; k < 360; ++k) {
    BladePitch<double> e, p;
    EXPECT_TRUE(blade_pitch(m, x, k * kDeg, Closure::exact, e).ok());
    EXPECT_TRUE(blade_pitch(m, x, k * kDeg, Closure::paper, p).ok());
    d = std::max(d, std::abs(e[0] - p[0]));
  }
  return d;
}

}  // namespace

TEST(RotorKinematics, Table1PitchIsZeroAtTheDesignPoseForAnyAzimuth) {
  // x = 0: D sits at (r_R, H) in every blade plane and the horn ball at
  // (L_R, H + H_R): theta_b = 0 closes the loop (l_ED = sqrt((L_R - r_R)^2 + H_R^2)).
  // Tolerance 4.5e-16 rad: a couple of ulp of the unit-size sines and cosines.
  Sweep s(21);
  for (Closure v : kClosures)
    for (int i = 0; i < 400; ++i) {
      const double az = i < 8 ? i * kPi / 4 : s.uniform(-4 * kPi, 4 * kPi);
      BladePitch<double> b;
      b.theta.setConstant(1);
      ASSERT_TRUE(blade_pitch(table1().m, PlatePose<double>{}, az, v, b).ok()) << closure_name(v) << " " << s.note(i);
      EXPECT_LE(std::abs(b[0]), 4.5e-16) << closure_name(v) << " az " << az << " " << s.note(i);
      EXPECT_LE(std::abs(b[1]), 4.5e-16) << closure_name(v) << " az " << az << " " << s.note(i);
      EXPECT_TRUE(b.theta.tail<6>().isZero()) << "unused blades must read 0";
    }
}

TEST(RotorKinematics, LevelPlateGivesTheDesignPitchOnEveryBlade) {
  // A level plate: every blade of every mechanism, at any azimuth and with
  // either ring, has the design pitch, blade 1's at theta_t = 0 found by the
  // root search of support/mechanism.hpp (1e-13 rad); level_pitch(0) is it.
  for (const Rotor& r : rotors()) {
    SCOPED_TRACE(r.name);
    ASSERT_TRUE(r.ref.ok);
    double level = 0;
    ASSERT_TRUE(level_pitch(r.m, 0.0, level).ok());
    EXPECT_NEAR(level, r.ref.theta_ref, 1e-13);
    Sweep s(121);
    for (int i = 0; i < 20; ++i) {
      const double az = s.uniform(-kPi, kPi);
      BladePitch<double> b;
      ASSERT_TRUE(blade_pitch(r.m, PlatePose<double>{}, az, Closure::exact, b).ok());
      for (int k = 0; k < r.blades(); ++k) EXPECT_NEAR(b[k], r.ref.theta_ref, 1e-13) << "blade " << k + 1;
      for (int k = r.blades(); k < kMaxBlades; ++k) EXPECT_EQ(b[k], 0.0);
    }
  }
}

namespace {

// For random poses of the box and azimuths: every blade's link closes
// (|E_k - D_k| = l_R from support/mechanism.hpp) on the working branch (the
// sign of e . dE/dtheta at the design pose), and, every `compare`-th sample,
// the pitch equals the root search's. Returns the worst closure error.
double check_closure(const Rotor& r, Closure c, Sweep& s, const test::PoseBox& box, int n, double tol, int compare,
                     double& worst_angle) {
  double worst = 0;
  int unreachable = 0;
  for (int i = 0; i < n; ++i) {
    const PlatePose<double> x = test::random_pose(s, box);
    const double az = s.uniform(-kPi, kPi);
    BladePitch<double> b;
    const Status<double> st = blade_pitch(r.m, x, az, c, b);
    if (!st) {
      // Checked in detail by UnreachableLinkNamesBladeAndMismatch.
      EXPECT_EQ(st.error, Error::upper_rod_unreachable) << st << " " << s.note(i);
      ++unreachable;
      continue;
    }
    for (int k = 0; k < r.blades(); ++k) {
      const double err = r.ref.link_error(k, x.h, x.alpha, x.beta, az, b[k], r.ring(c));
      worst = std::max(worst, std::abs(err));
      EXPECT_LE(std::abs(err), tol) << "blade " << k + 1 << " " << s.note(i);
      EXPECT_GT(r.ref.blade_branch * r.ref.horn_cos(k, x.h, x.alpha, x.beta, az, b[k], r.ring(c)), 0.0)
          << "blade " << k + 1 << " on the other branch " << s.note(i);
      if (i % compare == 0) {
        double th = 0;
        EXPECT_TRUE(r.ref.pitch(k, x.h, x.alpha, x.beta, az, r.ring(c), th)) << s.note(i);
        worst_angle = std::max(worst_angle, std::abs(th - b[k]));
        EXPECT_LE(std::abs(th - b[k]), 1e-12) << "blade " << k + 1 << " " << s.note(i);
      }
    }
    // The PoseTrig overload gives the same pitches.
    BladePitch<double> b2;
    EXPECT_TRUE(blade_pitch(r.m, trig_of(x), std::cos(az), std::sin(az), c, b2).ok());
    // (The PlatePose overload takes the core's fast sines and cosines, within 2 ulp of
    // libm's; the results agree to that times the problem's condition, 1e-14 rad.)
    EXPECT_LE((b.theta - b2.theta).cwiseAbs().maxCoeff(), 1e-14) << s.note(i);
  }
  EXPECT_LT(unreachable, n / 10);
  return worst;
}

}  // namespace

TEST(RotorKinematics, ExactClosureHoldsTable1) {
  // Table 1, |h| <= 10 mm, |alpha|, |beta| <= 0.3: tolerance 1e-16 m
  // (1.7e-15 l_ED): rounding of |E - D| with coordinates ~0.12 m.
  Sweep s(22);
  double wa = 0;
  const Rotor r(table1(), RingYaw::relative);
  const double worst = check_closure(r, Closure::exact, s, {10e-3, 0.3}, 5000, 1e-16, 50, wa);
  std::cout << "[ measured ] Table 1: worst exact link closure error " << worst << " m, pitch vs root search " << wa
            << " rad\n";
}

TEST(RotorKinematics, ExactClosureHoldsGeneral) {
  // Every mechanism with both ring yaws, 500 poses each over its box.
  double worst = 0, wa = 0;
  for (const Rotor& r : rotors()) {
    SCOPED_TRACE(r.name);
    Sweep s(122);
    worst = std::max(worst, check_closure(r, Closure::exact, s, r.box, 500, 1e-16, 20, wa));
  }
  std::cout << "[ measured ] every mechanism, both rings: worst exact link closure error " << worst
            << " m, pitch vs root search " << wa << " rad\n";
}

TEST(RotorKinematics, PaperClosureSatisfiesEq24) {
  // The paper closure solves eq. 24 in each blade plane: with phi_t the
  // plate's slope at psi = theta_t (blade 1) and theta_t + pi (blade 2),
  // (L_R cos th - r_R cos phi_t)^2 + (L_R sin th + H_R - r_R sin phi_t - h)^2 = l_ED^2,
  // written here in the blade plane directly (not through support's 3-D points).
  // Tolerance 1e-16 m.
  Sweep s(23);
  const Rotor r(table1(), RingYaw::relative);
  const double LR = 30e-3, rR = 30e-3, HR = 60e-3, l = 60e-3;
  double worst = 0, wa = 0;
  for (int i = 0; i < 5000; ++i) {
    const PlatePose<double> x = test::random_pose(s);
    const double az = s.uniform(-kPi, kPi);
    BladePitch<double> b;
    const Status<double> st = blade_pitch(r.m, x, az, Closure::paper, b);
    ASSERT_TRUE(st.ok()) << st << " " << s.note(i);
    for (int k = 0; k < 2; ++k) {
      const double pt = r.ref.slope(x.alpha, x.beta, az + k * kPi);
      const double xD = rR * std::cos(pt), yD = rR * std::sin(pt) + x.h;
      const double xE = LR * std::cos(b[k]), yE = LR * std::sin(b[k]) + HR;
      const double err = std::hypot(xE - xD, yE - yD) - l;
      worst = std::max(worst, std::abs(err));
      EXPECT_LE(std::abs(err), 1e-16) << "blade " << k + 1 << " " << s.note(i);
      // The horn rises with the pitch on the working branch: (x_E - x_D, y_E - y_D) . dE/dth > 0.
      EXPECT_GT(-(xE - xD) * std::sin(b[k]) + (yE - yD) * std::cos(b[k]), 0.0) << s.note(i);
    }
  }
  // And through the 3-D restatement of the planar point with the root search.
  check_closure(r, Closure::paper, s, {10e-3, 0.3}, 500, 1e-16, 10, wa);
  std::cout << "[ measured ] worst paper (eq. 24) closure error " << worst << " m, pitch vs root search " << wa
            << " rad\n";
}

TEST(RotorKinematics, BladeKIsBladeOneTurnedByItsSpacing) {
  // Relative ring (and the paper closure): theta_bk(theta_t) =
  // theta_b1(theta_t + 2 pi (k - 1) / n_b) (docs/model.md section 3; the paper's eq. 35
  // for 2 blades). A driver ring is not turned uniformly with the rotor (its
  // yaw follows the pin, a Cardan-like motion on a tilted plate), so there
  // the symmetry moves the pin too: theta_bk(theta_t; psi_d) =
  // theta_b1(theta_t + d_k; psi_d - d_k), d_k = 2 pi (k - 1) / n_b. Tolerance
  // 6e-15 rad: cos(theta_t + d_k) and the core's rotated (cos, sin) differ by
  // the rounding of the sum (ulp 8.9e-16 near 2 pi), plus a few ulp of
  // rounding in each pitch.
  double worst = 0;
  for (const Rotor& r : rotors()) {
    SCOPED_TRACE(r.name);
    Sweep s(24);
    const bool t1 = r.name.rfind("table1", 0) == 0;
    const bool driver = r.p.rotor.ring_yaw == RingYaw::driver;
    std::vector<Model<double>> shifted;
    for (int k = 0; k < r.blades(); ++k) {
      Params q = r.p;
      q.rotor.driver_azimuth -= 2 * kPi * k / r.blades();
      shifted.emplace_back(q);
    }
    for (Closure v : kClosures) {
      if (v == Closure::paper && !r.m.rotor.paper_topology) continue;
      int redrawn = 0;
      for (int i = 0; i < (t1 ? 2000 : 200); ++i) {
        const RotorSample smp = rotor_sample(r, v, s, t1 ? test::PoseBox{10e-3, 0.3} : r.box, 0.0, redrawn);
        BladePitch<double> b;
        ASSERT_TRUE(blade_pitch(r.m, smp.x, smp.az, v, b).ok()) << s.note(i);
        for (int k = 1; k < r.blades(); ++k) {
          BladePitch<double> c;
          const Model<double>& m = driver && v == Closure::exact ? shifted[k] : r.m;
          ASSERT_TRUE(blade_pitch(m, smp.x, smp.az + 2 * kPi * k / r.blades(), v, c).ok()) << s.note(i);
          worst = std::max(worst, std::abs(b[k] - c[0]));
          EXPECT_NEAR(b[k], c[0], 6e-15) << closure_name(v) << " blade " << k + 1 << " " << s.note(i);
        }
      }
    }
  }
  std::cout << "[ measured ] worst |theta_bk(t) - theta_b1(t + 2 pi (k-1)/n_b)| " << worst << " rad\n";
}

namespace {

// Five-point differences of blade_pitch in (h, alpha, beta, theta_t). Steps
// as for the servo Jacobian: 4e-4 c^2 rad and 8e-6 c^2 m, c the smallest
// |horn/link cosine|. Errors relative to the gain of the whole map (largest
// entry of J with the h column taken per ring-ball radius of travel, so all
// columns are rad/rad): rounding alone is ~1.5 eps |theta| / step ~ 2e-13
// rad/rad; truncation s^4 f^(5)/30. Tolerance 1e-11 / c^2 (the derivatives
// of the pitch grow as the horn nears its dead point; measured 2.4e-11 at
// c = 0.26 on a random mechanism, 4e-12 on Table 1 where c > 0.9).
double check_jacobian(const Rotor& r, Closure v, Sweep& s, const test::PoseBox& box, int n, double& cmin) {
  double worst = 0;
  const double rR = r.ring_radius();
  int redrawn = 0;
  for (int i = 0; i < n; ++i) {
    const RotorSample smp = rotor_sample(r, v, s, box, 0.2, redrawn);
    const PlatePose<double>& x = smp.x;
    const double az = smp.az, c = smp.c;
    const Vec4<double> q(x.h, x.alpha, x.beta, az);
    RotorJacobian<double> J;
    const Status<double> st = rotor_jacobian(r.m, x, az, v, J);
    EXPECT_TRUE(st.ok()) << st << " " << s.note(i);
    if (!st) continue;
    BladePitch<double> b;
    cmin = std::min(cmin, c);
    const double sa = 4e-4 * c * c, step[4] = {sa / 50, sa, sa, sa};
    RotorJacobian<double> Js = J;
    Js.col(0) *= rR;
    const double gain = Js.cwiseAbs().maxCoeff();
    for (int j = 0; j < 4; ++j) {
      const BladeVector<double> col =
          d1([&](double t) { Vec4<double> y = q; y[j] += t; return pitch(r.m, y, v); }, 0.0, step[j]);
      const double e = (J.col(j) - col).cwiseAbs().maxCoeff() * (j == 0 ? rR : 1.0) / gain;
      worst = std::max(worst, e);
      EXPECT_LE(e, 1e-11 / (c * c)) << closure_name(v) << " column " << j << " c " << c << "\nJ:  " << J.col(j).transpose()
                          << "\nFD: " << col.transpose() << "\n" << s.note(i);
    }
    for (int k = r.blades(); k < kMaxBlades; ++k) EXPECT_TRUE(J.row(k).isZero());
    // The loops overload gives the same matrix.
    RotorLoops<double> L;
    EXPECT_TRUE(blade_pitch(r.m, trig_of(x), std::cos(az), std::sin(az), v, b, &L).ok());
    RotorJacobian<double> J2;
    EXPECT_TRUE(rotor_jacobian(L, J2).ok());
    // (The same up to the core's fast trigonometry, 2 ulp of libm's.)
    EXPECT_LE((J - J2).cwiseAbs().maxCoeff(), 1e-13 * J.cwiseAbs().maxCoeff()) << s.note(i);
  }
  return worst;
}

}  // namespace

TEST(RotorKinematics, JacobianMatchesCentralDifferencesTable1) {
  // Measured worst ~4e-12 on Table 1, both closures.
  const Rotor r(table1(), RingYaw::relative);
  for (Closure v : kClosures) {
    Sweep s(25);
    double cmin = 1;
    const double worst = check_jacobian(r, v, s, {10e-3, 0.3}, 1000, cmin);
    std::cout << "[ measured ] Table 1 " << closure_name(v) << ": worst J_R vs five-point FD (relative) " << worst
              << ", smallest horn/link cosine " << cmin << "\n";
  }
}

TEST(RotorKinematics, JacobianMatchesCentralDifferencesGeneral) {
  double worst = 0, cmin = 1;
  for (const Rotor& r : rotors()) {
    SCOPED_TRACE(r.name);
    for (Closure v : kClosures) {
      if (v == Closure::paper && !r.m.rotor.paper_topology) continue;
      Sweep s(125);
      worst = std::max(worst, check_jacobian(r, v, s, r.box, 150, cmin));
    }
  }
  RecordProperty("rotor_jacobian_fd_worst", std::to_string(worst));
  std::cout << "[ measured ] every mechanism, both rings: worst J_R vs five-point FD (relative) " << worst
            << ", smallest horn/link cosine " << cmin << "\n";
}

namespace {

// Along q(t) = q0 + qd t + qdd t^2/2 in (h, alpha, beta, theta_t):
// theta_ddot(0) = J_R qdd + xi(q0, qd). Rotor speed 5 pi rad/s +- 50 %, of
// either sign (a rotor turning clockwise seen from above), rotor
// acceleration up to 100 rad/s^2, plate rates and accelerations as for the
// servos. Seven-point second differences with the rotor/plate moving at most
// 5e-3 c^2 rad per step. Errors relative to max(|theta_ddot|, 1 rad/s^2) are
// dominated by rounding (the fast rotor forces short steps): tolerance
// (3e-10 + 30 eps / dt^2 / scale) / c^2 (worst error/tolerance printed); J_R
// qd against first differences (step dt/5) to 5e-11 / c^2 relative to
// max(|theta_dot|, 1 rad/s). c >= 0.2: the horn/link cosine, as above.
double check_bias(const Rotor& r, Closure v, Sweep& s, const test::PoseBox& box, int n, bool clockwise_too) {
  double worst = 0;
  int redrawn = 0;
  for (int i = 0; i < n; ++i) {
    const RotorSample smp = rotor_sample(r, v, s, box, 0.2, redrawn);
    const PlatePose<double>& x = smp.x;
    const double az = smp.az, c = smp.c;
    const Vec4<double> q(x.h, x.alpha, x.beta, az);
    const double sign = clockwise_too && i % 2 == 1 ? -1.0 : 1.0;
    const Vec4<double> qd(s.uniform(-0.1, 0.1), s.uniform(-6, 6), s.uniform(-6, 6), sign * 5 * kPi * s.uniform(0.5, 1.5));
    const Vec4<double> qdd(s.uniform(-5, 5), s.uniform(-300, 300), s.uniform(-300, 300), s.uniform(-100, 100));
    RotorJacobian<double> J;
    BladeVector<double> xi;
    EXPECT_TRUE(rotor_jacobian(r.m, x, az, v, J).ok()) << s.note(i);
    const Status<double> st = rotor_bias(r.m, x, az, v, Vec3<double>(qd.head<3>()), qd[3], xi);
    EXPECT_TRUE(st.ok()) << st << " " << s.note(i);
    if (!st) continue;
    BladePitch<double> b;
    double speed = std::abs(qd[0]) / 0.02 + std::sqrt(std::abs(qdd[0]) / 0.02);
    for (int j = 1; j < 4; ++j) speed = std::max(speed, std::abs(qd[j]) + std::sqrt(std::abs(qdd[j])));
    const double dt = 5e-3 * c * c / speed;
    auto f = [&](double t) { return pitch(r.m, q + qd * t + qdd * (t * t / 2), v); };
    const BladeVector<double> fd = d2(f, 0.0, dt), an = J * qdd + xi;
    const double tol = (3e-10 + 30 * std::numeric_limits<double>::epsilon() / (dt * dt) /
                                    std::max(an.cwiseAbs().maxCoeff(), 1.0)) /
                       (c * c);
    const double e = rel(an, fd, 1.0);
    worst = std::max(worst, e / tol);
    EXPECT_LE(e, tol) << closure_name(v) << " c " << c << "\nJ qdd + xi = " << an.transpose() << "\nFD         = " << fd.transpose()
                      << "\n" << s.note(i);
    EXPECT_LE(rel(J * qd, d1(f, 0.0, dt / 5), 1.0), 5e-11 / (c * c)) << closure_name(v) << " " << s.note(i);
    for (int k = r.blades(); k < kMaxBlades; ++k) EXPECT_EQ(xi[k], 0.0);
    // The loops overload agrees, with and without the pitch rates given.
    RotorLoops<double> L;
    EXPECT_TRUE(blade_pitch(r.m, trig_of(x), std::cos(az), std::sin(az), v, b, &L).ok());
    BladeVector<double> xi2, xi3;
    EXPECT_TRUE(rotor_bias(r.m, L, Vec3<double>(qd.head<3>()), qd[3], xi2).ok());
    // (Up to the core's fast trigonometry, 2 ulp of libm's.)
    EXPECT_LE((xi - xi2).cwiseAbs().maxCoeff(), 1e-13 * xi.cwiseAbs().maxCoeff()) << s.note(i);
    const BladeVector<double> rate = J * qd;
    EXPECT_TRUE(rotor_bias(r.m, L, Vec3<double>(qd.head<3>()), qd[3], xi3, &rate).ok());
    EXPECT_LE(rel(xi3, xi, 1.0), 3e-14) << s.note(i);
  }
  return worst;
}

}  // namespace

TEST(RotorKinematics, BiasMatchesSecondDifferencesTable1) {
  const Rotor r(table1(), RingYaw::relative);
  for (Closure v : kClosures) {
    Sweep s(26);
    const double worst = check_bias(r, v, s, {10e-3, 0.3}, 1000, false);
    std::cout << "[ measured ] Table 1 " << closure_name(v)
              << ": worst (J_R qdd + xi) vs second differences, error/tolerance " << worst << "\n";
  }
}

TEST(RotorKinematics, BiasMatchesSecondDifferencesGeneralEitherSense) {
  // Every mechanism, both rings, the rotor turning either way (every other sample clockwise).
  double worst = 0;
  for (const Rotor& r : rotors()) {
    SCOPED_TRACE(r.name);
    for (Closure v : kClosures) {
      if (v == Closure::paper && !r.m.rotor.paper_topology) continue;
      Sweep s(126);
      worst = std::max(worst, check_bias(r, v, s, r.box, 150, true));
    }
  }
  RecordProperty("rotor_bias_fd_worst_over_tolerance", std::to_string(worst));
  std::cout << "[ measured ] every mechanism, both rings, both senses: worst (J_R qdd + xi) vs second differences, "
               "error/tolerance "
            << worst << "\n";
}

TEST(RotorKinematics, RingAngularVelocityMatchesDifferencesOfItsFrame) {
  // ring_omega and ring_omega_bias (the velocity-product part of the ring's
  // angular acceleration) against the ring frame of support/mechanism.hpp
  // (relative: R_NR Ry(theta_t); driver: the pin's construction), in {0}:
  // omega = vee(R_dot R^T) by five-point differences of R along
  // q(t) = q0 + qd t (step 1e-4 s / speed), and omega_dot by five-point
  // differences of that omega (qdd = 0, so omega_dot is the bias alone).
  // Rates as the bias test, either rotor sense. Tolerances 1e-9 (omega) and
  // 1e-6 (omega_dot, a difference of differences), relative to the largest
  // rate (measured worst printed).
  double worst_w = 0, worst_wd = 0;
  for (const Rotor& r : rotors()) {
    SCOPED_TRACE(r.name);
    Sweep s(127);
    int redrawn = 0;
    for (int i = 0; i < 40; ++i) {
      const RotorSample smp = rotor_sample(r, Closure::exact, s, r.box, 0.0, redrawn);
      const PlatePose<double>& x = smp.x;
      const double az = smp.az;
      const Vec4<double> q(x.h, x.alpha, x.beta, az);
      const Vec4<double> qd(s.uniform(-0.1, 0.1), s.uniform(-6, 6), s.uniform(-6, 6),
                            (i % 2 ? -1 : 1) * 5 * kPi * s.uniform(0.5, 1.5));
      auto R = [&](double t) {
        const Vec4<double> y = q + qd * t;
        return r.ref.R_ring(y[1], y[2], y[3], r.ref.exact_ring());
      };
      const double h = 1e-4 / qd.tail<3>().cwiseAbs().maxCoeff();
      auto omega = [&](double t) {
        const test::M3 Rd = test::d4([&](double e) { return R(t + e); }, h);
        return test::vee(Rd * R(t).transpose());
      };
      // The core's, in {G}, turned to {0}.
      RotorLoops<double> L;
      BladePitch<double> b;
      ASSERT_TRUE(blade_pitch(r.m, trig_of(x), std::cos(az), std::sin(az), Closure::exact, b, &L).ok());
      const Vec3<double> xd = qd.head<3>();
      const Vec3<double> w = geom::to_world(r.m, ring_omega(L, xd, qd[3]));
      const Vec3<double> wd = geom::to_world(r.m, ring_omega_bias(L, xd, qd[3]));
      const test::V3 wf = omega(0), wdf = test::d4(omega, 10 * h);
      const double scale = qd.tail<3>().cwiseAbs().maxCoeff();
      const double ew = (w - wf).cwiseAbs().maxCoeff() / scale, ewd = (wd - wdf).cwiseAbs().maxCoeff() / (scale * scale);
      worst_w = std::max(worst_w, ew);
      worst_wd = std::max(worst_wd, ewd);
      EXPECT_LE(ew, 1e-9) << "omega " << w.transpose() << " vs FD " << wf.transpose() << " " << s.note(i);
      EXPECT_LE(ewd, 1e-6) << "omega_dot " << wd.transpose() << " vs FD " << wdf.transpose() << " " << s.note(i);
      // The ring frame itself, turned to {0}, is the restated one.
      const Mat3<double> G = test::Ry(r.p.plate.guide_azimuth);
      const Mat3<double> Rcore = r.p.rotor.ring_yaw == RingYaw::driver
                                     ? Mat3<double>(G * ring_rotation(L) * test::Ry(-r.p.rotor.driver_azimuth))
                                     : Mat3<double>(G * ring_rotation(L));
      EXPECT_LE((Rcore - R(0)).cwiseAbs().maxCoeff(), 1e-15) << s.note(i);
    }
  }
  std::cout << "[ measured ] ring angular velocity vs FD of its frame: worst " << worst_w
            << " (relative to the rate), its bias " << worst_wd << " (relative to rate^2)\n";
}

TEST(RotorKinematics, Table1ExactAndPaperAgreeNearNeutralAndDifferAtLargeTilt) {
  // The two closures differ only by the out-of-blade-plane offset of D, which
  // is second order in the tilt; the rod is perpendicular to that direction
  // at neutral (e ~ H_R e_y, offset along e_t = e_y x e_r), so the offset
  // moves the pitch only at first order in the tilt: the pitch difference is
  // THIRD order. Measured: halving the tilt divides the worst difference
  // over a rotor turn by 8.0 (not 4), at h = 0 and at h = 3 mm. Asserted:
  // ratio in [7.5, 8.5] at small tilt, and at large tilt they differ by more
  // than 0.1 deg.
  const Model<double>& m = table1().m;
  Sweep s(27);
  for (int i = 0; i < 6; ++i) {
    const double h = i < 3 ? 0.0 : 3e-3;
    const double dir = s.uniform(-kPi, kPi);
    const double a = std::cos(dir), b = std::sin(dir);
    double prev = 0;
    for (int k = 0; k < 5; ++k) {
      const double tilt = 0.04 / (1 << k);  // 0.04 .. 0.0025 rad
      const double d = worst_closure_gap(m, PlatePose<double>{h, tilt * a, tilt * b});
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
  const double big = worst_closure_gap(m, PlatePose<double>{0.0, 0.3, 0.3});
  EXPECT_GT(big, 0.1 * kDeg);
  std::cout << "[ measured ] exact-paper gap at alpha = beta = 0.3 rad: " << big / kDeg << " deg\n";
}

TEST(RotorKinematics, Table1PaperMotionExactVersusPaper) {
  // The paper's numerical example (docs/model.md section 6): servo angles of the paper, poses by
  // track_pose from the previous sample (from x = 0 at t = 0), rotor at
  // 5 pi rad/s, t in [0, 2] s at 1 ms. docs/model.md: the plate reaches
  // |h| ~ 8.0 mm, |alpha| ~ 12.2 deg, |beta| ~ 14.5 deg, the blades ~20 deg,
  // and exact and paper pitches differ by up to about 0.36 deg (docs/model.md
  // eq. 3.8, for the relative ring). Asserted: every sample assembles, the
  // extremes within 1.5 % of docs/model.md section 6, the worst exact - paper difference in
  // [0.30, 0.42] deg.
  const Model<double>& m = table1().m;
  PlatePose<double> x{};
  double worst = 0, t_worst = 0, hmax = 0, amax = 0, bmax = 0, pmax = 0;
  for (int k = 0; k < test::kPaperSamples; ++k) {
    const double t = k * test::kPaperStep;
    PlatePose<double> y;
    const Status<double> st = track_pose(m, test::paper_servo(t), x, y);
    ASSERT_TRUE(st.ok()) << st << " at t = " << t;
    x = y;
    BladePitch<double> e, p;
    ASSERT_TRUE(blade_pitch(m, x, test::paper_azimuth(t), Closure::exact, e).ok()) << t;
    ASSERT_TRUE(blade_pitch(m, x, test::paper_azimuth(t), Closure::paper, p).ok()) << t;
    const double d = std::max(std::abs(e[0] - p[0]), std::abs(e[1] - p[1]));
    if (d > worst) worst = d, t_worst = t;
    hmax = std::max(hmax, std::abs(x.h));
    amax = std::max(amax, std::abs(x.alpha));
    bmax = std::max(bmax, std::abs(x.beta));
    pmax = std::max({pmax, std::abs(e[0]), std::abs(e[1])});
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

TEST(RotorKinematics, Table1PaperClosureIsTheDriverRingAtZero) {
  // docs/model.md eq. 3.8: for the paper's rotor topology the planar closure equals the
  // exact closure with ring_yaw = driver at psi_d = 0 to round-off (the
  // driver keeps D_1 and D_2 in the blades' radial plane). Blade pitch,
  // rotor Jacobian and bias over random poses, azimuths and rates (either
  // rotor sense): 1e-14 rad, 1e-13 (Jacobian, rad/rad with h per r_R) and
  // 1e-12 relative (bias). Along the paper's motion the relative ring
  // differs from both by up to ~0.35 deg.
  Params pd;
  pd.rotor.ring_yaw = RingYaw::driver;
  pd.rotor.driver_azimuth = 0;
  const Model<double> driver(pd);
  const Model<double>& rel_m = table1().m;
  Sweep s(28);
  double worst_p = 0, worst_j = 0, worst_b = 0;
  for (int i = 0; i < 3000; ++i) {
    const PlatePose<double> x = test::random_pose(s);
    const double az = s.uniform(-4 * kPi, 4 * kPi);
    BladePitch<double> a, b;
    ASSERT_TRUE(blade_pitch(rel_m, x, az, Closure::paper, a).ok());
    ASSERT_TRUE(blade_pitch(driver, x, az, Closure::exact, b).ok());
    worst_p = std::max(worst_p, (a.theta - b.theta).cwiseAbs().maxCoeff());
    EXPECT_LE((a.theta - b.theta).cwiseAbs().maxCoeff(), 1e-14) << s.note(i);
    RotorJacobian<double> Ja, Jb;
    ASSERT_TRUE(rotor_jacobian(rel_m, x, az, Closure::paper, Ja).ok());
    ASSERT_TRUE(rotor_jacobian(driver, x, az, Closure::exact, Jb).ok());
    Ja.col(0) *= 0.03, Jb.col(0) *= 0.03;
    worst_j = std::max(worst_j, (Ja - Jb).cwiseAbs().maxCoeff());
    EXPECT_LE((Ja - Jb).cwiseAbs().maxCoeff(), 1e-13) << s.note(i);
    const Vec3<double> v(s.uniform(-0.1, 0.1), s.uniform(-6, 6), s.uniform(-6, 6));
    const double w = (i % 2 ? -1 : 1) * s.uniform(5, 25);
    BladeVector<double> xa, xb;
    ASSERT_TRUE(rotor_bias(rel_m, x, az, Closure::paper, v, w, xa).ok());
    ASSERT_TRUE(rotor_bias(driver, x, az, Closure::exact, v, w, xb).ok());
    const double eb = rel(xa, xb, 1.0);
    worst_b = std::max(worst_b, eb);
    EXPECT_LE(eb, 1e-12) << s.note(i);
  }
  PlatePose<double> x{};
  double gap = 0;
  for (int k = 0; k < test::kPaperSamples; ++k) {
    const double t = k * test::kPaperStep;
    PlatePose<double> y;
    ASSERT_TRUE(track_pose(rel_m, test::paper_servo(t), x, y).ok());
    x = y;
    BladePitch<double> a, b;
    ASSERT_TRUE(blade_pitch(driver, x, test::paper_azimuth(t), Closure::exact, a).ok());
    ASSERT_TRUE(blade_pitch(rel_m, x, test::paper_azimuth(t), Closure::exact, b).ok());
    gap = std::max(gap, (a.theta - b.theta).cwiseAbs().maxCoeff());
  }
  EXPECT_GE(gap / kDeg, 0.30);
  EXPECT_LE(gap / kDeg, 0.40);
  std::cout << "[ measured ] paper closure vs driver ring at 0: worst pitch " << worst_p << " rad, Jacobian " << worst_j
            << ", bias (relative) " << worst_b << "; relative vs driver ring along the paper's motion " << gap / kDeg
            << " deg\n";
}

TEST(RotorKinematics, PaperClosureIsRefusedOnOtherRotors) {
  for (const Rig& r : rigs()) {
    if (r.m.rotor.paper_topology) continue;
    SCOPED_TRACE(r.name);
    BladePitch<double> b;
    RotorJacobian<double> J;
    BladeVector<double> xi;
    PlatePose<double> x;
    ServoAngles<double> phi;
    InverseDynamics<double> id;
    const PitchCommand<double> cmd = {0.05, 0.05, 0.05};
    const Vec3<double> zero = Vec3<double>::Zero();
    for (const Status<double>& st :
         {blade_pitch(r.m, PlatePose<double>{}, 0.3, Closure::paper, b),
          rotor_jacobian(r.m, PlatePose<double>{}, 0.3, Closure::paper, J),
          rotor_bias(r.m, PlatePose<double>{}, 0.3, Closure::paper, zero, 10.0, xi),
          plate_pose(r.m, cmd, Closure::paper, x), mix(r.m, cmd, Closure::paper, phi),
          inverse_dynamics(r.m, MechanismState<double>{}, BladeMoments<double>{}, Closure::paper, id)})
      EXPECT_EQ(st.error, Error::closure_unsupported) << st;
  }
  // Table 1 with its horn moved off the blade's radial is no longer the paper's rotor.
  Params p;
  p.rotor.blade.horn = {0.03, 0, 0.01};
  p.rotor.blade.ring_ball = {0.03, 0, 0.01};
  BladePitch<double> b;
  EXPECT_EQ(blade_pitch(Model<double>(p), PlatePose<double>{}, 0.0, Closure::paper, b).error,
            Error::closure_unsupported);
  p = Params{};
  p.rotor.blades = 3;
  EXPECT_EQ(blade_pitch(Model<double>(p), PlatePose<double>{}, 0.0, Closure::paper, b).error,
            Error::closure_unsupported);
}

namespace {

// Over a wide box the expected outcome comes from brute force: the range of
// |E_k(theta) - D_k| over a full turn of the horn; the first blade whose
// range misses l_R is reported with the amount it misses by (tolerance
// 2e-16 m).
void check_unreachable(const Rotor& r, Closure v, Sweep& s, const test::PoseBox& box, int n, int min_count) {
  int count[kMaxBlades + 1] = {};
  int any_blade = 0;
  for (int i = 0; i < n; ++i) {
    const PlatePose<double> x = test::random_pose(s, box);
    const double az = s.uniform(-kPi, kPi);
    int expect_blade = 0;
    double expect_amount = 0, margin = 1;
    for (int k = 0; k < r.blades() && expect_blade == 0; ++k) {
      const test::V3 D = r.ref.D(k, x.h, x.alpha, x.beta, az, r.ring(v));
      const test::Range d = test::range_over_circle([&](double th) { return (r.ref.E(k, az, th) - D).norm(); });
      const double l = r.p.rotor.blade.link;
      margin = std::min({margin, std::abs(l - d.lo), std::abs(l - d.hi)});
      const double mis = test::mismatch(l, d);
      if (mis != 0) expect_blade = k + 1, expect_amount = mis;
    }
    if (margin < 1e-12) continue;
    ++count[expect_blade];
    BladePitch<double> b;
    const Status<double> st = blade_pitch(r.m, x, az, v, b);
    if (expect_blade == 0) {
      EXPECT_TRUE(st.ok() || st.error == Error::plate_singular) << st << " " << closure_name(v) << " " << s.note(i);
      continue;
    }
    ++any_blade;
    EXPECT_EQ(st.error, Error::upper_rod_unreachable) << closure_name(v) << " " << s.note(i);
    EXPECT_EQ(st.index, expect_blade) << closure_name(v) << " " << s.note(i);
    EXPECT_NEAR(st.amount, expect_amount, 2e-16) << closure_name(v) << " " << s.note(i);
  }
  EXPECT_GE(count[0], min_count) << closure_name(v);
  EXPECT_GE(any_blade, min_count) << closure_name(v);
  if (r.blades() == 2)
    for (int k = 1; k <= 2; ++k) EXPECT_GE(count[k], min_count) << closure_name(v) << " blade " << k;
  std::cout << "[ measured ] " << r.name << " " << closure_name(v) << ": reachable " << count[0]
            << ", a link unreachable " << any_blade << "\n";
}

}  // namespace

TEST(RotorKinematics, UnreachableLinkNamesBladeAndMismatchTable1) {
  const Rotor r(table1(), RingYaw::relative);
  for (Closure v : kClosures) {
    Sweep s(28);
    check_unreachable(r, v, s, {0.08, 1.2}, 1500, 20);
  }
}

TEST(RotorKinematics, UnreachableLinkNamesBladeAndMismatchGeneral) {
  for (const Rotor& r : rotors()) {
    if (r.name.rfind("table1", 0) == 0) continue;
    SCOPED_TRACE(r.name);
    Sweep s(128);
    // Driver rings tilted past 90 deg have no frame: the box stays below that.
    check_unreachable(r, Closure::exact, s, {0.06, 1.0}, 300, 5);
  }
}

TEST(RotorKinematics, NonFiniteInputs) {
  // Pose fields are inputs 1..3, the azimuth 4, the rates (x_dot, theta_t_dot) 5.
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  const Model<double>& m = table1().m;
  const PlatePose<double> x0{1e-3, 0.1, -0.1};
  const Vec3<double> v0(0.01, 1, -1);
  for (Closure v : kClosures)
    for (double b : bad) {
      BladePitch<double> out;
      RotorJacobian<double> J;
      BladeVector<double> xi;
      for (int k = 0; k < 3; ++k) {
        Vec3<double> xv = x0.vec();
        xv[k] = b;
        const PlatePose<double> xb = PlatePose<double>::from(xv);
        for (const Status<double>& st : {blade_pitch(m, xb, 0.3, v, out), rotor_jacobian(m, xb, 0.3, v, J),
                                         rotor_bias(m, xb, 0.3, v, v0, 15.7, xi)}) {
          EXPECT_EQ(st.error, Error::non_finite_input);
          EXPECT_EQ(st.index, k + 1);
        }
        Vec3<double> vb = v0;
        vb[k] = b;
        const Status<double> st = rotor_bias(m, x0, 0.3, v, vb, 15.7, xi);
        EXPECT_EQ(st.error, Error::non_finite_input);
        EXPECT_EQ(st.index, 5);
      }
      for (const Status<double>& st : {blade_pitch(m, x0, b, v, out), rotor_jacobian(m, x0, b, v, J),
                                       rotor_bias(m, x0, b, v, v0, 15.7, xi)}) {
        EXPECT_EQ(st.error, Error::non_finite_input);
        EXPECT_EQ(st.index, 4);
      }
      const Status<double> st = rotor_bias(m, x0, 0.3, v, v0, b, xi);
      EXPECT_EQ(st.error, Error::non_finite_input);
      EXPECT_EQ(st.index, 5);
    }
}

TEST(RotorKinematics, HornTangentToItsLinkIsReported) {
  // A horn tangent to its link (e . dE/dtheta = 0) is the edge of the link's
  // reach; the flag is tested on loops with delta forced to 0 for the last blade.
  for (const Rotor& r : rotors()) {
    SCOPED_TRACE(r.name);
    for (Closure v : kClosures) {
      if (v == Closure::paper && !r.m.rotor.paper_topology) continue;
      RotorLoops<double> L;
      BladePitch<double> b;
      ASSERT_TRUE(blade_pitch(r.m, trig_of(PlatePose<double>{}), 1.0, 0.0, v, b, &L).ok());
      const int k = r.blades() - 1;
      L.blade[k].delta = 0;
      RotorJacobian<double> J;
      Status<double> st = rotor_jacobian(L, J);
      EXPECT_EQ(st.error, Error::blade_singular);
      EXPECT_EQ(st.index, k + 1);
      BladeVector<double> xi;
      st = rotor_bias(r.m, L, Vec3<double>(0, 1, 0), 15.7, xi);
      EXPECT_EQ(st.error, Error::blade_singular);
      EXPECT_EQ(st.index, k + 1);
    }
  }
}
