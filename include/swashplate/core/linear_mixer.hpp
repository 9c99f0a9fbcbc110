// Linear mixing, the law flight stacks use, built from the exact mechanism
// (docs/flight.md): the first-order expansion of the exact mixer.
//
// The law (paper inputs, as mixer.hpp takes them):
//   phi_i = phi*_i + k_c,i (theta_0 - theta_0*) + k_0,i (theta_az0 - theta_az0*)
//                  + k_90,i (theta_az90 - theta_az90*)
// with the coefficients the exact Jacobian d phi / d command at the
// linearization command cmd* (by default the design command: blade 1's pitch
// at the design pose for all three inputs, where phi* = phi_ref; for Table 1
// cmd* = 0 and phi* = 0).
//
// How the Jacobian is computed (composition of the mixer's derivatives, no
// finite differences): the mixer inverts the map pose -> command
//   g(x) = (theta_level(h), theta_b1(x, psi = 0), theta_b1(x, psi = 90 deg)),
// where theta_level(h) is the pitch a level plate at height h gives (the
// definition of theta_0) and theta_b1(x, psi) the rotating closure of the
// chosen closure (rotor_kinematics.hpp). Its Jacobian G = dg/dx has rows
//   (d theta_level/dh, 0, 0) (mixer.hpp, level_pitch),
//   rotor_jacobian row 1 at (x*, psi = 0), columns (h, alpha, beta),
//   rotor_jacobian row 1 at (x*, psi = 90 deg), columns (h, alpha, beta),
// so d x / d cmd = G^-1 and d phi / d cmd = J(x*, phi*) G^-1 (servo_jacobian).
// tests/core/test_linear_mixer.cpp checks it against central differences of mix().
//
// Flight stacks write the same law as collective plus cyclic:
//   phi = phi* + k_coll (theta_0 - ...) + k_0 c_0 + k_90 c_90,
//   c_0 = theta_az0 - theta_0, c_90 = theta_az90 - theta_0 (limiter.hpp),
// whose coefficients are k_coll = k_c + k_0 + k_90 and the same k_0, k_90
// (flight_coefficients()).
//
// Arm correction (ArduPilot's H_SW_LIN_SVO is this form with its own scaling):
// the linear law is read as a law for the arm ball's height along the arm's
// swing, y_i = rho_i sin(phi_i) (rho_i the arm radius), linearized at phi*_i,
//   y_i = rho_i sin(phi*_i) + rho_i cos(phi*_i) (phi_lin,i - phi*_i),
// and the servo angle is the one that puts the ball there,
//   phi_i = asin(y_i / rho_i)   (at neutral: phi_i = asin(phi_lin,i)).
// It corrects the arm's own sine; the rest of the mechanism stays linearized.
//
// Arm and horn correction (ArmCorrection::asin_sin, our addition): the pitch
// horns have the same sine as the rockers (the horn ball rises by
// L_R sin(theta)), and on this mechanism the two nearly cancel, so correcting
// the arm alone can make things worse. This variant feeds the law with the
// horn heights instead of the pitches, s_j = sin(c_j), linearized at c*:
//   y_i / L = sin(phi*_i) + cos(phi*_i) sum_j k_ij (sin c_j - sin c*_j) / cos c*_j,
//   phi_i = asin(y_i / L)   (at neutral: phi_i = asin(sum_j k_ij sin c_j)),
// with c = (theta_0, theta_az0, theta_az90).
//
// Real-time part (linearize, linear_mix): templated, double and float, no heap.
// The comparison over the command space is offline: analysis/mixer_comparison.hpp.
#pragma once

#include "swashplate/core/model.hpp"
#include "swashplate/core/status.hpp"

namespace swashplate {

template <class T>
struct LinearMixer {
  Closure closure = Closure::exact;  // closure the coefficients were taken from
  PitchCommand<T> about;             // linearization command cmd*
  ServoAngles<T> phi_about;          // phi* = mix(cmd*)
  int servo_count = 3;
  // Columns: d phi / d theta_0, d phi / d theta_az0, d phi / d theta_az90
  // (rad/rad), at cmd* with the other two paper inputs held; rows: servos.
  Eigen::Matrix<T, 4, 3> k = Eigen::Matrix<T, 4, 3>::Zero();
  ServoVector<T> arm = ServoVector<T>::Zero();  // arm radii rho_i (the arm correction's scale)

  // Columns for (theta_0, c_0, c_90): k_c + k_0 + k_90, k_0, k_90.
  Eigen::Matrix<T, 4, 3> flight_coefficients() const noexcept {
    Eigen::Matrix<T, 4, 3> f = k;
    f.col(0) = k.col(0) + k.col(1) + k.col(2);
    return f;
  }
};

// The exact Jacobian at `about`. Fails with the mixer's error at `about`, or
// with rocker_singular / plate_singular / blade_singular if the Jacobian
// cannot be inverted there.
template <class T>
Status<T> linearize(const Model<T>& m, Closure v, LinearMixer<T>& out, const PitchCommand<T>& about) noexcept;
// At the design command (design_command()).
template <class T>
Status<T> linearize(const Model<T>& m, Closure v, LinearMixer<T>& out) noexcept;

// The design command: blade 1's pitch at the design pose, as collective, az0
// and az90 (a level plate gives the same pitch at every azimuth).
template <class T>
PitchCommand<T> design_command(const Model<T>& m) noexcept;

enum class ArmCorrection : unsigned char {
  none = 0,      // phi = phi_lin
  asin = 1,      // phi = asin(linear tip height / L)
  asin_sin = 2,  // phi = asin(linear tip height from the horn heights sin(c) / L)
};
// Its names (types.hpp: one table by value).
inline constexpr const char* kArmCorrectionNames[] = {"none", "asin", "asin_sin"};
constexpr const char* to_string(ArmCorrection a) noexcept { return kArmCorrectionNames[std::size_t(a)]; }
constexpr bool from_string(std::string_view name, ArmCorrection& out) noexcept {
  return from_names(kArmCorrectionNames, name, out);
}

// Evaluate the linear law. With a correction, a tip height beyond the
// rocker (|y_i| > L) fails with lower_rod_unreachable (index: servo i,
// amount: |y_i| - L in m) and `out` is untouched.
template <class T>
Status<T> linear_mix(const LinearMixer<T>& law, const PitchCommand<T>& cmd, ArmCorrection arm,
                     ServoAngles<T>& out) noexcept;

}  // namespace swashplate
