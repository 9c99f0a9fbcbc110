// Small value types of the API: named fields instead of raw arrays.
// All angles in radians, lengths in metres (docs/model.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace swashplate {

template <class T> using Vec2 = Eigen::Matrix<T, 2, 1>;
template <class T> using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T> using Vec4 = Eigen::Matrix<T, 4, 1>;
template <class T> using Mat2 = Eigen::Matrix<T, 2, 2>;
template <class T> using Mat3 = Eigen::Matrix<T, 3, 3>;

// One entry per servo (capacity 4; the model's servo_count are used, the
// rest are zero) and one per blade (capacity 8; the model's blade count).
template <class T> using ServoVector = Eigen::Matrix<T, 4, 1>;
template <class T> using BladeVector = Eigen::Matrix<T, 8, 1>;

// Which closure of the rotating side to use (docs/model.md, section 3.3).
enum class Closure : unsigned char {
  exact = 0,  // the 3-D closure |E_k - D_k| = l_R, closed form
  paper = 1,  // the paper's planar closure (its eq. 24 and 34); only for the paper's rotor topology
};

// "exact" or "paper", the closure's name in every interface.
constexpr const char* to_string(Closure c) noexcept { return c == Closure::paper ? "paper" : "exact"; }

// Plate pose x = (h, alpha, beta): centre O' = (0, H + h, 0) and
// R_NR = Ry(psi_g) Rz(alpha) Rx(beta) Ry(-psi_g) (psi_g: the guide's azimuth).
// Vectors of pose rates and Jacobian columns use this order.
template <class T>
struct PlatePose {
  T h = T(0);
  T alpha = T(0);
  T beta = T(0);

  Vec3<T> vec() const { return {h, alpha, beta}; }
  static PlatePose from(const Vec3<T>& v) { return {v[0], v[1], v[2]}; }
};

// The pose with the sines and cosines of its angles, so that a chain of
// closed-form steps never recomputes trigonometry.
template <class T>
struct PoseTrig {
  T h, ca, sa, cb, sb;
};

// Servo angles phi_1..phi_n (phi_i > 0 turns servo i's arm right-handed about its axis).
template <class T>
struct ServoAngles {
  ServoVector<T> phi = ServoVector<T>::Zero();
  T& operator[](int i) { return phi[i]; }
  const T& operator[](int i) const { return phi[i]; }
};

// The paper's three-point pitch command (docs/model.md, section 4.1).
template <class T>
struct PitchCommand {
  T collective = T(0);  // theta_0: blade-1 pitch a level plate at the same height gives
  T az0 = T(0);         // theta_az0: pitch of blade 1 at rotor azimuth 0
  T az90 = T(0);        // theta_az90: pitch of blade 1 at rotor azimuth 90 deg
};

// The first-harmonic command of flight controllers (docs/model.md, eq. 4.6):
// blade 1's pitch over one revolution has mean `collective` and first harmonic
//   s (lateral cos psi - longitudinal sin psi),
// psi blade 1's own azimuth (its feathering axis's, counter-clockwise from the
// nose seen from above: psi = theta_t + psi_1), s = +1 for a ccw rotor and -1
// for a cw one. With the disc's 90 deg lag behind the pitch, lateral > 0 is a
// right roll (right disc down) and longitudinal > 0 nose up, the flight
// stacks' positive roll and (ArduPilot, PX4) pitch, whichever way the rotor turns.
template <class T>
struct HarmonicCommand {
  T collective = T(0);    // theta_0
  T lateral = T(0);       // roll cyclic: pitch peak at the nose (ccw) or the tail (cw)
  T longitudinal = T(0);  // pitch cyclic: pitch peak at the right (ccw) or the left (cw)
};

// Blade pitches theta_b1..theta_bn_b about the feathering axes (> 0 right-handed about u_k).
template <class T>
struct BladePitch {
  BladeVector<T> theta = BladeVector<T>::Zero();
  T& operator[](int k) { return theta[k]; }
  const T& operator[](int k) const { return theta[k]; }
};

// The paper's tilt angles (docs/model.md, eq. 2.6): the plate's slope along
// the nose direction (sigma_z) and along the left (sigma_x), in {0}.
template <class T>
struct TiltAngles {
  T sigma_z = T(0);
  T sigma_x = T(0);
};

}  // namespace swashplate
