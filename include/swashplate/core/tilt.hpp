// The paper's tilt angles: the plate slope phi_t(psi) along a horizontal
// direction (eq. 17) and the conversions (alpha, beta) <-> (sigma_Z, sigma_X)
// (eq. 18-20, with sigma_X = phi_t(90 deg) as MODEL.md fixes).
#pragma once

#include "swashplate/core/types.hpp"

namespace swashplate {

// phi_t(psi) = atan((cos psi cos b sin a + sin psi sin b) / (cos b cos a))   (eq. 17)
template <class T>
T slope(const PlatePose<T>& x, T psi) noexcept;

// sigma_Z = phi_t(0) = alpha, sigma_X = phi_t(90 deg) = atan(tan b / cos a) (eq. 18-19).
template <class T>
TiltAngles<T> tilt_angles(const PlatePose<T>& x) noexcept;

// alpha = sigma_Z, beta = atan(tan sigma_X cos sigma_Z)   (eq. 20).
template <class T>
void euler_from_tilt(const TiltAngles<T>& s, T& alpha, T& beta) noexcept;

// The slope with its gradient with respect to (alpha, beta, psi) and, for
// rates v = (alpha_dot, beta_dot, psi_dot), the second-order term
// v^T (d2 phi_t) v. Used by the paper variant of the rotating closure.
template <class T>
struct SlopeDerivatives {
  T phi;             // phi_t
  T cphi, sphi;      // its cosine and sine
  Vec3<T> grad;      // d phi_t / d(alpha, beta, psi)
};
template <class T>
SlopeDerivatives<T> slope_derivatives(const PoseTrig<T>& x, T cpsi, T spsi) noexcept;
template <class T>
T slope_second_order(const PoseTrig<T>& x, T cpsi, T spsi, const Vec3<T>& v) noexcept;

}  // namespace swashplate
