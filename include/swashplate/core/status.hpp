// Status values of the real-time core (ruckig-style): every call returns one,
// nothing throws, and a failure names its cause instead of producing NaN.
#pragma once

#include <cstdint>

namespace swashplate {

// What went wrong. `Status::index` and `Status::amount` say where and how much;
// their meaning per code is documented on each enumerator.
enum class Error : std::uint8_t {
  none = 0,
  // An input was NaN or infinite. index: position of the first bad input (1-based).
  non_finite_input,
  // The model was built from parameters that fail validate().
  invalid_model,
  // Lower rod B_iC_i cannot span between its plate ball and the rocker circle.
  // index: rod i (1..3); amount: signed length mismatch (m), > 0 the rod is
  // too long by that much, < 0 too short.
  lower_rod_unreachable,
  // Upper rod D_iE_i cannot span between the ring ball and the pitch-horn circle.
  // index: blade i (1..2); amount: signed length mismatch (m), as above.
  upper_rod_unreachable,
  // A pitch command has no pose: index 1 collective, 2 az0, 3 az90;
  // amount: signed length mismatch of the upper rod (m), as above.
  command_unreachable,
  // The rocker i is tangent to its rod (serial singularity, paper: A_iC_i x C_iB_i
  // has no component on the rocker axis). index: rocker i; amount: |cos| of the angle.
  rocker_singular,
  // The plate's constraint matrix is singular (parallel singularity of the NR-SM).
  // amount: condition-number estimate.
  plate_singular,
  // The horn of blade i is tangent to its upper rod. index: blade i.
  blade_singular,
  // An iterative solve did not converge. amount: final residual (m).
  not_converged,
  // A time series or grid argument makes no sense (non-positive step, ...).
  invalid_argument,
  // The all-modes solver met a degenerate elimination (resultant vanishes
  // identically), so completeness cannot be proved.
  degenerate,
  // The mixer's servo angle lies outside the servo's travel (Params::servo).
  // index: servo i (1..3); amount: signed excess (rad), > 0 above the maximum.
  servo_travel_exceeded,
  // Finite inputs so far beyond any physical range that a result overflowed
  // (e.g. rates of 1e154 rad/s squared in a bias term). Never returned as ok.
  non_finite_result,
  // A pitch command past the pitch horn's dead point: a pose closes that
  // blade loop, but in its other assembly mode, so the blade would not take
  // the commanded pitch. index: 1 collective, 2 az0, 3 az90.
  command_off_branch,
};

// Human-readable name of an error code (static storage, real-time safe).
const char* to_string(Error e) noexcept;

template <class T>
struct Status {
  Error error = Error::none;
  std::int8_t index = 0;
  T amount = T(0);

  constexpr bool ok() const noexcept { return error == Error::none; }
  constexpr explicit operator bool() const noexcept { return ok(); }

  static constexpr Status success() noexcept { return {}; }
  static constexpr Status fail(Error e, int i = 0, T amount = T(0)) noexcept {
    return Status{e, static_cast<std::int8_t>(i), amount};
  }
};

}  // namespace swashplate
