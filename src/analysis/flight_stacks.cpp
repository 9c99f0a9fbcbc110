// The three flight stacks' swashplate mixing laws (analysis/flight_stacks.hpp,
// docs/flight_stacks.md). Written from the stacks' formulas; no code of theirs.
#include "swashplate/analysis/flight_stacks.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <system_error>

namespace swashplate::stacks {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

double clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

// ---------------------------------------------------------------- text helpers

// The shortest decimal that reads back as exactly `v` (std::to_chars).
std::string format_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// A finite number, the whole of `s` (no sign of trailing text).
bool parse_number(std::string_view s, double& v) {
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);  // from_chars refuses a leading '+'
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(v);
}

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// Whitespace-separated words.
std::vector<std::string_view> words(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

// Calls f(line_number, line) for every line without its comment ('#' to the
// end) that is not blank, trimmed.
template <class F>
void for_each_line(std::string_view text, F&& f) {
  int number = 0;
  while (!text.empty() || number == 0) {
    ++number;
    const std::size_t nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    line = trim(line);
    if (!line.empty()) f(number, line);
    if (nl == std::string_view::npos) break;
  }
}

[[noreturn]] void fail_line(int number, const std::string& what, std::string_view line) {
  throw std::invalid_argument("line " + std::to_string(number) + ": " + what + ": \"" + std::string(line) + "\"");
}

bool is_upper_name(std::string_view s) {
  if (s.empty() || s.size() > 16) return false;
  if (!(s.front() >= 'A' && s.front() <= 'Z')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'; });
}

bool is_integral(double v) { return std::isfinite(v) && v == std::trunc(v); }

// The value text of a setting, refusing a non-integral value of an integer one.
std::string value_text(const Setting& s) {
  if (s.integer && !is_integral(s.value))
    throw std::invalid_argument(s.name + " is an integer parameter; " + format_number(s.value) + " is not an integer");
  if (!std::isfinite(s.value)) throw std::invalid_argument(s.name + " has a non-finite value");
  return format_number(s.value);
}

// Validation of one known setting's value.
void check_range(const Setting& s, double lo, double hi) {
  if (!(s.value >= lo && s.value <= hi))
    throw std::invalid_argument(s.name + " = " + format_number(s.value) + " is outside [" + format_number(lo) + ", " +
                                format_number(hi) + "]");
}
void check_integer(const Setting& s) {
  if (!is_integral(s.value))
    throw std::invalid_argument(s.name + " = " + format_number(s.value) + " must be an integer");
}
bool check_bool(const Setting& s) {
  check_integer(s);
  check_range(s, 0, 1);
  return s.value != 0;
}

[[noreturn]] void fail_unknown(const std::string& stack, const std::string& name) {
  throw std::invalid_argument("unknown " + stack + " parameter " + name);
}

// Fills the angle of every servo from its pulse.
void angles(int count, const PerServo<double>& pulse, const Calibrations& cal, PerServo<double>& angle) {
  for (int i = 0; i < kMaxServos; ++i) angle[i] = i < count ? pulse_to_angle(cal[i], pulse[i]) : 0.0;
}

}  // namespace

// ================================================================ common

double pulse_to_angle(const ServoCalibration& c, double pulse_us) noexcept {
  const double s = c.reversed ? -1.0 : 1.0;
  return s * (pulse_us - c.centre_us) / c.us_per_rad;
}

double angle_to_pulse(const ServoCalibration& c, double angle_rad) noexcept {
  const double s = c.reversed ? -1.0 : 1.0;
  return c.centre_us + s * angle_rad * c.us_per_rad;
}

double arm_linearisation(double u, double theta_rad) noexcept {
  if (!(theta_rad > 0.0)) return u;
  return std::asin(std::sin(theta_rad) * clamp(u, -1.0, 1.0)) / theta_rad;
}

// ================================================================ ArduPilot
namespace ardupilot {

namespace {

// The firmware's literal constants: sin(50 deg) and 1/(50 deg in rad), as
// written in get_linear_servo_output.
constexpr double kLinHeight = 0.766044;
constexpr double kLinScale = 1.145916;

int servo_count(SwashType t) {
  switch (t) {
    case SwashType::h4_90:
    case SwashType::h4_45:
      return 4;
    case SwashType::h3:
    case SwashType::h1:
    case SwashType::h3_140:
    case SwashType::h3_120:
      return 3;
  }
  return 0;
}

}  // namespace

Factors factors(const Params& p) noexcept {
  Factors f;
  const double phase = clamp(p.phase_angle_deg, -30.0, 30.0);
  // add_servo_angle(scale, angle, collective): the 0.45 is add_servo_raw's.
  const auto angle_servo = [&](int i, double scale, double angle_deg, double collective) {
    f.roll[i] = 0.45 * scale * std::cos((angle_deg + 90.0 - phase) * kDeg);
    f.pitch[i] = 0.45 * scale * std::cos((angle_deg - phase) * kDeg);
    f.collective[i] = collective;
    f.offset[i] = 0.0;
  };
  const double r2 = std::sqrt(2.0);
  switch (p.swash_type) {
    case SwashType::h3:
      angle_servo(0, 1.0, p.h3_servo1_pos_deg, 1.0);
      angle_servo(1, 1.0, p.h3_servo2_pos_deg, 1.0);
      angle_servo(2, 1.0, p.h3_servo3_pos_deg, 1.0);
      break;
    case SwashType::h1:
      angle_servo(0, 1.0, -90.0, 0.0);
      angle_servo(1, 1.0, 0.0, 0.0);
      f.roll[2] = f.pitch[2] = 0.0;  // add_servo_raw(collective only)
      f.collective[2] = 1.0;
      f.offset[0] = f.offset[1] = 0.5;  // calculate(): H1's cyclic servos centre at 0.5
      break;
    case SwashType::h3_140:
      angle_servo(0, r2, -45.0, 1.0);
      angle_servo(1, r2, 45.0, 1.0);
      angle_servo(2, 1.0, 180.0, 1.0);
      break;
    case SwashType::h3_120:
      angle_servo(0, 1.0, -60.0, 1.0);
      angle_servo(1, 1.0, 60.0, 1.0);
      angle_servo(2, 1.0, 180.0, 1.0);
      break;
    case SwashType::h4_90:
      angle_servo(0, 1.0, -90.0, 1.0);
      angle_servo(1, 1.0, 90.0, 1.0);
      angle_servo(2, 1.0, 180.0, 1.0);
      angle_servo(3, 1.0, 0.0, 1.0);
      break;
    case SwashType::h4_45:
      angle_servo(0, 1.0, -45.0, 1.0);
      angle_servo(1, 1.0, 45.0, 1.0);
      angle_servo(2, 1.0, -135.0, 1.0);
      angle_servo(3, 1.0, 135.0, 1.0);
      break;
  }
  f.count = servo_count(p.swash_type);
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
  angles(f.count, out.pulse_us, cal, out.angle_rad);
}

Outputs mix(const Params& p, const Inputs& in, const Calibrations& cal) noexcept {
  Outputs out;
  mix(p, factors(p), in, cal, out);
  return out;
}

ServoLayout layout(const Params& p) noexcept {
  ServoLayout l;
  l.count = servo_count(p.swash_type);
  l.geometric = true;
  const auto set = [&](std::initializer_list<double> ap_deg) {
    int i = 0;
    for (double a : ap_deg) l.azimuth[i++] = -a * kDeg;  // clockwise -> our counter-clockwise
  };
  switch (p.swash_type) {
    case SwashType::h3:
      set({p.h3_servo1_pos_deg, p.h3_servo2_pos_deg, p.h3_servo3_pos_deg});
      break;
    case SwashType::h1:
      set({-90.0, 0.0, 0.0});
      l.geometric = false;
      break;
    case SwashType::h3_140:
      set({-45.0, 45.0, 180.0});
      l.geometric = false;
      break;
    case SwashType::h3_120:
      set({-60.0, 60.0, 180.0});
      break;
    case SwashType::h4_90:
      set({-90.0, 90.0, 180.0, 0.0});
      break;
    case SwashType::h4_45:
      set({-45.0, 45.0, -135.0, 135.0});
      break;
  }
  return l;
}

Settings settings(const Params& p) {
  Settings s = {
      {"H_SW_TYPE", static_cast<double>(static_cast<int>(p.swash_type)), true},
      {"H_SW_COL_DIR", p.collective_reversed ? 1.0 : 0.0, true},
      {"H_SW_LIN_SVO", p.linear_servo ? 1.0 : 0.0, true},
      {"H_SW_H3_SV1_POS", p.h3_servo1_pos_deg, true},
      {"H_SW_H3_SV2_POS", p.h3_servo2_pos_deg, true},
      {"H_SW_H3_SV3_POS", p.h3_servo3_pos_deg, true},
      {"H_SW_PHANG", p.phase_angle_deg, true},
      {"H_CYC_MAX", p.cyclic_max, true},
      {"H_COL_MIN", p.collective_min_us, true},
      {"H_COL_MAX", p.collective_max_us, true},
      {"H_COL_ANG_MIN", p.collective_min_deg, false},
      {"H_COL_ANG_MAX", p.collective_max_deg, false},
  };
  const int n = servo_count(p.swash_type);
  for (int i = 0; i < n; ++i) {
    const std::string prefix = "SERVO" + std::to_string(p.servo[i].channel);
    s.push_back({prefix + "_TRIM", p.servo[i].trim_us, true});
    s.push_back({prefix + "_REVERSED", p.servo[i].reversed ? 1.0 : 0.0, true});
  }
  return s;
}

Params from_settings(const Settings& settings, const Params& base, bool ignore_unknown) {
  Params p = base;
  for (const Setting& s : settings) {
    const std::string& n = s.name;
    const auto integer_in = [&](double lo, double hi) {
      check_integer(s);
      check_range(s, lo, hi);
      return s.value;
    };
    if (n == "H_SW_TYPE") {
      p.swash_type = static_cast<SwashType>(static_cast<int>(integer_in(0, 5)));
    } else if (n == "H_SW_COL_DIR") {
      p.collective_reversed = check_bool(s);
    } else if (n == "H_SW_LIN_SVO") {
      p.linear_servo = check_bool(s);
    } else if (n == "H_SW_H3_SV1_POS") {
      p.h3_servo1_pos_deg = integer_in(-180, 180);
    } else if (n == "H_SW_H3_SV2_POS") {
      p.h3_servo2_pos_deg = integer_in(-180, 180);
    } else if (n == "H_SW_H3_SV3_POS") {
      p.h3_servo3_pos_deg = integer_in(-180, 180);
    } else if (n == "H_SW_PHANG") {
      p.phase_angle_deg = integer_in(-30, 30);
    } else if (n == "H_CYC_MAX") {
      p.cyclic_max = integer_in(0, 4500);
    } else if (n == "H_COL_MIN") {
      p.collective_min_us = integer_in(1000, 2000);
    } else if (n == "H_COL_MAX") {
      p.collective_max_us = integer_in(1000, 2000);
    } else if (n == "H_COL_ANG_MIN") {
      check_range(s, -90, 90);
      p.collective_min_deg = s.value;
    } else if (n == "H_COL_ANG_MAX") {
      check_range(s, -90, 90);
      p.collective_max_deg = s.value;
    } else {
      bool matched = false;
      for (ServoChannel& ch : p.servo) {
        const std::string prefix = "SERVO" + std::to_string(ch.channel);
        if (n == prefix + "_TRIM") {
          ch.trim_us = integer_in(800, 2200);
          matched = true;
        } else if (n == prefix + "_REVERSED") {
          ch.reversed = check_bool(s);
          matched = true;
        }
      }
      if (!matched && !ignore_unknown) fail_unknown("ArduPilot", n);
    }
  }
  return p;
}

std::string print_param_file(const Settings& s) {
  std::string out;
  for (const Setting& x : s) out += x.name + "," + value_text(x) + "\n";
  return out;
}

Settings parse_param_file(std::string_view text) {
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

}  // namespace ardupilot

// ================================================================ PX4
namespace px4 {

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
  angles(count, out.pulse_us, cal, out.angle_rad);
}

Outputs mix(const Params& p, const Inputs& in, const Calibrations& cal) noexcept {
  Outputs out;
  mix(p, in, cal, out);
  return out;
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

Settings settings(const Params& p) {
  Settings s = {{"CA_SP0_COUNT", static_cast<double>(p.servo_count), true}};
  for (int i = 0; i < kMaxServos; ++i) s.push_back({"CA_SP0_ANG" + std::to_string(i), p.angle_deg[i], false});
  for (int i = 0; i < kMaxServos; ++i) s.push_back({"CA_SP0_ARM_L" + std::to_string(i), p.arm_length[i], false});
  for (int i = 0; i < kMaxServos; ++i) s.push_back({"CA_SV_CS" + std::to_string(i) + "_TRIM", p.trim[i], false});
  for (int i = 0; i < 5; ++i) s.push_back({"CA_HELI_PITCH_C" + std::to_string(i), p.pitch_curve[i], false});
  s.push_back({"CA_MAX_SVO_THROW", p.max_servo_throw_deg, false});
  return s;
}

Params from_settings(const Settings& settings, const Params& base, bool ignore_unknown) {
  Params p = base;
  for (const Setting& s : settings) {
    const std::string& n = s.name;
    bool matched = false;
    if (n == "CA_SP0_COUNT") {
      check_integer(s);
      check_range(s, 3, 4);
      p.servo_count = static_cast<int>(s.value);
      matched = true;
    } else if (n == "CA_MAX_SVO_THROW") {
      check_range(s, 0, 90);
      p.max_servo_throw_deg = s.value;
      matched = true;
    }
    for (int i = 0; i < kMaxServos && !matched; ++i) {
      const std::string k = std::to_string(i);
      if (n == "CA_SP0_ANG" + k) {
        check_range(s, 0, 360);
        p.angle_deg[i] = s.value;
        matched = true;
      } else if (n == "CA_SP0_ARM_L" + k) {
        check_range(s, 0, 10);
        p.arm_length[i] = s.value;
        matched = true;
      } else if (n == "CA_SV_CS" + k + "_TRIM") {
        check_range(s, -1, 1);
        p.trim[i] = s.value;
        matched = true;
      }
    }
    for (int i = 0; i < 5 && !matched; ++i) {
      if (n == "CA_HELI_PITCH_C" + std::to_string(i)) {
        check_range(s, -1, 1);
        p.pitch_curve[i] = s.value;
        matched = true;
      }
    }
    if (!matched && !ignore_unknown) fail_unknown("PX4", n);
  }
  return p;
}

std::string print_param_set(const Settings& s) {
  std::string out;
  for (const Setting& x : s) out += "param set " + x.name + " " + value_text(x) + "\n";
  return out;
}

Settings parse_param_set(std::string_view text) {
  Settings out;
  for_each_line(text, [&](int number, std::string_view line) {
    const auto w = words(line);
    if (w.size() != 4 || w[0] != "param" || w[1] != "set") fail_line(number, "expected param set NAME VALUE", line);
    if (!is_upper_name(w[2])) fail_line(number, "not a PX4 parameter name (A-Z, 0-9, _; at most 16)", line);
    double v = 0;
    if (!parse_number(w[3], v)) fail_line(number, "expected a finite number after the name", line);
    out.push_back({std::string(w[2]), v, is_integral(v)});
  });
  return out;
}

}  // namespace px4

// ================================================================ Rotorflight
namespace rotorflight {

namespace {

constexpr const char* kTypeNames[] = {"NONE", "PASSTHROUGH", "CP120", "CP135", "CP140", "FP90L", "FP90V"};
constexpr const char* kInputNames[] = {"SR", "SP", "SC"};
constexpr const char* kServoFields[] = {"mid", "min", "max", "rneg", "rpos", "rate", "speed", "flags"};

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
    const double ph = p.swash_phase * 0.1 * kDeg;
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
  angles(count, out.pulse_us, cal, out.angle_rad);
}

Outputs mix(const Params& p, const Inputs& in, const Calibrations& cal) noexcept {
  Outputs out;
  mix(p, in, cal, out);
  return out;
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

Settings settings(const Params& p) {
  Settings s = {
      {"swash_type", static_cast<double>(static_cast<int>(p.swash_type)), true},
      {"swash_ring", p.swash_ring, true},
      {"swash_phase", p.swash_phase, true},
      {"swash_roll_trim", p.swash_roll_trim, true},
      {"swash_pitch_trim", p.swash_pitch_trim, true},
      {"swash_collective_trim", p.swash_collective_trim, true},
      {"swash_pitch_limit", p.swash_pitch_limit, true},
      {"swash_geo_correction", p.swash_geo_correction, true},
      {"collective_tilt_correction_pos", p.collective_tilt_correction_pos, true},
      {"collective_tilt_correction_neg", p.collective_tilt_correction_neg, true},
  };
  const MixerInput* inputs[] = {&p.roll, &p.pitch, &p.collective};
  for (int k = 0; k < 3; ++k) {
    const std::string prefix = std::string("mixer.") + kInputNames[k] + ".";
    s.push_back({prefix + "min", inputs[k]->min, true});
    s.push_back({prefix + "max", inputs[k]->max, true});
    s.push_back({prefix + "rate", inputs[k]->rate, true});
  }
  const int n = servo_count(p.swash_type);
  for (int i = 0; i < n; ++i) {
    const Servo& v = p.servo[i];
    const std::string prefix = "servo." + std::to_string(i + 1) + ".";
    const double flags = (v.reversed ? 1.0 : 0.0) + (v.geometry_correction ? 2.0 : 0.0);
    const double values[] = {v.mid_us, v.min_us, v.max_us, v.rneg_us, v.rpos_us, v.rate_hz, v.speed, flags};
    for (int f = 0; f < 8; ++f) s.push_back({prefix + kServoFields[f], values[f], true});
  }
  return s;
}

Params from_settings(const Settings& settings, const Params& base, bool ignore_unknown) {
  Params p = base;
  // Mixer inputs are checked as groups (min <= max) after all are applied.
  for (const Setting& s : settings) {
    const std::string& n = s.name;
    const auto integer_in = [&](double lo, double hi) {
      check_integer(s);
      check_range(s, lo, hi);
      return s.value;
    };
    if (n == "swash_type") {
      p.swash_type = static_cast<SwashType>(static_cast<int>(integer_in(0, 6)));
    } else if (n == "swash_ring") {
      p.swash_ring = integer_in(0, 100);
    } else if (n == "swash_phase") {
      p.swash_phase = integer_in(-1800, 1800);
    } else if (n == "swash_roll_trim") {
      p.swash_roll_trim = integer_in(-1000, 1000);
    } else if (n == "swash_pitch_trim") {
      p.swash_pitch_trim = integer_in(-1000, 1000);
    } else if (n == "swash_collective_trim") {
      p.swash_collective_trim = integer_in(-1000, 1000);
    } else if (n == "swash_pitch_limit") {
      p.swash_pitch_limit = integer_in(0, 3000);
    } else if (n == "swash_geo_correction") {
      p.swash_geo_correction = integer_in(-125, 125);
    } else if (n == "collective_tilt_correction_pos") {
      p.collective_tilt_correction_pos = integer_in(-100, 100);
    } else if (n == "collective_tilt_correction_neg") {
      p.collective_tilt_correction_neg = integer_in(-100, 100);
    } else if (n.rfind("mixer.", 0) == 0) {
      bool matched = false;
      MixerInput* inputs[] = {&p.roll, &p.pitch, &p.collective};
      for (int k = 0; k < 3 && !matched; ++k) {
        const std::string prefix = std::string("mixer.") + kInputNames[k] + ".";
        if (n == prefix + "min") {
          inputs[k]->min = integer_in(-2500, 2500);
          matched = true;
        } else if (n == prefix + "max") {
          inputs[k]->max = integer_in(-2500, 2500);
          matched = true;
        } else if (n == prefix + "rate") {
          inputs[k]->rate = integer_in(-10000, 10000);
          matched = true;
        }
      }
      if (!matched && !ignore_unknown) fail_unknown("Rotorflight", n);
    } else if (n.rfind("servo.", 0) == 0) {
      bool matched = false;
      for (int i = 0; i < kMaxServos && !matched; ++i) {
        const std::string prefix = "servo." + std::to_string(i + 1) + ".";
        if (n.rfind(prefix, 0) != 0) continue;
        const std::string field = n.substr(prefix.size());
        Servo& v = p.servo[i];
        matched = true;
        if (field == "mid") v.mid_us = integer_in(50, 2500);
        else if (field == "min") v.min_us = integer_in(-1000, 0);
        else if (field == "max") v.max_us = integer_in(0, 1000);
        else if (field == "rneg") v.rneg_us = integer_in(50, 1000);
        else if (field == "rpos") v.rpos_us = integer_in(50, 1000);
        else if (field == "rate") v.rate_hz = integer_in(25, 5000);
        else if (field == "speed") v.speed = integer_in(0, 60000);
        else if (field == "flags") {
          const int flags = static_cast<int>(integer_in(0, 3));
          v.reversed = (flags & 1) != 0;
          v.geometry_correction = (flags & 2) != 0;
        } else {
          matched = false;
        }
      }
      if (!matched && !ignore_unknown) fail_unknown("Rotorflight", n);
    } else if (!ignore_unknown) {
      fail_unknown("Rotorflight", n);
    }
  }
  for (const MixerInput* in : {&p.roll, &p.pitch, &p.collective})
    if (in->min > in->max)
      throw std::invalid_argument("a Rotorflight mixer input has min " + format_number(in->min) + " > max " +
                                  format_number(in->max));
  return p;
}

std::string print_cli(const Settings& s) {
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
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (done[i]) continue;
    const std::string& n = s[i].name;
    if (n.rfind("mixer.", 0) == 0) {
      const std::size_t dot = n.find('.', 6);
      if (dot == std::string::npos) throw std::invalid_argument("not a Rotorflight mixer input setting: " + n);
      const std::string input = n.substr(6, dot - 6);
      std::string line = "mixer input " + input;
      for (const char* field : {"min", "max", "rate"}) {
        // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on chains of operator+.
        std::string key = "mixer.";
        key += input;
        key += '.';
        key += field;
        const Setting* x = find(key);
        if (!x) throw std::invalid_argument("mixer input " + input + " lacks its " + field);
        Setting v = *x;
        v.integer = true;
        line += ' ';
        line += value_text(v);
      }
      out += line + "\n";
    } else if (n.rfind("servo.", 0) == 0) {
      const std::size_t dot = n.find('.', 6);
      if (dot == std::string::npos) throw std::invalid_argument("not a Rotorflight servo setting: " + n);
      const std::string index = n.substr(6, dot - 6);
      std::string line = "servo " + index;
      for (const char* field : kServoFields) {
        std::string key = "servo.";
        key += index;
        key += '.';
        key += field;
        const Setting* x = find(key);
        if (!x) throw std::invalid_argument("servo " + index + " lacks its " + field);
        Setting v = *x;
        v.integer = true;
        line += ' ';
        line += value_text(v);
      }
      out += line + "\n";
    } else {
      done[i] = true;
      if (n == "swash_type") {
        const double t = s[i].value;
        if (!is_integral(t) || t < 0 || t > 6) throw std::invalid_argument("swash_type " + format_number(t) + " has no name");
        out += "set swash_type = " + std::string(kTypeNames[static_cast<int>(t)]) + "\n";
      } else {
        Setting v = s[i];
        v.integer = true;
        out += "set " + n + " = " + value_text(v) + "\n";
      }
    }
  }
  return out;
}

Settings parse_cli(std::string_view text) {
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
      if (w.size() != 6 || w[1] != "input") fail_line(number, "expected mixer input NAME min max rate", line);
      std::string input(w[2]);  // the CLI matches input names case-insensitively
      for (char& ch : input)
        if (ch >= 'a' && ch <= 'z') ch = static_cast<char>(ch - 'a' + 'A');
      const char* fields[] = {"min", "max", "rate"};
      for (int k = 0; k < 3; ++k) {
        double v = 0;
        integer(w[3 + k], v);
        out.push_back({"mixer." + input + "." + fields[k], v, true});
      }
    } else if (w[0] == "servo") {
      if (w.size() != 10) fail_line(number, "expected servo N mid min max rneg rpos rate speed flags", line);
      double index = 0;
      integer(w[1], index);
      if (index < 1) fail_line(number, "servo index must be 1 or more", line);
      const std::string prefix = "servo." + format_number(index) + ".";
      for (int k = 0; k < 8; ++k) {
        double v = 0;
        integer(w[2 + k], v);
        out.push_back({prefix + kServoFields[k], v, true});
      }
    } else {
      fail_line(number, "expected a set, mixer input or servo line", line);
    }
  });
  return out;
}

}  // namespace rotorflight

}  // namespace swashplate::stacks
