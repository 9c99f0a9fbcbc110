// Rotating submodule: blade pitch (exact and paper closures), J_R and bias.
#include "swashplate/core/rotor_kinematics.hpp"

#include <cmath>

#include "linalg.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/tilt.hpp"
#include "swashplate/core/constants.hpp"

namespace swashplate {

namespace {

// Place the ring ball D of the blade at azimuth psi (both variants) and its
// derivatives; fills everything of BladeLoop that does not depend on the pitch.
template <class T>
void place_ring_ball(const Model<T>& m, const RotorLoops<T>& L, T cpsi, T spsi, BladeLoop<T>& b) noexcept {
  b.cpsi = cpsi;
  b.spsi = spsi;
  b.e_r = geom::radial(cpsi, spsi);
  b.e_t = Vec3<T>(-spsi, T(0), -cpsi);  // e_y x e_r
  if (L.variant == Variant::exact) {
    // MODEL.md: D = O' + R_R (r_R, 0, 0) with R_R = R_NR Ry(theta_t) (eq. 23).
    b.m = L.R * b.e_r;
    b.dm.col(0) = geom::ez<T>().cross(b.m);
    b.dm.col(1) = L.u_beta.cross(b.m);
    b.dm.col(2) = L.R * b.e_t;
    b.cphi = b.sphi = T(0);
  } else {
    // eq. 24: x_D = r_R cos phi_t, y_D = r_R sin phi_t + h in the blade plane.
    const SlopeDerivatives<T> sd = slope_derivatives(L.pose, cpsi, spsi);
    b.cphi = sd.cphi;
    b.sphi = sd.sphi;
    b.m = sd.cphi * b.e_r + sd.sphi * geom::ey<T>();
    const Vec3<T> t = -sd.sphi * b.e_r + sd.cphi * geom::ey<T>();
    b.dm.col(0) = t * sd.grad[0];
    b.dm.col(1) = t * sd.grad[1];
    b.dm.col(2) = t * sd.grad[2] + sd.cphi * b.e_t;
  }
  b.D = geom::plate_centre(m, L.pose.h) + m.r_R * b.m;
  b.dD.col(0) = geom::ey<T>();
  b.dD.template rightCols<3>() = m.r_R * b.dm;
}

// Solve the closure for the pitch and finish the loop (eq. 34 and its exact
// counterpart): with w = Q - D, |w + L_R (c e_r + s e_y)|^2 = l_ED^2 reads
// (w.e_r) cos th + (w.e_y) sin th = (l^2 - |w|^2 - L_R^2) / (2 L_R).
template <class T>
Status<T> solve_pitch(const Model<T>& m, int blade, BladeLoop<T>& b) noexcept {
  const Vec3<T> w = geom::hub_centre(m) - b.D;
  const T a = w.dot(b.e_r), bb = w[1], w2 = w.squaredNorm();
  const T k = (m.l_ED * m.l_ED - w2 - m.L_R * m.L_R) / (T(2) * m.L_R);
  // Branch sigma = -1 contains the reference configuration (theta_b = 0 at x = 0).
  if (!(geom::solve_harmonic(a, bb, k, T(-1), b.cth, b.sth) >= T(0))) {
    const T rho = std::sqrt(a * a + bb * bb);
    const T L2 = m.L_R * m.L_R;
    return Status<T>::fail(Error::upper_rod_unreachable, blade + 1,
                           geom::rod_mismatch(m.l_ED, w2 + L2 - T(2) * m.L_R * rho, w2 + L2 + T(2) * m.L_R * rho));
  }
  b.E = geom::horn_ball(m, b.e_r, b.cth, b.sth);
  b.dE_pitch = m.L_R * (-b.sth * b.e_r + b.cth * geom::ey<T>());
  b.dE_psi = m.L_R * b.cth * b.e_t;
  b.e = b.E - b.D;
  b.delta = b.e.dot(b.dE_pitch);
  return Status<T>::success();
}

// |cos| of the angle between the upper rod and the horn tip's velocity.
template <class T>
Status<T> check_blades(const RotorLoops<T>& L) noexcept {
  for (int i = 0; i < 2; ++i) {
    const BladeLoop<T>& b = L.blade[i];
    // |dE/dtheta_b| = L_R exactly; |e| = l_ED in the exact closure (the
    // paper's planar D sits at that distance too).
    const T scale = b.e.norm() * b.dE_pitch.norm();
    if (!(std::abs(b.delta) > Tolerance<T>::tangent * scale))
      return Status<T>::fail(Error::blade_singular, i + 1, std::abs(b.delta) / scale);
  }
  return Status<T>::success();
}

template <class T>
Eigen::Matrix<T, 1, 4> jacobian_row(const BladeLoop<T>& b) noexcept {
  // e . (dE/dth th_dot + dE/dpsi psi_dot - dD/dq q_dot) = 0   (eq. 42-44)
  Eigen::Matrix<T, 1, 4> row = b.e.transpose() * b.dD;
  row[3] -= b.e.dot(b.dE_psi);
  return row / b.delta;
}

}  // namespace

template <class T>
Status<T> blade_pitch(const Model<T>& m, const PoseTrig<T>& x, T ct, T st, Variant v,
                      BladePitch<T>& out, RotorLoops<T>* loops) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  RotorLoops<T> local;
  RotorLoops<T>& L = loops ? *loops : local;
  L.variant = v;
  L.pose = x;
  L.R = geom::plate_rotation(x);
  L.n = geom::plate_normal(x);
  L.u_beta = geom::beta_axis(x);
  // Blade 2 sits at azimuth theta_t + pi (eq. 35).
  const T cps[2] = {ct, -ct}, sps[2] = {st, -st};
  for (int i = 0; i < 2; ++i) {
    place_ring_ball(m, L, cps[i], sps[i], L.blade[i]);
    const Status<T> s = solve_pitch(m, i, L.blade[i]);
    if (!s) return s;
  }
  out.b1 = std::atan2(L.blade[0].sth, L.blade[0].cth);
  out.b2 = std::atan2(L.blade[1].sth, L.blade[1].cth);
  return Status<T>::success();
}

template <class T>
Status<T> blade_pitch(const Model<T>& m, const PlatePose<T>& x, T azimuth, Variant v,
                      BladePitch<T>& out) noexcept {
  if (!all_finite(x)) return Status<T>::fail(Error::non_finite_input, first_non_finite(x));
  if (!std::isfinite(azimuth)) return Status<T>::fail(Error::non_finite_input, 4);
  return blade_pitch(m, geom::trig(x), std::cos(azimuth), std::sin(azimuth), v, out);
}

template <class T>
Status<T> rotor_jacobian(const RotorLoops<T>& L, Mat24<T>& J) noexcept {
  const Status<T> s = check_blades(L);
  if (!s) return s;
  J.row(0) = jacobian_row(L.blade[0]);
  J.row(1) = jacobian_row(L.blade[1]);
  return Status<T>::success();
}

template <class T>
Status<T> rotor_jacobian(const Model<T>& m, const PlatePose<T>& x, T azimuth, Variant v,
                         Mat24<T>& J) noexcept {
  if (!all_finite(x)) return Status<T>::fail(Error::non_finite_input, first_non_finite(x));
  if (!std::isfinite(azimuth)) return Status<T>::fail(Error::non_finite_input, 4);
  RotorLoops<T> L;
  BladePitch<T> tb;
  const Status<T> s = blade_pitch(m, geom::trig(x), std::cos(azimuth), std::sin(azimuth), v, tb, &L);
  if (!s) return s;
  return rotor_jacobian(L, J);
}

template <class T>
Vec3<T> ring_ball_bias(const Model<T>& m, const RotorLoops<T>& L, int i, const Vec3<T>& xd,
                       T psid) noexcept {
  const BladeLoop<T>& b = L.blade[i];
  Vec3<T> mdd;
  if (L.variant == Variant::exact) {
    // m is fixed in the ring: m_ddot = omega_R_dot x m + omega_R x (omega_R x m)
    // with omega_R = omega_NR + psi_dot n (MODEL.md) and n_dot = omega_NR x n.
    const Vec3<T> wn = plate_omega(L.pose, xd);
    const Vec3<T> wr = wn + psid * L.n;
    const Vec3<T> wrd = plate_omega_bias(L.pose, xd) + psid * wn.cross(L.n);
    mdd = wrd.cross(b.m) + wr.cross(wr.cross(b.m));
  } else {
    // m = cos phi e_r + sin phi e_y: m_ddot = phi_ddot t - phi_dot^2 m
    // - 2 sin phi phi_dot e_r_dot + cos phi e_r_ddot (acceleration parts removed).
    const Vec3<T> v(xd[1], xd[2], psid);
    const SlopeDerivatives<T> sd = slope_derivatives(L.pose, b.cpsi, b.spsi);
    const T phid = sd.grad.dot(v);
    const T phidd = slope_second_order(L.pose, b.cpsi, b.spsi, v);
    const Vec3<T> t = -b.sphi * b.e_r + b.cphi * geom::ey<T>();
    mdd = phidd * t - phid * phid * b.m - T(2) * b.sphi * phid * psid * b.e_t -
          b.cphi * psid * psid * b.e_r;
  }
  return m.r_R * mdd;
}

template <class T>
Vec3<T> horn_ball_bias(const Model<T>& m, const BladeLoop<T>& b, T thd, T psid) noexcept {
  // E - Q = L_R (cos th e_r + sin th e_y): the same form as the planar D.
  const Vec3<T> mE = b.cth * b.e_r + b.sth * geom::ey<T>();
  return m.L_R * (-thd * thd * mE - T(2) * b.sth * thd * psid * b.e_t - b.cth * psid * psid * b.e_r);
}

template <class T>
Status<T> rotor_bias(const Model<T>& m, const RotorLoops<T>& L, const Vec3<T>& xd, T psid,
                     Vec2<T>& xi, const Vec2<T>* pitch_rate) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  const Status<T> s = check_blades(L);
  if (!s) return s;
  Vec4<T> qd;
  qd << xd, psid;
  Vec2<T> res;
  for (int i = 0; i < 2; ++i) {
    // Differentiate |E - D|^2 = l^2 twice (eq. 51-52):
    // delta th_ddot = J_R q_ddot + [e . (D_bias - E_bias) - |e_dot|^2] / delta.
    const BladeLoop<T>& b = L.blade[i];
    const T thd = pitch_rate ? (*pitch_rate)[i] : jacobian_row(b).dot(qd);
    const Vec3<T> ed = b.dE_pitch * thd + b.dE_psi * psid - b.dD * qd;
    const Vec3<T> Db = ring_ball_bias(m, L, i, xd, psid);
    const Vec3<T> Eb = horn_ball_bias(m, b, thd, psid);
    res[i] = (b.e.dot(Db - Eb) - ed.squaredNorm()) / b.delta;
  }
  if (!res.allFinite()) return Status<T>::fail(Error::non_finite_result);
  xi = res;
  return Status<T>::success();
}

template <class T>
Status<T> rotor_bias(const Model<T>& m, const PlatePose<T>& x, T azimuth, Variant v,
                     const Vec3<T>& xd, T psid, Vec2<T>& xi) noexcept {
  if (!all_finite(x)) return Status<T>::fail(Error::non_finite_input, first_non_finite(x));
  if (!std::isfinite(azimuth)) return Status<T>::fail(Error::non_finite_input, 4);
  if (!xd.allFinite() || !std::isfinite(psid)) return Status<T>::fail(Error::non_finite_input, 5);
  RotorLoops<T> L;
  BladePitch<T> tb;
  const Status<T> s = blade_pitch(m, geom::trig(x), std::cos(azimuth), std::sin(azimuth), v, tb, &L);
  if (!s) return s;
  return rotor_bias(m, L, xd, psid, xi);
}

#define SWASHPLATE_INSTANTIATE(T)                                                                    \
  template Status<T> blade_pitch(const Model<T>&, const PoseTrig<T>&, T, T, Variant, BladePitch<T>&, \
                                 RotorLoops<T>*) noexcept;                                           \
  template Status<T> blade_pitch(const Model<T>&, const PlatePose<T>&, T, Variant, BladePitch<T>&) noexcept; \
  template Status<T> rotor_jacobian(const RotorLoops<T>&, Mat24<T>&) noexcept;                       \
  template Status<T> rotor_jacobian(const Model<T>&, const PlatePose<T>&, T, Variant, Mat24<T>&) noexcept; \
  template Vec3<T> ring_ball_bias(const Model<T>&, const RotorLoops<T>&, int, const Vec3<T>&, T) noexcept; \
  template Vec3<T> horn_ball_bias(const Model<T>&, const BladeLoop<T>&, T, T) noexcept;              \
  template Status<T> rotor_bias(const Model<T>&, const RotorLoops<T>&, const Vec3<T>&, T, Vec2<T>&,      \
                                const Vec2<T>*) noexcept;                                              \
  template Status<T> rotor_bias(const Model<T>&, const PlatePose<T>&, T, Variant, const Vec3<T>&, T, Vec2<T>&) noexcept;

SWASHPLATE_INSTANTIATE(double)
SWASHPLATE_INSTANTIATE(float)

}  // namespace swashplate
