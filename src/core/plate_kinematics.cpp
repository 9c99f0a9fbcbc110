// NR-SM inverse kinematics, J_NR and the acceleration bias.
#include "swashplate/core/plate_kinematics.hpp"

#include <cmath>

#include "swashplate/core/geometry.hpp"
#include "swashplate/core/constants.hpp"
#include "linalg.hpp"

namespace swashplate {

template <class T>
Vec3<T> plate_omega(const PoseTrig<T>& x, const Vec3<T>& xd) noexcept {
  // MODEL.md: omega_NR = alpha_dot e_z + beta_dot Rz(alpha) e_x.
  return Vec3<T>(xd[2] * x.ca, xd[2] * x.sa, xd[1]);
}

template <class T>
Vec3<T> plate_omega_bias(const PoseTrig<T>& x, const Vec3<T>& xd) noexcept {
  // d/dt (Rz(alpha) e_x) = alpha_dot e_z x Rz(alpha) e_x = alpha_dot (-sin a, cos a, 0).
  const T k = xd[1] * xd[2];
  return Vec3<T>(-k * x.sa, k * x.ca, T(0));
}

template <class T>
Vec3<T> plate_point_bias(const PoseTrig<T>& x, const Vec3<T>& xd, const Vec3<T>& p) noexcept {
  // eq. 48 with x_ddot = 0: omega_dot x p + omega x (omega x p).
  const Vec3<T> w = plate_omega(x, xd);
  return plate_omega_bias(x, xd).cross(p) + w.cross(w.cross(p));
}

template <class T>
void evaluate_loops(const Model<T>& m, const PoseTrig<T>& x, const ServoAngles<T>& phi,
                    NrLoops<T>& o) noexcept {
  Vec3<T> c, s;
  for (int i = 0; i < 3; ++i) c[i] = std::cos(phi[i]), s[i] = std::sin(phi[i]);
  evaluate_loops(m, x, c, s, o);
}

template <class T>
void evaluate_loops(const Model<T>& m, const PoseTrig<T>& x, const Vec3<T>& cphi, const Vec3<T>& sphi,
                    NrLoops<T>& o) noexcept {
  o.pose = x;
  o.cphi = cphi;
  o.sphi = sphi;
  o.r = m.r;
  o.l = m.l_BC;
  o.L = m.L;
  o.R = geom::plate_rotation(x);
  o.n = geom::plate_normal(x);
  o.u_beta = geom::beta_axis(x);
  const Vec3<T> O = geom::plate_centre(m, x.h);
  for (int i = 0; i < 3; ++i) {
    const T c = cphi[i], s = sphi[i];
    o.p[i] = o.R * m.B_plate[i];
    o.B[i] = O + o.p[i];
    o.C[i] = geom::rocker_tip(m, i, c, s);
    o.e[i] = o.B[i] - o.C[i];
    o.dC[i] = geom::rocker_tip_d1(m, c, s);
    o.d2C[i] = geom::rocker_tip_d2(m, c, s);
    // dB/dh = e_y, dB/dalpha = e_z x p, dB/dbeta = u_beta x p (eq. 37).
    o.dB[i].col(0) = geom::ey<T>();
    o.dB[i].col(1) = geom::ez<T>().cross(o.p[i]);
    o.dB[i].col(2) = o.u_beta.cross(o.p[i]);
    o.M.row(i) = o.e[i].transpose() * o.dB[i];
    o.delta[i] = o.e[i].dot(o.dC[i]);
  }
}

template <class T>
Status<T> servo_angles(const Model<T>& m, const PoseTrig<T>& x, ServoAngles<T>& out) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  const Mat3<T> R = geom::plate_rotation(x);
  const Vec3<T> O = geom::plate_centre(m, x.h);
  ServoAngles<T> res;
  for (int i = 0; i < 3; ++i) {
    // |d - L(-cos phi, sin phi, 0)| = l_BC with d = B_i - A_i gives
    // d_x cos phi - d_y sin phi = (l^2 - L^2 - |d|^2) / (2L)   (eq. 10-11).
    const Vec3<T> d = O + R * m.B_plate[i] - m.A[i];
    const T d2 = d.squaredNorm();
    const T k = (m.l_BC * m.l_BC - m.L * m.L - d2) / (T(2) * m.L);
    T c, s;
    // Branch sigma = +1 contains the reference configuration (phi = 0 at x = 0).
    const T disc = geom::solve_harmonic(d[0], -d[1], k, T(1), c, s);
    if (!(disc >= T(0))) {
      const T rho = std::sqrt(d[0] * d[0] + d[1] * d[1]);
      const T mis = geom::rod_mismatch(m.l_BC, d2 + m.L * m.L - T(2) * m.L * rho,
                                       d2 + m.L * m.L + T(2) * m.L * rho);
      return Status<T>::fail(Error::lower_rod_unreachable, i + 1, mis);
    }
    res.phi[i] = std::atan2(s, c);
  }
  out = res;
  return Status<T>::success();
}

template <class T>
Status<T> servo_angles(const Model<T>& m, const PlatePose<T>& x, ServoAngles<T>& out) noexcept {
  if (!all_finite(x)) return Status<T>::fail(Error::non_finite_input, first_non_finite(x));
  return servo_angles(m, geom::trig(x), out);
}

namespace {

// Scaled condition number of M: rows divided by the rod length and the angle
// columns by the plate radius, so every entry is dimensionless; Frobenius
// estimate ||S|| ||S^-1||. Also returns M^-1.
template <class T>
bool plate_condition(const NrLoops<T>& L, Mat3<T>& Minv, T& cond) noexcept {
  const T r = L.r, l = L.l;
  Mat3<T> S = L.M / l;
  S.col(1) /= r;
  S.col(2) /= r;
  Mat3<T> Sinv;
  T cond2;
  const bool inv = linalg::inverse3_sq(S, Sinv, cond2);
  cond = std::sqrt(cond2);
  if (!inv) return false;
  // Minv = diag(1, 1/r, 1/r) Sinv / l
  Minv = Sinv / l;
  Minv.row(1) /= r;
  Minv.row(2) /= r;
  return cond2 <= Tolerance<T>::condition * Tolerance<T>::condition;
}

// |cos| of the angle between rod i and its rocker tip's velocity: at an
// assembled state |e_i| = l_BC and |dC_i| = L, so the scale is a constant.
template <class T>
Status<T> check_rockers(const NrLoops<T>& L) noexcept {
  const T scale = L.l * L.L;
  for (int i = 0; i < 3; ++i) {
    if (!(std::abs(L.delta[i]) > Tolerance<T>::tangent * scale))
      return Status<T>::fail(Error::rocker_singular, i + 1, std::abs(L.delta[i]) / scale);
  }
  return Status<T>::success();
}

}  // namespace

template <class T>
Status<T> nr_jacobian(const NrLoops<T>& L, Mat3<T>& J, T* condition) noexcept {
  const Status<T> st = check_rockers(L);
  if (!st) return st;
  Mat3<T> res;
  for (int i = 0; i < 3; ++i) res.row(i) = L.M.row(i) / L.delta[i];
  J = res;
  Mat3<T> Minv;
  T cond;
  const bool ok = plate_condition(L, Minv, cond);
  if (condition) *condition = cond;
  // J is well defined even at a parallel singularity; the status says it
  // cannot be inverted.
  if (!ok) return Status<T>::fail(Error::plate_singular, 0, cond);
  return Status<T>::success();
}

template <class T>
Status<T> nr_jacobian(const Model<T>& m, const PlatePose<T>& x, const ServoAngles<T>& phi,
                      Mat3<T>& J, T* condition) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!all_finite(x)) return Status<T>::fail(Error::non_finite_input, first_non_finite(x));
  if (!phi.phi.allFinite()) return Status<T>::fail(Error::non_finite_input, 4);
  NrLoops<T> L;
  evaluate_loops(m, geom::trig(x), phi, L);
  return nr_jacobian(L, J, condition);
}

namespace {

// The bias without the checks (the caller has made them).
template <class T>
Vec3<T> bias_unchecked(const NrLoops<T>& L, const Vec3<T>& xd) noexcept {
  Vec3<T> res;
  for (int i = 0; i < 3; ++i) {
    // Differentiate |B_i - C_i|^2 = l^2 twice (eq. 48-49):
    // delta_i phi_ddot_i = e_i . dB_i x_ddot + |e_dot|^2 + e_i . B_bias - e_i . d2C phi_dot^2.
    const T phid = L.M.row(i).dot(xd) / L.delta[i];
    const Vec3<T> ed = L.dB[i] * xd - L.dC[i] * phid;
    const Vec3<T> Bb = plate_point_bias(L.pose, xd, L.p[i]);
    res[i] = (ed.squaredNorm() + L.e[i].dot(Bb) - L.e[i].dot(L.d2C[i]) * phid * phid) / L.delta[i];
  }
  return res;
}

}  // namespace

template <class T>
Status<T> nr_bias(const NrLoops<T>& L, const Vec3<T>& xd, Vec3<T>& xi) noexcept {
  if (!xd.allFinite()) return Status<T>::fail(Error::non_finite_input, 1);
  const Status<T> st = check_rockers(L);
  if (!st) return st;
  const Vec3<T> res = bias_unchecked(L, xd);
  if (!res.allFinite()) return Status<T>::fail(Error::non_finite_result);
  xi = res;
  return Status<T>::success();
}

template <class T>
Status<T> nr_bias(const Model<T>& m, const PlatePose<T>& x, const ServoAngles<T>& phi,
                  const Vec3<T>& xd, Vec3<T>& xi) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!all_finite(x)) return Status<T>::fail(Error::non_finite_input, first_non_finite(x));
  if (!phi.phi.allFinite()) return Status<T>::fail(Error::non_finite_input, 4);
  if (!xd.allFinite()) return Status<T>::fail(Error::non_finite_input, 7);
  NrLoops<T> L;
  evaluate_loops(m, geom::trig(x), phi, L);
  return nr_bias(L, xd, xi);
}

namespace {

// The inverse velocity problem's precondition, shared by pose rates and
// accelerations: no rocker tangent to its rod, and M^-1 within the
// condition bound.
template <class T>
Status<T> invert_constraints(const NrLoops<T>& L, Mat3<T>& Minv) noexcept {
  const Status<T> st = check_rockers(L);
  if (!st) return st;
  T cond;
  if (!plate_condition(L, Minv, cond)) return Status<T>::fail(Error::plate_singular, 0, cond);
  return Status<T>::success();
}

}  // namespace

template <class T>
Status<T> nr_pose_rates(const NrLoops<T>& L, const Vec3<T>& phid, Vec3<T>& xd) noexcept {
  if (!phid.allFinite()) return Status<T>::fail(Error::non_finite_input, 1);
  Mat3<T> Minv;
  const Status<T> st = invert_constraints(L, Minv);
  if (!st) return st;
  const Vec3<T> v = Minv * L.delta.cwiseProduct(phid);
  if (!v.allFinite()) return Status<T>::fail(Error::non_finite_result);
  xd = v;
  return Status<T>::success();
}

template <class T>
Status<T> nr_pose_accelerations(const NrLoops<T>& L, const Vec3<T>& phid, const Vec3<T>& phidd,
                                Vec3<T>& xd, Vec3<T>& xdd, Mat3<T>* Minv_out) noexcept {
  if (!phid.allFinite()) return Status<T>::fail(Error::non_finite_input, 1);
  if (!phidd.allFinite()) return Status<T>::fail(Error::non_finite_input, 4);
  Mat3<T> Minv;
  const Status<T> st = invert_constraints(L, Minv);
  if (!st) return st;
  const Vec3<T> v = Minv * L.delta.cwiseProduct(phid);
  const Vec3<T> a = Minv * L.delta.cwiseProduct(phidd - bias_unchecked(L, v));
  if (!v.allFinite() || !a.allFinite()) return Status<T>::fail(Error::non_finite_result);
  xd = v;
  xdd = a;
  if (Minv_out) *Minv_out = Minv;
  return Status<T>::success();
}

#define SWASHPLATE_INSTANTIATE(T)                                                                  \
  template Vec3<T> plate_omega(const PoseTrig<T>&, const Vec3<T>&) noexcept;                       \
  template Vec3<T> plate_omega_bias(const PoseTrig<T>&, const Vec3<T>&) noexcept;                  \
  template Vec3<T> plate_point_bias(const PoseTrig<T>&, const Vec3<T>&, const Vec3<T>&) noexcept;  \
  template void evaluate_loops(const Model<T>&, const PoseTrig<T>&, const ServoAngles<T>&,         \
                               NrLoops<T>&) noexcept;                                              \
  template void evaluate_loops(const Model<T>&, const PoseTrig<T>&, const Vec3<T>&, const Vec3<T>&, \
                               NrLoops<T>&) noexcept;                                              \
  template Status<T> servo_angles(const Model<T>&, const PoseTrig<T>&, ServoAngles<T>&) noexcept;  \
  template Status<T> servo_angles(const Model<T>&, const PlatePose<T>&, ServoAngles<T>&) noexcept; \
  template Status<T> nr_jacobian(const NrLoops<T>&, Mat3<T>&, T*) noexcept;                        \
  template Status<T> nr_jacobian(const Model<T>&, const PlatePose<T>&, const ServoAngles<T>&,      \
                                 Mat3<T>&, T*) noexcept;                                           \
  template Status<T> nr_bias(const NrLoops<T>&, const Vec3<T>&, Vec3<T>&) noexcept;                \
  template Status<T> nr_bias(const Model<T>&, const PlatePose<T>&, const ServoAngles<T>&,          \
                             const Vec3<T>&, Vec3<T>&) noexcept;                                   \
  template Status<T> nr_pose_rates(const NrLoops<T>&, const Vec3<T>&, Vec3<T>&) noexcept;          \
  template Status<T> nr_pose_accelerations(const NrLoops<T>&, const Vec3<T>&, const Vec3<T>&,      \
                                           Vec3<T>&, Vec3<T>&, Mat3<T>*) noexcept;

SWASHPLATE_INSTANTIATE(double)
SWASHPLATE_INSTANTIATE(float)

}  // namespace swashplate
