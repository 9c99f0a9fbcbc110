// The mixer: pitch command (three-point or first-harmonic) -> plate pose ->
// servo angles, level_pitch, and the tilt-angle conversions of tilt.hpp; on
// Table 1 and on every template and random mechanism.
//
// A command is reproduced when the pose it gives, fed to the forward map
// (blade_pitch, and independently the closures and root search of
// support/mechanism.hpp), returns the commanded pitches; a harmonic command
// when the discrete Fourier transform of blade 1's pitch over a revolution,
// sampled far more densely than the mixer does, returns its mean and first
// harmonic.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>

#include "support/fd.hpp"
#include "support/mechanism.hpp"
#include "support/printers.hpp"
#include "support/random_mechanism.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/linear_mixer.hpp"
#include "swashplate/core/mechanism_points.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/core/tilt.hpp"

using namespace swashplate;
using swashplate::test::RingModel;
using swashplate::test::Rig;
using swashplate::test::Sweep;

namespace {

constexpr double kPi = test::kRefPi;
constexpr double kDeg = kPi / 180;
const Closure kClosures[] = {Closure::exact, Closure::paper};

const std::vector<Rig>& rigs() { return test::rigs(); }
const Rig& table1() { return rigs().front(); }

double blade1(const Model<double>& m, const PlatePose<double>& x, double az, Closure v) {
  BladePitch<double> b;
  const Status<double> s = blade_pitch(m, x, az, v, b);
  EXPECT_TRUE(s.ok()) << s;
  return b[0];
}

RingModel ring(const Rig& r, Closure c) { return c == Closure::paper ? RingModel::paper : r.ref.exact_ring(); }

// Closure error of blade 1 at azimuth az with pitch th, in the closure's own geometry (m).
double closure(const Rig& r, const PlatePose<double>& x, double az, double th, Closure v) {
  return r.ref.link_error(0, x.h, x.alpha, x.beta, az, th, ring(r, v));
}

}  // namespace

TEST(Mixer, Table1PoseReproducesTheCommands) {
  // Random commands within +-15 deg. For the pose from plate_pose:
  //  - a level plate at the same h gives theta_0 at every azimuth (both blades);
  //  - blade 1 at azimuth 0 gives theta_az0, at azimuth 90 deg theta_az90;
  // through blade_pitch of the same closure (tolerance 1e-14 rad, measured
  // worst printed) and through the independent closures of
  // support/mechanism.hpp with the commanded pitch (|E - D| - l_ED within
  // 1e-16 m; the exact closure for `exact`, eq. 24 for `paper`).
  const Rig& r = table1();
  const Model<double>& m = r.m;
  Sweep s(31);
  for (Closure v : kClosures) {
    double worst = 0, worst_closure = 0;
    int unreachable = 0;
    for (int i = 0; i < 3000; ++i) {
      const PitchCommand<double> cmd{s.uniform(-15, 15) * kDeg, s.uniform(-15, 15) * kDeg, s.uniform(-15, 15) * kDeg};
      PlatePose<double> x;
      PoseTrig<double> t;
      const Status<double> st = plate_pose(m, cmd, v, x, &t);
      ASSERT_TRUE(st.ok()) << st << " " << closure_name(v) << " " << s.note(i);
      // The trig output (computed without trigonometric calls) matches the pose to 2 ulp.
      EXPECT_EQ(t.h, x.h);
      EXPECT_NEAR(t.ca, std::cos(x.alpha), 4.5e-16) << s.note(i);
      EXPECT_NEAR(t.sa, std::sin(x.alpha), 4.5e-16) << s.note(i);
      EXPECT_NEAR(t.cb, std::cos(x.beta), 4.5e-16) << s.note(i);
      EXPECT_NEAR(t.sb, std::sin(x.beta), 4.5e-16) << s.note(i);

      const PlatePose<double> level{x.h, 0, 0};
      const double az = s.uniform(-kPi, kPi);
      BladePitch<double> bl;
      ASSERT_TRUE(blade_pitch(m, level, az, v, bl).ok());
      const double e[4] = {bl[0] - cmd.collective, bl[1] - cmd.collective, blade1(m, x, 0, v) - cmd.az0,
                           blade1(m, x, kPi / 2, v) - cmd.az90};
      for (int k = 0; k < 4; ++k) {
        worst = std::max(worst, std::abs(e[k]));
        EXPECT_LE(std::abs(e[k]), 1e-14) << closure_name(v) << " check " << k << " " << s.note(i);
      }
      const double c[3] = {closure(r, level, az, cmd.collective, v), closure(r, x, 0, cmd.az0, v),
                           closure(r, x, kPi / 2, cmd.az90, v)};
      for (int k = 0; k < 3; ++k) {
        worst_closure = std::max(worst_closure, std::abs(c[k]));
        EXPECT_LE(std::abs(c[k]), 1e-16) << closure_name(v) << " closure " << k << " " << s.note(i);
      }
      // h is the smaller root of the level-plate closure (eq. 27): the other
      // root lies 2 sqrt(l^2 - (r_R - L_R cos t0)^2) ~ 2 l higher.
      EXPECT_LT(x.h, 0.2 * 0.06) << s.note(i);

      // mix = plate_pose then servo_angles.
      ServoAngles<double> phi, phi_ref;
      PlatePose<double> xm;
      const Status<double> sm = mix(m, cmd, v, phi, &xm);
      if (!sm) {
        // Large tilts can leave the lower rods' reach (mix says so, like
        // servo_angles) or the servos' travel (+-60 deg).
        const Status<double> si = servo_angles(m, t, phi_ref);
        if (sm.error == Error::servo_travel_exceeded) {
          ASSERT_TRUE(si) << s.note(i);
          const int j = sm.index - 1;
          ASSERT_GE(j, 0);
          ASSERT_LT(j, 3);
          const double lim = sm.amount > 0 ? m.servo[j].travel_max : m.servo[j].travel_min;
          EXPECT_DOUBLE_EQ(phi_ref[j] - lim, sm.amount) << s.note(i);
          EXPECT_GT(std::abs(phi_ref[j]), std::abs(lim)) << s.note(i);
        } else {
          EXPECT_EQ(sm.error, Error::lower_rod_unreachable) << s.note(i);
          EXPECT_EQ(si.error, sm.error) << s.note(i);
          EXPECT_EQ(si.index, sm.index) << s.note(i);
          EXPECT_EQ(si.amount, sm.amount) << s.note(i);
        }
        ++unreachable;
        continue;
      }
      for (int j = 0; j < 3; ++j) {
        EXPECT_LE(phi[j], m.servo[j].travel_max) << s.note(i);
        EXPECT_GE(phi[j], m.servo[j].travel_min) << s.note(i);
      }
      // mix uses the pose's sines and cosines from plate_pose: identical to
      // servo_angles on that PoseTrig, and within 1e-13 rad of servo_angles on
      // the pose (the trig differs by ~2 ulp, amplified by J).
      ASSERT_TRUE(servo_angles(m, t, phi_ref).ok()) << s.note(i);
      EXPECT_EQ(phi.phi, phi_ref.phi) << s.note(i);
      ASSERT_TRUE(servo_angles(m, x, phi_ref).ok()) << s.note(i);
      EXPECT_EQ(xm.h, x.h);
      EXPECT_EQ(xm.alpha, x.alpha);
      EXPECT_EQ(xm.beta, x.beta);
      EXPECT_LE((phi.phi - phi_ref.phi).cwiseAbs().maxCoeff(), 1e-13) << s.note(i);
    }
    // Beyond the lower rods' reach or the servos' +-60 deg travel: a minority
    // of this +-15 deg box (measured ~500 of 3000).
    EXPECT_LT(unreachable, 700) << closure_name(v);
    std::cout << "[ measured ] Table 1 " << closure_name(v) << ": worst commanded-pitch error " << worst
              << " rad, worst closure " << worst_closure << " m (" << unreachable
              << " commands beyond the lower rods' reach or the travel)\n";
  }
}

TEST(Mixer, RoundTripsOnEveryMechanism) {
  // Every mechanism: commands of +-10 deg about its design command. mix, then
  // the blade pitches from the pose reproduce the command: level_pitch(h) is
  // theta_0, and blade 1 at theta_t = 0 and 90 deg has theta_az0 and
  // theta_az90 (Table 1's closed form: <= 3e-14 rad, 30x the measured
  // 1.0e-15 rad; the general mixer's fast paths on the other mechanisms:
  // <= 1e-11 rad, 19x the worst measured, 5.2e-13 rad; printed per
  // mechanism), both by
  // blade_pitch and by the root search of support/mechanism.hpp on its own
  // closures; mix is plate_pose then servo_angles, within the travel. A
  // command may be refused: beyond the servos' travel or the pushrods'
  // reach, or (the mixer's Newton for a non-separable mechanism) not
  // converged on a command no pose reaches (CommandsOfReachablePoses... below
  // proves every reachable command is solved). The mixer answers for blade 1;
  // at a pose near the edge another blade's link may not reach (counted).
  for (const Rig& r : rigs()) {
    SCOPED_TRACE(r.name);
    const PitchCommand<double> d = design_command(r.m);
    Sweep s(131);
    double worst = 0, worst_ref = 0;
    const double tol = r.table1() ? 3e-14 : 1e-11;
    int refused = 0, other_blade = 0;
    const int n = 600;
    for (int i = 0; i < n; ++i) {
      const PitchCommand<double> cmd{d.collective + s.uniform(-10, 10) * kDeg, d.az0 + s.uniform(-10, 10) * kDeg,
                                     d.az90 + s.uniform(-10, 10) * kDeg};
      ServoAngles<double> phi;
      PlatePose<double> x;
      const Status<double> st = mix(r.m, cmd, Closure::exact, phi, &x);
      if (!st) {
        EXPECT_TRUE(st.error == Error::servo_travel_exceeded || st.error == Error::lower_rod_unreachable ||
                    st.error == Error::command_unreachable || st.error == Error::command_off_branch ||
                    (!r.m.rotor.separable && st.error == Error::not_converged))
            << st;
        ++refused;
        continue;
      }
      double level = 0;
      ASSERT_TRUE(level_pitch(r.m, x.h, level).ok());
      EXPECT_LE(std::abs(level - cmd.collective), tol) << s.note(i);
      worst = std::max(worst, std::abs(level - cmd.collective));
      BladePitch<double> b0, b90;
      if (blade_pitch(r.m, x, 0.0, Closure::exact, b0) && blade_pitch(r.m, x, kPi / 2, Closure::exact, b90)) {
        const double e = std::max(std::abs(b0[0] - cmd.az0), std::abs(b90[0] - cmd.az90));
        worst = std::max(worst, e);
        EXPECT_LE(e, tol) << "az0/az90 " << s.note(i);
      } else {
        ++other_blade;
      }
      double t0, t90, tl;
      ASSERT_TRUE(r.ref.pitch(0, x.h, x.alpha, x.beta, 0.0, r.ref.exact_ring(), t0));
      ASSERT_TRUE(r.ref.pitch(0, x.h, x.alpha, x.beta, kPi / 2, r.ref.exact_ring(), t90));
      ASSERT_TRUE(r.ref.pitch(0, x.h, 0, 0, s.uniform(-kPi, kPi), r.ref.exact_ring(), tl));
      const double f[3] = {tl - cmd.collective, t0 - cmd.az0, t90 - cmd.az90};
      for (int k = 0; k < 3; ++k) {
        worst_ref = std::max(worst_ref, std::abs(f[k]));
        EXPECT_LE(std::abs(f[k]), tol) << "input " << k + 1 << " (root search) " << s.note(i);
      }
      PlatePose<double> y;
      PoseTrig<double> t;
      ASSERT_TRUE(plate_pose(r.m, cmd, Closure::exact, y, &t).ok());
      EXPECT_EQ(y.h, x.h);
      EXPECT_EQ(y.alpha, x.alpha);
      EXPECT_EQ(y.beta, x.beta);
      ServoAngles<double> p2;
      ASSERT_TRUE(servo_angles(r.m, t, p2).ok());
      EXPECT_EQ(p2.phi, phi.phi);
      for (int j = 0; j < r.n(); ++j) {
        EXPECT_LE(phi[j], r.m.servo[j].travel_max);
        EXPECT_GE(phi[j], r.m.servo[j].travel_min);
      }
    }
    EXPECT_LT(refused, n / 3);
    std::cout << "[ measured ] " << r.name << ": mixer round trip worst " << worst << " rad (root search " << worst_ref
              << ") over " << n - refused << " commands (" << refused << " refused; " << other_blade
              << " poses where another blade's link cannot reach)\n";
  }
}

TEST(Mixer, CommandsOfReachablePosesAreMixedBack) {
  // The other direction: a pose of the mechanism's box where every blade
  // assembles gives the command (level_pitch(h), blade 1 at theta_t = 0 and
  // 90 deg); plate_pose of that command must return a pose with exactly
  // those pitches (1e-12 rad) - the same pose where the pose is the only
  // one near the design pose (Table 1: 3e-13, 150x the measured 1.9e-15;
  // the general mixer's fast paths: 1e-11, 13x the worst measured, 7.5e-13),
  // which is the case in these boxes -
  // and the closure's servo angles (mix, when within the travel).
  for (const Rig& r : rigs()) {
    SCOPED_TRACE(r.name);
    Sweep s(136);
    double worst = 0;
    int used = 0;
    for (int i = 0; i < 400; ++i) {
      const PlatePose<double> x = test::random_pose(s, r.box);
      double lv;
      BladePitch<double> b0, b90;
      if (!level_pitch(r.m, x.h, lv) || !blade_pitch(r.m, x, 0.0, Closure::exact, b0) ||
          !blade_pitch(r.m, x, kPi / 2, Closure::exact, b90))
        continue;
      ++used;
      const PitchCommand<double> cmd{lv, b0[0], b90[0]};
      PlatePose<double> y;
      const Status<double> st = plate_pose(r.m, cmd, Closure::exact, y);
      ASSERT_TRUE(st.ok()) << st << " for the command of pose " << x << " " << s.note(i);
      const double e = std::abs(y.h - x.h) / r.m.scale_rod + std::abs(y.alpha - x.alpha) + std::abs(y.beta - x.beta);
      worst = std::max(worst, e);
      EXPECT_LE(e, r.table1() ? 3e-13 : 1e-11) << y << " instead of " << x << " " << s.note(i);
    }
    EXPECT_GT(used, 300);
    std::cout << "[ measured ] " << r.name << ": commands of " << used << " reachable poses mixed back, worst pose error "
              << worst << "\n";
  }
}

TEST(Mixer, DesignCommandGivesTheDesignPose) {
  // The design command (blade 1's pitch at the design pose, three times) is
  // mixed back to the design pose and phi_ref on every mechanism (Table 1,
  // where both are zero: h to 1e-17 m and angles to 1e-15 rad as the old
  // neutral test had it; the others 1e-16 m and 1e-14 rad).
  for (const Rig& r : rigs()) {
    SCOPED_TRACE(r.name);
    const PitchCommand<double> d = design_command(r.m);
    EXPECT_EQ(d.collective, d.az0);
    EXPECT_EQ(d.collective, d.az90);
    EXPECT_NEAR(d.collective, r.ref.theta_ref, 1e-13);
    for (Closure v : kClosures) {
      if (v == Closure::paper && !r.m.rotor.paper_topology) continue;
      PlatePose<double> x{1, 1, 1};
      ServoAngles<double> phi;
      ASSERT_TRUE(mix(r.m, d, v, phi, &x).ok()) << closure_name(v);
      // Table 1: the closed form, to the old neutral test's tolerances; the
      // Newton mixer of the other mechanisms to a few ulp amplified by J.
      const double tol = r.table1() ? 1e-15 : 1e-14;
      EXPECT_LE(std::abs(x.h), r.table1() ? 1e-17 : 1e-16) << closure_name(v);
      EXPECT_LE(std::abs(x.alpha) + std::abs(x.beta), tol) << closure_name(v);
      EXPECT_LE((phi.phi - r.m.phi_ref.phi).cwiseAbs().maxCoeff(), tol) << closure_name(v);
    }
  }
}

TEST(Mixer, LevelPitchAndItsDerivative) {
  // level_pitch(h) is blade 1's pitch for a level plate at h (blade_pitch,
  // any azimuth, 4e-15: the two closed forms round apart by a few ulp), and
  // d theta / dh its five-point difference (step
  // 1e-5 m; truncation ~1e-15, tolerance 1e-9 relative).
  for (const Rig& r : rigs()) {
    SCOPED_TRACE(r.name);
    Sweep s(132);
    for (int i = 0; i < 50; ++i) {
      const double h = s.uniform(-r.box.h, r.box.h), az = s.uniform(-kPi, kPi);
      double th = 0, dth = 0;
      ASSERT_TRUE(level_pitch(r.m, h, th, &dth).ok());
      EXPECT_NEAR(th, blade1(r.m, PlatePose<double>{h, 0, 0}, az, Closure::exact), 4e-15);
      const double fd = test::d1(
          [&](double y) {
            double t = 0;
            EXPECT_TRUE(level_pitch(r.m, y, t).ok());
            return Eigen::Matrix<double, 1, 1>(t);
          },
          h, 1e-5)[0];
      EXPECT_NEAR(dth, fd, 1e-9 * std::abs(fd)) << s.note(i);
    }
  }
}

namespace {

// Blade 1's azimuth from where mechanism_points puts it: its feathering axis
// u_1 points outward for a ccw rotor and inward for a cw one, so the blade
// lies along s u_1 (eq. 2.1: psi = atan2(-d_z, d_x)).
double blade1_azimuth(const Params& p, const MechanismPoints<double>& pts) {
  const double s = p.rotor.rotation == Rotation::cw ? -1.0 : 1.0;
  const Vec3<double> d = s * pts.blade[0].axis;
  return std::atan2(-d[2], d[0]);
}

// Blade 1's pitch over one revolution at N rotor azimuths, the blade's
// azimuth psi taken from mechanism_points, and the discrete Fourier
// coefficients of the pitch in psi (mean, cos psi, sin psi).
Vec3<double> first_harmonic(const Params& p, const Model<double>& m, const PlatePose<double>& x, Closure c,
                            int N = 360) {
  ServoAngles<double> phi;
  EXPECT_TRUE(servo_angles(m, x, phi).ok());
  Vec3<double> f = Vec3<double>::Zero();
  for (int k = 0; k < N; ++k) {
    MechanismPoints<double> pts;
    EXPECT_TRUE(mechanism_points(m, x, phi, 2 * kPi * k / N, c, pts).ok());
    const double psi = blade1_azimuth(p, pts), th = pts.blade[0].pitch;
    f += Vec3<double>(1.0 / N, 2 * std::cos(psi) / N, 2 * std::sin(psi) / N) * th;
  }
  return f;
}

// docs/model.md eq. 4.6: the mean and first harmonic in blade 1's azimuth
// that a harmonic command asks for, (theta_0, s lat, -s lon).
Vec3<double> wanted_harmonic(const Params& p, const HarmonicCommand<double>& cmd) {
  const double s = p.rotor.rotation == Rotation::cw ? -1.0 : 1.0;
  return {cmd.collective, s * cmd.lateral, -s * cmd.longitudinal};
}

// The rig turned into a clockwise rotor with the blade on the same side: the
// feathering axis reversed (so that theta_b > 0 stays leading edge up).
Params clockwise(const Params& p) {
  Params q = p;
  q.rotor.rotation = Rotation::cw;
  q.rotor.blade.feathering_axis = -p.rotor.blade.feathering_axis;
  return q;
}

}  // namespace

TEST(Mixer, HarmonicCommandIsTheFourierContentOfThePitch) {
  // The first-harmonic command (collective, lateral, longitudinal): the DFT
  // of blade 1's pitch over a revolution at 360 azimuths (the mixer itself
  // uses 24), in the blade's azimuth as mechanism_points places it, gives
  // back its mean and first harmonic (theta_0, lat, -lon) to 1e-12 rad (15x
  // the worst measured with the harmonic fast path, 6.7e-14 rad), on
  // every mechanism and closure, for cyclic up to 8 deg about the design
  // pitch. mix(harmonic) is plate_pose(harmonic) then servo_angles.
  double worst = 0;
  for (const Rig& r : rigs()) {
    SCOPED_TRACE(r.name);
    const double d = design_command(r.m).collective;
    Sweep s(133);
    for (Closure v : kClosures) {
      if (v == Closure::paper && !r.m.rotor.paper_topology) continue;
      for (int i = 0; i < 25; ++i) {
        const HarmonicCommand<double> cmd{d + s.uniform(-8, 8) * kDeg, s.uniform(-8, 8) * kDeg, s.uniform(-8, 8) * kDeg};
        PlatePose<double> x;
        PoseTrig<double> t;
        const Status<double> st = plate_pose(r.m, cmd, v, x, &t);
        ASSERT_TRUE(st.ok()) << st << " " << closure_name(v) << " " << s.note(i);
        EXPECT_NEAR(t.ca, std::cos(x.alpha), 1e-15);
        EXPECT_NEAR(t.sb, std::sin(x.beta), 1e-15);
        const Vec3<double> f = first_harmonic(r.p, r.m, x, v);
        const Vec3<double> e = f - wanted_harmonic(r.p, cmd);
        worst = std::max(worst, e.cwiseAbs().maxCoeff());
        EXPECT_LE(e.cwiseAbs().maxCoeff(), 1e-12) << closure_name(v) << " DFT " << f.transpose() << " " << s.note(i);
        ServoAngles<double> phi, p2;
        PlatePose<double> y;
        const Status<double> sm = mix(r.m, cmd, v, phi, &y);
        if (!sm) {
          EXPECT_EQ(sm.error, Error::servo_travel_exceeded) << sm;
          continue;
        }
        EXPECT_EQ(y.h, x.h);
        ASSERT_TRUE(servo_angles(r.m, t, p2).ok());
        EXPECT_EQ(p2.phi, phi.phi);
      }
    }
  }
  RecordProperty("harmonic_command_worst_rad", std::to_string(worst));
  std::cout << "[ measured ] harmonic command vs the 360-point DFT of the pitch: worst " << worst << " rad\n";
}

TEST(Mixer, HarmonicAxesAreThePilots) {
  // docs/model.md eq. 4.6 in the flight stacks' terms. A pure lateral command
  // (roll right) puts blade 1's pitch peak at the nose for a ccw rotor and at
  // the tail for a cw one, its trough opposite: the disc, 90 deg behind in
  // the direction of rotation, is then low on the right. A pure longitudinal
  // command (nose up) puts the peak at the right (ccw) or the left (cw).
  // Blade 1's azimuth comes from mechanism_points (its feathering axis, and
  // on the templates the grip's centre of mass confirms the side), the pitch
  // from the closure; on every template and random mechanism and on each
  // one's clockwise twin. The mean and first harmonic in that azimuth: 1e-12;
  // the sampled extremes (720 azimuths, 0.5 deg apart) exactly where the
  // definition puts them on the templates, whose pitch curves are symmetric
  // about them (measured 1.4e-14 deg; tolerance 1e-9 deg); on a random
  // mechanism, whose second harmonic moves them, on the right side.
  double worst_extreme = 0, worst_random = 0;
  for (const Rig& r : rigs()) {
    for (const bool cw : {false, true}) {
      const Params p = cw ? clockwise(r.p) : r.p;
      const Model<double> m(p);
      ASSERT_TRUE(m.valid) << r.name;
      SCOPED_TRACE(r.name + (cw ? " cw" : " ccw"));
      const double d = design_command(m).collective, e = 0.5 * kDeg;
      for (const int axis : {0, 1}) {
        const HarmonicCommand<double> cmd{d, axis == 0 ? e : 0.0, axis == 1 ? e : 0.0};
        PlatePose<double> x;
        ASSERT_TRUE(plate_pose(m, cmd, Closure::exact, x).ok());
        ServoAngles<double> phi;
        ASSERT_TRUE(servo_angles(m, x, phi).ok());
        const Vec3<double> f = first_harmonic(p, m, x, Closure::exact);
        EXPECT_LE((f - wanted_harmonic(p, cmd)).cwiseAbs().maxCoeff(), 1e-12) << f.transpose();
        constexpr int N = 720;
        double hi = -1e9, lo = 1e9, psi_hi = 0, psi_lo = 0;
        for (int k = 0; k < N; ++k) {
          MechanismPoints<double> pts;
          ASSERT_TRUE(mechanism_points(m, x, phi, 2 * kPi * k / N, Closure::exact, pts).ok());
          const double psi = blade1_azimuth(p, pts), th = pts.blade[0].pitch;
          if (!r.random) {
            // The grip's mass sits on the blade's side of the hub.
            const Vec3<double> g = pts.blade[0].grip * p.rotor.blade.grip_com;
            EXPECT_GT(g[0] * std::cos(psi) - g[2] * std::sin(psi), 0.0) << k;
          }
          if (th > hi) hi = th, psi_hi = psi;
          if (th < lo) lo = th, psi_lo = psi;
        }
        // Where the definition puts the peak: lateral at 0 (ccw) / 180 (cw),
        // longitudinal at -90 (ccw) / +90 (cw).
        const double want = axis == 0 ? (cw ? kPi : 0.0) : (cw ? kPi / 2 : -kPi / 2);
        const double err_hi = std::abs(test::wrap(psi_hi - want)), err_lo = std::abs(test::wrap(psi_lo - want - kPi));
        if (!r.random) {
          worst_extreme = std::max({worst_extreme, err_hi, err_lo});
          EXPECT_LE(err_hi, 1e-9 * kDeg) << "peak at " << psi_hi / kDeg << " deg, axis " << axis;
          EXPECT_LE(err_lo, 1e-9 * kDeg) << "trough at " << psi_lo / kDeg << " deg, axis " << axis;
        } else {
          // A random mechanism's second harmonic is larger: the side only.
          worst_random = std::max(worst_random, err_hi);
          EXPECT_LE(err_hi, 30 * kDeg) << "peak at " << psi_hi / kDeg << " deg, axis " << axis;
        }
      }
    }
  }
  std::cout << "[ measured ] harmonic axes: worst pitch-extreme offset on the templates " << worst_extreme / kDeg
            << " deg, on the random mechanisms " << worst_random / kDeg << " deg\n";
}

TEST(Mixer, HarmonicCommandRejectsNonFiniteInput) {
  const Model<double>& m = table1().m;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  PlatePose<double> x;
  ServoAngles<double> phi;
  EXPECT_EQ(plate_pose(m, HarmonicCommand<double>{nan, 0, 0}, Closure::exact, x).index, 1);
  EXPECT_EQ(plate_pose(m, HarmonicCommand<double>{0, nan, 0}, Closure::exact, x).index, 2);
  EXPECT_EQ(mix(m, HarmonicCommand<double>{0, 0, INFINITY}, Closure::exact, phi).index, 3);
  EXPECT_EQ(mix(m, HarmonicCommand<double>{0, 0, INFINITY}, Closure::exact, phi).error, Error::non_finite_input);
}

TEST(Mixer, Table1ClosuresShareHeightAndAlpha) {
  // h comes from the collective alone and alpha from theta_az0 (at azimuth 0
  // the exact D lies in the blade plane), so both closures give the same h
  // and alpha; they differ in beta only. Tolerance 1e-15.
  const Model<double>& m = table1().m;
  Sweep s(32);
  double max_gap = 0;
  for (int i = 0; i < 1000; ++i) {
    const PitchCommand<double> cmd{s.uniform(-15, 15) * kDeg, s.uniform(-15, 15) * kDeg, s.uniform(-15, 15) * kDeg};
    PlatePose<double> xe, xp;
    ASSERT_TRUE(plate_pose(m, cmd, Closure::exact, xe).ok()) << s.note(i);
    ASSERT_TRUE(plate_pose(m, cmd, Closure::paper, xp).ok()) << s.note(i);
    EXPECT_EQ(xe.h, xp.h) << s.note(i);
    EXPECT_NEAR(xe.alpha, xp.alpha, 1e-15) << s.note(i);
    max_gap = std::max(max_gap, std::abs(xe.beta - xp.beta));
  }
  EXPECT_GT(max_gap, 1e-4);  // the closures do differ in beta at these tilts
  std::cout << "[ measured ] largest exact - paper beta over the commands: " << max_gap / kDeg << " deg\n";
}

TEST(Mixer, Table1PaperMixerIsTheDriverRingAtZero) {
  // docs/model.md eq. 3.8: on the paper's rotor topology the paper closure is the exact
  // closure with a driver ring at psi_d = 0. So the paper mixer (the closed
  // form of the paper's eq. 28) and the exact mixer of that driver ring (a
  // Newton solve: the driver ring is not separable) give the same pose and
  // servo angles, three-point and harmonic commands alike: 1e-13.
  Params pd;
  pd.rotor.ring_yaw = RingYaw::driver;
  pd.rotor.driver_azimuth = 0;
  const Model<double> driver(pd);
  ASSERT_FALSE(driver.rotor.separable);
  const Model<double>& m = table1().m;
  Sweep s(134);
  double worst = 0;
  for (int i = 0; i < 500; ++i) {
    const PitchCommand<double> cmd{s.uniform(-12, 12) * kDeg, s.uniform(-12, 12) * kDeg, s.uniform(-12, 12) * kDeg};
    PlatePose<double> a, b;
    ServoAngles<double> pa, pb;
    const Status<double> sa = mix(m, cmd, Closure::paper, pa, &a), sb = mix(driver, cmd, Closure::exact, pb, &b);
    ASSERT_EQ(sa.error, sb.error) << s.note(i);
    if (!sa) continue;
    const double e = std::max({std::abs(a.h - b.h) / 0.06, std::abs(a.alpha - b.alpha), std::abs(a.beta - b.beta),
                               (pa.phi - pb.phi).cwiseAbs().maxCoeff()});
    worst = std::max(worst, e);
    EXPECT_LE(e, 1e-13) << s.note(i);
    const HarmonicCommand<double> hc{cmd.collective, cmd.az0 - cmd.collective, cmd.az90 - cmd.collective};
    ASSERT_TRUE(plate_pose(m, hc, Closure::paper, a).ok());
    ASSERT_TRUE(plate_pose(driver, hc, Closure::exact, b).ok());
    EXPECT_LE(std::max({std::abs(a.h - b.h) / 0.06, std::abs(a.alpha - b.alpha), std::abs(a.beta - b.beta)}), 1e-13)
        << s.note(i);
  }
  std::cout << "[ measured ] paper mixer vs driver ring at 0: worst " << worst << "\n";
}

TEST(Tilt, SlopeAndConversionsAreConsistent) {
  // slope() is the plate's slope along radial(psi) in {0}: the in-plate
  // vector d + t e_y has t = -n.d / n_y (n and d from support/mechanism.hpp,
  // with the mechanism's guide azimuth). tilt_angles: sigma_z = phi_t(0),
  // sigma_x = phi_t(90 deg); pose_from_tilt inverts it (with the guide at 0:
  // alpha = sigma_z, beta = atan(tan sigma_x cos sigma_z), the paper's
  // eq. 20). Tolerances: 1e-15 rad for slopes, 1e-15 for the round trip.
  for (const Rig& r : rigs()) {
    if (r.random) continue;
    SCOPED_TRACE(r.name);
    Sweep s(33);
    for (int i = 0; i < (r.table1() ? 5000 : 500); ++i) {
      const PlatePose<double> x{0, s.uniform(-1.2, 1.2), s.uniform(-1.2, 1.2)};
      const double psi = s.uniform(-kPi, kPi);
      const test::V3 n = r.ref.normal(x.alpha, x.beta);
      const double geometric = std::atan(-n.dot(test::radial(psi)) / n[1]);
      EXPECT_NEAR(slope(r.m, x, psi), geometric, 1e-15) << s.note(i);
      if (r.p.plate.guide_azimuth == 0) {
        // The paper's eq. 17 as printed.
        const double eq17 = std::atan((std::cos(psi) * std::cos(x.beta) * std::sin(x.alpha) +
                                       std::sin(psi) * std::sin(x.beta)) /
                                      (std::cos(x.beta) * std::cos(x.alpha)));
        EXPECT_NEAR(slope(r.m, x, psi), eq17, 4e-16) << s.note(i);
      }
      const TiltAngles<double> sg = tilt_angles(r.m, x);
      EXPECT_NEAR(sg.sigma_x, slope(r.m, x, kPi / 2), 4e-16) << s.note(i);
      EXPECT_NEAR(sg.sigma_z, slope(r.m, x, 0.0), 4e-16) << s.note(i);
      double a, b;
      pose_from_tilt(r.m, sg, a, b);
      EXPECT_NEAR(a, x.alpha, 1e-15) << s.note(i);
      EXPECT_NEAR(b, x.beta, 1e-15) << s.note(i);
      if (r.p.plate.guide_azimuth == 0) {
        EXPECT_NEAR(sg.sigma_z, x.alpha, 4e-16) << s.note(i);
        EXPECT_NEAR(std::tan(b), std::tan(sg.sigma_x) * std::cos(sg.sigma_z), 1e-15 * (1 + std::abs(std::tan(b))));
      }
    }
  }
}

TEST(Tilt, SlopeDerivativesMatchDifferences) {
  // slope_derivatives: phi_t with its cosine/sine and gradient in (alpha,
  // beta, psi) against five-point differences (step 1e-3 rad, truncation
  // ~1e-13); slope_second_order: v^T (d2 phi_t) v against the second
  // difference of phi_t along (alpha, beta, psi) + v t (step 2e-3, ~1e-10).
  // The reference slope is the paper's eq. 17 (guide frame: psi_g = 0).
  Sweep s(34);
  const test::Mechanism M;
  for (int i = 0; i < 1000; ++i) {
    const Vec3<double> q(s.uniform(-0.5, 0.5), s.uniform(-0.5, 0.5), s.uniform(-kPi, kPi));
    const Vec3<double> v(s.uniform(-1, 1), s.uniform(-1, 1), s.uniform(-1, 1));
    auto phi = [&](const Vec3<double>& y) { return Eigen::Matrix<double, 1, 1>(M.slope(y[0], y[1], y[2])); };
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

TEST(Mixer, Table1UnreachableCommandNamesInputAndMismatch) {
  // A wide box of commands (theta_0 in +-70 deg, theta_az0 and theta_az90 in
  // +-85 deg) on Table 1. The expected outcome is computed step by step by
  // brute force: with h from the collective, the range of |E - D(alpha)|
  // over a full turn of alpha (D = O' + r_R (cos a, sin a, 0)) decides
  // theta_az0; with alpha from there, the range of |E - D(beta)| over a full
  // turn of beta decides theta_az90 (exact: D = O' + r_R R_NR(alpha, beta)
  // e_r(90 deg); paper: the planar D of eq. 24 over a full turn of sigma_X).
  // Reported: the first input without a pose, with the length mismatch of
  // the upper rod; tolerance on the amount 1e-15 m.
  const Rig& r = table1();
  const Model<double>& m = r.m;
  const double LR = 30e-3, rR = 30e-3, HR = 60e-3, lED = 60e-3;
  Sweep s(35);
  for (Closure v : kClosures) {
    int count[4] = {0, 0, 0, 0};
    for (int i = 0; i < 2000; ++i) {
      const PitchCommand<double> cmd{s.uniform(-70, 70) * kDeg, s.uniform(-85, 85) * kDeg, s.uniform(-85, 85) * kDeg};
      // theta_0: a level plate at any h has D at (r_R, h) in the blade plane;
      // it closes iff |r_R - L_R cos t0| <= l_ED (always, for Table 1).
      const double dx = rR - LR * std::cos(cmd.collective);
      ASSERT_LE(std::abs(dx), lED);
      const double h = LR * std::sin(cmd.collective) + HR - std::sqrt(lED * lED - dx * dx);
      int expect_index = 0;
      double expect_amount = 0, margin = 1;
      const test::V3 E0 = r.ref.E(0, 0.0, cmd.az0);
      const test::Range d0 = test::range_over_circle(
          [&](double a) { return (E0 - r.ref.O(h) - rR * test::V3(std::cos(a), std::sin(a), 0)).norm(); });
      margin = std::min({margin, std::abs(lED - d0.lo), std::abs(lED - d0.hi)});
      if (test::mismatch(lED, d0) != 0) {
        expect_index = 2, expect_amount = test::mismatch(lED, d0);
      } else {
        // alpha of the pose (verified by Table1PoseReproducesTheCommands):
        // from a command with the same theta_0 and theta_az0 and a reachable az90.
        PlatePose<double> x;
        bool found = false, az0_off_branch = false;
        for (double az90 : {0.0, cmd.az0, -cmd.az0, 0.5, -0.5, 1.0, -1.0}) {
          const Status<double> st = plate_pose(m, PitchCommand<double>{cmd.collective, cmd.az0, az90}, v, x);
          if (st.ok()) {
            found = true;
            break;
          }
          az0_off_branch |= st.error == Error::command_off_branch && st.index <= 2;
        }
        if (az0_off_branch) {
          // Past the horn's dead point (AcceptedCommandsAreOnTheWorkingBranch),
          // or the paper closure's slope past 90 deg: only far from neutral,
          // the collective and the azimuth's command together beyond 60 deg.
          EXPECT_GT(std::abs(cmd.collective) + std::abs(cmd.az0), 60 * kDeg) << s.note(i);
          continue;
        }
        ASSERT_TRUE(found) << s.note(i);
        const test::V3 E90 = r.ref.E(0, kPi / 2, cmd.az90);
        const test::V3 er90 = test::radial(kPi / 2);
        const test::Range d90 = test::range_over_circle([&](double b) {
          const test::V3 D = v == Closure::exact
                                 ? test::V3(r.ref.O(h) + rR * r.ref.R_NR(x.alpha, b) * er90)
                                 : test::V3(r.ref.O(h) + rR * (std::cos(b) * er90 + std::sin(b) * test::V3(0, 1, 0)));
          return (E90 - D).norm();
        });
        margin = std::min({margin, std::abs(lED - d90.lo), std::abs(lED - d90.hi)});
        if (test::mismatch(lED, d90) != 0) expect_index = 3, expect_amount = test::mismatch(lED, d90);
      }
      if (margin < 1e-12) continue;
      ++count[expect_index];
      PlatePose<double> x;
      const Status<double> st = plate_pose(m, cmd, v, x);
      if (st.error == Error::command_off_branch) {
        // A blade loop closes but past the horn's dead point (or, paper
        // closure, at a slope past 90 deg): only far from neutral, as above.
        const double th[3] = {cmd.collective, cmd.az0, cmd.az90};
        EXPECT_GT(std::abs(cmd.collective) + std::abs(th[st.index - 1]), 60 * kDeg)
            << closure_name(v) << " " << st << " " << s.note(i);
        continue;
      }
      if (expect_index == 0) {
        EXPECT_TRUE(st.ok()) << st << " " << closure_name(v) << " " << s.note(i);
        continue;
      }
      EXPECT_EQ(st.error, Error::command_unreachable) << closure_name(v) << " " << s.note(i);
      EXPECT_EQ(st.index, expect_index) << closure_name(v) << " " << s.note(i);
      EXPECT_NEAR(st.amount, expect_amount, 1e-15) << closure_name(v) << " index " << expect_index << " cmd "
                                                   << cmd.collective << " " << cmd.az0 << " " << cmd.az90 << " "
                                                   << s.note(i);
      ServoAngles<double> phi;
      EXPECT_EQ(mix(m, cmd, v, phi).error, Error::command_unreachable) << s.note(i);
    }
    EXPECT_GE(count[0], 20) << closure_name(v);
    EXPECT_GE(count[2], 20) << closure_name(v);
    EXPECT_GE(count[3], 20) << closure_name(v);
    std::cout << "[ measured ] " << closure_name(v) << ": reachable " << count[0] << ", az0 / az90 unreachable "
              << count[2] << " / " << count[3] << "\n";
  }
}

TEST(Mixer, UnreachableCollective) {
  // Table 1 can reach every collective (|r_R - L_R cos t0| <= 60 mm = l_ED).
  // With L_R = 40 mm (and l_ED = sqrt(10^2 + 60^2) mm so the design pose
  // still closes at theta = 0) the horn ball's horizontal offset from D,
  // |r_R - L_R cos t0|, exceeds l_ED near t0 = 180 deg: no h closes the
  // level-plate loop, and the (signed) mismatch is l_ED - |r_R - L_R cos t0|:
  // the link is too short.
  Params p;
  p.rotor.blade.horn = {40e-3, 0, 0};
  p.rotor.blade.link = std::hypot(10e-3, 60e-3);
  const Model<double> m(p);
  ASSERT_TRUE(m.valid);
  int bad = 0;
  for (int k = 0; k <= 100; ++k) {
    const double t0 = 2.5 + k * (kPi - 2.5) / 100;
    const double gap = std::abs(30e-3 - 40e-3 * std::cos(t0)) - p.rotor.blade.link;
    if (std::abs(gap) < 1e-12) continue;
    for (Closure v : kClosures) {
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
  const Model<double>& m = table1().m;
  for (Closure v : kClosures)
    for (double b : bad)
      for (int k = 0; k < 3; ++k) {
        PitchCommand<double> cmd{0.05, 0.02, -0.01};
        (k == 0 ? cmd.collective : k == 1 ? cmd.az0 : cmd.az90) = b;
        PlatePose<double> x;
        ServoAngles<double> phi;
        Status<double> st = plate_pose(m, cmd, v, x);
        EXPECT_EQ(st.error, Error::non_finite_input);
        EXPECT_EQ(st.index, k + 1);
        st = mix(m, cmd, v, phi);
        EXPECT_EQ(st.error, Error::non_finite_input);
        EXPECT_EQ(st.index, k + 1);
      }
}

TEST(Mixer, NewtonMixerDoesNotReturnTheOppositePitch) {
  // The minimal case of AcceptedCommandsAreOnTheWorkingBranch's failure on
  // the templates (whose mixer is the 2 x 2 Newton solve): its residual
  // sin(theta - theta_cmd) also vanishes at theta_cmd + pi, and on h3-120
  // this command converges there. plate_pose returns ok a pose at which
  // blade 1 at theta_t = 0 has 1.803 rad instead of the commanded -1.339
  // (exactly pi apart); it should be refused (command_off_branch or
  // command_unreachable), as the closed form of Table 1 refuses such commands.
  Params p;
  ASSERT_TRUE(mechanism_template("h3-120", p));
  const Model<double> m(p);
  const PitchCommand<double> cmd{0.71653256208772653, -1.3386057681833745, 0.8756218289693467};
  PlatePose<double> x;
  const Status<double> st = plate_pose(m, cmd, Closure::exact, x);
  if (st.ok()) {
    BladePitch<double> b0, b90;
    ASSERT_TRUE(blade_pitch(m, x, 0.0, Closure::exact, b0).ok());
    ASSERT_TRUE(blade_pitch(m, x, kPi / 2, Closure::exact, b90).ok());
    EXPECT_NEAR(b0[0], cmd.az0, 1e-12) << "plate_pose returned ok the pose " << x;
    EXPECT_NEAR(b90[0], cmd.az90, 1e-12);
  } else {
    EXPECT_TRUE(st.error == Error::command_off_branch || st.error == Error::command_unreachable) << st;
  }
}

// Over a wide command box (+-100 deg, far past any real blade), every command
// the mixer accepts is reproduced by the direct kinematics of the same
// closure (the blade takes the commanded pitch), and every refused one says
// why. Before the branch check, theta_az0 = 2.0 rad came back as 1.426 rad.
// Table 1 (both closures) and every template (exact).
TEST(Mixer, AcceptedCommandsAreOnTheWorkingBranch) {
  for (const Rig& r : rigs()) {
    if (r.random) continue;
    SCOPED_TRACE(r.name);
    Sweep s(41);
    int accepted = 0, off_branch = 0;
    for (Closure v : kClosures) {
      if (v == Closure::paper && !r.m.rotor.paper_topology) continue;
      for (int i = 0; i < (r.table1() ? 4000 : 800); ++i) {
        const PitchCommand<double> cmd{s.uniform(-1.75, 1.75), s.uniform(-1.75, 1.75), s.uniform(-1.75, 1.75)};
        PlatePose<double> x;
        const Status<double> st = plate_pose(r.m, cmd, v, x);
        if (!st) {
          EXPECT_TRUE(st.error == Error::command_unreachable || st.error == Error::command_off_branch ||
                      (!r.table1() && st.error == Error::not_converged))
              << to_string(st.error);
          off_branch += st.error == Error::command_off_branch;
          continue;
        }
        ++accepted;
        BladePitch<double> b0, b90;
        if (!blade_pitch(r.m, x, 0.0, v, b0) || !blade_pitch(r.m, x, kPi / 2, v, b90)) continue;  // rod limits
        double lvl = 0;
        ASSERT_TRUE(level_pitch(r.m, x.h, lvl)) << s.note(i);
        EXPECT_NEAR(lvl, cmd.collective, 1e-12) << s.note(i);
        EXPECT_NEAR(b0[0], cmd.az0, 1e-12) << s.note(i);
        EXPECT_NEAR(b90[0], cmd.az90, 1e-12) << s.note(i);
      }
    }
    EXPECT_GT(accepted, r.table1() ? 1000 : 50);
    if (r.table1()) {
      EXPECT_GT(off_branch, 10);
      PlatePose<double> x;
      const Status<double> st = plate_pose(r.m, PitchCommand<double>{0, 2.0, 0}, Closure::exact, x);
      EXPECT_EQ(st.error, Error::command_off_branch);
      EXPECT_EQ(st.index, 2);
    }
  }
}
