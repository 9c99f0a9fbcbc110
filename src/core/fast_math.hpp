// Private to the core: sine, cosine and atan2 for the hot paths, a few dozen
// instructions each instead of libm's general routines (on a Cortex-M4,
// newlib's sinf, cosf and atan2f were a third of the exact mixer).
//
// Error bounds (tests/core/test_fast_math.cpp checks them against long
// double over dense grids and at random points):
//  - sincos, double: |error| <= 2 ulp of 1 for |x| <= kSincosRange (1e5 rad);
//    float: <= 1.5e-7 for |x| <= 8192 rad. Beyond the range: std::sin, std::cos.
//  - atan2, double: relative error <= 3e-16 (a few ulp); float: absolute
//    error <= 3e-7 rad; every finite input, signed zeros as std::atan2.
// The polynomials are Cephes' (S. L. Moshier): sin and cos minimax on
// [-pi/4, pi/4] after a Cody-Waite reduction by pi/2 in three parts; atan
// rational (double) or polynomial (float) after the octant reductions.
#pragma once

#include <cmath>

#include "swashplate/core/constants.hpp"
#include "swashplate/core/types.hpp"

namespace swashplate::fast {

template <class T>
inline constexpr T kSincosRange = sizeof(T) >= 8 ? T(1e5) : T(8192);

namespace impl {

// sin and cos on |r| <= pi/4 (+ a little).
inline void sincos_reduced(double r, double& s, double& c) noexcept {
  const double z = r * r;
  s = r + r * z *
              (((((1.58962301576546568060e-10 * z - 2.50507477628578072866e-8) * z + 2.75573136213857245213e-6) * z -
                 1.98412698295895385996e-4) *
                    z +
                8.33333333332211858878e-3) *
                   z -
               1.66666666666666307295e-1);
  c = 1.0 - 0.5 * z +
      z * z *
          (((((-1.13585365213876817300e-11 * z + 2.08757008419747316778e-9) * z - 2.75573141792967388112e-7) * z +
             2.48015872888517045348e-5) *
                z -
            1.38888888888730564116e-3) *
               z +
           4.16666666666665929218e-2);
}
inline void sincos_reduced(float r, float& s, float& c) noexcept {
  const float z = r * r;
  s = ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f) * z * r + r;
  c = ((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f) * z * z - 0.5f * z + 1.0f;
}

// x - k pi/2 in three parts (each exact in its product with k for |k| in range).
inline double reduce(double x, double k) noexcept {
  return ((x - k * 1.57079632673412561417e+00) - k * 6.07710050630396597660e-11) - k * 2.02226624879595063154e-21;
}
inline float reduce(float x, float k) noexcept {
  return ((x - k * 1.5703125f) - k * 4.837512969970703125e-4f) - k * 7.54978995489188216e-8f;
}

// atan on [0, 1].
inline double atan_unit(double t) noexcept {
  double y = 0, extra = 0;
  if (t > 0.66) {
    y = Constants<double>::pi / 4;
    extra = 0.5 * 6.123233995736765886130e-17;  // the part of pi/4 that y misses
    t = (t - 1.0) / (t + 1.0);
  }
  const double z = t * t;
  const double p =
      (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z - 7.500855792314704667340e1) * z -
       1.228866684490136173410e2) *
          z -
      6.485021904942025371773e1;
  const double q =
      ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z + 4.328810604912902668951e2) * z +
       4.853903996359136964868e2) *
          z +
      1.945506571482613964425e2;
  return y + (t + t * z * p / q + extra);
}
inline float atan_unit(float t) noexcept {
  float y = 0.0f;
  if (t > 0.4142135623730950f) {
    y = Constants<float>::pi / 4;
    t = (t - 1.0f) / (t + 1.0f);
  }
  const float z = t * t;
  return y + ((((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z - 3.33329491539e-1f) * z * t + t);
}

}  // namespace impl

// sin(x) and cos(x) together.
template <class T>
inline void sincos(T x, T& s, T& c) noexcept {
  const T ax = std::abs(x);
  // |x| < pi/4: k = 0 below, and x - 0 * (pi/2) = x, so the kernel alone
  // gives the same bits (the pose, servo and command angles of the hot
  // paths are mostly there).
  if (ax < T(0.78539816339744828)) {
    impl::sincos_reduced(x, s, c);
    return;
  }
  if (!(ax <= kSincosRange<T>)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  // k = x / (pi/2) rounded to nearest (half away from zero: one conversion).
  const T f = x * (T(2) / Constants<T>::pi);
  const int ki = int(f + (f >= T(0) ? T(0.5) : T(-0.5)));
  const T k = T(ki);
  T rs, rc;
  impl::sincos_reduced(impl::reduce(x, k), rs, rc);
  // Quadrant k mod 4: (s, c) = (rs, rc), (rc, -rs), (-rs, -rc), (-rc, rs).
  const int q = ki & 3;
  switch (q) {
    case 0: s = rs, c = rc; break;
    case 1: s = rc, c = -rs; break;
    case 2: s = -rs, c = -rc; break;
    default: s = -rc, c = rs; break;
  }
}

// atan2(y, x) in (-pi, pi] for finite x and y (the caller's guarantee:
// e.g. a solution of a cos t + b sin t = k, detail::solve_harmonic).
template <class T>
inline T atan2_finite(T y, T x) noexcept {
  const T ay = std::abs(y), ax = std::abs(x);
  T a;
  if (ay <= ax) {
    a = ax > T(0) ? impl::atan_unit(ay / ax) : T(0);
  } else {
    a = Constants<T>::half_pi - impl::atan_unit(ax / ay);
  }
  if (std::signbit(x)) a = Constants<T>::pi - a;
  return std::signbit(y) ? -a : a;
}

// atan2(y, x) in (-pi, pi].
template <class T>
inline T atan2(T y, T x) noexcept {
  if (!(std::isfinite(x) && std::isfinite(y))) return std::atan2(y, x);
  return atan2_finite(y, x);
}

// The pose with the sines and cosines of its angles (geom::trig, fast).
template <class T>
inline PoseTrig<T> trig(const PlatePose<T>& x) noexcept {
  PoseTrig<T> t;
  t.h = x.h;
  sincos(x.alpha, t.sa, t.ca);
  sincos(x.beta, t.sb, t.cb);
  return t;
}

// cos and sin of an angle, as a pair (c, s).
template <class T>
struct CosSin {
  T c, s;
};
template <class T>
inline CosSin<T> cos_sin(T x) noexcept {
  CosSin<T> r;
  sincos(x, r.s, r.c);
  return r;
}

}  // namespace swashplate::fast
