// The linear mixing law from the exact Jacobian (linear_mixer.hpp), real-time part.
#include "swashplate/core/linear_mixer.hpp"

#include <cmath>

#include "linalg.hpp"
#include "rotor_detail.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate {

namespace {

// Row 1 of the rotor Jacobian (blade 1) at a pose and azimuth, columns (h, alpha, beta).
template <class T>
Status<T> blade1_row(const Model<T>& m, const PoseTrig<T>& x, T c, T s, Closure v, Vec3<T>& row) noexcept {
  RotorLoops<T> L;
  const Status<T> st = detail::blade_loop(m, x, c, s, v, 0, L);
  if (!st) return st;
  row = detail::pitch_gradient(L.blade[0]).template head<3>().transpose();
  return Status<T>::success();
}

}  // namespace

template <class T>
PitchCommand<T> design_command(const Model<T>& m) noexcept {
  T theta = T(0);
  if (!level_pitch(m, T(0), theta)) return PitchCommand<T>{};
  return {theta, theta, theta};
}

template <class T>
Status<T> linearize(const Model<T>& m, Closure v, LinearMixer<T>& out) noexcept {
  return linearize(m, v, out, design_command(m));
}

template <class T>
Status<T> linearize(const Model<T>& m, Closure v, LinearMixer<T>& out, const PitchCommand<T>& about) noexcept {
  PlatePose<T> x;
  PoseTrig<T> xt;
  Status<T> st = plate_pose(m, about, v, x, &xt);
  if (!st) return st;
  ServoAngles<T> phi;
  st = servo_angles(m, xt, phi);
  if (!st) return st;

  // G = d(theta_0, theta_az0, theta_az90) / d(h, alpha, beta).
  Mat3<T> G = Mat3<T>::Zero();
  Vec3<T> row;
  T theta0, dtheta0;
  st = level_pitch(m, xt.h, theta0, &dtheta0);
  if (!st) return st;
  G(0, 0) = dtheta0;  // a level plate's pitch depends on h only
  st = blade1_row(m, xt, T(1), T(0), v, row);
  if (!st) return st;
  G.row(1) = row.transpose();
  st = blade1_row(m, xt, T(0), T(1), v, row);
  if (!st) return st;
  G.row(2) = row.transpose();
  Mat3<T> Ginv;
  T cond;
  if (!linalg::inverse3(G, Ginv, cond)) return Status<T>::fail(Error::blade_singular, 0, T(0));

  PlateLoops<T> loops;
  evaluate_loops(m, xt, phi, loops);
  ServoJacobian<T> J;
  st = servo_jacobian(loops, m, J);
  // J is well defined at a parallel singularity (only its inverse is not).
  if (!st && st.error != Error::plate_singular) return st;

  LinearMixer<T> r;
  r.closure = v;
  r.about = about;
  r.phi_about = phi;
  r.servo_count = m.servo_count;
  r.k = J * Ginv;
  for (int i = 0; i < m.servo_count; ++i) r.arm[i] = std::sqrt(m.servo[i].radius2);
  if (!r.k.allFinite()) return Status<T>::fail(Error::blade_singular, 0, T(0));
  out = r;
  return Status<T>::success();
}

template <class T>
Status<T> linear_mix(const LinearMixer<T>& law, const PitchCommand<T>& cmd, ArmCorrection arm,
                     ServoAngles<T>& out) noexcept {
  if (!std::isfinite(cmd.collective)) return Status<T>::fail(Error::non_finite_input, 1);
  if (!std::isfinite(cmd.az0)) return Status<T>::fail(Error::non_finite_input, 2);
  if (!std::isfinite(cmd.az90)) return Status<T>::fail(Error::non_finite_input, 3);
  const Vec3<T> d(cmd.collective - law.about.collective, cmd.az0 - law.about.az0, cmd.az90 - law.about.az90);
  const ServoVector<T> lin = law.phi_about.phi + law.k * d;
  ServoAngles<T> r;
  if (arm == ArmCorrection::none) {
    r.phi = lin;
  } else {
    // The increment the tip heights follow: the pitches themselves (asin) or
    // the horn heights sin(c) scaled back by cos(c*) (asin_sin).
    Vec3<T> dl = d;
    if (arm == ArmCorrection::asin_sin) {
      const T c[3] = {cmd.collective, cmd.az0, cmd.az90};
      const T c0[3] = {law.about.collective, law.about.az0, law.about.az90};
      for (int j = 0; j < 3; ++j) dl[j] = (std::sin(c[j]) - std::sin(c0[j])) / std::cos(c0[j]);
    }
    const ServoVector<T> inc = law.k * dl;
    for (int i = 0; i < law.servo_count; ++i) {
      // y / rho = sin(phi*) + cos(phi*) (phi_lin - phi*): the linearized ball height.
      const T p0 = law.phi_about[i];
      const T y = std::sin(p0) + std::cos(p0) * inc[i];
      if (!(std::abs(y) <= T(1)))
        return Status<T>::fail(Error::lower_rod_unreachable, i + 1, std::isfinite(y) ? (std::abs(y) - T(1)) * law.arm[i] : T(0));
      r.phi[i] = std::asin(y);
    }
  }
  if (!r.phi.allFinite()) return Status<T>::fail(Error::non_finite_input, 0);
  out = r;
  return Status<T>::success();
}

#define SWASHPLATE_INSTANTIATE(T)                                                                       \
  template Status<T> linearize(const Model<T>&, Closure, LinearMixer<T>&, const PitchCommand<T>&) noexcept; \
  template Status<T> linearize(const Model<T>&, Closure, LinearMixer<T>&) noexcept;                     \
  template PitchCommand<T> design_command(const Model<T>&) noexcept;                                    \
  template Status<T> linear_mix(const LinearMixer<T>&, const PitchCommand<T>&, ArmCorrection, ServoAngles<T>&) noexcept;

SWASHPLATE_INSTANTIATE(double)
SWASHPLATE_INSTANTIATE(float)

}  // namespace swashplate
