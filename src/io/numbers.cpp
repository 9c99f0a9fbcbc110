// Numbers as text (numbers.hpp): std::from_chars on the whole token, and
// std::to_chars / snprintf for the three written forms.
#include "swashplate/io/numbers.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>
#include <vector>

namespace swashplate {

bool parse_number(std::string_view s, double& out, NumberError& why) {
  why = NumberError::malformed;
  // from_chars takes no '+' (strtod does); allow one in front of a digit or a
  // point, so "+2" works but "+-2" and "++2" do not.
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (s.empty() || !((s.front() >= '0' && s.front() <= '9') || s.front() == '.')) return false;
  }
  if (s.empty()) return false;
  double v = 0;
  // chars_format::general: decimal only, so "0x1p3" stops at the 'x'.
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::general);
  if (r.ptr != s.data() + s.size() || r.ec == std::errc::invalid_argument) return false;
  if (r.ec == std::errc::result_out_of_range) {
    why = NumberError::out_of_range;
    return false;
  }
  if (r.ec != std::errc()) return false;
  if (!std::isfinite(v)) {  // "nan", "inf", "infinity"
    why = NumberError::not_finite;
    return false;
  }
  why = NumberError::none;
  out = v;
  return true;
}

bool parse_number(std::string_view s, double& out) {
  NumberError why;
  return parse_number(s, out, why);
}

const char* to_string(NumberError e) noexcept {
  switch (e) {
    case NumberError::none: return "";
    case NumberError::malformed: return "not a number";
    case NumberError::out_of_range: return "out of the range of a double";
    case NumberError::not_finite: return "not finite";
  }
  return "not a number";
}

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// An item as it may appear in a one-line message.
std::string quoted(std::string_view item) {
  constexpr std::size_t max_len = 40;
  std::string q = "'";
  for (const char c : item.substr(0, max_len)) {
    const auto u = static_cast<unsigned char>(c);
    q += (u < 0x20 || u == 0x7f) ? '?' : c;
  }
  if (item.size() > max_len) q += "...";
  return q + "'";
}

}  // namespace

bool parse_list(std::string_view text, int n, double* out, std::string& why) {
  if (n < 1) {
    why = "a list must hold at least one number";
    return false;
  }
  // Count the items first, so that "1,2" asked for 3 says so rather than
  // complaining about a missing third item.
  int items = 1;
  for (char c : text) items += c == ',';
  if (items != n) {
    why = "expected " + std::to_string(n) + " comma-separated number" + (n == 1 ? "" : "s") + ", got " +
          std::to_string(items) + " item" + (items == 1 ? "" : "s");
    return false;
  }
  std::vector<double> dst(static_cast<std::size_t>(n));  // `out` changes only on success
  std::string_view rest = text;
  for (int i = 0; i < n; ++i) {
    const std::size_t comma = rest.find(',');
    const std::string_view raw = rest.substr(0, comma);
    const std::string_view item = trim(raw);
    const std::string where = "item " + std::to_string(i + 1) + " of " + std::to_string(n);
    if (item.empty()) {
      why = where + " is empty";
      return false;
    }
    NumberError e;
    if (!parse_number(item, dst[i], e)) {
      why = where + " (" + quoted(item) + ") is " + to_string(e);
      return false;
    }
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
  }
  for (int i = 0; i < n; ++i) out[i] = dst[std::size_t(i)];
  return true;
}

std::string format_shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string format_machine(double v) { return format_g(v + 0.0, 17); }  // + 0.0: -0 as 0

std::string format_g(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", std::clamp(digits, 1, 17), v);
  return buf;
}

}  // namespace swashplate
