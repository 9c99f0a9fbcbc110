// Private helpers of the core: 3x3 inverse with a condition estimate, and
// finiteness checks of inputs. Fixed size, no allocation, no exceptions.
#pragma once

#include <cmath>
#include <limits>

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
