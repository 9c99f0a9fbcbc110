// The constants of the library, one place per scalar (Sophus-style): pi and
// the degree (from <numbers>), and the core's tolerances, so double and float
// differ only here.
#pragma once

#include <numbers>

namespace swashplate {

template <class T>
struct Constants {
  static constexpr T pi = std::numbers::pi_v<T>;
  static constexpr T two_pi = T(2) * std::numbers::pi_v<T>;
  static constexpr T half_pi = std::numbers::pi_v<T> / T(2);
  // One degree in radians, and one radian in degrees: for what people type
  // and read (the API itself is in radians).
  static constexpr T deg = std::numbers::pi_v<T> / T(180);
  static constexpr T rad_to_deg = T(180) / std::numbers::pi_v<T>;
};

// Double-precision shorthands for the offline layers and the edges.
inline constexpr double kPi = Constants<double>::pi;
inline constexpr double kDeg = Constants<double>::deg;

template <class T>
struct Tolerance;

template <>
struct Tolerance<double> {
  // Newton stops when the closure residual |d|^2 - l^2, divided by 2l, is below
  // this fraction of the rod length (m/m).
  static constexpr double newton = 1e-15;
  // A Jacobian whose (scaled, Frobenius) condition number exceeds this is
  // reported singular rather than inverted.
  static constexpr double condition = 1e8;
  // |cos| of the angle between a rocker/horn tip velocity and its rod below
  // which the serial singularity is reported.
  static constexpr double tangent = 1e-8;
};

template <>
struct Tolerance<float> {
  static constexpr float newton = 1e-6f;
  static constexpr float condition = 1e4f;
  static constexpr float tangent = 1e-4f;
};

}  // namespace swashplate
