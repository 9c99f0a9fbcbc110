// A commanded motion: what a user really has, a stick or flight-log history
// of pitch commands, turned into the state of every servo (docs/flight.md).
//
// Each row (t_k, theta_0, theta_az0, theta_az90) is mixed into servo angles
// phi_i(t_k) by the exact mixer. Servo rates and accelerations at the rows
// come from a cubic spline through those angles with not-a-knot end
// conditions (the spline that interpolates a cubic exactly): for a motion
// smooth on the scale of the row spacing dt its first derivative errs by
// O(dt^3) and its second by O(dt^2) (measured on the paper's motion at 1 ms:
// tests/analysis/test_commanded_motion.cpp). The rotor azimuth is the
// integral of the rotor speed (trapezoidal between rows, from the first
// row's azimuth); its acceleration is the spline derivative of the speed.
// Blade moments come from a column per blade or from the scenario's law.
#pragma once

#include <string>
#include <vector>

#include "swashplate/analysis/simulation.hpp"

namespace swashplate {

struct CommandHistory {
  std::vector<double> t;                       // s, strictly increasing
  std::vector<PitchCommand<double>> command;   // rad: three-point commands, one per row
  // rad: harmonic commands (collective, cyclic_lat, cyclic_lon), one per row,
  // mixed instead of `command` when not empty (then `command` is empty).
  std::vector<HarmonicCommand<double>> harmonic;
  std::vector<double> rotor_speed;             // rad/s per row (empty: constant `default_speed`)
  std::vector<BladeMoments<double>> moments;   // N m per row (empty: the scenario law of `moment_law`)
  double default_speed = 5 * kPi;              // rad/s (150 rpm), when rotor_speed is empty
  double azimuth0 = 0;                         // theta_t at the first row (rad)
  Scenario moment_law = Scenario::paper();     // its moment_amplitude and moment_frequency
};

// The servo states along the history (rows of a failed mix are reported:
// `failed_row` receives the first, and the status is the mixer's).
struct CommandedStates {
  std::vector<MechanismState<double>> state;
  std::vector<BladeMoments<double>> loads;
};

// invalid_argument (index: the row, 1-based) for fewer than 4 rows, times not
// strictly increasing or non-finite values; the mixer's failure otherwise.
Status<double> commanded_states(const Model<double>& m, const CommandHistory& h, Closure c, CommandedStates& out,
                                long* failed_row = nullptr);

// The inverse dynamics along the history, sample by sample, the plate pose
// tracked from the previous row (as run_scenario).
template <class F>
Status<double> run_commands(const Model<double>& m, const CommandHistory& h, Closure c, F&& on_sample,
                            long* failed_index = nullptr) {
  CommandedStates s;
  const Status<double> st = commanded_states(m, h, c, s, failed_index);
  if (!st) return st;
  const long n = long(s.state.size());
  // Rows need not be evenly spaced: each sample's time is the history's.
  return run_motion<double>(
      m, c, n, 0.0, 0.0, m.servo_count,
      [&](long k, double, MechanismState<double>& state, BladeMoments<double>& loads) {
        state = s.state[std::size_t(k)];
        loads = s.loads[std::size_t(k)];
      },
      on_sample, failed_index, &h.t);
}

// Cubic spline with not-a-knot ends through (x_k, y_k): first and second
// derivatives at the knots. Needs at least 4 points, x strictly increasing.
void spline_derivatives(const std::vector<double>& x, const std::vector<double>& y, std::vector<double>& d1,
                        std::vector<double>& d2);

}  // namespace swashplate
