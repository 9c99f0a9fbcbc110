// libFuzzer target: the strict command-line number parser (io/numbers.hpp).
//  - parse_number accepts only what strtod would read whole, to the same
//    value, and only finite values (a differential check against libc);
//  - its reason (NumberError) is the one an independent classifier of the
//    header's grammar gives: a decimal number (optional sign, digits with an
//    optional point, an optional exponent) is accepted unless strtod
//    overflows it to infinity or flushes a nonzero mantissa to 0
//    (out_of_range); "nan", "inf", "infinity" in any case with an optional
//    '-' (and nan(chars)) are not_finite; anything else is malformed;
//  - parse_list accepts exactly `count` items, each one parse_number accepts.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "fuzz_util.hpp"
#include "swashplate/io/numbers.hpp"

namespace {

using swashplate::NumberError;

bool digit(char c) { return c >= '0' && c <= '9'; }

char lower(char c) { return (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c; }

// The header's grammar, written independently of parse.cpp.
NumberError classify(std::string_view s) {
  std::size_t i = 0;
  const bool minus = i < s.size() && s[i] == '-';
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  bool nonzero = false;
  std::size_t digits = 0;
  const std::size_t start = i;
  while (i < s.size() && digit(s[i])) nonzero |= s[i] != '0', ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && digit(s[i])) nonzero |= s[i] != '0', ++i, ++digits;
  }
  bool decimal = digits > 0;
  if (decimal && i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
    const std::size_t e0 = j;
    while (j < s.size() && digit(s[j])) ++j;
    if (j == e0) decimal = false;  // "1e", "1e+"
    i = j;
  }
  if (decimal && i == s.size()) {
    const std::string z(s);
    const double v = std::strtod(z.c_str(), nullptr);
    if (std::isinf(v) || (v == 0 && nonzero)) return NumberError::out_of_range;
    return NumberError::none;
  }
  // Not a decimal number: a non-finite word (no '+': "+inf" is malformed)?
  if (s.size() > start && (start == 0 || minus)) {
    std::string w;
    for (char c : s.substr(start)) w += lower(c);
    if (w == "inf" || w == "infinity" || w == "nan") return NumberError::not_finite;
    if (w.size() >= 5 && w.compare(0, 4, "nan(") == 0 && w.back() == ')') {
      bool chars = true;
      for (char c : w.substr(4, w.size() - 5)) chars &= digit(c) || (c >= 'a' && c <= 'z') || c == '_';
      if (chars) return NumberError::not_finite;
    }
  }
  return NumberError::malformed;
}

void check_number(std::string_view s) {
  // The overload with a reason: the same answer, and the reason the grammar gives.
  double w = 12345;
  NumberError why = NumberError::none;
  const bool ok = swashplate::parse_number(s, w, why);
  if (ok != (why == NumberError::none)) swashplate::fuzz::fail("reason and result disagree", "parse_number", "text");
  if (!ok && w != 12345) swashplate::fuzz::fail("output changed on rejection", "parse_number", "text");
  if (!ok && *swashplate::to_string(why) == 0) swashplate::fuzz::fail("a rejection without words", "parse_number", "text");
  if (why != classify(s)) {
    std::fprintf(stderr, "parse_number: %d, the grammar: %d\n", int(why), int(classify(s)));
    swashplate::fuzz::fail("reason differs from the header's grammar", "parse_number", "text");
  }

  double v = 12345;
  if (!swashplate::parse_number(s, v)) {
    if (ok) swashplate::fuzz::fail("the overloads disagree", "parse_number", "text");
    if (v != 12345) swashplate::fuzz::fail("output changed on rejection", "parse_number", "text");
    return;
  }
  if (!ok || std::memcmp(&v, &w, sizeof v) != 0) swashplate::fuzz::fail("the overloads disagree", "parse_number", "text");
  if (!std::isfinite(v)) swashplate::fuzz::fail("accepted a non-finite value", "parse_number", "text");
  const std::string z(s);  // strtod needs the terminator
  if (z.find('\0') != std::string::npos) swashplate::fuzz::fail("accepted an embedded NUL", "parse_number", "text");
  char* end = nullptr;
  const double ref = std::strtod(z.c_str(), &end);
  if (end != z.c_str() + z.size()) swashplate::fuzz::fail("accepted what strtod does not read whole", "parse_number", "text");
  if (std::memcmp(&ref, &v, sizeof v) != 0) swashplate::fuzz::fail("value differs from strtod", "parse_number", "text");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int count = 1 + data[0] % 8;
  const std::string_view s(reinterpret_cast<const char*>(data) + 1, size - 1);
  check_number(s);

  double out[8];
  for (double& v : out) v = 777;
  std::string why;
  if (swashplate::parse_list(s, count, out, why)) {
    if (!why.empty()) swashplate::fuzz::fail("success with a reason", "parse_list", "text");
    // Each item again on its own (trimmed of spaces and tabs).
    std::string_view rest = s;
    for (int i = 0; i < count; ++i) {
      const std::size_t c = rest.find(',');
      std::string_view item = rest.substr(0, c);
      while (!item.empty() && (item.front() == ' ' || item.front() == '\t')) item.remove_prefix(1);
      while (!item.empty() && (item.back() == ' ' || item.back() == '\t')) item.remove_suffix(1);
      double v;
      if (!swashplate::parse_number(item, v) || std::memcmp(&v, &out[i], sizeof v) != 0)
        swashplate::fuzz::fail("list item differs from parse_number", "parse_list", "text");
      rest = c == std::string_view::npos ? std::string_view{} : rest.substr(c + 1);
      if (i + 1 < count && c == std::string_view::npos) swashplate::fuzz::fail("too few items accepted", "parse_list", "text");
    }
  } else {
    if (why.empty()) swashplate::fuzz::fail("failure without a reason", "parse_list", "text");
    for (double v : out)
      if (v != 777) swashplate::fuzz::fail("output changed on failure", "parse_list", "text");
  }
  return 0;
}
