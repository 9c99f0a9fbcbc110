// The one owner of rotations and point formulas (docs/model.md, sections 2-3):
// every position the kinematics and dynamics use is built here from sines
// and cosines, in the guide frame {G} of core/model.hpp.
#pragma once

#include <cmath>

#include "swashplate/core/model.hpp"

namespace swashplate::geom {

template <class T> inline Vec3<T> ex() { return Vec3<T>::UnitX(); }
template <class T> inline Vec3<T> ey() { return Vec3<T>::UnitY(); }
template <class T> inline Vec3<T> ez() { return Vec3<T>::UnitZ(); }

template <class T>
inline PoseTrig<T> trig(const PlatePose<T>& x) noexcept {
  using std::cos;
  using std::sin;
  return {x.h, cos(x.alpha), sin(x.alpha), cos(x.beta), sin(x.beta)};
}

// Rz(a) Rx(b) from (cos, sin) pairs: the plate's orientation in {G} (eq. 2.2).
template <class T>
inline Mat3<T> rz_rx(T ca, T sa, T cb, T sb) noexcept {
  Mat3<T> R;
  R << ca, -sa * cb, sa * sb,  //
      sa, ca * cb, -ca * sb,   //
      T(0), sb, cb;
  return R;
}
template <class T>
inline Mat3<T> plate_rotation(const PoseTrig<T>& p) noexcept {
  return rz_rx(p.ca, p.sa, p.cb, p.sb);
}

// Plate normal n = R_NR e_y = (-sin a cos b, cos a cos b, sin b) in {G}.
template <class T>
inline Vec3<T> plate_normal(const PoseTrig<T>& p) noexcept {
  return {-p.sa * p.cb, p.ca * p.cb, p.sb};
}

// Axis of the beta rotation in {G}: Rz(alpha) e_x. The alpha axis is e_z.
template <class T>
inline Vec3<T> beta_axis(const PoseTrig<T>& p) noexcept {
  return {p.ca, p.sa, T(0)};
}

// Ry(a) v for a = atan2(s, c).
template <class T>
inline Vec3<T> rotate_y(const Vec3<T>& v, T c, T s) noexcept {
  return {c * v[0] + s * v[2], v[1], -s * v[0] + c * v[2]};
}
template <class T>
inline Mat3<T> ry(T c, T s) noexcept {
  Mat3<T> R;
  R << c, T(0), s, T(0), T(1), T(0), -s, T(0), c;
  return R;
}

// {G} -> {0}: Ry(psi_g) v.
template <class T>
inline Vec3<T> to_world(const Model<T>& m, const Vec3<T>& v) noexcept {
  return rotate_y(v, m.guide_c, m.guide_s);
}

// Plate centre O' = (0, H + h, 0).
template <class T>
inline Vec3<T> plate_centre(const Model<T>& m, T h) noexcept {
  return {T(0), m.H + h, T(0)};
}

// Hub centre Q = (0, H + H_R, 0).
template <class T>
inline Vec3<T> hub_centre(const Model<T>& m) noexcept {
  return {T(0), m.H + m.rotor.hub_height, T(0)};
}

// Servo arm ball C_i = K_i + cos(phi) u_i + sin(phi) w_i (eq. 2.4), and its
// first and second derivatives in phi.
template <class T>
inline Vec3<T> arm_ball(const ServoModel<T>& s, T cphi, T sphi) noexcept {
  return s.centre + cphi * s.u + sphi * s.w;
}
template <class T>
inline Vec3<T> arm_ball_d1(const ServoModel<T>& s, T cphi, T sphi) noexcept {
  return cphi * s.w - sphi * s.u;
}
template <class T>
inline Vec3<T> arm_ball_d2(const ServoModel<T>& s, T cphi, T sphi) noexcept {
  return -(cphi * s.u + sphi * s.w);
}

// Radial direction of azimuth psi: e_r = Ry(psi) e_x = (cos psi, 0, -sin psi).
template <class T>
inline Vec3<T> radial(T cpsi, T spsi) noexcept {
  return {cpsi, T(0), -spsi};
}

// (cos, sin) of theta_t + offset_k: blade k's azimuth in {G}.
template <class T>
inline void blade_azimuth(const Model<T>& m, int k, T ct, T st, T& c, T& s) noexcept {
  c = ct * m.rotor.offset_c[k] - st * m.rotor.offset_s[k];
  s = st * m.rotor.offset_c[k] + ct * m.rotor.offset_s[k];
}

// Grip frame R_bk = Ry(psi) Rot(u, theta), with Rot(u, theta) = I + sin K +
// (1 - cos) K^2 from the model's constant K = [u]x and K^2.
template <class T>
inline Mat3<T> grip_rotation(const RotorModel<T>& r, T cpsi, T spsi, T cth, T sth) noexcept {
  Mat3<T> Ru = sth * r.axis_cross + (T(1) - cth) * r.axis_cross2;
  Ru.diagonal().array() += T(1);
  Mat3<T> R;
  for (int j = 0; j < 3; ++j) R.col(j) = rotate_y(Vec3<T>(Ru.col(j)), cpsi, spsi);
  return R;
}

}  // namespace swashplate::geom
