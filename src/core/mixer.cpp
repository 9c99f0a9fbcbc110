// Pitch command -> plate pose -> servo angles, closed form in both variants.
#include "swashplate/core/mixer.hpp"

#include <cmath>

#include "swashplate/core/geometry.hpp"
#include "swashplate/core/plate_kinematics.hpp"

namespace swashplate {

namespace {

// The closure of blade 1 at a known pitch theta written for the direction m of
// D from O' (|m| = 1) in the blade plane: with P = E - O' =
// L_R cos(theta) e_r + (H_R - h + L_R sin(theta)) e_y,
//   |P - r_R m|^2 = l_ED^2  <=>  P . m = (|P|^2 + r_R^2 - l_ED^2) / (2 r_R).
// Returns the coefficients A (along e_r), B (along e_y) and K.
template <class T>
void horn_terms(const Model<T>& m, T h, T ct, T st, T& A, T& B, T& K) noexcept {
  A = m.L_R * ct;
  B = m.H_R - h + m.L_R * st;
  K = (A * A + B * B + m.r_R * m.r_R - m.l_ED * m.l_ED) / (T(2) * m.r_R);
}

// |P - r_R m|^2 = |P|^2 + r_R^2 - 2 r_R P.m with P = A e_r + B e_y: over
// the circle of m the rod spans |P|^2 + r_R^2 -+ 2 r_R rho, where P.m ranges
// over [-rho, rho]. rho = |P| when m turns in the plane of P (az0, paper
// az90); rho = sqrt(A^2 + (B cos a)^2) for the exact az90 circle.
template <class T>
T horn_mismatch(const Model<T>& m, T A, T B, T rho) noexcept {
  const T P2 = A * A + B * B;
  return geom::rod_mismatch(m.l_ED, P2 + m.r_R * m.r_R - T(2) * m.r_R * rho,
                            P2 + m.r_R * m.r_R + T(2) * m.r_R * rho);
}
template <class T>
T horn_mismatch(const Model<T>& m, T A, T B) noexcept {
  return horn_mismatch(m, A, B, std::sqrt(A * A + B * B));
}

// The blade loop has two assembly modes for a given D; the direct kinematics
// (r_kinematics.cpp, solve_pitch) takes the branch of the reference
// configuration. A pose found from a commanded pitch theta reproduces it only
// if theta lies on that branch: with w = Q - D = (H_R - h) e_y - r_R m and
// a = w.e_r, b = w.e_y, the branch is sign(a sin theta - b cos theta) < 0
// (that expression is sigma S of geom::solve_harmonic). m_r, m_y: the
// components of the unit vector from O' to D along e_r and e_y.
template <class T>
bool on_working_branch(const Model<T>& m, T h, T m_r, T m_y, T ct, T st) noexcept {
  const T a = -m.r_R * m_r, b = m.H_R - h - m.r_R * m_y;
  return a * st - b * ct < T(0);
}

}  // namespace

template <class T>
Status<T> plate_pose(const Model<T>& m, const PitchCommand<T>& cmd, Variant v, PlatePose<T>& out,
                     PoseTrig<T>* trig) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!std::isfinite(cmd.collective)) return Status<T>::fail(Error::non_finite_input, 1);
  if (!std::isfinite(cmd.az0)) return Status<T>::fail(Error::non_finite_input, 2);
  if (!std::isfinite(cmd.az90)) return Status<T>::fail(Error::non_finite_input, 3);

  // eq. 26-27: level plate, h = L_R sin t0 + H_R - sqrt(l^2 - (r_R - L_R cos t0)^2).
  const T c0 = std::cos(cmd.collective), s0 = std::sin(cmd.collective);
  const T dx = m.r_R - m.L_R * c0;
  const T q = m.l_ED * m.l_ED - dx * dx;
  // A level plate needs |r_R - L_R cos t0| <= l_ED: the rod is too short by the excess.
  if (!(q >= T(0))) return Status<T>::fail(Error::command_unreachable, 1, m.l_ED - std::abs(dx));
  const T h = m.L_R * s0 + m.H_R - std::sqrt(q);
  // The level plate puts D at m = e_r.
  if (!on_working_branch(m, h, T(1), T(0), c0, s0)) return Status<T>::fail(Error::command_off_branch, 1);

  // alpha from the pitch at azimuth 0: m = (cos a, sin a, 0), so
  // A cos a + B sin a = K (eq. 28 for sigma_Z, exact in both variants).
  T A, B, K, ca, sa, cb, sb;
  const T c1 = std::cos(cmd.az0), s1 = std::sin(cmd.az0);
  horn_terms(m, h, c1, s1, A, B, K);
  if (!(geom::solve_harmonic(A, B, K, T(-1), ca, sa) >= T(0)))
    return Status<T>::fail(Error::command_unreachable, 2, horn_mismatch(m, A, B));
  if (!on_working_branch(m, h, ca, sa, c1, s1)) return Status<T>::fail(Error::command_off_branch, 2);

  const T c2 = std::cos(cmd.az90), s2 = std::sin(cmd.az90);
  horn_terms(m, h, c2, s2, A, B, K);
  if (v == Variant::paper) {
    // eq. 28: planar m = (cos sX, sin sX) in the blade plane at azimuth 90 deg,
    // then eq. 20: tan b = tan sX cos a.
    T cx, sx;
    if (!(geom::solve_harmonic(A, B, K, T(-1), cx, sx) >= T(0)))
      return Status<T>::fail(Error::command_unreachable, 3, horn_mismatch(m, A, B));
    const T sg = cx < T(0) ? T(-1) : T(1);
    const T nb = std::sqrt(cx * cx + sx * sx * ca * ca);
    // tan b = tan sX cos a is undefined with cos sX = cos a = 0 (a plate
    // tilted 90 deg): no pose of the paper's model gives this command.
    if (!(nb > T(0))) return Status<T>::fail(Error::command_unreachable, 3);
    if (!on_working_branch(m, h, cx, sx, c2, s2)) return Status<T>::fail(Error::command_off_branch, 3);
    cb = sg * cx / nb;
    sb = sg * sx * ca / nb;
  } else {
    // Exact: at azimuth 90 deg, m = R_NR e_r = (-sin a sin b, cos a sin b, -cos b),
    // whose components along e_r = -e_z and e_y are (cos b, cos a sin b), so
    // A cos b + (B cos a) sin b = K. The out-of-plane part -sin a sin b is
    // orthogonal to P and drops out.
    if (!(geom::solve_harmonic(A, B * ca, K, T(-1), cb, sb) >= T(0)))
      return Status<T>::fail(Error::command_unreachable, 3,
                             horn_mismatch(m, A, B, std::sqrt(A * A + B * B * ca * ca)));
    if (!on_working_branch(m, h, cb, ca * sb, c2, s2)) return Status<T>::fail(Error::command_off_branch, 3);
  }
  out = {h, std::atan2(sa, ca), std::atan2(sb, cb)};
  if (trig) *trig = {h, ca, sa, cb, sb};
  return Status<T>::success();
}

template <class T>
Status<T> mix(const Model<T>& m, const PitchCommand<T>& cmd, Variant v, ServoAngles<T>& out,
              PlatePose<T>* pose) noexcept {
  PlatePose<T> x;
  PoseTrig<T> t;
  const Status<T> s = plate_pose(m, cmd, v, x, &t);
  if (!s) return s;
  ServoAngles<T> phi;
  const Status<T> s2 = servo_angles(m, t, phi);
  if (!s2) return s2;
  // A command is reachable only within the servos' travel.
  for (int i = 0; i < 3; ++i) {
    if (phi[i] > m.servo_max[i]) return Status<T>::fail(Error::servo_travel_exceeded, i + 1, phi[i] - m.servo_max[i]);
    if (phi[i] < m.servo_min[i]) return Status<T>::fail(Error::servo_travel_exceeded, i + 1, phi[i] - m.servo_min[i]);
  }
  out = phi;
  if (pose) *pose = x;
  return s2;
}

#define SWASHPLATE_INSTANTIATE(T)                                                                \
  template Status<T> plate_pose(const Model<T>&, const PitchCommand<T>&, Variant, PlatePose<T>&, \
                                PoseTrig<T>*) noexcept;                                          \
  template Status<T> mix(const Model<T>&, const PitchCommand<T>&, Variant, ServoAngles<T>&,      \
                         PlatePose<T>*) noexcept;

SWASHPLATE_INSTANTIATE(double)
SWASHPLATE_INSTANTIATE(float)

}  // namespace swashplate
