// Per-scalar tolerances of the core (Sophus-style): one place, so double and
// float differ only here.
#pragma once

namespace swashplate {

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
