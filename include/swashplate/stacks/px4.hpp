// PX4 control allocator, helicopter: its swashplate law, its parameter
// table, its `param set` text and its setup procedure
// (docs/flight_stacks.md, "PX4").
// Source: src/modules/control_allocator/ActuatorEffectiveness/
// ActuatorEffectivenessHelicopter.cpp (updateParams, updateSetpoint,
// getLinearServoOutput), src/lib/mathlib/math/Functions.hpp (interpolateN).
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "swashplate/stacks/stack.hpp"

namespace swashplate::stacks::px4 {

inline constexpr std::string_view kName = "px4";
inline constexpr std::string_view kLabel = "PX4";

// The output driver's linear map of a servo command u in [-1, 1] to a pulse:
// pulse = (min + max)/2 + s u (max - min)/2 (s = -1 if reversed). Not a CA_
// parameter (PX4's PWM_<output>_MINn/MAXn/REV); not printed.
struct OutputChannel {
  double min_us = 1000.0;
  double max_us = 2000.0;
  bool reversed = false;
  bool operator==(const OutputChannel&) const = default;
};

// The parameters; their names, ranges and defaults are the table's.
struct Params {
  Params();
  int servo_count;                    // CA_SP0_COUNT (3 or 4)
  PerServo<double> angle_deg;         // CA_SP0_ANG0..3 (deg, clockwise from the nose)
  PerServo<double> arm_length;        // CA_SP0_ARM_L0..3 (relative)
  PerServo<double> trim;              // CA_SV_CS0..3_TRIM ([-1, 1])
  std::array<double, 5> pitch_curve;  // CA_HELI_PITCH_C0..4
  double max_servo_throw_deg;         // CA_MAX_SVO_THROW (deg; 0 = off)
  PerServo<OutputChannel> output{};
  bool operator==(const Params&) const = default;
};

// roll, pitch: the torque setpoints in [-1, 1] (positive: right roll, nose
// up); thrust: the collective thrust setpoint -THRUST_Z in [0, 1].
struct Inputs {
  double roll = 0.0, pitch = 0.0, thrust = 0.5;
};

// The law's stages; StackOutputs adds count, pulse_us and angle_rad
// (pulse_us: through the output channel).
struct Outputs : StackOutputs {
  double collective = 0.0;          // the pitch curve at the thrust
  PerServo<double> mixed{};         // collective + pitch L cos a - roll L sin a + trim
  PerServo<double> linearised{};    // after CA_MAX_SVO_THROW's asin law (= mixed when off)
  PerServo<double> normalised{};    // clipped to the servo range [-1, 1]
  PerServo<bool> saturated{};       // the clip was active
};

// The 5-point curve: y at x = 0, 1/4, 1/2, 3/4, 1, linear between, constant
// outside (interpolateN).
double pitch_curve(const std::array<double, 5>& y, double thrust) noexcept;

// The law: c = curve(thrust); u_i = c + pitch L_i cos a_i - roll L_i sin a_i + trim_i;
// if CA_MAX_SVO_THROW = theta > 0: u_i = asin(sin theta clamp(u_i, -1, 1))/theta;
// u_i clipped to [-1, 1]. CA_SP0_COUNT is used clamped to [3, 4].
void mix(const Params& p, const Inputs& in, const Calibrations& cal, Outputs& out) noexcept;
inline Outputs mix(const Params& p, const Inputs& in, const Calibrations& cal = {}) noexcept {
  Outputs out;
  mix(p, in, cal, out);
  return out;
}

// `param set NAME VALUE` lines.
std::string print_param_set(const Settings& s);
// Reads `param set NAME VALUE` lines (blank lines and `#` comments skipped);
// throws std::invalid_argument("line N: ...") on anything else.
Settings parse_param_set(std::string_view text);

// QGroundControl's parameter file (Parameters, Tools, "Load from file..."):
// comment lines, then one tab-separated line per setting,
//   vehicle-id  component-id  name  value  type,
// type 6 (MAV_PARAM_TYPE_INT32) for an integer parameter, 9 (REAL32) else.
std::string print_qgc_params(const Settings& s, int vehicle = 1, int component = 1);
// Reads such a file back (comment and blank lines skipped); throws
// std::invalid_argument("line N: ...") on a line that is not five fields of
// that form.
Settings parse_qgc_params(std::string_view text);

// ------------------------------------------------------------ the stacks' interface (stacks/stack.hpp)
// parameters(): CA_SP0_COUNT, CA_SP0_ANG0..3, CA_SP0_ARM_L0..3, CA_SV_CS0..3_TRIM,
//   CA_HELI_PITCH_C0..4, CA_MAX_SVO_THROW.
// layout(): psi_i = -CA_SP0_ANGi; geometric when all CA_SP0_ARM_Li are equal.
// settings_text(): a comment naming kCheckedAgainst, then print_param_set.
// notes(): "reverse swash servo output j" for each reversed output channel (not a CA_ parameter).
// interpret(): pitch = u_pitch / k, roll = u_roll / k, thrust = (theta_0 - low) / (high - low).
// drive(): limited: a servo's clip acted.
// cyclic_limit(): none: 0.
// defaults(): CA_SP0_ANGn at the measured azimuths, the outputs reversed where needed, the pitch
//   curve negated for a head whose collective falls as the plate rises.
// variants(): CA_MAX_SVO_THROW off and on (off only with linear_only): every CA_SP0_ANGn,
//   CA_SP0_ARM_Ln, CA_SV_CSn_TRIM, the pitch curve (straight with linear_only), the throw.
SWASHPLATE_STACK_INTERFACE(NothingPrepared)

// ------------------------------------------------------------ for the fit (analysis/stack_fit.hpp)
// The firmware this law, its parameters and its text were checked against.
inline constexpr std::string_view kCheckedAgainst =
    "PX4-Autopilot main of December 2026 (ActuatorEffectivenessHelicopter.cpp with CA_MAX_SVO_THROW, "
    "module.yaml of control_allocator)";
// The QGroundControl file of the settings (print_qgc_params, its comments naming kCheckedAgainst).
std::string qgc_text(const Params& p);
// The inputs have no unit: the gain k is fitted (fixed_gain 0).
inline constexpr double fixed_gain(const Params&) noexcept { return 0; }
inline constexpr bool has_cyclic_limit(const Params&) noexcept { return false; }
// The law is continuous: nothing to relax.
inline void relax(Params&) noexcept {}
// output_limit_calc_single casts the float pulse to uint16_t: truncated, 0..1 us low.
inline constexpr double output_quantum_us(const Params&) noexcept { return 1.0; }
inline void before_output_cast(Params&) noexcept {}
inline constexpr std::string_view correction_placement(const Params&) noexcept {
  return "on each swash servo's command u in [-1, 1] (float), in the control allocator after "
         "getLinearServoOutput, before the output driver turns it into an integer pulse";
}

}  // namespace swashplate::stacks::px4
