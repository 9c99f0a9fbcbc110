// Finite differences for Jacobian and bias checks.
//
// d1: five-point first derivative (fourth order)
//     f'(t) ~ [f(t-2s) - 8 f(t-s) + 8 f(t+s) - f(t+2s)] / (12 s),
//     truncation s^4 f^(5) / 30, rounding ~ 1.5 eps |f| / s.
// d2: seven-point second derivative (sixth order)
//     f''(t) ~ [2 f(-3) - 27 f(-2) + 270 f(-1) - 490 f(0) + 270 f(1) - 27 f(2) + 2 f(3)] / (180 s^2),
//     truncation s^6 f^(8) / 560, rounding ~ 6 eps |f| / s^2.
// f returns an Eigen vector.
#pragma once

#include <Eigen/Core>

namespace swashplate::test {

template <class F>
auto d1(F&& f, double t, double s) {
  return ((f(t - 2 * s) - 8.0 * f(t - s) + 8.0 * f(t + s) - f(t + 2 * s)) / (12 * s)).eval();
}

template <class F>
auto d2(F&& f, double t, double s) {
  return ((2.0 * f(t - 3 * s) - 27.0 * f(t - 2 * s) + 270.0 * f(t - s) - 490.0 * f(t) + 270.0 * f(t + s) -
           27.0 * f(t + 2 * s) + 2.0 * f(t + 3 * s)) /
          (180 * s * s))
      .eval();
}

}  // namespace swashplate::test
