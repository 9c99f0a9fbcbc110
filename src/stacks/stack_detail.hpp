// Internals the stacks' sources share (not installed): the table's generic
// algorithms (settings, from_settings, the defaults, the docs' list), the
// row macro each table is written with, and the text helpers of the
// stacks' syntaxes.
#pragma once

#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "swashplate/stacks/stack.hpp"

namespace swashplate::stacks::detail {

inline double clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }
inline bool is_integral(double v) { return std::isfinite(v) && v == std::trunc(v); }

// ---------------------------------------------------------------- numbers and text

// The shortest decimal that reads back as exactly `v`: the one number-to-text
// rule of every stack's syntax.
std::string format_number(double v);
// A finite number, the whole of `s` (an optional leading '+').
bool parse_number(std::string_view s, double& v);
std::string_view trim(std::string_view s);
// Whitespace-separated words.
std::vector<std::string_view> words(std::string_view s);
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
[[noreturn]] void fail_line(int number, const std::string& what, std::string_view line);
// The settings f(line_number, line, words, out) appends to out for every
// line of for_each_line, given the line's words.
template <class F>
Settings parse_lines(std::string_view text, F&& f) {
  Settings out;
  for_each_line(text, [&](int number, std::string_view line) { f(number, line, words(line), out); });
  return out;
}
// A-Z, 0-9, _ and at most 16 characters (ArduPilot's and PX4's names).
bool is_upper_name(std::string_view s);
// The value text of a setting, refusing a non-integral value of an integer one.
std::string value_text(const Setting& s);

// ---------------------------------------------------------------- a table row's accessors

// A member's value as a number, and a number into a member: double, int, bool, enums.
template <class T>
double value_of(const T& x) {
  if constexpr (std::is_enum_v<T>) return static_cast<double>(static_cast<std::underlying_type_t<T>>(x));
  else if constexpr (std::is_same_v<T, bool>) return x ? 1.0 : 0.0;
  else return static_cast<double>(x);
}
template <class T>
void assign(T&& x, double v) {  // T&&: a member, or a proxy object of one (its operator=(double))
  using U = std::remove_cvref_t<T>;
  if constexpr (std::is_enum_v<U>) x = static_cast<U>(static_cast<std::underlying_type_t<U>>(v));
  else if constexpr (std::is_same_v<U, bool>) x = v != 0;
  else if constexpr (std::is_arithmetic_v<U>) x = static_cast<U>(v);
  else x = v;
}
inline std::string number_text(int n) { return std::to_string(n); }
inline std::string number_text(const char* s) { return s; }

// STACK_PARAM(name, instances, kind, member, unit, si, lo, hi, step, group, number, active, defaults, meaning):
// `member` and `number` are expressions in the Params `p` and the instance
// `i`, `active` in `p`; `defaults` is a parenthesised list, one value per
// instance (the last repeats). Used inside a table of Param<Params>.
#define SWASHPLATE_STACK_LIST(...) {__VA_ARGS__}
#define STACK_PARAM(name, instances, kind, member, unit, si, lo, hi, step, group, number, active, defaults, meaning) \
  Param<Params> {                                                                                              \
    name, instances, Kind::kind, #member, unit, si, lo, hi, step, group, meaning,                              \
        [](const Params& p, int i) -> double { (void)i; return ::swashplate::stacks::detail::value_of(member); }, \
        [](Params& p, int i, double v) { (void)i; ::swashplate::stacks::detail::assign(member, v); },             \
        [](const Params& p, int i) -> std::string { (void)p; (void)i; return ::swashplate::stacks::detail::number_text(number); }, \
        [](const Params& p) -> int { (void)p; return active; },                                                  \
        [](int i) -> double {                                                                                    \
          constexpr double d[] = SWASHPLATE_STACK_LIST defaults;                                                 \
          constexpr int n = int(sizeof d / sizeof d[0]);                                                         \
          return d[i < n ? i : n - 1];                                                                           \
        }                                                                                                        \
  }

// ---------------------------------------------------------------- the table's algorithms

// Every instance's default into p.
template <class P>
void set_defaults(std::span<const Param<P>> table, P& p) {
  for (const Param<P>& row : table)
    for (int i = 0; i < row.instances; ++i) row.set(p, i, row.fallback(i));
}

// The settings in the table's order; a group's rows instance by instance.
template <class P>
Settings settings(std::span<const Param<P>> table, const P& p) {
  Settings s;
  for (std::size_t r = 0; r < table.size();) {
    std::size_t end = r + 1;
    if (table[r].group > 0)
      while (end < table.size() && table[end].group == table[r].group) ++end;
    const int n = table[r].active(p);
    for (int i = 0; i < n; ++i)
      for (std::size_t k = r; k < end; ++k)
        s.push_back({param_name(table[k], p, i), table[k].get(p, i), table[k].kind != Kind::real});
    r = end;
  }
  return s;
}

// One setting's value checked against its row: an integer where the row is
// one (integer, boolean), inside [lo, hi].
void check(const Setting& s, Kind kind, double lo, double hi);
[[noreturn]] void fail_unknown(std::string_view stack, const std::string& name);

// Applies every known name (any instance, named from `base`) to a copy of base.
template <class P>
P from_settings(std::span<const Param<P>> table, std::string_view stack, const Settings& settings, const P& base,
                bool ignore_unknown) {
  P p = base;
  for (const Setting& s : settings) {
    bool matched = false;
    for (const Param<P>& row : table) {
      for (int i = 0; i < row.instances && !matched; ++i)
        if (param_name(row, base, i) == s.name) {
          check(s, row.kind, row.lo, row.hi);
          row.set(p, i, s.value);
          matched = true;
        }
      if (matched) break;
    }
    if (!matched && !ignore_unknown) fail_unknown(stack, s.name);
  }
  return p;
}

}  // namespace swashplate::stacks::detail

namespace swashplate::stacks::detail {

// The table for people: each row with every instance's default.
template <class P>
ParamList describe(std::span<const Param<P>> table) {
  ParamList out;
  for (const Param<P>& row : table) {
    ParamInfo x{std::string(row.name), std::string(row.member), std::string(row.unit), std::string(row.meaning),
                row.instances, row.kind, row.si, row.lo, row.hi, row.step, {}};
    for (int i = 0; i < row.instances; ++i) x.defaults.push_back(row.fallback(i));
    out.push_back(std::move(x));
  }
  return out;
}

// settings() and from_settings() of a stack whose names are its table's
// rows (its parameters() and kLabel), defined in its namespace.
#define SWASHPLATE_STACK_TABLE_SETTINGS()                                                   \
  Settings settings(const Params& p) { return detail::settings(parameters(), p); }          \
  Params from_settings(const Settings& s, const Params& base, bool ignore_unknown) {        \
    return detail::from_settings(parameters(), kLabel, s, base, ignore_unknown);            \
  }

}  // namespace swashplate::stacks::detail
