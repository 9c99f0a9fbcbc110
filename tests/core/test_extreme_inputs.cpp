// Defects of the core found by the fuzz targets (fuzz/, scripts/fuzz), one
// minimal reproducer each, all fixed: these guard against a regression.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate {
namespace {

// Fixed. src/nr_direct.cpp, direct_kinematics: the continuation step count
// int(std::ceil(span / 0.05)) converted a double beyond INT_MAX to int
// (undefined behaviour, flagged by UBSan in fuzz_kinematics) for servo
// angles above ~1e8 rad, and +inf for 1.8e308. The count is now clamped to
// [1, 200] before the conversion. Without a sanitizer the old code happened
// to work on x86 (INT_MIN, then max(1, .)), so this test only pins down the
// property; the fuzz seed corpus replays the original input under UBSan.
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

// ---------------------------------------------------------------- known, not fixed

// Known. src/mixer.cpp, plate_pose, paper variant: beta from eq. 20 as
// cb = sg*cx/nb, sb = sg*sx*ca/nb with nb = sqrt(cx^2 + sx^2 ca^2). When
// cos(alpha) rounds to exactly 0 and the az90 slope is 90 deg (cx = 0),
// nb = 0 and beta is 0/0 = NaN behind an ok status (the plate is vertical:
// eq. 20 is 0 * inf, beta is undetermined). Reached in float by a collective
// of pi/2 (any az0 near 0, az90 = 0); mix() then feeds the NaN pose to
// servo_angles and reports a misleading lower_rod_unreachable (rod 1, 0.06 m).
// Suggested: fail with command_unreachable (index 3) when !(nb > 0).
// Found by fuzz_kinematics.
TEST(CoreRegressions, PlatePosePaperVerticalPlateIsRefused) {
  const Model<float> m{Params{}};
  const PitchCommand<float> cmd{1.5707963267948966f, 0.0f, 0.0f};
  PlatePose<float> x;
  PoseTrig<float> t{};
  const Status<float> st = plate_pose(m, cmd, Variant::paper, x, &t);
  if (st.ok()) {
    EXPECT_TRUE(x.vec().allFinite()) << "h " << x.h << " alpha " << x.alpha << " beta " << x.beta;
    EXPECT_TRUE(std::isfinite(t.cb) && std::isfinite(t.sb));
  }
  ServoAngles<float> phi;
  const Status<float> sm = mix(m, cmd, Variant::paper, phi);
  if (!sm.ok()) {
    EXPECT_NE(sm.error, Error::lower_rod_unreachable) << "a NaN pose reported as a rod that cannot reach";
  }
}

// Known. Finite but huge rates overflow in the velocity products and the
// result comes back non-finite behind an ok status, against status.hpp's
// "a failure names its cause instead of producing NaN". The threshold is
// about |rate| > 1e154 in double (rate^2 times the geometry overflows),
// |rate| > 1e19 in float. inverse_dynamics already fails at these rates;
// these three do not:
//  - src/nr_kinematics.cpp nr_bias: x_dot = (1e200, 0, 0) -> xi = inf;
//  - src/r_kinematics.cpp rotor_bias: x_dot = (0, 1e200, 0) -> xi = NaN;
//  - src/dynamics.cpp dependent_motion: qd = (0, 0, 1e200, 0) -> x_ddot inf.
// Suggested: check the outputs' finiteness before returning ok (a failure
// code for "result overflows" is the core owner's choice). Found by
// fuzz_kinematics and fuzz_dynamics.
TEST(CoreRegressions, HugeRatesNeverGiveNonFiniteBehindOk) {
  const Model<double> m{Params{}};
  const PlatePose<double> x0{};
  const ServoAngles<double> phi0{};

  Vec3<double> xi;
  const Status<double> a = nr_bias(m, x0, phi0, Vec3<double>(1e200, 0, 0), xi);
  EXPECT_TRUE(!a.ok() || xi.allFinite()) << "nr_bias xi = " << xi.transpose();

  Vec2<double> xr;
  const Status<double> b = rotor_bias(m, x0, 0.0, Variant::exact, Vec3<double>(0, 1e200, 0), 0.0, xr);
  EXPECT_TRUE(!b.ok() || xr.allFinite()) << "rotor_bias xi = " << xr.transpose();

  MechanismState<double> s;
  s.qd[2] = 1e200;
  DependentMotion<double> d;
  const Status<double> c = dependent_motion(m, s, Variant::exact, d);
  EXPECT_TRUE(!c.ok() || d.x_ddot.allFinite()) << "dependent_motion x_ddot = " << d.x_ddot.transpose();
}

}  // namespace
}  // namespace swashplate
