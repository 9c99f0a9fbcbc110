// Small value types of the API: named fields instead of raw arrays.
// All angles in radians, lengths in metres (MODEL.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace swashplate {

template <class T> using Vec2 = Eigen::Matrix<T, 2, 1>;
template <class T> using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T> using Vec4 = Eigen::Matrix<T, 4, 1>;
template <class T> using Mat3 = Eigen::Matrix<T, 3, 3>;
template <class T> using Mat24 = Eigen::Matrix<T, 2, 4>;

// Which rotating-submodule closure to use (MODEL.md "Exact model vs paper model").
enum class Variant : unsigned char {
  exact = 0,  // the 3-D closure |E_i - D_i| = l_ED, closed form
  paper = 1,  // the paper's planar closure, eq. 24 and 34
};

// Plate pose x = (h, alpha, beta): centre O' = (0, H + h, 0), R_NR = Rz(alpha) Rx(beta).
// Vectors of pose rates and Jacobian columns use this order (the paper writes
// (h, beta, alpha)).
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

// Rocker angles phi_1..3 (phi > 0 raises the rocker tip C_i).
template <class T>
struct ServoAngles {
  Vec3<T> phi = Vec3<T>::Zero();
  T& operator[](int i) { return phi[i]; }
  const T& operator[](int i) const { return phi[i]; }
};

// The paper's three pitch inputs (MODEL.md "Pitch commands").
template <class T>
struct PitchCommand {
  T collective = T(0);  // theta_0: pitch a level plate at the same height gives
  T az0 = T(0);         // theta_az0: pitch of blade 1 at azimuth 0
  T az90 = T(0);        // theta_az90: pitch of blade 1 at azimuth 90 deg
};

// Blade pitches (theta_b1, theta_b2) about the feathering axes, > 0 raises the horn.
template <class T>
struct BladePitch {
  T b1 = T(0);
  T b2 = T(0);
  T operator[](int i) const { return i == 0 ? b1 : b2; }
};

// The paper's tilt angles (eq. 18-20).
template <class T>
struct TiltAngles {
  T sigma_z = T(0);
  T sigma_x = T(0);
};

}  // namespace swashplate
