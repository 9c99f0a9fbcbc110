// Rotorflight: its swashplate law (mixer.c then servos.c), its parameter
// table, its CLI text and its setup procedure (docs/flight_stacks.md,
// "Rotorflight").
// Sources: src/main/flight/mixer.c (mixerUpdateCyclic, mixerUpdateCollective,
// mixerCollectiveCorrection, mixerCollectiveScale, mixerUpdateSwash,
// mixerInitConfig, validateAndFixMixerConfig), src/main/flight/servos.c
// (servoUpdate, geometryCorrection), src/main/pg/mixer.c, pg/servos.c
// (defaults), src/main/cli/settings.c and cli.c (names, ranges, syntax).
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "swashplate/stacks/stack.hpp"

namespace swashplate::stacks::rotorflight {

inline constexpr std::string_view kName = "rotorflight";
inline constexpr std::string_view kLabel = "Rotorflight";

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

// The parameters; their names, ranges and defaults are the table's (the
// member structs' own initialisers are overwritten by the constructor).
struct Params {
  Params();
  SwashType swash_type;                   // swash_type
  double swash_ring;                      // swash_ring (0..100; 0 = off)
  double swash_phase;                     // swash_phase (decidegrees, -1800..1800)
  double swash_roll_trim;                 // swash_roll_trim (mixer units)
  double swash_pitch_trim;                // swash_pitch_trim
  double swash_collective_trim;           // swash_collective_trim
  double swash_pitch_limit;               // swash_pitch_limit (mixer units, 0 = off)
  double swash_geo_correction;            // swash_geo_correction (per mille, -125..125)
  double collective_tilt_correction_pos;  // collective_tilt_correction_pos (percent)
  double collective_tilt_correction_neg;  // collective_tilt_correction_neg (percent)
  MixerInput roll{}, pitch{}, collective{};  // mixer input SR, SP, SC
  PerServo<Servo> servo{};                   // servo 1..4
  // Use the firmware's polynomial arcsine (Abramowitz & Stegun 4.4.45, error
  // below 7e-5 rad) in the servo geometry correction instead of asin.
  bool firmware_asin = false;
  // Not a parameter: apply swash_phase in exact decidegrees. The firmware
  // does not (mixerInitConfig: DECIDEGREES_TO_RADIANS on the int16_t, whose
  // "/ 10" is an integer division, so the phase acts in whole degrees
  // truncated toward zero: 125 as 12 deg, -9..9 as 0); this is the fit's
  // continuous relaxation only.
  bool exact_phase = false;
  bool operator==(const Params&) const = default;
};

// The stabilised inputs SR, SP, SC as the mixer receives them (1.0 = 1000
// mixer units = 12 deg commanded): roll > 0 right, pitch > 0 nose down,
// collective > 0 more pitch.
struct Inputs {
  double roll = 0.0, pitch = 0.0, collective = 0.0;
};

// The law's stages; StackOutputs adds count, pulse_us and angle_rad
// (pulse_us: mid + clamp(scale (+-)input, min, max)).
struct Outputs : StackOutputs {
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
};

// The law (mixer.c then servos.c):
//   SR, SP, SC clamped to [min, max]/1000 of their mixer inputs;
//   L = max(swash_pitch_limit, |SC max| + 500, |SC min| + 500)/1000 (if set);
//   ring (swash_ring > 0): R = sqrt(2) - swash_ring 0.004142135623,
//     m_R = max(|SR < 0 ? SR min : SR max|, 10)/1000 (same for SP),
//     d = |(SR/(m_R R), SP/(m_P R))|, f = 1/d if d > 1;
//   pitch limit: if f |(SR, SP)| > L - |SC|, f *= (L - |SC|)/(f |(SR, SP)|);
//   (SR, SP) *= f; SP' = SP cos ph - SR sin ph, SR' = SP sin ph + SR cos ph,
//     ph = trunc(swash_phase / 10) deg (the firmware's integer division);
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
inline Outputs mix(const Params& p, const Inputs& in, const Calibrations& cal = {}) noexcept {
  Outputs out;
  mix(p, in, cal, out);
  return out;
}

// The servo geometry correction alone (servos.c geometryCorrection).
double geometry_correction(double x, bool firmware_asin = false) noexcept;
// The firmware's arcsine approximation (Abramowitz & Stegun 4.4.45).
double asin_approx(double x) noexcept;

// CLI text: `set name = value` (swash_type by its name), `mixer input SR
// min max rate`, `servo N mid min max rneg rpos rate speed flags`, and
// `save` last (the CLI keeps nothing until it is saved). Throws
// std::invalid_argument on an incomplete mixer/servo group or a non-integer.
std::string print_cli(const Settings& s);
// Reads those kinds of lines (blank lines, `#` comments and `save` skipped);
// throws std::invalid_argument("line N: ...") on anything else.
Settings parse_cli(std::string_view text);

// ------------------------------------------------------------ the stacks' interface (stacks/stack.hpp)
// parameters(): the `set` variables swash_type (its value the enum index), swash_ring, swash_phase,
//   swash_roll_trim, swash_pitch_trim, swash_collective_trim, swash_pitch_limit,
//   swash_geo_correction, collective_tilt_correction_pos, collective_tilt_correction_neg; the mixer
//   inputs as mixer.SR.min, mixer.SR.max, mixer.SR.rate (SR, SP, SC); the type's servos as
//   servo.N.mid, .min, .max, .rneg, .rpos, .rate, .speed, .flags (N from 1). All are integers in
//   the firmware.
// layout(): with positive SR/SP rates, no servo reversal, SP > 0 nose down and SR > 0 right roll:
//   CP120 (0, 120, -120) deg (S1, the elevator servo, at the nose), CP135 (0, 135, -135), CP140 (0,
//   140, -140) (both not geometric), FP90L (180, 90), FP90V (135, -135); a negative SP rate mirrors
//   front and rear (psi -> 180 deg - psi), a negative SR rate left and right (psi -> -psi).
// from_settings(): as the other stacks', and a mixer input with min > max is refused.
// settings_text(): a comment naming kCheckedAgainst, then print_cli.
// supports(): 3 servos only (no 4-servo swash type).
// interpret(): SP = -u_pitch / 12 deg (nose down positive), SR = u_roll / 12 deg, SC = theta_0 / 12
//   deg.
// drive(): limited: an input limit, the ring, the pitch limit or a servo limit acted.
// cyclic_limit(): the smaller SR/SP limit (times the ring's radius when on) as blade cyclic.
// defaults(): CP120, CP135 or CP140 with the direction flips and the wiring nearest the servos, the
//   servos reversed where needed, the collective rate's sign made right.
// variants(): every 3-servo type, GEO flags off and on (off only with linear_only): swash_phase,
//   the rates, the trims, the collective corrections, each servo's mid, rneg, rpos (rneg = rpos
//   with linear_only); the cyclic and collective limits derived from the workspace and the grid.
SWASHPLATE_STACK_INTERFACE(NothingPrepared)

// ------------------------------------------------------------ for the fit (analysis/stack_fit.hpp)
// The firmware this law, its parameters and its text were checked against.
inline constexpr std::string_view kCheckedAgainst =
    "rotorflight-firmware master of December 2026 (Rotorflight 4.x: mixer.c, servos.c, cli/settings.c)";
// No QGroundControl file: "".
inline std::string qgc_text(const Params&) { return {}; }
// The gain is the configurator's: 1000 mixer units = 12 deg (fixed_gain, rad per 1.0).
inline constexpr double kUnit = 12.0 * kDeg;
inline constexpr double fixed_gain(const Params&) noexcept { return kUnit; }
inline constexpr bool has_cyclic_limit(const Params&) noexcept { return true; }
// The fit's continuous relaxation: exact_phase. A correction map sees the
// law as the firmware computes it (its pulse is not modelled as an integer).
inline void relax(Params& p) noexcept { p.exact_phase = true; }
inline void before_output_cast(Params&) noexcept {}
// servoSetOutput writes lrintf(pulse x ticks per us): nearest; 1 us at its coarsest (1 MHz) timebase.
inline constexpr double output_quantum_us(const Params&) noexcept { return 1.0; }
inline constexpr std::string_view correction_placement(const Params&) noexcept {
  return "on each swash servo's mixer output (float), after the mixer's swash matrix and before servoUpdate "
         "turns it into an integer pulse";
}

}  // namespace swashplate::stacks::rotorflight
