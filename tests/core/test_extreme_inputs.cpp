// Defects of the core found by the fuzz targets (fuzz/, scripts/fuzz), one
// minimal reproducer each, all fixed: these guard against a regression. On
// Table 1 as found, and on a 4-servo template and a driver ring too.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "support/printers.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/io/templates.hpp"

namespace swashplate {
namespace {

std::vector<Params> mechanisms() {
  std::vector<Params> v{Params{}};
  for (const char* name : {"h4-90", "h3-120"}) {
    Params p;
    EXPECT_TRUE(mechanism_template(name, p));
    v.push_back(p);
  }
  return v;
}

// Fixed. direct_kinematics: the continuation step count ceil(span / 0.05)
// converted a double beyond INT_MAX to int (undefined behaviour, flagged by
// UBSan in fuzz_kinematics) for servo angles above ~1e8 rad, and +inf for
// 1.8e308. The count is clamped before the conversion. Without a sanitizer
// the old code happened to work on x86, so this test only pins down the
// property; the fuzz seed corpus replays the original input under UBSan.
TEST(CoreRegressions, DirectKinematicsHugeServoAngles) {
  for (const Params& p : mechanisms()) {
    for (double big : {1e10, 1e300, std::numeric_limits<double>::max()}) {
      const Model<double> m(p);
      ServoAngles<double> phi = m.phi_ref;
      phi[0] = big;
      PlatePose<double> x;
      const Status<double> st = direct_kinematics(m, phi, x);
      if (st.ok()) {
        EXPECT_TRUE(x.vec().allFinite()) << big;
      }
    }
    const Model<float> mf(p);
    ServoAngles<float> phif = mf.phi_ref;
    phif[1] = std::numeric_limits<float>::max();
    PlatePose<float> xf;
    if (direct_kinematics(mf, phif, xf).ok()) {
      EXPECT_TRUE(xf.vec().allFinite());
    }
  }
}

// Fixed. plate_pose, paper closure: beta from eq. 20 divided by
// sqrt(cx^2 + sx^2 ca^2), which is 0 when cos(alpha) rounds to 0 and the
// az90 slope is 90 deg: beta was 0/0 = NaN behind an ok status (a vertical
// plate), reached in float by a collective of pi/2; mix() then reported a
// misleading lower_rod_unreachable. Found by fuzz_kinematics.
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

// Fixed. Finite but huge rates overflowed in the velocity products and the
// result came back non-finite behind an ok status (|rate| > 1e154 in double,
// > 1e19 in float): servo_bias at x_dot = (1e200, 0, 0), rotor_bias at
// (0, 1e200, 0), dependent_motion at phi_dot = (0, 0, 1e200). They now fail
// with non_finite_result. Found by fuzz_kinematics and fuzz_dynamics.
TEST(CoreRegressions, HugeRatesNeverGiveNonFiniteBehindOk) {
  for (const Params& p : mechanisms()) {
    const Model<double> m{p};
    const PlatePose<double> x0{};
    const ServoAngles<double> phi0 = m.phi_ref;

    ServoVector<double> xi;
    const Status<double> a = servo_bias(m, x0, phi0, Vec3<double>(1e200, 0, 0), xi);
    EXPECT_TRUE(!a.ok() || xi.allFinite()) << "servo_bias xi = " << xi.transpose();
    if (!a.ok()) {
      EXPECT_EQ(a.error, Error::non_finite_result);
    }

    BladeVector<double> xr;
    for (double azd : {0.0, 1e200, -1e200}) {
      const Status<double> b = rotor_bias(m, x0, 0.0, Closure::exact, Vec3<double>(0, 1e200, 0), azd, xr);
      EXPECT_TRUE(!b.ok() || xr.allFinite()) << "rotor_bias xi = " << xr.transpose();
    }

    MechanismState<double> s;
    s.phi = phi0.phi;
    s.phi_dot[2] = 1e200;
    DependentMotion<double> d;
    const Status<double> c = dependent_motion(m, s, Closure::exact, d);
    EXPECT_TRUE(!c.ok() || d.x_ddot.allFinite()) << "dependent_motion x_ddot = " << d.x_ddot.transpose();
    s.phi_dot[2] = 0;
    s.azimuth_rate = -1e200;  // a rotor turning clockwise, absurdly fast
    InverseDynamics<double> r;
    const Status<double> e = inverse_dynamics(m, s, BladeMoments<double>{}, Closure::exact, r);
    EXPECT_TRUE(!e.ok() || (r.total.tau.allFinite() && std::isfinite(r.total.tau_t)));
  }
}

}  // namespace
}  // namespace swashplate
