// ArduPilot traditional helicopter, single rotor: its swashplate law, its
// parameter table, its `.param` text and its setup procedure
// (docs/flight_stacks.md, "ArduPilot").
// Sources: libraries/AP_Motors/AP_MotorsHeli_Swash.cpp (configure,
// calculate_roll_pitch_collective_factors, add_servo_angle, add_servo_raw,
// calculate, get_linear_servo_output, rc_write), AP_MotorsHeli_Single.cpp
// (move_actuators), AP_MotorsHeli.cpp (parameters), SRV_Channel_aux.cpp
// (SRV_Channels::set_output_pwm_trimmed). Parameter prefix H_ is the single
// heli's; the swashplate group is H_SW_.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "swashplate/stacks/stack.hpp"

namespace swashplate::stacks::ardupilot {

inline constexpr std::string_view kName = "ardupilot";
inline constexpr std::string_view kLabel = "ArduPilot";

// H_SW_TYPE values.
enum class SwashType : int { h3 = 0, h1 = 1, h3_140 = 2, h3_120 = 3, h4_90 = 4, h4_45 = 5 };

// One swash servo's output channel: SERVOn_TRIM and SERVOn_REVERSED of the
// SERVOn that carries it (the swash servos are functions Motor1, Motor2,
// Motor3 and Motor5, on SERVO1, 2, 3 and 5 by default). SERVOn_MIN/MAX are
// forced to 1000/2000 us for swash servos by the swash library.
struct ServoChannel {
  int channel = 1;          // n in SERVOn_
  double trim_us = 1500.0;  // SERVOn_TRIM (integer us)
  bool reversed = false;    // SERVOn_REVERSED
  bool operator==(const ServoChannel&) const = default;
};

// The parameters, in ArduPilot's units. Their names, ranges and defaults
// are the table's (parameters(); the constructor sets the defaults).
struct Params {
  Params();
  SwashType swash_type;         // H_SW_TYPE
  bool collective_reversed;     // H_SW_COL_DIR (1 = reversed)
  bool linear_servo;            // H_SW_LIN_SVO
  double h3_servo1_pos_deg;     // H_SW_H3_SV1_POS (deg, clockwise from the nose)
  double h3_servo2_pos_deg;     // H_SW_H3_SV2_POS
  double h3_servo3_pos_deg;     // H_SW_H3_SV3_POS
  double phase_angle_deg;       // H_SW_PHANG (deg, used clamped to +-30, every type)
  double cyclic_max;            // H_CYC_MAX (0..4500; the circle radius is H_CYC_MAX/4500)
  double collective_min_us;     // H_COL_MIN (us)
  double collective_max_us;     // H_COL_MAX (us)
  double collective_min_deg;    // H_COL_ANG_MIN (deg; the default is "not set")
  double collective_max_deg;    // H_COL_ANG_MAX (deg; the default is "not set")
  // SERVOn_TRIM, SERVOn_REVERSED; the channels n are not parameters of the swash.
  PerServo<ServoChannel> servo = {{{1, 1500.0, false}, {2, 1500.0, false}, {3, 1500.0, false}, {5, 1500.0, false}}};
  // Not a parameter: drive() turns the continuous pulse 1500 + 500 n into an
  // arm angle instead of the integer pulse the firmware writes (the fit's
  // continuous relaxation, and the input of a correction map, which runs
  // before the integer cast).
  bool continuous_pulse = false;
  bool operator==(const Params&) const = default;
};

// The stack's inputs to the swash: roll and pitch in [-1, 1] (positive:
// right roll, nose up), collective in [0, 1] (0 = H_COL_MIN, 1 = H_COL_MAX).
struct Inputs {
  double roll = 0.0, pitch = 0.0, collective = 0.5;
};

// The configure step: per servo, the roll, pitch and collective factors and
// the constant offset (0.5 on H1's two cyclic servos):
//   roll_i  = 0.45 s_i cos(a_i + 90 deg - phi),  pitch_i = 0.45 s_i cos(a_i - phi),
// a_i the servo angle (clockwise from the nose), phi = clamp(H_SW_PHANG, -30, 30),
// s_i = sqrt(2) for H3_140's two front servos, else 1. Depends on params only.
struct Factors {
  int count = 0;
  PerServo<double> roll{}, pitch{}, collective{}, offset{};
};
Factors factors(const Params& p) noexcept;

// The law's stages; StackOutputs adds count, pulse_us and angle_rad
// (pulse_us: 1500 + 500 n with SERVOn_TRIM/REVERSED, clamped to [1000, 2000]).
struct Outputs : StackOutputs {
  double roll = 0.0, pitch = 0.0;   // after the H_CYC_MAX circle
  bool cyclic_limited = false;      // the circle scaled them down
  double collective = 0.0;          // the input clamped to [0, 1]
  double collective_scaled = 0.0;   // c (COL_MAX - COL_MIN)/1000 + (COL_MIN - 1000)/1000, then 1 - x if H_SW_COL_DIR
  double blade_collective_rad = 0.0;  // H_COL_ANG_MIN + c (H_COL_ANG_MAX - H_COL_ANG_MIN), the stack's linear assumption
  PerServo<double> mixed{};         // roll_i r + pitch_i p + coll_i cs + offset_i (the 0..1 scale)
  PerServo<double> normalised{};    // 2 mixed - 1, then H_SW_LIN_SVO's asin law if on
  PerServo<int> pulse_firmware_us{};  // the same with the firmware's integer truncation of 1500 + 500 n
};

// The law:
//   (r, p) scaled by (H_CYC_MAX/4500)/|(r, p)| if |(r, p)| > H_CYC_MAX/4500;
//   c = clamp(collective, 0, 1);
//   cs = c (COL_MAX - COL_MIN)/1000 + (COL_MIN - 1000)/1000, cs = 1 - cs if reversed;
//   n_i = 2 (roll_i r + pitch_i p + coll_i cs + offset_i) - 1;
//   if H_SW_LIN_SVO: n_i = asin(0.766044 clamp(n_i, -1, 1)) 1.145916;
//   raw_i = 1500 + 500 n_i;  pulse_i = clamp(raw_i - 1500 + trim_i, 1000, 2000)
//   (reversed: 1500 - raw_i + trim_i).
// Failure modes: none (non-finite inputs propagate).
void mix(const Params& p, const Factors& f, const Inputs& in, const Calibrations& cal, Outputs& out) noexcept;
inline Outputs mix(const Params& p, const Inputs& in, const Calibrations& cal = {}) noexcept {
  Outputs out;
  mix(p, factors(p), in, cal, out);
  return out;
}

// `.param` text: one `NAME,VALUE` line per setting (shortest exact decimal).
// Throws std::invalid_argument on a non-integral value of an integer setting.
std::string print_param_file(const Settings& s);
// Reads `NAME,VALUE` or `NAME VALUE` lines (a .param file or a MAVProxy
// dump); blank lines and `#` comments are skipped. Throws
// std::invalid_argument("line N: ...") on a malformed line.
Settings parse_param_file(std::string_view text);

// ------------------------------------------------------------ the stacks' interface (stacks/stack.hpp)
// parameters(): the table: H_SW_TYPE, H_SW_COL_DIR, H_SW_LIN_SVO, H_SW_H3_SV1_POS..SV3_POS,
//   H_SW_PHANG, H_CYC_MAX, H_COL_MIN, H_COL_MAX, H_COL_ANG_MIN, H_COL_ANG_MAX, and SERVOn_TRIM,
//   SERVOn_REVERSED of the type's servos.
// layout(): servo azimuths: H3 generic -SVn_POS; H3_120 (60, -60, 180) deg; H3_140 (45, -45, 180)
//   deg as its factors imply (the nominal plate has its front servos at 40 deg from the nose; not
//   geometric: the front factors are sqrt(2) larger); H4_90 (90, -90, 180, 0) deg; H4_45 (45, -45,
//   135, -135) deg; H1: not a swashplate mix (geometric false). The phase angle is not a layout: it
//   turns the commanded tilt clockwise (seen from above) by phi.
// settings(): parameters in ArduPilot's names and units (the table's rows, the type's servos only).
// from_settings(): applies every known name to a copy of `base`; throws std::invalid_argument on a
//   known name with a value outside the table's range or a non-integer for an integer parameter,
//   and on an unknown name unless ignore_unknown.
// settings_text(): the stack's text: a comment naming kCheckedAgainst, then print_param_file;
//   notes() the comment lines of a settings file ("" none).
// supports(): every mechanism of 3 or 4 servos.
// interpret(): the inputs for a command: pitch = u_pitch / k, roll = u_roll / k (u: blade cyclic,
//   rad), collective = (theta_0 - H_COL_ANG_MIN) / (H_COL_ANG_MAX - H_COL_ANG_MIN).
// drive(): the arm angle on each output (through cal) of the integer pulse the firmware writes (the
//   continuous one with continuous_pulse), and whether a limit acted (the cyclic circle, the
//   arcsine's clamp, an endpoint); returns the output count.
// cyclic_limit(): H_CYC_MAX/4500 k (rad of blade cyclic).
// defaults(): the named type nearest to the servos (H3_120, H3_140; H4_90, H4_45), or H3 generic at
//   the measured azimuths when none is within 10 deg; H_SW_COL_DIR and SERVOn_REVERSED made right;
//   H_COL_ANG_MIN/MAX the grid's collective.
// variants(): H_SW_LIN_SVO 0 and 1 (0 only with linear_only), each on the named type and (3 servos)
//   as H3 generic: H_SW_PHANG or H_SW_H3_SVn_POS, H_COL_MIN, H_COL_MAX, SERVOn_TRIM; H_CYC_MAX
//   derived from the workspace.
SWASHPLATE_STACK_INTERFACE(Factors)

// ------------------------------------------------------------ for the fit (analysis/stack_fit.hpp)
// The firmware this law, its parameters and its text were checked against.
inline constexpr std::string_view kCheckedAgainst =
    "ArduPilot master of December 2026 (Copter 4.8: H_SW_PHANG on every type; AP_MotorsHeli_Swash.cpp, "
    "AP_MotorsHeli_Single.cpp, SRV_Channel_aux.cpp)";
// No QGroundControl file here (the .param text is Mission Planner's): "".
inline std::string qgc_text(const Params&) { return {}; }
// The inputs have no unit: the gain k is fitted (fixed_gain 0).
inline constexpr double fixed_gain(const Params&) noexcept { return 0; }
inline constexpr bool has_cyclic_limit(const Params&) noexcept { return true; }
// The fit's continuous relaxation (continuous_pulse), and the law as a
// correction map sees it: the output before the integer cast (the same).
void relax(Params& p) noexcept;
void before_output_cast(Params& p) noexcept;
// The pulse the firmware writes is an integer: truncated, 0..1 us low.
inline constexpr double output_quantum_us(const Params&) noexcept { return 1.0; }
// Where a correction map runs in the firmware's chain.
inline constexpr std::string_view correction_placement(const Params&) noexcept {
  return "on each swash servo's normalised output n, as the pulse 1500 + 500 n (+ trim) in float, before "
         "rc_write's integer cast (AP_MotorsHeli_Swash::rc_write)";
}

}  // namespace swashplate::stacks::ardupilot
