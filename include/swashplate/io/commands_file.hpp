// Command-history files for `swash simulate --commands` (docs/cli.md): CSV
// with a header line naming the columns, one row per sample.
//
// Columns (any order; names are case-sensitive):
//   t                         s, strictly increasing (required)
//   collective, az0, az90     rad (required; or collective_deg, az0_deg,
//                             az90_deg in degrees): a three-point command
//   cyclic_lat, cyclic_lon    rad (or *_deg), instead of az0 and az90: the
//                             harmonic command of the core's mixer
//                             (HarmonicCommand: theta_1c, theta_1s)
//   rotor_speed               rad/s (or rotor_rpm); optional, negative for a
//                             rotor turning clockwise seen from above
//   moment1 .. momentN        N m, the blade moments about +u_k; optional,
//                             one per blade when given
// Blank lines and lines starting with '#' are skipped. Pitch columns and the
// rotor speed are checked against the range table (io/ranges.def): a value
// beyond it is refused naming the line and, when it reads as the other unit,
// the column to use ("did you mean degrees? name the column collective_deg").
// A column given in both units (collective and collective_deg) is refused;
// so is a row whose time does not follow the previous row's.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "swashplate/analysis/commanded_motion.hpp"

namespace swashplate {

struct CommandsFileError {
  std::string file;
  int line = 0;  // 1-based; 0: the file as a whole
  std::string message;
  std::string what() const;  // "file:line: message"
};

// Parses `text` into `out` (its t, command or harmonic, rotor_speed and
// moments; the other fields are left as they are). `blades` is the mechanism's blade
// count, which moment columns must match.
// `warnings` (optional) receives, per column, the first value within the
// range but beyond the plausible range of its kind ("collective = 1.2 rad
// (68.8 deg) is beyond +-45 deg, the plausible range of a blade pitch").
bool parse_commands(std::string_view text, const std::string& name, int blades, CommandHistory& out,
                    CommandsFileError& err, std::vector<CommandsFileError>* warnings = nullptr);

}  // namespace swashplate
