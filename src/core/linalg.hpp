// Private helpers of the core: 3x3 inverse with a condition estimate, and
// finiteness checks of inputs. Fixed size, no allocation, no exceptions.
#pragma once

#include <cmath>
#include <limits>

#include "swashplate/core/constants.hpp"
#include "swashplate/core/types.hpp"

namespace swashplate {

namespace linalg {

// Inverse by the adjugate; cond2 = (||A||_F ||A^-1||_F)^2 (squared, so no
// square root is taken on the hot path). False if singular.
template <class T>
inline bool inverse3_sq(const Mat3<T>& A, Mat3<T>& inv, T& cond2) noexcept {
  Mat3<T> adj;
  adj(0, 0) = A(1, 1) * A(2, 2) - A(1, 2) * A(2, 1);
  adj(0, 1) = A(0, 2) * A(2, 1) - A(0, 1) * A(2, 2);
  adj(0, 2) = A(0, 1) * A(1, 2) - A(0, 2) * A(1, 1);
  adj(1, 0) = A(1, 2) * A(2, 0) - A(1, 0) * A(2, 2);
  adj(1, 1) = A(0, 0) * A(2, 2) - A(0, 2) * A(2, 0);
  adj(1, 2) = A(0, 2) * A(1, 0) - A(0, 0) * A(1, 2);
  adj(2, 0) = A(1, 0) * A(2, 1) - A(1, 1) * A(2, 0);
  adj(2, 1) = A(0, 1) * A(2, 0) - A(0, 0) * A(2, 1);
  adj(2, 2) = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0);
  const T det = A(0, 0) * adj(0, 0) + A(0, 1) * adj(1, 0) + A(0, 2) * adj(2, 0);
  // Singular, or so close that the inverse would overflow the condition bound.
  if (!(std::abs(det) > T(0)) || !std::isfinite(det)) {
    cond2 = std::numeric_limits<T>::infinity();
    return false;
  }
  inv = adj / det;
  cond2 = A.squaredNorm() * inv.squaredNorm();
  return std::isfinite(cond2);
}

// Same with the condition number itself.
template <class T>
inline bool inverse3(const Mat3<T>& A, Mat3<T>& inv, T& cond) noexcept {
  const bool ok = inverse3_sq(A, inv, cond);
  cond = std::sqrt(cond);
  return ok;
}

}  // namespace linalg

namespace detail {

// Solve a cos t + b sin t = k for (cos t, sin t) without trigonometry:
// cos t = (a k - sigma b S) / rho^2, sin t = (b k + sigma a S) / rho^2 with
// S = sqrt(rho^2 - k^2). sigma = +1 or -1 picks the branch. Returns
// rho^2 - k^2 (negative: no real solution, and c = s = 0).
template <class T>
inline T solve_harmonic(T a, T b, T k, T sigma, T& c, T& s) noexcept {
  const T rho2 = a * a + b * b;
  const T disc = rho2 - k * k;
  if (!(disc >= T(0)) || !(rho2 > T(0))) {
    c = s = T(0);
    return disc < T(0) ? disc : T(-1);
  }
  const T S = sigma * std::sqrt(disc);
  const T inv = T(1) / rho2;
  c = (a * k - b * S) * inv;
  s = (b * k + a * S) * inv;
  return disc;
}

// The branch sigma on which (c, s) solves a cos t + b sin t = k: the sign of
// a s - b c (= sigma S / rho^2 ... times rho^2).
template <class T>
inline bool on_branch(T a, T b, T c, T s, T sigma) noexcept {
  return sigma * (a * s - b * c) >= T(0);
}

// A rod of length l must span distances in [sqrt(d2min), sqrt(d2max)] (the
// nearest and farthest points of a circle). Returns the signed mismatch in
// metres: > 0 the rod is too long by that much, < 0 too short (Status::amount).
template <class T>
inline T rod_mismatch(T l, T d2min, T d2max) noexcept {
  using std::sqrt;
  const T lo = sqrt(d2min > T(0) ? d2min : T(0));
  const T hi = sqrt(d2max > T(0) ? d2max : T(0));
  return l > hi ? l - hi : (l < lo ? l - lo : T(0));
}

// The closure |d - (c u + s w)|^2 = l^2 of a ball on a circle of radius
// rho (|u| = |w| = rho, u . w = 0) about a centre at -d from the other ball:
// (d . u) cos + (d . w) sin = (|d|^2 + rho^2 - l^2) / 2. The mismatch when it
// has no solution: the rod spans |d|^2 + rho^2 -+ 2 sqrt((d.u)^2 + (d.w)^2).
template <class T>
inline T circle_mismatch(T l, T d2, T rho2, T a, T b) noexcept {
  const T q = T(2) * std::sqrt(a * a + b * b);
  return rod_mismatch(l, d2 + rho2 - q, d2 + rho2 + q);
}

// Angle reduced to (-pi, pi].
template <class T>
inline T wrap_angle(T a) noexcept {
  const T two_pi = Constants<T>::two_pi;
  if (!std::isfinite(a)) return a;
  a = std::remainder(a, two_pi);
  if (a <= -two_pi / T(2)) a += two_pi;
  return a;
}

}  // namespace detail

template <class T>
inline bool all_finite(const PlatePose<T>& x) noexcept {
  return std::isfinite(x.h) && std::isfinite(x.alpha) && std::isfinite(x.beta);
}
template <class T>
inline int first_non_finite(const PlatePose<T>& x) noexcept {
  return !std::isfinite(x.h) ? 1 : !std::isfinite(x.alpha) ? 2 : !std::isfinite(x.beta) ? 3 : 0;
}
template <class T>
inline bool all_finite(T v) noexcept {
  return std::isfinite(v);
}

}  // namespace swashplate
