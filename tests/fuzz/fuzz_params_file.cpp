// libFuzzer target: parse_params on arbitrary bytes.
//  - never crashes, hangs or leaks (ASan, UBSan);
//  - success implies parameters that pass validate(), and that write back
//    (params_to_toml) to a text that parses to the same bits;
//  - failure always comes with a message, and positions that make sense.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_util.hpp"
#include "swashplate/io/params_file.hpp"

namespace {

using namespace swashplate;

void check_errors(const std::vector<ParamsFileError>& errors) {
  if (errors.empty()) fuzz::fail("failure without an error", "parse_params", "text");
  for (const ParamsFileError& e : errors) {
    if (e.message.empty()) fuzz::fail("error without a message", "parse_params", "text");
    if (e.line < 0 || e.column < 0 || (e.line == 0) != (e.column == 0))
      fuzz::fail("error with a nonsensical position", "parse_params", "text");
    if (e.what().empty()) fuzz::fail("empty what()", "parse_params", "text");
  }
}

void run(std::string_view text, const ParamsReadOptions& opt) {
  Params p;
  std::vector<ParamsFileError> errors;
  if (!parse_params(text, "fuzz.toml", p, errors, opt)) {
    check_errors(errors);
    return;
  }
  if (!errors.empty()) fuzz::fail("success with errors", "parse_params", "text");
  if (!validate(p).empty()) fuzz::fail("success with parameters that fail validate()", "parse_params", "text");
  Params back;
  ParamsFileError err;
  for (bool comments : {true, false}) {
    if (!parse_params(params_to_toml(p, comments), "roundtrip.toml", back, err))
      fuzz::fail("params_to_toml output does not parse back", "params_to_toml", "text");
    if (std::memcmp(&back, &p, sizeof p) != 0)
      fuzz::fail("params_to_toml output parses back to other bits", "params_to_toml", "text");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  run(text, {});
  run(text, {.allow_missing = true});
  return 0;
}
