// A minimal JSON writer for swash's machine-readable output.
//
// The output contract (docs/cli.md): one object per run, keys in a fixed
// order, every number printed with "%.17g" so that a double survives the
// round trip through text exactly. JSON has no NaN or infinity, so a
// non-finite number is a bug upstream: number() throws instead of printing it.
#pragma once

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace swash::json {

inline std::string number(double v) {
  if (!std::isfinite(v)) throw std::domain_error("non-finite number in the output");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v + 0.0);  // + 0.0: print -0 as 0
  return buf;
}

inline std::string quoted(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

// A JSON array built element by element: numbers or already-encoded values.
class Array {
 public:
  Array() = default;
  Array(std::initializer_list<double> values) {
    for (const double v : values) add(v);
  }
  explicit Array(std::span<const double> values) {
    for (const double v : values) add(v);
  }
  Array& add(double v) { return add_raw(number(v)); }
  Array& add_raw(std::string_view encoded) {
    if (!body_.empty()) body_ += ',';
    body_ += encoded;
    return *this;
  }
  std::string str() const { return "[" + body_ + "]"; }

 private:
  std::string body_;
};

// A JSON object whose keys appear in the order they are added.
class Object {
 public:
  Object& add(std::string_view key, double v) { return add_raw(key, number(v)); }
  Object& add(std::string_view key, std::string_view s) { return add_raw(key, quoted(s)); }
  Object& add(std::string_view key, const char* s) { return add(key, std::string_view(s)); }
  Object& add(std::string_view key, const Array& a) { return add_raw(key, a.str()); }
  Object& add(std::string_view key, const Object& o) { return add_raw(key, o.str()); }
  Object& add_raw(std::string_view key, std::string_view encoded) {
    if (!body_.empty()) body_ += ',';
    body_ += quoted(key);
    body_ += ':';
    body_ += encoded;
    return *this;
  }
  std::string str() const { return "{" + body_ + "}"; }

 private:
  std::string body_;
};

}  // namespace swash::json
