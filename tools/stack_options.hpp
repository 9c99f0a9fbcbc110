// The options of the commands that drive a flight stack (stack-fit, setup,
// correction, stack-params, and calibrate's readings through a stack):
// --stack NAME, the servos' calibration (--us-per-rad, --center-us), and a
// stack's settings file read by the stack's own parser (src/stacks).
#pragma once

#include <string>

#include "options.hpp"
#include "output.hpp"
#include "swashplate/analysis/stack_fit.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace swash {

// --stack NAME (required unless `required` is false).
struct StackOption {
  std::string name;
};
void add_stack_option(CLI::App& sub, StackOption& s, bool required = true);
// The stack named, or a usage error naming the stacks.
swashplate::FlightStack parse_stack(const StackOption& s);

// --us-per-rad and --center-us: one calibration for every servo.
struct CalibrationOption {
  swashplate::stacks::ServoCalibration calibration;
};
void add_calibration_options(Options& o, CalibrationOption& c);
swashplate::stacks::Calibrations calibrations(const CalibrationOption& c);
// "calibration": {"center_us", "us_per_rad"}.
void calibration_json(Json& w, const CalibrationOption& c);

// A stack's settings file, as the stack's own parser reads it (ArduPilot
// parse_param_file: NAME,VALUE or NAME VALUE lines; PX4 parse_param_set when
// a line starts with "param set", else parse_qgc_params; Rotorflight
// parse_cli), applied to a copy of `base` (its from_settings: every name must
// be the stack's, every value in its range). The file's wiring comment, as
// stack-fit --out writes it ("# wiring: stack output 1->servo 3 2->servo 1
// ..."), sets base's wiring; without one base's wiring is kept. A file that
// cannot be read, a malformed line, an unknown name, a value out of range, a
// bad wiring comment or a servo count other than the mechanism's
// (`servos`) is a usage error naming the file (and the line, where the
// parser gives one).
swashplate::StackSetup read_stack_settings(const std::string& what, const std::string& path,
                                           const swashplate::StackSetup& base, int servos);

}  // namespace swash
