// ArduPilot's swashplate law, its parameter table, `.param` text and setup
// procedure (stacks/ardupilot.hpp, docs/flight_stacks.md). Written from the
// stack's formulas; no code of theirs.
#include "swashplate/stacks/ardupilot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>

#include "stack_detail.hpp"

namespace swashplate::stacks::ardupilot {

namespace {

using detail::clamp;

// The firmware's literal constants: sin(50 deg) and 1/(50 deg in rad), as
// written in get_linear_servo_output.
constexpr double kLinHeight = 0.766044;
constexpr double kLinScale = 1.145916;

// Each named type's servos: ArduPilot angle (deg, clockwise from the
// nose), factor scale, collective factor and offset (add_servo_angle,
// add_servo_raw and calculate in configure()), and whether the factors are
// a rigid tilt at those angles. H3 generic takes its angles from the
// parameters; H1's servos are roll, pitch (centred at 0.5) and collective.
struct TypeServos {
  int count;
  double angle[4], scale[4], collective[4], offset[4];
  bool geometric;
};
constexpr double kR2 = 1.4142135623730951;  // sqrt(2): H3_140's 1:1 mix
constexpr TypeServos kTypeServos[] = {
    /* h3 */ {3, {-60, 60, 180, 0}, {1, 1, 1, 0}, {1, 1, 1, 0}, {0, 0, 0, 0}, true},
    /* h1 */ {3, {-90, 0, 0, 0}, {1, 1, 0, 0}, {0, 0, 1, 0}, {0.5, 0.5, 0, 0}, false},
    /* h3_140 */ {3, {-45, 45, 180, 0}, {kR2, kR2, 1, 0}, {1, 1, 1, 0}, {0, 0, 0, 0}, false},
    /* h3_120 */ {3, {-60, 60, 180, 0}, {1, 1, 1, 0}, {1, 1, 1, 0}, {0, 0, 0, 0}, true},
    /* h4_90 */ {4, {-90, 90, 180, 0}, {1, 1, 1, 1}, {1, 1, 1, 1}, {0, 0, 0, 0}, true},
    /* h4_45 */ {4, {-45, 45, -135, 135}, {1, 1, 1, 1}, {1, 1, 1, 1}, {0, 0, 0, 0}, true},
};

const TypeServos& type_servos(SwashType t) { return kTypeServos[std::size_t(t)]; }
int servo_count(SwashType t) { return type_servos(t).count; }

// The type's servo angles (deg, clockwise): H3 generic's are its parameters.
std::array<double, 4> type_angles(const Params& p) {
  const TypeServos& s = type_servos(p.swash_type);
  std::array<double, 4> a{s.angle[0], s.angle[1], s.angle[2], s.angle[3]};
  if (p.swash_type == SwashType::h3) a = {p.h3_servo1_pos_deg, p.h3_servo2_pos_deg, p.h3_servo3_pos_deg, 0};
  return a;
}

// H_SW_H3_SV1..3_POS as one indexed row: instance i of the three members.
double& h3_position(Params& p, int i) {
  return i == 0 ? p.h3_servo1_pos_deg : i == 1 ? p.h3_servo2_pos_deg : p.h3_servo3_pos_deg;
}
const double& h3_position(const Params& p, int i) { return h3_position(const_cast<Params&>(p), i); }

// The table (STACK_PARAM: name, instances, kind, member, unit, si, lo, hi,
// step, group, number, active, defaults, meaning).
constexpr Param<Params> kTable[] = {
    STACK_PARAM("H_SW_TYPE", 1, integer, p.swash_type, "", 0, 0, 5, 1, 0, i, 1, (3),
                "swash type: 0 H3 generic, 1 H1, 2 H3_140, 3 H3_120, 4 H4_90, 5 H4_45"),
    STACK_PARAM("H_SW_COL_DIR", 1, boolean, p.collective_reversed, "", 0, 0, 1, 1, 0, i, 1, (0),
                "collective direction: 0 normal, 1 reversed"),
    STACK_PARAM("H_SW_LIN_SVO", 1, boolean, p.linear_servo, "", 0, 0, 1, 1, 0, i, 1, (0),
                "servo linearisation: the arcsine of 50 deg of arm throw"),
    STACK_PARAM("H_SW_H3_SV#_POS", 3, integer, h3_position(p, i), "deg", kDeg, -180, 180, 1, 0, i + 1, 3, (-60, 60, 180),
                "H3 generic: servo #'s angle, clockwise from the nose"),
    STACK_PARAM("H_SW_PHANG", 1, integer, p.phase_angle_deg, "deg", kDeg, -30, 30, 1, 0, i, 1, (0),
                "phase angle, every type: turns the tilt clockwise"),
    STACK_PARAM("H_CYC_MAX", 1, integer, p.cyclic_max, "cdeg", 0.01 * kDeg, 0, 4500, 1, 0, i, 1, (2500),
                "cyclic circle: radius H_CYC_MAX/4500 of the roll-pitch input"),
    STACK_PARAM("H_COL_MIN", 1, integer, p.collective_min_us, "us", 1e-6, 1000, 2000, 10, 0, i, 1, (1250),
                "pulse at collective input 0"),
    STACK_PARAM("H_COL_MAX", 1, integer, p.collective_max_us, "us", 1e-6, 1000, 2000, 10, 0, i, 1, (1750),
                "pulse at collective input 1"),
    STACK_PARAM("H_COL_ANG_MIN", 1, real, p.collective_min_deg, "deg", kDeg, -90, 90, 1, 0, i, 1, (-90),
                "blade pitch at H_COL_MIN (-90: not set; documented -20..0)"),
    STACK_PARAM("H_COL_ANG_MAX", 1, real, p.collective_max_deg, "deg", kDeg, -90, 90, 1, 0, i, 1, (90),
                "blade pitch at H_COL_MAX (90: not set; documented 5..20)"),
    STACK_PARAM("SERVO#_TRIM", 4, integer, p.servo[i].trim_us, "us", 1e-6, 800, 2200, 5, 1, p.servo[i].channel,
                servo_count(p.swash_type), (1500), "the swash servo's centre pulse (# its output channel)"),
    STACK_PARAM("SERVO#_REVERSED", 4, boolean, p.servo[i].reversed, "", 0, 0, 1, 1, 1, p.servo[i].channel,
                servo_count(p.swash_type), (0), "the swash servo's output reversed"),
};

}  // namespace

Params::Params() { detail::set_defaults(parameters(), *this); }

std::span<const Param<Params>> parameters() { return kTable; }

Factors factors(const Params& p) noexcept {
  Factors f;
  const double phase = clamp(p.phase_angle_deg, -30.0, 30.0);
  const TypeServos& s = type_servos(p.swash_type);
  const std::array<double, 4> angle = type_angles(p);
  f.count = s.count;
  for (int i = 0; i < s.count; ++i) {
    // add_servo_angle(scale, angle, collective): the 0.45 is add_servo_raw's;
    // H1's collective servo is add_servo_raw(collective only).
    f.roll[i] = s.scale[i] == 0 ? 0.0 : 0.45 * s.scale[i] * std::cos((angle[std::size_t(i)] + 90.0 - phase) * kDeg);
    f.pitch[i] = s.scale[i] == 0 ? 0.0 : 0.45 * s.scale[i] * std::cos((angle[std::size_t(i)] - phase) * kDeg);
    f.collective[i] = s.collective[i];
    f.offset[i] = s.offset[i];  // calculate(): H1's cyclic servos centre at 0.5
  }
  return f;
}

void mix(const Params& p, const Factors& f, const Inputs& in, const Calibrations& cal, Outputs& out) noexcept {
  out = Outputs{};
  out.count = f.count;

  // move_actuators: the cyclic circle, then the collective clamp and scale.
  double r = in.roll, q = in.pitch;
  const double radius = p.cyclic_max / 4500.0;
  const double total = std::hypot(q, r);
  if (total > radius) {
    const double ratio = radius / total;
    r *= ratio;
    q *= ratio;
    out.cyclic_limited = true;
  }
  out.roll = r;
  out.pitch = q;
  const double c = clamp(in.collective, 0.0, 1.0);
  out.collective = c;
  out.blade_collective_rad = (p.collective_min_deg + c * (p.collective_max_deg - p.collective_min_deg)) * kDeg;
  double cs = c * (p.collective_max_us - p.collective_min_us) * 0.001 + (p.collective_min_us - 1000.0) * 0.001;
  if (p.collective_reversed) cs = 1.0 - cs;  // AP_MotorsHeli_Swash::calculate
  out.collective_scaled = cs;

  for (int i = 0; i < f.count; ++i) {
    const double m = f.roll[i] * r + f.pitch[i] * q + f.collective[i] * cs + f.offset[i];
    out.mixed[i] = m;
    double n = 2.0 * m - 1.0;
    if (p.linear_servo) n = std::asin(kLinHeight * clamp(n, -1.0, 1.0)) * kLinScale;
    out.normalised[i] = n;

    // rc_write then SRV_Channels::set_output_pwm_trimmed; swash servos have
    // their endpoints forced to 1000..2000 us.
    const ServoChannel& ch = p.servo[i];
    const double raw = 1500.0 + 500.0 * n;
    const double trimmed = ch.reversed ? 1500.0 - raw + ch.trim_us : raw - 1500.0 + ch.trim_us;
    out.pulse_us[i] = clamp(trimmed, 1000.0, 2000.0);
    // The firmware truncates raw to an integer (a negative raw, undefined in
    // the firmware's cast, is taken as 0 here).
    const double raw_int = raw > 0.0 ? std::trunc(std::min(raw, 65535.0)) : 0.0;
    const double trim_int = std::trunc(ch.trim_us);
    const double t_int = ch.reversed ? 1500.0 - raw_int + trim_int : raw_int - 1500.0 + trim_int;
    out.pulse_firmware_us[i] = static_cast<int>(clamp(t_int, 1000.0, 2000.0));
  }
  pulse_angles(f.count, out.pulse_us, cal, out.angle_rad);
}

ServoLayout layout(const Params& p) noexcept {
  ServoLayout l;
  const TypeServos& s = type_servos(p.swash_type);
  const std::array<double, 4> angle = type_angles(p);
  l.count = s.count;
  l.geometric = s.geometric;
  for (int i = 0; i < s.count; ++i) l.azimuth[i] = -angle[std::size_t(i)] * kDeg;  // clockwise -> our counter-clockwise
  return l;
}

// The table's: settings() and from_settings().
SWASHPLATE_STACK_TABLE_SETTINGS()

std::string print_param_file(const Settings& s) {
  std::string out;
  bool generic = false;
  for (const Setting& x : s) {
    if (x.name == "H_SW_TYPE") generic = x.value == static_cast<double>(SwashType::h3);
    // The firmware shows the H3 generic positions only once H_SW_TYPE = 0 is
    // set: H_SW_TYPE comes first, and the positions need a second pass.
    if (x.name == "H_SW_H3_SV1_POS" && generic)
      out += "# H_SW_TYPE = 0 must be written, and the parameters refreshed, before H_SW_H3_SV1..3_POS appear:\n"
             "# load this file, refresh, and load it again\n";
    out += x.name + "," + detail::value_text(x) + "\n";
  }
  return out;
}

Settings parse_param_file(std::string_view text) {
  using namespace detail;
  Settings out;
  for_each_line(text, [&](int number, std::string_view line) {
    std::string_view name, value;
    const std::size_t comma = line.find(',');
    if (comma != std::string_view::npos) {
      name = trim(line.substr(0, comma));
      value = trim(line.substr(comma + 1));
    } else {
      const auto w = words(line);
      if (w.size() != 2) fail_line(number, "expected NAME,VALUE", line);
      name = w[0];
      value = w[1];
    }
    if (!is_upper_name(name)) fail_line(number, "not an ArduPilot parameter name (A-Z, 0-9, _; at most 16)", line);
    double v = 0;
    if (!parse_number(value, v)) fail_line(number, "expected a finite number after the name", line);
    out.push_back({std::string(name), v, is_integral(v)});
  });
  return out;
}

// ---------------------------------------------------------------- for the fit

std::string settings_text(const Params& p) {
  return "# checked against " + std::string(kCheckedAgainst) + "\n" + print_param_file(settings(p));
}

std::vector<std::string> notes(const Params&) { return {}; }

bool supports(const Params&, int, std::string*) { return true; }

StackInputs interpret(const Params& p, const Interpretation& k, double collective, double pitch, double roll) noexcept {
  const double lo = p.collective_min_deg * kDeg, hi = p.collective_max_deg * kDeg;
  StackInputs in;
  in.pitch = pitch / k.gain;
  in.roll = roll / k.gain;
  in.collective = (collective - lo) / (hi - lo);
  return in;
}

Factors prepare(const Params& p) noexcept { return factors(p); }

int drive(const Params& p, const Factors& f, const StackInputs& in, const Calibrations& cal, PerServo<double>& angle,
          bool& limited) noexcept {
  Outputs out;
  mix(p, f, Inputs{in.roll, in.pitch, in.collective}, cal, out);
  limited = out.cyclic_limited;
  for (int j = 0; j < out.count; ++j) {
    const ServoChannel& ch = p.servo[j];
    const double n = 2.0 * out.mixed[j] - 1.0;
    if (p.linear_servo && std::abs(n) > 1.0) limited = true;
    const double raw = 1500.0 + 500.0 * out.normalised[j];
    const double trimmed = ch.reversed ? 1500.0 - raw + ch.trim_us : raw - 1500.0 + ch.trim_us;
    if (trimmed < 1000.0 || trimmed > 2000.0) limited = true;
    angle[j] = p.continuous_pulse ? out.angle_rad[j] : pulse_to_angle(cal[j], out.pulse_firmware_us[j]);
  }
  return out.count;
}

void relax(Params& p) noexcept { p.continuous_pulse = true; }

void before_output_cast(Params& p) noexcept { p.continuous_pulse = true; }

double cyclic_limit(const Params& p, double gain) noexcept { return p.cyclic_max / 4500.0 * gain; }

namespace {

constexpr double kNearLayout = 10.0 * kDeg;  // a named layout this close to the servos is the one a user picks

// H_CYC_MAX from the workspace: 4500 A / k.
void derive_cyclic_limit(Params& p, const Mechanism& m, double gain) {
  p.cyclic_max = std::clamp(std::floor(4500.0 * m.workspace_cyclic / gain), 0.0, 4500.0);
}

}  // namespace

Defaults<Params> defaults(const Params& base, const Mechanism& m) {
  Defaults<Params> d{base};
  Params& p = d.params;
  const SwashType types3[] = {SwashType::h3_120, SwashType::h3_140};
  const SwashType types4[] = {SwashType::h4_90, SwashType::h4_45};
  double best = std::numeric_limits<double>::infinity();
  for (SwashType t : m.servo_count == 3 ? std::span<const SwashType>(types3) : std::span<const SwashType>(types4)) {
    Params q = p;
    q.swash_type = t;
    Wiring w;
    const double mismatch = nearest_wiring(layout(q), m, w);
    if (mismatch < best) best = mismatch, d.wiring = w, p.swash_type = t;
  }
  if (m.servo_count == 3 && best > kNearLayout) {
    // No named layout fits: H3 generic at the measured azimuths (integer degrees, clockwise).
    p.swash_type = SwashType::h3;
    for (int j = 0; j < 3; ++j) h3_position(p, j) = std::round(std::remainder(-m.azimuth[j], 2 * kPi) / kDeg);
    d.wiring = {0, 1, 2, 3};
  }
  p.collective_reversed = m.collective_sign < 0;
  p.collective_min_deg = -m.collective_max / kDeg;
  p.collective_max_deg = m.collective_max / kDeg;
  for (int j = 0; j < m.servo_count; ++j) p.servo[j].reversed = m.reverse[d.wiring[j]];
  return d;
}

std::vector<Variant<Params>> variants(const Defaults<Params>& d, const Mechanism& m) {
  std::vector<Variant<Params>> out;
  const bool generic = d.params.swash_type == SwashType::h3;
  for (int lin : m.linear_only ? std::vector<int>{0} : std::vector<int>{0, 1})
    for (int as_generic : (m.servo_count == 3 && !generic) ? std::vector<int>{0, 1} : std::vector<int>{generic ? 1 : 0}) {
      Variant<Params> v;
      v.start = d.params;
      v.wiring = d.wiring;
      v.start.linear_servo = lin != 0;
      std::string type = as_generic ? "H3 generic" : "";
      if (as_generic) {
        // From the measured azimuths of the wired servos turned by the head's
        // phase (clockwise, integer degrees), on the same wiring.
        v.start.swash_type = SwashType::h3;
        for (int j = 0; j < 3; ++j)
          h3_position(v.start, j) =
              std::round(std::remainder(-(m.azimuth[std::size_t(d.wiring[j])] + m.head_phase), 2 * kPi) / kDeg);
        v.start.phase_angle_deg = 0;
      } else {
        // H_SW_PHANG = delta turns the factors' angles as servos at azimuth + delta.
        v.start.phase_angle_deg = clamp(std::round(m.head_phase / kDeg), -30.0, 30.0);
      }
      if (!as_generic) {
        switch (d.params.swash_type) {
          case SwashType::h3_120: type = "H3_120"; break;
          case SwashType::h3_140: type = "H3_140"; break;
          case SwashType::h4_90: type = "H4_90"; break;
          case SwashType::h4_45: type = "H4_45"; break;
          default: type = "?"; break;
        }
      }
      v.name = "H_SW_TYPE " + type + ", H_SW_LIN_SVO " + std::to_string(lin);
      if (as_generic)
        for (int j = 0; j < 3; ++j) v.tunables.push_back({"H_SW_H3_SV#_POS", j});
      else
        v.tunables.push_back({"H_SW_PHANG"});
      v.tunables.push_back({"H_COL_MIN"});
      v.tunables.push_back({"H_COL_MAX"});
      for (int j = 0; j < m.servo_count; ++j) v.tunables.push_back({"SERVO#_TRIM", j});
      v.derive = derive_cyclic_limit;
      out.push_back(std::move(v));
    }
  return out;
}

}  // namespace swashplate::stacks::ardupilot
