// A flight stack's mixing law on this helicopter: how wrong it is against the
// exact mixer, and the stack settings that make it least wrong
// (docs/flight_stacks.md, "Fitting a stack to a helicopter"). Offline layer:
// double precision, allocates; options that make no sense and failures of the
// mechanism both come back as an Outcome (analysis/outcome.hpp).
//
// The comparison. A flight stack receives normalised inputs (roll, pitch,
// collective) and outputs servo pulses (analysis/flight_stacks.hpp). To
// compare it with the exact mixer (core/mixer.hpp) both must be given the same
// pitch command cmd = (theta_0, theta_az0, theta_az90), with the cyclic vector
// c = (theta_az0 - theta_0, theta_az90 - theta_0) (analysis/command_grid.hpp).
// The *interpretation* StackSetup says what the stack's inputs mean as a
// pitch command:
//   (pitch, roll) = R^T c / k,
// R the pilots' axes of docs/model.md eq. 4.6: blade 1's pitch
// theta_0 + s (lat cos psi - lon sin psi) in its azimuth psi = theta_t + psi_1
// has the three-point content c = R (lon, lat), R = [-hs hc; -hc -hs] with
// (hc, hs) = s (cos psi_1, sin psi_1) (RotorModel::harmonic_c, harmonic_s),
// so that a unit roll input is a right roll (lateral) and a unit pitch input
// nose up (longitudinal), as every stack's sign convention says
// (docs/flight_stacks.md, "Conventions"), whatever the head's phase (which
// the fit finds in the stack's phase or servo-angle settings), and k the
// blade cyclic (rad) of a unit input: fitted for ArduPilot and PX4, whose
// cyclic inputs have no unit (their attitude loops absorb the gain), fixed at
// 12 deg per 1.0 (1000 mixer units) for Rotorflight; Rotorflight's pitch is
// nose-down, so its SP is -pitch. The collective input spans the blade
// collective linearly:
//   ArduPilot  c = (theta_0 - H_COL_ANG_MIN) / (H_COL_ANG_MAX - H_COL_ANG_MIN), the
//              stack's own statement of its collective range (set to the grid's);
//   PX4        thrust = (theta_0 - lo) / (hi - lo), lo, hi = -+ the grid's collective;
//   Rotorflight SC = theta_0 / 12 deg (the configurator's 1000 units = 12 deg).
// The stack's pulses become servo angles through each servo's calibration
// (stacks::ServoCalibration), and output j drives our servo servo_of_output[j].
//
// The error of a row: the stack's servo angles drive the exact mechanism
// (direct kinematics, continued from the exact mixer's state of the same
// command; least squares with 4 servos) and the delivered command is read
// back as compare_mixers does (analysis/mixer_comparison.hpp): theta_0 of a
// level plate at the delivered h, blade 1's pitch at azimuth 0 and 90 deg;
// error = delivered - commanded, three components per row.
//
// Defaults. "The stack's defaults" are its own default values with what its
// setup procedure requires of every user: the named layout nearest to this
// mechanism's servo azimuths (ArduPilot H3_120/H3_140/H4_90/H4_45, or H3
// generic at the measured azimuths when none is within 10 deg; Rotorflight
// CP120/CP135/CP140 with the direction flips; PX4 CA_SP0_ANGn at the measured
// azimuths), its outputs wired to the servos that layout names, servos
// reversed so that a larger command raises the ball, the collective direction
// made right (ArduPilot H_SW_COL_DIR, Rotorflight's collective rate sign, PX4's
// curve negated), and ArduPilot's H_COL_ANG_MIN/MAX told the grid's collective
// range; k is then the least-squares gain of those settings.
//
// The fit. Levenberg-Marquardt on the residual vector
//   r = [errors of every reachable grid row, 3 per row;
//        4 servos: also each rod's mismatch over its arm radius, delta_i / rho_i] / sqrt(3 N)
//       ++ [w (v_j - v_j,start) / scale_j]           (w = regularisation)
// (|r|^2 = RMS error^2, plus the binding with 4 servos so that the fit does
// not buy pitch with a forced plate, plus a small pull toward the starting
// values that makes redundant settings, e.g. trims against a collective
// offset, unique; a row whose angles do not assemble counts 0.1 rad per
// component), with a
// forward-difference Jacobian (step 1e-4 of each variable's scale),
// damping mu diag(J^T J) (mu x 1/3 on success, x 4 on failure), variables
// projected onto their ranges. Stops when an accepted step lowers |r|^2 by
// less than a relative 1e-10, when the scaled step is below 1e-9, when mu
// exceeds 1e12 or after max_iterations. Integer settings are then rounded
// and improved by coordinate descent (+-1 in each, until no change lowers
// the cost, at most 8 sweeps). Each discrete choice (the swash type, the
// stack's arcsine servo correction on or off) is fitted from the defaults
// and the best kept; the defaults themselves are a candidate, so the best
// settings are never worse than the defaults in the RMS error.
//
// Variables (the stack's parameters, in its units; docs/flight_stacks.md has
// the table): ArduPilot servo positions (H3 generic) or H_SW_PHANG, H_COL_MIN,
// H_COL_MAX, SERVOn_TRIM, H_SW_LIN_SVO (discrete); PX4 CA_SP0_ANGn,
// CA_SP0_ARM_Ln, CA_SV_CSn_TRIM, CA_HELI_PITCH_C0..4, CA_MAX_SVO_THROW; Rotorflight
// swash_phase, the mixer input rates, the swash trims, swash_geo_correction,
// collective_tilt_correction_pos/neg, each servo's mid, rneg, rpos and GEO
// flag (discrete). The cyclic limits are not fitted but set from the
// mechanism: the largest cyclic circle inside the reachable workspace at
// every grid collective (ArduPilot H_CYC_MAX, Rotorflight's SR/SP limits
// with the ring on), so the stack never asks for a cyclic the servos and
// rods cannot give. Rotorflight is tried on each of its 3-servo types
// (CP120, CP135, CP140, each with its best flips and wiring).
#pragma once

#include <array>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "swashplate/analysis/outcome.hpp"
#include "swashplate/analysis/thread_pool.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/model.hpp"
#include "swashplate/stacks/registry.hpp"

namespace swashplate {

// "ardupilot", "px4", "rotorflight" (stacks::name).
const char* to_string(FlightStack s) noexcept;
// The stack of that name (false, `out` untouched, if none).
bool parse_flight_stack(std::string_view name, FlightStack& out) noexcept;

// The command grid of the fit and of its report: collective theta_0 in
// [-collective_max, collective_max] (collective_steps values, both ends),
// cyclic magnitude a in [0, cyclic_max] (cyclic_steps values, both ends) in
// `directions` directions psi = 2 pi k / directions (a = 0 once per
// collective), cmd = cyclic_command(theta_0, a, psi). Rows whose command the
// exact mixer cannot reach (core/limiter.hpp, command_feasible) are left out
// and counted.
struct StackGrid {
  double collective_max = 12.0 * kDeg;
  int collective_steps = 5;
  double cyclic_max = 10.0 * kDeg;
  int cyclic_steps = 6;
  int directions = 12;
};

// A stack with its settings, the interpretation of its inputs and its wiring.
struct StackSetup {
  // The stack (the variant's index: FlightStack) and its parameters.
  stacks::AnyParams params;
  int servo_count = 3;
  // Stack output j (0-based) drives our servo servo_of_output[j] (0-based).
  std::array<int, 4> servo_of_output{0, 1, 2, 3};
  // The calibration of the servo on each stack output (indexed by output).
  stacks::Calibrations calibration{};
  // k: blade cyclic (rad) of a unit roll or pitch input.
  double cyclic_gain = 1.0;
  // R: column 0 the cyclic vector direction of a unit pitch input
  // (longitudinal, nose up), column 1 that of a unit roll input (lateral,
  // right roll), docs/model.md eq. 4.6.
  Eigen::Matrix2d cyclic_axes = Eigen::Matrix2d::Identity();
  // PX4: the blade collective at thrust 0 and at thrust 1 (ArduPilot uses
  // its own H_COL_ANG_MIN/MAX; Rotorflight 12 deg per 1.0).
  double collective_low = -12.0 * kDeg, collective_high = 12.0 * kDeg;

  FlightStack stack() const noexcept { return stacks::stack_of(params); }
  // The parameters of stack P (std::bad_variant_access if it is another).
  template <class P>
  P& get() { return std::get<P>(params); }
  template <class P>
  const P& get() const { return std::get<P>(params); }
};

// The stack's inputs for a command (stack units: ArduPilot roll, pitch in
// [-1, 1] and collective in [0, 1]; PX4 roll, pitch and thrust; Rotorflight
// SR, SP, SC with 1.0 = 1000 mixer units), by the interpretation above.
using StackInputs = stacks::StackInputs;
StackInputs stack_inputs(const StackSetup& s, const PitchCommand<double>& cmd) noexcept;

// The servo angles (our servo order) the stack commands for `cmd`, and
// whether one of its limits acted (ArduPilot's cyclic circle or a pulse
// endpoint, PX4's clip, Rotorflight's input limits, ring, pitch limit or
// servo limits). Failure modes: none (a setup whose calibration has
// us_per_rad = 0 gives non-finite angles; fit_stack never builds one).
void stack_servo_angles(const StackSetup& s, const PitchCommand<double>& cmd, ServoAngles<double>& phi,
                        bool* limited = nullptr) noexcept;
// ... and for the stack's own inputs `in` (a stick position in its units),
// through its law, wiring and calibration alike.
void stack_input_angles(const StackSetup& s, const StackInputs& in, ServoAngles<double>& phi,
                        bool* limited = nullptr) noexcept;

// The stack's settings in its own names and units (stacks::*::settings).
stacks::Settings stack_settings(const StackSetup& s);
// ... and as text in its own syntax (.param lines, `param set` lines, CLI lines).
std::string stack_settings_text(const StackSetup& s);
// What the settings cannot say, as comment lines of their file (PX4: the
// PWM outputs to reverse); none for most stacks.
std::vector<std::string> stack_notes(const StackSetup& s);
// Whether the stack's cyclic gain k is fitted (its inputs have no unit), and
// whether it has a cyclic limit of its own (StackEvaluation::cyclic_limit).
bool stack_gain_fitted(FlightStack s) noexcept;
bool stack_has_cyclic_limit(FlightStack s) noexcept;
// The settings as QGroundControl's "Load from file" reads them (PX4's
// .params file); "" for a stack that has none.
std::string stack_qgc_text(const StackSetup& s);
// The setup with its law as a correction map sees it: the stack's output
// before its integer cast (ArduPilot's continuous pulse); where in the
// firmware's chain that is; and the resolution of the pulse it writes (us).
StackSetup stack_before_output_cast(const StackSetup& s);
std::string_view stack_correction_placement(FlightStack s) noexcept;
double stack_output_quantum_us(FlightStack s) noexcept;

// How far a fit has come (StackFitOptions::on_progress). The fit runs in
// stages: the defaults' cyclic gain (a stack whose gain is fitted), then one
// Levenberg-Marquardt fit per variant (the discrete choices above).
struct StackFitProgress {
  int stage = 0, stages = 0;  // 1-based stage of `stages`
  std::string_view name;      // "the defaults' cyclic gain" or the variant's name
  int iteration = 0;          // LM iterations done in this stage (0: the stage starts)
  int max_iterations = 0;     // StackFitOptions::max_iterations
  bool done = false;          // the stage's last report (after the integers' rounding)
  std::string_view stop;      // when done: why the LM stopped
  // sqrt of the stage's data cost at its current point (rad): the RMS blade
  // pitch error (4 servos: with the rods' mismatches over the arm radii; a
  // row that does not assemble counts 0.1 rad per component).
  double rms = 0;
  long evaluations = 0;       // grid evaluations so far, over the whole fit
};
// Called on the calling thread at each stage's start, after each LM
// iteration and at each stage's end; it must not throw. The fit itself
// writes nothing anywhere.
using StackFitHook = std::function<void(const StackFitProgress&)>;

struct StackFitOptions {
  StackGrid grid;
  // The calibration of each of our servos (our order); the fit wires them.
  stacks::Calibrations calibration{};
  // The pushrods' axial stiffness (N/m) for the 4-servo binding torque; 0: not given.
  double rod_stiffness = 0;
  int max_iterations = 60;
  // w of the residual vector above (rad of RMS error per scale unit of change).
  double regularisation = 1e-6;
  // Fit the linear law only: ArduPilot H_SW_LIN_SVO 0; PX4 CA_MAX_SVO_THROW 0
  // and a straight pitch curve; Rotorflight without GEO flags, geometry and
  // tilt corrections, rneg = rpos (the law a correction map goes on, below).
  bool linear_only = false;
  ThreadOptions threads;
  StackFitHook on_progress = nullptr;  // nullptr: no reports
};

// The stack over the grid.
struct StackEvaluation {
  long rows = 0;            // reachable grid rows evaluated
  long failed = 0;          // rows whose servo angles do not assemble (counted in `rows`, penalised in the fit)
  long outside_travel = 0;  // rows whose stack angles leave a servo's travel (evaluated as if the servo could)
  long limited = 0;         // rows where one of the stack's limits acted
  // Blade-pitch error over the assembled rows (rad): the largest |component|
  // and the RMS over all components.
  double error_max = 0, error_rms = 0;
  long worst_row = -1;      // index into StackFit::commands, -1 if none
  // Coupling: the largest |collective error(theta_0, a, psi) - collective
  // error(theta_0, 0)| over the grid (rad), the collective the cyclic adds.
  double collective_from_cyclic = 0;
  // Swash drop: the delivered plate height at the largest grid cyclic minus
  // the delivered height at zero cyclic, both at the grid collective nearest
  // 0, over the directions (m): the heave the stack's cyclic causes (the
  // exact mixer keeps h = h(theta_0) whatever the cyclic: drop 0).
  double drop_collective = 0, drop_cyclic = 0;  // where (rad)
  double drop_min = 0, drop_max = 0;
  long drop_samples = 0;
  // 4 servos: the largest rod mismatch at the delivered (least-squares)
  // pose (m), and with rod_stiffness S the largest servo torque it costs,
  // |S delta_i (e_i / |e_i|) . dC_i/dphi_i| (N m), e_i the rod, delta_i its mismatch.
  double binding_max = 0, binding_torque_max = 0;
  // The stack's cyclic limit as blade cyclic (rad): ArduPilot H_CYC_MAX/4500 k,
  // Rotorflight the smaller SR/SP limit x 12 deg (the ring on), PX4 none (0).
  double cyclic_limit = 0;
  double objective = 0;     // the data part of |r|^2 (RMS^2, plus the rod mismatches with 4 servos)
  // The error of each row (of StackFit::commands; for evaluate_stack, of
  // its grid's reachable rows in the same order): delivered - commanded
  // (theta_0, theta_az0, theta_az90) (rad), NaN in every component for a
  // row whose angles do not assemble (a failed row). error_max is the
  // largest |component| of these, error_rms their RMS, worst_row where
  // error_max is.
  std::vector<Vec3<double>> row_error;
};

// Where a row of StackFit::commands lies on the grid: its collective, cyclic
// magnitude and direction indices (direction 0 at zero cyclic), and the
// cyclic magnitude a and direction psi (rad) the command was made from
// (cmd = cyclic_command(theta_0, a, psi)).
struct StackGridPoint {
  int collective = 0, cyclic = 0, direction = 0;
  double magnitude = 0, psi = 0;
};

struct StackFit {
  FlightStack stack = FlightStack::ardupilot;
  StackFitOptions options;
  std::vector<PitchCommand<double>> commands;  // the reachable grid rows
  std::vector<StackGridPoint> points;          // where each of them lies on the grid
  long unreachable = 0;                        // grid rows left out
  // The largest cyclic circle inside the workspace at every grid collective
  // (rad): what the stacks' cyclic limits are set to.
  double workspace_cyclic = 0;
  StackSetup defaults, best;
  StackEvaluation at_defaults, at_best;
  std::string variant;      // the discrete choice of the best settings, in words
  int iterations = 0;       // LM iterations of the best variant
  long evaluations = 0;     // grid evaluations in all
  std::string stop_reason;  // why the best variant's LM stopped
};

// Whether the stack can drive this mechanism (Rotorflight has no 4-servo
// swash type); `why` receives the reason when not.
bool stack_supports(FlightStack s, const Model<double>& m, std::string* why = nullptr);

// Evaluates one setup over o.grid (the exact mixer's state of every row is
// computed first). Refuses bad options as fit_stack does.
Outcome evaluate_stack(const Model<double>& m, const StackSetup& s, const StackFitOptions& o, StackEvaluation& out);

// The defaults (above) and the best settings. Refuses, as an invalid_argument
// Outcome with the reason (analysis/outcome.hpp): a grid with a count below 1
// or a non-finite or negative range, a calibration with us_per_rad = 0 or
// non-finite (index: the servo), a negative or non-finite rod stiffness or
// regularisation, max_iterations < 0 (amount: the value), and a stack that
// cannot drive the mechanism (stack_supports's reason; amount: the servo
// count). invalid_model for a model that is not valid; the exact mixer's
// failure if the design command or the workspace cannot be computed.
Outcome fit_stack(const Model<double>& m, FlightStack s, const StackFitOptions& o, StackFit& out);

}  // namespace swashplate
