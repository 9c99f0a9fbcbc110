// Defects of the core found by the fuzz targets (tests/fuzz/, scripts/fuzz),
// one minimal reproducer each, all fixed: these guard against a regression.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

}  // namespace
}  // namespace swashplate
