// Mechanism parameter files in TOML (docs/params.md): the general description
// of docs/model.md, section 2, with the keys of core/param_keys.def.
//
// Not real-time: these allocate. Nothing throws out of them; a failure is
// reported as a ParamsFileError naming the file, line, column, key and reason.
// The TOML parser is an implementation detail: users of this header do not
// need toml++.
//
// Values are SI numbers, or strings with a unit where a person prefers one:
// rod = "55.2 mm", travel = ["-60 deg", "60 deg"], mass = "58.5 g"
// (units: m, cm, mm; rad, deg; kg, g; kg m^2, g mm^2, g cm^2; m/s^2).
// The mass data (gravity and every mass, centre of mass and inertia key) may
// be left out as a whole: the description is then kinematic only
// (Params::has_mass_data = false), which the kinematics accept and the
// dynamics refuse.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "swashplate/core/params.hpp"
#include "swashplate/io/measured.hpp"

namespace swashplate {

struct ParamsFileError {
  std::string file;
  int line = 0, column = 0;  // 1-based; 0: no position (a missing key, an unreadable file)
  std::string key;           // "servo[2].rod"; empty for a syntax error
  std::string message;

  // "file:line:col: key: message"; the position is left out when line is 0
  // and the key when it is empty.
  std::string what() const;
};

// Parse `text` (the file's contents; `name` is the file name used in errors).
// On success `out` receives the parameters, which pass validate(); on failure
// `out` is left unchanged and `errors` lists every problem found (sorted by
// position, missing keys last; a TOML syntax error stops the parse, so it is
// then the only error). `warnings` (optional) receives plausibility()'s
// findings placed on their keys.
bool parse_params(std::string_view text, const std::string& name, Params& out, std::vector<ParamsFileError>& errors,
                  std::vector<ParamsFileError>* warnings = nullptr);
// The first problem only.
bool parse_params(std::string_view text, const std::string& name, Params& out, ParamsFileError& err);

// Read and parse a file (a regular file of at most kMaxParamsFileSize bytes).
bool read_params_file(const std::string& path, Params& out, std::vector<ParamsFileError>& errors,
                      std::vector<ParamsFileError>* warnings = nullptr);
bool read_params_file(const std::string& path, Params& out, ParamsFileError& err);

// A parameter file is a few kilobytes; refuse anything far larger (a device,
// a wrong path) instead of reading it into memory.
inline constexpr std::size_t kMaxParamsFileSize = 1 << 20;

// The parameters as a TOML file that parse_params reads back bit for bit.
// Numbers are written in the shortest form that round-trips exactly (at most
// 17 significant digits). With comments, every key carries its unit and
// meaning and every servo its azimuth; `header` (optional) is written first
// as comment lines. A description without mass data is written without
// the mass keys.
std::string params_to_toml(const Params& p, bool with_comments = true, std::string_view header = {});

// The optional [tolerance] table of a parameter file: the measured
// quantities' tolerances (analysis/tolerance.hpp, docs/calibration.md),
// e.g.
//   [tolerance]
//   rod = "0.05 mm"                    # every servo's rod
//   "servo[2].arm_angle" = "0.5 tooth" # one quantity, by its measured-form key (quoted)
//   rotor.blade.link = 2e-4            # a dotted key: the same as "rotor.blade.link"
// Each entry as its key (dotted keys joined) and its value's text (a number
// in SI, or the string as written), in key order; `line` is 1-based.
// parse_params ignores the table. An empty list when there is none; false
// (with the first problem) for a TOML syntax error or a value that is
// neither a number nor a string.
struct ToleranceEntry {
  std::string key, value;
  int line = 0;
};
bool read_tolerance_table(std::string_view text, const std::string& name, std::vector<ToleranceEntry>& out,
                          ParamsFileError& err);

// The description in the measured form (io/measured.hpp): servos and blade 1
// in measured keys, lengths in mm and angles in degrees as strings with their
// unit, each written so that parse_params reads back exactly the same doubles
// (an SI number where no short decimal does), so it expands to expand(m) bit
// for bit.
std::string measured_to_toml(const MeasuredParams& m, bool with_comments = true, std::string_view header = {});

// A vector-form axis (servo axis, feathering axis) whose length is within
// this of 1 is normalised on reading, with a warning that gives its
// deviation; beyond it, an error that gives the deviation and this tolerance.
inline constexpr double kUnitNormaliseTolerance = 1e-6;

}  // namespace swashplate
