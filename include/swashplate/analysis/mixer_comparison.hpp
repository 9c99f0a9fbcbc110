// The linear law against the exact mixer over the command space: worst
// pitch error, collective-cyclic coupling and plate drop (docs/flight.md).
// Offline: double, std::vector. The law itself is core/linear_mixer.hpp.
#pragma once

#include <vector>

#include "swashplate/core/constants.hpp"
#include "swashplate/core/linear_mixer.hpp"

namespace swashplate {


// The command grid: collective theta_0 in [-collective_max, collective_max]
// (collective_steps values, both ends), cyclic magnitude in [0, cyclic_max]
// (cyclic_steps values, both ends), direction psi = 2 pi k / directions;
// cmd = cyclic_command(theta_0, a, psi) (analysis/command_grid.hpp).
struct CompareOptions {
  double collective_max = 12.0 * kDeg;
  int collective_steps = 9;  // odd: includes theta_0 = 0
  double cyclic_max = 10.0 * kDeg;
  int cyclic_steps = 11;
  int directions = 24;
  Closure closure = Closure::exact;  // closure of the exact mixer and of the coefficients
};

// One law applied to the mechanism: its servo angles drive the exact
// mechanism (direct kinematics, exact closure) and the delivered pitch is
// read back in the command's terms: theta_0 = pitch of a level plate at the
// delivered h, az0 / az90 = blade 1's pitch at azimuth 0 / 90 deg.
struct LawResult {
  Status<double> status;        // of the law itself, then of the direct kinematics / closure
  bool within_travel = false;   // every servo angle inside its travel
  ServoAngles<double> phi;
  PlatePose<double> pose;       // delivered pose
  PitchCommand<double> delivered;
  PitchCommand<double> error;   // delivered - commanded (rad)
  double error_max = 0;         // max |error| over the three (rad)
  double binding = 0;           // 4 servos: the largest rod mismatch at the delivered pose (m)
};

struct MixerComparisonRow {
  PitchCommand<double> command;
  double cyclic = 0, direction = 0;  // magnitude and direction psi (rad)
  bool reachable = false;            // the exact mixer's command is feasible (limiter.hpp)
  LawResult exact, linear, linear_arm, linear_arm_horn;
};

// Worst error of one law over the rows where it is evaluated: rows whose
// command is reachable and whose law output is inside the servo travel and
// assembles (`rows`); `row` indexes MixerComparison::rows (-1: none).
struct LawSummary {
  double error_max = 0;            // rad
  long row = -1;
  long rows = 0;                   // rows evaluated
  long outside_travel = 0;         // reachable rows whose law output leaves the travel
  // Coupling: max |collective error(theta_0, a, psi) - collective error(theta_0, 0)|
  // (the collective the cyclic adds or removes), and max |cyclic error at
  // theta_0 - cyclic error at theta_0 = 0| for the same (a, psi) (the cyclic
  // the collective changes), cyclic error = |delivered - commanded cyclic vector|.
  double collective_from_cyclic = 0;
  double cyclic_from_collective = 0;
  double binding_max = 0;          // 4 servos: the largest binding over those rows (m)
};

// Plate height at zero collective against the cyclic magnitude (min and max
// over the directions): the exact mixer keeps h = h(theta_0); the linear
// law lets the plate drop (or rise) with the cyclic.
struct PlateDrop {
  double cyclic = 0;
  double h_exact = 0;
  double h_linear_min = 0, h_linear_max = 0;
  double h_arm_min = 0, h_arm_max = 0;
  double h_arm_horn_min = 0, h_arm_horn_max = 0;
  long samples = 0;  // directions where every law assembled
};

struct MixerComparison {
  CompareOptions options;
  LinearMixer<double> law;
  std::vector<MixerComparisonRow> rows;
  LawSummary exact, linear, linear_arm, linear_arm_horn;
  std::vector<PlateDrop> plate_drop;
};

// Fails (invalid_argument) on a grid with fewer than 1 collective, cyclic
// step or direction, or non-finite / negative ranges; with linearize()'s
// error if the neutral Jacobian does not exist.
Status<double> compare_mixers(const Model<double>& m, const CompareOptions& o, MixerComparison& out);

}  // namespace swashplate
