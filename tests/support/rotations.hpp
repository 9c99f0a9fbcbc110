// The elementary rotations of docs/model.md "Frames and rotations", as
// printed there, and their derivatives: written for the tests only (neither
// includes the core's geometry), shared by the test restatements
// (support/mechanism.hpp, support/reference.hpp).
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace swashplate::test {

using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;

inline M3 Rx(double a) {
  const double c = std::cos(a), s = std::sin(a);
  M3 R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}
inline M3 Ry(double a) {
  const double c = std::cos(a), s = std::sin(a);
  M3 R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}
inline M3 Rz(double a) {
  const double c = std::cos(a), s = std::sin(a);
  M3 R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}
// Their derivatives with respect to the angle.
inline M3 dRx(double a) {
  const double c = std::cos(a), s = std::sin(a);
  M3 R;
  R << 0, 0, 0, 0, -s, -c, 0, c, -s;
  return R;
}
inline M3 dRz(double a) {
  const double c = std::cos(a), s = std::sin(a);
  M3 R;
  R << -s, -c, 0, c, -s, 0, 0, 0, 0;
  return R;
}

}  // namespace swashplate::test
