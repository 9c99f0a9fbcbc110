// The paper's tilt angles (docs/model.md, eq. 2.6): the plate's slope
// phi_t(psi) along a horizontal direction radial(psi) of {0}, and the
// conversions between the pose (alpha, beta) and (sigma_z, sigma_x) =
// (phi_t(0), phi_t(90 deg)). With the guide at azimuth 0 these are the
// paper's eq. 17-20 (sigma_x = phi_t(90 deg), as docs/model.md fixes).
#pragma once

#include "swashplate/core/model.hpp"

namespace swashplate {

// phi_t(psi) = atan(-(n . radial(psi)) / n_y), n the plate normal in {0}; in
// {G} with psi' = psi - psi_g:
// atan((cos psi' cos b sin a + sin psi' sin b) / (cos b cos a))   (eq. 2.6).
template <class T>
T slope(const Model<T>& m, const PlatePose<T>& x, T psi) noexcept;

// sigma_z = phi_t(0), sigma_x = phi_t(90 deg).
template <class T>
TiltAngles<T> tilt_angles(const Model<T>& m, const PlatePose<T>& x) noexcept;

// The pose with these tilts: the normal (-tan sigma_z, 1, tan sigma_x) in {0}
// (for psi_g = 0: alpha = sigma_z, beta = atan(tan sigma_x cos sigma_z), eq. 20).
template <class T>
void pose_from_tilt(const Model<T>& m, const TiltAngles<T>& s, T& alpha, T& beta) noexcept;

// The slope in {G} (psi: the azimuth in {G}) with its gradient with respect
// to (alpha, beta, psi) and, for rates v = (alpha_dot, beta_dot, psi_dot),
// the second-order term v^T (d2 phi_t) v. Used by the paper closure.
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
