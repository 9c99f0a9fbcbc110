// The ranges of angles and speeds (io/ranges.def): what the command line,
// the file readers and the Python module accept for each kind of angle or
// speed, and the one message they all give for a value beyond it.
//
//   "6 rad is beyond +-90 deg (+-1.5707963267948966 rad), the range of a blade pitch; did you mean degrees?"
//
// A value is checked as it was typed: `typed` in the SI unit, or in the
// person unit (deg, rpm) when `in_person_unit`. The question is asked only
// when the value is in SI and would be within the limit read in the person
// unit; the caller appends how to say so (" use --collective-deg",
// " name the column collective_deg", " write \"6 deg\"").
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "swashplate/core/constants.hpp"
#include "swashplate/core/model.hpp"

namespace swashplate {

// One revolution per minute in rad/s.
inline constexpr double kRpm = Constants<double>::two_pi / 60;

enum class Quantity : unsigned char {
#define SWASHPLATE_RANGE(id, noun, si, limit, plausible, person, per_person, question) id,
#include "swashplate/io/ranges.def"
#undef SWASHPLATE_RANGE
};

struct QuantityRange {
  Quantity quantity;
  std::string_view id;           // "pitch"
  std::string_view noun;         // "a blade pitch"
  std::string_view unit;         // SI: "rad", "rad/s"
  double limit;                  // SI: |x| <= limit is accepted
  double plausible;              // SI: |x| <= plausible raises no warning
  std::string_view person_unit;  // "deg", "rpm"
  double person_unit_si;         // its size in SI (kDeg, kRpm)
  std::string_view question;     // "did you mean degrees?"
};

// Every row of ranges.def, in its order.
std::span<const QuantityRange> quantity_ranges() noexcept;
const QuantityRange& quantity_range(Quantity q) noexcept;

// Whether the SI value `si` is within the limit of `q` (false for NaN).
bool within_limit(Quantity q, double si) noexcept;

// "" when the value typed (in SI, or in the person unit when
// in_person_unit) is within the limit; otherwise
// "6 rad is beyond +-90 deg (+-1.5707963267948966 rad), the range of a blade pitch"
// and, for a value typed in SI that would be within the limit read in the
// person unit, "; " + the question (the caller appends how to give it).
std::string range_error(Quantity q, double typed, bool in_person_unit);
// Whether range_error asked its question (the value read in the person unit is in range).
bool suggests_person_unit(Quantity q, double typed, bool in_person_unit) noexcept;

// "" when |si| <= plausible; otherwise
// "1.6 rad (91.7 deg) is beyond +-90 deg, the plausible range of a servo angle".
std::string plausibility_warning(Quantity q, double si);

// The kind of a parameter-file key whose value is an angle (guide and
// driver azimuths, servo travel), or nullptr for every other key.
const QuantityRange* quantity_of(ParamKey k) noexcept;

// A number for messages: up to 12 significant digits ("6", "1.5707963268", "1e+09").
std::string range_number(double v);

}  // namespace swashplate
