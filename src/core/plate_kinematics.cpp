// The non-rotating side: inverse kinematics, the servo Jacobian and its bias.
#include "swashplate/core/plate_kinematics.hpp"

#include <cmath>

#include "fast_math.hpp"

#include "linalg.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/geometry.hpp"

namespace swashplate {

template <class T>
Vec3<T> plate_omega(const PoseTrig<T>& x, const Vec3<T>& xd) noexcept {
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
  // omega_dot x p + omega x (omega x p) with x_ddot = 0.
  const Vec3<T> w = plate_omega(x, xd);
  return plate_omega_bias(x, xd).cross(p) + w.cross(w.cross(p));
}

template <class T>
void evaluate_loops(const Model<T>& m, const PoseTrig<T>& x, const ServoAngles<T>& phi, PlateLoops<T>& o) noexcept {
  ServoVector<T> c = ServoVector<T>::Zero(), s = ServoVector<T>::Zero();
  for (int i = 0; i < m.servo_count; ++i) fast::sincos(phi[i], s[i], c[i]);
  evaluate_loops(m, x, c, s, o);
}

template <class T>
void evaluate_loops(const Model<T>& m, const PoseTrig<T>& x, const ServoVector<T>& cphi, const ServoVector<T>& sphi,
                    PlateLoops<T>& o) noexcept {
  o.count = m.servo_count;
  o.pose = x;
  o.cphi = cphi;
  o.sphi = sphi;
  o.R = geom::plate_rotation(x);
  o.normal = geom::plate_normal(x);
  o.beta_axis = geom::beta_axis(x);
  const Vec3<T> O = geom::plate_centre(m, x.h);
  o.M.setZero();
  o.delta.setZero();
  for (int i = 0; i < o.count; ++i) {
    const ServoModel<T>& s = m.servo[i];
    const T c = cphi[i], sn = sphi[i];
    o.p[i] = o.R * s.ball;
    o.B[i] = O + o.p[i];
    o.C[i] = geom::arm_ball(s, c, sn);
    o.e[i] = o.B[i] - o.C[i];
    o.dC[i] = geom::arm_ball_d1(s, c, sn);
    o.d2C[i] = geom::arm_ball_d2(s, c, sn);
    // dB/dh = e_y, dB/dalpha = e_z x p, dB/dbeta = u_beta x p.
    o.dB[i].col(0) = geom::ey<T>();
    o.dB[i].col(1) = geom::ez<T>().cross(o.p[i]);
    o.dB[i].col(2) = o.beta_axis.cross(o.p[i]);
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
  for (int i = 0; i < m.servo_count; ++i) {
    const ServoModel<T>& s = m.servo[i];
    // eq. 2.5: (d.u) cos phi + (d.w) sin phi = (|d|^2 + |u|^2 - l^2) / 2, d = B - K.
    const Vec3<T> d = O + R * s.ball - s.centre;
    const T d2 = d.squaredNorm();
    const T a = d.dot(s.u), b = d.dot(s.w);
    const T k = (d2 + s.radius2 - s.rod2) * T(0.5);
    T c, sn;
    if (!(detail::solve_harmonic(a, b, k, s.branch, c, sn) >= T(0)))
      return Status<T>::fail(Error::lower_rod_unreachable, i + 1, detail::circle_mismatch(s.rod, d2, s.radius2, a, b));
    // (c, s) solve the closure with finite a, b, k: finite.
    res.phi[i] = fast::atan2_finite(sn, c);
  }
  out = res;
  return Status<T>::success();
}

template <class T>
Status<T> servo_angles(const Model<T>& m, const PlatePose<T>& x, ServoAngles<T>& out) noexcept {
  if (!all_finite(x)) return Status<T>::fail(Error::non_finite_input, first_non_finite(x));
  return servo_angles(m, fast::trig(x), out);
}

namespace {

// Scaled condition number of the constraint rows M: row i divided by its
// rod length, the angle columns by the plate radius, so every entry is
// dimensionless; Frobenius estimate. Also returns the 3 x n map
// Minv with x_dot = Minv (delta .* phi_dot) (the inverse for 3 servos, the
// least-squares pseudo-inverse for 4).
template <class T>
bool plate_condition(const PlateLoops<T>& L, const Model<T>& m, Eigen::Matrix<T, 3, 4>& Minv, T& cond) noexcept {
  const T r = m.scale_plate;
  Eigen::Matrix<T, 4, 3> S = Eigen::Matrix<T, 4, 3>::Zero();
  for (int i = 0; i < L.count; ++i) S.row(i) = L.M.row(i) / m.servo[i].rod;
  S.col(1) /= r;
  S.col(2) /= r;
  Minv.setZero();
  T cond2;
  if (L.count == 3) {
    const Mat3<T> S3 = S.template topRows<3>();
    Mat3<T> Sinv;
    const bool inv = linalg::inverse3_sq(S3, Sinv, cond2);
    cond = std::sqrt(cond2);
    if (!inv) return false;
    // Minv = diag(1, 1/r, 1/r) Sinv diag(1/l_i)
    for (int i = 0; i < 3; ++i) Minv.col(i) = Sinv.col(i) / m.servo[i].rod;
  } else {
    // Least squares: (S^T S)^-1 S^T, condition of S from that of S^T S.
    const Mat3<T> N = S.transpose() * S;
    Mat3<T> Ninv;
    const bool inv = linalg::inverse3_sq(N, Ninv, cond2);
    cond = std::sqrt(std::sqrt(cond2));
    if (!inv) return false;
    const Eigen::Matrix<T, 3, 4> P = Ninv * S.transpose();
    for (int i = 0; i < L.count; ++i) Minv.col(i) = P.col(i) / m.servo[i].rod;
  }
  Minv.row(1) /= r;
  Minv.row(2) /= r;
  return cond <= Tolerance<T>::condition;
}

// |cos| of the angle between rod i and its arm ball's velocity; at an
// assembled state |e_i| = l_i and |dC_i| = |u_i|, so the scale is constant.
template <class T>
Status<T> check_arms(const PlateLoops<T>& L, const Model<T>& m) noexcept {
  for (int i = 0; i < L.count; ++i) {
    const T scale = m.servo[i].rod * std::sqrt(m.servo[i].radius2);
    if (!(std::abs(L.delta[i]) > Tolerance<T>::tangent * scale))
      return Status<T>::fail(Error::rocker_singular, i + 1, std::abs(L.delta[i]) / scale);
  }
  return Status<T>::success();
}

}  // namespace

template <class T>
Status<T> servo_jacobian(const PlateLoops<T>& L, const Model<T>& m, ServoJacobian<T>& J, T* condition) noexcept {
  const Status<T> st = check_arms(L, m);
  if (!st) return st;
  ServoJacobian<T> res = ServoJacobian<T>::Zero();
  for (int i = 0; i < L.count; ++i) res.row(i) = L.M.row(i) / L.delta[i];
  J = res;
  Eigen::Matrix<T, 3, 4> Minv;
  T cond;
  const bool ok = plate_condition(L, m, Minv, cond);
  if (condition) *condition = cond;
  // J is well defined even at a parallel singularity; the status says it
  // cannot be inverted.
  if (!ok) return Status<T>::fail(Error::plate_singular, 0, cond);
  return Status<T>::success();
}

template <class T>
Status<T> servo_jacobian(const Model<T>& m, const PlatePose<T>& x, const ServoAngles<T>& phi, ServoJacobian<T>& J,
                         T* condition) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!all_finite(x)) return Status<T>::fail(Error::non_finite_input, first_non_finite(x));
  for (int i = 0; i < m.servo_count; ++i)
    if (!std::isfinite(phi[i])) return Status<T>::fail(Error::non_finite_input, 4 + i);
  PlateLoops<T> L;
  evaluate_loops(m, fast::trig(x), phi, L);
  return servo_jacobian(L, m, J, condition);
}

namespace {

// The bias without the checks (the caller has made them).
template <class T>
ServoVector<T> bias_unchecked(const PlateLoops<T>& L, const Vec3<T>& xd) noexcept {
  ServoVector<T> res = ServoVector<T>::Zero();
  for (int i = 0; i < L.count; ++i) {
    // Differentiate |B_i - C_i|^2 = l^2 twice (eq. 2.13):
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
Status<T> servo_bias(const PlateLoops<T>& L, const Model<T>& m, const Vec3<T>& xd, ServoVector<T>& xi) noexcept {
  if (!xd.allFinite()) return Status<T>::fail(Error::non_finite_input, 1);
  const Status<T> st = check_arms(L, m);
  if (!st) return st;
  const ServoVector<T> res = bias_unchecked(L, xd);
  if (!res.allFinite()) return Status<T>::fail(Error::non_finite_result);
  xi = res;
  return Status<T>::success();
}

template <class T>
Status<T> servo_bias(const Model<T>& m, const PlatePose<T>& x, const ServoAngles<T>& phi, const Vec3<T>& xd,
                     ServoVector<T>& xi) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!all_finite(x)) return Status<T>::fail(Error::non_finite_input, first_non_finite(x));
  for (int i = 0; i < m.servo_count; ++i)
    if (!std::isfinite(phi[i])) return Status<T>::fail(Error::non_finite_input, 4 + i);
  if (!xd.allFinite()) return Status<T>::fail(Error::non_finite_input, 4 + m.servo_count);
  PlateLoops<T> L;
  evaluate_loops(m, fast::trig(x), phi, L);
  return servo_bias(L, m, xd, xi);
}

namespace {

// The inverse velocity problem's precondition: no arm tangent to its rod,
// and the constraint rows within the condition bound.
template <class T>
Status<T> invert_constraints(const PlateLoops<T>& L, const Model<T>& m, Eigen::Matrix<T, 3, 4>& Minv) noexcept {
  const Status<T> st = check_arms(L, m);
  if (!st) return st;
  T cond;
  if (!plate_condition(L, m, Minv, cond)) return Status<T>::fail(Error::plate_singular, 0, cond);
  return Status<T>::success();
}

}  // namespace

template <class T>
Status<T> pose_rates(const PlateLoops<T>& L, const Model<T>& m, const ServoVector<T>& phid, Vec3<T>& xd) noexcept {
  if (!phid.allFinite()) return Status<T>::fail(Error::non_finite_input, 1);
  Eigen::Matrix<T, 3, 4> Minv;
  const Status<T> st = invert_constraints(L, m, Minv);
  if (!st) return st;
  const Vec3<T> v = Minv * L.delta.cwiseProduct(phid);
  if (!v.allFinite()) return Status<T>::fail(Error::non_finite_result);
  xd = v;
  return Status<T>::success();
}

template <class T>
Status<T> pose_accelerations(const PlateLoops<T>& L, const Model<T>& m, const ServoVector<T>& phid,
                             const ServoVector<T>& phidd, Vec3<T>& xd, Vec3<T>& xdd,
                             Eigen::Matrix<T, 3, 4>* Minv_out) noexcept {
  if (!phid.allFinite()) return Status<T>::fail(Error::non_finite_input, 1);
  if (!phidd.allFinite()) return Status<T>::fail(Error::non_finite_input, 5);
  Eigen::Matrix<T, 3, 4> Minv;
  const Status<T> st = invert_constraints(L, m, Minv);
  if (!st) return st;
  const Vec3<T> v = Minv * L.delta.cwiseProduct(phid);
  const Vec3<T> a = Minv * L.delta.cwiseProduct(phidd - bias_unchecked(L, v));
  if (!v.allFinite() || !a.allFinite()) return Status<T>::fail(Error::non_finite_result);
  xd = v;
  xdd = a;
  if (Minv_out) *Minv_out = Minv;
  return Status<T>::success();
}

#define SWASHPLATE_INSTANTIATE(T)                                                                                 \
  template Vec3<T> plate_omega(const PoseTrig<T>&, const Vec3<T>&) noexcept;                                      \
  template Vec3<T> plate_omega_bias(const PoseTrig<T>&, const Vec3<T>&) noexcept;                                 \
  template Vec3<T> plate_point_bias(const PoseTrig<T>&, const Vec3<T>&, const Vec3<T>&) noexcept;                 \
  template void evaluate_loops(const Model<T>&, const PoseTrig<T>&, const ServoAngles<T>&, PlateLoops<T>&) noexcept; \
  template void evaluate_loops(const Model<T>&, const PoseTrig<T>&, const ServoVector<T>&, const ServoVector<T>&, \
                               PlateLoops<T>&) noexcept;                                                          \
  template Status<T> servo_angles(const Model<T>&, const PoseTrig<T>&, ServoAngles<T>&) noexcept;                 \
  template Status<T> servo_angles(const Model<T>&, const PlatePose<T>&, ServoAngles<T>&) noexcept;                \
  template Status<T> servo_jacobian(const PlateLoops<T>&, const Model<T>&, ServoJacobian<T>&, T*) noexcept;       \
  template Status<T> servo_jacobian(const Model<T>&, const PlatePose<T>&, const ServoAngles<T>&, ServoJacobian<T>&, \
                                    T*) noexcept;                                                                 \
  template Status<T> servo_bias(const PlateLoops<T>&, const Model<T>&, const Vec3<T>&, ServoVector<T>&) noexcept; \
  template Status<T> servo_bias(const Model<T>&, const PlatePose<T>&, const ServoAngles<T>&, const Vec3<T>&,      \
                                ServoVector<T>&) noexcept;                                                        \
  template Status<T> pose_rates(const PlateLoops<T>&, const Model<T>&, const ServoVector<T>&, Vec3<T>&) noexcept; \
  template Status<T> pose_accelerations(const PlateLoops<T>&, const Model<T>&, const ServoVector<T>&,             \
                                        const ServoVector<T>&, Vec3<T>&, Vec3<T>&, Eigen::Matrix<T, 3, 4>*) noexcept;

SWASHPLATE_INSTANTIATE(double)
SWASHPLATE_INSTANTIATE(float)

}  // namespace swashplate
