// The one place that owns the point formulas of MODEL.md: every position the
// kinematics and dynamics use is built here, from sines and cosines.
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

// R_NR = Rz(alpha) Rx(beta) (MODEL.md "Non-rotating submodule").
template <class T>
inline Mat3<T> plate_rotation(const PoseTrig<T>& p) noexcept {
  Mat3<T> R;
  R << p.ca, -p.sa * p.cb, p.sa * p.sb,  //
      p.sa, p.ca * p.cb, -p.ca * p.sb,   //
      T(0), p.sb, p.cb;
  return R;
}

// Plate normal n = R_NR e_y = (-sin a cos b, cos a cos b, sin b).
template <class T>
inline Vec3<T> plate_normal(const PoseTrig<T>& p) noexcept {
  return {-p.sa * p.cb, p.ca * p.cb, p.sb};
}

// Axis of the beta rotation in {0}: Rz(alpha) e_x. The alpha axis is e_z.
template <class T>
inline Vec3<T> beta_axis(const PoseTrig<T>& p) noexcept {
  return {p.ca, p.sa, T(0)};
}

// Plate centre O' = (0, H + h, 0).
template <class T>
inline Vec3<T> plate_centre(const Model<T>& m, T h) noexcept {
  return {T(0), m.H + h, T(0)};
}

// Hub centre Q = (0, H + H_R, 0).
template <class T>
inline Vec3<T> hub_centre(const Model<T>& m) noexcept {
  return {T(0), m.H + m.H_R, T(0)};
}

// Rocker tip C_i = A_i + L (-cos phi, sin phi, 0).
template <class T>
inline Vec3<T> rocker_tip(const Model<T>& m, int i, T cphi, T sphi) noexcept {
  return m.A[i] + m.L * Vec3<T>(-cphi, sphi, T(0));
}

// dC_i/dphi_i and d2C_i/dphi_i^2.
template <class T>
inline Vec3<T> rocker_tip_d1(const Model<T>& m, T cphi, T sphi) noexcept {
  return m.L * Vec3<T>(sphi, cphi, T(0));
}
template <class T>
inline Vec3<T> rocker_tip_d2(const Model<T>& m, T cphi, T sphi) noexcept {
  return m.L * Vec3<T>(cphi, -sphi, T(0));
}

// Radial direction of azimuth psi: e_r = Ry(psi) e_x = (cos psi, 0, -sin psi).
template <class T>
inline Vec3<T> radial(T cpsi, T spsi) noexcept {
  return {cpsi, T(0), -spsi};
}

// Feathering axis of the blade at azimuth psi: Ry(psi) e_z = (sin psi, 0, cos psi).
template <class T>
inline Vec3<T> feathering_axis(T cpsi, T spsi) noexcept {
  return {spsi, T(0), cpsi};
}

// Pitch-horn ball of the blade at azimuth psi with pitch theta:
// E = Q + Ry(psi) Rz(theta) (L_R, 0, 0) = Q + L_R (cos theta e_r + sin theta e_y).
template <class T>
inline Vec3<T> horn_ball(const Model<T>& m, const Vec3<T>& e_r, T cth, T sth) noexcept {
  return hub_centre(m) + m.L_R * (cth * e_r + sth * ey<T>());
}

// Blade frame R_b = Ry(psi) Rz(theta) for the blade whose azimuth is psi
// (blade 1: psi = theta_t, blade 2: psi = theta_t + pi).
template <class T>
inline Mat3<T> blade_rotation(T cpsi, T spsi, T cth, T sth) noexcept {
  Mat3<T> Ry, Rz;
  Ry << cpsi, T(0), spsi, T(0), T(1), T(0), -spsi, T(0), cpsi;
  Rz << cth, -sth, T(0), sth, cth, T(0), T(0), T(0), T(1);
  return Ry * Rz;
}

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

template <class T>
inline bool finite(T v) noexcept {
  return std::isfinite(v);
}

}  // namespace swashplate::geom
