// The ranges of angles and speeds (ranges.hpp, ranges.def).
#include "swashplate/io/ranges.hpp"

#include <cmath>

#include "swashplate/io/numbers.hpp"

namespace swashplate {

namespace {

constexpr QuantityRange kRanges[] = {
#define SWASHPLATE_RANGE(id, noun, si, limit, plausible, person, per_person, question) \
  {Quantity::id, #id, noun, si, limit, plausible, person, per_person, question},
#include "swashplate/io/ranges.def"
#undef SWASHPLATE_RANGE
};

// The shortest text that reads back as v ("1.5707963267948966", "0.1"), -0 as 0.
std::string exact(double v) { return format_shortest(v + 0.0); }

}  // namespace

std::span<const QuantityRange> quantity_ranges() noexcept { return kRanges; }

const QuantityRange& quantity_range(Quantity q) noexcept { return kRanges[static_cast<int>(q)]; }

std::string range_number(double v) { return format_g(v + 0.0, 12); }

bool within_limit(Quantity q, double si) noexcept { return std::abs(si) <= quantity_range(q).limit; }

bool suggests_person_unit(Quantity q, double typed, bool in_person_unit) noexcept {
  const QuantityRange& r = quantity_range(q);
  return !in_person_unit && !within_limit(q, typed) && within_limit(q, typed * r.person_unit_si);
}

// |x| <= L passes; beyond it (NaN too, which no reader lets through):
//   "<typed> <unit> is beyond +-<L in person unit> <person unit> (+-<L> <si unit>), the range of <noun>"
std::string range_error(Quantity q, double typed, bool in_person_unit) {
  const QuantityRange& r = quantity_range(q);
  const double si = in_person_unit ? typed * r.person_unit_si : typed;
  if (within_limit(q, si)) return "";
  std::string s = range_number(typed) + " " + std::string(in_person_unit ? r.person_unit : r.unit) + " is beyond +-" +
                  range_number(r.limit / r.person_unit_si) + " " + std::string(r.person_unit) + " (+-" +
                  exact(r.limit) + " " + std::string(r.unit) + "), the range of " + std::string(r.noun);
  if (suggests_person_unit(q, typed, in_person_unit)) s += "; " + std::string(r.question);
  return s;
}

std::string plausibility_warning(Quantity q, double si) {
  const QuantityRange& r = quantity_range(q);
  if (!(std::abs(si) > r.plausible)) return "";
  return range_number(si) + " " + std::string(r.unit) + " (" + range_number(si / r.person_unit_si) + " " +
         std::string(r.person_unit) + ") is beyond +-" + range_number(r.plausible / r.person_unit_si) + " " +
         std::string(r.person_unit) + ", the plausible range of " + std::string(r.noun);
}

const QuantityRange* quantity_of(ParamKey k) noexcept {
  switch (k) {
    case ParamKey::plate_guide_azimuth:
    case ParamKey::rotor_driver_azimuth: return &quantity_range(Quantity::azimuth);
    case ParamKey::servo_travel: return &quantity_range(Quantity::servo);
    default: return nullptr;
  }
}

}  // namespace swashplate
