// The Simbody reference (swashplate_reference, docs/reference_simbody.md)
// against itself and against the core, on Table 1 and on general mechanisms
// (tests/support/mechanisms.hpp: 3 and 4 servos, radial and tangential arms,
// unequal rods, guides and ring drivers at other azimuths, 1 to 5 blades,
// mass on every body):
//  (a) the static gravity case fixes the torque signs (Table 1: about
//      +0.010 N m per servo at phi = 0), and the blade moment's;
//  (b) its design pose, plate pose, blade pitches and their rates and
//      accelerations match direct_kinematics / blade_pitch (exact) /
//      dependent_motion at random states and along motions;
//  (c) its static torques and its pose force are the gradient of its own
//      potential energy (CoM heights of the Simbody bodies), and its torques
//      satisfy the power balance d(T + V)/dt = tau . phi_dot + tau_t theta_t_dot
//      + M . theta_dot along a motion;
//  (d) its torques (3 servos), its pose force J^T tau (any servo count) and
//      its tau_t match inverse_dynamics() (exact);
//  (e) docs/model.md's claim: the paper closure equals the exact one with a
//      driver ring at psi_d = 0, and the relative ring differs by ~0.35 deg.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/doc_text.hpp"
#include "support/mechanisms.hpp"
#include "support/paper_motion.hpp"
#include "support/reference.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/reference/simbody_model.hpp"

namespace swashplate {
namespace {

using reference::Guess;
using reference::Result;
using reference::SimbodyMechanism;
using test::TestMechanism;

constexpr double kPi = 3.14159265358979323846;

// Angle difference folded into (-pi, pi].
double angle_diff(double a, double b) { return std::remainder(a - b, 2 * kPi); }

// The gates: 10-100x the worst measured over every mechanism of
// test_mechanisms() (Release build), except where noted. The measured values
// are docs/reference_simbody.md's tables, which the tests below compare with
// what they measure, so the values stated here are those of that table.
namespace gate {
// Random states, kinematics (measured: pose 1.1e-15, pitch 2.8e-15 rad,
// rates 3.8e-14, accelerations 2.9e-10 abs., the start pose 1.2e-15, the
// model closures 5.6e-17 m).
constexpr double pose = 3e-14, pitch = 1e-13, rate = 1e-12, accel = 3e-9, start = 3e-14, closure = 2e-15;
// Table 1 along the paper's motion (measured: pose 2.2e-14, pitch 4.6e-14
// rad, rates 3.2e-13, accelerations 8.3e-11).
constexpr double paper_pose = 1e-12, paper_pitch = 1e-12, paper_rate = 1e-11, paper_accel = 3e-9;
// Torques vs inverse_dynamics, relative (measured: random states servo
// 2.8e-13 (template h3-135; 3.6x: tighter than the rule, kept), J^T tau
// 3.6e-13, shaft 3.2e-12; along motions servo 4.7e-14, J^T tau 3.3e-14,
// shaft 3.1e-10 (template h3-135's swing, whose tau_t is small; 3.2x, kept)).
constexpr double servo = 1e-12, pose_force = 3e-11, shaft = 1e-10;
constexpr double along_servo = 1e-12, along_pose_force = 1e-12, along_shaft = 1e-9;
// Pose and pitch along those motions (measured: pose 2.3e-14, pitch 4.8e-14 rad).
constexpr double along_pose = 1e-12, along_pitch = 1e-12;
// Pose-driven power vs the servos' (measured 6.5e-15 rel.).
constexpr double pose_power = 3e-13;
// The paper closure vs the driver-0 reference (measured 7.9e-15 rad).
constexpr double paper_closure = 3e-13;
}  // namespace gate

// docs/reference_simbody.md's tables state what these tests measure. Each
// test compares the cells it measures with the document, so that a table
// cannot go stale: on a mismatch the failure prints the row as it should
// read. A cell matches when its text is the same but for its numbers, and
// each number agrees within 25 %: the last digits of round-off differ with
// what ran before in the same process (one binary against one ctest test:
// up to 8 % measured, e.g. 8.7e-16 against 9.4e-16), a stale figure by more
// (the table replaced here had 4.2e-14 for 2.8e-13).
//
// The cells of the table row of docs/reference_simbody.md whose first cell is
// `first` (empty if there is none); `after`: the first row of the table
// looked in (its header), "" for any.
std::vector<std::string> doc_row(const std::string& first, const std::string& after = "") {
  std::ifstream f(std::string(SWASHPLATE_SOURCE_DIR) + "/docs/reference_simbody.md");
  const std::string key = "| " + first + " |";
  std::string line;
  bool in = after.empty();
  while (std::getline(f, line)) {
    in = in || line.rfind(after, 0) == 0;
    if (!in || line.rfind(key, 0) != 0) continue;
    std::vector<std::string> cells;
    std::size_t b = 2;
    for (std::size_t e; (e = line.find(" |", b)) != std::string::npos; b = e + 3) cells.push_back(line.substr(b, e - b));
    return cells;
  }
  return {};
}

// A measured cell against the document's: the same text with its numbers
// replaced, and each number within 25 % (zero only as zero).
bool same_cell(const std::string& measured, const std::string& doc) {
  static const std::regex number("[0-9]+(\\.[0-9]+)?(e-?[0-9]+)?");
  auto split = [](const std::string& c, std::vector<double>& values) {
    values.clear();
    std::string text;
    std::size_t last = 0;
    for (auto it = std::sregex_iterator(c.begin(), c.end(), number); it != std::sregex_iterator(); ++it) {
      text += c.substr(last, std::size_t(it->position())) + "#";
      values.push_back(std::stod(it->str()));
      last = std::size_t(it->position() + it->length());
    }
    return text + c.substr(last);
  };
  std::vector<double> a, b;
  if (split(measured, a) != split(doc, b) || a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i] || (a[i] > 0 && b[i] > 0 && a[i] <= 1.25 * b[i] && b[i] <= 1.25 * a[i]))) return false;
  return true;
}

// The row `first` reads `cells` ("" leaves a cell unchecked: another test measures it).
constexpr const char* kPerMechanism = "| mechanism | pose | pitch (rad) |";
void expect_doc_row(const std::string& first, const std::vector<std::string>& cells, const std::string& after = "") {
  const std::vector<std::string> row = doc_row(first, after);
  std::string want = "| " + first + " |";
  bool same = row.size() == cells.size() + 1;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::string have = i + 1 < row.size() ? row[i + 1] : "?";
    want += " " + (cells[i].empty() ? have : cells[i]) + " |";
    if (!cells[i].empty() && !same_cell(cells[i], have)) same = false;
  }
  EXPECT_TRUE(same) << "docs/reference_simbody.md's row should read\n" << want;
}

std::string fig(double v) { return test::figure(v, 2); }
std::string gate_fig(double v) { return test::figure(v, 1); }

Model<double> model_of(const Params& P) {
  Model<double> m;
  ParamIssues issues;
  const Status<double> st = build_model(P, m, &issues);
  EXPECT_TRUE(st.ok()) << "build_model: " << issues.count << " issues, first key "
                       << (issues.count ? int(issues.issue[0].key) : -1) << " problem "
                       << (issues.count ? int(issues.issue[0].problem) : -1) << " amount "
                       << (issues.count ? issues.issue[0].amount : 0.0);
  return m;
}

MechanismState<double> ours(const reference::State& s) {
  MechanismState<double> o;
  for (int i = 0; i < kMaxServos; ++i) o.phi[i] = s.phi[i], o.phi_dot[i] = s.phi_dot[i], o.phi_ddot[i] = s.phi_ddot[i];
  o.azimuth = s.azimuth, o.azimuth_rate = s.azimuth_rate, o.azimuth_accel = s.azimuth_accel;
  return o;
}
BladeMoments<double> loads_of(const reference::State& s) {
  BladeMoments<double> L;
  for (int k = 0; k < kMaxBlades; ++k) L[k] = s.blade_moment[k];
  return L;
}
ServoAngles<double> servo_of(const reference::State& s) {
  ServoAngles<double> phi;
  for (int i = 0; i < kMaxServos; ++i) phi[i] = s.phi[i];
  return phi;
}

// With 4 servos the reference drives servos 1-3 and servo 4 follows its rod:
// the follower's angle, rate and acceleration make the state consistent for
// the core (where the state's own phi_4 came from our inverse kinematics, the
// callers check first that it binds by round-off only).
void adopt_follower(reference::State& s, const Result& r) {
  if (r.servo_count == 4) s.phi[3] = r.phi[3], s.phi_dot[3] = r.phi_dot[3], s.phi_ddot[3] = r.phi_ddot[3];
}

// A random state of the working region: a random pose turned into servo
// angles by our inverse kinematics (the reference only sees phi), random
// rates, a random rotor azimuth and speed (either sense), random blade
// moments; retried until our blade pitch exists there too.
reference::State random_state(test::Sweep& sw, const Model<double>& m, bool moments, double scale = 1,
                              PlatePose<double>* pose = nullptr) {
  for (;;) {
    reference::State s;
    const PlatePose<double> x = test::random_pose(sw, 8e-3 * scale, 0.2 * scale, 0.2 * scale);
    if (pose) *pose = x;
    ServoAngles<double> phi;
    if (!servo_angles(m, x, phi)) continue;
    s.azimuth = sw.uniform(-kPi, kPi);
    BladePitch<double> bp;
    if (!blade_pitch(m, x, s.azimuth, Closure::exact, bp)) continue;
    for (int i = 0; i < m.servo_count; ++i) {
      s.phi[i] = phi[i];
      s.phi_dot[i] = sw.uniform(-8, 8);
      s.phi_ddot[i] = sw.uniform(-200, 200);
    }
    s.azimuth_rate = sw.uniform(-25, 25);
    s.azimuth_accel = sw.uniform(-50, 50);
    if (moments)
      for (int k = 0; k < m.rotor.blades; ++k) s.blade_moment[k] = sw.uniform(-0.6, 0.6);
    return s;
  }
}

// A smooth motion about the design pose for any mechanism: servo i swings
// about phi_ref_i, the rotor turns at 150 rpm (sense `rotor`), blade k's
// moment is a phase-shifted sine. Servo 4 (if any) follows in the reference.
reference::State swing(const std::vector<double>& phi_ref, int blades, double t, double rotor = 1,
                       double amplitude = 1) {
  static const double a[4] = {0.22, 0.25, 0.18, 0.2}, w[4] = {13, 15, 7, 9}, v[4] = {12, 11, 0, 5};
  reference::State s;
  for (std::size_t i = 0; i < phi_ref.size(); ++i) {
    const double A = amplitude * a[i], sw = std::sin(w[i] * t), cw = std::cos(w[i] * t);
    const double sv = std::sin(v[i] * t), cv = std::cos(v[i] * t);
    s.phi[i] = phi_ref[i] + A * sw * cv;
    s.phi_dot[i] = A * (w[i] * cw * cv - v[i] * sw * sv);
    s.phi_ddot[i] = A * (-(w[i] * w[i] + v[i] * v[i]) * sw * cv - 2 * w[i] * v[i] * cw * sv);
  }
  s.azimuth = rotor * 5 * kPi * t, s.azimuth_rate = rotor * 5 * kPi, s.azimuth_accel = 0;
  for (int k = 0; k < blades; ++k) s.blade_moment[k] = 0.4 * std::sin(kPi * t + 2 * kPi * k / blades) * std::cos(kPi * t);
  return s;
}

// Largest differences found by a sweep (printed, and asserted by the caller):
// pose (m and rad), pitch (rad), rates (m/s, rad/s) and accelerations
// (m/s^2, rad/s^2), absolute.
// `closure`: the largest |rod or link length error| of the reference's
// pose and pitches in docs/model.md's own points (tests/support/reference.hpp:
// the guide's R_NR, the ring yaw formula), m.
struct Diff {
  double pose = 0, pitch = 0, rate = 0, accel = 0, closure = 0;
  double rate_rel = 0, accel_rel = 0;  // against the largest rate (acceleration) of the state
  void print(const std::string& what) const {
    std::printf("[ reference ] %s: max |d pose| %.2e, |d pitch| %.2e rad, |d rates| %.2e (rel %.1e), |d accel| "
                "%.2e (rel %.1e); model closures %.1e m\n",
                what.c_str(), pose, pitch, rate, rate_rel, accel, accel_rel, closure);
  }
};

// The reference's pose, servo angles and pitches closing docs/model.md's loops.
double general_closure(const Params& P, const Result& r, double azimuth) {
  const ref::General g(P);
  double e = 0;
  for (int i = 0; i < P.servo_count; ++i) e = std::max(e, std::abs(g.rod_error(i, r.h, r.alpha, r.beta, r.phi[i])));
  for (int k = 0; k < P.rotor.blades; ++k)
    e = std::max(e, std::abs(g.link_error(k, r.h, r.alpha, r.beta, azimuth, r.pitch[k])));
  return e;
}

// (b) for one state: our kinematics vs the reference's result. `seed` is the
// previous pose for track_pose (nullptr: direct_kinematics, working mode).
void compare_kinematics(const Params& P, const Model<double>& m, const reference::State& s, const Result& r,
                        const PlatePose<double>* seed, Diff& d, const std::string& note) {
  d.closure = std::max(d.closure, general_closure(P, r, s.azimuth));
  PlatePose<double> x;
  const auto st = seed ? track_pose(m, servo_of(s), *seed, x) : direct_kinematics(m, servo_of(s), x);
  ASSERT_TRUE(st.ok()) << note;
  d.pose = std::max({d.pose, std::abs(r.h - x.h), std::abs(r.alpha - x.alpha), std::abs(r.beta - x.beta)});
  BladePitch<double> bp;
  ASSERT_TRUE(blade_pitch(m, x, s.azimuth, Closure::exact, bp).ok()) << note;
  for (int k = 0; k < m.rotor.blades; ++k) d.pitch = std::max(d.pitch, std::abs(angle_diff(r.pitch[k], bp[k])));

  DependentMotion<double> dm;
  ASSERT_TRUE(dependent_motion(m, ours(s), Closure::exact, dm).ok()) << note;
  double rate = 0, accel = 0, rate_size = 1e-12, accel_size = 1e-12;
  for (int k = 0; k < 3; ++k) {
    rate = std::max(rate, std::abs(r.x_dot[k] - dm.x_dot[k]));
    accel = std::max(accel, std::abs(r.x_ddot[k] - dm.x_ddot[k]));
    rate_size = std::max(rate_size, std::abs(dm.x_dot[k]));
    accel_size = std::max(accel_size, std::abs(dm.x_ddot[k]));
  }
  for (int k = 0; k < m.rotor.blades; ++k) {
    rate = std::max(rate, std::abs(r.pitch_dot[k] - dm.pitch_dot[k]));
    accel = std::max(accel, std::abs(r.pitch_ddot[k] - dm.pitch_ddot[k]));
    rate_size = std::max(rate_size, std::abs(dm.pitch_dot[k]));
    accel_size = std::max(accel_size, std::abs(dm.pitch_ddot[k]));
  }
  d.rate = std::max(d.rate, rate);
  d.accel = std::max(d.accel, accel);
  d.rate_rel = std::max(d.rate_rel, rate / rate_size);
  d.accel_rel = std::max(d.accel_rel, accel / accel_size);
}

// Relative differences of the torques: servo torques against the largest of
// them at that state, the pose force likewise (its h component times the
// plate radius, so all three are N m), the shaft torque against its own size
// (each floored at 1e-6 N m, so that a torque crossing zero is measured
// absolutely); and the absolute ones.
struct TorqueDiff {
  double servo = 0, pose = 0, shaft = 0;  // relative
  double servo_abs = 0, pose_abs = 0, shaft_abs = 0;
  double servo_peak = 0;  // the largest |tau_i| of the core (N m)
  double max_rel() const { return std::max({servo, pose, shaft}); }
};

double plate_radius(const Params& P) {
  double r = 0;
  for (int i = 0; i < P.servo_count; ++i) r = std::max(r, P.servo[i].ball.norm());
  return r;
}

void compare_torques(const Params& P, const reference::State&, const Result& r, const Torques<double>& t,
                     TorqueDiff& d) {
  const int n = P.servo_count;
  if (n == 3) {
    const double ss = std::max({std::abs(t.tau[0]), std::abs(t.tau[1]), std::abs(t.tau[2]), 1e-6});
    d.servo_peak = std::max(d.servo_peak, ss);
    for (int i = 0; i < 3; ++i) {
      d.servo = std::max(d.servo, std::abs(r.tau[i] - t.tau[i]) / ss);
      d.servo_abs = std::max(d.servo_abs, std::abs(r.tau[i] - t.tau[i]));
    }
  }
  // J^T tau = -Q_x (the core's pose_force is Q_x).
  const double lr[3] = {plate_radius(P), 1, 1};
  double sp = 1e-6;
  for (int k = 0; k < 3; ++k) sp = std::max(sp, std::abs(t.pose_force[k]) * lr[k]);
  for (int k = 0; k < 3; ++k) {
    const double e = std::abs(r.pose_force[k] + t.pose_force[k]) * lr[k];
    d.pose = std::max(d.pose, e / sp);
    d.pose_abs = std::max(d.pose_abs, e);
  }
  const double st = std::max(std::abs(t.tau_t), 1e-6);
  const double dt = r.tau_t - t.tau_t;
  d.shaft = std::max(d.shaft, std::abs(dt) / st);
  d.shaft_abs = std::max(d.shaft_abs, std::abs(dt));
}

// ------------------------------------------------------------------ (a) signs

TEST(Reference, StaticGravityTorqueSignAndSize) {
  SimbodyMechanism ref(Params::table1());
  Result r;
  std::string why;
  ASSERT_TRUE(ref.evaluate(reference::State{}, r, &why)) << why;
  // At rest at phi = 0 gravity alone needs about +0.010 N m per servo (plate,
  // ring and grips push the rods down, the arms must hold them up).
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(r.tau[i], 0.0095) << "servo " << i + 1;
    EXPECT_LT(r.tau[i], 0.0105) << "servo " << i + 1;
  }
  // The level design pose: pose and pitches zero; no shaft torque.
  EXPECT_EQ(r.h, 0.0);
  EXPECT_EQ(r.alpha, 0.0);
  EXPECT_EQ(r.beta, 0.0);
  EXPECT_NEAR(r.tau_t, 0.0, 1e-15);
  std::printf("[ reference ] static gravity at phi = 0: tau = %.9f %.9f %.9f N m\n", r.tau[0], r.tau[1], r.tau[2]);

  // Reversed gravity reverses every torque (linear in g at rest).
  Params up = Params::table1();
  up.gravity = -up.gravity;
  SimbodyMechanism ref_up(up);
  Result ru;
  ASSERT_TRUE(ref_up.evaluate(reference::State{}, ru, &why)) << why;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(ru.tau[i], -r.tau[i], 1e-14);
}

// Sign of the blade moments: M_b1 > 0 (along +theta_b1) at rest, no gravity,
// rotor at theta_t = 0 (D_1 above B_1 on the +x side).
TEST(Reference, BladeMomentSign) {
  Params p = Params::table1();
  p.gravity = 0;
  SimbodyMechanism ref(p);
  reference::State s;
  s.blade_moment[0] = 0.1;
  Result r;
  std::string why;
  ASSERT_TRUE(ref.evaluate(s, r, &why)) << why;
  // M_b1 > 0 raises the horn E_1, which pulls the link up: the ring and the
  // plate are pulled up at D_1 = +x side, so the servos must pull down
  // (tau < 0) on the arm under the +x side (servo 1) the most.
  EXPECT_LT(r.tau[0], 0.0);
  EXPECT_LT(r.tau[0], r.tau[1]);
  EXPECT_NEAR(r.tau_t, 0.0, 1e-15);
}

// ------------------------------------------------------------------ (b) kinematics

// The design pose: the reference's servo angles and pitch there are the
// core's working solutions (phi_ref; blade 1's pitch at the design pose).
TEST(Reference, DesignPoseMatchesOurs) {
  double worst = 0;
  for (const TestMechanism& M : test::test_mechanisms()) {
    const Model<double> m = model_of(M.params);
    SimbodyMechanism ref(M.params);
    const std::vector<double> phi_ref = ref.reference_servo_angles();
    ASSERT_EQ(int(phi_ref.size()), M.params.servo_count) << M.name;
    double dphi = 0, big = 0;
    for (int i = 0; i < M.params.servo_count; ++i) {
      dphi = std::max(dphi, std::abs(phi_ref[i] - m.phi_ref[i]));
      big = std::max(big, std::abs(phi_ref[i]));
    }
    BladePitch<double> bp;
    ASSERT_TRUE(blade_pitch(m, PlatePose<double>{}, 0.0, Closure::exact, bp).ok()) << M.name;
    const double dpitch = std::abs(ref.reference_pitch() - bp[0]);
    std::printf("[ reference ] %s design pose: max |phi_ref| %.3e rad, |d phi_ref| %.2e, theta_ref %.3e, |d| %.2e\n",
                M.name.c_str(), big, dphi, ref.reference_pitch(), dpitch);
    EXPECT_LT(dphi, 1e-13) << M.name;
    EXPECT_LT(dpitch, 1e-13) << M.name;
    worst = std::max({worst, dphi, dpitch});
    // At the design pose every blade has the design pitch, at any azimuth.
    reference::State s;
    for (int i = 0; i < M.params.servo_count; ++i) s.phi[i] = phi_ref[i];
    s.azimuth = 0.7;
    Result r;
    std::string why;
    ASSERT_TRUE(ref.evaluate(s, r, &why, Guess::reference)) << M.name << ": " << why;
    EXPECT_LT(std::abs(r.h) + std::abs(r.alpha) + std::abs(r.beta), 1e-14) << M.name;
    for (int k = 0; k < M.params.rotor.blades; ++k) EXPECT_NEAR(r.pitch[k], ref.reference_pitch(), 1e-13) << M.name;
  }
  expect_doc_row("design pose: φ_ref and pitch vs our `phi_ref` and design pitch",
                 {"≤ " + fig(worst) + " rad", gate_fig(1e-13)});
}

TEST(Reference, KinematicsMatchOursAtRandomStates) {
  Diff all;
  double all_ik = 0;
  for (const TestMechanism& M : test::test_mechanisms()) {
    const Model<double> m = model_of(M.params);
    SimbodyMechanism ref(M.params);
    ref.set_pose_force(false);
    test::Sweep sw(20240401);
    Diff d;
    double binding = 0, ik = 0;
    for (int k = 0; k < 40; ++k) {
      PlatePose<double> x;
      reference::State s = random_state(sw, m, k % 2 == 1, 1, &x);
      Result r;
      std::string why;
      ASSERT_TRUE(ref.evaluate(s, r, &why, Guess::reference)) << M.name << ": " << why << " " << sw.note(k);
      // The pose our inverse kinematics started from is the one Simbody assembles.
      ik = std::max({ik, std::abs(r.h - x.h), std::abs(r.alpha - x.alpha), std::abs(r.beta - x.beta)});
      ASSERT_LT(ik, gate::start) << M.name << " " << sw.note(k);
      EXPECT_LT(r.position_error, 1e-14) << M.name << " " << sw.note(k);
      binding = std::max(binding, std::abs(r.binding));
      adopt_follower(s, r);
      compare_kinematics(M.params, m, s, r, nullptr, d, M.name + " " + sw.note(k));
      ASSERT_LT(d.pose, gate::pose) << M.name << " " << sw.note(k);
      ASSERT_LT(d.pitch, gate::pitch) << M.name << " " << sw.note(k);
      ASSERT_LT(d.rate, gate::rate) << M.name << " " << sw.note(k);
      ASSERT_LT(d.accel, gate::accel) << M.name << " " << sw.note(k);
      ASSERT_LT(d.closure, gate::closure) << M.name << " " << sw.note(k);
    }
    EXPECT_LT(binding, 1e-13) << M.name;
    d.print(M.name + ", random states vs direct_kinematics/blade_pitch/dependent_motion");
    std::printf("[ reference ] %s: pose vs the one servo_angles started from %.2e; 4th rod's binding %.1e m\n",
                M.name.c_str(), ik, binding);
    expect_doc_row(M.name, {fig(d.pose), fig(d.pitch), fig(d.accel_rel), "", "", ""}, kPerMechanism);
    all.pose = std::max(all.pose, d.pose), all.pitch = std::max(all.pitch, d.pitch);
    all.rate = std::max(all.rate, d.rate), all.rate_rel = std::max(all.rate_rel, d.rate_rel);
    all.accel = std::max(all.accel, d.accel), all.accel_rel = std::max(all.accel_rel, d.accel_rel);
    all.closure = std::max(all.closure, d.closure);
    all_ik = std::max(all_ik, ik);
  }
  expect_doc_row("pose vs `direct_kinematics` (random states, 40 per mechanism)",
                 {"≤ " + fig(all.pose) + " (m, rad)", gate_fig(gate::pose)});
  expect_doc_row("pitch vs `blade_pitch(exact)`", {"≤ " + fig(all.pitch) + " rad", gate_fig(gate::pitch)});
  expect_doc_row("pose and pitch rates vs `dependent_motion`",
                 {"≤ " + fig(all.rate) + " (rel. ≤ " + fig(all.rate_rel) + ")", gate_fig(gate::rate) + " abs."});
  expect_doc_row("pose and pitch accelerations vs `dependent_motion`",
                 {"≤ " + fig(all.accel) + " abs. (rel. ≤ " + fig(all.accel_rel) + ")", gate_fig(gate::accel) + " abs."});
  expect_doc_row("the pose our `servo_angles` started from", {"≤ " + fig(all_ik), gate_fig(gate::start)});
  expect_doc_row("the reference's poses in docs/model.md's own closures (`tests/support/reference.hpp`, `ref::General`)",
                 {"≤ " + fig(all.closure) + " m", gate_fig(gate::closure) + " m"});
}

TEST(Reference, KinematicsMatchOursAlongPaperMotion) {
  const Params P = Params::table1();
  const Model<double> m = model_of(P);
  SimbodyMechanism ref(P);
  ref.set_pose_force(false);
  reference::ScenarioOptions o;
  o.dt = 2e-3;
  std::vector<reference::Sample> run;
  std::string why;
  ASSERT_TRUE(reference::run_paper_scenario(ref, o, run, &why)) << why;
  ASSERT_EQ(run.size(), 1001u);
  Diff d;
  PlatePose<double> seed{};
  double hmax = 0, amax = 0, bmax = 0, tbmax = 0;
  for (const reference::Sample& smp : run) {
    const std::string note = "t = " + std::to_string(smp.t);
    compare_kinematics(P, m, smp.state, smp.result, &seed, d, note);
    seed = {smp.result.h, smp.result.alpha, smp.result.beta};
    ASSERT_LT(d.pose, gate::paper_pose) << note;
    ASSERT_LT(d.pitch, gate::paper_pitch) << note;
    ASSERT_LT(d.rate, gate::paper_rate) << note;
    ASSERT_LT(d.accel, gate::paper_accel) << note;
    hmax = std::max(hmax, std::abs(smp.result.h));
    amax = std::max(amax, std::abs(smp.result.alpha));
    bmax = std::max(bmax, std::abs(smp.result.beta));
    tbmax = std::max({tbmax, std::abs(smp.result.pitch[0]), std::abs(smp.result.pitch[1])});
  }
  d.print("Table 1, paper motion vs track_pose/blade_pitch/dependent_motion");
  expect_doc_row("Table 1 along the paper's motion vs `track_pose` / `blade_pitch` / `dependent_motion`",
                 {"pose " + fig(d.pose) + ", pitch " + fig(d.pitch) + " rad, rates " + fig(d.rate) + ", accelerations " +
                      fig(d.accel) + " (rel. " + fig(d.accel_rel) + ")",
                  gate_fig(gate::paper_pose) + ", " + gate_fig(gate::paper_pitch) + ", " + gate_fig(gate::paper_rate) +
                      ", " + gate_fig(gate::paper_accel)});
  // docs/model.md: |h| ~ 8.0 mm, |alpha| ~ 12.2 deg, |beta| ~ 14.5 deg, |theta_b| ~ 20 deg.
  EXPECT_NEAR(hmax * 1e3, 8.0, 0.1);
  EXPECT_NEAR(amax * 180 / kPi, 12.2, 0.1);
  EXPECT_NEAR(bmax * 180 / kPi, 14.5, 0.1);
  EXPECT_NEAR(tbmax * 180 / kPi, 20.0, 1.0);
}

// The reference's paper motion is the one of docs/model.md, as tests/support
// states it (servo angles and azimuth; the moments as printed there).
TEST(Reference, PaperMotionIsMODELs) {
  const reference::PaperMotion pm;
  for (double t : {0.0, 0.123, 0.5, 1.37, 2.0}) {
    const reference::State r = pm.at(t);
    const ServoAngles<double> phi = test::paper_servo(t);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.phi[i], phi[i], 1e-15) << t;
    EXPECT_NEAR(r.azimuth, test::paper_azimuth(t), 1e-14) << t;
    // Rates: central differences of the angles (step 1e-5 s, error ~1e-9).
    const double h = 1e-5;
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(r.phi_dot[i], (test::paper_servo(t + h)[i] - test::paper_servo(t - h)[i]) / (2 * h), 1e-7) << t;
    EXPECT_NEAR(r.blade_moment[0], 0.6 * std::sin(kPi * t) * std::cos(kPi * t), 1e-15) << t;
    EXPECT_NEAR(r.blade_moment[1], 0.6 * std::sin(kPi * t - kPi) * std::cos(kPi * t), 1e-15) << t;
  }
}

// ------------------------------------------------------------------ (c) energy

// Fourth-order central difference of f at 0 with step h.
template <class F>
double d4(F&& f, double h) {
  return (-f(2 * h) + 8 * f(h) - 8 * f(-h) + f(-2 * h)) / (12 * h);
}

// At rest: tau . d phi + tau_t d theta_t = dV (driven servos, the follower
// following), and J^T tau = dV/dx (the pose force, with phi(x) from our
// inverse kinematics: a position-level map the kinematics tests check).
TEST(Reference, StaticsArePotentialGradient) {
  double all = 0, all_pose = 0;
  for (const TestMechanism& M : test::test_mechanisms()) {
    const Params& P = M.params;
    const Model<double> m = model_of(P);
    const int n = P.servo_count, driven = std::min(n, 3);
    SimbodyMechanism ref(P), probe(P);
    probe.set_pose_force(false);
    test::Sweep sw(777);
    double worst = 0, worst_pose = 0;
    for (int k = 0; k < 5; ++k) {
      reference::State s = random_state(sw, m, false);
      for (int j = 0; j < kMaxServos; ++j) s.phi_dot[j] = s.phi_ddot[j] = 0;
      s.azimuth_rate = s.azimuth_accel = 0;
      Result r, r0;
      std::string why;
      ASSERT_TRUE(ref.evaluate(s, r, &why, Guess::reference)) << M.name << ": " << why << " " << sw.note(k);
      ASSERT_TRUE(probe.evaluate(s, r0, &why, Guess::reference)) << M.name << ": " << why << " " << sw.note(k);
      auto V_at = [&](const reference::State& q) {
        Result rr;
        std::string w;
        EXPECT_TRUE(probe.evaluate(q, rr, &w)) << M.name << ": " << w;
        return probe.potential_energy();
      };
      const double h = 1e-3;
      double scale = 1e-6;
      for (int i = 0; i < driven; ++i) scale = std::max(scale, std::abs(r.tau[i]));
      for (int i = 0; i < driven; ++i) {
        const double g = d4(
            [&](double e) {
              reference::State q = s;
              q.phi[i] += e;
              return V_at(q);
            },
            h);
        EXPECT_NEAR(r.tau[i], g, 1e-9 * scale) << M.name << " servo " << i + 1 << " " << sw.note(k);
        worst = std::max(worst, std::abs(r.tau[i] - g) / scale);
      }
      const double gt = d4(
          [&](double e) {
            reference::State q = s;
            q.azimuth += e;
            return V_at(q);
          },
          h);
      EXPECT_NEAR(r.tau_t, gt, 1e-9 * scale) << M.name << " shaft " << sw.note(k);
      worst = std::max(worst, std::abs(r.tau_t - gt) / scale);

      // The pose force: V along a pose direction, phi(x) by our inverse kinematics.
      ASSERT_TRUE(r.has_pose_force);
      const PlatePose<double> x0{r.h, r.alpha, r.beta};
      const double lr[3] = {plate_radius(P), 1, 1}, step[3] = {1e-4, 1e-3, 1e-3};
      double sp = 1e-6;
      for (int j = 0; j < 3; ++j) sp = std::max(sp, std::abs(r.pose_force[j]) * lr[j]);
      for (int j = 0; j < 3; ++j) {
        const double g = d4(
            [&](double e) {
              Vec3<double> v = x0.vec();
              v[j] += e;
              ServoAngles<double> phi;
              EXPECT_TRUE(servo_angles(m, PlatePose<double>::from(v), phi).ok());
              reference::State q = s;
              for (int i = 0; i < n; ++i) q.phi[i] = phi[i];
              return V_at(q);
            },
            step[j]);
        EXPECT_NEAR(r.pose_force[j] * lr[j], g * lr[j], 1e-8 * sp) << M.name << " pose " << j << " " << sw.note(k);
        worst_pose = std::max(worst_pose, std::abs(r.pose_force[j] - g) * lr[j] / sp);
      }
    }
    std::printf("[ reference ] %s statics vs grad V: servo/shaft max rel %.2e, pose force max rel %.2e\n",
                M.name.c_str(), worst, worst_pose);
    all = std::max(all, worst), all_pose = std::max(all_pose, worst_pose);
  }
  expect_doc_row("static τ and τt vs ∂V/∂q (V from Simbody's CoM heights, 4th-order differences)",
                 {"≤ " + fig(all) + " rel.", gate_fig(1e-9)});
  expect_doc_row("static Jᵀτ vs ∂V/∂x (φ(x) by our inverse kinematics)", {"≤ " + fig(all_pose) + " rel.", gate_fig(1e-8)});
}

// d(T + V)/dt = tau . phi_dot + tau_t theta_t_dot + M . theta_dot along a
// motion, and the pose-driven system's power J^T tau . x_dot equals the
// servos' tau . phi_dot: every torque does the work it should.
TEST(Reference, PowerBalanceAlongMotion) {
  double all = 0, all_pose = 0, all_tt = 0;
  for (const TestMechanism& M : test::test_mechanisms()) {
    const Params& P = M.params;
    SimbodyMechanism ref(P), probe(P);
    probe.set_pose_force(false);
    const std::vector<double> phi_ref = ref.reference_servo_angles();
    const int nb = P.rotor.blades;
    const double sense = M.name == "h3-140-radial" ? -1 : 1;  // one rotor turning clockwise
    auto motion = [&](double t) { return swing(phi_ref, nb, t, sense); };
    double worst = 0, worst_pose = 0;
    for (double t : {0.05, 0.31, 0.77, 1.13}) {
      Result r, r0;
      std::string why;
      const reference::State s = motion(t);
      ASSERT_TRUE(ref.evaluate(s, r, &why, Guess::reference)) << M.name << ": " << why;
      ASSERT_TRUE(probe.evaluate(s, r0, &why, Guess::reference)) << M.name << ": " << why;
      const double dt = 2e-4;
      const double dE = d4(
          [&](double e) {
            Result rr;
            std::string w;
            EXPECT_TRUE(probe.evaluate(motion(t + e), rr, &w)) << M.name << ": " << w;
            return probe.kinetic_energy() + probe.potential_energy();
          },
          dt);
      double P_servo = 0, scale = std::abs(r.tau_t * s.azimuth_rate);
      for (int i = 0; i < P.servo_count; ++i) {
        P_servo += r.tau[i] * r.phi_dot[i];
        scale += std::abs(r.tau[i] * r.phi_dot[i]);
      }
      // The moment is a torque M_k u_k on the blade: its power M_k u_k . omega_k,
      // omega_k = theta_t_dot e_y + theta_k_dot u_k (u_k . e_y = u . e_y: a coned axis).
      const double u_y = P.rotor.blade.feathering_axis.normalized()[1];
      double P_blades = 0;
      for (int k = 0; k < nb; ++k) P_blades += s.blade_moment[k] * (r.pitch_dot[k] + u_y * s.azimuth_rate);
      const double P_in = P_servo + r.tau_t * s.azimuth_rate + P_blades;
      EXPECT_NEAR(P_in, dE, 1e-8 * scale) << M.name << " t = " << t;
      worst = std::max(worst, std::abs(P_in - dE) / scale);
      ASSERT_TRUE(r.has_pose_force);
      const double P_pose = r.pose_force[0] * r.x_dot[0] + r.pose_force[1] * r.x_dot[1] + r.pose_force[2] * r.x_dot[2];
      EXPECT_NEAR(P_pose, P_servo, gate::pose_power * scale) << M.name << " t = " << t;
      worst_pose = std::max(worst_pose, std::abs(P_pose - P_servo) / scale);
      // The pose-driven system's shaft torque: 3e-11 of |tau_t| (floored at
      // 1e-6 N m), 10-100x the worst measured (the table's row).
      const double tt = std::abs(r.tau_t_pose_driven - r.tau_t) / std::max(1e-6, std::abs(r.tau_t));
      EXPECT_LT(tt, 3e-11) << M.name;
      all_tt = std::max(all_tt, tt);
    }
    std::printf("[ reference ] %s power balance: max rel %.2e; pose-driven power vs servos' %.2e\n", M.name.c_str(),
                worst, worst_pose);
    all = std::max(all, worst), all_pose = std::max(all_pose, worst_pose);
  }
  expect_doc_row("power balance d(T+V)/dt = τ·φ̇ + τt θ̇t + Σ M_k u_k·ω_k (one rotor turning clockwise)",
                 {"≤ " + fig(all) + " rel.", gate_fig(1e-8)});
  expect_doc_row("pose-driven power Jᵀτ·ẋ vs τ·φ̇", {"≤ " + fig(all_pose) + " rel.", gate_fig(gate::pose_power)});
  expect_doc_row("the pose-driven system's τt vs τt (relative to its size floored at 1e-6 N·m)",
                 {"≤ " + fig(all_tt) + " rel.", gate_fig(3e-11)});
}

// ------------------------------------------------------------------ (d) dynamics

TorqueDiff dynamics_at_random_states(const TestMechanism& M, bool moments) {
  const Params& P = M.params;
  const Model<double> m = model_of(P);
  SimbodyMechanism ref(P);
  test::Sweep sw(99 + (moments ? 1 : 0));
  TorqueDiff d;
  for (int k = 0; k < 25; ++k) {
    reference::State s = random_state(sw, m, moments);
    Result r;
    std::string why;
    const bool ok = ref.evaluate(s, r, &why, Guess::reference);
    EXPECT_TRUE(ok) << M.name << ": " << why << " " << sw.note(k);
    if (!ok) return d;
    adopt_follower(s, r);
    InverseDynamics<double> id;
    const bool solved = inverse_dynamics(m, ours(s), loads_of(s), Closure::exact, id).ok();
    EXPECT_TRUE(solved) << M.name << " " << sw.note(k);
    if (!solved) return d;
    compare_torques(P, s, r, id.total, d);
    EXPECT_LT(d.servo, gate::servo) << M.name << " " << sw.note(k);
    EXPECT_LT(d.pose, gate::pose_force) << M.name << " " << sw.note(k);
    EXPECT_LT(d.shaft, gate::shaft) << M.name << " " << sw.note(k);
  }
  std::printf("[ reference ] %s%s, random states: max rel servo %.2e, J^T tau %.2e, shaft %.2e "
              "(abs %.1e N m, %.1e, %.1e N m)\n",
              M.name.c_str(), moments ? " + M_b" : "", d.servo, d.pose, d.shaft, d.servo_abs, d.pose_abs,
              d.shaft_abs);
  return d;
}

void worst_of(TorqueDiff& all, const TorqueDiff& d) {
  all.servo = std::max(all.servo, d.servo), all.pose = std::max(all.pose, d.pose);
  all.shaft = std::max(all.shaft, d.shaft);
  all.servo_abs = std::max(all.servo_abs, d.servo_abs), all.pose_abs = std::max(all.pose_abs, d.pose_abs);
  all.shaft_abs = std::max(all.shaft_abs, d.shaft_abs);
}

TEST(Reference, TorquesMatchInverseDynamicsAtRandomStates) {
  TorqueDiff all;
  for (const TestMechanism& M : test::test_mechanisms()) {
    worst_of(all, dynamics_at_random_states(M, false));
    const TorqueDiff loaded = dynamics_at_random_states(M, true);
    worst_of(all, loaded);
    expect_doc_row(M.name,
                   {"", "", "", M.params.servo_count == 3 ? fig(loaded.servo) : "—", fig(loaded.pose), fig(loaded.shaft)},
                   kPerMechanism);
  }
  expect_doc_row("τ (3 servos), Jᵀτ and τt vs `inverse_dynamics(exact)`, random states with and without M_b",
                 {"servo ≤ " + fig(all.servo) + ", Jᵀτ ≤ " + fig(all.pose) + ", shaft ≤ " + fig(all.shaft) + " rel.",
                  gate_fig(gate::servo) + ", " + gate_fig(gate::pose_force) + ", " + gate_fig(gate::shaft)});
}

// A blade moment is an external torque M_k u_k on the blade (the air's): with
// a coned feathering axis (h3-120-tangential: u = (0, 0.06, 1) normalised) it
// has a component M_k u_y about the shaft, which both models balance in tau_t
// (docs/model.md, eq. 5.1). Found as a difference between the two; fixed in
// the core.
TEST(Reference, ConedBladeMomentAboutTheShaft) {
  const Params P = test::h3_120_tangential();
  const Model<double> m = model_of(P);
  SimbodyMechanism ref(P);
  reference::State s;
  ServoAngles<double> phi;
  ASSERT_TRUE(servo_angles(m, PlatePose<double>{2e-3, 0.05, -0.03}, phi).ok());
  for (int i = 0; i < 3; ++i) s.phi[i] = phi[i];
  s.azimuth = 0.7;
  s.blade_moment[0] = 0.3;
  Result r;
  std::string why;
  ASSERT_TRUE(ref.evaluate(s, r, &why, Guess::reference)) << why;
  InverseDynamics<double> id;
  ASSERT_TRUE(inverse_dynamics(m, ours(s), loads_of(s), Closure::exact, id).ok());
  const double u_y = P.rotor.blade.feathering_axis.normalized()[1];
  std::printf("[ reference ] coned axis (u_y = %.4f), M_1 = 0.3 N m: tau_t reference %.6e, core %.6e N m, "
              "difference %.3e (M_1 u_y = %.3e)\n",
              u_y, r.tau_t, id.total.tau_t, id.total.tau_t - r.tau_t, 0.3 * u_y);
  EXPECT_GT(std::abs(0.3 * u_y), 1e-2);  // the term is there to be balanced
  EXPECT_NEAR(id.total.tau_t, r.tau_t, 1e-13);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.tau[i], id.total.tau[i], 1e-14) << i;
}

// Along a motion: the reference assembled sample after sample from the
// previous one, the core tracking from its previous sample.
void dynamics_along(const TestMechanism& M, const std::function<reference::State(double)>& motion, double t1,
                    double dt, const char* label, TorqueDiff& all, Diff& all_kinematics) {
  const Params& P = M.params;
  const Model<double> m = model_of(P);
  SimbodyMechanism ref(P);
  std::vector<reference::Sample> run;
  std::string why;
  ASSERT_TRUE(reference::run_scenario(ref, motion, 0, t1, dt, run, &why)) << M.name << ": " << why;
  TorqueDiff d;
  Diff kd;
  TrackingSeed<double> seed;
  bool have_seed = false;
  for (reference::Sample& smp : run) {
    adopt_follower(smp.state, smp.result);
    const std::string note = M.name + " t = " + std::to_string(smp.t);
    InverseDynamics<double> id;
    ASSERT_TRUE(
        inverse_dynamics(m, ours(smp.state), loads_of(smp.state), Closure::exact, id, have_seed ? &seed : nullptr)
            .ok())
        << note;
    seed.pose = seed.guess = id.motion.pose;
    seed.phi = servo_of(smp.state);
    have_seed = true;
    compare_torques(P, smp.state, smp.result, id.total, d);
    ASSERT_LT(d.servo, gate::along_servo) << note;
    ASSERT_LT(d.pose, gate::along_pose_force) << note;
    ASSERT_LT(d.shaft, gate::along_shaft) << note;
    const PlatePose<double> x = id.motion.pose;
    kd.pose = std::max({kd.pose, std::abs(smp.result.h - x.h), std::abs(smp.result.alpha - x.alpha),
                        std::abs(smp.result.beta - x.beta)});
    for (int k = 0; k < P.rotor.blades; ++k)
      kd.pitch = std::max(kd.pitch, std::abs(angle_diff(smp.result.pitch[k], id.motion.pitch[k])));
    ASSERT_LT(kd.pose, gate::along_pose) << note;
    ASSERT_LT(kd.pitch, gate::along_pitch) << note;
  }
  std::printf("[ reference ] %s, %s (%zu samples): max rel servo %.2e, J^T tau %.2e, shaft %.2e (abs %.1e, %.1e, "
              "%.1e N m); pose %.1e, pitch %.1e rad\n",
              M.name.c_str(), label, run.size(), d.servo, d.pose, d.shaft, d.servo_abs, d.pose_abs, d.shaft_abs,
              kd.pose, kd.pitch);
  worst_of(all, d);
  all_kinematics.pose = std::max(all_kinematics.pose, kd.pose);
  all_kinematics.pitch = std::max(all_kinematics.pitch, kd.pitch);
}

// The along-motion row of docs/reference_simbody.md's table.
std::vector<std::string> along_cells(const TorqueDiff& d, const Diff& k, bool shaft_abs) {
  return {"servo ≤ " + fig(d.servo) + ", Jᵀτ ≤ " + fig(d.pose) + ", shaft ≤ " + fig(d.shaft) + " rel." +
              (shaft_abs ? " (≤ " + fig(d.shaft_abs) + " N·m)" : "") + "; pose " + fig(k.pose) + ", pitch " +
              fig(k.pitch) + " rad",
          gate_fig(gate::along_servo) + ", " + gate_fig(gate::along_pose_force) + ", " + gate_fig(gate::along_shaft) +
              "; " + gate_fig(gate::along_pose) + ", " + gate_fig(gate::along_pitch)};
}

TEST(Reference, TorquesMatchInverseDynamicsAlongPaperMotion) {
  const reference::PaperMotion with_loads, inertia_only{0.0};
  auto paper = [](const reference::PaperMotion& pm) {
    return [pm](double t) { return pm.at(t); };
  };
  TorqueDiff all;
  Diff k;
  dynamics_along({"table1", Params::table1()}, paper(with_loads), 2.0, 1e-3, "paper motion, A_m = 0.6", all, k);
  dynamics_along({"table1", Params::table1()}, paper(inertia_only), 2.0, 1e-3, "paper motion, A_m = 0", all, k);
  dynamics_along({"table1-heavy", test::table1_heavy()}, paper(with_loads), 2.0, 2e-3, "paper motion, A_m = 0.6", all,
                 k);
  expect_doc_row("the same along the paper's motion (Table 1 with and without M_b, heavy)", along_cells(all, k, true));
}

TEST(Reference, TorquesMatchInverseDynamicsAlongSwings) {
  TorqueDiff all;
  Diff k;
  for (const TestMechanism& M : test::test_mechanisms()) {
    SimbodyMechanism probe(M.params);
    const std::vector<double> phi_ref = probe.reference_servo_angles();
    const int nb = M.params.rotor.blades;
    dynamics_along(M, [&](double t) { return swing(phi_ref, nb, t); }, 1.0, 5e-3, "swing", all, k);
  }
  expect_doc_row("the same along a swing of every mechanism (201 samples)", along_cells(all, k, false));
}

// ------------------------------------------------------------------ (e) the paper closure

// docs/model.md: for the paper's rotor, the paper closure equals the exact one
// with a driver ring at psi_d = 0 (the driver keeps D_1 and D_2 in the
// blades' radial plane); the relative ring differs by up to ~0.35 deg along
// the paper's motion. Measured with the reference (exact closures, both
// ring yaws) against our Closure::paper.
TEST(Reference, PaperClosureIsTheDriverRingAtZero) {
  Params driver = Params::table1();
  driver.rotor.ring_yaw = RingYaw::driver;
  driver.rotor.driver_azimuth = 0;
  const Model<double> m = model_of(Params::table1());
  const Model<double> md = model_of(driver);
  double d_driver = 0, d_relative = 0, d_core_driver = 0;
  TorqueDiff torque_driver, torque_relative;
  const Params table1 = Params::table1();
  for (const Params* P : std::initializer_list<const Params*>{&driver, &table1}) {
    const Params& Q = *P;
    const bool is_driver = P == &driver;
    SimbodyMechanism ref(Q);
    reference::ScenarioOptions o;
    o.dt = 4e-3;
    std::vector<reference::Sample> run;
    std::string why;
    ASSERT_TRUE(reference::run_paper_scenario(ref, o, run, &why)) << why;
    for (const reference::Sample& smp : run) {
      const PlatePose<double> x{smp.result.h, smp.result.alpha, smp.result.beta};
      BladePitch<double> paper, exact_driver;
      ASSERT_TRUE(blade_pitch(m, x, smp.state.azimuth, Closure::paper, paper).ok()) << smp.t;
      InverseDynamics<double> ip;
      ASSERT_TRUE(inverse_dynamics(m, ours(smp.state), loads_of(smp.state), Closure::paper, ip).ok()) << smp.t;
      double& d = is_driver ? d_driver : d_relative;
      for (int k = 0; k < 2; ++k) d = std::max(d, std::abs(angle_diff(smp.result.pitch[k], paper[k])));
      compare_torques(Q, smp.state, smp.result, ip.total, is_driver ? torque_driver : torque_relative);
      if (is_driver) {
        // Our exact closure with the driver ring agrees with the reference too.
        ASSERT_TRUE(blade_pitch(md, x, smp.state.azimuth, Closure::exact, exact_driver).ok()) << smp.t;
        for (int k = 0; k < 2; ++k)
          d_core_driver = std::max(d_core_driver, std::abs(angle_diff(smp.result.pitch[k], exact_driver[k])));
      }
    }
  }
  std::printf("[ reference ] paper closure vs reference: driver ring at 0: max |d pitch| %.2e rad; relative ring: "
              "%.4f deg; our exact closure with the driver ring: %.2e rad\n",
              d_driver, d_relative * 180 / kPi, d_core_driver);
  std::printf("[ reference ] paper-closure torques vs reference: driver ring at 0: servo %.2e N m (rel %.2e), "
              "shaft %.2e N m; relative ring: servo %.2e N m (rel %.2e), shaft %.2e N m\n",
              torque_driver.servo_abs, torque_driver.servo, torque_driver.shaft_abs, torque_relative.servo_abs,
              torque_relative.servo, torque_relative.shaft_abs);
  EXPECT_LT(d_driver, gate::paper_closure);
  EXPECT_LT(d_core_driver, gate::paper_closure);
  EXPECT_GT(d_relative * 180 / kPi, 0.3);
  EXPECT_LT(d_relative * 180 / kPi, 0.4);
  // docs/reference_simbody.md's figures, at their printed precision.
  const std::string doc = test::read_doc("docs/reference_simbody.md");
  auto states = [&](const std::string& phrase) {
    EXPECT_NE(doc.find(phrase), std::string::npos) << "docs/reference_simbody.md does not say \"" << phrase << "\"";
  };
  states("relative ring: up to **" + test::fixed(d_relative * 180 / kPi, 4) + "°**");
  states("differ from the driver-0 reference's by up to " + test::figure(torque_driver.servo_abs) +
         " N·m in the servo torques (rel. " + test::figure(torque_driver.servo) + ") and " +
         test::figure(torque_driver.shaft_abs) + " N·m in τt");
  states("differ by up to " + test::figure(torque_relative.servo_abs, 3) + " N·m (servo, peak " +
         test::fixed(torque_relative.servo_peak, 3) + " N·m) and " + test::figure(torque_relative.shaft_abs) +
         " N·m (shaft)");
}

// The paper closure's torques differ from the driver-0 reference's only by
// the ring body's frame (docs/model.md: under `paper` the ring keeps eq. 23's
// frame, the relative one, whose spin about the normal differs from the
// driver ring's): with a ring symmetric about its normal (the two frames then
// give it the same inertia tensor) and heavy links (which run to the
// driver-0 ring's balls), the difference is proportional to the ring's
// moment about its normal I_n, i.e. nothing else differs.
TEST(Reference, PaperClosureDynamicsAreTheDriverRingsBarTheRingFrame) {
  double previous = 0;
  std::string figures;  // "1.280e-6, 1.280e-7, 1.280e-8" as docs/reference_simbody.md prints them
  for (double In : {1e-6, 1e-7, 1e-8}) {
    Params P = test::table1_heavy();
    P.rotor.ring_inertia = {9.5e-6, In, 9.5e-6};
    Params driver = P;
    driver.rotor.ring_yaw = RingYaw::driver;
    driver.rotor.driver_azimuth = 0;
    const Model<double> m = model_of(P);
    SimbodyMechanism ref(driver);
    reference::ScenarioOptions o;
    o.dt = 1e-2;
    std::vector<reference::Sample> run;
    std::string why;
    ASSERT_TRUE(reference::run_paper_scenario(ref, o, run, &why)) << why;
    TorqueDiff d;
    for (const reference::Sample& smp : run) {
      InverseDynamics<double> ip;
      ASSERT_TRUE(inverse_dynamics(m, ours(smp.state), loads_of(smp.state), Closure::paper, ip).ok()) << smp.t;
      compare_torques(P, smp.state, smp.result, ip.total, d);
    }
    std::printf("[ reference ] paper closure vs driver-0 reference, I_n = %.0e kg m^2 (%zu samples): max |d tau| "
                "%.3e N m, |d J^T tau| %.3e, |d tau_t| %.3e N m\n",
                In, run.size(), d.servo_abs, d.pose_abs, d.shaft_abs);
    if (previous > 0) {
      EXPECT_NEAR(d.servo_abs / previous, 0.1, 1e-3) << In;
    }
    previous = d.servo_abs;
    figures += (figures.empty() ? "" : ", ") + test::figure(d.servo_abs, 4);
  }
  EXPECT_NE(test::read_doc("docs/reference_simbody.md").find("(" + figures + " N·m for I_n = 1e-6, 1e-7, 1e-8"),
            std::string::npos)
      << "docs/reference_simbody.md does not give " << figures;
}

// ------------------------------------------------------------------ guesses, 4 servos, failures

// Starting from the previous sample or from the design pose gives the same
// answer (regression: a reused Simbody State once gave stale accelerations,
// see simbody_model.cpp).
TEST(Reference, PreviousGuessGivesTheSameAnswer) {
  for (const TestMechanism& M : test::test_mechanisms()) {
    SimbodyMechanism a(M.params), b(M.params);
    const std::vector<double> phi_ref = a.reference_servo_angles();
    const int nb = M.params.rotor.blades;
    Result ra, rb;
    std::string why;
    ASSERT_TRUE(a.evaluate(swing(phi_ref, nb, 0.5), ra, &why, Guess::reference)) << M.name << ": " << why;
    ASSERT_TRUE(a.evaluate(swing(phi_ref, nb, 0.51), ra, &why, Guess::previous)) << M.name << ": " << why;
    ASSERT_TRUE(b.evaluate(swing(phi_ref, nb, 0.51), rb, &why, Guess::reference)) << M.name << ": " << why;
    EXPECT_NEAR(ra.h, rb.h, 1e-15) << M.name;
    EXPECT_NEAR(ra.alpha, rb.alpha, 1e-14) << M.name;
    EXPECT_NEAR(ra.beta, rb.beta, 1e-14) << M.name;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(ra.x_ddot[k], rb.x_ddot[k], 1e-10) << M.name << " " << k;
    for (int k = 0; k < nb; ++k) EXPECT_NEAR(ra.pitch_ddot[k], rb.pitch_ddot[k], 1e-10) << M.name << " " << k;
    for (int i = 0; i < M.params.servo_count; ++i) EXPECT_NEAR(ra.tau[i], rb.tau[i], 1e-14) << M.name << " " << i;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(ra.pose_force[k], rb.pose_force[k], 1e-13) << M.name << " " << k;
    EXPECT_NEAR(ra.tau_t, rb.tau_t, 1e-14) << M.name;
  }
}

// 4 servos: the reference drives servos 1-3; servo 4's rod mismatch at the
// requested angle is its binding, which our closure_residual gives at the
// same pose; a consistent angle binds by round-off only.
TEST(Reference, FourthServoBinding) {
  double all = 0;
  int mechanisms = 0;
  for (const TestMechanism& M : test::test_mechanisms()) {
    if (M.params.servo_count != 4) continue;
    const Model<double> m = model_of(M.params);
    SimbodyMechanism ref(M.params);
    test::Sweep sw(4444);
    double worst = 0;
    for (int k = 0; k < 10; ++k) {
      reference::State s = random_state(sw, m, false);
      Result r;
      std::string why;
      ASSERT_TRUE(ref.evaluate(s, r, &why, Guess::reference)) << M.name << ": " << why;
      EXPECT_LT(std::abs(r.binding), 1e-13) << M.name << " " << sw.note(k);
      EXPECT_NEAR(r.phi[3], s.phi[3], 1e-11) << M.name << " " << sw.note(k);
      s.phi[3] += sw.uniform(-0.05, 0.05);
      ASSERT_TRUE(ref.evaluate(s, r, &why, Guess::reference)) << M.name << ": " << why;
      const ServoVector<double> res = closure_residual(m, PlatePose<double>{r.h, r.alpha, r.beta}, servo_of(s));
      EXPECT_NEAR(r.binding, res[3], 1e-14) << M.name << " " << sw.note(k);
      EXPECT_GT(std::abs(r.binding), 1e-6) << M.name << " " << sw.note(k);
      worst = std::max(worst, std::abs(r.binding - res[3]));
    }
    std::printf("[ reference ] %s binding vs closure_residual: max |d| %.2e m\n", M.name.c_str(), worst);
    all = std::max(all, worst);
    ++mechanisms;
  }
  EXPECT_EQ(mechanisms, 4);  // h4-90-mixed, h4-45-tangential and the templates h4-90, h4-45
  expect_doc_row("4 servos: `binding` vs our `closure_residual` at the same pose",
                 {"≤ " + fig(all) + " m", gate_fig(1e-14) + " m"});
}

TEST(Reference, UnreachableStateFailsCleanly) {
  SimbodyMechanism ref(Params::table1());
  reference::State s;
  s.phi[0] = 3, s.phi[1] = -3, s.phi[2] = 3, s.azimuth = 0.3;
  // Our kinematics: the plate assembles, but link 1 cannot reach its horn.
  const Model<double> m = model_of(Params::table1());
  PlatePose<double> x;
  ASSERT_TRUE(direct_kinematics(m, servo_of(s), x).ok());
  BladePitch<double> bp;
  EXPECT_FALSE(blade_pitch(m, x, s.azimuth, Closure::exact, bp).ok());
  Result r;
  std::string why;
  EXPECT_FALSE(ref.evaluate(s, r, &why, Guess::reference));
  EXPECT_FALSE(why.empty());
  std::printf("[ reference ] unreachable state: %s\n", why.c_str());
  s.phi[0] = NAN;
  EXPECT_FALSE(ref.evaluate(s, r, &why));
  EXPECT_EQ(why, "non-finite state (servo 1)");
  // Still usable afterwards.
  EXPECT_TRUE(ref.evaluate(reference::State{}, r, &why, Guess::reference)) << why;
}

// Driven past a dead point, a closure has no solution (the two branches
// meet there): the reference names the pushrod or link that cannot close,
// where our kinematics fail too. Table 1 with the ring's balls at 50 mm:
// lowering the plate pulls the links' ring balls away from the hub until a
// horn reaches its dead point (|Q - D_k| = l_R + L_R) before any servo arm does.
TEST(Reference, PastADeadPointIsNamed) {
  Params p = Params::table1();
  p.rotor.blade.ring_ball = {0.05, 0, 0};
  const Model<double> m = model_of(p);
  SimbodyMechanism ref(p);
  std::string why;
  Result r;
  double phi = 0, last_ok = 0;
  for (; phi > -1.2; phi -= 0.01) {
    reference::State s;
    s.phi[0] = s.phi[1] = s.phi[2] = phi;
    if (!ref.evaluate(s, r, &why)) break;
    last_ok = phi;
  }
  ASSERT_GT(phi, -1.2) << "never failed";
  std::printf("[ reference ] ring balls at 50 mm, plate lowered: fails at phi = %.2f rad: %s\n", phi, why.c_str());
  EXPECT_NE(why.find("pitch link 1"), std::string::npos) << why;
  EXPECT_EQ(why.find("pushrod"), std::string::npos) << why;
  // Our kinematics agree: the horns reach at the last good angle, not at the failing one.
  ServoAngles<double> ok, bad;
  for (int i = 0; i < 3; ++i) ok[i] = last_ok, bad[i] = phi;
  PlatePose<double> x;
  BladePitch<double> bp;
  ASSERT_TRUE(direct_kinematics(m, ok, x).ok());
  EXPECT_TRUE(blade_pitch(m, x, 0.0, Closure::exact, bp).ok());
  ASSERT_TRUE(direct_kinematics(m, bad, x).ok());
  const Status<double> st = blade_pitch(m, x, 0.0, Closure::exact, bp);
  EXPECT_EQ(st.error, Error::upper_rod_unreachable);

  // Table 1 lowered on every arm: the links give first, at h ~ -23 mm.
  SimbodyMechanism t1(Params::table1());
  for (phi = 0; phi > -2; phi -= 0.02) {
    reference::State s;
    s.phi[0] = s.phi[1] = s.phi[2] = phi;
    if (!t1.evaluate(s, r, &why)) break;
  }
  std::printf("[ reference ] Table 1 lowered: fails at phi = %.2f rad: %s\n", phi, why.c_str());
  EXPECT_NE(why.find("pitch link 1, pitch link 2"), std::string::npos) << why;
}

// A servo arm, unlike a horn, can be driven through its dead point (phi is
// the input): Table 1 raised on every arm, each rod leans in as the plate
// rises until it is normal to its ball's path (near phi = 1.28 rad); past it
// the plate comes down again on the other branch of every servo, and the
// reference says so. Our inverse kinematics at the last good pose still
// returns the working angle; at the pose one step later, another one.
TEST(Reference, ServoPastItsDeadPointLeavesTheBranch) {
  const Model<double> m = model_of(Params::table1());
  SimbodyMechanism ref(Params::table1());
  ref.set_pose_force(false);
  std::string why;
  Result r;
  PlatePose<double> last{};
  double phi = 0, last_phi = 0;
  for (; phi < 2; phi += 0.02) {
    reference::State s;
    s.phi[0] = s.phi[1] = s.phi[2] = phi;
    if (!ref.evaluate(s, r, &why)) break;
    last = {r.h, r.alpha, r.beta};
    last_phi = phi;
  }
  std::printf("[ reference ] Table 1 raised: h %.2f mm at phi = %.2f rad; fails at phi = %.2f rad: %s\n",
              last.h * 1e3, last_phi, phi, why.c_str());
  EXPECT_GT(phi, 1.2);
  EXPECT_LT(phi, kPi / 2);
  EXPECT_NE(why.find("left the working branch: servo 1 arm past its dead point"), std::string::npos) << why;
  ServoAngles<double> back;
  ASSERT_TRUE(servo_angles(m, last, back).ok());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(back[i], last_phi, 1e-9) << i;
}

// A description without mass data (kinematics only): the reference solves
// the motion with stand-in masses (the driven mechanism has no freedom left,
// so masses cannot change it) and reports no torques; the motion equals the
// one with Table 1's masses. A description that claims mass data but leaves
// a free body massless is refused, not answered with NaN.
TEST(Reference, KinematicsOnlyDescription) {
  Params P = Params::table1();
  for (int i = 0; i < 3; ++i) P.servo[i].mass = 0, P.servo[i].inertia = 0, P.servo[i].com.setZero();
  P.plate.mass = 0, P.plate.inertia.setZero();
  P.rotor.ring_mass = 0, P.rotor.ring_inertia.setZero();
  P.rotor.blade.grip_mass = 0, P.rotor.blade.grip_inertia.setZero(), P.rotor.blade.blade_inertia.setZero();
  P.has_mass_data = false;
  SimbodyMechanism bare(P), full(Params::table1());
  const Model<double> m = model_of(Params::table1());
  test::Sweep sw(31);
  for (int k = 0; k < 5; ++k) {
    const reference::State s = random_state(sw, m, true);
    Result a, b;
    std::string why;
    ASSERT_TRUE(bare.evaluate(s, a, &why, Guess::reference)) << why;
    ASSERT_TRUE(full.evaluate(s, b, &why, Guess::reference)) << why;
    EXPECT_FALSE(a.has_torques);
    EXPECT_FALSE(a.has_pose_force);
    EXPECT_TRUE(b.has_torques);
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(a.x_dot[j], b.x_dot[j], 1e-13) << j;
      EXPECT_NEAR(a.x_ddot[j], b.x_ddot[j], 1e-10) << j;
      EXPECT_EQ(a.tau[j], 0.0);
    }
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(a.pitch_ddot[j], b.pitch_ddot[j], 1e-10) << j;
  }
  P.has_mass_data = true;  // but the arms, plate, ring and grips have none
  SimbodyMechanism wrong(P);
  reference::State s;
  s.phi_dot[0] = 1;
  Result r;
  std::string why;
  EXPECT_FALSE(wrong.evaluate(s, r, &why));
  std::printf("[ reference ] massless free bodies: %s\n", why.c_str());
  EXPECT_NE(why.find("without mass"), std::string::npos) << why;
}

TEST(Reference, RefusesWhatItCannotModel) {
  Params p = Params::table1();
  p.servo_count = 5;
  EXPECT_THROW(SimbodyMechanism{p}, std::invalid_argument);
  p = Params::table1();
  p.rotor.blades = 0;
  EXPECT_THROW(SimbodyMechanism{p}, std::invalid_argument);
  p = Params::table1();
  p.servo[1].axis = Vec3<double>::Zero();
  EXPECT_THROW(SimbodyMechanism{p}, std::invalid_argument);
  p = Params::table1();
  p.servo[0].rod = 1.0;  // cannot reach at the design pose
  EXPECT_THROW(SimbodyMechanism{p}, std::runtime_error);
}

}  // namespace
}  // namespace swashplate
