// libFuzzer target: the strict command-line number parser.
//  - parse_number accepts only what strtod would read whole, to the same
//    value, and only finite values (a differential check against libc);
//  - parse_list accepts exactly `count` items, each one parse_number accepts.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "fuzz_util.hpp"
#include "swashplate/io/parse.hpp"

namespace {

void check_number(std::string_view s) {
  double v = 12345;
  if (!swashplate::parse_number(s, v)) {
    if (v != 12345) swashplate::fuzz::fail("output changed on rejection", "parse_number", "text");
    return;
  }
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
