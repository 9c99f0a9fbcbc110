// Linear mixing, the law flight stacks use, built from the exact mechanism,
// and its comparison with the exact mixer over the command space (issue 8).
//
// The law (paper inputs, as mixer.hpp takes them):
//   phi_i = phi*_i + k_c,i (theta_0 - theta_0*) + k_0,i (theta_az0 - theta_az0*)
//                  + k_90,i (theta_az90 - theta_az90*)
// with the coefficients the exact Jacobian d phi / d command at the
// linearization command cmd* (neutral, cmd* = 0 and phi* = 0, by default).
//
// How the Jacobian is computed (composition of the mixer's derivatives, no
// finite differences): the mixer inverts the map pose -> command
//   g(x) = (theta_level(h), theta_b1(x, psi = 0), theta_b1(x, psi = 90 deg)),
// where theta_level(h) is the pitch a level plate at height h gives (the
// definition of theta_0) and theta_b1(x, psi) the rotating closure of the
// chosen variant (r_kinematics.hpp). Its Jacobian G = dg/dx has rows
//   (d theta_b1/dh at the level pose (h, 0, 0), 0, 0),
//   rotor_jacobian row 1 at (x*, psi = 0), columns (h, alpha, beta),
//   rotor_jacobian row 1 at (x*, psi = 90 deg), columns (h, alpha, beta),
// so d x / d cmd = G^-1 and d phi / d cmd = J_NR(x*, phi*) G^-1 (nr_jacobian).
// tests/test_flight.cpp checks it against 4th-order central differences of mix().
//
// Flight stacks write the same law as collective plus cyclic:
//   phi = phi* + k_coll (theta_0 - ...) + k_0 c_0 + k_90 c_90,
//   c_0 = theta_az0 - theta_0, c_90 = theta_az90 - theta_0 (limiter.hpp),
// whose coefficients are k_coll = k_c + k_0 + k_90 and the same k_0, k_90
// (flight_coefficients()).
//
// Arm correction (ArduPilot's H_SW_LIN_SVO is this form with its own scaling):
// the linear law is read as a law for the rocker-tip height above the pivot,
// y_i = L sin(phi_i), linearized at phi*_i,
//   y_i = L sin(phi*_i) + L cos(phi*_i) (phi_lin,i - phi*_i),
// and the servo angle is the one that puts the tip at that height,
//   phi_i = asin(y_i / L)   (at neutral: phi_i = asin(phi_lin,i)).
// It corrects the rocker's own sine; the rest of the mechanism stays linearized.
//
// Arm and horn correction (ArmCorrection::asin_sin, our addition): the pitch
// horns have the same sine as the rockers (the horn ball rises by
// L_R sin(theta)), and on this mechanism the two nearly cancel, so correcting
// the arm alone can make things worse. This variant feeds the law with the
// horn heights instead of the pitches, s_j = sin(c_j), linearized at c*:
//   y_i / L = sin(phi*_i) + cos(phi*_i) sum_j k_ij (sin c_j - sin c*_j) / cos c*_j,
//   phi_i = asin(y_i / L)   (at neutral: phi_i = asin(sum_j k_ij sin c_j)),
// with c = (theta_0, theta_az0, theta_az90).
//
// Real-time part (linearize, linear_mix): templated, double and float, no heap.
// The comparison (compare_mixers) is offline: double, std::vector.
#pragma once

#include <vector>

#include "swashplate/model.hpp"
#include "swashplate/status.hpp"

namespace swashplate {

template <class T>
struct LinearMixer {
  Variant variant = Variant::exact;  // closure the coefficients were taken from
  PitchCommand<T> about;             // linearization command cmd*
  ServoAngles<T> phi_about;          // phi* = mix(cmd*)
  // Columns: d phi / d theta_0, d phi / d theta_az0, d phi / d theta_az90
  // (rad/rad), at cmd* with the other two paper inputs held.
  Mat3<T> k = Mat3<T>::Zero();
  T L = T(0);  // rocker length (the arm correction's scale; cancels at neutral)

  // Columns for (theta_0, c_0, c_90): k_c + k_0 + k_90, k_0, k_90.
  Mat3<T> flight_coefficients() const noexcept {
    Mat3<T> f = k;
    f.col(0) = k.col(0) + k.col(1) + k.col(2);
    return f;
  }
};

// The exact Jacobian at `about` (neutral by default). Fails with the mixer's
// error at `about`, or with rocker_singular / plate_singular / blade_singular
// if the Jacobian cannot be inverted there.
template <class T>
Status<T> linearize(const Model<T>& m, Variant v, LinearMixer<T>& out,
                    const PitchCommand<T>& about = PitchCommand<T>{}) noexcept;

enum class ArmCorrection : unsigned char {
  none = 0,      // phi = phi_lin
  asin = 1,      // phi = asin(linear tip height / L)
  asin_sin = 2,  // phi = asin(linear tip height from the horn heights sin(c) / L)
};

// Evaluate the linear law. With a correction, a tip height beyond the
// rocker (|y_i| > L) fails with lower_rod_unreachable (index: servo i,
// amount: |y_i| - L in m) and `out` is untouched.
template <class T>
Status<T> linear_mix(const LinearMixer<T>& law, const PitchCommand<T>& cmd, ArmCorrection arm,
                     ServoAngles<T>& out) noexcept;

// ---------------------------------------------------------------- comparison (offline)

// The command grid: collective theta_0 in [-collective_max, collective_max]
// (collective_steps values, both ends), cyclic magnitude in [0, cyclic_max]
// (cyclic_steps values, both ends), direction psi = 2 pi k / directions;
// cmd = (theta_0, theta_0 + a cos psi, theta_0 + a sin psi) (limiter.hpp).
struct CompareOptions {
  double collective_max = 12.0 * 0.017453292519943295;
  int collective_steps = 9;  // odd: includes theta_0 = 0
  double cyclic_max = 10.0 * 0.017453292519943295;
  int cyclic_steps = 11;
  int directions = 24;
  Variant variant = Variant::exact;  // closure of the exact mixer and of the coefficients
};

// One law applied to the mechanism: its servo angles drive the exact
// mechanism (direct kinematics, exact closure) and the delivered pitch is
// read back in the command's terms: theta_0 = pitch of a level plate at the
// delivered h, az0 / az90 = blade 1's pitch at azimuth 0 / 90 deg.
struct LawResult {
  Status<double> status;        // of the law itself, then of the direct kinematics / closure
  bool within_travel = false;   // every servo angle inside [servo_min, servo_max]
  ServoAngles<double> phi;
  PlatePose<double> pose;       // delivered pose
  PitchCommand<double> delivered;
  PitchCommand<double> error;   // delivered - commanded (rad)
  double error_max = 0;         // max |error| over the three (rad)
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
