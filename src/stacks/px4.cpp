// PX4's helicopter allocation law, its parameter table, `param set` text and
// setup procedure (stacks/px4.hpp, docs/flight_stacks.md). Written from the
// stack's formulas; no code of theirs.
#include "swashplate/stacks/px4.hpp"

#include <algorithm>
#include <cmath>

#include "stack_detail.hpp"

namespace swashplate::stacks::px4 {

namespace {

using detail::clamp;

// The table (STACK_PARAM: name, instances, kind, member, unit, si, lo, hi,
// step, group, number, active, defaults, meaning).
constexpr Param<Params> kTable[] = {
    STACK_PARAM("CA_SP0_COUNT", 1, integer, p.servo_count, "", 0, 3, 4, 1, 0, i, 1, (3), "swash servos"),
    STACK_PARAM("CA_SP0_ANG#", 4, real, p.angle_deg[i], "deg", kDeg, 0, 360, 1, 0, i, 4, (0, 140, 220, 0),
                "servo #'s angle, clockwise from the nose"),
    STACK_PARAM("CA_SP0_ARM_L#", 4, real, p.arm_length[i], "", 0, 0, 10, 0.02, 0, i, 4, (1),
                "servo #'s relative arm length (a cyclic gain)"),
    STACK_PARAM("CA_SV_CS#_TRIM", 4, real, p.trim[i], "", 0, -1, 1, 0.005, 0, i, 4, (0),
                "servo #'s trim, of the range [-1, 1] (a control-surface trim, reused)"),
    STACK_PARAM("CA_HELI_PITCH_C#", 5, real, p.pitch_curve[i], "", 0, -1, 1, 0.01, 0, i, 5,
                (-0.05, 0.0725, 0.2, 0.325, 0.45), "collective at thrust #/4, of the range [-1, 1]"),
    STACK_PARAM("CA_MAX_SVO_THROW", 1, real, p.max_servo_throw_deg, "deg", kDeg, 0, 75, 1, 0, i, 1, (0),
                "servo linearisation: the arm's throw at full command (0: off; the default is unverified)"),
};

}  // namespace

Params::Params() { detail::set_defaults(parameters(), *this); }

std::span<const Param<Params>> parameters() { return kTable; }

double pitch_curve(const std::array<double, 5>& y, double thrust) noexcept {
  // interpolateN: the segment index from the truncated position, clamped;
  // constant outside [x_low, x_high] of that segment.
  constexpr int n = 5;
  const double pos = thrust * (n - 1);
  int index = 0;
  if (std::isfinite(pos)) index = static_cast<int>(clamp(std::trunc(pos), 0.0, n - 2.0));
  const double x_low = static_cast<double>(index) / (n - 1);
  const double x_high = static_cast<double>(index + 1) / (n - 1);
  if (thrust <= x_low) return y[index];
  if (thrust > x_high) return y[index + 1];
  const double a = (y[index + 1] - y[index]) / (x_high - x_low);
  return y[index] + a * (thrust - x_low);
}

void mix(const Params& p, const Inputs& in, const Calibrations& cal, Outputs& out) noexcept {
  out = Outputs{};
  const int count = std::clamp(p.servo_count, 3, kMaxServos);
  out.count = count;
  const double c = pitch_curve(p.pitch_curve, in.thrust);
  out.collective = c;
  const double theta = p.max_servo_throw_deg * kDeg;
  for (int i = 0; i < count; ++i) {
    const double a = p.angle_deg[i] * kDeg;
    const double roll_coeff = std::sin(a) * p.arm_length[i];
    const double pitch_coeff = std::cos(a) * p.arm_length[i];
    const double u = c + in.pitch * pitch_coeff - in.roll * roll_coeff + p.trim[i];
    out.mixed[i] = u;
    const double l = theta > 0.0 ? arm_linearisation(u, theta) : u;
    out.linearised[i] = l;
    const double v = clamp(l, -1.0, 1.0);
    out.saturated[i] = v != l;
    out.normalised[i] = v;
    const OutputChannel& o = p.output[i];
    const double s = o.reversed ? -1.0 : 1.0;
    out.pulse_us[i] = 0.5 * (o.min_us + o.max_us) + s * v * 0.5 * (o.max_us - o.min_us);
  }
  pulse_angles(count, out.pulse_us, cal, out.angle_rad);
}

ServoLayout layout(const Params& p) noexcept {
  ServoLayout l;
  l.count = std::clamp(p.servo_count, 3, kMaxServos);
  l.geometric = true;
  for (int i = 0; i < l.count; ++i) {
    l.azimuth[i] = -p.angle_deg[i] * kDeg;
    if (p.arm_length[i] != p.arm_length[0]) l.geometric = false;
  }
  return l;
}

// The table's: settings() and from_settings().
SWASHPLATE_STACK_TABLE_SETTINGS()

std::string print_param_set(const Settings& s) {
  std::string out;
  for (const Setting& x : s) out += "param set " + x.name + " " + detail::value_text(x) + "\n";
  return out;
}

namespace {
// A line's NAME and VALUE words: a PX4 parameter name and a finite number
// (fail_line otherwise); returns the number.
double named_value(int number, std::string_view line, std::string_view name, std::string_view value) {
  using namespace detail;
  double v = 0;
  if (!is_upper_name(name)) fail_line(number, "not a PX4 parameter name (A-Z, 0-9, _; at most 16)", line);
  if (!parse_number(value, v)) fail_line(number, "expected a finite number after the name", line);
  return v;
}
}  // namespace

Settings parse_param_set(std::string_view text) {
  return detail::parse_lines(text, [](int number, std::string_view line, const auto& w, Settings& out) {
    if (w.size() != 4 || w[0] != "param" || w[1] != "set")
      detail::fail_line(number, "expected param set NAME VALUE", line);
    const double v = named_value(number, line, w[2], w[3]);
    out.push_back({std::string(w[2]), v, detail::is_integral(v)});
  });
}

// ---------------------------------------------------------------- for the fit

std::string print_qgc_params(const Settings& s, int vehicle, int component) {
  std::string out = "# Onboard parameters for Vehicle " + std::to_string(vehicle) +
                    "\n#\n# Stack: PX4 Pro\n# Vehicle: Helicopter\n#\n# Vehicle-Id Component-Id Name Value Type\n";
  for (const Setting& x : s)
    out += std::to_string(vehicle) + "\t" + std::to_string(component) + "\t" + x.name + "\t" + detail::value_text(x) +
           "\t" + (x.integer ? "6" : "9") + "\n";
  return out;
}

Settings parse_qgc_params(std::string_view text) {
  using namespace detail;
  return parse_lines(text, [](int number, std::string_view line, const auto& w, Settings& out) {
    double vehicle = 0, component = 0, type = 0;
    if (w.size() != 5 || !parse_number(w[0], vehicle) || !parse_number(w[1], component) || !parse_number(w[4], type))
      fail_line(number, "expected vehicle-id component-id NAME VALUE type", line);
    const double v = named_value(number, line, w[2], w[3]);
    if (type != 6 && type != 9) fail_line(number, "type must be 6 (INT32) or 9 (REAL32)", line);
    out.push_back({std::string(w[2]), v, type == 6});
  });
}

std::string settings_text(const Params& p) {
  return "# checked against " + std::string(kCheckedAgainst) + "\n" + print_param_set(settings(p));
}

std::string qgc_text(const Params& p) {
  std::string s = print_qgc_params(settings(p));
  return s.insert(s.find("#\n# Vehicle-Id"), "# checked against " + std::string(kCheckedAgainst) + "\n");
}

std::vector<std::string> notes(const Params& p) {
  std::vector<std::string> out;
  for (int j = 0; j < std::clamp(p.servo_count, 3, kMaxServos); ++j)
    if (p.output[std::size_t(j)].reversed)
      out.push_back("reverse swash servo output " + std::to_string(j) + " (its PWM output's reverse setting)");
  return out;
}

bool supports(const Params&, int, std::string*) { return true; }

StackInputs interpret(const Params&, const Interpretation& k, double collective, double pitch, double roll) noexcept {
  StackInputs in;
  in.pitch = pitch / k.gain;
  in.roll = roll / k.gain;
  in.collective = (collective - k.collective_low) / (k.collective_high - k.collective_low);
  return in;
}

int drive(const Params& p, const NothingPrepared&, const StackInputs& in, const Calibrations& cal, PerServo<double>& angle,
          bool& limited) noexcept {
  Outputs out;
  mix(p, Inputs{in.roll, in.pitch, in.collective}, cal, out);
  limited = false;
  for (int j = 0; j < out.count; ++j) {
    limited = limited || out.saturated[j];
    angle[j] = out.angle_rad[j];
  }
  return out.count;
}

NothingPrepared prepare(const Params&) noexcept { return {}; }

double cyclic_limit(const Params&, double) noexcept { return 0.0; }

namespace {

// linear_only: C1..C3 on the line from C0 to C4.
void straight_curve(Params& p, const Mechanism&, double) {
  std::array<double, 5>& c = p.pitch_curve;
  for (int i = 1; i < 4; ++i) c[i] = c[0] + (c[4] - c[0]) * i / 4.0;
}

}  // namespace

Defaults<Params> defaults(const Params& base, const Mechanism& m) {
  Defaults<Params> d{base};
  Params& p = d.params;
  p.servo_count = m.servo_count;
  for (int j = 0; j < m.servo_count; ++j) {
    p.angle_deg[j] = wrap_360(-m.azimuth[j] / kDeg);
    p.output[j].reversed = m.reverse[j];
  }
  if (m.collective_sign < 0)
    for (double& c : p.pitch_curve) c = -c;
  return d;
}

std::vector<Variant<Params>> variants(const Defaults<Params>& d, const Mechanism& m) {
  std::vector<Variant<Params>> out;
  for (int throw_on : m.linear_only ? std::vector<int>{0} : std::vector<int>{0, 1}) {
    Variant<Params> v;
    v.start = d.params;
    v.wiring = d.wiring;
    v.start.max_servo_throw_deg = throw_on ? 50.0 : 0.0;
    v.name = throw_on ? "CA_MAX_SVO_THROW on" : "CA_MAX_SVO_THROW 0 (off)";
    for (int j = 0; j < m.servo_count; ++j) {
      v.tunables.push_back({"CA_SP0_ANG#", j, -720, 720, true});
      v.tunables.push_back({"CA_SP0_ARM_L#", j, 0.05, 10});
      v.tunables.push_back({"CA_SV_CS#_TRIM", j});
    }
    if (m.linear_only) {
      // A straight curve: C0 and C4 free, C1..C3 on the line between them.
      v.tunables.push_back({"CA_HELI_PITCH_C#", 0});
      v.tunables.push_back({"CA_HELI_PITCH_C#", 4});
      v.derive = straight_curve;
      straight_curve(v.start, m, 0);
    } else {
      for (int i = 0; i < 5; ++i) v.tunables.push_back({"CA_HELI_PITCH_C#", i});
    }
    if (throw_on) v.tunables.push_back({"CA_MAX_SVO_THROW", 0, 5, 75});
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace swashplate::stacks::px4
