// Defects of the core found by the fuzz targets (fuzz/, scripts/fuzz), one
// minimal reproducer each. Fixed ones guard against a regression; known,
// unfixed ones are DISABLED_ (they fail today) so that the suite stays
// green: run them with --gtest_also_run_disabled_tests.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "swashplate/dynamics.hpp"
#include "swashplate/mixer.hpp"
#include "swashplate/nr_direct.hpp"
#include "swashplate/nr_kinematics.hpp"
#include "swashplate/r_kinematics.hpp"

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
    if (st.ok()) EXPECT_TRUE(x.vec().allFinite()) << big;
  }
  const Model<float> mf{Params{}};
  ServoAngles<float> phif;
  phif[1] = std::numeric_limits<float>::max();
  PlatePose<float> xf;
  if (direct_kinematics(mf, phif, xf).ok()) EXPECT_TRUE(xf.vec().allFinite());
}

}  // namespace
}  // namespace swashplate
