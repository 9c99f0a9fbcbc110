// Direct kinematics: tracking Newton, continuation, and the mode-jump check.
#include "swashplate/core/direct_kinematics.hpp"

#include <algorithm>
#include <cmath>

#include "fast_math.hpp"
#include <limits>

#include "linalg.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/geometry.hpp"

namespace swashplate {

namespace {

template <class T>
void arm_balls(const Model<T>& m, const ServoVector<T>& c, const ServoVector<T>& s, Vec3<T> C[kMaxServos]) noexcept {
  for (int i = 0; i < m.servo_count; ++i) C[i] = geom::arm_ball(m.servo[i], c[i], s[i]);
}

template <class T>
void arm_balls(const Model<T>& m, const ServoAngles<T>& phi, Vec3<T> C[kMaxServos]) noexcept {
  for (int i = 0; i < m.servo_count; ++i) {
    const fast::CosSin<T> p = fast::cos_sin(phi[i]);
    C[i] = geom::arm_ball(m.servo[i], p.c, p.s);
  }
}

// Residuals r_i = (|e_i|^2 - l_i^2) / (2 l_i) (about |e_i| - l_i) and the rows
// e_i . dB_i/dx at x.
template <class T>
void closure(const Model<T>& m, const PoseTrig<T>& x, const Vec3<T> C[kMaxServos], ServoVector<T>& r,
             ServoVector<T>& len, Eigen::Matrix<T, 4, 3>& M) noexcept {
  const Mat3<T> R = geom::plate_rotation(x);
  const Vec3<T> O = geom::plate_centre(m, x.h);
  const Vec3<T> ub = geom::beta_axis(x);
  for (int i = 0; i < m.servo_count; ++i) {
    const ServoModel<T>& s = m.servo[i];
    const Vec3<T> p = R * s.ball;
    const Vec3<T> e = O + p - C[i];
    const T e2 = e.squaredNorm();
    r[i] = (e2 - s.rod2) / (T(2) * s.rod);
    len[i] = e2;
    M(i, 0) = e[1];
    M(i, 1) = e.dot(geom::ez<T>().cross(p));
    M(i, 2) = e.dot(ub.cross(p));
  }
}

// Rotate (c, s) = (cos a, sin a) to the angle a + d. Newton's late steps are
// tiny, so a short Taylor series replaces sincos: for |d| < 1e-2 the omitted
// terms are below d^7/5040 < 2e-18 (double); float keeps the series to d^3
// and d^4, omitting less than d^5/120 < 1e-12. Larger steps recompute from
// the angle.
template <class T>
inline bool rotate_small(T& c, T& s, T d) noexcept {
  if (!(std::abs(d) < T(1e-2))) return false;
  const T d2 = d * d;
  T sd, cd;
  if constexpr (sizeof(T) >= 8) {
    sd = d * (T(1) - d2 / T(6) * (T(1) - d2 / T(20)));
    cd = T(1) - d2 / T(2) * (T(1) - d2 / T(12) * (T(1) - d2 / T(30)));
  } else {
    sd = d * (T(1) - d2 * T(1.0 / 6.0));
    cd = T(1) - d2 * (T(0.5) - d2 * T(1.0 / 24.0));
  }
  const T c2 = c * cd - s * sd;
  s = s * cd + c * sd;
  c = c2;
  return true;
}

// Step size below which the iterate is accepted without another residual
// evaluation: Newton converges quadratically, so the error after such a step
// is of order (step)^2 ~ 1e-18 rad (double) / 1e-8 rad (float).
template <class T>
constexpr T accept_step() noexcept {
  return sizeof(T) >= 8 ? T(1e-9) : T(1e-4);
}

// Newton (3 servos: the closures are square) or Gauss-Newton on |e_i| - l_i
// (4 servos: least squares).
template <class T>
Status<T> newton(const Model<T>& m, const Vec3<T> C[kMaxServos], PlatePose<T>& x, int max_it, int* its,
                 PoseTrig<T>* trig_out = nullptr) noexcept {
  const T l = m.scale_rod;
  const T tol = Tolerance<T>::newton * T(2) * l;
  const bool square = m.servo_count == 3;
  ServoVector<T> r = ServoVector<T>::Zero(), e2 = ServoVector<T>::Zero();
  // Rows i < n are written by closure before any is read (3 servos: rows 0-2).
  Eigen::Matrix<T, 4, 3> M;
  Mat3<T> Minv;
  T cond = 0;
  // Angles far from (-pi, pi] lose the steps of the iteration to rounding
  // (alpha - d == alpha) while their sines and cosines still turn: keep them
  // near the range, the trigonometry recomputed when one is wrapped.
  auto wrap_far = [](PlatePose<T>& p) noexcept {
    constexpr T far = T(64);
    bool wrapped = false;
    if (std::abs(p.alpha) > far) p.alpha = detail::wrap_angle(p.alpha), wrapped = true;
    if (std::abs(p.beta) > far) p.beta = detail::wrap_angle(p.beta), wrapped = true;
    return wrapped;
  };
  wrap_far(x);
  PoseTrig<T> t = fast::trig(x);
  for (int k = 0; k <= max_it; ++k) {
    closure(m, t, C, r, e2, M);
    const T res = r.cwiseAbs().maxCoeff();
    if (!(res == res)) return Status<T>::fail(Error::not_converged, 0, std::numeric_limits<T>::max());
    if (square && res <= tol) {
      if (its) *its = k;
      if (trig_out) *trig_out = t;
      return Status<T>::success();
    }
    if (k == max_it) break;
    Vec3<T> dx;
    if (square) {
      // Row i of M is half the gradient of |e_i|^2, i.e. l_i times the gradient of r_i.
      const Mat3<T> M3 = M.template topRows<3>();
      if (!linalg::inverse3(M3, Minv, cond)) return Status<T>::fail(Error::plate_singular, 0, cond);
      Vec3<T> rl;
      for (int i = 0; i < 3; ++i) rl[i] = r[i] * m.servo[i].rod;
      dx = Minv * rl;
    } else {
      // Gauss-Newton on rho_i = |e_i| - l_i, d rho_i / dx = M_i / |e_i|.
      Eigen::Matrix<T, 4, 3> J = Eigen::Matrix<T, 4, 3>::Zero();
      ServoVector<T> rho = ServoVector<T>::Zero();
      for (int i = 0; i < m.servo_count; ++i) {
        const T len = std::sqrt(e2[i]);
        J.row(i) = M.row(i) / len;
        rho[i] = len - m.servo[i].rod;
      }
      Mat3<T> N = J.transpose() * J;
      if (!linalg::inverse3(N, Minv, cond)) return Status<T>::fail(Error::plate_singular, 0, cond);
      dx = Minv * (J.transpose() * rho);
    }
    x.h -= dx[0];
    x.alpha -= dx[1];
    x.beta -= dx[2];
    t.h = x.h;
    const bool wrapped = wrap_far(x);
    // Both rotations run (each updates its pair) before the test.
    const bool rotated_a = rotate_small(t.ca, t.sa, -dx[1]);
    const bool rotated_b = rotate_small(t.cb, t.sb, -dx[2]);
    if (wrapped || !rotated_a || !rotated_b) t = fast::trig(x);
    const T step = std::max(std::abs(dx[0]) / l, std::max(std::abs(dx[1]), std::abs(dx[2])));
    if (step < accept_step<T>() && (!square || res < T(1e3) * accept_step<T>() * l)) {
      if (its) *its = k + 1;
      if (trig_out) *trig_out = t;
      return Status<T>::success();
    }
  }
  return Status<T>::fail(Error::not_converged, 0, r.cwiseAbs().maxCoeff());
}

template <class T>
bool servos_finite(const Model<T>& m, const ServoAngles<T>& phi) noexcept {
  for (int i = 0; i < m.servo_count; ++i)
    if (!std::isfinite(phi[i])) return false;
  return true;
}

// A pose change no continuation step of at most kContinuationStep per servo
// makes on the working mode: beyond it the Newton landed in another mode.
template <class T>
T jump(const Model<T>& m, const PlatePose<T>& a, const PlatePose<T>& b) noexcept {
  return std::max(std::abs(a.h - b.h) / m.scale_rod,
                  std::max(std::abs(detail::wrap_angle(a.alpha - b.alpha)), std::abs(detail::wrap_angle(a.beta - b.beta))));
}
template <class T>
constexpr T kJumpLimit = T(0.3);

// Continuation from (phi0, x0) to phi in equal sub-steps.
template <class T>
Status<T> continuation(const Model<T>& m, const ServoAngles<T>& phi0, PlatePose<T> x, const ServoAngles<T>& phi,
                       PlatePose<T>& out, const PlatePose<T>* guess, T* worst_jump) noexcept {
  T span = 0;
  for (int i = 0; i < m.servo_count; ++i) span = std::max(span, std::abs(phi[i] - phi0[i]));
  // Clamp before converting: span / step may exceed int.
  const int steps = int(std::min(T(400), std::max(T(1), std::ceil(span / kContinuationStep<T>))));
  Vec3<T> C[kMaxServos];
  for (int k = 1; k <= steps; ++k) {
    ServoAngles<T> pk;
    const T f = T(k) / T(steps);
    for (int i = 0; i < m.servo_count; ++i) pk[i] = phi0[i] + f * (phi[i] - phi0[i]);
    arm_balls(m, pk, C);
    const PlatePose<T> before = x;
    if (k == 1 && guess) x = *guess;
    Status<T> s = newton(m, C, x, 20, nullptr);
    if (s && jump(m, x, before) > kJumpLimit<T> && k == 1 && guess) {
      // The guess led into another mode: the step again from the last pose.
      x = before;
      s = newton(m, C, x, 20, nullptr);
    }
    if (!s) return s;
    const T j = jump(m, x, before);
    if (worst_jump) *worst_jump = std::max(*worst_jump, j);
    if (j > kJumpLimit<T>) return Status<T>::fail(Error::mode_lost, 0, j);
  }
  out = x;
  return Status<T>::success();
}

}  // namespace

template <class T>
ServoVector<T> closure_residual(const Model<T>& m, const PlatePose<T>& x, const ServoAngles<T>& phi) noexcept {
  Vec3<T> C[kMaxServos];
  arm_balls(m, phi, C);
  const Mat3<T> R = geom::plate_rotation(fast::trig(x));
  const Vec3<T> O = geom::plate_centre(m, x.h);
  ServoVector<T> r = ServoVector<T>::Zero();
  for (int i = 0; i < m.servo_count; ++i) r[i] = (O + R * m.servo[i].ball - C[i]).norm() - m.servo[i].rod;
  return r;
}

template <class T>
T binding(const Model<T>& m, const PlatePose<T>& x, const ServoAngles<T>& phi) noexcept {
  return closure_residual(m, x, phi).cwiseAbs().maxCoeff();
}

template <class T>
Status<T> track_pose(const Model<T>& m, const ServoAngles<T>& phi, const PlatePose<T>& seed, PlatePose<T>& out,
                     int max_it, int* its) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!servos_finite(m, phi)) return Status<T>::fail(Error::non_finite_input, 1);
  if (!all_finite(seed)) return Status<T>::fail(Error::non_finite_input, 1 + m.servo_count);
  Vec3<T> C[kMaxServos];
  arm_balls(m, phi, C);
  PlatePose<T> x = seed;
  const Status<T> s = newton(m, C, x, max_it, its);
  if (s) out = x;
  return s;
}

template <class T>
Status<T> track_pose(const Model<T>& m, const ServoVector<T>& cphi, const ServoVector<T>& sphi,
                     const PlatePose<T>& seed, PlatePose<T>& out, PoseTrig<T>& trig, int max_it) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!cphi.allFinite() || !sphi.allFinite()) return Status<T>::fail(Error::non_finite_input, 1);
  if (!all_finite(seed)) return Status<T>::fail(Error::non_finite_input, 1 + m.servo_count);
  Vec3<T> C[kMaxServos];
  arm_balls(m, cphi, sphi, C);
  PlatePose<T> x = seed;
  PoseTrig<T> t;
  const Status<T> s = newton(m, C, x, max_it, nullptr, &t);
  if (s) out = x, trig = t;
  return s;
}

template <class T>
Status<T> direct_kinematics(const Model<T>& m, const ServoAngles<T>& phi, PlatePose<T>& out) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!servos_finite(m, phi)) return Status<T>::fail(Error::non_finite_input, 1);
  PlatePose<T> x;
  const Status<T> s = continuation<T>(m, m.phi_ref, PlatePose<T>{}, phi, x, nullptr, nullptr);
  if (!s) return s;
  x.alpha = detail::wrap_angle(x.alpha);
  x.beta = detail::wrap_angle(x.beta);
  out = x;
  return Status<T>::success();
}

template <class T>
Status<T> follow_pose(const Model<T>& m, const ServoAngles<T>& phi_prev, const PlatePose<T>& x_prev,
                      const ServoAngles<T>& phi, PlatePose<T>& out, const PlatePose<T>* guess) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!servos_finite(m, phi)) return Status<T>::fail(Error::non_finite_input, 1);
  if (!servos_finite(m, phi_prev) || !all_finite(x_prev)) return Status<T>::fail(Error::non_finite_input, 1 + m.servo_count);
  const PlatePose<T>* g = guess && all_finite(*guess) ? guess : nullptr;
  PlatePose<T> x;
  T worst = 0;
  Status<T> s = continuation(m, phi_prev, x_prev, phi, x, g, &worst);
  if (!s) {
    // Lost on the way from the previous sample: the working mode by
    // definition, continuation from the reference.
    const Status<T> d = direct_kinematics(m, phi, x);
    if (!d) return s.error == Error::mode_lost ? s : d;
  }
  x.alpha = detail::wrap_angle(x.alpha);
  x.beta = detail::wrap_angle(x.beta);
  out = x;
  return Status<T>::success();
}

#define SWASHPLATE_INSTANTIATE(T)                                                                              \
  template ServoVector<T> closure_residual(const Model<T>&, const PlatePose<T>&, const ServoAngles<T>&) noexcept; \
  template T binding(const Model<T>&, const PlatePose<T>&, const ServoAngles<T>&) noexcept;                    \
  template Status<T> track_pose(const Model<T>&, const ServoAngles<T>&, const PlatePose<T>&, PlatePose<T>&, int, \
                                int*) noexcept;                                                                \
  template Status<T> track_pose(const Model<T>&, const ServoVector<T>&, const ServoVector<T>&,                 \
                                const PlatePose<T>&, PlatePose<T>&, PoseTrig<T>&, int) noexcept;               \
  template Status<T> direct_kinematics(const Model<T>&, const ServoAngles<T>&, PlatePose<T>&) noexcept;        \
  template Status<T> follow_pose(const Model<T>&, const ServoAngles<T>&, const PlatePose<T>&,                  \
                                 const ServoAngles<T>&, PlatePose<T>&, const PlatePose<T>*) noexcept;

SWASHPLATE_INSTANTIATE(double)
SWASHPLATE_INSTANTIATE(float)

}  // namespace swashplate
