// Defects of the core found by the fuzz targets (tests/fuzz/, scripts/fuzz),
// one minimal reproducer each. The fixed ones guard against a regression;
// the known ones (DISABLED_, reported, not fixed) are the exact inputs the
// fuzz targets count as `known_issue` (tests/fuzz/README.md): enable one to
// check its fix (with SWASHPLATE_FUZZ_STRICT=1 for the fuzz targets).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "swashplate/core/constants.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/io/templates.hpp"

namespace swashplate {
namespace {

// Fixed. direct_kinematics: the continuation step count
// int(std::ceil(span / step)) converted a double beyond INT_MAX to int
// (undefined behaviour, flagged by UBSan in fuzz_kinematics) for servo
// angles above ~1e8 rad, and +inf for 1.8e308. The count is now clamped
// before the conversion. Without a sanitizer the old code happened to work
// on x86, so this test only pins down the property; the fuzz seed corpus
// replays the original input under UBSan
// (corpus/fuzz_kinematics/regression_dk_huge_servo_angles).
TEST(CoreRegressions, DirectKinematicsHugeServoAngles) {
  for (double big : {1e10, 1e300, std::numeric_limits<double>::max()}) {
    const Model<double> m{Params{}};
    ServoAngles<double> phi;
    phi[0] = big;
    PlatePose<double> x;
    const Status<double> st = direct_kinematics(m, phi, x);
    if (st.ok()) {
      EXPECT_TRUE(x.vec().allFinite()) << big;
    }
  }
  const Model<float> mf{Params{}};
  ServoAngles<float> phif;
  phif[1] = std::numeric_limits<float>::max();
  PlatePose<float> xf;
  if (direct_kinematics(mf, phif, xf).ok()) {
    EXPECT_TRUE(xf.vec().allFinite());
  }
}

// Fixed. plate_pose, paper closure: when cos(alpha) rounded to exactly 0 and
// the az90 slope was 90 deg, beta came out 0/0 = NaN behind an ok status
// (float, collective = pi/2); mix() then reported a misleading
// lower_rod_unreachable. Now command_unreachable.
TEST(CoreRegressions, PlatePosePaperVerticalPlateIsRefused) {
  const Model<float> m{Params{}};
  const PitchCommand<float> cmd{1.5707963267948966f, 0.0f, 0.0f};
  PlatePose<float> x;
  PoseTrig<float> t{};
  const Status<float> st = plate_pose(m, cmd, Closure::paper, x, &t);
  if (st.ok()) {
    EXPECT_TRUE(x.vec().allFinite()) << "h " << x.h << " alpha " << x.alpha << " beta " << x.beta;
    EXPECT_TRUE(std::isfinite(t.cb) && std::isfinite(t.sb));
  }
  ServoAngles<float> phi;
  const Status<float> sm = mix(m, cmd, Closure::paper, phi);
  if (!sm.ok()) {
    EXPECT_NE(sm.error, Error::lower_rod_unreachable) << "a NaN pose reported as a rod that cannot reach";
  }
}

// Fixed. Finite but huge rates overflowed in the velocity products and came
// back non-finite behind an ok status; now non_finite_result (or another
// failure).
TEST(CoreRegressions, HugeRatesNeverGiveNonFiniteBehindOk) {
  const Model<double> m{Params{}};
  const PlatePose<double> x0{};
  ServoAngles<double> phi0;
  ASSERT_TRUE(servo_angles(m, x0, phi0));

  ServoVector<double> xi;
  const Status<double> a = servo_bias(m, x0, phi0, Vec3<double>(1e200, 0, 0), xi);
  EXPECT_TRUE(!a.ok() || xi.allFinite()) << "servo_bias xi = " << xi.transpose();

  BladeVector<double> xr;
  const Status<double> b = rotor_bias(m, x0, 0.0, Closure::exact, Vec3<double>(0, 1e200, 0), 0.0, xr);
  EXPECT_TRUE(!b.ok() || xr.allFinite()) << "rotor_bias xi = " << xr.transpose();

  MechanismState<double> s;
  s.phi = phi0.phi;
  s.phi_dot[2] = 1e200;
  DependentMotion<double> d;
  const Status<double> c = dependent_motion(m, s, Closure::exact, d);
  EXPECT_TRUE(!c.ok() || d.x_ddot.allFinite()) << "dependent_motion x_ddot = " << d.x_ddot.transpose();
}

// Fixed. inverse_dynamics checked the total servo and shaft torques for
// overflow but not the pose force Q_x it reports with them: with 4 servos
// (minimum-norm torques) a blade moment of DBL_MAX gave finite torques and
// Q_x = (inf, inf, ...) behind an ok status. Now non_finite_result. Found by
// fuzz_dynamics (h4-45, corpus/fuzz_dynamics/regression_huge_load_pose_force).
TEST(CoreRegressions, InverseDynamicsHugeLoadNeverGivesInfinitePoseForce) {
  Params p;
  ASSERT_TRUE(mechanism_template("h4-45", p));
  const Model<double> m(p);
  ASSERT_TRUE(m.valid);
  MechanismState<double> s;
  ServoAngles<double> phi;
  ASSERT_TRUE(servo_angles(m, PlatePose<double>{0.002, 0.05, -0.03}, phi));
  s.phi = phi.phi;
  BladeMoments<double> loads;
  loads[1] = std::numeric_limits<double>::max();
  InverseDynamics<double> out;
  const Status<double> st = inverse_dynamics(m, s, loads, Closure::exact, out);
  if (st.ok()) {
    EXPECT_TRUE(out.total.tau.allFinite() && std::isfinite(out.total.tau_t));
    EXPECT_TRUE(out.total.pose_force.allFinite()) << "pose_force = " << out.total.pose_force.transpose();
  } else {
    EXPECT_EQ(st.error, Error::non_finite_result);
  }
}

// ---------------------------------------------------------------- found by fuzzing

// src/core/direct_kinematics.cpp, newton(): the pose's angles and their
// sines and cosines are updated separately (alpha -= d, and (ca, sa) rotated
// by d exactly). With a start angle so large that alpha - d rounded back to
// alpha, the iteration converged in (ca, sa, cb, sb) but returned angles that
// were not theirs (track_pose ok 0.38 mm off here; follow_pose 44 mm off on a
// perturbed mechanism, corpus/fuzz_kinematics/known_huge_start_angle). Now
// angles beyond 64 rad are wrapped before and during the iteration: an ok
// pose closes every rod.
TEST(CoreRegressions, TrackPoseHugeSeedAngleCloses) {
  const Model<double> m{Params{}};
  ServoAngles<double> phi;
  ASSERT_TRUE(servo_angles(m, PlatePose<double>{0.001, 0.02, -0.01}, phi));
  for (const PlatePose<double>& seed : {PlatePose<double>{0.0, 1e8, 3311311214823876.0}, PlatePose<double>{0.0, 0.0, 1e10}}) {
    PlatePose<double> x;
    if (track_pose(m, phi, seed, x)) {
      EXPECT_LT(binding(m, x, phi), 1e-12) << "seed (" << seed.alpha << ", " << seed.beta << "): ok pose ("
                                           << x.alpha << ", " << x.beta << ")";
    }
  }
}

// src/core/mixer.cpp, newton_tilt() (the exact closure on a mechanism whose
// blade-1 ring ball is not on the guide's radial, e.g. h3-135): the residual
// sin(theta - theta_cmd) also vanishes at theta = theta_cmd + pi; plate_pose
// used to be ok with a plate turned over (alpha 2.26, beta -3.07 rad) at
// which blade 1's pitch was the command plus pi. Now a converged pose with
// cos(theta - theta_cmd) <= 0 is command_off_branch; an ok pose gives the
// commanded pitch. corpus/fuzz_kinematics/known_mixer_pitch_plus_pi.
TEST(CoreRegressions, MixerNewtonGivesTheCommandedPitch) {
  Params p;
  ASSERT_TRUE(mechanism_template("h3-135", p));
  const Model<double> m(p);
  const PitchCommand<double> cmd{-0.00028800001144409178, 1.4896289049647748, 0.005};
  PlatePose<double> x;
  const Status<double> st = plate_pose(m, cmd, Closure::exact, x);
  if (!st) {
    EXPECT_EQ(st.error, Error::command_off_branch) << error_id(st.error);
  }
  if (st) {
    BladePitch<double> b;
    ASSERT_TRUE(blade_pitch(m, x, 0.0, Closure::exact, b)) << "no pitch at the mixer's pose";
    EXPECT_NEAR(std::remainder(b[0] - cmd.az0, 2 * kPi), 0.0, 1e-9)
        << "pose (" << x.h << ", " << x.alpha << ", " << x.beta << "): blade 1 at 0 deg " << b[0];
  }
}

// src/core/mixer.cpp, command_pose(), paper closure: planar_slope() gives
// the slope at azimuth 0 as -93.9 deg (cos < 0) for this command on Table 1,
// and the normal used to be turned over instead of refused: the plane is the
// same, but the paper closure's ring ball at that pose is the opposite point,
// so plate_pose was ok with a pose at which blade 1's link is 20 mm short.
// Now a slope with cos <= 0 is command_off_branch (index 2: az0).
// corpus/fuzz_kinematics/known_paper_slope_past_90.
TEST(CoreRegressions, PaperMixerSlopePast90IsRefused) {
  const Model<double> m{Params{}};
  const PitchCommand<double> cmd{0.71810485823079939, -0.57318417769856755, 0.0};
  PlatePose<double> x;
  const Status<double> st = plate_pose(m, cmd, Closure::paper, x);
  EXPECT_EQ(st.error, Error::command_off_branch) << error_id(st.error);
  EXPECT_EQ(st.index, 2);
}

}  // namespace
}  // namespace swashplate
