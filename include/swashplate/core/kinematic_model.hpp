// A freestanding way to build the kinematic part of Model<T> (geometry and
// servo travel) directly in the working scalar, without Params, validate()
// or anything that needs std::string, the heap or double arithmetic. This is
// what the C API and the firmware build use; on a Cortex-M4F it keeps the
// model construction in single precision.
//
// The checks are the kinematic subset of validate() (params.cpp): every
// length positive and finite, the reference configuration closes
// (l_BC = H, l_ED = hypot(L_R - r_R, H_R), to kClosure<T> relative), every
// servo travel finite with min < 0 < max. Mass data are set to zero (the
// kinematics never read them; do not run the dynamics on such a model).
#pragma once

#include "swashplate/core/model.hpp"
#include "swashplate/core/status.hpp"

namespace swashplate {

template <class T>
struct KinematicParams {
  // MODEL.md "Lengths", metres (Table 1 defaults).
  T L = T(25e-3), r = T(44.5e-3), H = T(60e-3), l_BC = T(60e-3);
  T H_R = T(60e-3), L_R = T(30e-3), r_R = T(30e-3), l_ED = T(60e-3);
  // Servo travel (rad), as ServoRange: +-60 deg by default.
  T servo_min[3] = {T(-1.0471975511965976), T(-1.0471975511965976), T(-1.0471975511965976)};
  T servo_max[3] = {T(1.0471975511965976), T(1.0471975511965976), T(1.0471975511965976)};
  T gravity = T(9.81);
};

// Relative tolerance of the reference-closure checks: validate()'s 1e-9 in
// double; a few ulp in float (parameters rounded from exact double values).
template <class T>
inline constexpr T kKinematicClosureTolerance = T(1e-9);
template <>
inline constexpr float kKinematicClosureTolerance<float> = 2e-6f;

// Fill `out` (every field). On failure (invalid_model; index: 1..8 the
// length in the order of KinematicParams, 9 the closure of l_BC, 10 the
// closure of l_ED, 11..13 the travel of servo 1..3, 14 gravity) the model is
// still fully written but marked invalid, so every later call on it returns
// Error::invalid_model.
template <class T>
Status<T> build_kinematic_model(const KinematicParams<T>& p, Model<T>& out) noexcept;

}  // namespace swashplate
