// libFuzzer target: parameter files (io/params_file.hpp, docs/params.md).
//
// Input: the bytes as a TOML file (dictionary: fuzz_params_file.dict),
//  - parse_params never crashes, hangs or leaks (ASan, UBSan);
//  - success implies no errors, parameters that pass validate(), warnings
//    with a key and a message, and a text that params_to_toml writes back
//    (with comments and a header, and without comments) and that parses to the
//    identical Params (counts, choices and the bits of every number);
//  - failure always comes with errors, each with a message and a position
//    that makes sense (both 0, or a line of the text and a column >= 1).
// With SWASHPLATE_FUZZ_PRINT_TEMPLATES=1 the binary prints every template as
// a parameter file and exits (make_corpus.py writes the seeds from them).
// An input whose first byte is 0 (never a TOML file: NUL is not allowed in
// one) is a description from bytes instead (fuzz_util.hpp, params_from,
// after a mode byte): one that passes validate() must write to a file that
// parses back to it exactly.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_util.hpp"
#include "swashplate/io/params_file.hpp"
#include "swashplate/io/templates.hpp"
#include "swashplate/io/validate.hpp"

namespace {

using namespace swashplate;

void check_errors(const std::vector<ParamsFileError>& errors, std::string_view text) {
  if (errors.empty()) fuzz::fail("failure without an error", "parse_params", "text");
  const long lines = 1 + long(std::count(text.begin(), text.end(), '\n'));
  for (const ParamsFileError& e : errors) {
    if (e.message.empty()) fuzz::fail("error without a message", "parse_params", "text");
    if (e.line < 0 || e.column < 0 || (e.line == 0) != (e.column == 0) || e.line > lines)
      fuzz::fail("error with a nonsensical position", "parse_params", "text");
    if (e.what().empty()) fuzz::fail("empty what()", "parse_params", "text");
  }
}

// Write p back and read it again, with comments (and a header) and without.
void round_trip(const Params& p, std::string_view header) {
  const std::string texts[2] = {params_to_toml(p, true, header), params_to_toml(p, false)};
  for (const std::string& t : texts) {
    Params back;
    std::vector<ParamsFileError> errors;
    if (!parse_params(t, "roundtrip.toml", back, errors)) {
      std::fprintf(stderr, "%s\n----- first error: %s\n", t.c_str(), errors.empty() ? "" : errors[0].what().c_str());
      fuzz::fail("params_to_toml output does not parse back", "params_to_toml", "text");
    }
    if (!fuzz::same_params(back, p, false)) {
      std::fprintf(stderr, "%s\n", t.c_str());
      fuzz::fail("params_to_toml output parses back to other values", "params_to_toml", "text");
    }
  }
}

void run_text(std::string_view text) {
  Params p;
  std::vector<ParamsFileError> errors, warnings;
  const bool ok = parse_params(text, "fuzz.toml", p, errors, &warnings);
  // The one-error overload agrees (checked on one input in eight, by length: a parse costs).
  const bool both = text.size() % 8 == 0;
  Params p1;
  ParamsFileError first;
  if (both && parse_params(text, "fuzz.toml", p1, first) != ok)
    fuzz::fail("the overloads disagree", "parse_params", "text");
  if (fuzz::reporting())
    std::printf("fuzz_params_file: %s%s\n", ok ? "ok" : "error: ", ok ? "" : errors.front().what().c_str());
  if (!ok) {
    check_errors(errors, text);
    if (both && first.what() != errors.front().what()) fuzz::fail("the first error differs", "parse_params", "text");
    return;
  }
  if (!errors.empty()) fuzz::fail("success with errors", "parse_params", "text");
  if (both && !fuzz::same_params(p, p1, true)) fuzz::fail("the overloads read other values", "parse_params", "text");
  if (!validate(p).empty()) fuzz::fail("success with parameters that fail validate()", "parse_params", "text");
  for (const ParamsFileError& w : warnings)
    if (w.message.empty() || w.key.empty()) fuzz::fail("a warning without a key or message", "parse_params", "text");
  // A header of the text's printable characters, lines kept.
  std::string header;
  for (char ch : text.substr(0, 80))
    if ((ch >= ' ' && ch <= '~') || ch == '\n') header += ch;
  round_trip(p, header);
}

void run_description(const std::uint8_t* data, std::size_t size) {
  fuzz::Bytes b(data, size);
  const int mode = b.byte() % 3;
  const Params p = fuzz::params_from(b, mode);
  const bool valid = validate(p).empty();
  if (fuzz::reporting()) std::printf("fuzz_params_file: description mode %d valid %d\n", mode, int(valid));
  if (!valid) return;
  round_trip(p, "a description from bytes\nmode " + std::to_string(mode));
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* e = std::getenv("SWASHPLATE_FUZZ_PRINT_TEMPLATES");
  if (e && *e == '1') {
    for (const MechanismTemplate& t : mechanism_templates())
      std::printf("##### template %.*s\n%s", int(t.name.size()), t.name.data(), params_to_toml(t.build()).c_str());
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 0 && data[0] == 0) {
    run_description(data + 1, size - 1);
    return 0;
  }
  run_text(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
