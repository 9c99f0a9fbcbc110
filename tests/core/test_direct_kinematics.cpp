// Direct kinematics of the non-rotating side: tracking, continuation from the
// design pose, following a motion, the list of all real assembly modes, and
// the binding of 4 servos, on Table 1 and on every template and random
// general mechanism.
//
// Round trips start from servo_angles (verified in test_plate_kinematics.cpp);
// completeness of assembly_modes is checked against an independent dense
// multi-start Newton on the closures of support/mechanism.hpp, the binding
// against an independent least-squares pose from the same points.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <iostream>
#include <limits>
#include <map>
#include <vector>

#include <Eigen/LU>

#include "support/mechanism.hpp"
#include "support/paper_motion.hpp"
#include "support/printers.hpp"
#include "support/random_mechanism.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/plate_kinematics.hpp"

using namespace swashplate;
using swashplate::test::Rig;
using swashplate::test::Sweep;

namespace {

constexpr double kPi = test::kRefPi;

const std::vector<Rig>& rigs() { return test::rigs(); }
const Rig& table1() { return rigs().front(); }

// Pose distance: metres over the shortest rod plus radians (angles wrapped).
double dist(const Rig& r, const PlatePose<double>& a, const PlatePose<double>& b) {
  return std::abs(a.h - b.h) / r.m.scale_rod + std::abs(test::wrap(a.alpha - b.alpha)) +
         std::abs(test::wrap(a.beta - b.beta));
}

// max_i | |B_i - C_i| - l_i | from support/mechanism.hpp (m).
double ref_residual(const Rig& r, const PlatePose<double>& x, const ServoAngles<double>& phi, int n = -1) {
  double e = 0;
  for (int i = 0; i < (n < 0 ? r.n() : n); ++i) e = std::max(e, std::abs(r.ref.rod_error(i, x.h, x.alpha, x.beta, phi[i])));
  return e;
}

// An independent Newton solver on the first three closures of
// support/mechanism.hpp (their analytic Jacobian, full-pivot LU, steps
// limited to 20 mm / 0.5 rad), the arm balls C_i computed once. Returns
// true and the solution if the residual falls below 1e-15 l.
struct RefSolver {
  const test::Mechanism& M;
  test::V3 C[kMaxServos];
  double l[kMaxServos];
  RefSolver(const test::Mechanism& m, const ServoAngles<double>& phi) : M(m) {
    for (int i = 0; i < M.n; ++i) C[i] = M.C(i, phi[i]), l[i] = M.P.servo[i].rod;
  }
  void closures(const test::V3& x, test::V3& f, test::M3& J) const {
    const test::M3 R = M.R_NR(x[1], x[2]), Ra = M.dR_da(x[1], x[2]), Rb = M.dR_db(x[1], x[2]);
    for (int i = 0; i < 3; ++i) {
      const test::V3& b = M.P.servo[i].ball;
      const test::V3 e = M.O(x[0]) + R * b - C[i];
      f[i] = (e.squaredNorm() - l[i] * l[i]) / (2 * l[i]);
      J(i, 0) = e[1] / l[i];
      J(i, 1) = e.dot(Ra * b) / l[i];
      J(i, 2) = e.dot(Rb * b) / l[i];
    }
  }
  bool newton(test::V3& x, int max_it = 80) const {
    for (int it = 0; it < max_it; ++it) {
      test::V3 f;
      test::M3 J;
      closures(x, f, J);
      if (!f.allFinite()) return false;
      if (f.cwiseAbs().maxCoeff() <= 1e-15 * l[0]) return true;
      Eigen::FullPivLU<test::M3> lu(J);
      if (lu.rank() < 3) return false;
      const test::V3 dx = lu.solve(f);
      const double k = std::max({1.0, std::abs(dx[0]) / 0.02, std::abs(dx[1]) / 0.5, std::abs(dx[2]) / 0.5});
      x -= dx / k;
    }
    return false;
  }
};

ServoAngles<double> servo(double a, double b, double c) {
  ServoAngles<double> p;
  p.phi << a, b, c, 0;
  return p;
}

std::string show(const ServoAngles<double>& p, int n) {
  std::string s = "phi = (";
  for (int i = 0; i < n; ++i) s += std::to_string(p[i]) + (i + 1 < n ? ", " : ")");
  return s;
}

}  // namespace

// ------------------------------------------------------------ round trips

namespace {

struct RoundTrip {
  double track = 0, dk = 0;
  int max_its = 0, skipped = 0;
};

// For each pose of the box: phi = servo_angles(x), then
//  (a) track_pose from the previous sample of a fast motion (the pose one
//      1 ms step earlier at up to 0.1 m/s and 10 rad/s);
//  (b) direct_kinematics(phi), by continuation from the design pose.
// Both must return x to 1e-12 rad and 1e-12 of the shortest rod, and close
// the rods of support/mechanism.hpp to 1e-15 m.
RoundTrip round_trips(const Rig& r, Sweep& s, const test::PoseBox& box, int n) {
  RoundTrip out;
  const double l = r.m.scale_rod;
  for (int i = 0; i < n; ++i) {
    const PlatePose<double> x = test::random_pose(s, box);
    const PlatePose<double> prev{x.h - s.uniform(-1e-4, 1e-4), x.alpha - s.uniform(-1e-2, 1e-2),
                                 x.beta - s.uniform(-1e-2, 1e-2)};
    ServoAngles<double> phi;
    if (!servo_angles(r.m, x, phi)) {
      ++out.skipped;
      continue;
    }
    PlatePose<double> xt, xd;
    int its = -1;
    const Status<double> st = track_pose(r.m, phi, prev, xt, 20, &its);
    EXPECT_TRUE(st.ok()) << st << " " << s.note(i);
    out.max_its = std::max(out.max_its, its);
    const Status<double> sd = direct_kinematics(r.m, phi, xd);
    EXPECT_TRUE(sd.ok()) << sd << " " << s.note(i);
    if (!st || !sd) continue;
    for (const PlatePose<double>* y : {&xt, &xd}) {
      const char* what = y == &xt ? "track " : "dk ";
      EXPECT_LE(std::abs(y->h - x.h), 1e-12 * l) << what << s.note(i);
      EXPECT_LE(std::abs(y->alpha - x.alpha), 1e-12) << what << s.note(i);
      EXPECT_LE(std::abs(y->beta - x.beta), 1e-12) << what << s.note(i);
    }
    out.track = std::max(out.track, dist(r, xt, x));
    out.dk = std::max(out.dk, dist(r, xd, x));
    EXPECT_LE(ref_residual(r, xt, phi), 1e-15) << s.note(i);
    EXPECT_LE(ref_residual(r, xd, phi), 1e-15) << s.note(i);
  }
  return out;
}

}  // namespace

TEST(DirectKinematics, RoundTripsOverTheWorkspaceTable1) {
  // 10,000 seeded poses in |h| <= 10 mm, |alpha|, |beta| <= 0.3 rad; those the
  // rods cannot reach are skipped and counted. Measured worst printed: the
  // Newton tolerance is 6e-16 m, the rounding of phi ~1e-16 rad.
  Sweep s(42);
  const RoundTrip rt = round_trips(table1(), s, {10e-3, 0.30}, 10000);
  EXPECT_LT(rt.skipped, 10000 / 20);  // the box is ~98 % reachable
  RecordProperty("round_trip_worst_tracking", std::to_string(rt.track));
  RecordProperty("round_trip_worst_continuation", std::to_string(rt.dk));
  std::cout << "[ measured ] table1: round trips over " << 10000 - rt.skipped << " poses: worst |dh|/l + |da| + |db| "
            << "tracking " << rt.track << ", continuation " << rt.dk << "; at most " << rt.max_its
            << " Newton steps\n";
}

TEST(DirectKinematics, RoundTripsOverTheWorkspaceGeneral) {
  // Every template and random mechanism, 2000 poses of its box each (with 4
  // servos the least-squares pose of consistent angles is the pose itself).
  double worst = 0;
  for (const Rig& r : rigs()) {
    SCOPED_TRACE(r.name);
    Sweep s(142);
    const RoundTrip rt = round_trips(r, s, r.box, 2000);
    EXPECT_LT(rt.skipped, 2000 / 10);
    worst = std::max({worst, rt.track, rt.dk});
    std::cout << "[ measured ] " << r.name << ": round trips over " << 2000 - rt.skipped
              << " poses: worst |dh|/l + |da| + |db| tracking " << rt.track << ", continuation " << rt.dk
              << "; at most " << rt.max_its << " Newton steps\n";
  }
  RecordProperty("round_trip_worst_every_mechanism", std::to_string(worst));
}

TEST(DirectKinematics, PaperMotionTracksAndMatchesContinuation) {
  // Along the paper's servo motion, tracking from the previous sample, the
  // continuation from the design pose and follow_pose find the same pose at
  // every sample (1e-12), and it closes the rods (1e-15 m).
  const Rig& r = table1();
  PlatePose<double> x{}, xf{};
  ServoAngles<double> prev{};
  double worst = 0;
  for (int k = 0; k < test::kPaperSamples; k += 1) {
    const ServoAngles<double> phi = test::paper_servo(k * test::kPaperStep);
    PlatePose<double> y, z, f;
    ASSERT_TRUE(track_pose(r.m, phi, x, y).ok()) << k;
    x = y;
    ASSERT_TRUE(follow_pose(r.m, prev, xf, phi, f).ok()) << k;
    xf = f;
    prev = phi;
    EXPECT_LE(dist(r, y, f), 1e-12) << "sample " << k;
    if (k % 10 == 0) {
      ASSERT_TRUE(direct_kinematics(r.m, phi, z).ok()) << k;
      EXPECT_LE(dist(r, y, z), 1e-12) << "sample " << k;
      worst = std::max(worst, dist(r, y, z));
    }
    EXPECT_LE(ref_residual(r, y, phi), 1e-15) << "sample " << k;
  }
  std::cout << "[ measured ] paper motion: tracking vs continuation worst " << worst << "\n";
}

TEST(DirectKinematics, FollowPoseKeepsTheWorkingModeGivenAWrongGuess) {
  // follow_pose from a sample on the working mode with a guess in ANOTHER
  // assembly mode (the tracking there would converge to it): the jump is
  // detected and the working mode returned, equal to direct_kinematics.
  for (const Rig& r : rigs()) {
    if (r.n() != 3) continue;
    SCOPED_TRACE(r.name);
    Sweep s(143);
    int tried = 0;
    for (int i = 0; i < 20; ++i) {
      const PlatePose<double> x0 = test::random_pose(s, r.box), x1 = test::random_pose(s, {r.box.h / 10, r.box.tilt / 10});
      const PlatePose<double> x{x0.h, x0.alpha, x0.beta}, y{x0.h + x1.h, x0.alpha + x1.alpha, x0.beta + x1.beta};
      ServoAngles<double> p0, p1;
      if (!servo_angles(r.m, x, p0) || !servo_angles(r.m, y, p1)) continue;
      AssemblyModes<double> am;
      ASSERT_TRUE(assembly_modes(r.m, p1, am).ok());
      if (am.count < 2) continue;
      ++tried;
      PlatePose<double> out, dk;
      ASSERT_TRUE(follow_pose(r.m, p0, x, p1, out, &am.mode[1]).ok()) << s.note(i);
      ASSERT_TRUE(direct_kinematics(r.m, p1, dk).ok());
      EXPECT_LE(dist(r, out, y), 1e-12) << s.note(i) << " returned " << out << " instead of " << y;
      EXPECT_LE(dist(r, dk, y), 1e-12) << s.note(i);
    }
    EXPECT_GT(tried, 5);
  }
}

// ------------------------------------------------------------ assembly modes

namespace {

// The servo configurations whose assembly modes are checked: the design
// angles phi_ref and three from random reachable poses (consistent angles,
// so that with 4 servos a mode exists); for Table 1 also the old cases: a
// collective-only one (phi1 = phi2 = phi3) and a symmetric one (phi2 = phi3).
std::vector<ServoAngles<double>> mode_cases(const Rig& r) {
  std::vector<ServoAngles<double>> v = {r.m.phi_ref};
  if (r.table1()) {
    v.push_back(servo(0.2, 0.2, 0.2));
    v.push_back(servo(0.1, -0.25, -0.25));
  }
  Sweep s(41);
  while (v.size() < (r.table1() ? 7u : 4u)) {
    ServoAngles<double> phi;
    if (servo_angles(r.m, test::random_pose(s, r.box), phi)) v.push_back(phi);
  }
  return v;
}

}  // namespace

TEST(DirectKinematics, AssemblyModesCloseAndWorkingModeComesFirst) {
  // For each servo configuration: every listed mode closes all loops (the
  // core's residual and the rods of support/mechanism.hpp, <= 1e-12 l), the
  // modes are distinct, mode[0] is the working mode and equals
  // direct_kinematics (1e-12), and tracking from each mode's slightly
  // perturbed seed (1e-6 l, 1e-6 rad) converges back to it (1e-12).
  for (const Rig& r : rigs()) {
    for (const ServoAngles<double>& phi : mode_cases(r)) {
      SCOPED_TRACE(r.name + " " + show(phi, r.n()));
      const double l = r.m.scale_rod;
      AssemblyModes<double> am;
      const Status<double> st = assembly_modes(r.m, phi, am);
      ASSERT_TRUE(st.ok()) << st;
      ASSERT_GE(am.count, 1);
      EXPECT_TRUE(am.working_first);
      EXPECT_LE(am.polynomial_degree, 34);
      PlatePose<double> work;
      ASSERT_TRUE(direct_kinematics(r.m, phi, work).ok());
      EXPECT_LE(dist(r, am.mode[0], work), 1e-12) << am.mode[0] << " vs " << work;
      for (int k = 0; k < am.count; ++k) {
        const PlatePose<double>& x = am.mode[k];
        EXPECT_LE(closure_residual(r.m, x, phi).cwiseAbs().maxCoeff(), 1e-12 * l) << "mode " << k;
        EXPECT_LE(ref_residual(r, x, phi), 1e-12 * l) << "mode " << k << " " << x;
        EXPECT_LE(std::abs(x.alpha), kPi);
        EXPECT_LE(std::abs(x.beta), kPi);
        for (int j = 0; j < k; ++j) EXPECT_GT(dist(r, x, am.mode[j]), 1e-6) << "modes " << j << " and " << k;
        const PlatePose<double> seed{x.h + 1e-6 * l, x.alpha - 1e-6, x.beta + 1e-6};
        PlatePose<double> back;
        const Status<double> sb = track_pose(r.m, phi, seed, back);
        ASSERT_TRUE(sb.ok()) << sb << " mode " << k;
        EXPECT_LE(dist(r, back, x), 1e-12) << "mode " << k << " " << x << " tracked to " << back;
      }
    }
  }
}

TEST(DirectKinematics, AssemblyModesAreComplete) {
  // Independent check of completeness: a dense multi-start of the reference
  // Newton (RefSolver above) from a grid of 16 x 24 x 24 seeds over the plate
  // centre's whole reach, y = H + h in [-reach, reach] with reach = min_i
  // (|A_i| + |c_i| + l_i + |B_i^p|) (the plate centre is never farther from
  // the origin), and alpha, beta in (-pi, pi], at each servo configuration.
  // With 4 servos the search solves servos 1-3 and keeps the solutions that
  // close servo 4 to 1e-7 of its rod, as docs/model.md section 2.10 defines the modes.
  // Every distinct solution the search finds must be in the list of
  // assembly_modes (within 1e-8), and every listed mode must be found by the
  // search. Printed: the number of real modes at phi_ref per mechanism.
  std::map<std::string, int> at_ref;
  for (const Rig& r : rigs()) {
    double reach = std::numeric_limits<double>::infinity();
    for (int i = 0; i < r.n(); ++i) {
      const ServoDescription<double>& d = r.p.servo[i];
      reach = std::min(reach, d.pivot.norm() + d.arm.norm() + d.rod + d.ball.norm());
    }
    const double H = r.p.plate.height;
    const std::vector<ServoAngles<double>> cases = mode_cases(r);
    for (std::size_t c = 0; c < cases.size(); ++c) {
      const ServoAngles<double>& phi = cases[c];
      SCOPED_TRACE(r.name + " " + show(phi, r.n()));
      AssemblyModes<double> am;
      ASSERT_TRUE(assembly_modes(r.m, phi, am).ok());
      const RefSolver ref(r.ref, phi);
      std::vector<PlatePose<double>> found;
      int converged = 0;
      const int nh = 16, na = 24;
      for (int ih = 0; ih < nh; ++ih)
        for (int ia = 0; ia < na; ++ia)
          for (int ib = 0; ib < na; ++ib) {
            test::V3 x(-H - reach + 2 * reach * (ih + 0.5) / nh, -kPi + 2 * kPi * (ia + 0.5) / na,
                       -kPi + 2 * kPi * (ib + 0.5) / na);
            if (!ref.newton(x)) continue;
            ++converged;
            const PlatePose<double> y{x[0], test::wrap(x[1]), test::wrap(x[2])};
            if (r.n() == 4 && std::abs(r.ref.rod_error(3, y.h, y.alpha, y.beta, phi[3])) > 1e-7 * r.p.servo[3].rod)
              continue;
            bool known = false;
            for (const PlatePose<double>& z : found) known = known || dist(r, z, y) < 1e-8;
            if (known) continue;
            found.push_back(y);
            bool listed = false;
            for (int k = 0; k < am.count; ++k) listed = listed || dist(r, am.mode[k], y) < 1e-8;
            EXPECT_TRUE(listed) << "assembly_modes missed the mode " << y << " found by the multi-start; it lists "
                                << am.count;
          }
      for (int k = 0; k < am.count; ++k) {
        bool seen = false;
        for (const PlatePose<double>& z : found) seen = seen || dist(r, am.mode[k], z) < 1e-8;
        EXPECT_TRUE(seen) << "listed mode " << k << " " << am.mode[k] << " not found by the multi-start";
      }
      EXPECT_GT(converged, nh * na * na / 4);
      std::cout << "[ measured ] " << r.name << " " << show(phi, r.n()) << ": assembly_modes lists " << am.count
                << " (degree " << am.polynomial_degree << "), multi-start finds " << found.size() << " from "
                << converged << " converged seeds\n";
      if (c == 0) at_ref[r.name] = am.count;  // at phi_ref
    }
  }
  std::cout << "[ measured ] real assembly modes at phi_ref:";
  for (const Rig& r : rigs()) std::cout << " " << r.name << " " << at_ref[r.name] << ";";
  std::cout << "\n";
  RecordProperty("assembly_modes_at_phi_ref_table1", at_ref["table1"]);
}

TEST(DirectKinematics, AssemblyModesOfH445AtTheDesignAnglesAreComplete) {
  // The minimal case of a once-missed mode (found by AssemblyModesAreComplete):
  // h4-45 at phi_ref. The plate turned over about its guide's axis,
  // (h, alpha, beta) = (-0.011301082042391898 m, 0, pi), closes all four rods
  // (support/mechanism.hpp, to 3e-17 m) and is a regular mode (the servo
  // Jacobian's condition there is 3.9). Four modes of servos 1-3 share
  // alpha = 0, a multiple root of Res(alpha) that the perturbed angles keep;
  // the elimination in h degenerates there, so back-substitution finds only
  // some of them. assembly_modes now also starts Newton from each found
  // mode turned over by pi about its axes.
  Params p;
  ASSERT_TRUE(mechanism_template("h4-45", p));
  const Model<double> m(p);
  const test::Mechanism ref(p);
  const PlatePose<double> flipped{-0.011301082042391898, 0.0, kPi};
  PlatePose<double> x;
  ASSERT_TRUE(track_pose(m, m.phi_ref, flipped, x).ok());
  for (int i = 0; i < 4; ++i) EXPECT_LE(std::abs(ref.rod_error(i, x.h, x.alpha, x.beta, m.phi_ref[i])), 1e-16) << i;
  AssemblyModes<double> am;
  ASSERT_TRUE(assembly_modes(m, m.phi_ref, am).ok());
  bool listed = false;
  for (int k = 0; k < am.count; ++k)
    listed |= std::abs(am.mode[k].h - x.h) < 1e-10 && std::abs(test::wrap(am.mode[k].alpha - x.alpha)) < 1e-8 &&
              std::abs(test::wrap(am.mode[k].beta - x.beta)) < 1e-8;
  EXPECT_TRUE(listed) << "the mode " << x << " is not among the " << am.count << " listed";
}

TEST(DirectKinematics, ResultantDegreeBound) {
  // Res(alpha) is a trigonometric polynomial of degree <= 34: oversampled at
  // 128 points, its DFT coefficients beyond 34 must vanish relative to the
  // largest. They do, down to the samples' own rounding: the spectrum of the
  // core's Sylvester determinants is flat beyond degree ~24 (checked up to
  // 256 with 512 samples) at 1e-14 .. 5e-9 of the largest coefficient
  // depending on the mechanism (Table 1: 2e-11), so the bound is asserted at
  // 1e-8 and the measured tail printed. Where that noise is below 1e-14 the
  // effective degree (coefficients above 1e-13 of the largest, as the core
  // counts them) must equal polynomial_degree. Res vanishes at the alpha of
  // every listed mode (relative 1e-9). 3-servo mechanisms at generic
  // (random) servo angles: at phi_ref a symmetric mechanism's resultant
  // vanishes identically.
  double worst_tail = 0;
  for (const Rig& r : rigs()) {
    if (r.n() != 3) continue;
    const std::vector<ServoAngles<double>> cases = mode_cases(r);
    // Table 1's collective-only and phi2 = phi3 cases are symmetric too.
    for (std::size_t c = r.table1() ? 3 : 1; c < cases.size(); ++c) {
      const ServoAngles<double>& phi = cases[c];
      SCOPED_TRACE(r.name + " " + show(phi, 3));
      const int N = 128;
      double smp[N];
      for (int j = 0; j < N; ++j) smp[j] = assembly_resultant(r.m, phi, 2 * kPi * j / N);
      std::complex<double> co[N / 2 + 1];
      double cmax = 0;
      for (int k = 0; k <= N / 2; ++k) {
        std::complex<double> acc = 0;
        for (int j = 0; j < N; ++j) acc += smp[j] * std::polar(1.0, -2 * kPi * k * j / N);
        co[k] = acc / double(N);
        cmax = std::max(cmax, std::abs(co[k]));
      }
      ASSERT_GT(cmax, 0.0);
      double tail = 0;
      for (int k = 35; k <= N / 2; ++k) tail = std::max(tail, std::abs(co[k]) / cmax);
      worst_tail = std::max(worst_tail, tail);
      EXPECT_LE(tail, 1e-8);
      int K = 34;
      while (K > 0 && std::abs(co[K]) <= 1e-13 * cmax) --K;
      AssemblyModes<double> am;
      ASSERT_TRUE(assembly_modes(r.m, phi, am).ok());
      EXPECT_LE(am.polynomial_degree, 34);
      bool near_threshold = false;
      for (int k = 0; k <= 34; ++k)
        near_threshold |= std::abs(co[k]) > 3e-14 * cmax && std::abs(co[k]) < 3e-13 * cmax;
      if (tail < 1e-14 && !near_threshold) {
        EXPECT_EQ(am.polynomial_degree, K);
      }
      for (int k = 0; k < am.count; ++k)
        EXPECT_LE(std::abs(assembly_resultant(r.m, phi, am.mode[k].alpha)), 1e-9 * cmax) << "mode " << k;
      std::cout << "[ measured ] " << r.name << " " << show(phi, 3) << ": effective degree " << K
                << " (core: " << am.polynomial_degree << "), largest coefficient beyond 34 " << tail
                << " of the largest\n";
    }
  }
  RecordProperty("resultant_tail_worst", std::to_string(worst_tail));
}

// ------------------------------------------------------------ four servos

namespace {

// An independent least-squares pose for 4 servos: Gauss-Newton on
// rho_i = |B_i - C_i| - l_i from support/mechanism.hpp, by central
// differences of the points (no core formula), from the seed.
PlatePose<double> least_squares_pose(const Rig& r, const ServoAngles<double>& phi, PlatePose<double> x) {
  auto rho = [&](const test::V3& y) {
    Eigen::Vector4d v;
    for (int i = 0; i < 4; ++i) v[i] = r.ref.rod_error(i, y[0], y[1], y[2], phi[i]);
    return v;
  };
  test::V3 y = x.vec();
  for (int it = 0; it < 50; ++it) {
    Eigen::Matrix<double, 4, 3> J;
    for (int j = 0; j < 3; ++j) {
      const double h = j == 0 ? 1e-7 : 1e-6;
      test::V3 a = y, b = y;
      a[j] += h, b[j] -= h;
      J.col(j) = (rho(a) - rho(b)) / (2 * h);
    }
    const test::V3 dy = (J.transpose() * J).ldlt().solve(J.transpose() * rho(y));
    y -= dy;
    if (dy.cwiseAbs().maxCoeff() < 1e-15) break;
  }
  return {y[0], y[1], y[2]};
}

}  // namespace

TEST(DirectKinematics, FourServosBindOnlyWhenTheirAnglesDisagree) {
  // With 4 servos: consistent angles (servo_angles of a pose) give binding
  // <= 1e-12 m at the direct kinematics' pose; the fourth angle turned by
  // delta makes the plate bind, and the least-squares pose and its largest
  // rod mismatch must equal those of an independent Gauss-Newton on the
  // points of support/mechanism.hpp (poses to 1e-9, binding to 1e-12 m; the
  // reference's Jacobian is a central difference). The binding grows in
  // proportion to delta for small delta (binding / delta at 1e-5 within 1 %
  // of that at 1e-4), and the dynamics report it.
  int mechanisms = 0;
  for (const Rig& r : rigs()) {
    if (r.n() != 4) continue;
    ++mechanisms;
    SCOPED_TRACE(r.name);
    Sweep s(144);
    double worst_consistent = 0, worst_vs_ref = 0;
    for (int i = 0; i < 30; ++i) {
      const PlatePose<double> x = test::random_pose(s, r.box);
      ServoAngles<double> phi;
      if (!servo_angles(r.m, x, phi)) continue;
      PlatePose<double> y;
      ASSERT_TRUE(direct_kinematics(r.m, phi, y).ok()) << s.note(i);
      const double b0 = binding(r.m, y, phi);
      worst_consistent = std::max(worst_consistent, b0);
      EXPECT_LE(b0, 1e-12) << s.note(i);
      // closure_residual is |B_i - C_i| - l_i of the points (1e-16 m).
      const ServoVector<double> res = closure_residual(r.m, x, phi);
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(res[k], r.ref.rod_error(k, x.h, x.alpha, x.beta, phi[k]), 1e-16);
      double prev_ratio = 0;
      for (double delta : {2e-2, 1e-2, 1e-4, 1e-5}) {
        ServoAngles<double> q = phi;
        q[3] += delta;
        PlatePose<double> z;
        ASSERT_TRUE(direct_kinematics(r.m, q, z).ok()) << s.note(i);
        const PlatePose<double> zr = least_squares_pose(r, q, x);
        EXPECT_LE(dist(r, z, zr), 1e-9) << s.note(i) << " delta " << delta << ": " << z << " vs " << zr;
        double bind_ref = 0;
        for (int k = 0; k < 4; ++k) bind_ref = std::max(bind_ref, std::abs(r.ref.rod_error(k, zr.h, zr.alpha, zr.beta, q[k])));
        const double b = binding(r.m, z, q);
        worst_vs_ref = std::max(worst_vs_ref, std::abs(b - bind_ref));
        EXPECT_NEAR(b, bind_ref, 1e-12) << s.note(i) << " delta " << delta;
        EXPECT_GT(b, 1e-3 * delta * r.m.scale_arm) << s.note(i);
        const double ratio = b / delta;
        if (delta <= 1e-5) {
          EXPECT_NEAR(ratio, prev_ratio, 0.01 * prev_ratio) << s.note(i);
        }
        prev_ratio = ratio;
        // The dynamics report the same binding.
        MechanismState<double> ms;
        ms.phi = q.phi;
        DependentMotion<double> dm;
        ASSERT_TRUE(dependent_motion(r.m, ms, Closure::exact, dm).ok());
        EXPECT_NEAR(dm.binding, b, 1e-15);
        // No assembly mode exists at inconsistent angles.
        if (delta >= 1e-2) {
          AssemblyModes<double> am;
          ASSERT_TRUE(assembly_modes(r.m, q, am).ok());
          EXPECT_EQ(am.count, 0) << s.note(i);
        }
      }
    }
    std::cout << "[ measured ] " << r.name << ": binding at consistent angles " << worst_consistent
              << " m, worst binding vs the independent least squares " << worst_vs_ref << " m\n";
  }
  EXPECT_GE(mechanisms, 3);
}

// ------------------------------------------------------------ failures

TEST(DirectKinematics, TrackPoseReportsNonConvergenceWithResidual) {
  // One Newton step from a far seed cannot converge: not_converged, and the
  // amount is the residual after that step. Reference: the same step taken
  // with the closures of support/mechanism.hpp and their analytic Jacobian
  // (residual max_i (|e_i|^2 - l^2) / (2 l)); agreement to 1e-9 relative.
  const Rig& r = table1();
  const ServoAngles<double> phi = servo(0.2, -0.1, 0.3);
  const PlatePose<double> seed{-5e-3, 0.2, -0.2};
  PlatePose<double> out{7, 7, 7};
  const Status<double> st = track_pose(r.m, phi, seed, out, 1);
  EXPECT_EQ(st.error, Error::not_converged);
  EXPECT_EQ(out.h, 7.0) << "output written on failure";
  const RefSolver ref(r.ref, phi);
  test::V3 x(seed.h, seed.alpha, seed.beta), f;
  test::M3 J;
  ref.closures(x, f, J);
  x -= J.lu().solve(f);
  ref.closures(x, f, J);
  const double expect = f.cwiseAbs().maxCoeff();
  EXPECT_GT(expect, 1e-9);
  EXPECT_NEAR(st.amount, expect, 1e-9 * expect);
  // With more iterations the same seed converges, in a handful of steps.
  int its = 0;
  EXPECT_TRUE(track_pose(r.m, phi, seed, out, 20, &its).ok());
  EXPECT_LE(its, 8);
  EXPECT_LE(ref_residual(r, out, phi), 1e-15);
}

TEST(DirectKinematics, TrackPoseReportsSingularPlate) {
  // At phi = 0 the seed h = -H, alpha = beta = 0 puts every B_i on its C_i:
  // all rod vectors vanish and the constraint matrix is exactly zero.
  PlatePose<double> out;
  const Status<double> st = track_pose(table1().m, ServoAngles<double>{}, PlatePose<double>{-0.06, 0, 0}, out);
  EXPECT_EQ(st.error, Error::plate_singular) << st;
}

TEST(DirectKinematics, NonFiniteInputs) {
  // phi is the input block 1 (any of its n entries), the seed (or the
  // previous sample) 1 + n.
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()};
  for (const Rig& r : rigs()) {
    if (r.random) continue;
    SCOPED_TRACE(r.name);
    const int n = r.n();
    for (double b : bad)
      for (int k = 0; k < n; ++k) {
        ServoAngles<double> phi = r.m.phi_ref;
        phi[k] = b;
        PlatePose<double> out;
        AssemblyModes<double> am;
        for (const Status<double>& st :
             {track_pose(r.m, phi, PlatePose<double>{}, out), direct_kinematics(r.m, phi, out),
              assembly_modes(r.m, phi, am), follow_pose(r.m, r.m.phi_ref, PlatePose<double>{}, phi, out)}) {
          EXPECT_EQ(st.error, Error::non_finite_input);
          EXPECT_EQ(st.index, 1);
        }
        EXPECT_EQ(follow_pose(r.m, phi, PlatePose<double>{}, r.m.phi_ref, out).index, 1 + n);
        if (k < 3) {
          Vec3<double> sv(1e-3, 0.1, 0.1);
          sv[k] = b;
          const Status<double> st = track_pose(r.m, r.m.phi_ref, PlatePose<double>::from(sv), out);
          EXPECT_EQ(st.error, Error::non_finite_input);
          EXPECT_EQ(st.index, 1 + n);
        }
      }
  }
}
