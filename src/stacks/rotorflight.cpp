// Rotorflight's swashplate law, its parameter table, CLI text and setup
// procedure (stacks/rotorflight.hpp, docs/flight_stacks.md). Written from
// the stack's formulas; no code of theirs.
#include "swashplate/stacks/rotorflight.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <stdexcept>

#include "stack_detail.hpp"

namespace swashplate::stacks::rotorflight {

namespace {

using detail::clamp;

constexpr const char* kTypeNames[] = {"NONE", "PASSTHROUGH", "CP120", "CP135", "CP140", "FP90L", "FP90V"};
constexpr const char* kInputNames[] = {"SR", "SP", "SC"};
constexpr const char* kTrimNames[] = {"roll", "pitch", "collective"};
constexpr const char* kTiltNames[] = {"pos", "neg"};

int servo_count(SwashType t) {
  switch (t) {
    case SwashType::none:
      return 0;
    case SwashType::fp90l:
    case SwashType::fp90v:
      return 2;
    case SwashType::passthrough:
    case SwashType::cp120:
    case SwashType::cp135:
    case SwashType::cp140:
      return 3;
  }
  return 0;
}

// Indexed rows over separate members: the trims, the tilt corrections, the mixer inputs.
double& trim_of(Params& p, int i) { return i == 0 ? p.swash_roll_trim : i == 1 ? p.swash_pitch_trim : p.swash_collective_trim; }
const double& trim_of(const Params& p, int i) { return trim_of(const_cast<Params&>(p), i); }
double& tilt(Params& p, int i) { return i == 0 ? p.collective_tilt_correction_pos : p.collective_tilt_correction_neg; }
const double& tilt(const Params& p, int i) { return tilt(const_cast<Params&>(p), i); }
MixerInput& input(Params& p, int i) { return i == 0 ? p.roll : i == 1 ? p.pitch : p.collective; }
const MixerInput& input(const Params& p, int i) { return input(const_cast<Params&>(p), i); }

// A servo's flags: bit 0 REV, bit 1 GEO.
double flags(const Servo& s) { return (s.reversed ? 1.0 : 0.0) + (s.geometry_correction ? 2.0 : 0.0); }
struct FlagsRef {
  Servo& s;
  FlagsRef& operator=(double v) {
    const int f = static_cast<int>(v);
    s.reversed = (f & 1) != 0;
    s.geometry_correction = (f & 2) != 0;
    return *this;
  }
};
FlagsRef flags(Servo& s) { return {s}; }

constexpr double kMixerUnit = 12.0 * kDeg / 1000.0;  // of commanded blade pitch

// The table (STACK_PARAM: name, instances, kind, member, unit, si, lo, hi,
// step, group, number, active, defaults, meaning).
constexpr Param<Params> kTable[] = {
    STACK_PARAM("swash_type", 1, integer, p.swash_type, "", 0, 0, 6, 1, 0, i, 1, (2),
                "0 NONE, 1 PASSTHROUGH, 2 CP120, 3 CP135, 4 CP140, 5 FP90L, 6 FP90V"),
    STACK_PARAM("swash_ring", 1, integer, p.swash_ring, "percent", 0, 0, 100, 1, 0, i, 1, (100),
                "cyclic ring: radius sqrt(2) - ring (sqrt(2) - 1)/100 (0: off)"),
    STACK_PARAM("swash_phase", 1, integer, p.swash_phase, "decidegree", 0.1 * kDeg, -1800, 1800, 10, 0, i, 1, (0),
                "phase: turns the tilt clockwise"),
    STACK_PARAM("swash_#_trim", 3, integer, trim_of(p, i), "mixer unit", kMixerUnit, -1000, 1000, 2, 0, kTrimNames[i], 3, (0),
                "trim added after the rate"),
    STACK_PARAM("swash_pitch_limit", 1, integer, p.swash_pitch_limit, "mixer unit", kMixerUnit, 0, 3000, 10, 0, i, 1, (0),
                "total pitch limit: cyclic <= limit - |collective| (0: off)"),
    STACK_PARAM("swash_geo_correction", 1, integer, p.swash_geo_correction, "per mille", 0, -125, 125, 2, 0, i, 1, (0),
                "collective asymmetry: SC (1 + g) above 0, SC (1 - g) below (the configurator shows value/5)"),
    STACK_PARAM("collective_tilt_correction_#", 2, integer, tilt(p, i), "percent", 0, -100, 100, 1, 0, kTiltNames[i], 2,
                (0, 10), "collective scaled by 1 + b |cyclic|^2 (pos: SC > 0, neg: SC <= 0)"),
    STACK_PARAM("mixer.#.min", 3, integer, input(p, i).min, "mixer unit", kMixerUnit, -2500, 2500, 10, 1, kInputNames[i], 3,
                (-1250), "mixer input # lower limit"),
    STACK_PARAM("mixer.#.max", 3, integer, input(p, i).max, "mixer unit", kMixerUnit, -2500, 2500, 10, 1, kInputNames[i], 3,
                (1250), "mixer input # upper limit"),
    STACK_PARAM("mixer.#.rate", 3, integer, input(p, i).rate, "per mille", 0, -10000, 10000, 2, 1, kInputNames[i], 3,
                (250), "mixer input # rate (its sign: the control direction)"),
    STACK_PARAM("servo.#.mid", 4, integer, p.servo[i].mid_us, "us", 1e-6, 50, 2500, 2, 2, i + 1, servo_count(p.swash_type),
                (1500), "servo # centre pulse"),
    STACK_PARAM("servo.#.min", 4, integer, p.servo[i].min_us, "us", 1e-6, -1000, 0, 2, 2, i + 1, servo_count(p.swash_type),
                (-700), "servo # lower travel from mid"),
    STACK_PARAM("servo.#.max", 4, integer, p.servo[i].max_us, "us", 1e-6, 0, 1000, 2, 2, i + 1, servo_count(p.swash_type),
                (700), "servo # upper travel from mid"),
    STACK_PARAM("servo.#.rneg", 4, integer, p.servo[i].rneg_us, "us", 1e-6, 50, 1000, 2, 2, i + 1, servo_count(p.swash_type),
                (500), "servo # pulse per unit of negative mixer output"),
    STACK_PARAM("servo.#.rpos", 4, integer, p.servo[i].rpos_us, "us", 1e-6, 50, 1000, 2, 2, i + 1, servo_count(p.swash_type),
                (500), "servo # pulse per unit of positive mixer output"),
    STACK_PARAM("servo.#.rate", 4, integer, p.servo[i].rate_hz, "Hz", 1, 25, 5000, 1, 2, i + 1, servo_count(p.swash_type),
                (333), "servo # update rate"),
    STACK_PARAM("servo.#.speed", 4, integer, p.servo[i].speed, "", 0, 0, 60000, 1, 2, i + 1, servo_count(p.swash_type),
                (0), "servo # speed limit (not modelled)"),
    STACK_PARAM("servo.#.flags", 4, integer, flags(p.servo[i]), "", 0, 0, 3, 1, 2, i + 1, servo_count(p.swash_type),
                (0), "servo # flags: bit 0 REV, bit 1 GEO"),
};

// The fields of a CLI line's group ("mixer.#." or "servo.#."), from the table.
std::vector<std::string_view> fields(std::string_view prefix) {
  std::vector<std::string_view> out;
  for (const Param<Params>& row : kTable)
    if (row.name.substr(0, prefix.size()) == prefix) out.push_back(row.name.substr(prefix.size()));
  return out;
}

// Case-insensitive equality (the CLI's strcasecmp).
bool iequal(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto lower = [](char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

bool is_lower_name(std::string_view s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

}  // namespace

Params::Params() { detail::set_defaults(parameters(), *this); }

std::span<const Param<Params>> parameters() { return kTable; }

double asin_approx(double x) noexcept {
  // Abramowitz & Stegun 4.4.45: acos|x| = sqrt(1 - |x|) (a0 + a1|x| + a2|x|^2 + a3|x|^3).
  const double a0 = 1.5707288, a1 = -0.2121144, a2 = 0.0742610, a3 = -0.0187293;
  const double z = std::fabs(x);
  const double y = std::sqrt(std::max(0.0, 1.0 - z)) * (a0 + z * (a1 + z * (a2 + z * a3)));
  const double acos_x = x < 0 ? kPi - y : y;
  return 0.5 * kPi - acos_x;
}

double geometry_correction(double x, bool firmware_asin) noexcept {
  const double height = clamp(x * 0.7660444431, -1.0, 1.0);
  return (firmware_asin ? asin_approx(height) : std::asin(height)) * 1.14591559026;
}

void mix(const Params& p, const Inputs& in, const Calibrations& cal, Outputs& out) noexcept {
  out = Outputs{};
  const int count = servo_count(p.swash_type);
  out.count = count;

  // mixerApplyInputLimit
  double SR = clamp(in.roll, p.roll.min / 1000.0, p.roll.max / 1000.0);
  double SP = clamp(in.pitch, p.pitch.min / 1000.0, p.pitch.max / 1000.0);
  double SC = clamp(in.collective, p.collective.min / 1000.0, p.collective.max / 1000.0);
  out.roll_limited = SR;
  out.pitch_limited = SP;
  out.collective_limited = SC;

  // mixerInitConfig, with validateAndFixMixerConfig's floor on the limit.
  double limit_units = p.swash_pitch_limit;
  if (limit_units > 0) {
    limit_units = std::max(limit_units, std::fabs(p.collective.max) + 500.0);
    limit_units = std::max(limit_units, std::fabs(p.collective.min) + 500.0);
  }
  const double total_limit = limit_units > 0 ? limit_units / 1000.0 : 0.0;
  const double ring = p.swash_ring > 0 ? 1.4142135623 - p.swash_ring * 0.004142135623 : 0.0;
  out.total_pitch_limit = total_limit;
  out.ring_radius = ring;

  // mixerUpdateCollective (TTA not modelled)
  double cyclic_limit = 0.0;
  if (total_limit > 0) cyclic_limit = std::max(total_limit - std::fabs(SC), 0.0);
  out.cyclic_limit = cyclic_limit;

  // mixerUpdateCyclic
  double factor = 1.0;
  if (ring > 0 || total_limit > 0) {
    if (ring > 0) {
      const double maxR = std::max(std::fabs(SR < 0 ? p.roll.min : p.roll.max), 10.0) / 1000.0;
      const double maxP = std::max(std::fabs(SP < 0 ? p.pitch.min : p.pitch.max), 10.0) / 1000.0;
      const double d = std::hypot(SR / (maxR * ring), SP / (maxP * ring));
      if (d > 1.0) factor = 1.0 / d;
    }
    if (total_limit > 0) {
      const double cyclic = std::hypot(SR, SP) * factor;
      if (cyclic > cyclic_limit) factor *= cyclic_limit / cyclic;
    }
    if (factor < 1.0) {
      SP *= factor;
      SR *= factor;
    }
  }
  out.limit_factor = factor;
  if (p.swash_phase != 0) {
    // DECIDEGREES_TO_RADIANS on an int16_t: (angle / 10) in integers, then degrees.
    const double ph = (p.exact_phase ? p.swash_phase * 0.1 : double(static_cast<int>(p.swash_phase) / 10)) * kDeg;
    const double P = SP, R = SR;
    SP = P * std::cos(ph) - R * std::sin(ph);
    SR = P * std::sin(ph) + R * std::cos(ph);
  }
  out.roll = SR;
  out.pitch = SP;

  // mixerUpdateSwash
  SR *= p.roll.rate / 1000.0;
  SP *= p.pitch.rate / 1000.0;
  SC *= p.collective.rate / 1000.0;
  const double g = p.swash_geo_correction / 1000.0;
  if (g != 0) SC = SC > 0 ? SC + SC * g : SC - SC * g;
  const double beta = SC > 0 ? p.collective_tilt_correction_pos / 100.0 : -p.collective_tilt_correction_neg / 100.0;
  SC *= clamp(1.0 + beta * (SR * SR + SP * SP), 0.0, 2.0);
  SR += p.swash_roll_trim / 1000.0;
  SP += p.swash_pitch_trim / 1000.0;
  SC += p.swash_collective_trim / 1000.0;
  out.roll_mixer = SR;
  out.pitch_mixer = SP;
  out.collective = SC;

  PerServo<double>& s = out.mixer_output;
  switch (p.swash_type) {
    case SwashType::cp120:
      s[0] = 0.5 * SC - SP;
      s[1] = 0.5 * SC + 0.86602540 * SR + 0.5 * SP;
      s[2] = 0.5 * SC - 0.86602540 * SR + 0.5 * SP;
      break;
    case SwashType::cp135:
      s[0] = 0.5 * SC - SP;
      s[1] = 0.5 * SC + SR + SP;
      s[2] = 0.5 * SC - SR + SP;
      break;
    case SwashType::cp140:
      s[0] = 0.5 * SC - SP;
      s[1] = 0.5 * SC + 0.866025 * SR + SP;
      s[2] = 0.5 * SC - 0.866025 * SR + SP;
      break;
    case SwashType::fp90l:
      s[0] = SP;
      s[1] = SR;
      break;
    case SwashType::fp90v:
      s[0] = 0.70710678 * SR + 0.70710678 * SP;
      s[1] = -0.70710678 * SR + 0.70710678 * SP;
      break;
    case SwashType::passthrough:
      s[0] = SP;
      s[1] = SR;
      s[2] = SC;
      break;
    case SwashType::none:
      break;
  }

  // servoUpdate (speed limits not modelled)
  for (int i = 0; i < count; ++i) {
    const Servo& sv = p.servo[i];
    double x = s[i];
    if (sv.geometry_correction) x = geometry_correction(x, p.firmware_asin);
    out.servo_input[i] = x;
    if (sv.reversed) x = -x;
    const double scale = x > 0 ? sv.rpos_us : sv.rneg_us;
    out.pulse_us[i] = sv.mid_us + clamp(scale * x, sv.min_us, sv.max_us);
  }
  pulse_angles(count, out.pulse_us, cal, out.angle_rad);
}

ServoLayout layout(const Params& p) noexcept {
  ServoLayout l;
  l.count = servo_count(p.swash_type);
  const auto set = [&](std::initializer_list<double> deg) {
    int i = 0;
    for (double a : deg) l.azimuth[i++] = a * kDeg;
  };
  switch (p.swash_type) {
    case SwashType::cp120:
      set({0.0, 120.0, -120.0});
      l.geometric = true;
      break;
    case SwashType::cp135:
      set({0.0, 135.0, -135.0});
      break;
    case SwashType::cp140:
      set({0.0, 140.0, -140.0});
      break;
    case SwashType::fp90l:
      set({180.0, 90.0});
      l.geometric = true;
      break;
    case SwashType::fp90v:
      set({135.0, -135.0});
      l.geometric = true;
      break;
    case SwashType::passthrough:
    case SwashType::none:
      break;
  }
  const bool pitch_flip = p.pitch.rate < 0, roll_flip = p.roll.rate < 0;
  if (p.swash_type != SwashType::passthrough) {
    for (int i = 0; i < l.count; ++i) {
      double a = l.azimuth[i];
      if (pitch_flip) a = kPi - a;
      if (roll_flip) a = -a;
      l.azimuth[i] = std::remainder(a, 2.0 * kPi);
    }
  }
  // The geometric rates must be equal in size for a rigid tilt.
  if (std::fabs(p.pitch.rate) != std::fabs(p.roll.rate)) l.geometric = false;
  return l;
}


Settings settings(const Params& p) { return detail::settings(parameters(), p); }

Params from_settings(const Settings& s, const Params& base, bool ignore_unknown) {
  Params p = detail::from_settings(parameters(), kLabel, s, base, ignore_unknown);
  // Mixer inputs are checked as groups (min <= max) after all are applied.
  for (const MixerInput* in : {&p.roll, &p.pitch, &p.collective})
    if (in->min > in->max)
      throw std::invalid_argument("a Rotorflight mixer input has min " + detail::format_number(in->min) + " > max " +
                                  detail::format_number(in->max));
  return p;
}

std::string print_cli(const Settings& s) {
  using detail::value_text;
  std::string out;
  // Groups: mixer.<IN>.{min,max,rate} and servo.<N>.{8 fields}, printed at
  // the position of their first member.
  std::vector<bool> done(s.size(), false);
  const auto find = [&](const std::string& name) -> const Setting* {
    for (std::size_t j = 0; j < s.size(); ++j)
      if (s[j].name == name) {
        done[j] = true;
        return &s[j];
      }
    return nullptr;
  };
  // A group's line: `head index v1 v2 ...` from the settings prefix.index.field.
  const auto group = [&](const std::string& n, std::string_view prefix, const std::string& head) {
    const std::size_t dot = n.find('.', prefix.size());
    if (dot == std::string::npos) throw std::invalid_argument("not a Rotorflight " + head + " setting: " + n);
    const std::string index = n.substr(prefix.size(), dot - prefix.size());
    std::string line = head + " " + index;
    std::string pattern(prefix);
    pattern += "#.";
    for (std::string_view field : fields(pattern)) {
      // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on chains of operator+.
      std::string key(prefix);
      key += index;
      key += '.';
      key += field;
      const Setting* x = find(key);
      if (!x) throw std::invalid_argument(head + " " + index + " lacks its " + std::string(field));
      Setting v = *x;
      v.integer = true;
      line += ' ';
      line += value_text(v);
    }
    out += line + "\n";
  };
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (done[i]) continue;
    const std::string& n = s[i].name;
    if (n.rfind("mixer.", 0) == 0) {
      group(n, "mixer.", "mixer input");
    } else if (n.rfind("servo.", 0) == 0) {
      group(n, "servo.", "servo");
    } else {
      done[i] = true;
      if (n == "swash_type") {
        const double t = s[i].value;
        if (!detail::is_integral(t) || t < 0 || t > 6)
          throw std::invalid_argument("swash_type " + detail::format_number(t) + " has no name");
        out += "set swash_type = " + std::string(kTypeNames[static_cast<int>(t)]) + "\n";
      } else {
        Setting v = s[i];
        v.integer = true;
        out += "set " + n + " = " + value_text(v) + "\n";
      }
    }
  }
  return out + "save\n";
}

Settings parse_cli(std::string_view text) {
  using namespace detail;
  const std::vector<std::string_view> input_fields = fields("mixer.#."), servo_fields = fields("servo.#.");
  Settings out;
  for_each_line(text, [&](int number, std::string_view line) {
    const auto w = words(line);
    const auto integer = [&](std::string_view t, double& v) {
      if (!parse_number(t, v) || !is_integral(v)) fail_line(number, "expected an integer, got \"" + std::string(t) + "\"", line);
    };
    if (w[0] == "set") {
      std::string_view rest = trim(line.substr(3));
      const std::size_t eq = rest.find('=');
      if (eq == std::string_view::npos) fail_line(number, "expected set name = value", line);
      const std::string_view name = trim(rest.substr(0, eq));
      const std::string_view value = trim(rest.substr(eq + 1));
      if (!is_lower_name(name)) fail_line(number, "not a Rotorflight setting name", line);
      if (value.empty()) fail_line(number, "missing value after '='", line);
      double v = 0;
      if (name == "swash_type") {
        int found = -1;
        for (int k = 0; k < 7; ++k)
          if (iequal(value, kTypeNames[k])) found = k;
        if (found < 0) fail_line(number, "swash_type must be one of NONE, PASSTHROUGH, CP120, CP135, CP140, FP90L, FP90V", line);
        v = found;
      } else {
        integer(value, v);
      }
      out.push_back({std::string(name), v, true});
    } else if (w[0] == "mixer") {
      if (w.size() != 2 + 1 + input_fields.size() || w[1] != "input")
        fail_line(number, "expected mixer input NAME min max rate", line);
      std::string input(w[2]);  // the CLI matches input names case-insensitively
      for (char& ch : input)
        if (ch >= 'a' && ch <= 'z') ch = static_cast<char>(ch - 'a' + 'A');
      for (std::size_t k = 0; k < input_fields.size(); ++k) {
        double v = 0;
        integer(w[3 + k], v);
        out.push_back({"mixer." + input + "." + std::string(input_fields[k]), v, true});
      }
    } else if (w[0] == "save" && w.size() == 1) {
      // the CLI's own last line: nothing to read
    } else if (w[0] == "servo") {
      if (w.size() != 2 + servo_fields.size()) fail_line(number, "expected servo N mid min max rneg rpos rate speed flags", line);
      double index = 0;
      integer(w[1], index);
      if (index < 1) fail_line(number, "servo index must be 1 or more", line);
      const std::string prefix = "servo." + format_number(index) + ".";
      for (std::size_t k = 0; k < servo_fields.size(); ++k) {
        double v = 0;
        integer(w[2 + k], v);
        out.push_back({prefix + std::string(servo_fields[k]), v, true});
      }
    } else {
      fail_line(number, "expected a set, mixer input or servo line", line);
    }
  });
  return out;
}

// ---------------------------------------------------------------- for the fit

std::string settings_text(const Params& p) {
  return "# checked against " + std::string(kCheckedAgainst) + "\n" + print_cli(settings(p));
}

std::vector<std::string> notes(const Params&) { return {}; }

bool supports(const Params&, int servo_count, std::string* why) {
  if (servo_count == 3) return true;
  if (why) *why = "Rotorflight has no swash type for " + std::to_string(servo_count) + " servos (only 3-servo CCPM)";
  return false;
}

StackInputs interpret(const Params&, const Interpretation&, double collective, double pitch, double roll) noexcept {
  StackInputs in;
  in.pitch = -pitch / kUnit;  // SP > 0 is nose down
  in.roll = roll / kUnit;
  in.collective = collective / kUnit;
  return in;
}

NothingPrepared prepare(const Params&) noexcept { return {}; }

int drive(const Params& p, const NothingPrepared&, const StackInputs& in, const Calibrations& cal, PerServo<double>& angle,
          bool& limited) noexcept {
  Outputs out;
  mix(p, Inputs{in.roll, in.pitch, in.collective}, cal, out);
  limited = out.limit_factor < 1.0 || out.roll_limited != in.roll || out.pitch_limited != in.pitch ||
            out.collective_limited != in.collective;
  for (int j = 0; j < out.count; ++j) {
    const Servo& sv = p.servo[j];
    const double x = sv.reversed ? -out.servo_input[j] : out.servo_input[j];
    const double us = (x > 0 ? sv.rpos_us : sv.rneg_us) * x;
    if (us < sv.min_us || us > sv.max_us) limited = true;
    angle[j] = out.angle_rad[j];
  }
  return out.count;
}

double cyclic_limit(const Params& p, double) noexcept {
  double lim = std::fmin(std::fmin(std::abs(p.roll.min), std::abs(p.roll.max)),
                         std::fmin(std::abs(p.pitch.min), std::abs(p.pitch.max))) /
               1000.0;
  if (p.swash_ring > 0) lim *= 1.4142135623 - p.swash_ring * 0.004142135623;
  return lim * kUnit;
}

namespace {

// Type t on this plate: the direction flips (SP and SR rate signs) and the
// wiring with the smallest azimuth mismatch, written into p and perm;
// returns that mismatch.
double fit_layout(const Mechanism& m, SwashType t, Params& p, Wiring& perm) {
  double best = std::numeric_limits<double>::infinity();
  const double pitch_rate = std::abs(p.pitch.rate), roll_rate = std::abs(p.roll.rate);
  for (double sp : {1.0, -1.0})
    for (double sr : {1.0, -1.0}) {
      Params q = p;
      q.swash_type = t;
      q.pitch.rate = sp * pitch_rate;
      q.roll.rate = sr * roll_rate;
      Wiring w;
      const double mismatch = nearest_wiring(layout(q), m, w);
      if (mismatch < best - 1e-12) best = mismatch, perm = w, p = q;
    }
  return best;
}

void reverse_servos(const Mechanism& m, const Wiring& perm, Params& p) {
  for (int j = 0; j < m.servo_count; ++j) p.servo[j].reversed = m.reverse[perm[j]];
}

// The cyclic limit from the workspace: the SR and SP limits at A (1000
// units = 12 deg), the ring on at 100 (a circle of that radius); the SC
// limits the grid's collective.
void derive_limits(Params& p, const Mechanism& m, double) {
  const double units = std::clamp(std::floor(m.workspace_cyclic / kUnit * 1000.0), 10.0, 2500.0);
  const double coll = std::clamp(std::ceil(m.collective_max / kUnit * 1000.0), 1250.0, 2500.0);
  p.roll.min = p.pitch.min = -units;
  p.roll.max = p.pitch.max = units;
  p.collective.min = -coll;
  p.collective.max = coll;
  p.swash_ring = 100;
}

constexpr SwashType kTypes3[] = {SwashType::cp120, SwashType::cp135, SwashType::cp140};

}  // namespace

Defaults<Params> defaults(const Params& base, const Mechanism& m) {
  Defaults<Params> d{base};
  const Params& p = base;
  double best = std::numeric_limits<double>::infinity();
  for (SwashType t : kTypes3) {
    Params q = p;
    Wiring w;
    const double mismatch = fit_layout(m, t, q, w);
    if (mismatch < best - 1e-12) best = mismatch, d.wiring = w, d.params = q;
  }
  if (m.collective_sign < 0) d.params.collective.rate = -std::abs(d.params.collective.rate);
  reverse_servos(m, d.wiring, d.params);
  return d;
}

std::vector<Variant<Params>> variants(const Defaults<Params>& d, const Mechanism& m) {
  std::vector<Variant<Params>> out;
  // Every 3-servo type (a 140 deg plate may be best on another type's
  // matrix), each with its own flips and wiring, the GEO flags off and on.
  for (SwashType t : kTypes3)
    for (int geo : m.linear_only ? std::vector<int>{0} : std::vector<int>{0, 1}) {
      Variant<Params> v;
      v.start = d.params;
      fit_layout(m, t, v.start, v.wiring);
      reverse_servos(m, v.wiring, v.start);
      for (int j = 0; j < m.servo_count; ++j) v.start.servo[j].geometry_correction = geo != 0;
      v.name = std::string("swash_type ") + kTypeNames[static_cast<int>(t)] +
               (geo ? ", servo GEO flags on" : ", servo GEO flags off");
      // swash_phase in whole degrees (the firmware's resolution).
      v.tunables = {{"swash_phase", 0, 0, 0, false, {}, 10}, {"mixer.#.rate", 0}, {"mixer.#.rate", 1}, {"mixer.#.rate", 2},
                    {"swash_#_trim", 0}, {"swash_#_trim", 1}, {"swash_#_trim", 2}};
      if (!m.linear_only) {
        v.tunables.push_back({"swash_geo_correction"});
        v.tunables.push_back({"collective_tilt_correction_#", 0});
        v.tunables.push_back({"collective_tilt_correction_#", 1});
      } else {
        v.start.swash_geo_correction = 0;
        v.start.collective_tilt_correction_pos = 0;
        v.start.collective_tilt_correction_neg = 0;
      }
      for (int j = 0; j < m.servo_count; ++j) {
        v.tunables.push_back({"servo.#.mid", j});
        if (m.linear_only) {
          // One scale for both signs (rneg = rpos).
          v.tunables.push_back({"servo.#.rneg", j, 0, 0, false, "servo.#.rpos"});
        } else {
          v.tunables.push_back({"servo.#.rneg", j});
          v.tunables.push_back({"servo.#.rpos", j});
        }
      }
      v.derive = derive_limits;
      out.push_back(std::move(v));
    }
  return out;
}

}  // namespace swashplate::stacks::rotorflight
