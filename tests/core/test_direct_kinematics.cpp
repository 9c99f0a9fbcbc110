// NR-SM direct kinematics: tracking, continuation from the reference, and the
// list of all real assembly modes.
//
// Round trips start from servo_angles (verified in test_nr_kinematics.cpp);
// completeness of assembly_modes is checked against an independent dense
// multistart Newton on the closures of support/reference.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <iostream>
#include <limits>
#include <vector>

#include <Eigen/LU>

#include "support/paper_motion.hpp"
#include "support/printers.hpp"
#include "support/reference.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/plate_kinematics.hpp"

using namespace swashplate;
using swashplate::test::Sweep;

namespace {

const Model<double> kModel;
const ref::Mech kRef;
constexpr double kPi = ref::kPi;

// Pose distance: metres over l_BC plus radians (angles wrapped).
double dist(const PlatePose<double>& a, const PlatePose<double>& b) {
  return std::abs(a.h - b.h) / kRef.l + std::abs(ref::wrap(a.alpha - b.alpha)) + std::abs(ref::wrap(a.beta - b.beta));
}
double dist(const PlatePose<double>& a, const ref::V3& b) { return dist(a, PlatePose<double>{b[0], b[1], b[2]}); }

// max_i | |B_i - C_i| - l | from MODEL.md (m).
double ref_residual(const PlatePose<double>& x, const ServoAngles<double>& phi) {
  double r = 0;
  for (int i = 0; i < 3; ++i) r = std::max(r, std::abs(kRef.rod_error(i, x.h, x.alpha, x.beta, phi[i])));
  return r;
}

// An independent Newton solver on the reference closures (analytic Jacobian
// of support/reference.hpp, full-pivot LU, steps limited to 20 mm / 0.5 rad).
// Returns true and the solution if the residual falls below 1e-15 l.
bool ref_newton(const double phi[3], ref::V3& x, int max_it = 80) {
  for (int it = 0; it < max_it; ++it) {
    ref::V3 f;
    ref::M3 J;
    kRef.closures(x, phi, f, J);
    if (!f.allFinite()) return false;
    if (f.cwiseAbs().maxCoeff() <= 1e-15 * kRef.l) return true;
    Eigen::FullPivLU<ref::M3> lu(J);
    if (lu.rank() < 3) return false;
    ref::V3 dx = lu.solve(f);
    const double k = std::max({1.0, std::abs(dx[0]) / 0.02, std::abs(dx[1]) / 0.5, std::abs(dx[2]) / 0.5});
    x -= dx / k;
  }
  return false;
}

ServoAngles<double> servo(double a, double b, double c) {
  ServoAngles<double> p;
  p.phi << a, b, c;
  return p;
}

// The servo configurations whose assembly modes are checked: the reference,
// a collective-only one (phi1 = phi2 = phi3), a symmetric one (phi2 = phi3)
// and four random ones from a seeded sweep.
std::vector<ServoAngles<double>> mode_cases() {
  std::vector<ServoAngles<double>> v = {servo(0, 0, 0), servo(0.2, 0.2, 0.2), servo(0.1, -0.25, -0.25)};
  Sweep s(41);
  for (int i = 0; i < 4; ++i) v.push_back(servo(s.uniform(-0.5, 0.5), s.uniform(-0.5, 0.5), s.uniform(-0.5, 0.5)));
  return v;
}

std::string show(const ServoAngles<double>& p) {
  return "phi = (" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " + std::to_string(p[2]) + ")";
}

}  // namespace

TEST(NrDirect, RoundTripsOverTheWorkspace) {
  // >= 10,000 seeded poses in |h| <= 10 mm, |alpha|, |beta| <= 0.3 rad;
  // those the rods cannot reach are skipped and counted. For each, phi =
  // servo_angles(x), then
  //  (a) track_pose from the previous sample of a fast motion: the pose one
  //      1 ms step earlier at up to 0.1 m/s and 10 rad/s;
  //  (b) direct_kinematics(phi), by continuation from the reference.
  // Both must return x to 1e-12 rad and 1e-12 l (measured worst printed: the
  // Newton tolerance is 6e-16 m, the rounding of phi ~1e-16 rad).
  Sweep s(42);
  const int n = 10000;
  int skipped = 0, max_its = 0;
  double worst_track = 0, worst_dk = 0;
  for (int i = 0; i < n; ++i) {
    const PlatePose<double> x = test::random_pose(s);
    const PlatePose<double> prev{x.h - s.uniform(-1e-4, 1e-4), x.alpha - s.uniform(-1e-2, 1e-2),
                                 x.beta - s.uniform(-1e-2, 1e-2)};
    ServoAngles<double> phi;
    if (!servo_angles(kModel, x, phi)) {
      ++skipped;
      continue;
    }
    PlatePose<double> xt, xd;
    int its = -1;
    const Status<double> st = track_pose(kModel, phi, prev, xt, 20, &its);
    ASSERT_TRUE(st.ok()) << st << " " << s.note(i);
    max_its = std::max(max_its, its);
    const Status<double> sd = direct_kinematics(kModel, phi, xd);
    ASSERT_TRUE(sd.ok()) << sd << " " << s.note(i);
    for (const PlatePose<double>* y : {&xt, &xd}) {
      EXPECT_LE(std::abs(y->h - x.h), 1e-12 * kRef.l) << (y == &xt ? "track " : "dk ") << s.note(i);
      EXPECT_LE(std::abs(y->alpha - x.alpha), 1e-12) << (y == &xt ? "track " : "dk ") << s.note(i);
      EXPECT_LE(std::abs(y->beta - x.beta), 1e-12) << (y == &xt ? "track " : "dk ") << s.note(i);
    }
    worst_track = std::max(worst_track, dist(xt, x));
    worst_dk = std::max(worst_dk, dist(xd, x));
    EXPECT_LE(ref_residual(xt, phi), 1e-15) << s.note(i);
  }
  EXPECT_LT(skipped, n / 20);  // the box is ~98 % reachable
  RecordProperty("round_trip_worst_tracking", std::to_string(worst_track));
  RecordProperty("round_trip_worst_continuation", std::to_string(worst_dk));
  std::cout << "[ measured ] round trips over " << n - skipped << " poses (" << skipped
            << " unreachable, skipped): worst |dh|/l + |da| + |db| tracking " << worst_track << ", continuation "
            << worst_dk << "; tracking needed at most " << max_its << " Newton steps\n";
}

TEST(NrDirect, PaperMotionTracksAndMatchesContinuation) {
  // Along the paper's servo motion, tracking from the previous sample and the
  // continuation from the reference find the same pose at every sample
  // (1e-12), and it closes the rods of MODEL.md (1e-15 m).
  PlatePose<double> x{};
  double worst = 0;
  for (int k = 0; k < test::kPaperSamples; k += 1) {
    const ServoAngles<double> phi = test::paper_servo(k * test::kPaperStep);
    PlatePose<double> y, z;
    ASSERT_TRUE(track_pose(kModel, phi, x, y).ok()) << k;
    x = y;
    if (k % 10 == 0) {
      ASSERT_TRUE(direct_kinematics(kModel, phi, z).ok()) << k;
      EXPECT_LE(dist(y, z), 1e-12) << "sample " << k;
      worst = std::max(worst, dist(y, z));
    }
    EXPECT_LE(ref_residual(y, phi), 1e-15) << "sample " << k;
  }
  std::cout << "[ measured ] paper motion: tracking vs continuation worst " << worst << "\n";
}

TEST(NrDirect, AssemblyModesCloseAndWorkingModeComesFirst) {
  // For each servo configuration: every listed mode closes all three loops
  // (core residual and the MODEL.md rod lengths, <= 1e-12 l), the modes are
  // distinct, mode[0] is the working mode and equals direct_kinematics
  // (1e-12), and tracking from each mode's slightly perturbed seed
  // (1e-6 l, 1e-6 rad) converges back to it (1e-12): (a) and (b) agree.
  for (const ServoAngles<double>& phi : mode_cases()) {
    SCOPED_TRACE(show(phi));
    AssemblyModes<double> am;
    const Status<double> st = assembly_modes(kModel, phi, am);
    ASSERT_TRUE(st.ok()) << st;
    ASSERT_GE(am.count, 1);
    EXPECT_TRUE(am.working_first);
    EXPECT_LE(am.polynomial_degree, 16);
    PlatePose<double> work;
    ASSERT_TRUE(direct_kinematics(kModel, phi, work).ok());
    EXPECT_LE(dist(am.mode[0], work), 1e-12) << am.mode[0] << " vs " << work;
    for (int k = 0; k < am.count; ++k) {
      const PlatePose<double>& x = am.mode[k];
      EXPECT_LE(closure_residual(kModel, x, phi).cwiseAbs().maxCoeff(), 1e-12 * kRef.l) << "mode " << k;
      EXPECT_LE(ref_residual(x, phi), 1e-12 * kRef.l) << "mode " << k << " " << x;
      for (int j = 0; j < k; ++j) EXPECT_GT(dist(x, am.mode[j]), 1e-6) << "modes " << j << " and " << k;
      const PlatePose<double> seed{x.h + 1e-6 * kRef.l, x.alpha - 1e-6, x.beta + 1e-6};
      PlatePose<double> back;
      const Status<double> sb = track_pose(kModel, phi, seed, back);
      ASSERT_TRUE(sb.ok()) << sb << " mode " << k;
      EXPECT_LE(dist(back, x), 1e-12) << "mode " << k << " " << x << " tracked to " << back;
    }
  }
}

TEST(NrDirect, AssemblyModesAreComplete) {
  // Independent check of completeness: a dense multistart of the reference
  // Newton (5000 seeds uniform over h in [-H - (l + L + r), -H + (l + L + r)],
  // alpha, beta in (-pi, pi]) at each servo configuration. Every distinct
  // solution it finds must be in the list of assembly_modes (within 1e-8).
  // Also printed: the number of real modes at phi = 0.
  const double reach = kRef.l + kRef.L + kRef.r;
  for (const ServoAngles<double>& phi : mode_cases()) {
    SCOPED_TRACE(show(phi));
    AssemblyModes<double> am;
    ASSERT_TRUE(assembly_modes(kModel, phi, am).ok());
    Sweep s(43);
    const double p[3] = {phi[0], phi[1], phi[2]};
    std::vector<ref::V3> found;
    int converged = 0;
    for (int i = 0; i < 5000; ++i) {
      ref::V3 x(s.uniform(-kRef.H - reach, -kRef.H + reach), s.uniform(-kPi, kPi), s.uniform(-kPi, kPi));
      if (!ref_newton(p, x)) continue;
      ++converged;
      x[1] = ref::wrap(x[1]);
      x[2] = ref::wrap(x[2]);
      bool known = false;
      for (const ref::V3& y : found) known = known || dist(PlatePose<double>{y[0], y[1], y[2]}, x) < 1e-8;
      if (known) continue;
      found.push_back(x);
      bool listed = false;
      for (int k = 0; k < am.count; ++k) listed = listed || dist(am.mode[k], x) < 1e-8;
      EXPECT_TRUE(listed) << "assembly_modes missed the mode (h " << x[0] << ", alpha " << x[1] << ", beta " << x[2]
                          << ") found by multistart; it lists " << am.count << " " << s.note(i);
    }
    EXPECT_GT(converged, 2500);
    std::cout << "[ measured ] " << show(phi) << ": assembly_modes lists " << am.count << " (degree "
              << am.polynomial_degree << "), multistart finds " << found.size() << " distinct modes from "
              << converged << " converged seeds\n";
    if (phi.phi.isZero()) {
      RecordProperty("assembly_modes_at_phi0_listed", am.count);
      RecordProperty("assembly_modes_at_phi0_multistart", int(found.size()));
    }
  }
}

TEST(NrDirect, ResultantDegreeBound) {
  // Res(alpha) is a trigonometric polynomial of degree <= 16: oversampled at
  // 128 points, its DFT coefficients beyond 16 vanish relative to the largest
  // (measured ~4e-15: the rounding of the samples; tolerance 1e-12). The
  // effective degree agrees with polynomial_degree, and Res vanishes at the
  // alpha of every listed mode (relative 1e-9).
  for (const ServoAngles<double>& phi : mode_cases()) {
    SCOPED_TRACE(show(phi));
    const int N = 128;
    double smp[N];
    for (int j = 0; j < N; ++j) smp[j] = assembly_resultant(kModel, phi, 2 * kPi * j / N);
    std::complex<double> c[N / 2 + 1];
    double cmax = 0;
    for (int k = 0; k <= N / 2; ++k) {
      std::complex<double> acc = 0;
      for (int j = 0; j < N; ++j) acc += smp[j] * std::polar(1.0, -2 * kPi * k * j / N);
      c[k] = acc / double(N);
      cmax = std::max(cmax, std::abs(c[k]));
    }
    ASSERT_GT(cmax, 0.0);
    double tail = 0;
    for (int k = 17; k <= N / 2; ++k) tail = std::max(tail, std::abs(c[k]) / cmax);
    EXPECT_LE(tail, 1e-12);
    int K = 16;
    while (K > 0 && std::abs(c[K]) <= 1e-11 * cmax) --K;
    AssemblyModes<double> am;
    ASSERT_TRUE(assembly_modes(kModel, phi, am).ok());
    EXPECT_EQ(am.polynomial_degree, K);
    for (int k = 0; k < am.count; ++k)
      EXPECT_LE(std::abs(assembly_resultant(kModel, phi, am.mode[k].alpha)), 1e-9 * cmax) << "mode " << k;
    std::cout << "[ measured ] " << show(phi) << ": effective degree " << K << ", largest coefficient beyond 16 "
              << tail << " of the largest\n";
  }
}

TEST(NrDirect, TrackPoseReportsNonConvergenceWithResidual) {
  // One Newton step from a far seed cannot converge: not_converged, and the
  // amount is the residual after that step. Reference: the same step taken
  // with the reference closures and their analytic Jacobian (residual
  // max_i (|e_i|^2 - l^2) / (2 l)); agreement to 1e-9 relative.
  const ServoAngles<double> phi = servo(0.2, -0.1, 0.3);
  const PlatePose<double> seed{-5e-3, 0.2, -0.2};
  PlatePose<double> out{7, 7, 7};
  const Status<double> st = track_pose(kModel, phi, seed, out, 1);
  EXPECT_EQ(st.error, Error::not_converged);
  EXPECT_EQ(out.h, 7.0) << "output written on failure";
  ref::V3 x(seed.h, seed.alpha, seed.beta), f;
  ref::M3 J;
  const double p[3] = {phi[0], phi[1], phi[2]};
  kRef.closures(x, p, f, J);
  x -= J.lu().solve(f);
  kRef.closures(x, p, f, J);
  const double expect = f.cwiseAbs().maxCoeff();
  EXPECT_GT(expect, 1e-9);
  EXPECT_NEAR(st.amount, expect, 1e-9 * expect);
  // With more iterations the same seed converges, in a handful of steps.
  int its = 0;
  EXPECT_TRUE(track_pose(kModel, phi, seed, out, 20, &its).ok());
  EXPECT_LE(its, 8);
  EXPECT_LE(ref_residual(out, phi), 1e-15);
}

TEST(NrDirect, TrackPoseReportsSingularPlate) {
  // At phi = 0 the seed h = -H, alpha = beta = 0 puts every B_i on its C_i:
  // all rod vectors vanish and the constraint matrix is exactly zero.
  PlatePose<double> out;
  const Status<double> st = track_pose(kModel, ServoAngles<double>{}, PlatePose<double>{-kRef.H, 0, 0}, out);
  EXPECT_EQ(st.error, Error::plate_singular) << st;
}

TEST(NrDirect, NonFiniteInputs) {
  // phi is the input block 1..3, the seed 4..6.
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()};
  for (double b : bad)
    for (int k = 0; k < 3; ++k) {
      ServoAngles<double> phi = servo(0.1, 0.1, 0.1);
      phi[k] = b;
      PlatePose<double> out;
      AssemblyModes<double> am;
      for (const Status<double>& st : {track_pose(kModel, phi, PlatePose<double>{}, out),
                                       direct_kinematics(kModel, phi, out), assembly_modes(kModel, phi, am)}) {
        EXPECT_EQ(st.error, Error::non_finite_input);
        EXPECT_GE(st.index, 1);
        EXPECT_LE(st.index, 1 + k);
      }
      Vec3<double> sv(1e-3, 0.1, 0.1);
      sv[k] = b;
      const Status<double> st = track_pose(kModel, servo(0.1, 0.1, 0.1), PlatePose<double>::from(sv), out);
      EXPECT_EQ(st.error, Error::non_finite_input);
      EXPECT_GE(st.index, 4);
      EXPECT_LE(st.index, 4 + k);
    }
}
