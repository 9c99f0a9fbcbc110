// What the stacks share (stacks/stack.hpp): calibration, the arm
// linearisation, the layout assignment, and the text helpers and table
// checks of stack_detail.hpp.
#include "swashplate/stacks/stack.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <system_error>

#include "stack_detail.hpp"

namespace swashplate::stacks {

const char* to_string(Kind k) noexcept {
  switch (k) {
    case Kind::real: return "real";
    case Kind::integer: return "integer";
    case Kind::boolean: return "0/1";
  }
  return "?";
}

double pulse_to_angle(const ServoCalibration& c, double pulse_us) noexcept {
  const double s = c.reversed ? -1.0 : 1.0;
  return s * (pulse_us - c.centre_us) / c.us_per_rad;
}

double angle_to_pulse(const ServoCalibration& c, double angle_rad) noexcept {
  const double s = c.reversed ? -1.0 : 1.0;
  return c.centre_us + s * angle_rad * c.us_per_rad;
}

void pulse_angles(int count, const PerServo<double>& pulse, const Calibrations& cal, PerServo<double>& angle) noexcept {
  for (int i = 0; i < kMaxServos; ++i) angle[i] = i < count ? pulse_to_angle(cal[i], pulse[i]) : 0.0;
}

double arm_linearisation(double u, double theta_rad) noexcept {
  if (!(theta_rad > 0.0)) return u;
  return std::asin(std::sin(theta_rad) * detail::clamp(u, -1.0, 1.0)) / theta_rad;
}

double wrap_360(double deg) noexcept {
  double a = std::fmod(deg, 360.0);
  if (a < 0) a += 360.0;
  return a == 360.0 ? 0.0 : a;
}

double nearest_wiring(const ServoLayout& layout, const Mechanism& m, Wiring& perm) {
  Wiring p{0, 1, 2, 3};
  double best = std::numeric_limits<double>::infinity();
  do {
    double worst = 0;
    for (int j = 0; j < m.servo_count; ++j)
      worst = std::fmax(worst, std::abs(std::remainder(layout.azimuth[j] - m.azimuth[p[j]], 2 * kPi)));
    if (worst < best) best = worst, perm = p;
  } while (std::next_permutation(p.begin(), p.begin() + m.servo_count));
  return best;
}

namespace detail {

std::string format_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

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

void fail_line(int number, const std::string& what, std::string_view line) {
  throw std::invalid_argument("line " + std::to_string(number) + ": " + what + ": \"" + std::string(line) + "\"");
}

bool is_upper_name(std::string_view s) {
  if (s.empty() || s.size() > 16) return false;
  if (!(s.front() >= 'A' && s.front() <= 'Z')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'; });
}

std::string value_text(const Setting& s) {
  if (s.integer && !is_integral(s.value))
    throw std::invalid_argument(s.name + " is an integer parameter; " + format_number(s.value) + " is not an integer");
  if (!std::isfinite(s.value)) throw std::invalid_argument(s.name + " has a non-finite value");
  return format_number(s.value);
}

void check(const Setting& s, Kind kind, double lo, double hi) {
  if (kind == Kind::boolean) lo = 0, hi = 1;
  if (kind != Kind::real && !is_integral(s.value))
    throw std::invalid_argument(s.name + " = " + format_number(s.value) + " must be an integer");
  if (!(s.value >= lo && s.value <= hi))
    throw std::invalid_argument(s.name + " = " + format_number(s.value) + " is outside [" + format_number(lo) + ", " +
                                format_number(hi) + "]");
}

void fail_unknown(std::string_view stack, const std::string& name) {
  throw std::invalid_argument("unknown " + std::string(stack) + " parameter " + name);
}

}  // namespace detail

}  // namespace swashplate::stacks
