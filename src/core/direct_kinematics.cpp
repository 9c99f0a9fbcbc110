// NR-SM direct kinematics: tracking Newton and continuation from the reference.
#include "swashplate/core/direct_kinematics.hpp"

#include <algorithm>
#include <cmath>

#include "linalg.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/constants.hpp"

namespace swashplate {

namespace {

// Residuals r_i = (|e_i|^2 - l^2) / (2l) and M (rows e_i . dB_i/dx) at x.
template <class T>
void closure(const Model<T>& m, const PoseTrig<T>& x, const Vec3<T> C[3], Vec3<T>& r, Mat3<T>& M) noexcept {
  const Mat3<T> R = geom::plate_rotation(x);
  const Vec3<T> O = geom::plate_centre(m, x.h);
  const Vec3<T> ub = geom::beta_axis(x);
  const T inv2l = T(1) / (T(2) * m.l_BC);
  for (int i = 0; i < 3; ++i) {
    const Vec3<T> p = R * m.B_plate[i];
    const Vec3<T> e = O + p - C[i];
    r[i] = (e.squaredNorm() - m.l_BC * m.l_BC) * inv2l;
    M(i, 0) = e[1];
    M(i, 1) = e.dot(geom::ez<T>().cross(p));
    M(i, 2) = e.dot(ub.cross(p));
  }
}

template <class T>
void rocker_tips(const Model<T>& m, const ServoAngles<T>& phi, Vec3<T> C[3]) noexcept {
  for (int i = 0; i < 3; ++i) C[i] = geom::rocker_tip(m, i, std::cos(phi[i]), std::sin(phi[i]));
}

// Rotate (c, s) = (cos a, sin a) to the angle a + d. Newton's late steps are
// tiny, so a short Taylor series replaces sincos: for |d| < 1e-2 the omitted
// terms are below d^7/5040 < 2e-18. Larger steps recompute from the angle.
template <class T>
inline bool rotate_small(T& c, T& s, T d) noexcept {
  if (!(std::abs(d) < T(1e-2))) return false;
  const T d2 = d * d;
  const T sd = d * (T(1) - d2 / T(6) * (T(1) - d2 / T(20)));
  const T cd = T(1) - d2 / T(2) * (T(1) - d2 / T(12) * (T(1) - d2 / T(30)));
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

template <class T>
Status<T> newton(const Model<T>& m, const Vec3<T> C[3], PlatePose<T>& x, int max_it, int* its,
                 PoseTrig<T>* trig_out = nullptr) noexcept {
  const T tol = Tolerance<T>::newton * T(2) * m.l_BC;
  Vec3<T> r = Vec3<T>::Zero();
  Mat3<T> M, Minv;
  T cond = 0;
  PoseTrig<T> t = geom::trig(x);
  for (int k = 0; k <= max_it; ++k) {
    closure(m, t, C, r, M);
    const T res = r.cwiseAbs().maxCoeff();
    if (!(res == res)) return Status<T>::fail(Error::not_converged, 0, std::numeric_limits<T>::max());
    if (res <= tol) {
      if (its) *its = k;
      if (trig_out) *trig_out = t;
      return Status<T>::success();
    }
    if (k == max_it) return Status<T>::fail(Error::not_converged, 0, res);
    // Row i of M is half the gradient of |e_i|^2, i.e. l times the gradient of r_i.
    if (!linalg::inverse3(M, Minv, cond)) return Status<T>::fail(Error::plate_singular, 0, cond);
    const Vec3<T> dx = Minv * (r * m.l_BC);
    x.h -= dx[0];
    x.alpha -= dx[1];
    x.beta -= dx[2];
    t.h = x.h;
    if (!rotate_small(t.ca, t.sa, -dx[1]) | !rotate_small(t.cb, t.sb, -dx[2])) t = geom::trig(x);
    const T step = std::max(std::abs(dx[0]) / m.l_BC, std::max(std::abs(dx[1]), std::abs(dx[2])));
    if (step < accept_step<T>() && res < T(1e3) * accept_step<T>() * m.l_BC) {
      if (its) *its = k + 1;
      if (trig_out) *trig_out = t;
      return Status<T>::success();
    }
  }
  return Status<T>::fail(Error::not_converged, 0, r.cwiseAbs().maxCoeff());
}

}  // namespace

template <class T>
Vec3<T> closure_residual(const Model<T>& m, const PlatePose<T>& x, const ServoAngles<T>& phi) noexcept {
  Vec3<T> C[3], r = Vec3<T>::Zero();
  Mat3<T> M;
  rocker_tips(m, phi, C);
  closure(m, geom::trig(x), C, r, M);
  return r;
}

template <class T>
Status<T> track_pose(const Model<T>& m, const ServoAngles<T>& phi, const PlatePose<T>& seed,
                     PlatePose<T>& out, int max_it, int* its) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!phi.phi.allFinite()) return Status<T>::fail(Error::non_finite_input, 1);
  if (!all_finite(seed)) return Status<T>::fail(Error::non_finite_input, 4);
  Vec3<T> C[3];
  rocker_tips(m, phi, C);
  PlatePose<T> x = seed;
  const Status<T> s = newton(m, C, x, max_it, its);
  if (s) out = x;
  return s;
}

template <class T>
Status<T> track_pose(const Model<T>& m, const Vec3<T>& cphi, const Vec3<T>& sphi, const PlatePose<T>& seed,
                     PlatePose<T>& out, PoseTrig<T>& trig, int max_it) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!cphi.allFinite() || !sphi.allFinite()) return Status<T>::fail(Error::non_finite_input, 1);
  if (!all_finite(seed)) return Status<T>::fail(Error::non_finite_input, 4);
  Vec3<T> C[3];
  for (int i = 0; i < 3; ++i) C[i] = geom::rocker_tip(m, i, cphi[i], sphi[i]);
  PlatePose<T> x = seed;
  PoseTrig<T> t;
  const Status<T> s = newton(m, C, x, max_it, nullptr, &t);
  if (s) out = x, trig = t;
  return s;
}

template <class T>
Status<T> direct_kinematics(const Model<T>& m, const ServoAngles<T>& phi, PlatePose<T>& out) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!phi.phi.allFinite()) return Status<T>::fail(Error::non_finite_input, 1);
  // Continuation phi(s) = s phi, s = 0..1, from the reference pose x = 0. Steps
  // of at most 0.05 rad per servo keep every Newton start inside its basin.
  const T span = phi.phi.cwiseAbs().maxCoeff();
  const int steps = int(std::min(T(200), std::max(T(1), std::ceil(span / T(0.05)))));  // clamp before converting: span / 0.05 may exceed int
  PlatePose<T> x;
  Vec3<T> C[3];
  for (int k = 1; k <= steps; ++k) {
    ServoAngles<T> pk;
    pk.phi = phi.phi * (T(k) / T(steps));
    rocker_tips(m, pk, C);
    const Status<T> s = newton(m, C, x, 20, nullptr);
    if (!s) return s;
  }
  out = x;
  return Status<T>::success();
}

#define SWASHPLATE_INSTANTIATE(T)                                                                   \
  template Vec3<T> closure_residual(const Model<T>&, const PlatePose<T>&, const ServoAngles<T>&) noexcept; \
  template Status<T> track_pose(const Model<T>&, const ServoAngles<T>&, const PlatePose<T>&,        \
                                PlatePose<T>&, int, int*) noexcept;                                 \
  template Status<T> direct_kinematics(const Model<T>&, const ServoAngles<T>&, PlatePose<T>&) noexcept; \
  template Status<T> track_pose(const Model<T>&, const Vec3<T>&, const Vec3<T>&, const PlatePose<T>&,  \
                                PlatePose<T>&, PoseTrig<T>&, int) noexcept;

SWASHPLATE_INSTANTIATE(double)
SWASHPLATE_INSTANTIATE(float)

}  // namespace swashplate
