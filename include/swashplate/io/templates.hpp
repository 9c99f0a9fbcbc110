// Named mechanism templates (docs/params.md, "Templates"), in the measured
// form (io/measured.hpp): Table 1 and
// complete, plausible 450-700-class helicopters in the layouts flight stacks
// name (H3-120, H3-135, H3-140, H3-90, H4-90, H4-45), for `swash params
// --template NAME` and as test cases. Each states its servo azimuths and the
// names flight stacks use for it.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "swashplate/core/params.hpp"
#include "swashplate/io/measured.hpp"

namespace swashplate {

struct MechanismTemplate {
  std::string_view name;     // "h3-120"
  std::string_view summary;  // one line: class, layout, arms, rotor
  // How the flight stacks name this layout (their servo positions), e.g.
  // "ArduPilot H_SW_TYPE=3 (H3_120); PX4 CA_SP0_ANG0..2 = 0, 120, 240 ...".
  std::string_view stack_names;
  Params (*build)();
  // The template in the measured form (io/measured.hpp). build() is exactly
  // its expansion for every template but table1, whose vectors are the
  // paper's (core/params.hpp) and whose measured form, measure() of them,
  // expands to them within round-off.
  MeasuredParams (*measured)();
  // Whether `swash params --default` writes it in the measured form (table1:
  // the vector form, as the paper states it).
  bool written_measured;
};

// Every template, `table1` first.
std::span<const MechanismTemplate> mechanism_templates() noexcept;

// The template called `name` (false, `out` untouched, if there is none).
bool mechanism_template(std::string_view name, Params& out);

// A template's description, or nullptr.
const MechanismTemplate* find_mechanism_template(std::string_view name) noexcept;

// A servo's azimuth (rad): that of its plate ball, atan2(-B_z, B_x) (docs/model.md, eq. 2.1).
double servo_azimuth(const Params& p, int servo) noexcept;

}  // namespace swashplate
