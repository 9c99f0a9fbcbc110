// Slope phi_t and tilt-angle conversions (docs/model.md, eq. 2.6; the paper's eq. 17-20).
#include "swashplate/core/tilt.hpp"

#include <cmath>

#include "swashplate/core/constants.hpp"
#include "swashplate/core/geometry.hpp"

namespace swashplate {

namespace {

// tan phi_t = P / Q with P = -n . e_r(psi) = cos psi cos b sin a + sin psi sin b
// and Q = n_y = cos b cos a (n the plate normal). First and second
// derivatives of P and Q with respect to (alpha, beta, psi).
template <class T>
struct PQ {
  T P, Q;
  Vec3<T> dP, dQ;
  Mat3<T> ddP, ddQ;
};

template <class T>
PQ<T> pq(const PoseTrig<T>& x, T cp, T sp) noexcept {
  const T ca = x.ca, sa = x.sa, cb = x.cb, sb = x.sb;
  PQ<T> o;
  o.P = cp * cb * sa + sp * sb;
  o.Q = cb * ca;
  o.dP << ca * cb * cp, -sa * sb * cp + cb * sp, -sa * cb * sp + sb * cp;
  o.dQ << -sa * cb, -ca * sb, T(0);
  o.ddP << -sa * cb * cp, -ca * sb * cp, -ca * cb * sp,  //
      -ca * sb * cp, -sa * cb * cp - sb * sp, sa * sb * sp + cb * cp,  //
      -ca * cb * sp, sa * sb * sp + cb * cp, -sa * cb * cp - sb * sp;
  o.ddQ << -ca * cb, sa * sb, T(0),  //
      sa * sb, -ca * cb, T(0),  //
      T(0), T(0), T(0);
  return o;
}

}  // namespace

template <class T>
T slope(const Model<T>& m, const PlatePose<T>& x, T psi) noexcept {
  // The slope is a property of the normal: along radial(psi) in {0} it is
  // the slope along radial(psi - psi_g) in {G}.
  const PoseTrig<T> t = geom::trig(x);
  const T c = std::cos(psi), s = std::sin(psi);
  const PQ<T> v = pq(t, c * m.guide_c + s * m.guide_s, s * m.guide_c - c * m.guide_s);
  return std::atan(v.P / v.Q);
}

template <class T>
TiltAngles<T> tilt_angles(const Model<T>& m, const PlatePose<T>& x) noexcept {
  // eq. 2.6: sigma_z = phi_t(0), sigma_x = phi_t(90 deg), in {0}.
  return {slope(m, x, T(0)), slope(m, x, Constants<T>::half_pi)};
}

template <class T>
void pose_from_tilt(const Model<T>& m, const TiltAngles<T>& s, T& alpha, T& beta) noexcept {
  // The normal in {0} with those slopes is (-tan sigma_z, 1, tan sigma_x);
  // in {G} it is (-sin a cos b, cos a cos b, sin b) (eq. 2.2). With psi_g = 0
  // this is the paper's eq. 20, alpha = sigma_z, tan b = tan sigma_x cos sigma_z.
  const Vec3<T> n0(-std::tan(s.sigma_z), T(1), std::tan(s.sigma_x));
  const Vec3<T> n = geom::rotate_y(n0, m.guide_c, -m.guide_s);
  alpha = std::atan2(-n[0], n[1]);
  beta = std::atan2(n[2], std::sqrt(n[0] * n[0] + n[1] * n[1]));
}

template <class T>
SlopeDerivatives<T> slope_derivatives(const PoseTrig<T>& x, T cp, T sp) noexcept {
  const PQ<T> v = pq(x, cp, sp);
  // atan(P/Q) on the principal branch: with Q < 0 the angle is atan2(-P, -Q).
  const T sgn = v.Q < T(0) ? T(-1) : T(1);
  const T rho = std::sqrt(v.P * v.P + v.Q * v.Q);
  SlopeDerivatives<T> o;
  o.cphi = sgn * v.Q / rho;
  o.sphi = sgn * v.P / rho;
  o.phi = std::atan2(o.sphi, o.cphi);
  o.grad = (v.Q * v.dP - v.P * v.dQ) / (rho * rho);
  return o;
}

template <class T>
T slope_second_order(const PoseTrig<T>& x, T cp, T sp, const Vec3<T>& w) noexcept {
  // d2/dt2 atan2(P, Q) along rates w, without the linear (acceleration) part:
  // [(Q P_ww - P Q_ww) - 2 (Q P_w - P Q_w)(P P_w + Q Q_w) / rho^2] / rho^2.
  const PQ<T> v = pq(x, cp, sp);
  const T rho2 = v.P * v.P + v.Q * v.Q;
  const T Pw = v.dP.dot(w), Qw = v.dQ.dot(w);
  const T Pww = w.dot(v.ddP * w), Qww = w.dot(v.ddQ * w);
  return ((v.Q * Pww - v.P * Qww) - T(2) * (v.Q * Pw - v.P * Qw) * (v.P * Pw + v.Q * Qw) / rho2) / rho2;
}

#define SWASHPLATE_INSTANTIATE(T)                                                              \
  template T slope(const Model<T>&, const PlatePose<T>&, T) noexcept;                          \
  template TiltAngles<T> tilt_angles(const Model<T>&, const PlatePose<T>&) noexcept;           \
  template void pose_from_tilt(const Model<T>&, const TiltAngles<T>&, T&, T&) noexcept;        \
  template SlopeDerivatives<T> slope_derivatives(const PoseTrig<T>&, T, T) noexcept;           \
  template T slope_second_order(const PoseTrig<T>&, T, T, const Vec3<T>&) noexcept;

SWASHPLATE_INSTANTIATE(double)
SWASHPLATE_INSTANTIATE(float)

}  // namespace swashplate
