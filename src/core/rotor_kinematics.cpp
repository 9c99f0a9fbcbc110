// The rotating side: blade pitch (exact and paper closures), J_R and bias.
#include "swashplate/core/rotor_kinematics.hpp"

#include <cmath>

#include "fast_math.hpp"

#include "linalg.hpp"
#include "rotor_detail.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/tilt.hpp"

namespace swashplate {

namespace {

// The ring's orientation and angular-velocity partials (eq. 3.1-3.3).
// False where the driver ring's frame is undefined (its normal horizontal).
template <class T>
bool place_ring(const Model<T>& m, RotorLoops<T>& L) noexcept {
  const RotorModel<T>& r = m.rotor;
  L.ring_W.col(0).setZero();
  L.ring_yaw = placed_ring_yaw(L.closure, r.ring_yaw);
  if (L.ring_yaw == RingYaw::relative) {
    // R_R = R_NR Ry(theta_t - psi_g) in {G}; omega_R = omega_NR + theta_t_dot n.
    // The frame itself only when the dynamics ask (ring_rotation()).
    L.cT = L.ct * m.guide_c + L.st * m.guide_s;
    L.sT = L.st * m.guide_c - L.ct * m.guide_s;
    L.ring_W.col(1) = geom::ez<T>();
    L.ring_W.col(2) = L.beta_axis;
    L.ring_W.col(3) = L.normal;
    return true;
  }
  // Driver: R_R = Ry(Theta) Rz(a) Rx(b), Theta = theta_t + psi_d - psi_g, with
  // Rz(a) Rx(b) e_y = m = Ry(-Theta) n: b = asin(m_z), a = atan2(-m_x, m_y).
  L.cT = L.ct * r.driver_c - L.st * r.driver_s;
  L.sT = L.st * r.driver_c + L.ct * r.driver_s;
  const Vec3<T> mv = geom::rotate_y(L.normal, L.cT, -L.sT);
  const T cb = std::sqrt(mv[0] * mv[0] + mv[1] * mv[1]);
  if (!(cb > Tolerance<T>::tangent)) return false;
  L.cb = cb;
  L.sb = mv[2];
  L.ca = mv[1] / cb;
  L.sa = -mv[0] / cb;
  L.ring_R = geom::ry(L.cT, L.sT) * geom::rz_rx(L.ca, L.sa, L.cb, L.sb);
  // omega_R = omega_NR + sigma n with sigma = ((theta_t_dot e_y - omega_NR) . v) / cos b,
  // v = Ry(Theta) (-sin a, cos a, 0): the ring spins about the plate's normal.
  const Vec3<T> v = geom::rotate_y(Vec3<T>(-L.sa, L.ca, T(0)), L.cT, L.sT);
  L.ring_W.col(1) = geom::ez<T>() - (v[2] / cb) * L.normal;
  L.ring_W.col(2) = L.beta_axis - (L.beta_axis.dot(v) / cb) * L.normal;
  L.ring_W.col(3) = (v[1] / cb) * L.normal;
  return true;
}

// Place the ring ball D of blade k and its derivatives; fills everything of
// BladeLoop that does not depend on the pitch.
template <class T>
void place_ring_ball(const Model<T>& m, const RotorLoops<T>& L, int k, BladeLoop<T>& b, bool derivatives) noexcept {
  const RotorModel<T>& r = m.rotor;
  const Vec3<T> O = geom::plate_centre(m, L.pose.h);
  b.dD.col(0) = geom::ey<T>();
  if (L.closure == Closure::exact) {
    b.d = L.ring_yaw == RingYaw::relative
              ? Vec3<T>(L.R * geom::rotate_y(r.ring_ball, b.cpsi, b.spsi))
              : Vec3<T>(L.ring_R * r.driver_ball[k]);
    if (derivatives)
      for (int j = 1; j < 4; ++j) b.dD.col(j) = L.ring_W.col(j).cross(b.d);
    b.cphi = b.sphi = T(0);
  } else {
    // eq. 24 of the paper: D = O' + r_R (cos phi_t e_r + sin phi_t e_y) in the blade plane.
    const SlopeDerivatives<T> sd = slope_derivatives(L.pose, b.cpsi, b.spsi);
    b.cphi = sd.cphi;
    b.sphi = sd.sphi;
    const Vec3<T> e_r = geom::radial(b.cpsi, b.spsi);
    const Vec3<T> e_t(-b.spsi, T(0), -b.cpsi);  // e_y x e_r
    const Vec3<T> t = -sd.sphi * e_r + sd.cphi * geom::ey<T>();
    b.d = r.paper_ring * (sd.cphi * e_r + sd.sphi * geom::ey<T>());
    b.dD.col(1) = r.paper_ring * t * sd.grad[0];
    b.dD.col(2) = r.paper_ring * t * sd.grad[1];
    b.dD.col(3) = r.paper_ring * (t * sd.grad[2] + sd.cphi * e_t);
  }
  b.D = O + b.d;
}

// Solve blade k's closure for its pitch and finish the loop (eq. 3.4).
template <class T>
Status<T> solve_pitch(const Model<T>& m, int k, BladeLoop<T>& b, bool derivatives) noexcept {
  const RotorModel<T>& r = m.rotor;
  const Vec3<T> Q = geom::hub_centre(m);
  // In blade k's own frame (turned back by its azimuth) the horn vectors are
  // the model's: one rotation of w instead of three of the horn's.
  const Vec3<T> wb = geom::rotate_y(Vec3<T>(Q - b.D), b.cpsi, -b.spsi) + r.horn_par;
  const T a = wb.dot(r.horn_u), bb = wb.dot(r.horn_w), w2 = wb.squaredNorm();
  const T kk = (r.link2 - w2 - r.horn_radius2) * T(0.5);
  if (!(detail::solve_harmonic(a, bb, kk, r.branch, b.cth, b.sth) >= T(0)))
    return Status<T>::fail(Error::upper_rod_unreachable, k + 1,
                           detail::circle_mismatch(r.link, w2, r.horn_radius2, a, bb));
  if (!derivatives) return Status<T>::success();
  const Vec3<T> rb = r.horn_par + b.cth * r.horn_u + b.sth * r.horn_w;
  b.r = geom::rotate_y(rb, b.cpsi, b.spsi);
  b.E = Q + b.r;
  b.axis = geom::rotate_y(r.axis, b.cpsi, b.spsi);
  b.dE_pitch = geom::rotate_y(Vec3<T>(b.cth * r.horn_w - b.sth * r.horn_u), b.cpsi, b.spsi);
  b.dE_psi = geom::ey<T>().cross(b.r);
  b.e = b.E - b.D;
  b.delta = b.e.dot(b.dE_pitch);
  return Status<T>::success();
}

// |cos| of the angle between the link and the horn ball's velocity.
template <class T>
Status<T> check_blades(const Model<T>& m, const RotorLoops<T>& L) noexcept {
  const T scale = m.rotor.link * std::sqrt(m.rotor.horn_radius2);
  for (int k = 0; k < L.blades; ++k) {
    const BladeLoop<T>& b = L.blade[k];
    if (!(std::abs(b.delta) > Tolerance<T>::tangent * scale))
      return Status<T>::fail(Error::blade_singular, k + 1, std::abs(b.delta) / scale);
  }
  return Status<T>::success();
}

template <class T>
Eigen::Matrix<T, 1, 4> jacobian_row(const BladeLoop<T>& b) noexcept {
  // e . (dE/dth th_dot + dE/dpsi psi_dot - dD/dq q_dot) = 0   (eq. 3.6)
  Eigen::Matrix<T, 1, 4> row = b.e.transpose() * b.dD;
  row[3] -= b.e.dot(b.dE_psi);
  return row / b.delta;
}

}  // namespace

namespace {

template <class T>
Status<T> start_loops(const Model<T>& m, const PoseTrig<T>& x, T ct, T st, Closure c, RotorLoops<T>& L) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (c == Closure::paper && !m.rotor.paper_topology) return Status<T>::fail(Error::closure_unsupported);
  if (c != Closure::exact && c != Closure::paper) return Status<T>::fail(Error::invalid_argument);
  L.closure = c;
  L.blades = m.rotor.blades;
  L.pose = x;
  L.ct = ct;
  L.st = st;
  L.R = geom::plate_rotation(x);
  L.normal = geom::plate_normal(x);
  L.beta_axis = geom::beta_axis(x);
  if (!place_ring(m, L)) return Status<T>::fail(Error::plate_singular);
  return Status<T>::success();
}

}  // namespace

template <class T>
Status<T> detail::blade_loop(const Model<T>& m, const PoseTrig<T>& x, T ct, T st, Closure c, int k,
                             RotorLoops<T>& L) noexcept {
  const Status<T> s0 = start_loops(m, x, ct, st, c, L);
  if (!s0) return s0;
  BladeLoop<T>& b = L.blade[k];
  geom::blade_azimuth(m, k, ct, st, b.cpsi, b.spsi);
  place_ring_ball(m, L, k, b, true);
  return solve_pitch(m, k, b, true);
}

template <class T>
Eigen::Matrix<T, 1, 4> detail::pitch_gradient(const BladeLoop<T>& b) noexcept {
  return jacobian_row(b);
}

template <class T>
Status<T> blade_pitch(const Model<T>& m, const PoseTrig<T>& x, T ct, T st, Closure c, BladePitch<T>& out,
                      RotorLoops<T>* loops) noexcept {
  RotorLoops<T> local;
  RotorLoops<T>& L = loops ? *loops : local;
  const Status<T> s0 = start_loops(m, x, ct, st, c, L);
  if (!s0) return s0;
  BladePitch<T> res;
  for (int k = 0; k < L.blades; ++k) {
    BladeLoop<T>& b = L.blade[k];
    geom::blade_azimuth(m, k, ct, st, b.cpsi, b.spsi);
    // Without `loops` only the pitch is wanted: no derivatives.
    place_ring_ball(m, L, k, b, loops != nullptr);
    const Status<T> s = solve_pitch(m, k, b, loops != nullptr);
    if (!s) return s;
    res[k] = fast::atan2(b.sth, b.cth);
  }
  out = res;
  return Status<T>::success();
}

template <class T>
Status<T> blade_pitch(const Model<T>& m, const PlatePose<T>& x, T azimuth, Closure c, BladePitch<T>& out) noexcept {
  if (!all_finite(x)) return Status<T>::fail(Error::non_finite_input, first_non_finite(x));
  if (!std::isfinite(azimuth)) return Status<T>::fail(Error::non_finite_input, 4);
  const fast::CosSin<T> t = fast::cos_sin(azimuth);
  return blade_pitch(m, fast::trig(x), t.c, t.s, c, out);
}

template <class T>
Status<T> rotor_jacobian(const RotorLoops<T>& L, RotorJacobian<T>& J) noexcept {
  RotorJacobian<T> res = RotorJacobian<T>::Zero();
  for (int k = 0; k < L.blades; ++k) {
    const BladeLoop<T>& b = L.blade[k];
    // |dE/dtheta| |e| scale: a horn tangent to its link has no pitch rate.
    const T scale = b.e.norm() * b.dE_pitch.norm();
    if (!(std::abs(b.delta) > Tolerance<T>::tangent * scale))
      return Status<T>::fail(Error::blade_singular, k + 1, std::abs(b.delta) / scale);
    res.row(k) = jacobian_row(b);
  }
  J = res;
  return Status<T>::success();
}

template <class T>
Status<T> rotor_jacobian(const Model<T>& m, const PlatePose<T>& x, T azimuth, Closure c, RotorJacobian<T>& J) noexcept {
  if (!all_finite(x)) return Status<T>::fail(Error::non_finite_input, first_non_finite(x));
  if (!std::isfinite(azimuth)) return Status<T>::fail(Error::non_finite_input, 4);
  RotorLoops<T> L;
  BladePitch<T> tb;
  const fast::CosSin<T> t = fast::cos_sin(azimuth);
  const Status<T> s = blade_pitch(m, fast::trig(x), t.c, t.s, c, tb, &L);
  if (!s) return s;
  return rotor_jacobian(L, J);
}

template <class T>
Mat3<T> ring_rotation(const RotorLoops<T>& L) noexcept {
  if (L.ring_yaw == RingYaw::relative) return L.R * geom::ry(L.cT, L.sT);
  return L.ring_R;
}

template <class T>
Vec3<T> ring_omega(const RotorLoops<T>& L, const Vec3<T>& xd, T td) noexcept {
  return L.ring_W.col(1) * xd[1] + L.ring_W.col(2) * xd[2] + L.ring_W.col(3) * td;
}

template <class T>
Vec3<T> ring_omega_bias(const RotorLoops<T>& L, const Vec3<T>& xd, T td) noexcept {
  const Vec3<T> wn = plate_omega(L.pose, xd);
  const Vec3<T> wnb = plate_omega_bias(L.pose, xd);
  if (L.ring_yaw == RingYaw::relative) {
    // Relative ring: d/dt (omega_NR + theta_t_dot n) with n_dot = omega_NR x n.
    return wnb + td * wn.cross(L.normal);
  }
  // Driver ring: omega_R = omega_NR + sigma n, sigma = N / cos b,
  // N = (theta_t_dot e_y - omega_NR) . v, v = Ry(Theta) (-sin a, cos a, 0).
  const Vec3<T> ey = geom::ey<T>();
  const Vec3<T> v = geom::rotate_y(Vec3<T>(-L.sa, L.ca, T(0)), L.cT, L.sT);
  const Vec3<T> rel = td * ey - wn;
  const T sigma = rel.dot(v) / L.cb;
  const Vec3<T> wr = wn + sigma * L.normal;
  // (a_dot, b_dot) from nu = Ry(-Theta) (omega_R - theta_t_dot e_y) = a_dot e_z + b_dot Rz(a) e_x.
  const Vec3<T> nu = geom::rotate_y(Vec3<T>(wr - td * ey), L.cT, -L.sT);
  const T ad = nu[2], bd = nu[0] * L.ca + nu[1] * L.sa;
  const Vec3<T> vd = td * ey.cross(v) + geom::rotate_y(Vec3<T>(-ad * L.ca, -ad * L.sa, T(0)), L.cT, L.sT);
  const T cbd = -L.sb * bd;
  const T Nd = -wnb.dot(v) + rel.dot(vd);
  const T sigma_d = Nd / L.cb - sigma * cbd / L.cb;
  return wnb + sigma_d * L.normal + sigma * wn.cross(L.normal);
}

template <class T>
Vec3<T> ring_ball_bias(const Model<T>& m, const RotorLoops<T>& L, int k, const Vec3<T>& xd, T td) noexcept {
  const BladeLoop<T>& b = L.blade[k];
  if (L.closure == Closure::exact) {
    // d is fixed in the ring: d_ddot = omega_dot x d + omega x (omega x d).
    const Vec3<T> w = ring_omega(L, xd, td);
    return ring_omega_bias(L, xd, td).cross(b.d) + w.cross(w.cross(b.d));
  }
  // Paper: m = cos phi e_r + sin phi e_y: m_ddot = phi_ddot t - phi_dot^2 m
  // - 2 sin phi phi_dot e_r_dot + cos phi e_r_ddot (acceleration parts removed).
  const Vec3<T> v(xd[1], xd[2], td);
  const SlopeDerivatives<T> sd = slope_derivatives(L.pose, b.cpsi, b.spsi);
  const T phid = sd.grad.dot(v);
  const T phidd = slope_second_order(L.pose, b.cpsi, b.spsi, v);
  const Vec3<T> e_r = geom::radial(b.cpsi, b.spsi);
  const Vec3<T> e_t(-b.spsi, T(0), -b.cpsi);
  const Vec3<T> t = -b.sphi * e_r + b.cphi * geom::ey<T>();
  const Vec3<T> mv = b.cphi * e_r + b.sphi * geom::ey<T>();
  const Vec3<T> mdd = phidd * t - phid * phid * mv - T(2) * b.sphi * phid * td * e_t - b.cphi * td * td * e_r;
  return m.rotor.paper_ring * mdd;
}

template <class T>
Vec3<T> horn_ball_bias(const BladeLoop<T>& b, T thd, T td) noexcept {
  // r = E - Q is fixed in the grip: omega = theta_t_dot e_y + theta_dot u_k,
  // omega_dot (velocity part) = theta_dot theta_t_dot e_y x u_k.
  const Vec3<T> ey = geom::ey<T>();
  const Vec3<T> w = td * ey + thd * b.axis;
  const Vec3<T> wd = (thd * td) * ey.cross(b.axis);
  return wd.cross(b.r) + w.cross(w.cross(b.r));
}

template <class T>
Status<T> rotor_bias(const Model<T>& m, const RotorLoops<T>& L, const Vec3<T>& xd, T td, BladeVector<T>& xi,
                     const BladeVector<T>* pitch_rate) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  const Status<T> s = check_blades(m, L);
  if (!s) return s;
  Vec4<T> qd;
  qd << xd, td;
  BladeVector<T> res = BladeVector<T>::Zero();
  for (int k = 0; k < L.blades; ++k) {
    // Differentiate |E - D|^2 = l^2 twice (eq. 3.7):
    // delta th_ddot = J_R q_ddot + [e . (D_bias - E_bias) - |e_dot|^2] / delta.
    const BladeLoop<T>& b = L.blade[k];
    const T thd = pitch_rate ? (*pitch_rate)[k] : jacobian_row(b).dot(qd);
    const Vec3<T> ed = b.dE_pitch * thd + b.dE_psi * td - b.dD * qd;
    const Vec3<T> Db = ring_ball_bias(m, L, k, xd, td);
    const Vec3<T> Eb = horn_ball_bias(b, thd, td);
    res[k] = (b.e.dot(Db - Eb) - ed.squaredNorm()) / b.delta;
  }
  if (!res.allFinite()) return Status<T>::fail(Error::non_finite_result);
  xi = res;
  return Status<T>::success();
}

template <class T>
Status<T> rotor_bias(const Model<T>& m, const PlatePose<T>& x, T azimuth, Closure c, const Vec3<T>& xd, T td,
                     BladeVector<T>& xi) noexcept {
  if (!all_finite(x)) return Status<T>::fail(Error::non_finite_input, first_non_finite(x));
  if (!std::isfinite(azimuth)) return Status<T>::fail(Error::non_finite_input, 4);
  if (!xd.allFinite() || !std::isfinite(td)) return Status<T>::fail(Error::non_finite_input, 5);
  RotorLoops<T> L;
  BladePitch<T> tb;
  const fast::CosSin<T> t = fast::cos_sin(azimuth);
  const Status<T> s = blade_pitch(m, fast::trig(x), t.c, t.s, c, tb, &L);
  if (!s) return s;
  return rotor_bias(m, L, xd, td, xi);
}

#define SWASHPLATE_INSTANTIATE(T)                                                                               \
  template Status<T> detail::blade_loop(const Model<T>&, const PoseTrig<T>&, T, T, Closure, int,                \
                                        RotorLoops<T>&) noexcept;                                               \
  template Eigen::Matrix<T, 1, 4> detail::pitch_gradient(const BladeLoop<T>&) noexcept;                         \
  template Status<T> blade_pitch(const Model<T>&, const PoseTrig<T>&, T, T, Closure, BladePitch<T>&,            \
                                 RotorLoops<T>*) noexcept;                                                      \
  template Status<T> blade_pitch(const Model<T>&, const PlatePose<T>&, T, Closure, BladePitch<T>&) noexcept;    \
  template Status<T> rotor_jacobian(const RotorLoops<T>&, RotorJacobian<T>&) noexcept;                          \
  template Status<T> rotor_jacobian(const Model<T>&, const PlatePose<T>&, T, Closure, RotorJacobian<T>&) noexcept; \
  template Mat3<T> ring_rotation(const RotorLoops<T>&) noexcept;                                                \
  template Vec3<T> ring_omega(const RotorLoops<T>&, const Vec3<T>&, T) noexcept;                                \
  template Vec3<T> ring_omega_bias(const RotorLoops<T>&, const Vec3<T>&, T) noexcept;                           \
  template Vec3<T> ring_ball_bias(const Model<T>&, const RotorLoops<T>&, int, const Vec3<T>&, T) noexcept;      \
  template Vec3<T> horn_ball_bias(const BladeLoop<T>&, T, T) noexcept;                                          \
  template Status<T> rotor_bias(const Model<T>&, const RotorLoops<T>&, const Vec3<T>&, T, BladeVector<T>&,      \
                                const BladeVector<T>*) noexcept;                                                \
  template Status<T> rotor_bias(const Model<T>&, const PlatePose<T>&, T, Closure, const Vec3<T>&, T,            \
                                BladeVector<T>&) noexcept;

SWASHPLATE_INSTANTIATE(double)
SWASHPLATE_INSTANTIATE(float)

}  // namespace swashplate
