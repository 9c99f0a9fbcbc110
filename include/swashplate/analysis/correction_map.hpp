// A correction for a flight stack that keeps its linear mixer: for each
// servo output, a polynomial from the stack's linear output (the arm angles
// its linear law commands) to the exact arm angle, with a proved worst error
// over the flight envelope, and the C header that carries it to firmware
// (docs/flight_stacks.md, "Correction maps"). Offline layer: double, allocates.
//
// The stack's law is first fitted with its nonlinear options off
// (StackFitOptions::linear_only: ArduPilot without H_SW_LIN_SVO, PX4 without
// CA_MAX_SVO_THROW and a straight pitch curve, Rotorflight without GEO flags,
// geometry and tilt corrections, rneg = rpos). Inside the envelope that law
// is affine in the command: x = M cmd + x0 (x: the n output angles, stack
// output order; checked, affine_residual). One output's angle alone does not
// determine its exact angle (the exact angle depends on the whole command;
// a per-servo map of one variable leaves 0.2-0.6 deg on the templates), so
// each output's map reads all of them through the envelope coordinates
//   z = W (x - x0),  W = diag(1/Theta, 1/A, 1/A) M^+    (z in [-1, 1] x unit disc)
// (for a linear stack z is (theta_0 / Theta, c_0 / A, c_90 / A) exactly), and
//   phi_j = sum_k c_jk z0^a_k z1^b_k z2^c_k,   a_k + b_k + c_k <= degree,
// the least-squares fit to the exact angles on the proof grid. The degree is
// the smallest (1 .. max_degree) whose bound meets the target.
//
// The envelope: collective |theta_0| <= Theta, cyclic |c| <= A (blade pitch,
// rad), a cylinder inside the reachable workspace (checked: every proof-grid
// point is reachable, or the fit fails with the mixer's error).
//
// The bound. On the proof grid q = (theta_0, a, psi) (collective_steps x
// cyclic_steps x directions, both ends of theta_0 and a, psi periodic) the
// map's error e_j(q) = phi_j(z(q)) - phi_exact,j(q) is evaluated exactly. Any
// envelope point lies in a grid cell, where e_j is its trilinear interpolant
// plus the interpolation remainder, so
//   |e_j(q)| <= max over grid nodes |e_j| + (1/8) sum_d h_d^2 M_jd,
// h_d the grid steps and M_jd a bound on |d^2 e_j / d q_d^2|: twice the
// largest second difference |Delta_d^2 e_j| / h_d^2 over the grid (the
// factor 2 covers a second derivative that peaks between nodes; tests check
// the bound at random points off the grid). The stated bound is the largest
// over the outputs; the float header adds at most float_allowance.
//
// Where it runs. The map's input is the stack's output before the
// firmware's integer cast (stack_correction_placement: for ArduPilot the
// normalised output as a float pulse, before rc_write's cast), and its
// output pulse is cast to an integer after it: that cast adds up to one
// output quantum q (1 us, output_quantisation = q / us_per_rad of arm
// angle: 0.1 deg at 10 us/deg). Fed the integer pulses instead (after the
// cast), the input's quantum adds at most input_gain q / us_per_rad, with
// input_gain = max over the proof grid of max_j sum_k |d phi_j / d x_k|
// (central differences of the map). bound_at_placement and
// bound_fed_integer_pulses are the stated bound with these added.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "swashplate/analysis/stack_fit.hpp"

namespace swashplate {

struct CorrectionOptions {
  // The stack's linear fit (linear_only is forced) and its grid; the
  // envelope is that grid's collective_max and cyclic_max.
  StackFitOptions fit;
  // The proof grid (and the least-squares fit's points).
  int collective_steps = 33;
  int cyclic_steps = 17;
  int directions = 96;
  double target = 0.05 * kDeg;  // rad of arm angle
  int max_degree = 8;
  // Called on the calling thread after each polynomial degree is fitted (1,
  // 2, ... up to the first that meets the target or max_degree) with that
  // degree's bound over the proof grid, float allowance included (rad): the
  // last call's degree and bound are the map's. The fit's own stages report
  // through fit.on_progress. nullptr: no reports; the library writes nothing.
  std::function<void(int degree, int max_degree, double bound)> on_degree = nullptr;
};

struct CorrectionMap {
  FlightStack stack = FlightStack::ardupilot;
  StackFit fit;                     // the linear fit the map goes on (fit.best)
  int servo_count = 3;
  double collective_max = 0, cyclic_max = 0;  // the envelope (rad)
  // x = M cmd + x0 (cmd = (theta_0, c_0, c_90)) in stack output order.
  Eigen::Matrix<double, 4, 3> M = Eigen::Matrix<double, 4, 3>::Zero();
  Vec4<double> x0 = Vec4<double>::Zero();
  double affine_residual = 0;       // max |stack's linear output - (M cmd + x0)| over the proof grid (rad)
  Eigen::Matrix<double, 3, 4> W = Eigen::Matrix<double, 3, 4>::Zero();
  int degree = 0;
  std::vector<std::array<int, 3>> exponents;           // (a, b, c) of each monomial, by total degree
  std::array<std::vector<double>, 4> coefficients;     // per output
  // The proof: per output (rad).
  Vec4<double> grid_error = Vec4<double>::Zero();      // max over the grid nodes
  Vec4<double> interpolation = Vec4<double>::Zero();   // (1/8) sum_d h_d^2 M_jd
  Vec4<double> bound = Vec4<double>::Zero();           // their sum
  double bound_max = 0;
  double target = 0;
  bool meets_target = false;
  double float_allowance = 1e-6;    // what the header's float arithmetic may add (rad)
  long grid_points = 0;
  double step_collective = 0, step_cyclic = 0, step_direction = 0;  // h_d (rad)
  Vec4<double> linear_error = Vec4<double>::Zero();    // max |x_j - phi_exact,j| without the map (rad)
  // Operations of one call of the header's function (all outputs).
  int multiplications = 0, additions = 0;
  // The firmware's integer pulses (above): rad of arm angle.
  double output_quantisation = 0;   // q / us_per_rad, the largest over the outputs
  double input_gain = 0;            // max_j sum_k |d phi_j / d x_k|
  double input_quantisation = 0;    // input_gain q / us_per_rad
  double bound_at_placement = 0;    // bound_max + float_allowance + output_quantisation
  double bound_fed_integer_pulses = 0;  // ... + input_quantisation
};

// Fits the stack's linear law (fit_stack, linear_only) and the map. Refuses,
// as an invalid_argument Outcome with the reason (analysis/outcome.hpp),
// what fit_stack refuses, proof-grid counts below 2 (collective, cyclic) or
// 4 (directions), a non-positive target or a max_degree outside 1..12
// (amount: the value), and an envelope with a zero collective_max or
// cyclic_max. Fails with the mixer's error at a proof-grid point outside the
// reachable workspace, not_converged (amount: the residual, rad) if the
// stack's linear law is not affine over the envelope.
Outcome fit_correction(const Model<double>& m, FlightStack s, const CorrectionOptions& o, CorrectionMap& out);

// The map in double: phi (stack output order) from x (stack output order).
void evaluate_correction(const CorrectionMap& c, const double* x, double* phi) noexcept;

// The C99 header: `static inline void <name>(const float x[N], float phi[N])`
// (arm angles in rad, stack output order) and `<name>_pulses(in_us, out_us)`
// through the fitted calibrations, with where it runs in the firmware, the
// envelope, the bound (with the integer pulses'), the stack's linear
// settings and the cost in its comment. `label` names the mechanism.
std::string correction_header(const CorrectionMap& c, std::string_view label, std::string_view name = "swash_correction");

}  // namespace swashplate
