// Numbers as text, both ways: the one owner of how the library and its edges
// (files, the command line, Python, MJCF, messages) read and write a number.
//
// Reading: a typo in a number must be an error, not a silent 0 (atof) or a
// truncated value (strtod stopping at "1.5x"). Locale-independent.
//
// Writing, one rule per use (locale-independent too):
//   format_shortest  the shortest decimal that reads back as exactly v:
//                    what people read and files keep (parameter files, the
//                    bounds in messages, Python's reprs)
//   format_machine   "%.17g", -0 as 0: machine output (JSON, CSV, MJCF);
//                    17 significant digits always read back as v
//   format_g         "%.<digits>g": a value a person reads in a message
//                    (6 or 4 digits), or 9 digits, enough for a float
#pragma once

#include <string>
#include <string_view>

namespace swashplate {

// The whole token is one finite decimal number: an optional sign, digits with
// an optional fraction, an optional exponent ("1e-3", "-0.5", "+2", ".5",
// "5."). Rejected: the empty string, surrounding white space or any trailing
// character ("1.5x", "1,5", "1e"), "nan", "inf", hexadecimal ("0x1p3"), and
// values beyond the range of double: "1e400", and "1e-400", which would
// silently become 0 (subnormals such as 1e-310 are kept). Returns false and
// leaves `out` unchanged on rejection.
bool parse_number(std::string_view token, double& out);

// Why parse_number rejected a token, for messages that say more than "bad".
enum class NumberError {
  none,          // accepted
  malformed,     // not a decimal number at all ("", "1.5x", "0x10", " 1", "+inf")
  out_of_range,  // a decimal number beyond the range of double ("1e400", "1e-400")
  not_finite,    // "nan", "inf", "infinity" (any case, optional '-')
};
// parse_number that says why: `why` is NumberError::none exactly when it
// returns true. The same grammar and the same accepted values.
bool parse_number(std::string_view token, double& out, NumberError& why);
// "not a number", "out of the range of a double", "not finite" ("" for none).
const char* to_string(NumberError e) noexcept;

// A comma-separated list of exactly `expected_count` numbers, "P1,P2,P3".
// Spaces and tabs around an item are allowed ("0.1, 0.2, 0.3" when quoted);
// each item must pass parse_number. On failure `why` says which item and why
// (e.g. "item 2 of 3 ('1.5x') is not a number"; the item is quoted with
// control characters as '?' and shortened past 40 characters, so `why` stays
// one short line) and `out` is left unchanged; `out` must have room for
// expected_count values.
bool parse_list(std::string_view text, int expected_count, double* out, std::string& why);

// The shortest decimal that reads back as exactly v (std::to_chars): "0.1",
// "1e-05", "-0", "1.5707963267948966"; "inf", "-inf", "nan" when not finite.
std::string format_shortest(double v);
// "%.17g" of v, with -0 written as 0 (v + 0.0): "0.10000000000000001".
// Reads back as exactly v; "inf", "-inf", "nan" when not finite (the JSON
// and CSV writers refuse those before they get here).
std::string format_machine(double v);
// "%.<digits>g" of v (digits 1 to 17), as printf writes it: format_g(0.5, 6)
// is "0.5", format_g(-0.0, 6) "-0".
std::string format_g(double v, int digits);

}  // namespace swashplate
