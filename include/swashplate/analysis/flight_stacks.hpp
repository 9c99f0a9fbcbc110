// The swashplate mixing laws of three open flight stacks (ArduPilot, PX4,
// Rotorflight), written from their published formulas, as functions from a
// stack's own normalised inputs and parameters to servo pulses and, through a
// servo calibration, to servo arm angles (docs/flight_stacks.md).
//
// Each law has:
//   - a Params struct whose fields carry the stack's parameter names (in the
//     comments) and the stack's documented defaults, in the stack's units;
//   - mix(params, inputs, calibrations, outputs): the law itself, noexcept,
//     fixed-size arrays only (no allocation), cheap enough to call inside an
//     optimiser's inner loop; a factors() step that can be hoisted out of a
//     loop where the law has one;
//   - layout(params): the servo azimuths the law assumes, in our convention;
//   - settings(params) / from_settings(settings): the parameters as
//     (name, value) pairs in the stack's units, and back;
//   - a printer and a parser of the stack's own text syntax (ArduPilot
//     `.param` lines `NAME,VALUE`; PX4 `param set NAME VALUE`; Rotorflight
//     CLI `set name = value`, `mixer input`, `servo`). These are edges: they
//     allocate and throw std::invalid_argument with a located message.
//
// Conventions (GENERAL.md, docs/flight_stacks.md "Sign conventions"): frame
// {0} has X0 to the nose, Y0 up, Z0 to the right; an azimuth psi is measured
// about +Y0 from +X0, counter-clockwise seen from above, so psi = +90 deg is
// the left side; a servo's azimuth is that of its ball on the plate. A plate
// tilt (alpha, beta) (MODEL.md's pose) raises the plate at azimuth psi and
// radius r by r (alpha cos psi + beta sin psi) to first order: alpha > 0 is a
// nose-up tilt (front high), beta > 0 a right-roll tilt (left high).
// ArduPilot and PX4 measure servo angles clockwise seen from above, so
// psi = -angle. Positive roll is a right roll in all three stacks; positive
// pitch is nose-up in ArduPilot and PX4 and nose-down in Rotorflight.
//
// Double precision; SI units (radians, seconds) wherever the quantity is ours;
// the stacks' own parameters keep their units (degrees, microseconds,
// decidegrees, per-mille, centidegree-like ratios) and say so.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace swashplate::stacks {

inline constexpr int kMaxServos = 4;
template <class T>
using PerServo = std::array<T, kMaxServos>;

// ------------------------------------------------------------ calibration
// A servo's pulse-width-to-arm-angle map, assumed linear:
//   angle = s (pulse - centre_us) / us_per_rad,  s = -1 if reversed else +1,
//   pulse = centre_us + s angle us_per_rad.
// The angle is our phi_i (GENERAL.md: positive turns the arm right-handed
// about the servo's axis a_i); `reversed` says that a longer pulse turns the
// arm the negative way. The default scale, 500 us per 50 deg, is the one
// ArduPilot's H_SW_LIN_SVO assumes; measure your own servo's.
// Failure modes: none (us_per_rad = 0 gives +-inf or NaN: the caller's
// calibration must have us_per_rad != 0).
struct ServoCalibration {
  double centre_us = 1500.0;
  double us_per_rad = 572.9577951308232;  // 500 us / (50 deg in rad)
  bool reversed = false;
  bool operator==(const ServoCalibration&) const = default;
};
using Calibrations = PerServo<ServoCalibration>;

double pulse_to_angle(const ServoCalibration& c, double pulse_us) noexcept;
double angle_to_pulse(const ServoCalibration& c, double angle_rad) noexcept;

// The arm-rotation linearisation the three stacks share in form:
//   out = asin(sin(theta) clamp(u, -1, 1)) / theta,  theta > 0 (rad).
// u is the wanted ball height as a fraction of the height at full throw
// (sin theta times the arm), out the arm angle as a fraction of theta.
// Returns u unchanged for theta <= 0 (the stacks' "off").
double arm_linearisation(double u, double theta_rad) noexcept;

// ------------------------------------------------------------ layouts
// The servo azimuths (rad, our convention) a law assumes. `geometric` is true
// when the law's roll/pitch factors are exactly a rigid plate tilt sampled at
// those azimuths (every servo's cyclic command = k (alpha cos psi_i +
// beta sin psi_i) with one k); false when the law is a convention (e.g.
// ArduPilot H3_140, Rotorflight CP135/CP140) or not a swashplate mix at all
// (ArduPilot H1, Rotorflight PASSTHROUGH): then the azimuths are nominal.
struct ServoLayout {
  int count = 0;
  bool geometric = false;
  PerServo<double> azimuth{};  // rad, psi about +Y0 from the nose, CCW from above
};

// ------------------------------------------------------------ settings
// One parameter in the stack's own name and units. `integer` marks a
// parameter the stack stores as an integer (its printer refuses a
// non-integral value instead of letting the stack truncate it).
struct Setting {
  std::string name;
  double value = 0.0;
  bool integer = false;
  bool operator==(const Setting&) const = default;
};
using Settings = std::vector<Setting>;

// =======================================================================
// ArduPilot traditional helicopter, single rotor.
// Sources: libraries/AP_Motors/AP_MotorsHeli_Swash.cpp (configure,
// calculate_roll_pitch_collective_factors, add_servo_angle, add_servo_raw,
// calculate, get_linear_servo_output, rc_write), AP_MotorsHeli_Single.cpp
// (move_actuators), AP_MotorsHeli.cpp (parameters), SRV_Channel_aux.cpp
// (SRV_Channels::set_output_pwm_trimmed). Parameter prefix H_ is the single
// heli's; the swashplate group is H_SW_.
namespace ardupilot {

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

struct Params {
  SwashType swash_type = SwashType::h3_120;  // H_SW_TYPE
  bool collective_reversed = false;          // H_SW_COL_DIR (1 = reversed)
  bool linear_servo = false;                 // H_SW_LIN_SVO
  double h3_servo1_pos_deg = -60.0;          // H_SW_H3_SV1_POS (deg, clockwise from the nose)
  double h3_servo2_pos_deg = 60.0;           // H_SW_H3_SV2_POS
  double h3_servo3_pos_deg = 180.0;          // H_SW_H3_SV3_POS
  double phase_angle_deg = 0.0;              // H_SW_PHANG (deg, used clamped to +-30, every type)
  double cyclic_max = 2500.0;                // H_CYC_MAX (0..4500; the circle radius is H_CYC_MAX/4500)
  double collective_min_us = 1250.0;         // H_COL_MIN (us)
  double collective_max_us = 1750.0;         // H_COL_MAX (us)
  double collective_min_deg = -90.0;         // H_COL_ANG_MIN (deg; the default is "not set")
  double collective_max_deg = 90.0;          // H_COL_ANG_MAX (deg; the default is "not set")
  PerServo<ServoChannel> servo = {{{1, 1500.0, false}, {2, 1500.0, false}, {3, 1500.0, false}, {5, 1500.0, false}}};
  bool operator==(const Params&) const = default;
};

// The stack's inputs to the swash: roll and pitch in [-1, 1] (positive:
// right roll, nose up), collective in [0, 1] (0 = H_COL_MIN, 1 = H_COL_MAX).
struct Inputs {
  double roll = 0.0;
  double pitch = 0.0;
  double collective = 0.5;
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

struct Outputs {
  int count = 0;
  double roll = 0.0, pitch = 0.0;   // after the H_CYC_MAX circle
  bool cyclic_limited = false;      // the circle scaled them down
  double collective = 0.0;          // the input clamped to [0, 1]
  double collective_scaled = 0.0;   // c (COL_MAX - COL_MIN)/1000 + (COL_MIN - 1000)/1000, then 1 - x if H_SW_COL_DIR
  double blade_collective_rad = 0.0;  // H_COL_ANG_MIN + c (H_COL_ANG_MAX - H_COL_ANG_MIN), the stack's linear assumption
  PerServo<double> mixed{};         // roll_i r + pitch_i p + coll_i cs + offset_i (the 0..1 scale)
  PerServo<double> normalised{};    // 2 mixed - 1, then H_SW_LIN_SVO's asin law if on
  PerServo<double> pulse_us{};      // 1500 + 500 n with SERVOn_TRIM/REVERSED, clamped to [1000, 2000]
  PerServo<int> pulse_firmware_us{};  // the same with the firmware's integer truncation of 1500 + 500 n
  PerServo<double> angle_rad{};     // pulse_us through the calibration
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
Outputs mix(const Params& p, const Inputs& in, const Calibrations& cal = {}) noexcept;

// Servo azimuths: H3 generic -SVn_POS; H3_120 (60, -60, 180) deg; H3_140
// (45, -45, 180) deg as its factors imply (the nominal plate has its front
// servos at 40 deg from the nose; not geometric: the front factors are
// sqrt(2) larger); H4_90 (90, -90, 180, 0) deg; H4_45 (45, -45, 135, -135)
// deg; H1: not a swashplate mix (geometric false). The phase angle is not a
// layout: it turns the commanded tilt clockwise (seen from above) by phi.
ServoLayout layout(const Params& p) noexcept;

// Parameters in ArduPilot's names and units: H_SW_TYPE, H_SW_COL_DIR,
// H_SW_LIN_SVO, H_SW_H3_SV1_POS..SV3_POS, H_SW_PHANG, H_CYC_MAX, H_COL_MIN,
// H_COL_MAX, H_COL_ANG_MIN, H_COL_ANG_MAX, and SERVOn_TRIM, SERVOn_REVERSED
// of the type's servos.
Settings settings(const Params& p);
// Applies every known name to a copy of `base`; throws std::invalid_argument
// on a known name with a value outside the stack's range or a non-integer for
// an integer parameter, and on an unknown name unless ignore_unknown.
Params from_settings(const Settings& s, const Params& base = {}, bool ignore_unknown = false);
// `.param` text: one `NAME,VALUE` line per setting (shortest exact decimal).
// Throws std::invalid_argument on a non-integral value of an integer setting.
std::string print_param_file(const Settings& s);
// Reads `NAME,VALUE` or `NAME VALUE` lines (a .param file or a MAVProxy
// dump); blank lines and `#` comments are skipped. Throws
// std::invalid_argument("line N: ...") on a malformed line.
Settings parse_param_file(std::string_view text);

}  // namespace ardupilot

// =======================================================================
// PX4 control allocator, helicopter.
// Source: src/modules/control_allocator/ActuatorEffectiveness/
// ActuatorEffectivenessHelicopter.cpp (updateParams, updateSetpoint,
// getLinearServoOutput), src/lib/mathlib/math/Functions.hpp (interpolateN).
namespace px4 {

// The output driver's linear map of a servo command u in [-1, 1] to a pulse:
// pulse = (min + max)/2 + s u (max - min)/2 (s = -1 if reversed). Not a CA_
// parameter (PX4's PWM_<output>_MINn/MAXn/REV); not printed.
struct OutputChannel {
  double min_us = 1000.0;
  double max_us = 2000.0;
  bool reversed = false;
  bool operator==(const OutputChannel&) const = default;
};

struct Params {
  int servo_count = 3;                                     // CA_SP0_COUNT (3 or 4)
  PerServo<double> angle_deg = {0.0, 140.0, 220.0, 0.0};   // CA_SP0_ANG0..3 (deg, clockwise from the nose)
  PerServo<double> arm_length = {1.0, 1.0, 1.0, 1.0};      // CA_SP0_ARM_L0..3 (relative)
  PerServo<double> trim = {0.0, 0.0, 0.0, 0.0};            // CA_SV_CS0..3_TRIM ([-1, 1])
  std::array<double, 5> pitch_curve = {-0.05, 0.0725, 0.2, 0.325, 0.45};  // CA_HELI_PITCH_C0..4
  double max_servo_throw_deg = 0.0;                        // CA_MAX_SVO_THROW (deg; 0 = off)
  PerServo<OutputChannel> output{};
  bool operator==(const Params&) const = default;
};

// roll, pitch: the torque setpoints in [-1, 1] (positive: right roll, nose
// up); thrust: the collective thrust setpoint -THRUST_Z in [0, 1].
struct Inputs {
  double roll = 0.0;
  double pitch = 0.0;
  double thrust = 0.5;
};

struct Outputs {
  int count = 0;
  double collective = 0.0;          // the pitch curve at the thrust
  PerServo<double> mixed{};         // collective + pitch L cos a - roll L sin a + trim
  PerServo<double> linearised{};    // after CA_MAX_SVO_THROW's asin law (= mixed when off)
  PerServo<double> normalised{};    // clipped to the servo range [-1, 1]
  PerServo<bool> saturated{};       // the clip was active
  PerServo<double> pulse_us{};      // through the output channel
  PerServo<double> angle_rad{};     // through the calibration
};

// The 5-point curve: y at x = 0, 1/4, 1/2, 3/4, 1, linear between, constant
// outside (interpolateN).
double pitch_curve(const std::array<double, 5>& y, double thrust) noexcept;

// The law: c = curve(thrust); u_i = c + pitch L_i cos a_i - roll L_i sin a_i + trim_i;
// if CA_MAX_SVO_THROW = theta > 0: u_i = asin(sin theta clamp(u_i, -1, 1))/theta;
// u_i clipped to [-1, 1]. CA_SP0_COUNT is used clamped to [3, 4].
void mix(const Params& p, const Inputs& in, const Calibrations& cal, Outputs& out) noexcept;
Outputs mix(const Params& p, const Inputs& in, const Calibrations& cal = {}) noexcept;

// psi_i = -CA_SP0_ANGi; geometric when all CA_SP0_ARM_Li are equal.
ServoLayout layout(const Params& p) noexcept;

// CA_SP0_COUNT, CA_SP0_ANG0..3, CA_SP0_ARM_L0..3, CA_SV_CS0..3_TRIM,
// CA_HELI_PITCH_C0..4, CA_MAX_SVO_THROW.
Settings settings(const Params& p);
Params from_settings(const Settings& s, const Params& base = {}, bool ignore_unknown = false);
// `param set NAME VALUE` lines.
std::string print_param_set(const Settings& s);
// Reads `param set NAME VALUE` lines (blank lines and `#` comments skipped);
// throws std::invalid_argument("line N: ...") on anything else.
Settings parse_param_set(std::string_view text);

}  // namespace px4

// =======================================================================
// Rotorflight.
// Sources: src/main/flight/mixer.c (mixerUpdateCyclic, mixerUpdateCollective,
// mixerCollectiveCorrection, mixerCollectiveScale, mixerUpdateSwash,
// mixerInitConfig, validateAndFixMixerConfig), src/main/flight/servos.c
// (servoUpdate, geometryCorrection), src/main/pg/mixer.c, pg/servos.c
// (defaults), src/main/cli/settings.c and cli.c (names, ranges, syntax).
namespace rotorflight {

// swash_type values (CLI names NONE, PASSTHROUGH, CP120, CP135, CP140, FP90L, FP90V).
enum class SwashType : int { none = 0, passthrough = 1, cp120 = 2, cp135 = 3, cp140 = 4, fp90l = 5, fp90v = 6 };

// 1000 mixer units = 12 deg of commanded blade pitch (the configurator's
// scale; the firmware's own "500 = 6 deg").
inline constexpr double kUnitsPerDeg = 1000.0 / 12.0;

// `mixer input <SR|SP|SC> <min> <max> <rate>`: limits in mixer units, rate
// in per-mille (its sign is the configurator's "control direction").
struct MixerInput {
  double min = -1250.0;
  double max = 1250.0;
  double rate = 250.0;
  bool operator==(const MixerInput&) const = default;
};

// `servo <n> <mid> <min> <max> <rneg> <rpos> <rate> <speed> <flags>`.
struct Servo {
  double mid_us = 1500.0;     // centre pulse
  double min_us = -700.0;     // lower travel limit from mid
  double max_us = 700.0;      // upper travel limit from mid
  double rneg_us = 500.0;     // us per unit of negative mixer output
  double rpos_us = 500.0;     // us per unit of positive mixer output
  double rate_hz = 333.0;     // update rate (printed only)
  double speed = 0.0;         // speed limit (printed only; stateful, not modelled)
  bool reversed = false;      // flags bit 0 (REV)
  bool geometry_correction = false;  // flags bit 1 (GEO)
  bool operator==(const Servo&) const = default;
};

struct Params {
  SwashType swash_type = SwashType::cp120;       // swash_type
  double swash_ring = 100.0;                     // swash_ring (0..100; 0 = off)
  double swash_phase = 0.0;                      // swash_phase (decidegrees, -1800..1800)
  double swash_roll_trim = 0.0;                  // swash_roll_trim (mixer units)
  double swash_pitch_trim = 0.0;                 // swash_pitch_trim
  double swash_collective_trim = 0.0;            // swash_collective_trim
  double swash_pitch_limit = 0.0;                // swash_pitch_limit (mixer units, 0 = off)
  double swash_geo_correction = 0.0;             // swash_geo_correction (per mille, -125..125)
  double collective_tilt_correction_pos = 0.0;   // collective_tilt_correction_pos (percent)
  double collective_tilt_correction_neg = 10.0;  // collective_tilt_correction_neg (percent)
  MixerInput roll{}, pitch{}, collective{};      // mixer input SR, SP, SC
  PerServo<Servo> servo{};                       // servo 1..4
  // Use the firmware's polynomial arcsine (Abramowitz & Stegun 4.4.45, error
  // below 7e-5 rad) in the servo geometry correction instead of asin.
  bool firmware_asin = false;
  bool operator==(const Params&) const = default;
};

// The stabilised inputs SR, SP, SC as the mixer receives them (1.0 = 1000
// mixer units = 12 deg commanded): roll > 0 right, pitch > 0 nose down,
// collective > 0 more pitch.
struct Inputs {
  double roll = 0.0;
  double pitch = 0.0;
  double collective = 0.0;
};

struct Outputs {
  int count = 0;
  double roll_limited = 0.0, pitch_limited = 0.0, collective_limited = 0.0;  // after the input limits
  double total_pitch_limit = 0.0;  // swash_pitch_limit/1000 as validated (>= |SC limit| + 0.5), 0 = off
  double cyclic_limit = 0.0;       // total_pitch_limit - |SC| (>= 0)
  double ring_radius = 0.0;        // sqrt(2) - swash_ring (sqrt(2) - 1)/100, 0 = off
  double limit_factor = 1.0;       // ring and pitch limits combined
  double roll = 0.0, pitch = 0.0;  // limited, then rotated by swash_phase (still before rate)
  double collective = 0.0;         // SC rate, geo- and tilt-corrected, trimmed (what the matrix sees)
  double roll_mixer = 0.0, pitch_mixer = 0.0;  // SR, SP rate-scaled and trimmed (what the matrix sees)
  PerServo<double> mixer_output{};  // the matrix (1.0 = rpos/rneg us)
  PerServo<double> servo_input{};   // after the servo geometry correction
  PerServo<double> pulse_us{};      // mid + clamp(scale (+-)input, min, max)
  PerServo<double> angle_rad{};     // through the calibration
};

// The law (mixer.c then servos.c):
//   SR, SP, SC clamped to [min, max]/1000 of their mixer inputs;
//   L = max(swash_pitch_limit, |SC max| + 500, |SC min| + 500)/1000 (if set);
//   ring (swash_ring > 0): R = sqrt(2) - swash_ring 0.004142135623,
//     m_R = max(|SR < 0 ? SR min : SR max|, 10)/1000 (same for SP),
//     d = |(SR/(m_R R), SP/(m_P R))|, f = 1/d if d > 1;
//   pitch limit: if f |(SR, SP)| > L - |SC|, f *= (L - |SC|)/(f |(SR, SP)|);
//   (SR, SP) *= f; SP' = SP cos ph - SR sin ph, SR' = SP sin ph + SR cos ph;
//   x = x rate/1000 for SR, SP, SC; SC = SC (1 + g) if SC > 0 else SC (1 - g),
//   g = swash_geo_correction/1000; SC *= clamp(1 + b (SR^2 + SP^2), 0, 2),
//   b = pos/100 if SC > 0 else -neg/100; add the trims/1000;
//   CP120: S1 = C/2 - P, S2,3 = C/2 +- 0.8660254 R + P/2;
//   CP135: S1 = C/2 - P, S2,3 = C/2 +- R + P;
//   CP140: S1 = C/2 - P, S2,3 = C/2 +- 0.866025 R + P;
//   FP90L: S1 = P, S2 = R;  FP90V: S1,2 = +-0.70710678 R + 0.70710678 P;
//   PASSTHROUGH: S1 = P, S2 = R, S3 = C;
//   per servo: GEO: x = asin(clamp(0.7660444431 x, -1, 1)) 1.14591559026;
//   REV: x = -x; pulse = mid + clamp((x > 0 ? rpos : rneg) x, min, max).
// Not modelled: swash_tta_precomp (needs the tail state), servo speed limits
// (stateful), custom mixer rules. Failure modes: none.
void mix(const Params& p, const Inputs& in, const Calibrations& cal, Outputs& out) noexcept;
Outputs mix(const Params& p, const Inputs& in, const Calibrations& cal = {}) noexcept;

// The servo geometry correction alone (servos.c geometryCorrection).
double geometry_correction(double x, bool firmware_asin = false) noexcept;
// The firmware's arcsine approximation (Abramowitz & Stegun 4.4.45).
double asin_approx(double x) noexcept;

// With positive SR/SP rates, no servo reversal, SP > 0 nose down and SR > 0
// right roll: CP120 (0, 120, -120) deg (S1, the elevator servo, at the nose),
// CP135 (0, 135, -135), CP140 (0, 140, -140) (both not geometric), FP90L
// (180, 90), FP90V (135, -135); a negative SP rate mirrors front and rear
// (psi -> 180 deg - psi), a negative SR rate left and right (psi -> -psi).
ServoLayout layout(const Params& p) noexcept;

// Names: the `set` variables swash_type (its value the enum index), swash_ring,
// swash_phase, swash_roll_trim, swash_pitch_trim, swash_collective_trim,
// swash_pitch_limit, swash_geo_correction, collective_tilt_correction_pos,
// collective_tilt_correction_neg; the mixer inputs as mixer.SR.min,
// mixer.SR.max, mixer.SR.rate (SR, SP, SC); the type's servos as
// servo.N.mid, .min, .max, .rneg, .rpos, .rate, .speed, .flags (N from 1).
// All are integers in the firmware.
Settings settings(const Params& p);
Params from_settings(const Settings& s, const Params& base = {}, bool ignore_unknown = false);
// CLI text: `set name = value` (swash_type by its name), `mixer input SR
// min max rate`, `servo N mid min max rneg rpos rate speed flags`. Throws
// std::invalid_argument on an incomplete mixer/servo group or a non-integer.
std::string print_cli(const Settings& s);
// Reads those three kinds of lines (blank lines and `#` comments skipped);
// throws std::invalid_argument("line N: ...") on anything else.
Settings parse_cli(std::string_view text);

}  // namespace rotorflight

}  // namespace swashplate::stacks
