// What every flight stack of the stacks layer has (docs/flight_stacks.md):
// the servo calibration and layout types, a stack's parameters as
// (name, value) settings, the one parameter table each stack keeps, and the
// vocabulary of its setup procedure and of its fit (the mechanism as a
// stack's setup sees it, the variants and tunable settings a fit may change).
//
// Layer: swashplate::stacks, above the core, below analysis. Double
// precision; the laws (each stack's mix()) are noexcept and allocate
// nothing; settings, tables and text are edges: they allocate and throw
// std::invalid_argument with a located message.
//
// Conventions (docs/model.md): frame {0} has X0 to the nose, Y0 up, Z0 to the
// right; an azimuth psi is measured about +Y0 from +X0, counter-clockwise seen
// from above, so psi = +90 deg is the left side; a servo's azimuth is that of
// its ball on the plate. A plate tilt (alpha, beta) raises the plate at
// azimuth psi and radius r by r (alpha cos psi + beta sin psi) to first
// order: alpha > 0 is a nose-up tilt (front high), beta > 0 a right-roll tilt
// (left high). ArduPilot and PX4 measure servo angles clockwise seen from
// above, so psi = -angle. Positive roll is a right roll in all three stacks;
// positive pitch is nose-up in ArduPilot and PX4 and nose-down in Rotorflight.
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "swashplate/core/constants.hpp"
#include "swashplate/core/params.hpp"

namespace swashplate::stacks {

using swashplate::kMaxServos;
template <class T>
using PerServo = std::array<T, kMaxServos>;

// ------------------------------------------------------------ calibration
// A servo's pulse-width-to-arm-angle map, assumed linear:
//   angle = s (pulse - centre_us) / us_per_rad,  s = -1 if reversed else +1,
//   pulse = centre_us + s angle us_per_rad.
// The angle is our phi_i (docs/model.md: positive turns the arm right-handed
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

// What every stack's mix() ends with: the outputs used (count), each one's
// pulse (us, the stack's header says how it is formed) and that pulse's arm
// angle through the calibration (rad).
struct StackOutputs {
  int count = 0;
  PerServo<double> pulse_us{};
  PerServo<double> angle_rad{};
};

double pulse_to_angle(const ServoCalibration& c, double pulse_us) noexcept;
double angle_to_pulse(const ServoCalibration& c, double angle_rad) noexcept;
// angle[i] = pulse_to_angle(cal[i], pulse[i]) for the first `count`, 0 beyond.
void pulse_angles(int count, const PerServo<double>& pulse, const Calibrations& cal, PerServo<double>& angle) noexcept;

// The arm-rotation linearisation the three stacks share in form:
//   out = asin(sin(theta) clamp(u, -1, 1)) / theta,  theta > 0 (rad).
// u is the wanted ball height as a fraction of the height at full throw
// (sin theta times the arm), out the arm angle as a fraction of theta.
// Returns u unchanged for theta <= 0 (the stacks' "off").
double arm_linearisation(double u, double theta_rad) noexcept;

// An angle in degrees reduced to [0, 360).
double wrap_360(double deg) noexcept;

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

// ------------------------------------------------------------ the parameter table
// One row per parameter of a stack (or per family of indexed parameters:
// CA_SP0_ANG0..3, servo.1..4.mid), in the order settings() writes them, as
// ArduPilot's var_info[] keeps a parameter's name, default, range and units
// in one place. settings(), from_settings(), the range checks, the defaults
// of each stack's Params and `swash stack-params` (the docs' lists) all come
// from it; each stack's source writes its table once.
enum class Kind : unsigned char {
  real,     // any number in [lo, hi]
  integer,  // an integer in [lo, hi]
  boolean,  // 0 or 1
};
const char* to_string(Kind k) noexcept;

template <class P>
struct Param {
  std::string_view name;      // '#' stands for the instance's number (number below)
  int instances = 1;          // 1, or how many indexed parameters the row stands for
  Kind kind = Kind::real;
  std::string_view member;    // the Params member (i: the instance), for people
  std::string_view unit;      // the firmware's unit, in its documentation's words
  double si = 0;              // the firmware's scale: one unit in SI (rad, s), 0 if none
  double lo = 0, hi = 0;      // the range from_settings accepts
  double step = 1;            // a meaningful change: the fit's scale for this parameter
  int group = 0;              // consecutive rows of one group > 0 are written instance by instance
  std::string_view meaning;
  double (*get)(const P&, int i) = nullptr;
  void (*set)(P&, int i, double v) = nullptr;
  std::string (*number)(const P&, int i) = nullptr;  // the text '#' stands for
  int (*active)(const P&) = nullptr;                 // instances settings() writes (<= instances)
  double (*fallback)(int i) = nullptr;               // the stack's default of instance i
};

// The name of instance i of a row (`#` replaced by its number).
template <class P>
std::string param_name(const Param<P>& row, const P& p, int i) {
  std::string n(row.name);
  const std::size_t at = n.find('#');
  if (at != std::string::npos) n.replace(at, 1, row.number(p, i));
  return n;
}

// The row named `name` (its '#' form), or nullptr.
template <class P>
const Param<P>* find_param(std::span<const Param<P>> table, std::string_view name) {
  for (const Param<P>& row : table)
    if (row.name == name) return &row;
  return nullptr;
}

// A row of a table described for people (`swash stack-params`): the name
// with '#' for the instance's number, its instances, kind, member, unit,
// scale, range and the defaults of every instance.
struct ParamInfo {
  std::string name, member, unit, meaning;
  int instances = 1;
  Kind kind = Kind::real;
  double si = 0, lo = 0, hi = 0, step = 1;
  std::vector<double> defaults;
};
using ParamList = std::vector<ParamInfo>;

// ------------------------------------------------------------ setup and fit vocabulary
// The stack's inputs (its own normalised units; see each stack's Inputs).
struct StackInputs {
  double roll = 0, pitch = 0, collective = 0;
};

// How a pitch command becomes the stack's inputs (analysis/stack_fit.hpp):
// `gain` k is the blade cyclic (rad) of a unit roll or pitch input; the
// collective input spans [collective_low, collective_high] (rad) where the
// stack has no parameter of its own for it.
struct Interpretation {
  double gain = 1.0;
  double collective_low = -12.0 * kDeg, collective_high = 12.0 * kDeg;
};

// The mechanism as a stack's setup procedure sees it.
struct Mechanism {
  int servo_count = 3;
  PerServo<double> azimuth{};   // psi of each servo's ball (rad, ours)
  // The head's phase delta (rad): a stack's law whose servos are at
  // azimuth + delta gives the pilots' roll and pitch (docs/model.md eq. 4.6);
  // at delta = 0 it tilts the plate about the roll and pitch axes instead.
  double head_phase = 0;
  PerServo<bool> reverse{};     // the output driving our servo i must be reversed for a larger command to raise its ball
  int collective_sign = 1;      // sign of d theta_0 / d h
  double collective_max = 12.0 * kDeg;  // the grid's collective range +- (rad)
  double workspace_cyclic = 0;  // the largest cyclic circle inside the workspace at every grid collective (rad)
  bool linear_only = false;     // the fit keeps the linear law only
};

// Stack output j drives our servo wiring[j].
using Wiring = std::array<int, 4>;

// The assignment of a layout's outputs to our servos with the smallest
// largest azimuth mismatch (rad); `perm` receives it.
double nearest_wiring(const ServoLayout& layout, const Mechanism& m, Wiring& perm);

// A stack's defaults on a mechanism: its own default values with what its
// setup procedure requires of every user (docs/flight_stacks.md, "The defaults").
template <class P>
struct Defaults {
  P params;
  Wiring wiring{0, 1, 2, 3};
};

// One setting a fit changes: instance `instance` of the table row named
// `param` (its range and step unless given here); `also`: a second row set
// to the same value. (The gain k, where a stack's is fitted, is the fit's own.)
struct Tunable {
  constexpr Tunable(std::string_view param_, int instance_ = 0, double lo_ = 0, double hi_ = 0, bool wrap_ = false,
                    std::string_view also_ = {}, double quantum_ = 1)
      : param(param_), instance(instance_), lo(lo_), hi(hi_), wrap(wrap_), also(also_), quantum(quantum_) {}
  std::string_view param;
  int instance = 0;
  double lo = 0, hi = 0;        // used when lo < hi; else the table's
  bool wrap = false;            // degrees taken modulo 360 when applied
  std::string_view also;
  // An integer setting's resolution in the firmware's arithmetic: rounded to
  // a multiple of it, stepped by it (Rotorflight's swash_phase acts in whole
  // degrees: 10).
  double quantum = 1;
};

// A discrete choice of the fit (a swash type, an arcsine on or off) with the
// settings it starts from and the ones it tunes; derive() sets what follows
// from the others (a cyclic limit from the workspace and the gain) after
// every change.
template <class P>
struct Variant {
  std::string name;
  P start;
  Wiring wiring{0, 1, 2, 3};
  std::vector<Tunable> tunables;
  void (*derive)(P&, const Mechanism&, double gain) = nullptr;
};

// ------------------------------------------------------------ a stack's interface
// What every stack's namespace declares over its own Params (Prepared: what
// prepare() computes once for drive(); an empty struct where nothing is):
//   parameters(): the one parameter table (name, member, unit, range,
//     integer or real, default, scale), also found from a Params by
//     argument-dependent lookup (generic code);
//   layout(): the servo azimuths the law implies;
//   settings(): the table's rows as (name, value), the type's servos only;
//   from_settings(): every known name applied to a copy of `base`; throws
//     std::invalid_argument on a known name with a value outside the table's
//     range or a non-integer for an integer parameter, and on an unknown name
//     unless ignore_unknown;
//   settings_text(): a comment naming the stack's kCheckedAgainst, then the
//     settings in the stack's own syntax; notes(): the comment lines of a
//     settings file;
//   supports(): whether the stack can drive this many servos (why not in
//     *why);
//   interpret(): the stack's inputs for a command (collective, blade pitch
//     and roll cyclic, rad) under the interpretation k;
//   prepare() and drive(): the arm angle on each output (through cal) and
//     whether a limit acted; drive returns the output count;
//   cyclic_limit(): the stack's cyclic limit as blade cyclic (rad) at gain;
//   defaults(): the settings a setup procedure gives this mechanism;
//   variants(): the fit's variants from those defaults.
// Each stack's header says what its own are.
struct NothingPrepared {};  // the Prepared of a stack whose drive() needs nothing computed beforehand
#define SWASHPLATE_STACK_INTERFACE(Prepared)                                                           \
  std::span<const Param<Params>> parameters();                                                         \
  inline std::span<const Param<Params>> parameters(const Params&) { return parameters(); }            \
  ServoLayout layout(const Params& p) noexcept;                                                        \
  Settings settings(const Params& p);                                                                  \
  Params from_settings(const Settings& s, const Params& base = {}, bool ignore_unknown = false);       \
  std::string settings_text(const Params& p);                                                          \
  std::vector<std::string> notes(const Params& p);                                                     \
  bool supports(const Params& p, int servo_count, std::string* why);                                   \
  StackInputs interpret(const Params& p, const Interpretation& k, double collective, double pitch,     \
                        double roll) noexcept;                                                         \
  Prepared prepare(const Params& p) noexcept;                                                          \
  int drive(const Params& p, const Prepared& f, const StackInputs& in, const Calibrations& cal,        \
            PerServo<double>& angle, bool& limited) noexcept;                                          \
  double cyclic_limit(const Params& p, double gain) noexcept;                                          \
  Defaults<Params> defaults(const Params& base, const Mechanism& m);                                   \
  std::vector<Variant<Params>> variants(const Defaults<Params>& d, const Mechanism& m);

}  // namespace swashplate::stacks
