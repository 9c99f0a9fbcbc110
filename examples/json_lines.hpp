// Printing JSON lines for the numbered examples: every number in its
// shortest round-trip form (as Python prints it), so that the Python twin's
// output can be compared exactly (tests: examples/compare.py).
#pragma once

#include <charconv>
#include <cstdio>
#include <initializer_list>
#include <string>

namespace example {

inline std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

inline std::string array(std::initializer_list<double> v) {
  std::string s = "[";
  for (double x : v) {
    if (s.size() > 1) s += ",";
    s += num(x);
  }
  return s + "]";
}

// {"key": value, ...} from already formatted values.
inline void line(std::initializer_list<std::pair<const char*, std::string>> fields) {
  std::string s = "{";
  for (const auto& [k, v] : fields) {
    if (s.size() > 1) s += ", ";
    s += '"';
    s += k;
    s += "\": ";
    s += v;
  }
  s += '}';
  std::puts(s.c_str());
}

inline std::string str(const char* s) { return std::string("\"") + s + "\""; }
inline std::string boolean(bool b) { return b ? "true" : "false"; }

}  // namespace example
