// The core's private sine, cosine and atan2 (src/core/fast_math.hpp) against
// long double libm, over dense grids of the ranges the core uses them on
// and at random points across their whole stated range: the error bounds
// the header states.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "../../src/core/fast_math.hpp"

namespace swashplate {
namespace {

// The stated bounds: sincos 2 ulp of 1 (double), 1.5e-7 (float); atan2
// relative 3e-16 (double), absolute 3e-7 rad (float).
constexpr long double kSinDouble = 2 * std::numeric_limits<double>::epsilon();
constexpr long double kSinFloat = 1.5e-7L;
constexpr long double kAtanDouble = 3e-16L;
constexpr long double kAtanFloat = 3e-7L;

template <class T>
long double sincos_error(T x) {
  T s, c;
  fast::sincos(x, s, c);
  const long double xl = x;
  return std::max(std::abs(s - std::sin(xl)), std::abs(c - std::cos(xl)));
}

template <class T>
long double atan2_error(T y, T x, bool relative) {
  const long double ref = std::atan2((long double)y, (long double)x);
  const long double e = std::abs(fast::atan2(y, x) - ref);
  return relative && ref != 0 ? e / std::abs(ref) : e;
}

TEST(FastMath, SincosDenseOverTheCoresRanges) {
  // Servo angles, pitches and pose angles: |x| <= 2 pi, every 1e-5 rad.
  long double wd = 0, wf = 0;
  for (long k = -628400; k <= 628400; ++k) {
    const double x = double(k) * 1e-5;
    wd = std::max(wd, sincos_error(x));
    wf = std::max(wf, sincos_error(float(x)));
  }
  EXPECT_LE(wd, kSinDouble);
  EXPECT_LE(wf, kSinFloat);
  std::printf("sincos on |x| <= 2 pi: double %.3Le, float %.3Le\n", wd, wf);
}

TEST(FastMath, SincosRandomOverTheWholeRangeAndBeyond) {
  std::mt19937_64 rng(7);
  long double wd = 0, wf = 0;
  std::uniform_real_distribution<double> d(-fast::kSincosRange<double>, fast::kSincosRange<double>);
  std::uniform_real_distribution<float> f(-fast::kSincosRange<float>, fast::kSincosRange<float>);
  for (int k = 0; k < 200000; ++k) {
    wd = std::max(wd, sincos_error(d(rng)));
    wf = std::max(wf, sincos_error(f(rng)));
  }
  EXPECT_LE(wd, kSinDouble);
  EXPECT_LE(wf, kSinFloat);
  // Beyond the range (libm) and at the quadrant boundaries.
  for (const double x : {1e6, -3e7, 1e300, 0.0, -0.0, 1e-300}) EXPECT_LE(sincos_error(x), kSinDouble) << x;
  for (int q = -8; q <= 8; ++q) {
    const double x = q * Constants<double>::half_pi;
    EXPECT_LE(sincos_error(x), kSinDouble) << q;
    EXPECT_LE(sincos_error(std::nextafter(x, 10.0)), kSinDouble) << q;
    EXPECT_LE(sincos_error(float(x)), kSinFloat) << q;
  }
}

TEST(FastMath, SincosOfNonFiniteIsNonFinite) {
  double s, c;
  fast::sincos(std::numeric_limits<double>::infinity(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  fast::sincos(std::numeric_limits<double>::quiet_NaN(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

TEST(FastMath, Atan2DenseOverEveryDirectionAndScale) {
  // Every direction every 1e-5 rad, at radii from 1e-30 to 1e30.
  long double wd = 0, wf = 0;
  for (const double r : {1e-30, 1e-3, 1.0, 7.3, 1e30})
    for (long k = -314160; k <= 314160; ++k) {
      const double t = double(k) * 1e-5;
      const double y = r * std::sin(t), x = r * std::cos(t);
      wd = std::max(wd, atan2_error(y, x, true));
      wf = std::max(wf, atan2_error(float(y), float(x), false));
    }
  EXPECT_LE(wd, kAtanDouble);
  EXPECT_LE(wf, kAtanFloat);
  std::printf("atan2 over every direction: double relative %.3Le, float absolute %.3Le rad\n", wd, wf);
}

TEST(FastMath, Atan2RandomAndSpecialValues) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> e(-300, 300);
  long double wd = 0;
  for (int k = 0; k < 200000; ++k) {
    const double y = std::ldexp(u(rng), e(rng)), x = std::ldexp(u(rng), e(rng));
    wd = std::max(wd, atan2_error(y, x, true));
  }
  EXPECT_LE(wd, kAtanDouble);
  // Signed zeros and infinities as std::atan2.
  const double inf = std::numeric_limits<double>::infinity();
  for (const double y : {0.0, -0.0, 1.0, -1.0, inf, -inf})
    for (const double x : {0.0, -0.0, 1.0, -1.0, inf, -inf}) {
      const double a = fast::atan2(y, x), b = std::atan2(y, x);
      EXPECT_EQ(std::signbit(a), std::signbit(b)) << y << " " << x;
      EXPECT_NEAR(a, b, 4e-16) << y << " " << x;
    }
  EXPECT_TRUE(std::isnan(fast::atan2(std::numeric_limits<double>::quiet_NaN(), 1.0)));
}

TEST(FastMath, TrigOfAPoseMatchesItsAngles) {
  const PlatePose<double> x{0.01, 0.3, -0.2};
  const PoseTrig<double> t = fast::trig(x);
  EXPECT_EQ(t.h, x.h);
  EXPECT_NEAR(t.ca, std::cos(0.3), 2e-16);
  EXPECT_NEAR(t.sa, std::sin(0.3), 2e-16);
  EXPECT_NEAR(t.cb, std::cos(-0.2), 2e-16);
  EXPECT_NEAR(t.sb, std::sin(-0.2), 2e-16);
}

}  // namespace
}  // namespace swashplate
